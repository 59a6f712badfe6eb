"""What a new user meets first: --json, command-line overrides, the likely mistake named, help that reads
right, the bundled scenarios reachable from an installed package."""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pytest
import yaml
from conftest import PAPER, SCENARIOS
from typer.testing import CliRunner

from hastar_cli.cli.app import app

runner = CliRunner()


def run(*args: str):
    return runner.invoke(app, [str(a) for a in args])


# ----------------------------------------------------------------------------- --json


def test_plan_json_is_summary_json_plus_where(tmp_path):
    out = tmp_path / "o"
    res = run("plan", PAPER, "--no-render", "--json", "-o", out)
    assert res.exit_code == 0, res.output
    report = json.loads(res.stdout)  # the whole stdout is one JSON object
    summary = json.loads((out / "summary.json").read_text())
    timing = {"planning_time_s", "map_time_s", "search_time_s"}
    assert {k: v for k, v in report.items() if k not in timing | {"folder", "pictures"}} == {
        k: v for k, v in summary.items() if k not in timing
    }
    assert report["folder"] == str(out) and report["pictures"] == []
    assert res.stderr == ""


def test_plan_json_no_path_and_invalid(tmp_path):
    res = run("plan", PAPER, "--no-render", "--json", "-o", tmp_path / "a", "--set", "planner.max_expansions=5")
    assert res.exit_code == 1 and json.loads(res.stdout)["status"] == "no_path"
    res = run("plan", PAPER, "--no-render", "--json", "-o", tmp_path / "b", "--set", "vehicle.width=wide")
    assert res.exit_code == 2
    assert json.loads(res.stdout) == {"status": "invalid", "error": res.stderr.strip()}
    assert res.stderr.startswith("--set vehicle.width=wide: vehicle.width: ")


def test_verify_json_matches_the_plans_own_verification(tmp_path):
    out = tmp_path / "o"
    assert run("plan", PAPER, "--no-render", "-q", "-o", out).exit_code == 0
    res = run("verify", PAPER, out / "path.csv", "--json")
    assert res.exit_code == 0, res.output
    report = json.loads(res.stdout)
    summary = json.loads((out / "summary.json").read_text())
    assert report["verified"] is True and report["failed"] == [] and report["rows"] == 128
    assert report["verification"] == summary["verification"]
    assert round(report["min_clearance_m"], 6) == summary["min_clearance_m"]
    # A goal that is not where the path ends: exit 1, and the JSON names the failed check.
    res = run("verify", PAPER, out / "path.csv", "--json", "--goal", "13.65,3.0,1.5708")
    assert res.exit_code == 1 and json.loads(res.stdout)["failed"] == ["goal"]


def test_validate_json_describes_the_lot():
    res = run("validate", PAPER, "--json")
    assert res.exit_code == 0
    info = json.loads(res.stdout)
    assert info["status"] == "valid" and (info["nx"], info["ny"], info["cells"]) == (600, 460, 276000)
    assert info["obstacles"] == 20 and info["warnings"] == []


def test_sweep_json_is_sweep_summary_json(tmp_path):
    out = tmp_path / "s"
    res = run(
        "sweep", PAPER, "--x", "20:22:2", "--y", "8.75", "--psi", "0", "-j", "1", "--no-render", "--json", "-o", out
    )
    assert res.exit_code == 0, res.output
    report = json.loads(res.stdout)
    summary = json.loads((out / "sweep_summary.json").read_text())
    assert {k: report[k] for k in summary} == summary
    assert report["folder"] == str(out) and report["counts"]["success"] + report["counts"]["no_path"] == 2


# ----------------------------------------------------------------------------- overrides


def test_overrides_are_planned_and_land_in_scenario_yaml(tmp_path):
    out = tmp_path / "o"
    res = run(
        "plan",
        PAPER,
        "--no-render",
        "-q",
        "-o",
        out,
        "--start",
        "21,8.75,0.1",
        "--goal",
        "13.65,1.4,1.5708",
        "--set",
        "planner.heuristic=max",
        "--set",
        "planner.goal_tolerance.position=0.35",
    )
    assert res.exit_code == 0, res.output
    used = yaml.safe_load((out / "scenario.yaml").read_text())
    assert used["start"] == {"x": 21.0, "y": 8.75, "psi": 0.1}
    assert used["goal"] == {"x": 13.65, "y": 1.4, "psi": 1.5708}
    assert used["planner"]["heuristic"] == "max" and used["planner"]["goal_tolerance"]["position"] == 0.35
    # The file planned again gives the same path: the overrides are all there is to it.
    again = tmp_path / "again"
    assert run("plan", out / "scenario.yaml", "--no-render", "-q", "-o", again).exit_code == 0
    assert (again / "path.csv").read_bytes() == (out / "path.csv").read_bytes()


@pytest.mark.parametrize(
    ("args", "expect"),
    [
        (["--set", "planner.heuristic=fastest"], "--set planner.heuristic=fastest: planner.heuristic: Input should be"),
        (["--set", "planner.heuristc=max"], "--set planner.heuristc=max: planner.heuristc: unknown key"),
        (["--set", "planner.time_limit"], "--set planner.time_limit: expected KEY=VALUE"),
        (["--set", "planner.time_limit="], "--set planner.time_limit=: planner.time_limit: no value after '='"),
        (["--set", "name.x=1"], "--set name.x=1: name: is not a section"),
        (["--start", "5,4.9"], "--start 5,4.9: expected X,Y,PSI (three numbers: metres, metres, radians)"),
        (["--start", "5,4.9,north"], "--start 5,4.9,north: expected X,Y,PSI"),
        (["--start", "5,4.9,0"], "--start 5,4.9,0: start: start pose (5, 4.9, 0) is in collision"),
        (["--goal", "50,1,0"], "--goal 50,1,0: goal"),
        (["--set", "planner.steering_angles=[-43, 0, 43]"], "(degrees? -43 degrees is -0.7505 rad)"),
    ],
)
def test_a_bad_override_names_the_option(args, expect):
    res = run("validate", PAPER, *args)
    assert res.exit_code == 2, res.output
    assert res.stderr.count("\n") == 1 and expect in res.stderr, res.stderr


def test_an_override_mends_the_field_the_file_has_wrong_and_a_bad_one_is_still_its_own_fault(tmp_path):
    """A file whose resolution is 0, start NaN or goal missing is refused naming the file; --set / --start /
    --goal of that field mend it; an edit that is itself wrong is named as the option."""
    lot = "map: {{bounds: [0, 0, 40, 12], resolution: {res}, obstacles: []}}\nstart: {start}\n{goal}"
    good_goal = "goal: {x: 35, y: 4, psi: 0}\n"
    cases = [
        (
            lot.format(res=0, start="{x: 5, y: 4, psi: 0}", goal=good_goal),
            ["--set", "map.resolution=0.05"],
            "map.resolution",
        ),
        (lot.format(res=0.05, start="{x: .nan, y: 4, psi: 0}", goal=good_goal), ["--start", "5,4,0"], "start.x"),
        (lot.format(res=0.05, start="{x: 5, y: 4, psi: 0}", goal=""), ["--goal", "35,4,0"], "goal"),
    ]
    for k, (text, args, field) in enumerate(cases):
        f = tmp_path / f"bad{k}.yaml"
        f.write_text(text)
        res = run("validate", f)
        assert res.exit_code == 2 and res.stderr.startswith(f"{f}: {field}"), res.stderr
        res = run("validate", f, *args)
        assert res.exit_code == 0, res.stderr
    f = tmp_path / "bad0.yaml"
    res = run("validate", f, "--set", "map.resolution=-1")
    assert res.exit_code == 2 and res.stderr.startswith("--set map.resolution=-1: map.resolution"), res.stderr
    res = run("validate", f, "--set", "planner.max_expansions=5")  # an edit elsewhere mends nothing
    assert res.exit_code == 2 and res.stderr.startswith(f"{f}: map.resolution"), res.stderr


# ----------------------------------------------------------------------------- the likely mistake


def test_a_path_csv_given_to_plan_and_swapped_verify_arguments(tmp_path):
    out = tmp_path / "o"
    assert run("plan", PAPER, "--no-render", "-q", "-o", out).exit_code == 0
    csv = out / "path.csv"
    res = run("plan", csv)
    assert res.exit_code == 2
    assert res.stderr.strip() == (
        f"{csv}: this is a CSV file, not a scenario YAML (`hastar plan` takes the scenario; "
        "`hastar verify SCENARIO.yaml PATH.csv` checks a path)"
    )
    res = run("verify", csv, PAPER)
    assert res.exit_code == 2
    assert res.stderr.strip() == (
        f"{csv}: this is a CSV file, not a scenario YAML (arguments swapped? usage: "
        "hastar verify SCENARIO.yaml PATH.csv)"
    )
    res = run("verify", PAPER, SCENARIOS / "paper_curb.yaml")
    assert res.exit_code == 2 and "this looks like a scenario YAML, not a path CSV" in res.stderr


def test_a_tpcap_case_given_to_plan(tmp_path):
    case = tmp_path / "Case1.csv"
    case.write_text("-16.02,-13.51,0.2004,-11.39,-14.75,0.3777,1,4,-14.4,-17.1,-12.0,-16.1,-12.7,-14.5,-15.1,-15.5\n")
    res = run("plan", case)
    assert res.exit_code == 2
    assert res.stderr.strip() == (
        f"{case}: this looks like a TPCAP case file, not a scenario YAML; convert it first: "
        f"hastar import-tpcap {case} -o case1.yaml"
    )


def test_a_tab_in_yaml_is_named(tmp_path):
    bad = tmp_path / "tab.yaml"
    bad.write_text(PAPER.read_text().replace("  resolution:", "\tresolution:", 1))
    res = run("validate", bad)
    line = 1 + PAPER.read_text().splitlines().index("  resolution: 0.05")
    assert res.exit_code == 2
    assert res.stderr.strip() == f"{bad}: line {line}: a tab character (column 1): YAML indents with spaces only"


# ----------------------------------------------------------------------------- help


def _commands():
    names = ["plan", "render", "verify", "import-tpcap", "sweep", "validate", "schema", "examples", "export"]
    return [[n] for n in names] + [["new", k] for k in ("perpendicular", "parallel", "angled")]


@pytest.mark.parametrize("cmd", _commands(), ids=" ".join)
def test_every_help_lists_its_exit_codes_and_reads_right(cmd):
    res = run(*cmd, "--help")
    assert res.exit_code == 0
    text = res.stdout
    usage = text.splitlines()[0]
    assert "{" not in usage and "}" not in usage, usage  # SCENARIO, not {scenario} (reads like a choice list)
    codes = text[text.index("Exit codes:") :]
    assert re.search(r"^\s+0\s", codes, re.M) and re.search(r"^\s+3\s+internal error", codes, re.M)
    assert re.search(r"^\s+130\s+interrupted", codes, re.M)


def test_command_summaries_are_not_cut():
    for group in ([], ["new"]):
        text = run(*group, "--help").stdout
        assert "..." not in text.split("Commands:")[1] and "\u2026" not in text


@pytest.mark.parametrize("kind", ["perpendicular", "parallel", "angled"])
def test_new_help_names_the_kinds_own_default_name(kind):
    text = " ".join(run("new", kind, "--help").stdout.split())
    assert f"Scenario name (default: {kind}_lot)." in text
    res = run("new", kind)
    assert f"name: {kind}_lot" in res.stdout


# ----------------------------------------------------------------------------- bundled scenarios


def test_examples_lists_and_copies_every_bundled_scenario(tmp_path):
    res = run("examples")
    assert res.exit_code == 0
    listed = [ln.split()[0] for ln in res.stdout.splitlines()[1:]]
    yamls = sorted(SCENARIOS.rglob("*.yaml"))
    # a scenario has a top-level map: section; a grid map's map_server YAML beside it is data, copied too
    scenarios = [p.relative_to(SCENARIOS).as_posix() for p in yamls if "\nmap:" in "\n" + p.read_text()]
    assert sorted(listed) == sorted(scenarios) and listed[0] == "paper_reverse_parking.yaml"
    on_disk = sorted(
        p.relative_to(SCENARIOS).as_posix() for p in SCENARIOS.rglob("*") if p.suffix in (".yaml", ".pgm", ".png")
    )
    dest = tmp_path / "mine"
    res = run("examples", "--copy", dest)
    assert res.exit_code == 0, res.output
    for rel in on_disk:
        assert (dest / rel).read_bytes() == (SCENARIOS / rel).read_bytes()
    (dest / "tpcap" / "case3.yaml").write_text("mine")
    res = run("examples", "--copy", dest)  # nothing is overwritten, nothing half-copied
    assert res.exit_code == 2 and "already exists; refusing to overwrite" in res.stderr
    assert (dest / "tpcap" / "case3.yaml").read_text() == "mine"


def test_every_scenario_folder_is_shipped_in_the_wheel():
    """setup.py maps each folder of scenarios/ to a package of hastar_cli/examples; a new folder must be added."""
    text = (SCENARIOS.parent / "setup.py").read_text()
    mapped = set(re.findall(r'"(scenarios(?:/[\w]+)*)"', text))
    folders = {p.parent.relative_to(SCENARIOS.parent).as_posix() for p in SCENARIOS.rglob("*.yaml")}
    assert folders <= mapped, folders - mapped


@pytest.mark.slow
def test_cli_runs_as_a_module():
    import subprocess

    proc = subprocess.run(
        [sys.executable, "-m", "hastar_cli.cli", "--version"],
        capture_output=True,
        text=True,
        cwd=Path("/"),
        timeout=120,
    )
    assert proc.returncode == 0 and proc.stdout.startswith("hastar ")

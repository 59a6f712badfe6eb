"""`hastar plan` end to end: Typer's runner, a real subprocess, and a table of bad inputs."""

import json
import subprocess
import sys

import pytest
import yaml
from conftest import PAPER
from typer.testing import CliRunner

from hastar_cli.cli.app import app

runner = CliRunner()


def paper_data():
    return yaml.safe_load(PAPER.read_text())


def test_plan_via_runner_writes_outputs(tmp_path):
    out = tmp_path / "run1"
    res = runner.invoke(app, ["plan", str(PAPER), "--out", str(out), "--no-render"])
    assert res.exit_code == 0, res.output
    assert res.output.startswith("success:")
    for name in ("path.csv", "steering.csv", "summary.json", "branches.npz", "scenario.yaml", "manifest.json"):
        assert (out / name).is_file()
    header = (out / "path.csv").read_text().splitlines()[0]
    assert header == "t,x,y,psi,v,delta"
    assert (out / "steering.csv").read_text().splitlines()[0] == "index,t_start,t_end,delta,v"
    s = json.loads((out / "summary.json").read_text())
    for key in (
        "status",
        "planning_time_s",
        "expansions",
        "generated",
        "path_length_m",
        "actions",
        "final_pose",
        "goal_position_error",
        "goal_heading_error",
        "verified",
        "min_clearance_m",
        "parameters",
    ):
        assert key in s
    assert s["status"] == "success" and s["verified"] is True
    assert s["goal_position_error"] <= 0.3
    assert s["parameters"]["planner"]["K_A"] == 0.1
    # The saved scenario re-loads and re-verifies.
    res2 = runner.invoke(app, ["verify", str(out / "scenario.yaml"), str(out / "path.csv")])
    assert res2.exit_code == 0 and "verified" in res2.output


@pytest.mark.slow
def test_plan_as_subprocess_default_out_dir(tmp_path):
    scen = tmp_path / "my_lot.yaml"
    data = paper_data()
    del data["name"]
    scen.write_text(yaml.safe_dump(data))
    proc = subprocess.run(
        [sys.executable, "-m", "hastar_cli.cli.app", "plan", str(scen), "--no-render", "--quiet"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == ""
    assert (tmp_path / "outputs" / "my_lot" / "path.csv").is_file()


def test_same_input_same_bytes(tmp_path):
    for run in ("a", "b"):
        assert runner.invoke(app, ["plan", str(PAPER), "-o", str(tmp_path / run), "--no-render", "-q"]).exit_code == 0
    for name in ("path.csv", "steering.csv"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_no_path_exit_1_with_summary(tmp_path):
    data = paper_data()
    data["planner"]["max_expansions"] = 2
    scen = tmp_path / "budget.yaml"
    scen.write_text(yaml.safe_dump(data))
    res = runner.invoke(app, ["plan", str(scen), "-o", str(tmp_path / "o"), "--no-render"])
    assert res.exit_code == 1
    assert "no_path" in res.output and "max_expansions" in res.output
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["status"] == "no_path" and "max_expansions" in s["reason"] and s["partial"] is True
    assert (tmp_path / "o" / "partial_path.csv").is_file() and not (tmp_path / "o" / "path.csv").exists()


def _set(d, dotted, value):
    keys = dotted.split(".")
    for k in keys[:-1]:
        d = d[int(k)] if isinstance(d, list) else d[k]
    last = keys[-1]
    if value is DELETE:
        del d[last]
    elif isinstance(d, list):
        d[int(last)] = value
    else:
        d[last] = value


DELETE = object()

BAD = [
    ("vehicle.width", "wide", "vehicle.width: Input should be a valid number"),
    ("vehicle.wheelbse", 2.9, "vehicle.wheelbse: unknown key"),
    ("map.bounds", [30, -3, 0, 20], "map.bounds: bounds must be"),
    ("map.resolution", 0, "map.resolution: Input should be greater than or equal to 0.001"),
    ("map.resolution", 0.002, "map: grid would need"),
    ("map.obstacles.0", [[0, 0]], "map.obstacles[0]: List should have at least 2 items"),
    ("map.obstacles.0", [[0, 0], [0, 0], [0, 0]], "at least 2 distinct vertices"),
    ("planner.Q", [[1, 2, 0], [0, 5, 0], [0, 0, 1]], "planner.Q: Q must be symmetric"),
    ("planner.Q", [[1, 0, 0], [0, -5, 0], [0, 0, 1]], "positive definite"),
    ("planner.steering_angles", [0.0, 1.6], "planner.steering_angles: steering angle 1.6"),
    ("planner.speed", 0, "planner.speed: speed must be non-zero"),
    ("planner.time_step", -0.1, "planner.time_step: Input should be greater than 0"),
    ("planner.duration", float("nan"), "planner.duration: Input should be a finite number"),
    ("start", DELETE, "start: Field required"),
    ("goal.x", 100.0, "goal (100, 1.35) is outside the map bounds"),
    ("start.y", 3.0, "start: start pose (22, 3, 0) is in collision"),
    ("goal.psi", 0.0, "goal: goal pose (13.65, 1.35, 0) is in collision"),
]


@pytest.mark.slow
@pytest.mark.parametrize("field,value,expected", BAD, ids=[b[0] + ":" + str(i) for i, b in enumerate(BAD)])
def test_bad_input_exit_2_one_line(tmp_path, field, value, expected):
    data = paper_data()
    _set(data, field, value)
    scen = tmp_path / "my_lot.yaml"
    scen.write_text(yaml.safe_dump(data))
    res = runner.invoke(app, ["plan", str(scen), "-o", str(tmp_path / "o"), "--no-render"])
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.splitlines() if ln.strip()]
    assert len(lines) == 1, res.output
    assert lines[0].startswith(f"{scen}: ")
    assert expected in lines[0]
    assert "Traceback" not in res.output
    assert not (tmp_path / "o").exists()


def test_missing_file_and_yaml_error(tmp_path):
    res = runner.invoke(app, ["plan", str(tmp_path / "nope.yaml")])
    assert res.exit_code == 2 and "no such file" in res.output
    bad = tmp_path / "broken.yaml"
    bad.write_text("map: [1, 2\nstart: {x: 1}\n")
    res = runner.invoke(app, ["plan", str(bad)])
    assert res.exit_code == 2 and "YAML syntax error" in res.output and "line" in res.output


@pytest.mark.slow
def test_subprocess_bad_input_has_no_traceback(tmp_path):
    scen = tmp_path / "lot.yaml"
    data = paper_data()
    data["vehicle"]["width"] = "wide"
    scen.write_text(yaml.safe_dump(data))
    proc = subprocess.run(
        [sys.executable, "-m", "hastar_cli.cli.app", "plan", str(scen)],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=tmp_path,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip() == f"{scen}: vehicle.width: Input should be a valid number"
    assert "Traceback" not in proc.stderr


def test_commented_out_obstacles_mean_an_empty_lot_and_degrees_are_flagged(tmp_path):
    # `obstacles:` with every item commented out is YAML null: an empty lot. A heading past a full turn is
    # almost surely degrees: planned as radians (it is valid), with a one-line warning saying so.
    import yaml as _yaml
    from typer.testing import CliRunner

    from hastar_cli.cli.app import app

    doc = _yaml.safe_load(PAPER.read_text())
    doc.pop("sweep", None)
    text = _yaml.safe_dump(doc, sort_keys=False)
    text = text.replace("obstacles:", "obstacles:\n#", 1)
    lines = text.splitlines()
    i = lines.index("#")
    j = i + 1
    while j < len(lines) and lines[j].startswith(("  ", "- ")):
        lines[j] = "#" + lines[j]
        j += 1
    empty = tmp_path / "empty.yaml"
    empty.write_text("\n".join(lines) + "\n")
    from hastar_cli.scenario.loader import load_scenario

    sc = load_scenario(empty)
    assert sc.map.obstacles == [] and sc.warnings() == []
    doc["goal"]["psi"] = 90.0
    deg = tmp_path / "deg.yaml"
    deg.write_text(_yaml.safe_dump(doc, sort_keys=False))
    r = CliRunner().invoke(app, ["validate", str(deg)])
    warn = [ln for ln in r.stderr.splitlines() if ln.startswith("warning:")] if hasattr(r, "stderr") else []
    assert any("goal.psi = 90 is more than a full turn" in ln and "1.5708" in ln for ln in warn), r.output


def test_rectangle_heading_in_degrees_is_flagged(tmp_path):
    import yaml as _yaml

    from hastar_cli.scenario.loader import load_scenario

    doc = _yaml.safe_load(PAPER.read_text())
    rect = next(i for i, ob in enumerate(doc["map"]["obstacles"]) if isinstance(ob, dict))
    doc["map"]["obstacles"][rect]["heading"] = 90
    p = tmp_path / "deg_rect.yaml"
    p.write_text(_yaml.safe_dump(doc, sort_keys=False))
    notes = load_scenario(p).warnings()
    assert notes == [
        f"map.obstacles[{rect}].heading = 90 is more than a full turn: headings are in radians "
        "(if degrees were meant, write 1.5708)"
    ]
    doc["map"]["obstacles"][rect]["heading"] = -6.2
    p.write_text(_yaml.safe_dump(doc, sort_keys=False))
    assert load_scenario(p).warnings() == []


def test_ctrl_c_in_plan_and_render_says_so_and_exits_130(tmp_path, monkeypatch):
    # Typer alone turns Ctrl-C into a silent exit 130; hastar names what was kept.
    from typer.testing import CliRunner

    import hastar_cli.planning.planner
    import hastar_cli.render.figures
    from hastar_cli.cli.app import app

    def interrupt(*a, **k):
        raise KeyboardInterrupt

    out = tmp_path / "o"
    r = CliRunner().invoke(app, ["plan", str(PAPER), "-o", str(out), "--no-render", "-q"])
    assert r.exit_code == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    monkeypatch.setattr(hastar_cli.planning.planner, "plan", interrupt)
    r = CliRunner().invoke(app, ["plan", str(PAPER), "-o", str(out)])
    assert (
        r.exit_code == 130 and r.stderr.strip() == "interrupted: nothing written (an output folder is left as it was)"
    )
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    monkeypatch.setattr(hastar_cli.render.figures, "render_folder", interrupt)
    r = CliRunner().invoke(app, ["render", str(out), "-q"])
    assert r.exit_code == 130 and r.stderr.strip() == f"interrupted: the pictures in {out}/ are left as they were"
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


@pytest.mark.parametrize(
    "old, new, expect",
    [
        ("start: {x: 22.0", "start: {X: 22.0", "start.X: unknown key; did you mean 'x' (required)?"),
        ("{center: [2.85", "{centre: [2.85", "map.obstacles[1].centre: unknown key; did you mean 'center' (required)?"),
        ("start: {x: 22.0", "start: {xx: 22.0, x: 22.0", "start.xx: unknown key (check the spelling"),
    ],
)
def test_a_misspelled_key_is_named_before_the_field_it_leaves_missing(tmp_path, old, new, expect):
    from hastar_cli.errors import ScenarioError
    from hastar_cli.scenario.loader import parse_scenario

    text = PAPER.read_text()
    assert old in text
    with pytest.raises(ScenarioError) as err:
        parse_scenario(text.replace(old, new, 1), "lot.yaml")
    assert str(err.value).startswith("lot.yaml: " + expect)


def test_an_empty_out_is_refused_not_the_current_folder(tmp_path, monkeypatch):
    """-o "" (an unset shell variable) is an error naming the option, exit 2, nothing written."""
    import subprocess
    import sys

    monkeypatch.chdir(tmp_path)
    for args in (["-o", ""], ["-o", " "], ["--out="]):
        r = subprocess.run(
            [sys.executable, "-m", "hastar_cli.cli", "plan", str(PAPER), "--no-render", *args],
            capture_output=True,
            text=True,
        )
        assert r.returncode == 2 and "an empty name" in r.stderr and len(r.stderr.splitlines()) == 1, r.stderr
    assert list(tmp_path.iterdir()) == []


def test_a_no_path_of_the_papers_configuration_hints_at_both_directions(tmp_path):
    scen = tmp_path / "ahead.yaml"
    scen.write_text(
        "map: {bounds: [0, 0, 40, 20], resolution: 0.1, obstacles: []}\n"
        "start: {x: 5, y: 10, psi: 0}\ngoal: {x: 30, y: 10, psi: 0}\n"
    )
    r = runner.invoke(app, ["plan", str(scen), "--no-render", "-o", str(tmp_path / "o")])
    assert r.exit_code == 1 and "hint: this is the paper's configuration, which drives in reverse only" in r.output
    r = runner.invoke(
        app, ["plan", str(scen), "--no-render", "-o", str(tmp_path / "o"), "--set", "planner.directions=both"]
    )
    assert r.exit_code == 0 and "hint:" not in r.output


def test_a_start_inside_a_repaired_ring_is_refused_with_the_repair_named(tmp_path):
    """A courtyard wall drawn as one ring with a slit is not simple; its repair covers the courtyard, so a start
    there is in collision: the error says so in one line and a hint after it names the repair."""
    scen = tmp_path / "keyhole.yaml"
    ring = "[[5, 5], [35, 5], [35, 25], [5, 25], [5, 15], [5.5, 15], [5.5, 24.5], [34.5, 24.5], [34.5, 5.5], "
    ring += "[5.5, 5.5], [5.5, 15], [5, 15]]"
    scen.write_text(
        f"map: {{bounds: [0, 0, 40, 30], resolution: 0.1, obstacles: [{ring}]}}\n"
        "planner: {collision: footprint, directions: both}\n"
        "start: {x: 15, y: 15, psi: 0}\ngoal: {x: 25, y: 15, psi: 0}\n"
    )
    r = runner.invoke(app, ["plan", str(scen), "--no-render", "-o", str(tmp_path / "o")])
    lines = r.output.splitlines()
    assert r.exit_code == 2 and not (tmp_path / "o").exists()
    assert lines[0].startswith("warning:") and "holes filled" in lines[0]
    assert "start pose (15, 15, 0) is in collision" in lines[1]
    assert lines[2].startswith("hint: 1 obstacle polygon was not simple") and "separate polygons" in lines[2]
    scen.write_text(scen.read_text().replace(ring, "[[5, 5], [35, 5], [35, 5.5], [5, 5.5]]"))  # simple: no hint
    r = runner.invoke(app, ["plan", str(scen), "--no-render", "-o", str(tmp_path / "o"), "--start", "6,5,0"])
    assert r.exit_code == 2 and "in collision" in r.output and "hint:" not in r.output


def test_a_long_search_shows_one_progress_line_on_a_terminal(monkeypatch):
    """On a terminal the planner's progress callback rewrites one stderr line, erased at the end; elsewhere
    (a pipe, -q, --json) there is no callback at all."""
    import io

    from hastar_cli.cli import app as cli

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    err = Tty()
    monkeypatch.setattr(sys, "stderr", err)
    with cli._progress_line(enabled=True, after=0.0, every=0.0) as progress:
        assert progress is not None
        progress(2, 3, 4096)
        progress(3, 3, 8192)
    text = err.getvalue()
    assert "\rsearching: stage 2/3, 4,096 expansions" in text and "stage 3/3, 8,192 expansions" in text
    assert text.endswith("\r\x1b[K")
    with cli._progress_line(enabled=False) as progress:
        assert progress is None
    monkeypatch.setattr(sys, "stderr", io.StringIO())  # not a terminal
    with cli._progress_line(enabled=True) as progress:
        assert progress is None


def test_the_planner_reports_progress_every_1024_expansions():
    from hastar_cli.planning.planner import plan
    from hastar_cli.scenario.loader import load_scenario

    calls = []
    r = plan(load_scenario(PAPER), progress=lambda *a: calls.append(a))
    assert r.expansions == 241 and calls == []  # fewer than 1,024 expansions: never called
    data = load_scenario(PAPER).model_dump(mode="json")
    data["start"] = {"x": 9.97, "y": 10.08, "psi": 3.142}  # golden case pose_e: no path within 1,500 expansions
    data["planner"]["max_expansions"] = 3000
    from hastar_cli.scenario.loader import scenario_from_data

    r = plan(scenario_from_data(data), progress=lambda *a: calls.append(a))
    assert r.expansions > 2048 and calls == [(1, 1, 1023), (1, 1, 2047)]

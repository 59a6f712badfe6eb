"""``sweep --resume`` continues only the sweep that was started: same scenario as used, same poses.

A sweep records what defines it (``sweep_definition.json``); a resume after the scenario or the pose
definition changed is refused with one line saying what changed and how to start over, exit 2, and the
rows already there are left exactly as they were."""

from __future__ import annotations

import copy
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from conftest import PAPER, ROOT
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.scenario.loader import scenario_from_data
from hastar_cli.sweep.identity import RECORD_NAME, sweep_identity, what_changed
from hastar_cli.sweep.runner import CSV_NAME, pose_key, resolve_definition

runner = CliRunner()
GRID = ["--x", "14:22:3", "--y", "6:8.75:2", "--psi", "0.4"]


def small_data() -> dict:
    data = yaml.safe_load(PAPER.read_text())
    del data["sweep"]
    data["planner"]["max_expansions"] = 150
    data["planner"]["time_limit"] = 600.0
    return data


def write(path: Path, data: dict) -> Path:
    path.write_text(yaml.safe_dump(data))
    return path


def sweep(scenario: Path, out: Path, *extra: str):
    return runner.invoke(
        app, ["sweep", str(scenario), *GRID, "--out", str(out), "-j", "1", "--no-render", "-q", *extra]
    )


def rows(out: Path) -> list[dict]:
    with open(out / CSV_NAME, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture
def started(tmp_path):
    """A sweep of 6 poses stopped after 2 (``--limit 2``), and its scenario file."""
    scen = write(tmp_path / "lot.yaml", small_data())
    out = tmp_path / "out"
    r = sweep(scen, out, "--limit", "2")
    assert r.exit_code == 0, r.output
    assert len(rows(out)) == 2 and (out / RECORD_NAME).is_file()
    return scen, out


def refused(r, out: Path, before: bytes, *phrases: str) -> None:
    assert r.exit_code == 2, r.output
    assert r.stdout == "" and r.stderr.count("\n") == 1, r.stderr
    line = r.stderr.strip()
    assert line.startswith(f"{out / CSV_NAME}: cannot resume: "), line
    assert "--overwrite" in line
    for p in phrases:
        assert p in line, line
    assert (out / CSV_NAME).read_bytes() == before  # the finished rows, untouched


@pytest.mark.slow
def test_the_goal_moved_a_quarter_metre(started):
    scen, out = started
    data = small_data()
    data["goal"]["x"] += 0.25
    write(scen, data)
    before = (out / CSV_NAME).read_bytes()
    r = sweep(scen, out, "--resume")
    old_x = small_data()["goal"]["x"]
    refused(r, out, before, "the goal moved 0.25 m", f"x {old_x:g} -> {old_x + 0.25:g}", "since this sweep started")
    # Starting over as the message says works (the old sweep's summary goes with its rows), and then
    # resuming the new sweep is accepted.
    (out / "sweep_summary.json").write_text("{}")  # as an interrupted run would have left it
    r = runner.invoke(
        app,
        ["sweep", str(scen), *GRID, "--out", str(out), "-j", "1", "-q", "--overwrite", "--limit", "1"],
        catch_exceptions=False,
    )
    assert r.exit_code == 0, r.output
    assert len(rows(out)) == 1
    assert json.loads((out / "sweep_summary.json").read_text())["finished"] == 1
    r = sweep(scen, out, "--resume")
    assert r.exit_code == 0, r.output
    assert len(rows(out)) == 6


@pytest.mark.parametrize(
    "edit, phrase",
    [
        (lambda d: d["goal"].update(psi=d["goal"]["psi"] + 1e-9), "the goal turned"),
        (lambda d: d["planner"].update(speed=2.0), "planner.speed changed"),
        (lambda d: d["vehicle"].update(width=d["vehicle"]["width"] + 0.01), "vehicle.width changed"),
        (lambda d: d["map"]["obstacles"].pop(), "the obstacles changed"),
        (lambda d: d["map"].update(resolution=0.1), "map.resolution changed"),
    ],
    ids=["goal heading", "speed", "vehicle", "obstacle removed", "resolution"],
)
def test_any_change_to_the_scenario_as_used_is_refused(started, edit, phrase):
    scen, out = started
    data = small_data()
    edit(data)
    write(scen, data)
    before = (out / CSV_NAME).read_bytes()
    refused(sweep(scen, out, "--resume"), out, before, phrase)


def test_other_poses_are_refused(started):
    scen, out = started
    before = (out / CSV_NAME).read_bytes()
    r = runner.invoke(
        app,
        [
            "sweep",
            str(scen),
            "--x",
            "14:22:4",
            "--y",
            "6:8.75:2",
            "--psi",
            "0.4",
            "--out",
            str(out),
            "-q",
            "--no-render",
            "-j",
            "1",
            "--resume",
        ],
    )
    refused(r, out, before, "the start poses changed (x 14.0:22.0:3 -> 14.0:22.0:4)")


def test_what_does_not_define_the_sweep_may_change(started):
    # The name and the start pose (replaced by every swept pose) do not change what a row means.
    scen, out = started
    data = small_data()
    data["name"] = "renamed"
    data["start"]["x"] += 1.0
    write(scen, data)
    r = sweep(scen, out, "--resume")
    assert r.exit_code == 0, r.output
    assert len(rows(out)) == 6


def test_rows_no_record_vouches_for_are_refused(started):
    # An older hastar's sweep, or a crash between dropping the old record and writing the new one.
    scen, out = started
    (out / RECORD_NAME).unlink()
    before = (out / CSV_NAME).read_bytes()
    refused(sweep(scen, out, "--resume"), out, before, f"no {RECORD_NAME} says what scenario and poses")


def test_a_damaged_record_is_refused(started):
    scen, out = started
    (out / RECORD_NAME).write_text("{not json")
    before = (out / CSV_NAME).read_bytes()
    r = sweep(scen, out, "--resume")
    assert r.exit_code == 2 and r.stderr.count("\n") == 1 and "unreadable" in r.stderr, r.stderr
    assert (out / CSV_NAME).read_bytes() == before


@pytest.mark.slow
def test_a_fifo_in_place_of_sweep_csv_is_refused_without_blocking(tmp_path):
    scen = write(tmp_path / "lot.yaml", small_data())
    out = tmp_path / "out"
    out.mkdir()
    os.mkfifo(out / CSV_NAME)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    for extra in ([], ["--resume"], ["--overwrite"]):
        proc = subprocess.run(
            [sys.executable, "-m", "hastar_cli.cli.app", "sweep", str(scen), *GRID, "--out", str(out), "-q", *extra],
            capture_output=True,
            text=True,
            env=env,
            timeout=120,  # a hang guard, not a timing assertion
        )
        assert proc.returncode == 2, proc.stderr
        assert proc.stderr == f"{out / CSV_NAME}: is not a regular file; move it or choose another --out\n"


SMALL = scenario_from_data(small_data(), "small")
DEFINITION = resolve_definition(SMALL, x="14:22:3", y="6:8.75:2", psi="0.4")
KEYS = [pose_key(*p) for p in DEFINITION.poses()]
BASE = sweep_identity(SMALL, DEFINITION.as_dict(), KEYS)


@pytest.mark.slow
@given(
    field=st.sampled_from([("goal", "x"), ("goal", "y"), ("goal", "psi"), ("planner", "speed"), ("vehicle", "length")]),
    delta=st.one_of(st.floats(1e-12, 1.0), st.floats(-1.0, -1e-12)),
)
def test_every_change_of_a_defining_number_is_seen(field, delta):
    data = copy.deepcopy(small_data())
    section, key = field
    value = data[section][key] + delta
    if value == data[section][key]:
        return  # the delta vanished in rounding: the same scenario
    data[section][key] = value
    try:
        changed = scenario_from_data(data, "edited")
    except Exception:
        return
    change = what_changed(BASE, sweep_identity(changed, DEFINITION.as_dict(), KEYS))
    assert change is not None
    assert ("goal" in change) if section == "goal" else f"{section}.{key} changed" in change
    assert what_changed(BASE, sweep_identity(SMALL, DEFINITION.as_dict(), KEYS)) is None

"""`hastar plan` / `hastar verify` / `hastar render` with a trajectory section, end to end."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from conftest import PAPER, ROOT
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.io.folders import csv_text, parse_csv_table
from hastar_cli.trajectory import TRAJECTORY_HEADER

runner = CliRunner()


def scenario_file(tmp_path, **trajectory):
    doc = yaml.safe_load(PAPER.read_text())
    doc["trajectory"] = trajectory
    f = tmp_path / "paper_traj.yaml"
    f.write_text(yaml.safe_dump(doc))
    return f


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("traj")
    sc = scenario_file(tmp, max_speed=2.5, max_acceleration=1.0, max_steering_rate=0.5)
    out = tmp / "out"
    res = runner.invoke(app, ["plan", str(sc), "--out", str(out), "--no-render"])
    assert res.exit_code == 0, res.output
    return sc, out, res.output


def test_plan_writes_the_trajectory_and_keeps_the_paper_path(planned):
    sc, out, output = planned
    assert "trajectory: " in output and "verified" in output
    assert (out / "trajectory.csv").read_text().splitlines()[0] == ",".join(TRAJECTORY_HEADER)
    # the paper's path and steering history are exactly the golden ones
    assert (out / "path.csv").read_bytes() == (ROOT / "tests/golden/paper_path.csv").read_bytes()
    assert (out / "steering.csv").read_bytes() == (ROOT / "tests/golden/paper_steering.csv").read_bytes()
    s = json.loads((out / "summary.json").read_text())["trajectory"]
    assert s["verified"] is True
    assert s["max_abs_steering_rate"] <= 0.5 and s["max_abs_acceleration"] <= 1.0
    assert s["duration_s"] > 0 and s["min_clearance_m"] > 0
    rows = parse_csv_table((out / "trajectory.csv").read_text(), TRAJECTORY_HEADER)
    assert abs(rows[-1, 0] - s["duration_s"]) < 1e-6


def test_without_a_trajectory_section_no_trajectory(tmp_path):
    out = tmp_path / "out"
    res = runner.invoke(app, ["plan", str(PAPER), "--out", str(out), "--no-render"])
    assert res.exit_code == 0
    assert not (out / "trajectory.csv").exists()
    assert "trajectory" not in json.loads((out / "summary.json").read_text())


def test_verify_recognises_a_trajectory_csv(planned):
    sc, out, _ = planned
    res = runner.invoke(app, ["verify", str(sc), str(out / "trajectory.csv")])
    assert res.exit_code == 0, res.output
    assert "PASS  steering_rate" in res.output and res.output.strip().endswith("verified")


def test_verify_names_the_row_of_a_limit_broken_by_a_little(planned, tmp_path):
    sc, out, _ = planned
    rows = parse_csv_table((out / "trajectory.csv").read_text(), TRAJECTORY_HEADER)
    i = int(np.argmax(np.abs(rows[:, 4])))  # the fastest row, now 0.5 % over the 2.5 m/s limit
    rows[i, 4] = np.sign(rows[i, 4]) * 2.5 * 1.005
    bad = tmp_path / "bad.csv"
    bad.write_text(csv_text(TRAJECTORY_HEADER, rows, int_cols=(8,)))
    res = runner.invoke(app, ["verify", str(sc), str(bad)])
    assert res.exit_code == 1
    line = next(ln for ln in res.output.splitlines() if ln.startswith("FAIL  speed"))
    assert f"row {i}:" in line and "above the limit 2.5" in line


@pytest.mark.parametrize(
    "trajectory, field",
    [
        ({"max_speed": -1.0}, "trajectory.max_speed"),
        ({"max_steering_rate": "fast"}, "trajectory.max_steering_rate"),
        ({"stop_at_gear_change": False}, "trajectory.stop_at_gear_change"),
        ({"max_sped": 2.0}, "trajectory.max_sped"),
        ({"max_jerk": 0}, "trajectory.max_jerk"),
    ],
)
def test_a_bad_trajectory_section_is_one_line_exit_2(tmp_path, trajectory, field):
    sc = scenario_file(tmp_path, **trajectory)
    res = runner.invoke(app, ["plan", str(sc), "--out", str(tmp_path / "o"), "--no-render"])
    assert res.exit_code == 2
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{sc}: {field}:"), res.output


def test_templates_and_tpcap_import_turn_it_on(tmp_path):
    f = tmp_path / "t.yaml"
    assert runner.invoke(app, ["new", "perpendicular", "-o", str(f)]).exit_code == 0
    assert yaml.safe_load(f.read_text())["trajectory"] == {
        "max_speed": 2.5,
        "max_acceleration": 1.0,
        "max_steering_rate": 0.5,
    }
    assert yaml.safe_load((ROOT / "scenarios/tpcap/case1.yaml").read_text())["trajectory"]["max_steering_rate"] == 0.5


@pytest.mark.slow
def test_render_draws_trajectory_png_and_times_the_gif_by_the_trajectory(planned):
    from hastar_cli.render.figures import Scene, load_plan

    sc, out, _ = planned
    res = runner.invoke(app, ["render", str(out), "--frames", "4", "--dpi", "30", "--quiet"])
    assert res.exit_code == 0, res.output
    png = (out / "trajectory.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    saved = load_plan(out)
    assert saved.trajectory is not None
    assert Scene(saved).duration() == pytest.approx(saved.trajectory[-1, 0])  # not the path's 12.7 s
    assert "trajectory.png" in json.loads((out / "manifest.json").read_text())["files"]

"""``hastar verify`` of pose-only CSVs (``x,y,psi`` + optional ``t``, ``v`` or ``direction``, ``delta``), as
ROS / MATLAB planners export them: direction inferred from the motion."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PAPER
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.io.path_csv import read_path_rows
from hastar_cli.planning.planner import plan
from hastar_cli.scenario.loader import load_scenario


@pytest.fixture(scope="module")
def paper_rows():
    r = plan(load_scenario(PAPER))
    assert r.success
    return r.path


def _csv(header: list[str], rows: np.ndarray) -> str:
    return ",".join(header) + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n"


COLUMNS = {"t": 0, "x": 1, "y": 2, "psi": 3, "v": 4, "delta": 5}


@pytest.mark.parametrize(
    "header",
    [
        ["x", "y", "psi"],
        ["t", "x", "y", "psi"],
        ["x", "y", "psi", "v"],
        ["psi", "y", "x", "t", "direction"],
        ["x", "y", "psi", "delta"],
    ],
    ids=lambda h: ",".join(h),
)
def test_the_paper_path_as_poses_only_verifies(paper_rows, header, tmp_path):
    rows = paper_rows.copy()
    cols = []
    for h in header:
        cols.append(np.sign(rows[:, 4]) if h == "direction" else rows[:, COLUMNS[h]])
    f = tmp_path / "poses.csv"
    f.write_text(_csv(header, np.column_stack(cols)))
    r = CliRunner().invoke(app, ["verify", str(PAPER), str(f)])
    assert r.exit_code == 0, r.stdout + r.stderr
    assert r.stdout.rstrip().endswith("verified")
    assert "PASS  direction    reverse only" in r.stdout


def test_pose_only_forward_motion_in_a_reverse_only_lot_fails_direction(paper_rows, tmp_path):
    """The same poses driven the other way round (rows reversed, headings kept): forward motion."""
    rows = paper_rows[::-1].copy()
    f = tmp_path / "fwd.csv"
    f.write_text(_csv(["x", "y", "psi"], rows[:, 1:4]))
    r = CliRunner().invoke(app, ["verify", str(PAPER), str(f)])
    assert r.exit_code == 1
    assert "FAIL  direction    motion against the allowed direction (reverse only)" in r.stdout


def test_a_direction_column_that_contradicts_the_motion_fails(paper_rows, tmp_path):
    rows = paper_rows.copy()
    f = tmp_path / "dir.csv"
    f.write_text(_csv(["x", "y", "psi", "direction"], np.column_stack([rows[:, 1:4], np.ones(len(rows))])))
    r = CliRunner().invoke(app, ["verify", str(PAPER), str(f)])
    assert r.exit_code == 1 and "FAIL  direction" in r.stdout


def test_reading_pose_only_rows():
    rows = read_path_rows("x,y,psi\n0,0,0\n1,0,0\n")
    assert rows.shape == (2, 6)
    assert rows[:, 0].tolist() == [0.0, 1.0] and np.isnan(rows[:, 4:]).all()
    rows = read_path_rows("t,x,y,psi,direction\n0,0,0,0,-1\n1,-1,0,0,0\n")
    assert rows[0, 4] == -1.0 and np.isnan(rows[1, 4])
    with pytest.raises(ValueError, match="column direction: 2 is not 1"):
        read_path_rows("x,y,psi,direction\n0,0,0,2\n")
    with pytest.raises(ValueError, match="missing column"):
        read_path_rows("x,y\n0,0\n")

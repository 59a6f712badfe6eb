"""Hostile and broken scenario files: exit 2, one clear line naming the file and the field, nothing else.

The corpus is ``tests/corpus/bad/`` (made by ``tests/corpus/make_corpus.py``);
``tests/corpus/expected.yaml`` maps each file to the field hastar must name and
a substring of its message.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.errors import ScenarioError
from hastar_cli.scenario.loader import MAX_FILE_BYTES, parse_scenario

CORPUS = Path(__file__).resolve().parents[1] / "corpus"
BAD = CORPUS / "bad"
EXPECTED = yaml.safe_load((CORPUS / "expected.yaml").read_text())
REPO = Path(__file__).resolve().parents[2]


def test_corpus_is_complete():
    assert len(EXPECTED) >= 30
    assert sorted(p.name for p in BAD.iterdir()) == sorted(EXPECTED)


def run_plan(path: Path, tmp_path: Path):
    out = tmp_path / "out"
    r = CliRunner().invoke(app, ["plan", str(path), "--out", str(out), "--no-render"])
    return r, out


def assert_one_line(r, path: Path, field: str, message: str, out: Path | None = None):
    assert r.exit_code == 2, (r.exit_code, r.stdout, r.stderr, r.exception)
    assert "Traceback" not in r.stdout + r.stderr
    assert r.stdout == ""
    assert r.stderr.endswith("\n") and r.stderr.count("\n") == 1, r.stderr
    prefix = f"{path}: {field}: " if field else f"{path}: "
    assert r.stderr.startswith(prefix), r.stderr
    assert message in r.stderr, r.stderr
    if out is not None:
        assert not out.exists()  # nothing written for invalid input


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bad_file_exits_2_with_one_line(name, tmp_path):
    want = EXPECTED[name]
    path = BAD / name
    r, out = run_plan(path, tmp_path)
    assert_one_line(r, path, want["field"], want["message"], out)


def test_python_tags_never_run_code(tmp_path):
    marker = Path("/tmp/hastar_owned")
    marker.unlink(missing_ok=True)
    r, _ = run_plan(BAD / "python_object_tag.yaml", tmp_path)
    assert r.exit_code == 2 and not marker.exists()


def test_billion_laughs_is_refused_in_bounded_memory():
    text = (BAD / "billion_laughs.yaml").read_text()
    tracemalloc.start()
    try:
        with pytest.raises(ScenarioError, match="expands to more than"):
            parse_scenario(text, "bomb.yaml")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    # The document would expand to 1e9 strings (tens of GB); refusing it costs the event scan only.
    assert peak < 5 * 1024 * 1024


def test_deep_nesting_is_refused_in_bounded_memory():
    text = (BAD / "deeply_nested_100000.yaml").read_text()
    tracemalloc.start()
    try:
        with pytest.raises(ScenarioError, match="nesting deeper than 64"):
            parse_scenario(text, "deep.yaml")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 5 * 1024 * 1024


def _limit_memory():  # runs in the child: 2 GB of address space, far below what the bomb would take
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))


@pytest.mark.slow
@pytest.mark.parametrize(
    "name",
    [
        "billion_laughs.yaml",
        "deeply_nested_100000.yaml",
        "python_object_tag.yaml",
        "non_utf8.yaml",
        "a_directory.yaml",
        "goal_in_collision.yaml",
    ],
)
def test_bad_file_through_the_real_entry_point(name):
    # A separate process: the console-script path (hastar_cli.cli.app:main), real stderr, memory capped,
    # and a timeout as a hang guard (each of these finishes in well under a second).
    want = EXPECTED[name]
    path = BAD / name
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    env.pop("HASTAR_DEBUG", None)
    r = subprocess.run(
        [
            sys.executable,
            "-c",
            "from hastar_cli.cli.app import main; main()",
            "plan",
            str(path),
            "--no-render",
            "--out",
            os.devnull + "/never",
        ],
        capture_output=True,
        text=True,
        timeout=60,
        env=env,
        preexec_fn=_limit_memory,
        cwd=REPO,
    )
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert r.stdout == ""
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr
    assert lines[0].startswith(f"{path}: {want['field']}: " if want["field"] else f"{path}: ")
    assert want["message"] in lines[0]


# ------------------------------------------------------------- files made at test time


def test_file_too_large(tmp_path):
    path = tmp_path / "huge.yaml"
    path.write_bytes(b"# " + b"x" * MAX_FILE_BYTES + b"\n")
    r, out = run_plan(path, tmp_path)
    assert_one_line(r, path, "", "larger than 1 MB; refusing to parse", out)


def test_endless_device_is_refused_unread(tmp_path):
    r, out = run_plan(Path("/dev/zero"), tmp_path)
    assert_one_line(r, Path("/dev/zero"), "", "is a device, not a regular file", out)


def test_missing_file(tmp_path):
    path = tmp_path / "nope.yaml"
    r, out = run_plan(path, tmp_path)
    assert_one_line(r, path, "", "no such file", out)


def test_symlink_loop(tmp_path):
    path = tmp_path / "loop.yaml"
    path.symlink_to(path)
    r, out = run_plan(path, tmp_path)
    assert_one_line(r, path, "", "cannot read: Too many levels of symbolic links", out)


def test_unreadable_file(tmp_path):
    path = tmp_path / "secret.yaml"
    shutil.copy(BAD / "missing_goal.yaml", path)
    path.chmod(0)
    try:
        try:
            path.read_bytes()
        except PermissionError:
            pass
        else:
            pytest.skip("permission bits do not stop this user (root): cannot test an unreadable file")
        r, out = run_plan(path, tmp_path)
        assert_one_line(r, path, "", "permission denied", out)
    finally:
        path.chmod(0o644)


def test_bad_file_in_verify_too(tmp_path):
    csv = tmp_path / "p.csv"
    csv.write_text("t,x,y,psi,v,delta\n0,3,3,0,1,0\n")
    path = BAD / "unknown_key_wheelbse.yaml"
    r = CliRunner().invoke(app, ["verify", str(path), str(csv)])
    assert_one_line(r, path, "vehicle.wheelbse", "unknown key")


@pytest.mark.parametrize("lot", ["paper", "building"])
def test_the_size_limits_measure_the_real_work(monkeypatch, lot):
    # estimate_work (behind the "would need" refusals) must count what build_world really does: on the windows
    # build_occupancy asks for, each edge measured on its bounding box grown by the cap (one cell more each
    # way) and crossing-tested on the rows between its ends, across the window (polygon_window_distances).
    import math

    import hastar_cli.planning.occupancy as occupancy
    from hastar_cli.planning.planner import build_world
    from hastar_cli.scenario.loader import load_scenario, scenario_from_data
    from hastar_cli.scenario.spec import estimate_work

    done = {"edges": 0, "all_pairs": 0}
    real = occupancy.polygon_windows

    def counting(grid, polygons, cap):
        windows = real(grid, polygons, cap)
        res = grid.resolution
        for poly, iy0, iy1, ix0, ix1 in windows:
            a, b = poly, np.roll(poly, -1, axis=0)
            lo, hi = np.minimum(a, b), np.maximum(a, b)
            c0 = np.clip(np.floor((lo[:, 0] - cap) / res) - 1 - ix0, 0, ix1 - ix0)
            c1 = np.clip(np.ceil((hi[:, 0] + cap) / res) + 1 - ix0, 0, ix1 - ix0)
            r0 = np.clip(np.floor((lo[:, 1] - cap) / res) - 1 - iy0, 0, iy1 - iy0)
            r1 = np.clip(np.ceil((hi[:, 1] + cap) / res) + 1 - iy0, 0, iy1 - iy0)
            s0 = np.clip(np.floor(lo[:, 1] / res) - 1 - iy0, 0, iy1 - iy0)
            s1 = np.clip(np.ceil(hi[:, 1] / res) + 1 - iy0, 0, iy1 - iy0)
            done["edges"] += int(((r1 - r0) * (c1 - c0)).sum() + ((s1 - s0) * (ix1 - ix0)).sum())
            done["all_pairs"] += (iy1 - iy0) * (ix1 - ix0) * len(poly)
        return windows

    monkeypatch.setattr(occupancy, "polygon_windows", counting)
    if lot == "paper":
        sc = load_scenario(REPO / "scenarios" / "paper_reverse_parking.yaml")
    else:  # a 40 x 30 m building of 400 vertices on a 0.05 m map: once refused, counted as every edge x its window
        ring = [
            [40 + 20 * math.cos(2 * math.pi * i / 400), 30 + 15 * math.sin(2 * math.pi * i / 400)] for i in range(400)
        ]
        sc = scenario_from_data(
            {
                "map": {"bounds": [0, 0, 80, 60], "resolution": 0.05, "obstacles": [ring]},
                "start": {"x": 5, "y": 5, "psi": 0},
                "goal": {"x": 75, "y": 5, "psi": 0},
            }
        )
    points, work = estimate_work(sc)
    world = build_world(sc)
    if lot == "paper":
        assert points == len(world.primitives.all_points) == 19_700
    assert done["edges"] <= work <= 1.5 * done["edges"]  # an upper bound, and a close one
    if lot == "building":
        assert work < done["all_pairs"] / 20 and work < 2e7  # far below the limit (2e8) it used to exceed


@pytest.mark.slow
def test_a_polygon_with_many_vertices_is_checked_in_bounded_memory():
    # 20 000 vertices (a 600 kB file): an all-pairs collinearity check would allocate 3.2 GB per temporary.
    import math

    from hastar_cli.scenario.loader import scenario_from_data

    n = 20_000
    ring = [[50 + 40 * math.cos(2 * math.pi * i / n), 50 + 40 * math.sin(2 * math.pi * i / n)] for i in range(n)]
    assert len(str(ring)) < MAX_FILE_BYTES
    data = {
        "map": {"bounds": [0, 0, 100, 100], "resolution": 1.0, "obstacles": [ring]},
        "start": {"x": 3, "y": 3, "psi": 0},
        "goal": {"x": 95, "y": 5, "psi": 0},
    }
    tracemalloc.start()
    try:
        sc = scenario_from_data(data, "ring.yaml")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert len(sc.map.polygons()[0]) == n
    assert peak < 100 * 1024 * 1024

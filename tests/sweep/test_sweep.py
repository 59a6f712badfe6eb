"""`hastar sweep`: pose definitions, the append-only CSV and resume, serial = parallel = Dask, the CLI.

The sweep scenario is the paper's lot with ``max_expansions: 150`` (and a generous
``time_limit``, so no result depends on the machine's speed).  Its 6-pose grid
``--x 14:22:3 --y 6:8.75:2 --psi 0.4`` gives every planner outcome quickly:

    pose   x     y     status          why
    0      14    6     no_path         reversing west from there hits the stall row at once
    1      14    8.75  no_path         150 expansions are not enough (start left of the stall)
    2      18    6     invalid_start   the body overlaps the parked car at x 16.35
    3      18    8.75  success
    4      22    6     invalid_start
    5      22    8.75  no_path         needs more than 150 expansions
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import multiprocessing
import os
import re
import subprocess
import sys

import numpy as np
import pytest
import yaml
from conftest import PAPER
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.io.folders import fmt
from hastar_cli.planning.planner import plan
from hastar_cli.scenario.loader import load_scenario, scenario_from_data
from hastar_cli.scenario.spec import AxisRange, parse_axis
from hastar_cli.sweep.runner import (
    CSV_NAME,
    HEADER,
    REQUIRED_HEADER,
    STATUSES,
    SweepError,
    pose_key,
    pose_scenario,
    resolve_definition,
    run_pose,
    run_sweep,
    summarise,
)

runner = CliRunner()
GRID = {"x": "14:22:3", "y": "6:8.75:2", "psi": "0.4"}
EXPECTED = ["no_path", "no_path", "invalid_start", "success", "invalid_start", "no_path"]


def small_data() -> dict:
    data = yaml.safe_load(PAPER.read_text())
    del data["sweep"]  # the tests say which poses they sweep
    data["planner"]["max_expansions"] = 150
    data["planner"]["time_limit"] = 600.0
    return data


@pytest.fixture(scope="module")
def small():
    return scenario_from_data(small_data(), "small")


@pytest.fixture
def small_yaml(tmp_path):
    p = tmp_path / "small.yaml"
    p.write_text(yaml.safe_dump(small_data()))
    return p


def read_rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def without_timing(text: str) -> list[list[str]]:
    rows = list(csv.reader(io.StringIO(text)))
    i = rows[0].index("planning_time_s")
    return [r[:i] + r[i + 1 :] for r in rows]


def sweep(small, out, **kw):
    return run_sweep(small, resolve_definition(small, **GRID), out, **kw)


# ----------------------------------------------------------------------------- definitions


def test_axis_forms():
    assert parse_axis("16:26:11") == AxisRange(start=16.0, stop=26.0, count=11)
    assert parse_axis([16, 26, 11]) == AxisRange(start=16.0, stop=26.0, count=11)
    assert parse_axis("-0.3:0.3") == AxisRange(start=-0.3, stop=0.3, count=None)
    assert parse_axis(2.5) == AxisRange(start=2.5, stop=2.5, count=1)
    assert parse_axis("2.5").fixed


@pytest.mark.parametrize("bad", ["a:1:3", "1:2:x", "2:1:3", "1:2:1", "1:2:3:4", "", "nan:1:3", "1:2:2.5", True])
def test_axis_rejects(bad):
    with pytest.raises(ValueError):
        parse_axis(bad)


@given(st.floats(-50, 50), st.floats(0.01, 50), st.integers(2, 1000))
def test_axis_text_round_trips(start, width, count):
    a = parse_axis([start, start + width, count])
    assert parse_axis(a.text()) == a
    fixed = parse_axis(start)
    assert parse_axis(fixed.text()) == fixed and fixed.fixed


def test_grid_poses_order_and_omitted_axis(small):
    d = resolve_definition(small, x="14:22:3", psi="-0.2:0.2:2")
    poses = d.poses()
    assert d.mode == "grid" and d.size == 6 and poses.shape == (6, 3)
    assert np.all(poses[:, 1] == small.start.y)  # y omitted: the scenario's start
    np.testing.assert_array_equal(poses[:, 0], [14, 14, 18, 18, 22, 22])  # x outermost
    np.testing.assert_array_equal(poses[:, 2], [-0.2, 0.2] * 3)  # psi innermost


def test_random_same_seed_same_poses(small):
    a = resolve_definition(small, x="14:27", y="6:11.5", psi="-0.4:0.4", samples=50, seed=7).poses()
    b = resolve_definition(small, x="14:27:9", y="6:11.5", psi="-0.4:0.4", samples=50, seed=7).poses()
    c = resolve_definition(small, x="14:27", y="6:11.5", psi="-0.4:0.4", samples=50, seed=8).poses()
    np.testing.assert_array_equal(a, b)  # COUNT plays no part in the random form
    assert not np.array_equal(a, c)
    assert a.shape == (50, 3)
    assert (a[:, 0] >= 14).all() and (a[:, 0] < 27).all() and (a[:, 2] >= -0.4).all() and (a[:, 2] < 0.4).all()
    expect = np.random.default_rng(7)
    np.testing.assert_array_equal(a[:, 0], expect.uniform(14, 27, 50))


def test_scenario_sweep_section_and_overrides():
    data = small_data()
    data["sweep"] = {"x": "14:22:3", "y": [6, 8.75, 2], "psi": 0.4}
    sc = scenario_from_data(data, "s")
    d = resolve_definition(sc)
    assert (d.x.count, d.y.count, d.psi.fixed) == (3, 2, True)
    d2 = resolve_definition(sc, x="20")  # the command line wins, per axis
    assert d2.x.fixed and d2.x.start == 20.0 and d2.y.count == 2
    data["sweep"] = {"x": "14:27", "samples": 5, "seed": 3}
    d3 = resolve_definition(scenario_from_data(data, "s"))
    assert d3.mode == "random" and d3.size == 5 and d3.seed == 3


def test_paper_scenario_ships_a_driveway_sweep():
    d = resolve_definition(load_scenario(PAPER))
    assert d.mode == "grid" and d.size == 14 * 6 * 3 >= 200
    poses = d.poses()
    assert poses[:, 0].min() == 14 and poses[:, 0].max() == 27 and poses[:, 1].max() == 11.5


def test_sweep_section_in_yaml_text_is_a_range_not_base60(tmp_path):
    p = tmp_path / "lot.yaml"
    base = PAPER.read_text()
    base = base[: base.index("\nsweep:") + 1]  # the paper file has its own sweep section; keys must be unique
    p.write_text(base + "sweep:\n  x: 14:22:3\n  y: 6:11\n  samples: 4\n")
    sc = load_scenario(p)
    assert sc.sweep.x == AxisRange(start=14.0, stop=22.0, count=3)
    assert sc.sweep.y == AxisRange(start=6.0, stop=11.0, count=None)


@pytest.mark.parametrize(
    "kw, msg",
    [
        ({"x": "14:22"}, "--x: 14.0:22.0: a grid needs START:STOP:COUNT"),
        ({"x": "14:40:3"}, "--x: 14..40 leaves the map bounds (0..30)"),
        ({"seed": 3}, "--seed: is used only with --samples"),
        ({"samples": 3}, "--samples: every coordinate is fixed"),
        ({"x": "1:2:x"}, "--x: 1:2:x: COUNT must be a whole number"),
    ],
)
def test_definition_errors(small, kw, msg):
    with pytest.raises(SweepError, match="^" + re.escape(msg)):
        resolve_definition(small, **kw)


@pytest.mark.parametrize(
    "args, msg",
    [
        (["--x", "16:26"], "--x: 16.0:26.0: a grid needs START:STOP:COUNT"),
        (["--psi", "0.3:-0.3:7"], "--psi: 0.3:-0.3:7: STOP (-0.3) must be greater than START (0.3)"),
        (["--y", "6:8:1"], "--y: 6:8:1: COUNT must be at least 2"),
        (["--workers", "0"], "--workers: 0: must be at least 1"),
    ],
)
def test_cli_bad_definition_exits_2_with_one_line(small_yaml, tmp_path, args, msg):
    res = runner.invoke(app, ["sweep", str(small_yaml), "--out", str(tmp_path / "o"), "--quiet", *args])
    assert res.exit_code == 2
    assert res.stderr.count("\n") == 1 and res.stderr.startswith(msg), res.stderr
    assert not (tmp_path / "o" / CSV_NAME).exists()


# ----------------------------------------------------------------------------- one sweep


def test_rows_match_direct_plans(small, tmp_path):
    run = sweep(small, tmp_path, workers=1, save_paths=True)
    text = (tmp_path / CSV_NAME).read_text()
    lines = text.splitlines()
    assert lines[0] == ",".join(HEADER) and lines[0].startswith(",".join(REQUIRED_HEADER) + ",")
    rows = read_rows(tmp_path / CSV_NAME)
    assert len(rows) == 6 == len(run.rows)
    assert [r["status"] for r in rows] == EXPECTED
    assert all(r["status"] in STATUSES for r in rows)
    assert [int(r["pose_index"]) for r in rows] == list(range(6))
    for r in rows:
        x, y, psi = float(r["x0"]), float(r["y0"]), float(r["psi0"])
        sc = pose_scenario(small, x, y, psi)
        if r["status"] == "invalid_start":
            assert "is in collision" in r["reason"] and r["planning_time_s"] == ""
            continue
        direct = plan(sc)  # builds its own map: independent of the shared World
        assert direct.status == r["status"]
        assert int(r["expansions"]) == direct.expansions
        if r["status"] == "success":
            assert r["path_length_m"] == fmt(direct.path_length_m)
            assert int(r["actions"]) == direct.actions
            assert r["goal_position_error"] == fmt(direct.goal_position_error)
            assert r["goal_heading_error"] == fmt(direct.goal_heading_error)
            assert float(r["goal_position_error"]) <= small.planner.goal_tolerance.position
            saved = np.loadtxt(tmp_path / "paths" / f"pose_{int(r['pose_index']):06d}.csv", delimiter=",", skiprows=1)
            np.testing.assert_array_equal(saved, direct.path)
        else:
            assert r["path_length_m"] == "" and r["reason"]
    assert sorted(p.name for p in (tmp_path / "paths").iterdir()) == ["pose_000003.csv"]
    s = summarise(run)
    assert s["counts"] == {"success": 1, "no_path": 3, "verification_failed": 0, "invalid_start": 2, "error": 0}
    assert s["success_rate"] == round(1 / 6, 6) and s["success_rate_valid_starts"] == 0.25
    assert s["planning_time_s"]["count"] == 4 and s["path_length_m"]["count"] == 1


def test_summary_lists_obstacle_repairs(tmp_path):
    """A repaired (bow-tie) obstacle is named in sweep_summary.json as in a plan's summary.json."""
    data = small_data()
    data["map"]["obstacles"].append([[1, 17], [3, 18.5], [3, 17], [1, 18.5]])  # crosses itself
    sc = scenario_from_data(data, "bowtie")
    assert len(sc.map.repairs()) == 1
    run = run_sweep(sc, resolve_definition(sc, x="22", y="8.75", psi="0"), tmp_path)
    s = summarise(run)
    assert s["obstacle_repairs"] == sc.map.repairs()
    assert "not simple" in s["obstacle_repairs"][0]
    assert summarise(sweep(scenario_from_data(small_data(), "small"), tmp_path / "clean"))["obstacle_repairs"] == []


def broken_world_at_index_1(world, index, pose, keep_path):
    """Pose 1 gets a World without a collision checker: planning it raises inside run_pose."""
    if index == 1:
        world = dataclasses.replace(world, checker=None)
    return run_pose(world, index, pose, keep_path)


def test_exception_in_one_pose_is_an_error_row(small, tmp_path):
    run = sweep(small, tmp_path, task=broken_world_at_index_1)
    rows = read_rows(tmp_path / CSV_NAME)
    assert [r["status"] for r in rows] == [EXPECTED[0], "error", *EXPECTED[2:]]
    assert rows[1]["reason"].startswith("AttributeError: ") and rows[1]["expansions"] == ""
    assert summarise(run)["counts"]["error"] == 1


# ----------------------------------------------------------------------------- resume


def test_resume_after_limit_gives_each_pose_once(small, tmp_path):
    first = sweep(small, tmp_path, limit=2)
    assert first.planned_now == 2 and first.remaining == 4
    kept = (tmp_path / CSV_NAME).read_text().splitlines()
    assert len(kept) == 3
    with pytest.raises(SweepError, match="pass --resume"):
        sweep(small, tmp_path)
    second = sweep(small, tmp_path, resume=True)
    assert second.already_done == 2 and second.planned_now == 4 and second.remaining == 0
    final = (tmp_path / CSV_NAME).read_text().splitlines()
    assert final[:3] == kept  # finished rows are never rewritten differently
    rows = read_rows(tmp_path / CSV_NAME)
    keys = [pose_key(float(r["x0"]), float(r["y0"]), float(r["psi0"])) for r in rows]
    assert len(keys) == len(set(keys)) == 6
    assert [r["status"] for r in rows] == EXPECTED
    third = sweep(small, tmp_path, resume=True)  # nothing left: nothing planned, nothing duplicated
    assert third.planned_now == 0 and len(read_rows(tmp_path / CSV_NAME)) == 6
    fresh = tmp_path / "fresh"
    sweep(small, fresh)
    assert without_timing((fresh / CSV_NAME).read_text()) == without_timing("\n".join(final) + "\n")


def test_interrupt_keeps_finished_rows_and_resume_completes(small, tmp_path):
    seen = []

    def stop_after_two(res):
        seen.append(res)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep(small, tmp_path, on_result=stop_after_two)
    assert len(read_rows(tmp_path / CSV_NAME)) == 2
    sweep(small, tmp_path, resume=True)
    assert [r["status"] for r in read_rows(tmp_path / CSV_NAME)] == EXPECTED


def test_resume_repairs_a_half_written_last_line(small, tmp_path):
    sweep(small, tmp_path, limit=3)
    path = tmp_path / CSV_NAME
    whole = path.read_text()
    third = whole.splitlines()[3]
    path.write_text("\n".join(whole.splitlines()[:3]) + "\n" + third[: len(third) // 2])  # killed mid-row
    run = sweep(small, tmp_path, resume=True)
    assert run.repaired and run.already_done == 2 and run.planned_now == 4
    assert [r["status"] for r in read_rows(path)] == EXPECTED
    assert path.read_text().splitlines()[:3] == whole.splitlines()[:3]


def test_resume_refuses_a_foreign_csv(small, tmp_path):
    (tmp_path / CSV_NAME).write_text("a,b,c\n1,2,3\n")
    with pytest.raises(SweepError, match="not a hastar sweep.csv"):
        sweep(small, tmp_path, resume=True)


def test_two_sweeps_cannot_share_a_csv(tmp_path):
    from hastar_cli.sweep.runner import SweepLog

    first = SweepLog(tmp_path / CSV_NAME)
    try:
        with pytest.raises(SweepError, match="another hastar sweep is writing"):
            SweepLog(tmp_path / CSV_NAME, resume=True)
    finally:
        first.close()
    SweepLog(tmp_path / CSV_NAME, resume=True).close()  # free again once the first is closed


# ----------------------------------------------------------------------------- parallel and Dask


@pytest.mark.slow
def test_parallel_equals_serial(small, tmp_path):
    sweep(small, tmp_path / "serial", workers=1, save_paths=True)
    run = sweep(small, tmp_path / "par", workers=2, save_paths=True)
    assert run.workers == 2
    a = (tmp_path / "serial" / CSV_NAME).read_text()
    b = (tmp_path / "par" / CSV_NAME).read_text()
    assert without_timing(a) == without_timing(b)
    for p in (tmp_path / "serial" / "paths").iterdir():
        assert (tmp_path / "par" / "paths" / p.name).read_bytes() == p.read_bytes()


def die_at_index_1(world, index, pose, keep_path):
    """A pose task whose worker process dies (as on a segfault or the OOM killer)."""
    if index == 1:
        os._exit(13)
    return run_pose(world, index, pose, keep_path)


@pytest.mark.slow
def test_dead_worker_is_an_error_row_not_a_hang(small, tmp_path):
    run = sweep(small, tmp_path, workers=2, task=die_at_index_1)
    rows = read_rows(tmp_path / CSV_NAME)
    assert [r["status"] for r in rows] == [EXPECTED[0], "error", *EXPECTED[2:]]
    assert "worker process died" in rows[1]["reason"]
    assert run.remaining == 0
    assert multiprocessing.active_children() == []


@pytest.mark.slow
def test_interrupt_with_workers_stops_the_pool(small, tmp_path):
    def stop(res):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep(small, tmp_path, workers=2, on_result=stop)
    assert multiprocessing.active_children() == []
    assert len(read_rows(tmp_path / CSV_NAME)) == 1


@pytest.mark.slow
def test_dask_local_cluster_same_statuses(small, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        first = sweep(small, tmp_path, scheduler=cluster.scheduler_address, limit=3)
        assert first.planned_now == 3
        sweep(small, tmp_path, scheduler=cluster.scheduler_address, resume=True)
    rows = read_rows(tmp_path / CSV_NAME)
    assert [r["status"] for r in rows] == EXPECTED
    serial = tmp_path / "serial"
    sweep(small, serial)
    assert without_timing((tmp_path / CSV_NAME).read_text()) == without_timing((serial / CSV_NAME).read_text())


@pytest.mark.slow
def test_unreachable_scheduler_is_one_line(small, tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr("hastar_cli.sweep.runner.SCHEDULER_TIMEOUT", 0.5)
    with pytest.raises(SweepError, match="^--scheduler: tcp://127.0.0.1:9: cannot connect"):
        sweep(small, tmp_path, scheduler="tcp://127.0.0.1:9")


# ----------------------------------------------------------------------------- CLI


@pytest.mark.slow
def test_cli_writes_csv_summary_and_picture(small_yaml, tmp_path):
    out = tmp_path / "o"
    args = [
        "sweep",
        str(small_yaml),
        "--x",
        "14:22:3",
        "--y",
        "6:8.75:2",
        "--psi",
        "0.4",
        "--workers",
        "1",
        "--out",
        str(out),
    ]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    assert "success rate" in res.stdout and "16.7% of finished poses, 25.0% of valid starts" in res.stdout
    s = json.loads((out / "sweep_summary.json").read_text())
    assert s["counts"]["success"] == 1 and s["poses"] == 6 and s["complete"] is True
    assert s["definition"] == {
        "mode": "grid",
        "x": "14.0:22.0:3",
        "y": "6.0:8.75:2",
        "psi": "0.4",
        "samples": None,
        "seed": None,
        "poses": 6,
    }
    import imageio.v3 as iio

    img = iio.imread(out / "sweep.png")
    assert img.ndim == 3 and img.shape[0] > 300 and img.shape[1] > 600
    # --quiet prints nothing; --resume of a finished sweep plans nothing and keeps the rows.
    res = runner.invoke(app, [*args, "--resume", "--quiet", "--no-render"])
    assert res.exit_code == 0 and res.stdout == ""
    assert len(read_rows(out / CSV_NAME)) == 6


@pytest.mark.slow
def test_cli_random_form_default_out_dir(small_yaml, tmp_path):
    args = [
        sys.executable,
        "-m",
        "hastar_cli.cli.app",
        "sweep",
        str(small_yaml),
        "--x",
        "17:19",
        "--y",
        "8.5:9",
        "--samples",
        "3",
        "--seed",
        "1",
        "--workers",
        "1",
        "--no-render",
        "--quiet",
    ]
    proc = subprocess.run(args, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    rows = read_rows(tmp_path / "outputs" / "paper_reverse_parking_sweep" / CSV_NAME)
    rng = np.random.default_rng(1)
    xs, ys = rng.uniform(17, 19, 3), rng.uniform(8.5, 9, 3)
    assert [(r["x0"], r["y0"], r["psi0"]) for r in rows] == [pose_key(x, y, 0.0) for x, y in zip(xs, ys)]


@pytest.mark.slow
def test_sweep_core_does_not_import_matplotlib():
    code = (
        "import sys, hastar_cli.sweep.runner, hastar_cli.cli.app; "
        "print(sorted(m for m in ('matplotlib', 'distributed', 'rich.progress') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "[]", out.stderr


def test_a_worker_exits_when_the_sweep_that_started_it_is_killed(tmp_path):
    """kill -9 of a sweep cannot tell its workers; each watches for its parent and exits once it is gone (they
    used to wait for work forever, ~60 MB each).  Here: a process starts a watcher child, then dies at once."""
    import subprocess
    import sys
    import time

    from hastar_cli.sweep import runner

    child = (
        "import os, sys; from hastar_cli.sweep.runner import _exit_with; "
        "print(os.getpid(), flush=True); _exit_with(int(sys.argv[1]))"
    )
    parent = (
        "import os, subprocess, sys, time; "
        f"c = subprocess.Popen([sys.executable, '-c', {child!r}, str(os.getpid())], stdout=subprocess.PIPE, text=True); "
        "pid = c.stdout.readline().strip(); time.sleep(1.0); "
        "print(pid, 'watching' if c.poll() is None else 'gone', flush=True); os._exit(0)"
    )
    out = subprocess.run([sys.executable, "-c", parent], capture_output=True, text=True, timeout=60)
    pid_text, state = out.stdout.split()
    assert state == "watching", out.stderr  # alive while its parent is
    pid = int(pid_text)

    def alive() -> bool:
        try:
            state = open(f"/proc/{pid}/status").read().split("State:")[1].split()[0]
        except (FileNotFoundError, IndexError):
            return False
        return state not in ("Z", "X")  # a zombie has exited (an init that does not reap keeps it listed)

    deadline = time.monotonic() + 20 * runner.PARENT_POLL_S + 10
    while alive() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not alive()

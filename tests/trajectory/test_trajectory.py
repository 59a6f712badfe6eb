"""Trajectories end to end: every limit at every row, the exact collision check (the project's and an
independent one), the paper scenario's steering rate, and broken trajectories that verify must reject."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import PAPER, exact_path_check
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import hastar_cli
from hastar_cli.planning.planner import directions_of
from hastar_cli.scenario.loader import parse_scenario
from hastar_cli.trajectory import Limits, build_trajectory, verify_trajectory

TPCAP = Limits(2.5, 1.0, 0.5)


def paper_with(limits: Limits | None = None, **start):
    doc = yaml.safe_load(PAPER.read_text())
    lim = limits or TPCAP
    doc["trajectory"] = {
        "max_speed": lim.max_speed,
        "max_acceleration": lim.max_acceleration,
        "max_steering_rate": lim.max_steering_rate,
    }
    doc["start"].update(start)
    return parse_scenario(yaml.safe_dump(doc), "paper.yaml")


def trajectory_of(sc, result, limits):
    p = sc.to_problem()
    tol = p.planner.goal_tolerance
    traj = build_trajectory(
        result.path,
        p.vehicle,
        list(p.polygons),
        p.bounds,
        limits,
        goal=p.goal.as_array(),
        goal_tolerance=(tol.position, tol.heading),
    )
    rep = verify_trajectory(
        traj.rows,
        p.vehicle,
        list(p.polygons),
        p.bounds,
        p.start.as_array(),
        p.goal.as_array(),
        (tol.position, tol.heading),
        directions_of(p.planner),
        limits,
    )
    return traj, rep


def assert_limits_by_hand(rows: np.ndarray, limits: Limits, max_steer: float) -> None:
    """Each limit at every row, computed here from the rows alone."""
    t, v, delta, gear = rows[:, 0], rows[:, 4], rows[:, 6], rows[:, 8]
    dt = np.diff(t)
    assert (dt > 0).all()
    assert v[0] == 0 and v[-1] == 0
    assert np.abs(v).max() <= limits.max_speed * (1 + 1e-9)
    assert np.abs(np.diff(v) / dt).max() <= limits.max_acceleration * (1 + 1e-9)
    assert np.abs(np.diff(delta) / dt).max() <= limits.max_steering_rate * (1 + 1e-9)
    assert np.abs(delta).max() <= max_steer + 1e-12
    shift = np.nonzero(gear[1:] != gear[:-1])[0]
    assert (v[shift] == 0).all() and (v[shift + 1] == 0).all()  # gear changes only at standstill
    assert (v * gear >= 0).all()


def independent_check(rows: np.ndarray, sc) -> float:
    """conftest's exact check (rectangles every 1/20 of a step, shapely, no hastar code) on the rows as a
    path: each moving step at its mean speed; steps that do not move (steering in place) dropped."""
    dt = np.diff(rows[:, 0])
    mean = 0.5 * (rows[:-1, 4] + rows[1:, 4])
    moving = mean != 0
    path = np.column_stack([rows[:-1, 0], rows[:-1, 1:4], mean, rows[:-1, 6]])[moving]
    # a path row's speed times dt is its arc: keep each moving step's own dt by re-timing
    path[:, 0] = np.concatenate([[0.0], np.cumsum(dt[moving])])[:-1]
    last = np.r_[path[-1, 0] + dt[moving][-1], rows[-1, 1:4], 0.0, rows[-1, 6]]
    return exact_path_check(np.vstack([path, last]), sc)


def test_paper_trajectory_verifies_and_never_exceeds_the_steering_rate(paper_result):
    sc = paper_with()
    traj, rep = trajectory_of(sc, paper_result, TPCAP)
    assert rep.passed, [(c.name, c.detail) for c in rep.failures()]
    assert_limits_by_hand(traj.rows, TPCAP, 0.75)
    rate = np.abs(np.diff(traj.rows[:, 6]) / np.diff(traj.rows[:, 0]))
    assert rate.max() <= 0.5 * (1 + 1e-9)
    assert traj.segments[0].smoothed  # the paper's one reverse segment is smoothed, not just slowed down
    # steering from -0.75 to 0.75 and back takes time at 0.5 rad/s: at least the total steering travel / rate
    travel = float(np.abs(np.diff(traj.rows[:, 6])).sum())
    assert traj.duration_s >= travel / 0.5 - 1e-9
    assert independent_check(traj.rows, sc) > 0


def test_trajectory_starts_at_start_and_ends_where_the_path_ends(paper_result):
    sc = paper_with()
    p = sc.to_problem()
    traj = build_trajectory(paper_result.path, p.vehicle, list(p.polygons), p.bounds, TPCAP)  # no goal: end kept
    assert np.allclose(traj.rows[0, 1:4], paper_result.path[0, 1:4], atol=1e-9)
    assert np.allclose(traj.rows[-1, 1:4], paper_result.path[-1, 1:4], atol=1e-6)


@pytest.mark.slow
@settings(max_examples=6, suppress_health_check=[HealthCheck.too_slow])
@given(
    x=st.floats(15.0, 26.0),
    y=st.floats(6.5, 11.0),
    psi=st.floats(-0.4, 0.4),
    vmax=st.floats(0.5, 3.0),
    amax=st.floats(0.3, 2.0),
    rate=st.floats(0.2, 1.0),
)
def test_random_solved_lots_every_limit_at_every_row(x, y, psi, vmax, amax, rate):
    limits = Limits(vmax, amax, rate)
    sc = paper_with(limits, x=x, y=y, psi=psi)
    try:
        result = hastar_cli.plan(sc)
    except hastar_cli.errors.PoseInCollision:
        return
    if not result.success:
        return
    traj, rep = trajectory_of(sc, result, limits)
    assert rep.passed, [(c.name, c.detail) for c in rep.failures()]
    assert_limits_by_hand(traj.rows, limits, 0.75)
    assert independent_check(traj.rows, sc) > 0


@pytest.fixture(scope="module")
def paper_traj(paper_result):
    sc = paper_with()
    traj, rep = trajectory_of(sc, paper_result, TPCAP)
    return sc, traj.rows


def _verify(sc, rows, limits=TPCAP):
    p = sc.to_problem()
    tol = p.planner.goal_tolerance
    return verify_trajectory(
        rows,
        p.vehicle,
        list(p.polygons),
        p.bounds,
        p.start.as_array(),
        p.goal.as_array(),
        (tol.position, tol.heading),
        directions_of(p.planner),
        limits,
    )


def test_a_little_too_fast_steering_fails_naming_the_row(paper_traj):
    sc, rows = paper_traj
    rate = np.diff(rows[:, 6]) / np.diff(rows[:, 0])
    i = int(np.argmax(np.abs(rate)))
    bad = rows.copy()
    bad[i + 1, 6] += 0.01 * rate[i] * (rows[i + 1, 0] - rows[i, 0])  # 1 % over the limit
    rep = _verify(sc, bad)
    c = rep.check("steering_rate")
    assert not c.passed and c.detail.startswith(f"row {i}:")


@pytest.mark.parametrize(
    "name, limits",
    [
        ("speed", lambda top: Limits(top["v"] * 0.999, 1.0, 0.5)),
        ("acceleration", lambda top: Limits(2.5, top["a"] * 0.999, 0.5)),
        ("steering_rate", lambda top: Limits(2.5, 1.0, top["rate"] * 0.999)),
    ],
)
def test_each_limit_broken_by_a_little_fails_naming_it(paper_traj, name, limits):
    sc, rows = paper_traj
    dt = np.diff(rows[:, 0])
    top = {
        "v": np.abs(rows[:, 4]).max(),
        "a": np.abs(np.diff(rows[:, 4]) / dt).max(),
        "rate": np.abs(np.diff(rows[:, 6]) / dt).max(),
    }
    rep = _verify(sc, rows, limits(top))
    assert [c.name for c in rep.failures()] == [name]
    assert rep.check(name).detail.startswith("row ")


def test_moving_at_a_gear_change_and_teleporting_rows_fail(paper_traj):
    sc, rows = paper_traj
    bad = rows.copy()
    bad[len(bad) // 2, 1] += 0.05  # a row moved sideways: the step no longer matches its speeds
    assert not _verify(sc, bad).check("motion").passed
    bad = rows.copy()
    bad[len(bad) // 2 :, 8] = 1  # the gear flips to forward while moving (and against the motion)
    rep = _verify(sc, bad)
    assert not rep.passed and {"gear_change", "speed"} & {c.name for c in rep.failures()}


def test_a_trajectory_through_an_obstacle_fails_collision_naming_the_row(paper_traj):
    sc, rows = paper_traj
    doc = yaml.safe_load(PAPER.read_text())
    mid = rows[len(rows) // 2]
    doc["map"]["obstacles"].append({"center": [float(mid[1]), float(mid[2])], "size": [0.3, 0.3], "heading": 0.0})
    rep = _verify(parse_scenario(yaml.safe_dump(doc), "x.yaml"), rows)
    c = rep.check("collision")
    assert not c.passed and c.detail.startswith("row ")


def test_far_from_the_origin_the_same_trajectory(paper_result):
    """TPCAP cases 13-15 sit near 1e10 m: the trajectory is built in a local frame."""
    doc = yaml.safe_load(PAPER.read_text())
    doc.pop("sweep", None)
    dx, dy = 4.5e9, -8.7e9

    def move(p):
        return [p[0] + dx, p[1] + dy]

    doc["map"]["bounds"] = [
        doc["map"]["bounds"][0] + dx,
        doc["map"]["bounds"][1] + dy,
        doc["map"]["bounds"][2] + dx,
        doc["map"]["bounds"][3] + dy,
    ]
    for ob in doc["map"]["obstacles"]:
        if isinstance(ob, dict):
            ob["center"] = move(ob["center"])
        else:
            ob[:] = [move(p) for p in ob]
    for k in ("start", "goal"):
        doc[k]["x"] += dx
        doc[k]["y"] += dy
    sc = parse_scenario(yaml.safe_dump(doc), "far.yaml")
    result = hastar_cli.plan(sc)
    assert result.success
    traj, rep = trajectory_of(sc, result, TPCAP)
    assert rep.passed, [(c.name, c.detail) for c in rep.failures()]
    near, _ = trajectory_of(paper_with(), paper_result, TPCAP)
    assert abs(traj.duration_s - near.duration_s) < 1e-3 * near.duration_s
    assert math.isfinite(rep.min_clearance)


def test_a_jerk_limit_holds_at_every_row_and_is_checked(paper_result):
    limits = Limits(2.5, 1.0, 0.5, max_jerk=2.0)
    traj, rep = trajectory_of(paper_with(), paper_result, limits)
    assert rep.passed, [(c.name, c.detail) for c in rep.failures()]
    rows = traj.rows
    dt = np.diff(rows[:, 0])
    acc = np.r_[0.0, np.diff(rows[:, 4]) / dt, 0.0]
    jerk = np.diff(acc) / (0.5 * (np.r_[0.0, dt] + np.r_[dt, 0.0]))
    assert np.abs(jerk).max() <= 2.0 * (1 + 1e-9)
    assert_limits_by_hand(rows, limits, 0.75)
    # the same rows against a jerk limit 1 % below their largest jerk: fails, naming the row
    tight = Limits(2.5, 1.0, 0.5, max_jerk=float(np.abs(jerk).max()) * 0.99)
    c = _verify(paper_with(), rows, tight).check("jerk")
    assert not c.passed and c.detail.startswith(f"row {int(np.argmax(np.abs(jerk) > tight.max_jerk * (1 + 1e-9)))}:")


def test_a_last_segment_that_cannot_keep_its_end_may_use_the_goal_tolerance():
    """TPCAP case 17: the last (full-lock) segment has no smooth version ending exactly where the path
    ends; within the goal tolerance it has one, and the trajectory still ends within the tolerance."""
    import os

    from conftest import ROOT

    from hastar_cli.scenario.loader import scenario_from_data
    from hastar_cli.scenario.tpcap import parse_tpcap, tpcap_scenario

    case = Path(os.environ.get("HASTAR_TPCAP_DIR", ROOT.parent / "shared/benchmarks/tpcap")) / "Case17.csv"
    if not case.is_file():
        pytest.skip(f"{case} not here (TPCAP cases 11-20 are not bundled)")
    sc = scenario_from_data(tpcap_scenario(parse_tpcap(case.read_text(), str(case)), "case17"), str(case))
    result = hastar_cli.plan(sc)
    assert result.success
    limits = sc.trajectory.limits()
    p = sc.to_problem()
    fixed = build_trajectory(result.path, p.vehicle, list(p.polygons), p.bounds, limits)
    traj, rep = trajectory_of(sc, result, limits)
    assert not fixed.segments[-1].smoothed and traj.segments[-1].smoothed
    assert rep.passed and rep.check("goal").passed
    assert traj.duration_s < fixed.duration_s


def test_smoothing_keeps_half_the_paths_clearance():
    """A 6.1 m slot beside a curb: the path keeps 26 mm; smoothing once took the body to 1 mm of a parked car.
    A smoothed piece now keeps at least half its segment's least clearance (at most 5 cm), else the coarse shape
    is kept and only slowed down."""
    from typer.testing import CliRunner

    from hastar_cli.cli.app import app
    from hastar_cli.trajectory.build import KEEP_CAP, KEEP_SHARE

    r = CliRunner().invoke(app, ["new", "parallel", "--slot-length", "6.1", "--curb", "--start-offset", "-8.0"])
    assert r.exit_code == 0
    sc = parse_scenario(r.stdout, "newpar.yaml")
    result = hastar_cli.plan(sc)
    assert result.success and result.verification.passed
    path_clear = result.verification.min_clearance
    from hastar_cli.io.plan_files import plan_trajectory

    tr, rep = plan_trajectory(result, sc)
    assert rep.passed, rep.failures()
    assert rep.min_clearance >= min(KEEP_SHARE * path_clear, KEEP_CAP) - 1e-9, (rep.min_clearance, path_clear)

"""The search on the paper scenario and on random small lots, checked exactly and independently."""

import math

import numpy as np
import pytest
from conftest import exact_path_check
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from hastar_cli import plan
from hastar_cli.errors import PoseInCollision
from hastar_cli.geometry.vehicle import wrap_angle
from hastar_cli.scenario.loader import scenario_from_data


@pytest.mark.slow
def test_paper_scenario_succeeds_and_is_exactly_collision_free(paper_result, paper_scenario):
    r = paper_result
    assert r.status == "success"
    assert r.verification is not None and r.verification.passed
    # Independent exact check: rectangles at every row and between rows vs the original polygons.
    clearance = exact_path_check(r.path, paper_scenario)
    assert clearance > 0.01
    assert r.verification.min_clearance == pytest.approx(clearance, abs=0.01)
    # Goal tolerance at the last row.
    g = paper_scenario.goal
    assert math.hypot(r.path[-1, 1] - g.x, r.path[-1, 2] - g.y) <= 0.3
    assert abs(wrap_angle(r.path[-1, 3] - g.psi)) <= 0.05
    # The path starts exactly at the start pose, samples every time_step.
    assert r.path[0, 1:4] == pytest.approx([22.0, 8.75, 0.0], abs=0)
    assert np.allclose(np.diff(r.path[:, 0]), 0.1)


def test_paper_path_kinematics(paper_result):
    p = paper_result.path
    L, dmax = 2.896, 0.75
    ds = np.hypot(np.diff(p[:, 1]), np.diff(p[:, 2]))
    dpsi = np.abs(np.diff(p[:, 3]))
    # |dpsi| <= tan(delta_max) / L * ds (chord <= arc, so allow the chord/arc ratio).
    assert (dpsi <= math.tan(dmax) / L * ds * 1.001 + 1e-12).all()
    # No sideways motion, reverse only: each step's chord points backwards along the mean heading.
    mid = p[:-1, 3] + np.diff(p[:, 3]) / 2
    lon = np.cos(mid) * np.diff(p[:, 1]) + np.sin(mid) * np.diff(p[:, 2])
    lat = -np.sin(mid) * np.diff(p[:, 1]) + np.cos(mid) * np.diff(p[:, 2])
    assert (lon < 0).all()
    assert np.abs(lat).max() < 1e-9
    assert set(np.unique(p[:, 5])) <= {-0.75, -0.35, 0.0, 0.35, 0.75}
    assert (p[:, 4] == -1.0).all()


def test_steering_history_matches_path(paper_result):
    r = paper_result
    st_ = r.steering
    assert st_[0, 1] == 0.0 and st_[-1, 2] == pytest.approx(r.path[-1, 0])
    assert np.allclose(st_[1:, 1], st_[:-1, 2])
    for _idx, t0, t1, delta, v in st_:
        rows = (r.path[:, 0] >= t0 - 1e-9) & (r.path[:, 0] < t1 - 1e-9)
        assert (r.path[rows, 5] == delta).all() and (r.path[rows, 4] == v).all()


def test_branches_recorded_with_parents(paper_result):
    r = paper_result
    assert len(r.branches) == r.collision_free
    assert (r.branch_parent < np.arange(len(r.branches))).all()
    # The path's branches chain parent to child and end where the path ends.
    pb = r.path_branches
    assert r.branch_parent[pb[0]] == -1
    assert (r.branch_parent[pb[1:]] == pb[:-1]).all()


def test_deterministic(paper_scenario, paper_result):
    again = plan(paper_scenario)
    assert np.array_equal(again.path, paper_result.path)
    assert again.expansions == paper_result.expansions


def test_expansion_budget_ends_cleanly(paper_scenario):
    sc = paper_scenario.model_copy(update={"planner": paper_scenario.planner.model_copy(update={"max_expansions": 3})})
    r = plan(sc)
    assert r.status == "no_path" and "max_expansions" in r.reason
    assert r.expansions == 3
    assert len(r.path) >= 1 and r.path[0, 1:4] == pytest.approx([22.0, 8.75, 0.0])


def lot(start, goal, boxes, tl=2.0, me=3000):
    return {
        "map": {
            "bounds": [0, 0, 24, 16],
            "resolution": 0.1,
            "obstacles": [{"center": [bx, by], "size": [bl, bw], "heading": bh} for bx, by, bl, bw, bh in boxes],
        },
        "planner": {"time_limit": tl, "max_expansions": me},
        "start": dict(zip("x y psi".split(), start)),
        "goal": dict(zip("x y psi".split(), goal)),
    }


def rollout(start, actions, L=2.896):
    """The pose reached from ``start`` by reversing 1 m per action at the given steering angles."""
    from hastar_cli.geometry.vehicle import arc_poses

    p = np.array(start, dtype=float)
    for d in actions:
        p = arc_poses(p, np.array([-1.0]), math.tan(d) / L)[0]
    return tuple(p)


pose = st.tuples(st.floats(7, 17), st.floats(5, 11), st.floats(-math.pi, math.pi))
steers = st.lists(st.sampled_from([-0.75, -0.35, 0.0, 0.35, 0.75]), min_size=2, max_size=6)
box = st.tuples(st.floats(2, 22), st.floats(2, 14), st.floats(0.5, 4), st.floats(0.5, 2), st.floats(-3.2, 3.2))


@pytest.mark.slow
@settings(max_examples=15, suppress_health_check=[HealthCheck.too_slow])
@given(pose, steers, st.lists(box, max_size=2))
def test_random_lots_any_returned_path_is_exactly_collision_free(start, actions, boxes):
    goal = rollout(start, actions)  # reachable when nothing is in the way
    assume(0.0 < goal[0] < 24.0 and 0.0 < goal[1] < 16.0)  # a rollout that leaves the map is no lot (refused at load)
    sc = scenario_from_data(lot(start, goal, boxes, tl=1.0, me=500), "random")
    try:
        r = plan(sc)
    except PoseInCollision as exc:
        assert "collision" in str(exc)
        return
    assert r.status in ("success", "no_path")
    if r.status == "success":
        assert r.verification.passed
        assert exact_path_check(r.path, sc) > 0


@pytest.mark.slow
def test_random_reachable_goals_are_found():
    """Without obstacles, goals made by rolling out primitives are (nearly always) found."""
    rng = np.random.default_rng(7)
    found = 0
    for _ in range(10):
        start = (rng.uniform(9, 15), rng.uniform(6, 10), rng.uniform(-math.pi, math.pi))
        goal = rollout(start, rng.choice([-0.75, -0.35, 0.0, 0.35, 0.75], size=int(rng.integers(2, 5))))
        sc = scenario_from_data(lot(start, goal, [], tl=2.0, me=3000), "reach")
        try:
            r = plan(sc)
        except PoseInCollision:
            continue
        if r.status == "success":
            found += 1
            assert exact_path_check(r.path, sc) > 0
    assert found >= 8


def test_reachable_random_goal_behind_start():
    # Goal straight behind the start: reverse straight.
    sc = scenario_from_data(lot((15, 8, 0.0), (10, 8, 0.0), []), "straight")
    r = plan(sc)
    assert r.status == "success"
    assert exact_path_check(r.path, sc) > 0
    assert r.path_length_m == pytest.approx(5.0, abs=0.35)


def test_path_length_is_the_distance_driven_not_the_chords():
    """With rows a whole primitive apart (time_step = duration) the chords between rows fall well short of
    the arcs; path_length_m is the arcs' length, measured here from each row-to-row step's chord and heading
    change (an arc of chord c turning by a is c (a/2) / sin(a/2) long)."""
    from conftest import ROOT

    from hastar_cli.scenario.loader import load_scenario

    data = load_scenario(ROOT / "scenarios" / "public" / "pythonrobotics_hybrid_astar.yaml").model_dump(mode="json")
    data["planner"].update(duration=2.0, time_step=2.0, speed=4.0, retry=False)
    r = plan(scenario_from_data(data))
    p = r.path
    chords = np.hypot(np.diff(p[:, 1]), np.diff(p[:, 2]))
    turns = np.abs(np.diff(p[:, 3]))
    arcs = np.where(turns > 1e-12, chords * (turns / 2) / np.sin(np.maximum(turns, 1e-12) / 2), chords)
    assert r.status == "success" and len(p) > 3 and turns.max() > 0.5  # long curved rows: chords fall short
    assert r.path_length_m == pytest.approx(float(arcs.sum()), rel=1e-9)
    assert r.path_length_m > chords.sum() + 0.05
    assert math.isclose(r.path_length_m, float(np.abs(p[:-1, 4]) @ np.diff(p[:, 0])), rel_tol=1e-12)

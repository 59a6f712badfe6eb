"""A car whose rear axle sits at its rear bumper: the obstacle-aware heuristic is measured at a point of the
centerline a half width ahead (the rear axle itself can touch a wall, so measured there it saw no wall at
all: a 1.5 m door for a 1.9 m car spent the whole budget, a route behind a wall 200,000 expansions)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hastar_cli.planning.heuristics import HolonomicHeuristic, ShiftedHeuristic
from hastar_cli.planning.planner import (
    CUT_OFF,
    SHIFT_BELOW,
    build_world,
    heuristic_occupancy,
    holonomic_point,
    plan,
    search_setup,
)
from hastar_cli.scenario.loader import scenario_from_data

CAR = {"wheelbase": 2.896, "length": 4.878, "width": 1.935}


def _lot(rear_overhang: float, door: float | None = None, **planner) -> dict:
    """40 x 30 m, a wall across y = 15 from x = 0 to 28 (the way round is at its east end), or, with ``door``,
    across the whole lot with a door that wide at x = 20."""
    if door is None:
        walls = [[[0, 14.75], [28, 14.75], [28, 15.25], [0, 15.25]]]
    else:
        a, b = 20 - door / 2, 20 + door / 2
        walls = [[[0, 14.75], [a, 14.75], [a, 15.25], [0, 15.25]], [[b, 14.75], [40, 14.75], [40, 15.25], [b, 15.25]]]
    return {
        "name": "ro",
        "map": {"bounds": [0, 0, 40, 30], "resolution": 0.1, "obstacles": walls},
        "vehicle": {**CAR, "rear_overhang": rear_overhang},
        "planner": {"collision": "footprint", "directions": "both", **planner},
        "start": {"x": 10, "y": 8, "psi": 0.0},
        "goal": {"x": 10, "y": 22, "psi": math.pi},
    }


def test_the_point_moves_ahead_only_when_the_rear_axle_is_at_the_bumper():
    for ro in (0.991, 0.3, 0.2):  # cars as they are: the rear axle
        assert holonomic_point(build_world(scenario_from_data(_lot(ro)).to_problem())) == (0.0, min(ro, 1.935 / 2))
    for ro in (0.0, 0.05):
        d, need = holonomic_point(build_world(scenario_from_data(_lot(ro)).to_problem()))
        assert ro < SHIFT_BELOW * 1.935 / 2 and d == pytest.approx(1.935 / 2 - ro) and need == pytest.approx(1.935 / 2)
    paper = scenario_from_data({**_lot(0.0), "planner": {}})  # the centerline check: the rear axle
    assert holonomic_point(build_world(paper.to_problem()))[0] == 0.0


def test_a_door_narrower_than_the_car_is_proven_shut_at_once():
    result = plan(scenario_from_data(_lot(0.0, door=1.5)))
    assert result.status == "no_path" and result.reason == CUT_OFF and result.expansions <= 1
    assert plan(scenario_from_data(_lot(0.0, door=3.0, time_limit=3600.0, max_expansions=20000))).success


def test_the_shifted_heuristic_never_exceeds_the_length_still_driven_along_a_found_path():
    """weight 1: at every row of a verified path the heuristic is at most the rear axle's length still to drive
    on that path (any path's, so the shortest one's too)."""
    # planned with the default weight, the budget in expansions (never the clock, under CI's load); the bound
    # checked unweighted, on the shifted part alone (as the planner builds it) and on the heuristic the search
    # uses (compiled when the kernels are built: the Reeds-Shepp length and the shifted part in one object)
    sc = scenario_from_data(_lot(0.0, search_from="start", time_limit=3600.0, max_expansions=20000))
    result = plan(sc)
    assert result.success and result.verification.passed
    unweighted = scenario_from_data(_lot(0.0, heuristic_weight=1.0, search_from="start"))
    world = build_world(unweighted.to_problem())
    setup = search_setup(world, world.problem)
    d, need = holonomic_point(world)
    g = setup.goal
    at = np.array([g[0] + d * math.cos(g[2]), g[1] + d * math.sin(g[2]), g[2]])
    shifted = ShiftedHeuristic(
        HolonomicHeuristic(heuristic_occupancy(world, need), at, need), d, world.vehicle.max_curvature
    )
    rows = result.path
    step = np.abs(rows[:-1, 4]) * np.diff(rows[:, 0])
    left = np.concatenate([np.cumsum(step[::-1])[::-1], [0.0]])
    local = np.array([world.to_local(r[1:4]) for r in rows])
    values = shifted(local)
    assert np.all(values <= left + 1e-9), float((values - left).max())
    assert values[0] > 0.5 * left[0]  # and it sees the wall: far more than the 14 m straight line
    used = np.array([setup.heuristic.value(*map(float, p)) for p in local])
    assert np.all(used >= values - 1e-9) and np.all(used <= left + 1e-9)

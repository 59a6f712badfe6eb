"""The search core (what plan() runs, for every option) gives the reference loop's outcome (tests/reference_impl.py).

Random lots, starts, goals and option sets (collision check, directions, heuristic and weight, analytic
expansion and its interval, partial branches, the search's direction, costs); both searches run on the
same world with their own analytic expanders, and the trees, counts, outcomes and accepted curves must
be identical, float for float.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from reference_impl import reference_search
from test_search_core import _same_outcome

from hastar_cli.errors import PoseInCollision
from hastar_cli.planning.planner import build_world, check_endpoints, search_setup
from hastar_cli.planning.search import search
from hastar_cli.scenario.loader import scenario_from_data

CAR = {"wheelbase": 2.8, "length": 4.689, "width": 1.942, "rear_overhang": 0.929}


def scenario(boxes, start, goal, opts):
    planner = {
        "speed": -1.0,
        "steering_angles": [-0.75, -0.3, 0.0, 0.3, 0.75],
        "max_expansions": 120,
        "time_limit": 86400.0,
        "goal_tolerance": {"position": 0.3, "heading": 0.1},
        **opts,
    }
    return scenario_from_data(
        {
            "name": "random_lot",
            "map": {
                "bounds": [0.0, 0.0, 24.0, 14.0],
                "resolution": 0.1,
                "obstacles": [{"center": [x, y], "size": [ln, wd], "heading": hd} for x, y, ln, wd, hd in boxes],
            },
            "vehicle": CAR,
            "planner": planner,
            "start": dict(zip("x y psi".split(), start)),
            "goal": dict(zip("x y psi".split(), goal)),
        }
    )


boxes = st.lists(
    st.tuples(st.floats(2, 22), st.floats(2, 12), st.floats(0.5, 5), st.floats(0.5, 3), st.floats(-math.pi, math.pi)),
    min_size=1,
    max_size=5,
)
starts = st.tuples(st.floats(4, 10), st.floats(3, 11), st.floats(-math.pi, math.pi))
goals = st.tuples(st.floats(13, 20), st.floats(3, 11), st.floats(-math.pi, math.pi))
options = st.fixed_dictionaries(
    {
        "collision": st.sampled_from(["footprint", "centerline"]),
        "directions": st.sampled_from(["both", "reverse", "forward"]),
        "heuristic": st.sampled_from(["quadratic", "reeds_shepp", "holonomic", "max"]),
        "heuristic_weight": st.sampled_from([1.0, 2.0]),
        "analytic_expansion": st.booleans(),
        "analytic_interval": st.sampled_from([1, 3]),
        "partial_branches": st.booleans(),
        "search_from": st.sampled_from(["start", "goal"]),
        "reverse_cost": st.sampled_from([1.0, 1.5]),
        "direction_switch_cost": st.sampled_from([0.0, 2.0]),
        "duration": st.sampled_from([0.5, 1.0]),
    }
)
#: A wall across the lot between start and goal, with a gap at the top: the search must go round.
WALL = (12.0, 4.0, 0.6, 8.0, 0.0)


def outcomes(sc):
    world = build_world(sc)
    try:
        check_endpoints(world)
    except PoseInCollision:
        return None
    runs = []
    for fn in (reference_search, search):
        start, goal, st_, heuristic, analytic, _ = search_setup(world, sc)
        out = fn(start, goal, world.primitives, world.checker, st_, heuristic=heuristic, analytic=analytic)
        runs.append((out, analytic))
    return runs


@pytest.mark.slow
@settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(boxes, starts, goals, options, st.booleans())
def test_fast_search_with_options_equals_search(bx, start, goal, opts, wall):
    if wall:
        bx = [WALL] + bx
    if opts["search_from"] == "goal":
        opts = {**opts, "directions": "both", "analytic_expansion": True}
    if opts["heuristic"] == "quadratic":
        opts = {**opts, "heuristic_weight": 1.0}
    try:
        sc = scenario(bx, start, goal, opts)
    except Exception:  # an option set the schema refuses
        assume(False)
    runs = outcomes(sc)
    assume(runs is not None)
    (ref, a_ref), (fast, a_fast) = runs  # the reference, then the core
    _same_outcome(fast, ref)
    assert fast.branch_samples == ref.branch_samples
    assert (fast.analytic is None) == (ref.analytic is None)
    if ref.analytic is not None:
        assert fast.analytic.segments == ref.analytic.segments and fast.analytic.word == ref.analytic.word
        assert np.array_equal(fast.analytic.start, ref.analytic.start)
    if a_ref is not None:
        assert (a_fast.attempts, a_fast.collided) == (a_ref.attempts, a_ref.collided)


def test_the_options_are_exercised():
    """Over a few fixed lots the fast search reaches goals, analytic curves, partial branches and dead ends."""
    seen = set()
    bx = [(12.0, 3.0, 4.7, 1.9, 0.0), (6.0, 10.0, 3.0, 2.0, 0.5)]
    for opts, s, g in [
        (
            {
                "collision": "footprint",
                "directions": "both",
                "heuristic": "max",
                "analytic_expansion": True,
                "partial_branches": True,
                "search_from": "goal",
            },
            (6.0, 6.0, 0.0),
            (17.0, 7.0, 0.3),
        ),
        (
            {
                "collision": "footprint",
                "directions": "both",
                "heuristic": "reeds_shepp",
                "partial_branches": True,
                "analytic_expansion": False,  # (on by default once the section leaves the paper's configuration)
            },
            (6.0, 6.0, 0.0),
            (8.0, 6.5, 0.1),
        ),
        (
            {"collision": "centerline", "directions": "reverse", "heuristic": "holonomic", "analytic_expansion": False},
            (18.0, 7.0, 0.0),
            (14.0, 7.0, 0.0),
        ),
    ]:
        (ref, _), (fast, _) = outcomes(scenario(bx, s, g, opts))
        _same_outcome(fast, ref)
        seen.add(fast.status if fast.analytic is None else "analytic")
        if fast.branch_samples:
            seen.add("partial")
    assert {"analytic", "success", "partial"} <= seen, seen

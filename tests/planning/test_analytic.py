"""Analytic expansion: the compiled curve and check (ShotKernel) against the interpreted code, and the schedule.

With the kernels built, :class:`~hastar_cli.planning.analytic.AnalyticExpander` finds the shortest
Reeds-Shepp / Dubins curve and checks it in one compiled call; without them (``kernels=None``,
``HASTAR_PURE_NUMPY=1``) :func:`~hastar_cli.planning.reeds_shepp.shortest_path` and
:func:`~hastar_cli.planning.analytic.sampled_curve_free` do.  The two must pick the same curve (same
numbers) and accept the same curves.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_footprint import SIZE, VEH
from test_kernels_footprint import lot

from hastar_cli.native.kernels import KERNELS
from hastar_cli.planning import reeds_shepp
from hastar_cli.planning.analytic import MAX_WAIT, AnalyticExpander, CenterlinePoses, sampled_curve_free
from hastar_cli.planning.collision.footprint import FootprintChecker
from hastar_cli.planning.primitives import SamplingPlan, build_primitives, footprint_sampling

compiled = pytest.mark.skipif(
    KERNELS is None or not hasattr(KERNELS, "ShotKernel") or reeds_shepp._compiled_solver() is None,
    reason="the compiled kernels (or the compiled Reeds-Shepp solver) are not in use",
)

GOAL = np.array([6.0, 5.0, 0.4])


def footprint_pair(occ, polys, res):
    """The interpreted and the compiled footprint checker with the planner's pose step for ``res``."""
    sampling = footprint_sampling(SamplingPlan(res / 2.0, res, 0.05), res)
    prims = build_primitives(VEH, [-0.75, 0.0, 0.75], [-1.0, 1.0], 1.0, 0.1, sampling)
    step = sampling.pose_step
    numpy_ck = FootprintChecker(occ, prims, VEH, step, VEH.max_curvature, polys, kernels=None)
    compiled_ck = FootprintChecker(occ, prims, VEH, step, VEH.max_curvature, polys, kernels=KERNELS)
    return numpy_ck, compiled_ck


def expanders(goal, directions, numpy_ck, compiled_ck, step):
    a = AnalyticExpander(goal, VEH, directions, numpy_ck, step, kernels=None)
    b = AnalyticExpander(goal, VEH, directions, compiled_ck, step)
    assert a._kernel is None and b._kernel is not None
    return a, b


def random_starts(rng, n, around=None, reach=3.0):
    if around is None:
        return np.column_stack([rng.uniform(0.5, SIZE - 0.5, (n, 2)), rng.uniform(-math.pi, math.pi, n)])
    return around + rng.uniform(-1.0, 1.0, (n, 3)) * [reach, reach, 1.0]


def free_goal(rng, ck) -> np.ndarray:
    """A pose in the middle of the map that passes the complete check."""
    for p in np.column_stack([rng.uniform(4.0, SIZE - 4.0, (200, 2)), rng.uniform(-math.pi, math.pi, 200)]):
        if ck.pose_free(p):
            return p
    raise AssertionError("no free goal")


@compiled
@pytest.mark.parametrize("directions", ["both", "forward", "reverse"])
def test_compiled_curve_is_shortest_paths(directions):
    """The kernel's curve is shortest_path's, segment for segment and bit for bit (ties included)."""
    rng = np.random.default_rng(7)
    _, polys, occ = lot(1, 0.1)
    ck = CenterlinePoses(occ, VEH, 0.05)
    exp = AnalyticExpander(GOAL, VEH, directions, ck, 0.05)
    r = exp.radius
    poses = np.concatenate(
        [
            GOAL + rng.uniform(-1, 1, (600, 3)) * [[s * r, s * r, 4.0]]
            for s in (0.05, 0.5, 2.0, 10.0)  # near and far
        ]
        + [GOAL + [[0.0, 0.0, a] for a in (0.0, math.pi, -math.pi, 2 * math.pi, math.pi / 2)]]  # ties
    )
    for p in poses:
        want = reeds_shepp.shortest_path(p, GOAL, r, directions)
        got = exp._kernel.path(*p)
        assert [tuple(g) for g in got] == [(s.curvature(r), s.length, s.steer) for s in want.segments]


@compiled
@pytest.mark.parametrize(
    ("seed", "directions", "res"),
    [(1, "both", 0.1), (2, "both", 0.1), (4, "both", 0.1), (1, "reverse", 0.1), (5, "reverse", 0.1)]
    + [(1, "both", 1.0), (5, "reverse", 1.0)],  # 1 m cells: the capped step, far finer than a cell
)
def test_footprint_shots_alike(seed, directions, res):
    """From free starts, the compiled attempt accepts exactly the curves the interpreted one accepts."""
    rng, polys, occ = lot(seed, res, n_max=8)
    numpy_ck, compiled_ck = footprint_pair(occ, polys, res)
    goal = free_goal(rng, numpy_ck)
    a, b = expanders(goal, directions, numpy_ck, compiled_ck, numpy_ck.prims.sampling.pose_step)
    starts = [p for p in random_starts(rng, 300, goal) if numpy_ck.pose_free(p)][:60]
    outcomes = []
    for p in starts:
        sa, sb = a(*p), b(*p)
        assert (sa is None) == (sb is None)
        if sa is not None:
            assert sa.segments == sb.segments and sa.word == sb.word and sa.deltas == sb.deltas
            assert sa.length == sb.length and np.array_equal(sa.start, sb.start)
        outcomes.append(sa is None)
    assert (a.attempts, a.collided) == (b.attempts, b.collided)
    assert any(outcomes) and not all(outcomes) or not polys


@compiled
@pytest.mark.parametrize("seed", [1, 4])
def test_centerline_checks_alike(seed):
    """The compiled centerline check (Chebyshev field, skipped samples and poses) finds what every lookup finds."""
    rng, polys, occ = lot(seed, 0.1, n_max=8)
    ck = CenterlinePoses(occ, VEH, 0.05)
    exp = AnalyticExpander(GOAL, VEH, "both", ck, 0.05)
    results = []
    for p in random_starts(rng, 120):
        for goal_off in ([2.0, 0.5, 1.0], [-4.0, 3.0, -2.0]):
            g = p + goal_off
            pieces = [(s.curvature(exp.radius), s.length) for s in reeds_shepp.shortest_path(p, g, exp.radius).segments]
            want = sampled_curve_free(ck, p, pieces, 0.05)
            assert exp._kernel.check(*p, pieces) == want
            results.append(want)
    assert any(results) and not all(results)


@compiled
def test_footprint_check_of_given_pieces_alike():
    """ShotKernel.check on arbitrary pieces (any curvature up to full lock, cusps) from free starts."""
    rng, polys, occ = lot(5, 0.05, n_max=8)
    numpy_ck, compiled_ck = footprint_pair(occ, polys, 0.05)
    goal = free_goal(rng, numpy_ck)
    _, b = expanders(goal, "both", numpy_ck, compiled_ck, 0.025)
    k = VEH.max_curvature
    results = []
    for p in [p for p in random_starts(rng, 300, goal) if numpy_ck.pose_free(p)][:60]:
        n = int(rng.integers(1, 6))
        pieces = [(k * float(rng.choice([-1, 0, 1])), float(rng.uniform(-2.5, 2.5))) for _ in range(n)]
        want = sampled_curve_free(numpy_ck, p, pieces, 0.025)
        assert b._kernel.check(*p, pieces) == want
        results.append(want)
    assert any(results) and not all(results)


def test_fixed_schedule_attempts_every_interval():
    _, polys, occ = lot(1, 0.1)
    exp = AnalyticExpander(GOAL, VEH, "both", CenterlinePoses(occ, VEH, 0.05), 0.05, interval=3)
    seen = []
    for e in range(1, 20):
        before = exp.attempts
        exp.attempt(1.0, 1.0, 0.0, e)
        if exp.attempts > before:
            seen.append(e)
    assert seen == [1, 4, 7, 10, 13, 16, 19]


def test_distance_schedule_waits_with_the_distance():
    _, polys, occ = lot(1, 0.1)
    exp = AnalyticExpander(GOAL, VEH, "both", CenterlinePoses(occ, VEH, 0.05), 0.05, spacing=1.0)
    seen = []
    for e in range(1, 200):
        before = exp.attempts
        exp.attempt(GOAL[0] + 3.5, GOAL[1], 0.0, e)  # 3.5 m away: every ceil(3.5) = 4th expansion
        if exp.attempts > before:
            seen.append(e)
    assert seen[:4] == [1, 5, 9, 13]
    far = AnalyticExpander(GOAL, VEH, "both", CenterlinePoses(occ, VEH, 0.05), 0.05, spacing=0.1)
    for e in range(1, 200):
        far.attempt(GOAL[0] + 50.0, GOAL[1], 0.0, e)
    assert far.attempts == math.ceil(199 / MAX_WAIT)

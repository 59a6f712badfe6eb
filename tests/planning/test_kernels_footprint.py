"""The compiled footprint check and Reeds-Shepp solver against their numpy code, answer for answer.

``FootprintKernel`` (hastar_cli/native/_kernels.c) must decide every pose exactly as
``FootprintChecker._hits`` does, and ``rs_solve`` / ``rs_lengths`` must give
``reeds_shepp._solve_numpy``'s bits; the planner then builds the same tree
with and without the compiled kernels.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_footprint import SIZE, VEH, near_poses, star_polygon

from hastar_cli.geometry.vehicle import arc_poses
from hastar_cli.native.kernels import KERNELS
from hastar_cli.planning import reeds_shepp
from hastar_cli.planning.collision.footprint import FootprintChecker, segment_distance
from hastar_cli.planning.occupancy import GridSpec, build_occupancy
from hastar_cli.planning.primitives import SamplingPlan, build_primitives, footprint_sampling

pytestmark = pytest.mark.skipif(
    KERNELS is None or not hasattr(KERNELS, "FootprintKernel"), reason="hastar_cli.native._kernels not built"
)

CASES = settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])


def lot(seed: int, res: float, n_max: int = 5):
    rng = np.random.default_rng(seed)
    polys = []
    for _ in range(int(rng.integers(0, n_max + 1))):
        p = star_polygon(rng, rng.uniform(0.5, SIZE - 0.5, 2), int(rng.integers(3, 9)), float(rng.uniform(0.1, 3.0)))
        if shapely.Polygon(p).is_valid and shapely.Polygon(p).area > 1e-3:
            polys.append(p)
    occ = build_occupancy(GridSpec(SIZE, SIZE, res), polys, VEH.half_width + 0.1)
    return rng, polys, occ


def checkers(occ, polys, prims=None, **kw):
    numpy_ck = FootprintChecker(occ, prims, VEH, polygons=polys, kernels=None, **kw)
    compiled = FootprintChecker(occ, prims, VEH, polygons=polys, kernels=KERNELS, **kw)
    assert numpy_ck._fk is None and compiled._fk is not None
    return numpy_ck, compiled


def random_poses(rng, polys, n: int) -> np.ndarray:
    """Poses near obstacles (most decided by the exact level), anywhere on and off the map, and on its edges."""
    near = near_poses(rng, polys, n // 2, band=0.4) if polys else np.zeros((0, 3))
    anywhere = np.column_stack([rng.uniform(-1.0, SIZE + 1.0, (n, 2)), rng.uniform(-7.0, 7.0, n)])
    edge = anywhere[: n // 4].copy()
    edge[:, 0] = rng.choice([0.0, SIZE, 1.0, SIZE - 1.0], len(edge))
    return np.concatenate([near, anywhere, edge])


@pytest.mark.slow
@CASES
@given(
    seed=st.integers(0, 2**31 - 1),
    res=st.sampled_from([0.05, 0.1, 0.137, 0.2]),
    ds=st.sampled_from([0.025, 0.1, 0.5]),
    piece=st.sampled_from([0.3, 0.5, 5.0]),
    n_split=st.sampled_from([1, 3, 5]),
    n_discs=st.sampled_from([1, 6]),
)
def test_every_pose_decided_alike(seed, res, ds, piece, n_split, n_discs):
    rng, polys, occ = lot(seed, res)
    a, b = checkers(
        occ, polys, pose_step=ds, kappa_max=VEH.max_curvature, piece=piece, n_split=n_split, n_discs=n_discs
    )
    poses = random_poses(rng, polys, 120)
    hit = a._hits(poses)
    assert np.array_equal(b._first_hits(poses, len(poses), 1) == 0, hit)  # each pose on its own
    assert hit.any() and not hit.all() or len(polys) == 0
    # runs: first failing pose of a motion, as first_collision
    for start in poses[:20]:
        kappa = float(rng.choice([-1.0, 0.0, 0.6])) * VEH.max_curvature
        motion = arc_poses(start, np.arange(1, 41) * ds * float(rng.choice([-1.0, 1.0])), kappa)
        assert a.first_collision(motion) == b.first_collision(motion)
        assert a.pose_free(start) == b.pose_free(start)


@pytest.mark.slow
@CASES
@given(
    seed=st.integers(0, 2**31 - 1),
    res=st.sampled_from([0.05, 0.1, 1.0]),
    speeds=st.sampled_from([(-1.0,), (-1.0, 1.0)]),
    duration=st.sampled_from([0.24, 1.0]),
)
def test_free_prefix_alike(seed, res, speeds, duration):
    """The planner's step for the cells (primitives.footprint_sampling: on 1 m cells far finer than a cell)."""
    rng, polys, occ = lot(seed, res)
    sampling = footprint_sampling(SamplingPlan(res / 2.0, res, 0.05), res)
    prims = build_primitives(VEH, [-0.75, -0.3, 0.0, 0.4, 0.75], speeds, duration, 0.1, sampling)
    a, b = checkers(occ, polys, prims, pose_step=sampling.pose_step, kappa_max=VEH.max_curvature)
    for pose in random_poses(rng, polys, 40):
        fa, fb = a.free_prefix(pose), b.free_prefix(pose)
        assert fa.dtype == fb.dtype and np.array_equal(fa, fb)


@pytest.mark.slow
def test_kernel_walk_stops_at_the_first_hit():
    """A run's poses after its first hit do not change its answer (the numpy code tests them all)."""
    rng, polys, occ = lot(3, 0.05)
    a, b = checkers(occ, polys, pose_step=0.025, kappa_max=VEH.max_curvature)
    starts = [p for p in near_poses(rng, polys, 200, band=1.0) if a.pose_free(p)][:40]
    poses = np.concatenate(
        [arc_poses(p, np.arange(1, 11) * 0.2, VEH.max_curvature * float(rng.uniform(-1, 1))) for p in starts]
    )
    hit = a._hits(poses).reshape(len(starts), 10)
    want = np.where(hit.any(axis=1), hit.argmax(axis=1), 10)
    assert np.array_equal(b._first_hits(poses, len(starts), 10), want)
    assert (want == 10).any() and ((want > 0) & (want < 10)).any()


# --------------------------------------------------------------------- Reeds-Shepp


def solver():
    s = reeds_shepp._compiled_solver()
    if s is None:
        pytest.skip("the compiled Reeds-Shepp solver does not match this numpy build (see _compiled_solver)")
    return s


def same(a, b) -> bool:
    return reeds_shepp._same(np.asarray(a, dtype=float), np.asarray(b, dtype=float))


goals = st.lists(
    st.tuples(st.floats(-30, 30), st.floats(-30, 30), st.floats(-math.pi, math.pi)), min_size=1, max_size=30
)


@pytest.mark.slow
@settings(max_examples=200, deadline=None, derandomize=True)
@given(goals, st.sampled_from([("both", "rs"), ("forward", "dubins"), ("reverse", "dubins")]))
def test_rs_solve_alike(gs, mode):
    directions, which = mode
    g = np.array(gs, dtype=float)
    x, y, phi = g[:, 0], g[:, 1], g[:, 2]
    with np.errstate(all="ignore"):
        ref = reeds_shepp._solve_numpy(x, y, phi, directions, which)
    got = solver().solve(x, y, phi, directions, which)
    for r, q in zip(ref[:4], got[:4]):
        assert same(r, q)


@pytest.mark.slow
@settings(max_examples=200, deadline=None, derandomize=True)
@given(
    goals,
    st.tuples(st.floats(-30, 30), st.floats(-30, 30), st.floats(-7, 7)),
    st.sampled_from([0.5, 3.0, 5.2]),
    st.sampled_from(["both", "forward", "reverse"]),
)
def test_rs_lengths_alike(gs, goal, radius, directions):
    poses = np.array(gs, dtype=float)
    goal = np.array(goal, dtype=float)
    x, y, phi, _ = reeds_shepp._relative(poses, goal, radius)
    with np.errstate(all="ignore"):
        want = reeds_shepp._min_lengths_numpy(x, y, phi, directions) * radius
    assert same(want, solver().lengths(poses, goal, radius, directions))
    assert same(want, reeds_shepp.path_length(poses, goal, radius, directions))


def test_tangencies_alike():
    """Goals on the boundaries of the words' solvability (|z| = 2, 4, discriminant 0)."""
    ang = np.linspace(-math.pi, math.pi, 61)
    pts = [
        (r * math.cos(a), r * math.sin(a), p)
        for r in (0.0, 1.0, 2.0, 4.0, 2.0 + 1e-12, 4.0 - 1e-11)
        for a in ang[::6]
        for p in ang[::10]
    ]
    g = np.array(pts)
    for directions, which in (("both", "rs"), ("forward", "dubins"), ("reverse", "dubins")):
        with np.errstate(all="ignore"):
            ref = reeds_shepp._solve_numpy(g[:, 0], g[:, 1], g[:, 2], directions, which)
        got = solver().solve(g[:, 0], g[:, 1], g[:, 2], directions, which)
        assert all(same(r, q) for r, q in zip(ref[:4], got[:4]))


def test_solver_not_used_when_it_disagrees(monkeypatch):
    """A kernel whose numbers differ from numpy's in the last bit is refused (numpy then runs)."""

    class Off:
        def __getattr__(self, name):
            return getattr(KERNELS, name)

        def rs_solve(self, *args):
            KERNELS.rs_solve(*args)
            total = args[-1]
            total[0, 0] = np.nextafter(total[0, 0], math.inf)

    s = reeds_shepp._CompiledSolver(Off())
    assert not reeds_shepp._agrees(s)
    assert reeds_shepp._agrees(reeds_shepp._CompiledSolver(KERNELS)) == (reeds_shepp._compiled_solver() is not None)


# --------------------------------------------------------------------- map tables: distance field, edge lists


masks = st.builds(
    lambda h, w, p, seed: np.random.default_rng(seed).random((h, w)) < p,
    st.integers(1, 40),
    st.integers(1, 40),
    st.sampled_from([0.0005, 0.01, 0.1, 0.5, 0.95, 1.0]),
    st.integers(0, 2**31 - 1),
)


@CASES
@given(seed=st.integers(0, 2**31 - 1), res=st.sampled_from([0.05, 0.2]), piece=st.sampled_from([0.5, 5.0]))
def test_tables_alike(seed, res, piece):
    """The compiled field and edge lists are the numpy ones, entry for entry."""
    _, polys, occ = lot(seed, res)
    a, b = checkers(occ, polys, pose_step=res / 2, kappa_max=VEH.max_curvature, piece=piece)
    assert same(a._lb, b._lb)
    assert np.array_equal(a.edges.table, b.edges.table) and a.edges.table.dtype == b.edges.table.dtype


# --------------------------------------------------------------------- holonomic heuristic


def close(a, b):
    """Equal up to the order of a Dijkstra's sums (inf where inf)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and np.array_equal(np.isinf(a), np.isinf(b)) and np.allclose(a, b, rtol=1e-12, atol=1e-9)


@pytest.mark.skipif(KERNELS is None, reason="hastar_cli.native._kernels not built")
@settings(max_examples=100, deadline=None, derandomize=True)
@given(masks, st.integers(0, 2**31 - 1), st.sampled_from([0.05, 0.25, 1.0]))
def test_lazy_grid_distances_are_scipys(blocked, seed, cell):
    """The compiled lazy 16-connected search (aimed at the first cell asked for), asked cell by cell in random
    order, gives scipy's distances."""
    from hastar_cli.planning.heuristics import grid16_distances

    free = ~blocked
    cy, cx = free.shape
    rng = np.random.default_rng(seed)
    src = int(rng.integers(cy * cx))
    free.flat[src] = True
    want = grid16_distances(free, src, cell)
    # the mask as a clearance grid of 1 x 1 blocks: free where 1.0 + 0 > 0.5
    lazy = KERNELS.LengthHeuristic(
        None, (free.astype(np.float64).ravel(), cy, cx, 1, 0.0, 0.5, cell, src, 1.0, 0.0), 1.0
    )
    got = np.empty(cy * cx)
    for i in rng.permutation(cy * cx):
        got[i] = lazy.value((i % cx + 0.5) * cell, (i // cx + 0.5) * cell, 0.0)
    assert close(got, want)


@pytest.mark.skipif(KERNELS is None, reason="hastar_cli.native._kernels not built")
@settings(max_examples=60, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**31 - 1), along=st.booleans(), grid=st.booleans())
def test_bound_from_the_parent_never_above_the_value(seed, along, grid):
    """bound(child, parent's last_curve, arc): the triangle inequality of the Reeds-Shepp length.  The child is
    reached from the parent by an arc of curvature at most 1 / radius, either along the parent's own shortest
    curve (where the inequality is an equality: only the margin keeps the bound below) or any such arc."""
    from hastar_cli.planning.heuristics import HolonomicHeuristic, MaxHeuristic, ReedsSheppHeuristic, compile_heuristic

    if reeds_shepp._compiled_solver() is None:
        pytest.skip("the compiled Reeds-Shepp solver is not in use")
    rng, polys, occ = lot(seed, 0.1)
    goal = np.array([rng.uniform(1, SIZE - 1), rng.uniform(1, SIZE - 1), rng.uniform(-4, 4)])
    radius = float(rng.uniform(2, 6))
    rs = ReedsSheppHeuristic(goal, radius, "both")
    h = MaxHeuristic(rs, HolonomicHeuristic(occ, goal, 0.9, kernels=None)) if grid else rs
    c = compile_heuristic(h, KERNELS)
    assert c.curve_radius == radius
    tight = 0
    for _ in range(20):
        parent = np.array([rng.uniform(0, SIZE), rng.uniform(0, SIZE), rng.uniform(-4, 4)])
        hp = c.value(*map(float, parent))
        curve = c.last_curve
        if along:  # a piece of the first segment of the parent's shortest curve
            seg = next(s for s in reeds_shepp.shortest_path(parent, goal, radius, "both").segments if s.length != 0.0)
            kappa, length = seg.curvature(radius), float(seg.length) * float(rng.uniform(0.05, 1.0))
        else:
            kappa, length = float(rng.uniform(-1, 1)) / radius, float(rng.uniform(-3, 3))
        child = arc_poses(parent, np.array([length]), kappa)[0]
        v = c.value(*map(float, child))
        lb = c.bound(*map(float, child), curve, abs(length))
        assert lb <= v, (parent, child, lb, v)
        assert c.bound(*map(float, child), -math.inf, abs(length)) == c.bound(*map(float, child))
        if curve > -math.inf and along and not grid:
            assert lb >= v - 3e-3 * radius - 1e-6 * v  # the term is what decides: tight on the parent's curve
            tight += 1
        assert hp >= 0.0
    assert tight > 0 or grid or not along


@pytest.mark.skipif(KERNELS is None, reason="hastar_cli.native._kernels not built")
@settings(max_examples=40, deadline=None, derandomize=True)
@given(
    seed=st.integers(0, 2**31 - 1),
    kind=st.sampled_from(["reeds_shepp", "holonomic", "max"]),
    weight=st.sampled_from([None, 2.0, 1.7]),
    directions=st.sampled_from(["both", "forward", "reverse"]),
    shift=st.sampled_from([None, 0.97]),
)
def test_compiled_heuristic_alike(seed, kind, weight, directions, shift):
    from hastar_cli.planning.heuristics import (
        HolonomicHeuristic,
        MaxHeuristic,
        ReedsSheppHeuristic,
        ShiftedHeuristic,
        WeightedHeuristic,
        compile_heuristic,
    )

    rng, polys, occ = lot(seed, 0.1)
    goal = np.array([rng.uniform(1, SIZE - 1), rng.uniform(1, SIZE - 1), rng.uniform(-4, 4)])
    parts = []
    if kind in ("reeds_shepp", "max"):
        parts.append(ReedsSheppHeuristic(goal, float(rng.uniform(2, 6)), directions))
    if kind in ("holonomic", "max"):
        hol = HolonomicHeuristic(occ, goal, 0.9, kernels=None)
        parts.append(hol if shift is None else ShiftedHeuristic(hol, shift, 0.3))  # measured ahead of the axle
    h = parts[0] if len(parts) == 1 else MaxHeuristic(*parts)
    if weight is not None:
        h = WeightedHeuristic(h, weight)
    c = compile_heuristic(h, KERNELS)
    if kind != "holonomic" and reeds_shepp._compiled_solver() is None:
        assert c is h
        return
    assert isinstance(c, KERNELS.LengthHeuristic)
    poses = np.column_stack([rng.uniform(-2, SIZE + 2, (60, 2)), rng.uniform(-7, 7, 60)])
    poses[0] = goal
    with np.errstate(invalid="ignore"):
        want = h(poses)
    assert close([c.value(*map(float, p)) for p in poses], want)
    assert close([h.value(*map(float, p)) for p in poses], want)
    # the search's cheap bound: never above the value, +inf exactly where the value is
    for p in poses:
        v, lb = c.value(*map(float, p)), c.bound(*map(float, p))
        assert lb <= v and (lb == math.inf) == (v == math.inf), (p, lb, v)


def _branch_checker(polys, res: float, steering: list[float], duration: float):
    """The footprint checker (compiled kernels) of forward and reverse primitives on a SIZE x SIZE lot."""
    occ = build_occupancy(GridSpec(SIZE, SIZE, res), polys, VEH.half_width + 0.1)
    sampling = SamplingPlan(res / 2.0, res / 2.0, 0.05)
    prims = build_primitives(VEH, steering, [-1.0, 1.0], duration, 0.1, sampling)
    ck = FootprintChecker(occ, prims, VEH, polygons=polys, kernels=KERNELS, pose_step=res / 2.0, kappa_max=0.27)
    return ck, prims


@pytest.mark.slow
@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.sampled_from([0.05, 0.1]))
def test_branch_hits_equal_a_pose_by_pose_check(seed, res):
    """branch_hits (edge-by-edge certificates from the start pose and along the branch) gives the first failing
    pose of every branch as checking each pose in turn does (obstacles too large for an edge to fit inside the
    rectangle, where the solid-rectangle test and the boundary test agree)."""
    rng = np.random.default_rng(seed)
    polys = []
    for _ in range(int(rng.integers(1, 4))):
        c, s = math.cos(a := float(rng.uniform(-3, 3))), math.sin(a)
        w, l = rng.uniform(5.5, 8.0, 2) / 2
        corners = np.array([[-l, -w], [l, -w], [l, w], [-l, w]]) @ np.array([[c, -s], [s, c]]).T
        polys.append(corners + rng.uniform(0.0, SIZE, 2))
    ck, prims = _branch_checker(polys, res, [-0.75, -0.3, 0.0, 0.4, 0.75], 1.0)
    starts = [p for p in random_poses(rng, polys, 120) if ck.pose_free(p)][:30]
    n_full = n_cut = 0
    for pose in starts:
        x, y, psi = map(float, pose)
        got = list(ck.first_hits(x, y, psi, math.cos(psi), math.sin(psi)))
        want = ck.free_prefix(pose).tolist()
        assert got == want, (pose, got, want)
        free = ck.free_list(x, y, psi, math.cos(psi), math.sin(psi))
        assert free == [p for p, k in enumerate(want) if k == prims.n_fine]
        n_full += sum(k == prims.n_fine for k in want)
        n_cut += sum(0 < k < prims.n_fine for k in want)
    assert not starts or n_full + n_cut > 0


def _branches_match_pose_by_pose(ck, starts, n_fine: int) -> int:
    """Every start's branch check equals the pose-by-pose check's; how many branches were cut short."""
    n_cut = 0
    for pose in starts:
        x, y, psi = map(float, pose)
        got = list(ck.first_hits(x, y, psi, math.cos(psi), math.sin(psi)))
        want = ck.free_prefix(pose).tolist()
        assert got == want, (pose, got, want)
        n_cut += sum(0 < k < n_fine for k in want)
    return n_cut


@pytest.mark.slow
@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.sampled_from([0.05, 0.1]))
def test_branch_hits_follow_many_near_edges(seed, res):
    """branch_hits follows the edges near a branch one by one (re-measuring each only where its last distance no
    longer proves it clear): on a cluttered lot of walls and slabs, starts hugging them, it gives every branch's
    first failing pose as checking each pose in turn does.  (No polygon fits inside the rectangle: each is longer
    than the car's diagonal, so the solid-rectangle and the boundary tests agree.)"""
    rng = np.random.default_rng(seed)
    polys = []
    for _ in range(int(rng.integers(4, 12))):
        c, s = math.cos(a := float(rng.uniform(-3, 3))), math.sin(a)
        l, w = float(rng.uniform(5.2, 9.0)) / 2, float(rng.uniform(0.15, 3.0)) / 2
        corners = np.array([[-l, -w], [l, -w], [l, w], [-l, w]]) @ np.array([[c, -s], [s, c]]).T
        polys.append(corners + rng.uniform(0.0, SIZE, 2))
    ck, prims = _branch_checker(polys, res, [-0.75, -0.4, 0.0, 0.25, 0.75], 1.5)
    starts = [p for p in near_poses(rng, polys, 80, band=0.25) if ck.pose_free(p)][:25]
    n_cut = _branches_match_pose_by_pose(ck, starts, prims.n_fine)
    assert not starts or n_cut > 0


@pytest.mark.parametrize("res", [0.05, 0.1])
def test_branch_hits_keep_the_nearest_of_many_edges(res):
    """Beside a comb of thin walls (more edges near the car than branch_hits follows one by one: it keeps the
    nearest and bounds the rest together), every branch's first failing pose is the pose-by-pose check's."""
    polys = [np.array([[x, 6.0], [x + 0.12, 6.0], [x + 0.12, 11.9], [x, 11.9]]) for x in np.arange(0.3, 11.5, 0.3)]
    ck, prims = _branch_checker(polys, res, [-0.75, -0.4, 0.0, 0.25, 0.75], 2.5)
    near = ck._box_reach - math.hypot((VEH.front_extent - VEH.rear_extent) / 2.0, VEH.half_width)
    rng = np.random.default_rng(7)
    poses = np.column_stack([rng.uniform(2.0, 9.0, 600), rng.uniform(2.0, 5.5, 600), rng.uniform(-3.2, 3.2, 600)])
    starts = []
    for p in poses:  # free, with more edges near the car than the 32 followed one by one
        r = ck.rectangle(p)
        d = segment_distance(r[:, None], np.roll(r, -1, 0)[:, None], ck.edges.a[None, :-1], ck.edges.b[None, :-1])
        if (d.min(axis=0) < near).sum() > 32 and ck.pose_free(p):
            starts.append(p)
    assert len(starts) >= 10
    n_cut = _branches_match_pose_by_pose(ck, starts, prims.n_fine)
    assert n_cut > 0


def test_other_heuristics_are_left_alone():
    from hastar_cli.planning.heuristics import HolonomicHeuristic, MaxHeuristic, ReedsSheppHeuristic, compile_heuristic
    from hastar_cli.planning.search import QuadraticHeuristic

    _, polys, occ = lot(1, 0.1)
    goal = np.array([5.0, 5.0, 0.0])
    q = QuadraticHeuristic(goal, np.eye(3))
    assert compile_heuristic(q, KERNELS) is q
    swapped = MaxHeuristic(HolonomicHeuristic(occ, goal, 0.9), ReedsSheppHeuristic(goal, 3.0, "both"))
    assert compile_heuristic(swapped, KERNELS) is swapped  # np.maximum's argument order: not compiled
    assert compile_heuristic(None, KERNELS) is None


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("reach", [0.0, 0.4, 3.3])
def test_edge_index_buckets_match_numpy(seed, reach):
    # edge_buckets (each edge against the buckets near it) lists what the numpy code finds row by row.
    from hastar_cli.planning.collision.footprint import EdgeIndex, point_segment_distance

    _, polys, _ = lot(seed, 0.1, n_max=8)
    for w, h, bucket in ((SIZE, SIZE, 1.0), (SIZE + 0.37, SIZE - 2.1, 0.7)):
        a = EdgeIndex(polys, w, h, reach, bucket=bucket, lib=None)
        b = EdgeIndex(polys, w, h, reach, bucket=bucket, lib=KERNELS)
        assert np.array_equal(a.table, b.table) and np.array_equal(a.a, b.a) and np.array_equal(a.b, b.b)
        pts = np.random.default_rng(seed).uniform(0.0, min(w, h), (50, 2))  # on the map
        for p, ids in zip(pts, b.near(pts)):  # every edge within reach of a point on the map is listed for it
            near = point_segment_distance(p[None, :], b.a[:-1], b.b[:-1]) <= reach
            assert set(np.flatnonzero(near)) <= set(ids.tolist())

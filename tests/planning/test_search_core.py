"""The search core (compiled or not) and the fast checker give the straightforward code's answers.

:func:`~hastar_cli.planning.search.search` against ``tests/reference_impl.reference_search`` (same
tree, same counts, same outcome) on random lots, starts and goals; the compiled module against the same
source run as Python; ``CenterlineChecker`` against the dense point-by-point check on random poses
(including poses at and past the map edge); Eq. 10's scalar form against the array code.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference_impl import backend_params, reference_free_prefix, reference_search

from hastar_cli.geometry.vehicle import Vehicle, wrap_angle
from hastar_cli.native.kernels import KERNELS
from hastar_cli.planning import search as core
from hastar_cli.planning.cost import heuristic_cost, quadratic_rows, quadratic_terms
from hastar_cli.planning.occupancy import GridSpec, build_occupancy
from hastar_cli.planning.primitives import CenterlineChecker, DenseCenterlineChecker, build_primitives, sampling_plan
from hastar_cli.planning.search import QuadraticHeuristic, SearchSettings, search


@functools.cache
def interpreted_core():
    """hastar_cli/planning/search.py imported as plain Python (what runs when the core is not compiled)."""
    import importlib.util
    import sys
    from pathlib import Path

    path = Path(core.__file__).with_name("search.py")
    spec = importlib.util.spec_from_file_location("hastar_search_interpreted", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # dataclasses look their module up there
    spec.loader.exec_module(mod)
    return mod


#: The checker's two implementations: numpy, and the compiled kernel when it is built (pip install).
BACKENDS = backend_params()

VEH = Vehicle(2.896, 4.878, 1.935, 0.991, 0.75)


def _rect(cx, cy, ln, wd, hd):
    c, s = math.cos(hd), math.sin(hd)
    local = np.array([[-ln, -wd], [ln, -wd], [ln, wd], [-ln, wd]]) / 2
    return local @ np.array([[c, -s], [s, c]]).T + [cx, cy]


def _world(boxes, res=0.1, steering=(-0.75, -0.35, 0.0, 0.35, 0.75), speed=-1.0, size=(24.0, 16.0)):
    grid = GridSpec(size[0], size[1], res)
    sampling = sampling_plan(VEH, res, VEH.max_curvature)
    occ = build_occupancy(grid, [_rect(*b) for b in boxes], VEH.half_width + sampling.margin)
    prims = build_primitives(VEH, list(steering), [speed], 1.0, 0.1, sampling)
    return occ, prims


def _settings(max_expansions=400):
    return SearchSettings(
        Q=np.diag([1.0, 5.0, 1.0]),
        k_a=0.1,
        goal_position_tol=0.3,
        goal_heading_tol=0.05,
        xy_cell=0.5,
        heading_cell=math.radians(5.0),
        max_expansions=max_expansions,
        time_limit=1e9,
    )


def _same_outcome(a, b):
    assert (a.status, a.reason, a.goal_node, a.goal_sample) == (b.status, b.reason, b.goal_node, b.goal_sample)
    assert (a.expansions, a.generated, a.collision_free, a.pruned) == (
        b.expansions,
        b.generated,
        b.collision_free,
        b.pruned,
    )
    ta, tb = a.tree, b.tree
    assert ta.parent == tb.parent and ta.prim == tb.prim and ta.n_actions == tb.n_actions
    assert ta.cost == tb.cost and ta.heuristic == tb.heuristic  # exact float equality
    assert all(np.array_equal(p, q) for p, q in zip(ta.pose, tb.pose)) and len(ta.pose) == len(tb.pose)
    assert tb.branch[0] is None and ta.branch[0] is None
    assert all(np.array_equal(p, q) for p, q in zip(ta.branch[1:], tb.branch[1:]))


boxes = st.lists(
    st.tuples(st.floats(2, 22), st.floats(2, 14), st.floats(0.5, 5), st.floats(0.5, 3), st.floats(-math.pi, math.pi)),
    max_size=5,
)
poses = st.tuples(st.floats(3, 21), st.floats(3, 13), st.floats(-math.pi, math.pi))


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=20, deadline=None)
@given(boxes, poses, poses, st.sampled_from([-1.0, 1.0]))
def test_core_search_equals_reference_search(backend, bx, start, goal, speed):
    occ, prims = _world(bx, speed=speed)
    start, goal = np.array(start), np.array(goal)
    ref = reference_search(start, goal, prims, DenseCenterlineChecker(occ, prims), _settings())
    fast = search(start, goal, prims, CenterlineChecker(occ, prims, kernels=backend), _settings())
    _same_outcome(fast, ref)


def test_core_search_equals_reference_reaching_the_goal():
    # Goal = the end of a short primitive sequence from the start: the goal test must fire identically.
    occ, prims = _world([(12.0, 2.0, 6.0, 2.0, 0.0)])
    start = np.array([8.0, 8.0, 0.3])
    goal = start.copy()
    for p in (0, 0, 4, 2):
        end = prims.primitives[p].samples[-1]
        c, s = math.cos(goal[2]), math.sin(goal[2])
        goal = np.array([goal[0] + c * end[0] - s * end[1], goal[1] + s * end[0] + c * end[1], goal[2] + end[2]])
    ref = reference_search(start, goal, prims, DenseCenterlineChecker(occ, prims), _settings(3000))
    fast = search(start, goal, prims, CenterlineChecker(occ, prims), _settings(3000))
    assert ref.status == "success"
    _same_outcome(fast, ref)


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("res", [0.05, 0.1, 0.137])
def test_fast_checker_equals_dense_check_on_random_poses(res, backend):
    rng = np.random.default_rng(int(res * 1000))
    bx = [
        (rng.uniform(2, 22), rng.uniform(2, 14), rng.uniform(0.3, 5), rng.uniform(0.3, 3), rng.uniform(-3, 3))
        for _ in range(8)
    ]
    occ, prims = _world(bx, res=res, speed=float(rng.choice([-1.0, 1.5])))
    fast = CenterlineChecker(occ, prims, kernels=backend)
    shape = (len(prims.primitives), prims.n_fine, prims.n_points)
    # Random poses over the grid and up to 3 m past its edge (beyond the 1 m reach: the dense fallback).
    pts = np.column_stack([rng.uniform(-3, 27, 2000), rng.uniform(-3, 19, 2000), rng.uniform(-7, 7, 2000)])
    n_free = 0
    for pose in pts:
        want = reference_free_prefix(occ.inflated, res, prims.all_points, shape, pose)
        assert np.array_equal(fast.free_prefix(pose), want)
        assert np.array_equal(fast.free_branches(pose), want >= shape[1])
        x, y, p = (float(v) for v in pose)
        assert fast.free_list(x, y, p, math.cos(p), math.sin(p)) == np.flatnonzero(want >= shape[1]).tolist()
        n_free += int((want >= shape[1]).sum())
    assert 0 < n_free < len(pts) * shape[0]  # both answers occur


@pytest.mark.parametrize("backend", BACKENDS)
def test_fast_checker_still_finds_thin_obstacles(backend):
    # A 1-cell-wide wall: a group anchor near it is never "proven free", so no collision is skipped.
    grid = GridSpec(20.0, 12.0, 0.05)
    sampling = sampling_plan(VEH, 0.05, VEH.max_curvature)
    wall = np.array([[10.0, 0.0], [10.01, 0.0], [10.01, 12.0], [10.0, 12.0]])
    occ = build_occupancy(grid, [wall], VEH.half_width + sampling.margin)
    prims = build_primitives(VEH, [-0.75, 0.0, 0.75], [1.0], 1.0, 0.1, sampling)
    fast, dense = CenterlineChecker(occ, prims, kernels=backend), DenseCenterlineChecker(occ, prims)
    for x in np.linspace(2.0, 6.5, 91):
        pose = np.array([x, 6.0, 0.0])
        assert np.array_equal(fast.free_prefix(pose), dense.free_prefix(pose))
    assert fast.free_branches(np.array([2.0, 6.0, 0.0])).all()
    assert not fast.free_branches(np.array([5.0, 6.0, 0.0])).any()  # the front bumper reaches the wall band


@pytest.mark.slow
@settings(max_examples=200)
@given(
    st.tuples(st.floats(-1e4, 1e4), st.floats(-1e4, 1e4), st.floats(-50, 50)),
    st.sampled_from([np.diag([1.0, 5.0, 1.0]), np.array([[2.0, 0.3, 0.0], [0.3, 1.0, -0.2], [0.0, -0.2, 0.5]])]),
)
def test_quadratic_heuristic_is_eq_10_bit_for_bit(pose, Q):
    goal = np.array([3.0, -2.0, 1.0])
    want = float(heuristic_cost(np.array([pose]), goal, Q)[0])
    assert QuadraticHeuristic(goal, Q).value(*pose) == want
    assert interpreted_core().QuadraticHeuristic(goal, Q).value(*pose) == want


def test_quadratic_heuristic_wraps_the_heading_edge_values():
    goal = np.zeros(3)
    Q = np.diag([0.0, 0.0, 1.0])
    for a in (math.pi, -math.pi, 3 * math.pi, -3 * math.pi, 0.0, -0.0, 2 * math.pi, np.nextafter(math.pi, 4)):
        assert QuadraticHeuristic(goal, Q).value(0.0, 0.0, float(a)) == float(wrap_angle(a)) ** 2


@pytest.mark.slow
@settings(max_examples=200)
@given(
    st.lists(st.tuples(st.floats(-50, 50), st.floats(-50, 50), st.floats(-7, 7)), min_size=1, max_size=9),
    st.sampled_from([np.diag([1.0, 5.0, 1.0]), np.array([[2.0, 0.3, 0.0], [0.3, 1.0, -0.2], [0.0, -0.2, 0.5]])]),
)
def test_quadratic_order_is_einsums_and_the_scalar_terms(rows, Q):
    e = np.array(rows)
    got = quadratic_rows(e, Q)
    assert np.array_equal(got, np.einsum("ni,ij,nj->n", e, Q, e))  # what the search used before
    for k, row in enumerate(e.tolist()):
        acc = 0.0
        for i, j, q in quadratic_terms(Q):
            acc += (row[i] * q) * row[j]
        assert acc == got[k]


@pytest.mark.skipif(KERNELS is None, reason="hastar_cli.native._kernels not built")
@settings(max_examples=40)
@given(st.integers(1, 17), st.integers(1, 23), st.floats(0.0, 0.6), st.integers(0, 2**31))
def test_chebyshev_field_is_the_capped_chessboard_distance(ny, nx, density, seed):
    occ = np.random.default_rng(seed).random((ny, nx)) < density
    got = np.empty((ny, nx), dtype=np.uint8)
    KERNELS.chebyshev_field(occ, ny, nx, got)
    # Brute force: distance to the nearest occupied cell, the outside of the array counting as occupied.
    iy, ix = np.mgrid[0:ny, 0:nx]
    edge = np.minimum.reduce([iy + 1, ny - iy, ix + 1, nx - ix])
    want = edge.copy()
    for oy, ox in np.argwhere(occ):
        want = np.minimum(want, np.maximum(abs(iy - oy), abs(ix - ox)))
    assert np.array_equal(got, np.minimum(want, 255))


def _rolled_goal(prims, start, seq):
    goal = np.array(start, dtype=float)
    for p in seq:
        end = prims.primitives[p].samples[-1]
        c, s = math.cos(goal[2]), math.sin(goal[2])
        goal = np.array([goal[0] + c * end[0] - s * end[1], goal[1] + s * end[0] + c * end[1], goal[2] + end[2]])
    return goal


@pytest.mark.slow
@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    boxes,
    poses,
    st.lists(st.integers(0, 4), min_size=0, max_size=6),
    st.sampled_from([-1.0, 1.0]),
    st.sampled_from([np.diag([1.0, 5.0, 1.0]), np.array([[1.0, 0.3, 0.0], [0.3, 2.0, -0.2], [0.0, -0.2, 0.5]])]),
    st.integers(1, 600),
    st.sampled_from([0.5, 0.37]),
)
def test_compiled_core_equals_the_same_source_interpreted(bx, start, seq, speed, Q, max_exp, xy_cell):
    # The module as built (compiled when Cython was there) against search.py run as Python, on the same
    # checker: goals made by rolling out primitives (so the goal test fires), random goals (no_path, best
    # partial), budgets.  Same IEEE operations in the same order: the same tree, float for float.
    occ, prims = _world(bx, speed=speed)
    start = np.array(start)
    goal = _rolled_goal(prims, start, seq)
    st_ = SearchSettings(
        Q=Q,
        k_a=0.1,
        goal_position_tol=0.3,
        goal_heading_tol=0.05,
        xy_cell=xy_cell,
        heading_cell=math.radians(5.0),
        max_expansions=max_exp,
        time_limit=1e9,
    )
    checker = CenterlineChecker(occ, prims)
    compiled = search(start, goal, prims, checker, st_)
    python_loop = interpreted_core().search(start, goal, prims, checker, st_)
    _same_outcome(compiled, python_loop)


def test_search_stops_on_time_limit_and_budget():
    occ, prims = _world([(20.0, 3.0, 2.0, 2.0, 0.0)])
    start, goal = np.array([12.0, 8.0, 0.0]), np.array([3.0, 3.0, 2.0])
    s0 = _settings(50)
    out = search(start, goal, prims, CenterlineChecker(occ, prims), s0)
    assert out.status == "no_path" and out.reason == "max_expansions (50) reached" and out.expansions == 50
    from dataclasses import replace

    out = search(start, goal, prims, CenterlineChecker(occ, prims), replace(s0, time_limit=-1.0))
    assert out.status == "no_path" and out.reason == "time_limit (-1 s) reached" and out.expansions == 0


@pytest.mark.slow
def test_without_cython_or_the_build_the_same_source_runs_and_says_so(tmp_path):
    """No Cython installed, compiled code switched off: search.py imports through the shim, plans the paper
    lot to the golden path, and the backend note names what is missing."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    code = f"""
import os, sys
sys.modules["cython"] = None  # as if Cython were not installed
os.environ["HASTAR_PURE_NUMPY"] = "1"
import hastar_cli.planning.search as s
from hastar_cli.native.kernels import backend_name, backend_warning
assert s.__file__.endswith("search.py") and not s.cython.compiled, s.__file__
from hastar_cli.io.plan_files import plan_files
from hastar_cli.planning.planner import plan
from hastar_cli.scenario.loader import load_scenario
sc = load_scenario({str(root / "scenarios" / "paper_reverse_parking.yaml")!r})
files = plan_files(plan(sc), sc)
assert files["path.csv"] == open({str(root / "tests" / "golden" / "paper_path.csv")!r}).read()
print(backend_name())
print(backend_warning())
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp_path)
    name, note = out.stdout.strip().splitlines()
    # asked for (HASTAR_PURE_NUMPY): named by --version, no "missing" note on every plan
    assert "interpreted" in name and "HASTAR_PURE_NUMPY" in name and note == "None"


_coord = st.one_of(st.floats(-50.0, 50.0), st.floats(-1e8, 1e8), st.sampled_from([0.0, -0.0, 0.4, -0.4, 1e7, -1e7]))


@pytest.mark.parametrize("impl", ["compiled", "interpreted"])
@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(_coord, _coord, st.floats(-10.0, 10.0), st.floats(0.0, 100.0)), min_size=1, max_size=400),
    st.sampled_from([0.4, 0.05, 1e-3]),
    st.sampled_from([math.radians(5.0), 0.3, 1e-4]),
)
def test_cell_table_is_a_dict_of_cells(impl, ops, xy_cell, h_cell):
    """The revisit table (compiled: open addressing over packed ints, growing past half full) answers as a dict
    keyed by the cell would: +inf for a cell never reached, else the last J put there -- poses beyond the packing
    range (|x| / xy_cell >= 2^24, or more than 8192 headings) included."""
    mod = core if impl == "compiled" else interpreted_core()
    n_heading = max(1, int(math.ceil(2 * math.pi / h_cell - 1e-9)))
    table = mod._CellCosts(xy_cell, h_cell, n_heading)

    def cell(x, y, p):
        return (
            math.floor(x / xy_cell),
            math.floor(y / xy_cell),
            int(math.floor((p % (2 * math.pi)) / h_cell)) % n_heading,
        )

    model: dict = {}
    for x, y, p, j in ops * 6:  # repeats: every put after the first of a pose replaces
        assert table.get(x, y, p) == model.get(cell(x, y, p), math.inf)
        table.put(x, y, p, j + len(model))
        model[cell(x, y, p)] = j + len(model)
    for x, y, p, _ in ops:
        assert table.get(x, y, p) == model[cell(x, y, p)]
    assert table.get(1e9 + 0.5, -3.0, 0.1) == model.get(cell(1e9 + 0.5, -3.0, 0.1), math.inf)


@pytest.mark.parametrize("impl", ["compiled", "interpreted"])
def test_cell_table_keeps_every_cell_as_it_grows(impl):
    """20,000 cells (the table starts with 4,096 slots and doubles past half full): each keeps its own J."""
    mod = core if impl == "compiled" else interpreted_core()
    table = mod._CellCosts(0.4, math.radians(5.0), 72)
    rng = np.random.default_rng(7)
    cells = {
        (int(a), int(b), int(c))
        for a, b, c in zip(*(rng.integers(-3000, 3000, 20_000) for _ in range(2)), rng.integers(0, 72, 20_000))
    }
    for k, (a, b, c) in enumerate(sorted(cells)):
        assert table.get((a + 0.5) * 0.4, (b + 0.5) * 0.4, (c + 0.5) * math.radians(5.0)) == math.inf
        table.put((a + 0.5) * 0.4, (b + 0.5) * 0.4, (c + 0.5) * math.radians(5.0), float(k))
    for k, (a, b, c) in enumerate(sorted(cells)):
        assert table.get((a + 0.5) * 0.4, (b + 0.5) * 0.4, (c + 0.5) * math.radians(5.0)) == float(k)
    assert table.get(0.4 * 3001.5, 0.0, 0.0) == math.inf

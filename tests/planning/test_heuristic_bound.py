"""The obstacle-aware heuristic is a lower bound of the length still to drive.

On small random lots the exact shortest rear-axle route is computed independently: the Euclidean
shortest path around the obstacles grown by the clearance every valid pose gives its rear axle (a
visibility graph over the grown obstacles' vertices, shapely for the geometry, scipy's Dijkstra).  Every
path the vehicle can drive is at least that long, so the heuristic must never exceed it.  The obstacles
are grown by a little less than that clearance (the polygonal buffer lies inside the round one, and the
margin keeps the reference route the shorter one), which only makes the test stricter.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import dijkstra

from hastar_cli.native.kernels import KERNELS
from hastar_cli.planning.heuristics import HolonomicHeuristic, compile_heuristic
from hastar_cli.planning.occupancy import GridSpec, build_occupancy

SIZE = (24.0, 16.0)
NEED = 0.9  # m: the rear-axle clearance a valid pose guarantees (footprint check: min(rear overhang, w/2))


def _box(cx, cy, ln, wd, hd):
    c, s = math.cos(hd), math.sin(hd)
    local = np.array([[-ln, -wd], [ln, -wd], [ln, wd], [-ln, wd]]) / 2
    return local @ np.array([[c, -s], [s, c]]).T + [cx, cy]


def shortest_route(a, b, grown) -> float:
    """Euclidean shortest path from a to b avoiding the interiors of ``grown`` (inf when there is none)."""
    blocked = shapely.union_all(grown) if grown else shapely.Polygon()
    inner = blocked.buffer(-1e-7) if not blocked.is_empty else blocked
    pts = [np.asarray(a, float), np.asarray(b, float)]
    for g in grown:
        pts.extend(np.asarray(g.exterior.coords)[:-1])
    pts = np.array(pts)
    inside = shapely.contains(inner, shapely.points(pts)) if not inner.is_empty else np.zeros(len(pts), bool)
    if inside[0] or inside[1]:
        return math.inf
    n = len(pts)
    i, j = np.triu_indices(n, 1)
    lines = shapely.linestrings(np.stack([pts[i], pts[j]], axis=1))
    ok = ~shapely.intersects(lines, inner) if not inner.is_empty else np.ones(len(i), bool)
    ok &= ~inside[i] & ~inside[j]
    w = np.zeros((n, n))
    d = np.hypot(*(pts[i] - pts[j]).T)
    w[i[ok], j[ok]] = np.maximum(d[ok], 1e-12)
    return float(dijkstra(w, directed=False, indices=0)[1])


def frame(r: float):
    """The bounds' outside grown by r: a thick frame around the lot."""
    return shapely.box(-50, -50, SIZE[0] + 50, SIZE[1] + 50).difference(shapely.box(r, r, SIZE[0] - r, SIZE[1] - r))


boxes = st.lists(
    st.tuples(st.floats(3, 21), st.floats(3, 13), st.floats(0.5, 6), st.floats(0.5, 4), st.floats(-math.pi, math.pi)),
    min_size=1,
    max_size=4,
)
points = st.tuples(st.floats(0.5, SIZE[0] - 0.5), st.floats(0.5, SIZE[1] - 0.5))


@pytest.mark.slow
@settings(max_examples=60, deadline=None, derandomize=True)
@given(boxes, points, st.lists(points, min_size=1, max_size=8), st.sampled_from([0.05, 0.1]))
def test_grid_heuristic_never_exceeds_the_shortest_route(bx, goal, queries, res):
    polys = [_box(*b) for b in bx]
    occ = build_occupancy(GridSpec(*SIZE, res), polys, 1.0)
    goal = np.array([*goal, 0.0])
    h = HolonomicHeuristic(occ, goal, NEED, kernels=None)
    compiled = compile_heuristic(h, KERNELS) if KERNELS is not None else h
    grown = [shapely.Polygon(p).buffer(NEED * 0.98, quad_segs=4) for p in polys]
    for q in queries:
        true = shortest_route(q, goal[:2], grown + [frame(NEED * 0.98)])
        for heur in (h, compiled):
            v = heur.value(q[0], q[1], 0.0)
            assert v <= true + 1e-9, (q, v, true)


def test_grid_heuristic_is_informative_around_a_wall():
    """Not vacuous: behind a wall it is far above the straight-line distance, and within 15 % of the route."""
    wall = np.array([[11.8, 0.0], [12.2, 0.0], [12.2, 12.0], [11.8, 12.0]])
    occ = build_occupancy(GridSpec(*SIZE, 0.05), [wall], 1.0)
    goal = np.array([18.0, 3.0, 0.0])
    h = HolonomicHeuristic(occ, goal, NEED, kernels=None)
    grown = [shapely.Polygon(wall).buffer(NEED, quad_segs=8), frame(NEED)]
    true = shortest_route((6.0, 3.0), goal[:2], grown)
    v = h.value(6.0, 3.0, 0.0)
    assert 12.0 + 3.0 < v <= true and v >= 0.85 * true

"""The optimised map builder and collision checker against the straightforward ones, bit for bit.

``reference_impl`` holds the code as it was before the speed work.  Any
difference -- one cell of the map, one pose of a free prefix -- fails here.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from reference_impl import backend_params, reference_clearance

from hastar_cli.planning.occupancy import GridSpec, build_occupancy


@pytest.fixture(params=backend_params(), autouse=True)
def backend(request, monkeypatch):
    """Every test here runs against both implementations (numpy, compiled)."""
    import hastar_cli.native.kernels

    monkeypatch.setattr(hastar_cli.native.kernels, "KERNELS", request.param)
    return request.param


def _rect(cx, cy, ln, wd, hd):
    c, s = math.cos(hd), math.sin(hd)
    local = np.array([[-ln, -wd], [ln, -wd], [ln, wd], [-ln, wd]]) / 2
    return local @ np.array([[c, -s], [s, c]]).T + [cx, cy]


def _star(cx, cy, r_in, r_out, n, rot):
    ang = rot + np.arange(2 * n) * math.pi / n
    rad = np.where(np.arange(2 * n) % 2 == 0, r_out, r_in)
    return np.column_stack([cx + rad * np.cos(ang), cy + rad * np.sin(ang)])


rects = st.builds(
    _rect, st.floats(-2, 14), st.floats(-2, 11), st.floats(0.05, 6), st.floats(0.05, 3), st.floats(-math.pi, math.pi)
)
stars = st.builds(
    _star,
    st.floats(0, 12),
    st.floats(0, 9),
    st.floats(0.1, 0.8),
    st.floats(0.9, 3.0),
    st.integers(3, 7),
    st.floats(0, 3),
)
grids = st.builds(
    lambda w, h, r: GridSpec(w, h, r),
    st.floats(2.0, 12.0),
    st.floats(2.0, 9.0),
    st.sampled_from([0.05, 0.1, 0.137, 0.2, 0.25]),
)


def assert_same_map(grid, polys, radius):
    occ = build_occupancy(grid, polys, radius)
    clearance, original, inflated = reference_clearance(grid, polys, radius)
    assert np.array_equal(occ.clearance, clearance)  # bit for bit, not approximately
    assert np.array_equal(occ.original, original)
    assert np.array_equal(occ.inflated, inflated)


@pytest.mark.slow
@settings(max_examples=60, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(grids, st.lists(st.one_of(rects, stars), min_size=0, max_size=6), st.floats(0.0, 1.5))
def test_map_matches_reference(grid, polys, radius):
    assert_same_map(grid, polys, radius)


def test_map_matches_reference_paper_like_lot():
    # Many equal rectangles (one batch), a wall, and near-degenerate slivers.
    polys = [_rect(1.5 + 2.7 * i, 2.75, 4.8, 1.9, 1.5708) for i in range(8)]
    polys.append(np.array([[0.0, 9.8], [20.0, 9.8], [20.0, 10.0], [0.0, 10.0]]))
    polys.append(np.array([[3.0, 6.0], [9.0, 6.0 + 1e-9], [9.0, 6.0 + 2e-9]]))
    assert_same_map(GridSpec(20.0, 10.0, 0.05), polys, 1.02)


def test_map_with_zero_length_edge_matches_reference():
    # build_occupancy accepts raw arrays; a repeated vertex is a zero-length edge (0/0 in the projection).
    poly = np.array([[1.0, 1.0], [3.0, 1.0], [3.0, 1.0], [3.0, 2.5], [1.0, 2.5]])
    assert_same_map(GridSpec(5.0, 4.0, 0.1), [poly, poly + 0.3], 0.4)


def test_map_large_window_is_split_and_still_matches(monkeypatch):
    import hastar_cli.planning.occupancy as occupancy

    monkeypatch.setattr(occupancy, "_MAX_WINDOW", 500)  # force many row blocks per polygon
    polys = [_rect(5.0, 4.0, 7.0, 5.0, 0.3), _star(8.0, 6.0, 0.5, 2.5, 5, 0.2)]
    assert_same_map(GridSpec(12.0, 9.0, 0.05), polys, 0.8)


@pytest.mark.parametrize("k", [1, 3, 5, 7])
def test_heuristic_coarse_grid_matches_the_definition(backend, k):
    # HolonomicHeuristic's coarse cells: free when some fine cell of the block has clearance + h > need.
    from hastar_cli.planning.heuristics import coarse_free

    polys = [_rect(4.0, 3.0, 5.0, 1.0, 0.4), _star(9.0, 6.5, 0.4, 1.8, 5, 0.1), _rect(11.5, 1.0, 0.3, 6.0, 1.2)]
    occ = build_occupancy(GridSpec(12.37, 8.91, 0.05), polys, 0.6)
    h = occ.grid.half_diagonal
    ny, nx = occ.shape
    for need in (0.0, 0.3, 0.62, float(occ.clearance_cap)):
        got = coarse_free(occ, k, need, backend)
        fine = occ.clearance + h > need
        want = np.array(
            [[fine[i : i + k, j : j + k].any() for j in range(0, nx, k)] for i in range(0, ny, k)], dtype=bool
        )
        assert got.dtype == bool and np.array_equal(got, want)

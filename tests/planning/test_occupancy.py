"""Occupancy: rasterization and inflation of known shapes; conservativeness as a property."""

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from hastar_cli.planning.occupancy import GridSpec, build_occupancy


def square(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def test_known_rectangle_cells():
    grid = GridSpec(10.0, 10.0, 1.0)  # 10 x 10 cells of 1 m
    occ = build_occupancy(grid, [square(3.0, 3.0, 5.0, 5.0)], inflation_radius=0.0)
    # Cells touched by [3,5]^2 (cell centres within h of it): ix, iy in 2..5 (boundary cells touch it).
    expected = np.zeros((10, 10), dtype=bool)
    expected[3:5, 3:5] = True  # centres inside
    # Edge-adjacent cells have centres 0.5 m away < h = 0.707: occupied.
    expected[2, 3:5] = expected[5, 3:5] = expected[3:5, 2] = expected[3:5, 5] = True
    # Diagonal corner cells: centre 0.707 m from the corner = h: occupied (touching counts).
    expected[2, 2] = expected[2, 5] = expected[5, 2] = expected[5, 5] = True
    # Grid border cells are within h of the outside of the bounds.
    border = np.zeros_like(expected)
    border[0, :] = border[-1, :] = border[:, 0] = border[:, -1] = True
    assert np.array_equal(occ.original, expected | border)


def test_inflation_grows_by_radius():
    grid = GridSpec(20.0, 20.0, 0.1)
    occ = build_occupancy(grid, [square(9.0, 9.0, 11.0, 11.0)], inflation_radius=1.0)
    row = occ.inflated[100]  # y = 10.05, through the middle of the square
    xs = (np.nonzero(row[20:180])[0] + 20 + 0.5) * 0.1
    # Occupied where the centre is within R + h of the square: x in [9 - 1.0707, 11 + 1.0707].
    assert xs.min() >= 9.0 - 1.0 - 0.0708 - 1e-9 and xs.min() <= 9.0 - 1.0 - 0.0707 + 0.1
    assert xs.max() <= 11.0 + 1.0 + 0.0708 and xs.max() >= 11.0 + 1.0 + 0.0707 - 0.1


polys = st.builds(
    lambda cx, cy, ln, wd, hd: (cx, cy, ln, wd, hd),
    st.floats(2, 18),
    st.floats(2, 18),
    st.floats(0.05, 6),
    st.floats(0.05, 3),
    st.floats(-math.pi, math.pi),
)


@pytest.mark.slow
@given(
    polys,
    st.floats(0.02, 0.5),
    st.floats(0.0, 1.2),
    st.lists(st.tuples(st.floats(0, 20), st.floats(0, 20)), min_size=1, max_size=30),
)
def test_inflation_is_conservative(rect, res, radius, points):
    """Any point within R of a polygon (or outside the bounds) falls in an inflated-occupied cell."""
    cx, cy, ln, wd, hd = rect
    c, s = math.cos(hd), math.sin(hd)
    local = np.array([[-ln, -wd], [ln, -wd], [ln, wd], [-ln, wd]]) / 2
    poly = local @ np.array([[c, -s], [s, c]]).T + [cx, cy]
    grid = GridSpec(20.0, 20.0, res)
    occ = build_occupancy(grid, [poly], inflation_radius=radius)
    sp = shapely.Polygon(poly)
    pts = np.array(points)
    d = np.array([sp.distance(shapely.Point(p)) for p in pts])
    to_edge = np.minimum.reduce([pts[:, 0], 20 - pts[:, 0], pts[:, 1], 20 - pts[:, 1]])
    close = (d <= radius) | (to_edge <= radius)
    occupied = occ.occupied_at(pts)
    assert occupied[close].all()
    # And the original map covers every point inside the polygon.
    inside = np.array([sp.covers(shapely.Point(p)) for p in pts])
    ix = np.clip(np.floor(pts[:, 0] / res).astype(int), 0, grid.nx - 1)
    iy = np.clip(np.floor(pts[:, 1] / res).astype(int), 0, grid.ny - 1)
    assert occ.original[iy, ix][inside].all()

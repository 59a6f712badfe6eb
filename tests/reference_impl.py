"""The straightforward implementations the fast ones must match bit for bit.

Copied verbatim (modulo names) from the code as it was before the speed work,
so that tests can compare the optimised map builder and collision checker
against them on random inputs.
"""

from __future__ import annotations

import math

import numpy as np

from hastar_cli.geometry import point_polygon_distance


def reference_clearance(grid, polygons, inflation_radius):
    """(clearance, original, inflated) exactly as build_occupancy computed them before the speed work."""
    h = grid.half_diagonal
    res = grid.resolution
    cap = inflation_radius + h + res
    cx = grid.centers_x()
    cy = grid.centers_y()
    dx = np.minimum(cx, grid.width - cx)
    dy = np.minimum(cy, grid.height - cy)
    clearance = np.minimum(dy[:, None], dx[None, :]).astype(np.float64)
    np.minimum(clearance, cap, out=clearance)
    for poly in polygons:
        lo = poly.min(axis=0) - cap
        hi = poly.max(axis=0) + cap
        ix0 = max(0, int(math.floor(lo[0] / res)))
        ix1 = min(grid.nx, int(math.ceil(hi[0] / res)) + 1)
        iy0 = max(0, int(math.floor(lo[1] / res)))
        iy1 = min(grid.ny, int(math.ceil(hi[1] / res)) + 1)
        if ix0 >= ix1 or iy0 >= iy1:
            continue
        gx, gy = np.meshgrid(cx[ix0:ix1], cy[iy0:iy1])
        pts = np.column_stack([gx.ravel(), gy.ravel()])
        d = point_polygon_distance(pts, poly).reshape(gx.shape)
        window = clearance[iy0:iy1, ix0:ix1]
        np.minimum(window, d, out=window)
    eps = 1e-9  # the thresholds as build_occupancy defines them (widened by a few ulps)
    return (clearance, clearance <= h * (1 + eps) + eps * res,
            clearance <= (inflation_radius + h) * (1 + eps) + eps * res)


def reference_free_prefix(inflated, resolution, all_points, shape, pose):
    """The dense centerline check: every sample's cell looked up, off-grid = occupied."""
    flat = inflated.ravel()
    ny, nx = inflated.shape
    inv_res = 1.0 / resolution
    lx = all_points[:, 0].copy()
    ly = all_points[:, 1].copy()
    x0, y0, p0 = float(pose[0]), float(pose[1]), float(pose[2])
    c, s = math.cos(p0), math.sin(p0)
    wx = x0 + c * lx - s * ly
    wy = y0 + s * lx + c * ly
    ix = np.floor(wx * inv_res).astype(np.int64)
    iy = np.floor(wy * inv_res).astype(np.int64)
    off = (ix < 0) | (ix >= nx) | (iy < 0) | (iy >= ny)
    idx = np.where(off, 0, iy * nx + ix)
    hit = (flat[idx] | off).reshape(shape).any(axis=2)
    return np.where(hit.any(axis=1), hit.argmax(axis=1), shape[1])


def backend_params():
    """pytest params for the two implementations: numpy, and the compiled kernels when built."""
    import pytest

    from hastar_cli.kernels import KERNELS

    return [pytest.param(None, id="numpy"),
            pytest.param(KERNELS, id="compiled",
                         marks=pytest.mark.skipif(KERNELS is None, reason="hastar_cli._kernels not built"))]

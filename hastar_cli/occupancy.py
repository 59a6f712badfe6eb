"""Binary occupancy map: rasterize the lot's polygons and inflate them (paper, Fig. 6 and 8).

All coordinates here are in the *local* frame: the bounds' lower-left corner
is the origin, so maps far from the origin (UTM) keep full precision.

Cell (iy, ix) covers [ix*res, (ix+1)*res) x [iy*res, (iy+1)*res); its centre
is ((ix+0.5)*res, (iy+0.5)*res).  h = res/sqrt(2) is the half-diagonal: every
point of a cell lies within h of its centre.

Conservative by construction (why the margins are what they are):
  * ``original`` -- a cell is occupied when its centre is within h of an
    obstacle (or outside the bounds): every cell the polygon touches is
    occupied (Fig. 8a).
  * ``inflated`` -- a cell is occupied when its centre is within R + h of an
    obstacle or of the region outside the bounds, with exact point-to-polygon
    distances.  So every point p of a *free* cell has clearance > R.
    The collision check requires R = w/2 + d, where d bounds how far any point
    of the continuously swept centerline can be from a checked sample (see
    :func:`hastar_cli.collision.sampling_margin`).  A swept centerline point q is
    then within d of a checked sample p with clearance > w/2 + d, so
    clearance(q) > w/2 and the vehicle rectangle -- contained in the
    centerline dilated by w/2 -- never touches an obstacle (Fig. 6-7).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .geometry import point_polygon_distance

#: Most cell centres measured against one polygon at a time (bounds working memory).
_CHUNK = 1 << 18


@dataclass(frozen=True)
class GridSpec:
    """Grid geometry in the local frame: ``nx`` x ``ny`` cells of ``resolution`` metres."""

    width: float  # m, xmax - xmin
    height: float  # m, ymax - ymin
    resolution: float  # m per cell

    @property
    def nx(self) -> int:
        return max(1, int(math.ceil(self.width / self.resolution - 1e-9)))

    @property
    def ny(self) -> int:
        return max(1, int(math.ceil(self.height / self.resolution - 1e-9)))

    @property
    def half_diagonal(self) -> float:
        return self.resolution / math.sqrt(2.0)

    def centers_x(self) -> np.ndarray:
        return (np.arange(self.nx) + 0.5) * self.resolution

    def centers_y(self) -> np.ndarray:
        return (np.arange(self.ny) + 0.5) * self.resolution


@dataclass(frozen=True)
class OccupancyMap:
    """The rasterized lot.  Arrays are indexed [iy, ix]; True = occupied.

    ``clearance`` holds the exact distance (m) from each cell centre to the
    nearest obstacle or to the outside of the bounds, capped at ``clearance_cap``
    (values at the cap only mean "at least this far").
    """

    grid: GridSpec
    original: np.ndarray
    inflated: np.ndarray
    clearance: np.ndarray
    clearance_cap: float
    inflation_radius: float  # R: every point of a free inflated cell is farther than R from obstacles

    @property
    def shape(self) -> tuple[int, int]:
        return self.inflated.shape

    def occupied_at(self, xy: np.ndarray) -> np.ndarray:
        """Inflated-map lookup for local points (n, 2); points off the grid are occupied."""
        res = self.grid.resolution
        ix = np.floor(xy[:, 0] / res).astype(np.int64)
        iy = np.floor(xy[:, 1] / res).astype(np.int64)
        ny, nx = self.inflated.shape
        ok = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        out = np.ones(len(xy), dtype=bool)
        out[ok] = self.inflated[iy[ok], ix[ok]]
        return out


def build_occupancy(grid: GridSpec, polygons: list[np.ndarray], inflation_radius: float) -> OccupancyMap:
    """Rasterize ``polygons`` (local frame) and inflate them by ``inflation_radius`` (R, metres)."""
    h = grid.half_diagonal
    res = grid.resolution
    cap = inflation_radius + h + res
    cx = grid.centers_x()
    cy = grid.centers_y()
    # Distance from every centre to the outside of the bounds (exact, separable).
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
        # Row blocks of at most _CHUNK centres keep the work arrays small
        # (a polygon covering a 20 M-cell map would otherwise need GBs).
        rows = max(1, _CHUNK // (ix1 - ix0))
        for jy in range(iy0, iy1, rows):
            jy1 = min(iy1, jy + rows)
            gx, gy = np.meshgrid(cx[ix0:ix1], cy[jy:jy1])
            pts = np.column_stack([gx.ravel(), gy.ravel()])
            d = point_polygon_distance(pts, poly).reshape(gx.shape)
            window = clearance[jy:jy1, ix0:ix1]
            np.minimum(window, d, out=window)
    # The thresholds are widened by a few ulps' worth so that rounding in the
    # distance computation can never make a touching cell look free.
    eps = 1e-9
    original = clearance <= h * (1 + eps) + eps * res
    inflated = clearance <= (inflation_radius + h) * (1 + eps) + eps * res
    return OccupancyMap(grid, original, inflated, clearance, cap, inflation_radius)

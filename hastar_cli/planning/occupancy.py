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
    :func:`hastar_cli.planning.primitives.sampling_margin`).  A swept centerline point q is
    then within d of a checked sample p with clearance > w/2 + d, so
    clearance(q) > w/2 and the vehicle rectangle -- contained in the
    centerline dilated by w/2 -- never touches an obstacle (Fig. 6-7).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

try:  # the clip ufunc itself: np.clip's Python wrapper costs more than clipping a small window
    from numpy._core.umath import clip as _clip  # type: ignore[attr-defined]
except ImportError:  # numpy < 2
    from numpy.core.umath import clip as _clip  # type: ignore[no-redef]


@dataclass(frozen=True)
class GridSpec:
    """Grid geometry in the local frame: ``nx`` x ``ny`` cells of ``resolution`` metres."""

    width: float  # m, xmax - xmin
    height: float  # m, ymax - ymin
    resolution: float  # m per cell

    #: Cells of slack when counting whole cells in a width: a width is a difference of two bounds, which at
    #: UTM-sized coordinates (4e6 m) carries ~1e-9 m of rounding -- 1e-8 cells at 0.1 m, enough to count a map of
    #: 157 cells as 158 (a grid map at such an origin was refused for it).  1e-6 cells covers bounds up to
    #: ~1e8 m at 0.05 m cells; a map is never more than 1e-6 of a cell narrower than its bounds by it.
    CELL_SLACK = 1e-6

    @property
    def nx(self) -> int:
        return max(1, int(math.ceil(self.width / self.resolution - self.CELL_SLACK)))

    @property
    def ny(self) -> int:
        return max(1, int(math.ceil(self.height / self.resolution - self.CELL_SLACK)))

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
    clearance: np.ndarray
    clearance_cap: float
    inflation_radius: float  # R: every point of a free inflated cell is farther than R from obstacles

    # The thresholds are widened by a few ulps' worth so that rounding in the distance computation can never
    # make a touching cell look free.  Both maps are made on first use (the footprint check reads the clearance
    # only; the paper's check, the pictures and lot info read them).
    @functools.cached_property
    def original(self) -> np.ndarray:
        """Occupied cells of the lot itself: centre within h of an obstacle or outside the bounds."""
        return self.clearance <= self.grid.half_diagonal * (1 + _EPS) + _EPS * self.grid.resolution

    @functools.cached_property
    def inflated(self) -> np.ndarray:
        """Occupied cells of the inflated map: centre within R + h of an obstacle or outside the bounds."""
        h, res = self.grid.half_diagonal, self.grid.resolution
        return self.clearance <= (self.inflation_radius + h) * (1 + _EPS) + _EPS * res

    @property
    def shape(self) -> tuple[int, int]:
        return self.clearance.shape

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


#: Relative and absolute (in cells) widening of the occupancy thresholds against rounding.
_EPS = 1e-9
#: Cells per batch of polygon windows processed together (keeps the work arrays cache-sized).
_BATCH_CELLS = 60_000
#: Most cells of one polygon window measured at a time.
_MAX_WINDOW = 1 << 18


def build_occupancy(
    grid: GridSpec, polygons: list[np.ndarray], inflation_radius: float, cells: np.ndarray | None = None
) -> OccupancyMap:
    """Rasterize ``polygons`` (local frame) and inflate them by ``inflation_radius`` (R, metres).

    ``cells`` (bool, the grid's shape, [iy, ix]): occupied cells of a grid map, each the closed square the cell
    covers; their distances are exact too (:func:`hastar_cli.geometry.cells.cell_clearance`), so a grid map is
    rasterized and inflated exactly as the same squares given as polygons would be, without measuring each.

    ``clearance`` is min(cap, distance to the bounds' outside, distance to
    every polygon), each polygon's distance taken exactly (0 inside) on the
    cells of its bounding box grown by the cap; cells farther than the cap
    from a polygon are unaffected by it.  The distances are computed by
    :func:`polygon_window_distances`, several polygons at a time.
    """
    h = grid.half_diagonal
    res = grid.resolution
    cap = inflation_radius + h + res
    cx = grid.centers_x()
    cy = grid.centers_y()
    # Distance from every centre to the outside of the bounds (exact, separable), capped: one pass over the grid.
    dx = np.minimum(np.minimum(cx, grid.width - cx), cap)
    dy = np.minimum(np.minimum(cy, grid.height - cy), cap)
    from hastar_cli.native.kernels import KERNELS

    if KERNELS is not None and hasattr(KERNELS, "bounds_clearance"):  # the same minimum, compiled
        clearance = np.empty((len(dy), len(dx)))
        KERNELS.bounds_clearance(dx, dy, clearance)
    else:
        clearance = np.minimum(dy[:, None], dx[None, :])
    if cells is not None:
        from hastar_cli.geometry.cells import cell_clearance

        if cells.shape != (grid.ny, grid.nx):
            raise ValueError(f"cells {cells.shape} do not match the grid ({grid.ny}, {grid.nx})")
        cell_clearance(cells, res, cap, into=clearance)
    windows: dict[int, list[tuple[np.ndarray, int, int, int, int]]] = {}
    for w in polygon_windows(grid, polygons, cap):
        windows.setdefault(len(w[0]), []).append(w)
    if KERNELS is not None and windows:  # the same numbers, compiled (hastar_cli/native/_kernels.c)
        jobs = [w for group in windows.values() for w in group]
        verts = np.ascontiguousarray(np.concatenate([w[0] for w in jobs]), dtype=float)
        starts = np.cumsum([0] + [len(w[0]) for w in jobs]).astype(np.int64)
        wins = np.array([w[1:] for w in jobs], dtype=np.int64)
        KERNELS.polygon_clearance(clearance, grid.nx, grid.ny, res, cap + res, verts, starts, wins)
        windows = {}
    for group in windows.values():
        group.sort(key=lambda w: (w[2] - w[1], w[4] - w[3]))  # similar windows batch together
        k = 0
        while k < len(group):
            hh, ww = group[k][2] - group[k][1], group[k][4] - group[k][3]
            n = 1
            while k + n < len(group):
                h2 = max(hh, group[k + n][2] - group[k + n][1])
                w2 = max(ww, group[k + n][4] - group[k + n][3])
                if (n + 1) * h2 * w2 > _BATCH_CELLS:
                    break
                hh, ww, n = h2, w2, n + 1
            batch = group[k : k + n]
            k += n
            d = polygon_window_distances(
                np.stack([w[0] for w in batch]), [w[1] for w in batch], [w[3] for w in batch], hh, ww, res, cap + res
            )
            for (_, iy0, iy1, ix0, ix1), dg in zip(batch, d):
                window = clearance[iy0:iy1, ix0:ix1]
                np.minimum(window, dg[: iy1 - iy0, : ix1 - ix0], out=window)
    return OccupancyMap(grid, clearance, cap, inflation_radius)


def polygon_windows(
    grid: GridSpec, polygons: list[np.ndarray], cap: float
) -> list[tuple[np.ndarray, int, int, int, int]]:
    """(polygon, iy0, iy1, ix0, ix1): the cells each polygon is measured on -- its bounding box grown by ``cap``.

    Row blocks of at most ``_MAX_WINDOW`` cells bound the working memory (a polygon covering a 20 M-cell map
    would otherwise need GBs); a cell's value depends on its own centre only.  Within them each edge is
    measured on its own bounding box grown by ``cap`` and crossing-tested on the rows between its ends
    (:func:`polygon_window_distances`; :func:`hastar_cli.scenario.spec.estimate_work` counts those cells).
    """
    res = grid.resolution
    polys = [np.asarray(poly, dtype=float) for poly in polygons]
    if not polys:
        return []
    # Every polygon's bounding box at once (the same minima, maxima and roundings as one polygon at a time).
    sizes = [len(p) for p in polys]
    verts = np.concatenate(polys)
    first = np.cumsum([0] + sizes[:-1])
    lo = np.minimum.reduceat(verts, first, axis=0) - cap
    hi = np.maximum.reduceat(verts, first, axis=0) + cap
    ix0s = np.maximum(0, np.floor(lo[:, 0] / res)).astype(np.int64).tolist()
    ix1s = np.minimum(grid.nx, np.ceil(hi[:, 0] / res) + 1).astype(np.int64).tolist()
    iy0s = np.maximum(0, np.floor(lo[:, 1] / res)).astype(np.int64).tolist()
    iy1s = np.minimum(grid.ny, np.ceil(hi[:, 1] / res) + 1).astype(np.int64).tolist()
    out = []
    for poly, ix0, ix1, iy0, iy1 in zip(polys, ix0s, ix1s, iy0s, iy1s):
        if ix0 < ix1 and iy0 < iy1:
            rows = max(1, _MAX_WINDOW // (ix1 - ix0))
            for jy in range(iy0, iy1, rows):
                out.append((poly, jy, min(iy1, jy + rows), ix0, ix1))
    return out


def polygon_window_distances(
    # long: one vectorised pass over G polygons' edges; pieces would copy the window arrays between calls
    polys: np.ndarray,
    iy0: list[int],
    ix0: list[int],
    height: int,
    width: int,
    res: float,
    reach: float,
) -> np.ndarray:
    """Distances (m) from cell centres to polygons, 0 inside, for G polygons of m vertices at once.

    ``polys`` is (G, m, 2).  Polygon g is evaluated on the window of
    ``height`` x ``width`` cells whose lower-left cell is (iy0[g], ix0[g]); cell
    (iy, ix) has its centre at ((ix + 0.5) res, (iy + 0.5) res), as in
    :class:`GridSpec` (cells past the grid are allowed and simply computed).
    Returns (G, height, width).

    Where a cell centre is within ``reach`` of the polygon the value is bit for
    bit what :func:`~hastar_cli.geometry.distance.point_polygon_distance` gives for it
    (the map must not change by a single cell); elsewhere it is only
    guaranteed to exceed ``reach`` (it may be inf).

    Why the bits match: every per-point, per-edge value is formed with the
    same floating-point operations in the same grouping as the reference (IEEE
    addition and multiplication are commutative, so operand order does not
    matter, and broadcasting does not change the arithmetic of an element);
    the projection terms ``(px - ax) ex`` and ``(py - ay) ey`` are computed once
    per column and once per row.  The minimum over edges is taken on squared
    distances and the square root applied once, as in the reference, and sqrt
    is monotonic -- so leaving an edge out changes nothing at a point whose
    final minimum comes from another edge that is at least as close.

    What is left out: an edge is evaluated only on the cells of its bounding
    box grown by ``reach`` (rounded outwards by a cell); every other cell is
    farther than ``reach`` from that edge.  A point within ``reach`` of the
    polygon therefore gets every edge that can attain its minimum, and a point
    with no edge within ``reach`` keeps inf.  The even-odd crossing test (a
    ray towards +x, as in the reference) decides every cell; its intersection
    abscissa depends on the row alone.  It runs on the rows between the edge's end heights only: on every
    other row the edge does not span the row, and toggles nothing.
    """
    polys = np.asarray(polys, dtype=float)
    G, m = polys.shape[0], polys.shape[1]
    oy = np.asarray(iy0, dtype=float)[:, None, None]
    ox = np.asarray(ix0, dtype=float)[:, None, None]
    py = (np.arange(height)[None, :, None] + oy + 0.5) * res  # (G, H, 1), = GridSpec.centers_y() values
    px = (np.arange(width)[None, None, :] + ox + 0.5) * res  # (G, 1, W)
    a = polys
    b = np.roll(polys, -1, axis=1)
    shape = (G, height, width)
    best = np.full(shape, np.inf)
    inside = np.zeros(shape, dtype=bool)
    big_px = np.broadcast_to(px, shape).copy()
    big_py = np.broadcast_to(py, shape).copy()
    buf_t = np.empty(G * height * width)
    buf_q = np.empty(G * height * width)
    cross = np.empty(shape, dtype=bool)
    # Per edge, the cell range (relative to each window) of its bounding box grown by ``reach``; the batch
    # uses the union over its polygons, a superset for each.
    lo = np.minimum(a, b) - reach
    hi = np.maximum(a, b) + reach
    c0 = np.clip(np.floor(lo[..., 0] / res) - 1 - ox[:, :, 0], 0, width).astype(int).min(axis=0)
    c1 = np.clip(np.ceil(hi[..., 0] / res) + 1 - ox[:, :, 0], 0, width).astype(int).max(axis=0)
    r0 = np.clip(np.floor(lo[..., 1] / res) - 1 - oy[:, :, 0], 0, height).astype(int).min(axis=0)
    r1 = np.clip(np.ceil(hi[..., 1] / res) + 1 - oy[:, :, 0], 0, height).astype(int).max(axis=0)
    # the rows whose centres lie between the edge's end heights (the crossing test's rows), rounded outwards
    ylo, yhi = np.minimum(a[..., 1], b[..., 1]), np.maximum(a[..., 1], b[..., 1])
    s0 = np.clip(np.floor(ylo / res) - 1 - oy[:, :, 0], 0, height).astype(int).min(axis=0)
    s1 = np.clip(np.ceil(yhi / res) + 1 - oy[:, :, 0], 0, height).astype(int).max(axis=0)
    for e in range(m):
        ax = a[:, e, 0][:, None, None]
        ay = a[:, e, 1][:, None, None]
        by = b[:, e, 1][:, None, None]
        ex = b[:, e, 0][:, None, None] - ax
        ey = by - ay
        i0, i1, j0, j1 = int(r0[e]), int(r1[e]), int(c0[e]), int(c1[e])
        if i0 < i1 and j0 < j1:
            n = G * (i1 - i0) * (j1 - j0)
            t = buf_t[:n].reshape(G, i1 - i0, j1 - j0)
            q = buf_q[:n].reshape(G, i1 - i0, j1 - j0)
            ee = ex * ex + ey * ey
            np.add((py[:, i0:i1] - ay) * ey, (px[:, :, j0:j1] - ax) * ex, out=t)
            with np.errstate(invalid="ignore", divide="ignore"):
                np.divide(t, ee, out=t)
            if not (ee > 0.0).all():  # a zero-length edge: 0/0, which the reference turns into t = 0
                np.nan_to_num(t, copy=False, nan=0.0)
            _clip(t, 0.0, 1.0, out=t)
            np.multiply(t, ex, out=q)
            q += ax
            np.subtract(big_px[:, i0:i1, j0:j1], q, out=q)  # dx
            np.multiply(t, ey, out=t)
            t += ay
            np.subtract(big_py[:, i0:i1, j0:j1], t, out=t)  # dy
            np.multiply(q, q, out=q)
            np.multiply(t, t, out=t)
            q += t
            sub = best[:, i0:i1, j0:j1]
            np.minimum(sub, q, out=sub)
        # Even-odd crossings: the edge spans the row when (ay > py) != (by > py) -- only rows between its ends'
        # heights (k0:k1, a superset rounded outwards, the union over the batch); elsewhere cond is False.
        k0, k1 = int(s0[e]), int(s1[e])
        if k0 < k1:
            pyr = py[:, k0:k1]
            cond = (ay > pyr) != (by > pyr)  # (G, k1 - k0, 1)
            if cond.any():
                with np.errstate(invalid="ignore", divide="ignore"):
                    xint = ax + (pyr - ay) * ex / ey
                part = cross[:, k0:k1]
                np.less(px, xint, out=part)
                part &= cond
                inside[:, k0:k1] ^= part
    np.sqrt(best, out=best)
    best[inside] = 0.0
    return best

"""Occupied grid cells as geometry: the union of their closed squares, as rectangles and as a distance field.

A grid map's occupied cell is the closed square it covers.  Cell (iy, ix) covers
[ix*res, (ix+1)*res] x [iy*res, (iy+1)*res] (local frame, as
:class:`~hastar_cli.planning.occupancy.GridSpec`).
"""

from __future__ import annotations

import numpy as np

#: Rows processed together by :func:`cell_clearance` (the working arrays stay cache-sized).
_STRIP = 128


def cell_rectangles(occupied: np.ndarray) -> np.ndarray:
    """The union of the occupied cells as axis-aligned rectangles, in cells: (n, 4) int64 [ix0, iy0, ix1, iy1].

    Each rectangle covers columns ix0..ix1-1 and rows iy0..iy1-1.  Runs of occupied cells in a row are merged,
    then runs with the same columns in consecutive rows; the rectangles are disjoint and their union is exactly
    the occupied cells.  Sorted by (ix0, ix1, iy0).
    """
    occ = np.asarray(occupied, dtype=bool)
    ny, nx = occ.shape
    w = nx + 2
    padded = np.zeros((ny, w), dtype=bool)  # a free cell either side of every row: no run crosses rows
    padded[:, 1:-1] = occ
    flat = padded.ravel()
    change = np.flatnonzero(flat[1:] != flat[:-1]) + 1  # first cell of each run, one past its end, alternating
    if change.size == 0:
        return np.zeros((0, 4), dtype=np.int64)
    start, stop = change[0::2], change[1::2]
    y = start // w
    x0 = start - y * w - 1
    x1 = stop - y * w - 1
    order = np.lexsort((y, x1, x0))  # by x0, then x1, then row
    x0, x1, y = x0[order], x1[order], y[order]
    new = np.ones(len(y), dtype=bool)
    new[1:] = (x0[1:] != x0[:-1]) | (x1[1:] != x1[:-1]) | (y[1:] != y[:-1] + 1)
    first = np.nonzero(new)[0]
    last = np.append(first[1:], len(y)) - 1
    return np.column_stack([x0[first], y[first], x1[first], y[last] + 1]).astype(np.int64)


def rectangle_polygons(rects: np.ndarray, resolution: float, origin=(0.0, 0.0), yaw: float = 0.0) -> list[np.ndarray]:
    """Rectangles in cells (:func:`cell_rectangles`) as counter-clockwise (4, 2) vertex arrays in metres.

    ``origin`` is where cell (0, 0)'s lower-left corner lies and ``yaw`` the grid's rotation about it.
    """
    r = np.asarray(rects, dtype=np.int64)
    if len(r) == 0:
        return []
    u0, v0 = r[:, 0] * resolution, r[:, 1] * resolution
    u1, v1 = r[:, 2] * resolution, r[:, 3] * resolution
    us = np.stack([u0, u1, u1, u0], axis=1)
    vs = np.stack([v0, v0, v1, v1], axis=1)
    if yaw == 0.0:
        xs, ys = us + origin[0], vs + origin[1]
    else:
        c, s = np.cos(yaw), np.sin(yaw)
        xs, ys = origin[0] + c * us - s * vs, origin[1] + s * us + c * vs
    pts = np.stack([xs, ys], axis=2)
    return list(pts)


def _column_nearest(occ: np.ndarray, limit: int, dtype) -> np.ndarray:
    """Per cell, how many cells away the nearest occupied cell of the same column is (0 on one), at most
    ``limit``: one pass up and one down, a whole row at a time."""
    ny, nx = occ.shape
    out = np.empty((ny, nx), dtype=dtype)
    lim, one = dtype(limit), dtype(1)
    prev = np.full(nx, lim, dtype=dtype)
    for i in range(ny):
        row = out[i]
        np.add(prev, one, out=row)
        np.minimum(row, lim, out=row)
        row[occ[i]] = 0
        prev = row
    tmp = np.empty(nx, dtype=dtype)
    prev = np.full(nx, lim, dtype=dtype)
    for i in range(ny - 1, -1, -1):
        row = out[i]
        np.add(prev, one, out=tmp)
        np.minimum(row, tmp, out=row)
        prev = row
    return out


def cell_clearance(occupied: np.ndarray, resolution: float, cap: float, into: np.ndarray | None = None) -> np.ndarray:
    """Exact distance (m) from every cell centre to the nearest occupied cell's closed square, capped at ``cap``.

    From centre (iy, ix) to the square of cell (jy, jx) the distance is res * sqrt(f(ix - jx)^2 + f(iy - jy)^2)
    with f(0) = 0 and f(k) = |k| - 1/2: in quarter cells squared, (2|k| - 1)^2, an integer.  The minimum over
    cells is separable: first along each column (the nearest occupied cell of the column decides, f grows
    with |k|), then over the columns within the cap, in integers, so the result is exact up to the final
    square root.  Values at ``cap`` only mean "at least this far"; an all-free grid is ``cap`` everywhere.
    ``into``: a float64 array of the grid's shape to lower to these distances in place (and return), which
    spares a second grid-sized array.
    """
    occ = np.asarray(occupied, dtype=bool)
    ny, nx = occ.shape
    K = max(1, int(np.ceil(cap / resolution)) + 1)  # cells beyond K (in x or y) are farther than the cap
    big = (2 * K + 1) ** 2  # quarter units: above every capped value
    dt = np.uint16 if 2 * big < 2**16 else (np.uint32 if 2 * big < 2**32 else np.uint64)
    out = np.empty((ny, nx), dtype=np.float64) if into is None else into
    if not occ.any():
        if into is None:
            out.fill(cap)
        else:
            np.minimum(out, cap, out=out)
        return out
    # g[iy, K + ix] = (2 n - 1)^2 for the column distance n (0 on an occupied cell); columns beyond the grid: far.
    g = np.full((ny, nx + 2 * K), big, dtype=dt)
    gi = g[:, K : K + nx]
    n = _column_nearest(occ, K, dt)
    np.left_shift(n, 1, out=gi)
    gi -= 1
    gi *= gi
    gi[n == 0] = 0
    del n
    offsets = [(dx, dt((2 * dx - 1) ** 2)) for dx in range(1, K + 1) if (2 * dx - 1) ** 2 < big]
    row_min = gi.min(axis=1)
    tmp = np.empty((_STRIP, nx), dtype=dt)
    acc = np.empty((_STRIP, nx), dtype=dt)
    strip = np.empty((_STRIP, nx), dtype=np.float64)
    scale = resolution / 2.0
    for a in range(0, ny, _STRIP):
        b = min(ny, a + _STRIP)
        h = b - a
        d = acc[:h]
        d[:] = g[a:b, K : K + nx]
        if row_min[a:b].min() < big:
            t = tmp[:h]
            for dx, c in offsets:
                np.add(g[a:b, K + dx : K + dx + nx], c, out=t)
                np.minimum(d, t, out=d)
                np.add(g[a:b, K - dx : K - dx + nx], c, out=t)
                np.minimum(d, t, out=d)
        o = out[a:b] if into is None else strip[:h]
        o[:] = d  # to float64 first: sqrt of a uint16 array would run in float32
        np.sqrt(o, out=o)
        o *= scale
        np.minimum(o, cap, out=o)
        if into is not None:
            np.minimum(into[a:b], o, out=into[a:b])
    return out

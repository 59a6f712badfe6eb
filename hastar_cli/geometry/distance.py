"""Small exact planar geometry on numpy arrays (no shapely needed on the hot path)."""

from __future__ import annotations

import numpy as np

#: Cap on the size of one (points x edges) work array.
_BLOCK = 2_000_000


def point_polygon_distance(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Euclidean distance (m) from each point (n, 2) to a closed polygon (m, 2); 0 inside.

    The polygon may be non-convex and in either orientation; inside/outside is
    the even-odd rule.  Exact up to floating-point rounding.
    """
    pts = np.asarray(points, dtype=float)
    a = np.asarray(poly, dtype=float)
    b = np.roll(a, -1, axis=0)
    n = len(pts)
    best = np.full(n, np.inf)
    inside = np.zeros(n, dtype=bool)
    px, py = pts[:, 0:1], pts[:, 1:2]
    step = max(1, _BLOCK // max(n, 1))
    for lo in range(0, len(a), step):
        ax, ay = a[lo : lo + step, 0], a[lo : lo + step, 1]
        bx, by = b[lo : lo + step, 0], b[lo : lo + step, 1]
        ex, ey = bx - ax, by - ay
        ee = ex * ex + ey * ey
        with np.errstate(invalid="ignore", divide="ignore"):
            t = ((px - ax) * ex + (py - ay) * ey) / ee
        t = np.clip(np.nan_to_num(t, nan=0.0), 0.0, 1.0)
        dx = px - (ax + t * ex)
        dy = py - (ay + t * ey)
        best = np.minimum(best, np.sqrt((dx * dx + dy * dy).min(axis=1)))
        # Even-odd crossing test against a ray towards +x.
        cond = (ay > py) != (by > py)
        with np.errstate(invalid="ignore", divide="ignore"):
            xint = ax + (py - ay) * ex / ey
        cross = cond & (px < xint)
        inside ^= (np.count_nonzero(cross, axis=1) % 2).astype(bool)
    best[inside] = 0.0
    return best

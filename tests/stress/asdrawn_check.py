"""An exact check of a path against the obstacles *as drawn*, independent of hastar's verification.

The vehicle rectangle (shapely) at every row and between rows -- along the row's constant-steer arc when
it lands on the next row, else straight interpolation of (x, y, psi) -- against every obstacle as the
scenario file writes it: each ring's edges as a line (a rectangle 1e-300 m wide is a segment, a ring of
one point a point) and everything its edges enclose under the nonzero or the even-odd rule.  Between
samples at most 1 cm of body travel apart, a pair whose clearances do not prove the motion clear
(c0 + c1 <= travel; distance is 1-Lipschitz) is bisected up to 30 times, then reported as an unproven
graze.  Uses no hastar code.
"""

import math

import numpy as np
import shapely


def rect_corners(center, size, heading):
    c, s = math.cos(heading), math.sin(heading)
    ln, wd = size
    return [
        (center[0] + c * a - s * b, center[1] + s * a + c * b)
        for a, b in ((-ln / 2, -wd / 2), (ln / 2, -wd / 2), (ln / 2, wd / 2), (-ln / 2, wd / 2))
    ]


def drawn_rings(doc, origin):
    out = []
    for ob in doc["map"].get("obstacles") or []:
        pts = (
            rect_corners(ob["center"], ob["size"], ob.get("heading", 0.0))
            if isinstance(ob, dict)
            else [tuple(map(float, p)) for p in ob]
        )
        out.append(np.array([(x - origin[0], y - origin[1]) for x, y in pts], float))
    return out


def winding_or_odd(ring, px, py):
    """Per point: nonzero winding number or odd crossing count w.r.t. the closed ring (vectorised over points)."""
    x0, y0 = ring[:, 0][None], ring[:, 1][None]
    x1, y1 = np.roll(ring[:, 0], -1)[None], np.roll(ring[:, 1], -1)[None]
    px, py = px[:, None], py[:, None]
    side = (x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)
    up = (y0 <= py) & (py < y1) & (side > 0)
    dn = (y1 <= py) & (py < y0) & (side < 0)
    w = up.sum(1) - dn.sum(1)
    odd = ((up | ((y1 <= py) & (py < y0) & (side < 0))).sum(1)) % 2  # crossings of the +x ray
    return (w != 0) | (odd == 1)


class Obstacles:
    def __init__(self, rings):
        self.rings = rings
        self.lines = [
            shapely.LinearRing(r)
            if len(np.unique(r, axis=0)) >= 3
            else (shapely.LineString(np.unique(r, axis=0)) if len(np.unique(r, axis=0)) == 2 else shapely.Point(r[0]))
            for r in rings
        ]
        self.tree = shapely.STRtree(self.lines) if self.lines else None

    def clearance(self, rects):
        """rects (n, 4, 2) -> exact clearance to every obstacle as drawn (0 on contact or inside)."""
        n = len(rects)
        out = np.full(n, np.inf)
        if self.tree is None:
            return out
        polys = shapely.polygons(rects)
        # edges: nearest obstacle distance (exact, every obstacle considered through the tree)
        idx, dist = self.tree.query_nearest(polys, return_distance=True, all_matches=False)
        out[idx[0]] = np.minimum(out[idx[0]], dist)
        # inside: a corner enclosed by a ring (then the whole rectangle is, if it touches no edge)
        for ring in self.rings:
            if len(ring) < 3:
                continue
            lo, hi = ring.min(0), ring.max(0)
            c = rects[:, 0, :]
            cand = np.nonzero((c[:, 0] >= lo[0]) & (c[:, 0] <= hi[0]) & (c[:, 1] >= lo[1]) & (c[:, 1] <= hi[1]))[0]
            if len(cand):
                ins = winding_or_odd(ring, c[cand, 0], c[cand, 1])
                out[cand[ins]] = 0.0
        return out


def check(doc, path, step=0.01, depth=30):
    """(problems, min clearance).  path (n, 6) t, x, y, psi, v, delta in the scenario frame."""
    veh = {"wheelbase": 2.896, "length": 4.878, "width": 1.935, **(doc.get("vehicle") or {})}
    L, ln, wd = veh["wheelbase"], veh["length"], veh["width"]
    rear = veh.get("rear_overhang")
    rear = (ln - L) / 2 if rear is None else rear
    front = ln - rear
    cx = np.array([-rear, front, front, -rear])
    cy = np.array([-wd / 2, -wd / 2, wd / 2, wd / 2])
    rmax = float(np.hypot(cx, cy).max())
    xmin, ymin, xmax, ymax = doc["map"]["bounds"]
    obs = Obstacles(drawn_rings(doc, (xmin, ymin)))
    P = np.array(path, float).copy()
    P[:, 1] -= xmin
    P[:, 2] -= ymin
    W, H = xmax - xmin, ymax - ymin
    wrap = lambda a: (a + math.pi) % (2 * math.pi) - math.pi  # noqa: E731

    def poses_of(i, tau):
        t, x, y, psi, v, d = P[i]
        s = v * (P[i + 1, 0] - t) * tau
        k = math.tan(d) / L
        ang = psi + k * s
        if abs(k) < 1e-12:
            px, py = x + s * math.cos(psi), y + s * math.sin(psi)
        else:
            px, py = x + (np.sin(ang) - math.sin(psi)) / k, y - (np.cos(ang) - math.cos(psi)) / k
        return np.column_stack([px, py, ang]) if np.ndim(px) else np.array([[px, py, ang]])

    def clear(poses):
        c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        bx = poses[:, 0:1] + c[:, None] * cx - s[:, None] * cy
        by = poses[:, 1:2] + s[:, None] * cx + c[:, None] * cy
        edge = np.minimum.reduce([bx.min(1), by.min(1), W - bx.max(1), H - by.max(1)])
        return np.minimum(obs.clearance(np.stack([bx, by], -1)), edge)

    problems, mins = [], []
    for i in range(len(P) - 1):
        t, x, y, psi, v, d = P[i]
        k = math.tan(d) / L
        s_tot = v * (P[i + 1, 0] - t)
        end = poses_of(i, np.array([1.0]))[0]
        land = math.hypot(end[0] - P[i + 1, 1], end[1] - P[i + 1, 2]) + abs(wrap(end[2] - P[i + 1, 3]))
        if land <= 1e-5:
            f = math.sqrt((1 + abs(k) * wd / 2) ** 2 + (k * max(rear, front)) ** 2)
            D = abs(s_tot) * f
            fn = lambda tau, i=i: poses_of(i, tau)  # noqa: E731
        else:  # linear interpolation of (x, y, psi)
            a0, a1 = P[i, 1:4], P[i + 1, 1:4].copy()
            a1[2] = a0[2] + wrap(a1[2] - a0[2])
            D = math.hypot(*(a1[:2] - a0[:2])) + rmax * abs(a1[2] - a0[2])
            fn = lambda tau, a0=a0, a1=a1: a0[None] + tau[:, None] * (a1 - a0)[None]  # noqa: E731
        n = max(1, math.ceil(D / step))
        tau = np.linspace(0, 1, n + 1)
        ps = fn(tau)
        ps[0] = P[i, 1:4]
        ps[-1] = P[i + 1, 1:4]
        cl = clear(ps)
        mins.append(cl.min())
        if cl.min() <= 0:
            problems.append(f"contact in step {i} (row t={t:.2f})")
            continue
        # Lipschitz proof between samples, bisecting pairs that do not prove themselves
        ta, tb, ca, cb, dd = tau[:-1], tau[1:], cl[:-1], cl[1:], np.full(n, D / n)
        for _ in range(depth):
            bad = ca + cb <= dd
            if not bad.any():
                break
            ta, tb, ca, cb, dd = ta[bad], tb[bad], ca[bad], cb[bad], dd[bad] / 2
            tm = (ta + tb) / 2
            cm = clear(fn(tm))
            mins.append(cm.min())
            if cm.min() <= 0:
                problems.append(f"contact between samples in step {i}")
                break
            ta, tb, ca, cb, dd = np.r_[ta, tm], np.r_[tm, tb], np.r_[ca, cm], np.r_[cm, cb], np.r_[dd, dd]
        else:
            if (ca + cb <= dd).any():
                problems.append(f"unproven graze in step {i}")
    if len(P) == 1:
        mins.append(clear(P[:, 1:4]).min())
    return problems, float(min(mins)) if mins else math.inf

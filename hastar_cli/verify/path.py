"""Exact, grid-independent verification of a path against the scenario's original polygons.

What is checked (each a named :class:`Check`):

``format``       rows of finite t, x, y, psi, v, delta
``time``         t strictly increasing
``start``        the first row is the start pose (1e-6 m / rad)
``goal``         the last row is within the goal tolerance
``steering``     |delta| column within the steering limit
``no_sideways``  every row-to-row step is tangent to the heading (a circular arc)
``curvature``    each step's curvature within tan(delta_max) / L
``direction``    each step moves in an allowed direction (reverse / forward)
``bounds``       the vehicle rectangle never leaves the map bounds
``collision``    the vehicle rectangle never touches an obstacle polygon

The motion between two rows is reconstructed as the vehicle would drive it:
the constant-steer arc given by the row's v and delta when that arc lands on
the next row (hastar's own paths, exact to 1e-6); otherwise the circular arc
through both rows (another planner's output) with its small residual spread
along it; or, for a step no car can make, straight interpolation of
(x, y, psi).

The rectangle is placed along that motion so that no body point moves more
than :data:`STEP` between two placements, and its exact distance to the
obstacles (and, separately, to the outside of the bounds) is computed with
shapely.  Why that proves the continuous motion clear: distance is
1-Lipschitz in body-point motion, so if a body point moves at most D between
placements with clearances c0 and c1, at every moment in between it is within
l0 of where it was at the first and l1 of where it is at the second, with
l0 + l1 <= D; it can only touch an obstacle if c0 <= l0 and c1 <= l1, i.e.
c0 + c1 <= D.  Every interval with c0 + c1 <= D (a graze) is bisected until
it is proven or shrinks below :data:`MIN_STEP`; a placement with clearance 0
is contact.

Most placements never need shapely: clearance is 1-Lipschitz along the motion
too, so an exact value at a placement bounds every placement near it from
below.  The obstacle distance is computed exactly at spaced anchors and then
only where that bound cannot rule a placement out of deciding anything (the
minimum, a contact, an interval to bisect); see
:func:`_bounded_obstacle_clearance`.  The answer, every number reported
included, is the one evaluating every placement gives
(``tests/test_verify_fast.py`` checks it against that slower form).

Works on any path with the ``path.csv`` columns t, x, y, psi, v, delta, so it
can check another planner's output too.  Pure: no files.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from hastar_cli.geometry.vehicle import Vehicle, curvature, wrap_angle

#: Largest body-point displacement between two checked placements, metres.
STEP = 0.005
#: Bisection of a grazing interval stops below this displacement, metres.
MIN_STEP = 1e-9
#: Most placements one verification evaluates (a 10 km path at STEP).
MAX_PLACEMENTS = 2_000_000
#: Most extra placements bisection may add.
MAX_REFINE = 200_000
#: Tolerances for kinematic checks (absolute, metres / radians).
POSE_TOL = 1e-6
LATERAL_TOL = 1e-6
LATERAL_REL = 1e-3


def position_quantum(path: np.ndarray) -> float:
    """How far (m) a row's position, as written in the scenario's frame, can be from the position that was
    computed: the float64 spacing at the path's largest coordinate (about 2e-9 m at 1e7 m, 1.9e-6 m at
    1e10 m).  Rows far from the origin are rounded to that grid when the local frame's origin is added back,
    so the kinematic checks allow for it; the collision check needs no allowance (it places the rectangle
    exactly where the rows say)."""
    xy = np.abs(np.asarray(path, dtype=float)[:, 1:3])
    return float(np.spacing(xy.max())) if xy.size else 0.0


def lateral_limit(chord: float, kappa_max: float) -> float:
    """Largest sideways offset (m) of a step of length ``chord`` a car can produce.

    Relative to the mean heading of the step's two rows, a path whose curvature
    stays within kappa_max deviates by at most kappa_max * chord / 2 in heading,
    hence by at most kappa_max * chord^2 / 4 sideways (exactly 0 for one arc).
    Anything more is sideways motion.
    """
    return LATERAL_TOL + LATERAL_REL * chord + kappa_max * chord * chord / 4.0


_CHUNK = 65_536
#: The obstacle distance is computed exactly at every this many placements first; a
#: lower bound then decides where else it is needed (:func:`_bounded_obstacle_clearance`).
ANCHOR_EVERY = 64
#: Local coordinates (m) beyond which the bound is not used: every placement is evaluated.
_BOUND_SCALE_LIMIT = 1e9

CHECK_NAMES = (
    "format",
    "time",
    "start",
    "goal",
    "steering",
    "no_sideways",
    "curvature",
    "direction",
    "bounds",
    "collision",
)


@dataclass
class Check:
    name: str
    passed: bool
    detail: str


@dataclass
class VerificationReport:
    checks: list[Check] = field(default_factory=list)
    min_clearance: float = math.inf  # m, to any obstacle or the map boundary
    min_clearance_t: float = math.nan  # s, path time where it occurs
    min_clearance_xy: tuple[float, float] = (math.nan, math.nan)  # rear-axle position there (scenario frame)
    min_clearance_to: str = ""  # "obstacle" or "map edge"
    placements: int = 0  # placements proven clear or not (by a bound or exactly), refinements included
    distance_evaluations: int = 0  # of them, exact rectangle-to-obstacle distances computed (shapely)

    @property
    def passed(self) -> bool:
        return bool(self.checks) and all(c.passed for c in self.checks)

    def failures(self) -> list[Check]:
        return [c for c in self.checks if not c.passed]

    def check(self, name: str) -> Check:
        for c in self.checks:
            if c.name == name:
                return c
        raise KeyError(name)


def rectangles(poses: np.ndarray, vehicle: Vehicle) -> np.ndarray:
    """Vehicle body corners (n, 4, 2) for rear-axle poses (n, 3)."""
    corners = vehicle.corners()
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    x = poses[:, 0:1] + c[:, None] * corners[None, :, 0] - s[:, None] * corners[None, :, 1]
    y = poses[:, 1:2] + s[:, None] * corners[None, :, 0] + c[:, None] * corners[None, :, 1]
    return np.stack([x, y], axis=-1)


def _obstacle_union(polygons: list[np.ndarray]):
    import shapely

    if not polygons:
        return None
    geom = shapely.union_all([shapely.Polygon(p) for p in polygons])
    shapely.prepare(geom)
    return geom


def _clearances(poses: np.ndarray, vehicle: Vehicle, obstacles, bounds) -> tuple[np.ndarray, np.ndarray]:
    """(distance to the obstacles, signed distance to the outside of the bounds) per pose, chunked."""
    import shapely

    n = len(poses)
    to_obst = np.full(n, np.inf)
    to_bounds = np.empty(n)
    xmin, ymin, xmax, ymax = bounds
    for lo in range(0, n, _CHUNK):
        rects = rectangles(poses[lo : lo + _CHUNK], vehicle)
        cx, cy = rects[..., 0], rects[..., 1]
        # The rectangle is convex and the bounds axis-aligned: the corners are the extreme points.
        to_bounds[lo : lo + _CHUNK] = np.minimum.reduce([cx - xmin, xmax - cx, cy - ymin, ymax - cy]).min(axis=1)
        if obstacles is not None:
            with warnings.catch_warnings():  # coordinates near 1e300 overflow; the NaN/inf is handled by the caller
                warnings.simplefilter("ignore", RuntimeWarning)
                to_obst[lo : lo + _CHUNK] = shapely.distance(shapely.polygons(rects), obstacles)
    return to_obst, to_bounds


def body_clearance(
    poses: np.ndarray, vehicle: Vehicle, polygons: list[np.ndarray], bounds: tuple[float, float, float, float]
) -> np.ndarray:
    """Exact clearance (m) of the vehicle rectangle at each pose to obstacles and the bounds' outside.

    0 (or negative, for the bounds) means touching or overlapping.  Coordinates
    must share one frame; use a local one for maps far from the origin.
    """
    to_obst, to_bounds = _clearances(np.asarray(poses, dtype=float), vehicle, _obstacle_union(polygons), bounds)
    return np.minimum(to_obst, to_bounds)


@dataclass
class _Motion:
    """Row-to-row motions, one per step, evaluated at fractions tau in [0, 1]."""

    p0: np.ndarray  # (m, 3) start pose of each step
    arc: np.ndarray  # (m,) True: arc of signed length s and curvature k; False: linear in (x, y, psi)
    s: np.ndarray  # (m,)
    k: np.ndarray  # (m,)
    delta: np.ndarray  # (m, 3) residual added * tau (arc) or the whole change (linear)
    t0: np.ndarray  # (m,)
    dt: np.ndarray  # (m,)
    disp: np.ndarray  # (m,) bound on any body point's travel over the step, metres
    resid: np.ndarray  # (m,) how far (m, body point) the reconstruction is from a single arc; 0 when exact

    def poses(self, i: np.ndarray, tau: np.ndarray) -> np.ndarray:
        p0, s, k = self.p0[i], self.s[i] * tau, self.k[i]
        half = 0.5 * k * s
        chord = s * np.sinc(half / math.pi)
        mid = p0[:, 2] + half
        arc = np.column_stack([p0[:, 0] + chord * np.cos(mid), p0[:, 1] + chord * np.sin(mid), p0[:, 2] + k * s])
        lin = p0 + 0.0
        out = np.where(self.arc[i][:, None], arc, lin) + tau[:, None] * self.delta[i]
        return out

    def times(self, i: np.ndarray, tau: np.ndarray) -> np.ndarray:
        return self.t0[i] + tau * self.dt[i]


def _motions(local: np.ndarray, vehicle: Vehicle, quantum: float = 0.0) -> _Motion:
    """Reconstruct the motion of every step (see the module docstring); vectorised over the steps.

    ``quantum``: how far two written rows can be from the computed ones by rounding alone
    (:func:`position_quantum`); a row's own arc that misses the next row by no more is still that arc."""
    corners = vehicle.corners()
    a, b = corners[:, 0], corners[:, 1]
    rmax = float(np.hypot(a, b).max())
    kmax = vehicle.max_curvature
    p0 = local[:-1, 1:4].copy()
    p1 = local[1:, 1:4]
    t0, dt = local[:-1, 0].copy(), np.diff(local[:, 0])
    psi0, v0, d0 = local[:-1, 3], local[:-1, 4], local[:-1, 5]
    dpsi = np.asarray(wrap_angle(p1[:, 2] - psi0), dtype=float).reshape(-1)
    dx, dy = p1[:, 0] - p0[:, 0], p1[:, 1] - p0[:, 1]
    chord = np.hypot(dx, dy)
    with np.errstate(all="ignore"):
        # 1. the row's own input: the constant-steer arc of length v * dt.
        k1 = np.asarray(curvature(d0, vehicle.wheelbase), dtype=float)
        s1 = v0 * dt
        res1 = _residual(p0, p1, s1, k1)
        exact = (np.hypot(res1[:, 0], res1[:, 1]) <= POSE_TOL + quantum) & (np.abs(res1[:, 2]) <= POSE_TOL)
        # 2. the circular arc tangent to the first row's heading, through the second row.
        mid = psi0 + dpsi / 2.0
        lat = -np.sin(mid) * dx + np.cos(mid) * dy
        lon = np.cos(mid) * dx + np.sin(mid) * dy
        half = np.abs(dpsi) / 2.0
        arc_len = np.where(half > 1e-9, chord * half / np.sin(half), chord)
        fits = (chord > 1e-12) & (np.abs(lat) <= lateral_limit(chord, kmax))
        s2 = np.copysign(arc_len, lon)
        k2 = np.where(fits, dpsi / np.where(fits, s2, 1.0), 0.0)
        res2 = _residual(p0, p1, s2, k2)
        is_arc = exact | fits
        s = np.where(exact, s1, np.where(fits, s2, 0.0))
        k = np.where(exact, k1, k2)
        res = np.where(exact[:, None], res1, res2)
        r2 = np.hypot(res[:, 0], res[:, 1]) + rmax * np.abs(res[:, 2])
        resid = np.where(exact, 0.0, np.where(fits, np.where(r2 > POSE_TOL, r2, 0.0), np.inf))
        # Body point (a, b) travels |s| * sqrt((1 - b k)^2 + (a k)^2) along an arc: largest at a corner.
        f = np.sqrt((1.0 - b[None, :] * k[:, None]) ** 2 + (a[None, :] * k[:, None]) ** 2).max(axis=1)
        disp_arc = np.abs(s) * f + np.hypot(res[:, 0], res[:, 1]) + rmax * np.abs(res[:, 2])
        # 3. no arc fits: interpolate (x, y, psi) linearly.
        lin = np.column_stack([dx, dy, dpsi])
        delta = np.where(is_arc[:, None], res, lin)
        disp = np.where(is_arc, disp_arc, chord + rmax * np.abs(dpsi))
        k = np.where(is_arc, k, 0.0)
    return _Motion(p0, is_arc, s, k, delta, t0, dt, disp, resid)


def _num(v: float) -> str:
    return f"{v:.3f}" if abs(v) < 1e6 else f"{v:.4g}"


def _residual(p0: np.ndarray, p1: np.ndarray, s: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Row p1 minus the end of the arc (s, k) from p0, heading wrapped; (m, 3)."""
    half = 0.5 * k * s
    chord = s * np.sinc(half / math.pi)
    mid = p0[:, 2] + half
    end = np.column_stack([p0[:, 0] + chord * np.cos(mid), p0[:, 1] + chord * np.sin(mid), p0[:, 2] + k * s])
    out = p1 - end
    out[:, 2] = np.asarray(wrap_angle(out[:, 2]), dtype=float).reshape(-1)
    return out


def _bounds_clearance(rects: np.ndarray, bounds) -> np.ndarray:
    """Signed distance of each rectangle (n, 4, 2) to the outside of the axis-aligned bounds."""
    xmin, ymin, xmax, ymax = bounds
    cx, cy = rects[..., 0], rects[..., 1]
    # The rectangle is convex and the bounds axis-aligned: the corners are the extreme points.
    return np.minimum.reduce([cx - xmin, xmax - cx, cy - ymin, ymax - cy]).min(axis=1)


def _obstacle_distance(rects: np.ndarray, obstacles) -> np.ndarray:
    """Exact shapely distance of each rectangle (n, 4, 2) to the obstacle union."""
    import shapely

    with warnings.catch_warnings():  # coordinates near 1e300 overflow; the NaN/inf is handled by the caller
        warnings.simplefilter("ignore", RuntimeWarning)
        return shapely.distance(shapely.polygons(rects), obstacles)


class _NoBound(Exception):
    """A number the lower bound rests on is not finite: evaluate every placement instead."""


def _bounded_obstacle_clearance(
    rects: np.ndarray, trans: np.ndarray, pair_need: np.ndarray, obstacles, margin: float, best: float
) -> tuple[np.ndarray, np.ndarray, float]:
    """Obstacle clearance of consecutive placements: exact where it can matter, a proven lower bound elsewhere.

    ``rects`` (n, 4, 2) are consecutive placements; ``trans[k]`` bounds how far
    any body point moves from placement k to k + 1 (0 between the two copies of
    a row); ``pair_need[k]`` is the bisection threshold of the pair (k, k + 1)
    (``-inf`` for a pair that straddles a row); ``best`` is the smallest exact
    clearance found so far (earlier chunks).  Returns ``(clear, exact, best)``:
    ``clear[k]`` is the exact shapely distance where ``exact[k]``, and else a
    lower bound of it such that

    * ``clear[k] > best``, the smallest exact value: no placement left out can
      be (or tie with) the minimum, nor be in contact (``best >= 0``), and
    * ``clear[k] + clear[k + 1] > pair_need[k]`` for every pair with a member
      left out: no pair the bisection would refine is left out.

    So the minimum, its first index, the first contact and the set of pairs to
    bisect (with their end values) are exactly those of evaluating every
    placement.

    The bound.  Distance to a fixed set is 1-Lipschitz in the moving body: if
    every body point moves at most D from placement a to placement k, then
    clear(k) >= clear(a) - D.  With D(a, k) = cum[k] - cum[a] (``cum`` the
    running sum of ``trans``: a body point's travel is at most the sum of its
    travels over the steps in between), for k between exactly evaluated
    placements a < k < b::

        clear(k) >= max(clear(a) - D(a, k), clear(b) - D(k, b)) - margin       (lb)
                 >= (clear(a) + clear(b) - D(a, b)) / 2 - margin               (the gap's floor)

    ``margin`` covers floating point (the poses, corners and shapely distances
    are rounded, a few ulps of the coordinates, far below the ``1e-9 + 1e-12 *
    scale`` the caller passes) plus the rounding of the running sum.  A gap
    whose floor is above both ``best`` and half the largest ``pair_need`` needs
    nothing inside it; any other gap is split at its middle placement, which is
    evaluated exactly.  Finally every left-out placement's own bound (lb) is
    tested against both conditions above, and any that fails is evaluated
    exactly, until none fails: the guarantee is checked, not assumed.
    """
    n = len(rects)
    cum = np.concatenate([[0.0], np.cumsum(trans)])
    margin = margin + 1e-10 * float(cum[-1])  # cumsum rounds; at most n * 2^-53 of the total
    half = max(0.0, float(pair_need.max()) / 2.0)

    def exact(sel: np.ndarray) -> np.ndarray:
        v = _obstacle_distance(rects[sel], obstacles)
        if not np.isfinite(v).all():
            raise _NoBound
        return v

    ev_idx = np.unique(np.r_[np.arange(0, n, ANCHOR_EVERY), n - 1])
    vals = exact(ev_idx)
    best = min(best, float(vals.min()))
    while True:  # split the gaps whose floor does not clear max(best, half), a level at a time
        a, b = ev_idx[:-1], ev_idx[1:]
        floor = 0.5 * (vals[:-1] + vals[1:] - (cum[b] - cum[a])) - margin
        split = np.nonzero((b - a > 1) & (floor <= max(best, half)))[0]
        if not len(split):
            break
        mid = (a[split] + b[split]) // 2
        mv = exact(mid)
        best = min(best, float(mv.min()))
        ev_idx, vals = np.insert(ev_idx, split + 1, mid), np.insert(vals, split + 1, mv)
    k = np.arange(n)
    while True:  # every left-out placement's own bound must satisfy both conditions
        pos = np.minimum(np.searchsorted(ev_idx, k, side="right") - 1, len(ev_idx) - 2)
        a, b = ev_idx[pos], ev_idx[pos + 1]
        clear = np.maximum(vals[pos] - (cum[k] - cum[a]), vals[pos + 1] - (cum[b] - cum[k])) - margin
        clear[ev_idx] = vals
        ev = np.zeros(n, dtype=bool)
        ev[ev_idx] = True
        bad = ~ev & (clear <= best)
        pair = (clear[:-1] + clear[1:] <= pair_need) & ~(ev[:-1] & ev[1:])
        bad[:-1] |= pair & ~ev[:-1]
        bad[1:] |= pair & ~ev[1:]
        if not bad.any():
            return clear, ev, best
        new = np.nonzero(bad)[0]
        nv = exact(new)
        best = min(best, float(nv.min()))
        ev_idx = np.concatenate([ev_idx, new])
        order = np.argsort(ev_idx)
        ev_idx, vals = ev_idx[order], np.concatenate([vals, nv])[order]


def _placement_clearances(
    poses: np.ndarray,
    idx: np.ndarray,
    counts: np.ndarray,
    step: np.ndarray,
    mot: _Motion | None,
    vehicle: Vehicle,
    obstacles,
    polygons: list[np.ndarray],
    bounds,
    rep: VerificationReport,
) -> tuple[np.ndarray, np.ndarray]:
    """(obstacle clearance, signed map-edge clearance) per placement, chunked.

    The map-edge clearance is exact everywhere (numpy, cheap).  The obstacle
    clearance is exact wherever it can decide anything and a proven lower bound
    elsewhere (:func:`_bounded_obstacle_clearance`); with numbers the bound
    cannot rest on (not finite, or beyond 1e9 m in the local frame) every
    placement is evaluated exactly instead.
    """
    n = len(poses)
    fast = obstacles is not None and mot is not None and n > 2
    if fast:
        corners = vehicle.corners()
        rmax = float(np.hypot(corners[:, 0], corners[:, 1]).max())
        with np.errstate(all="ignore"):
            sizes = [float(np.abs(poses[:, :2]).max()), float(np.abs(np.asarray(bounds, dtype=float)).max())]
            sizes += [float(np.abs(p).max()) for p in polygons if np.size(p)]
            scale = max(sizes) + rmax * (1.0 + float(np.abs(poses[:, 2]).max()))
            # mot.disp bounds the travel of the arc and of the residual separately; the residual's
            # turn also tilts the arc's rotation, by at most rmax * |k s| * |residual heading|.
            extra = np.where(mot.arc, rmax * np.abs(mot.k * mot.s) * np.abs(mot.delta[:, 2]), 0.0)
            lstep = (mot.disp + extra) / counts
        fast = math.isfinite(scale) and scale <= _BOUND_SCALE_LIMIT and bool(np.isfinite(lstep).all())
    to_obst = np.full(n, np.inf)
    to_bounds = np.empty(n)
    if fast:
        same = idx[1:] == idx[:-1]
        trans = np.where(same, lstep[idx[:-1]], 0.0)  # the two copies of a row are the same pose
        pair_need = np.where(same, step[idx[:-1]], -np.inf)
        margin = 1e-9 + 1e-12 * scale
    best = math.inf
    try:
        for lo in range(0, n, _CHUNK):
            hi = min(n, lo + _CHUNK)
            rects = rectangles(poses[lo:hi], vehicle)
            to_bounds[lo:hi] = _bounds_clearance(rects, bounds)
            if obstacles is None:
                continue
            if fast and hi - lo > 2:
                clear, ev, best = _bounded_obstacle_clearance(
                    rects, trans[lo : hi - 1], pair_need[lo : hi - 1], obstacles, margin, best
                )
                to_obst[lo:hi] = clear
                rep.distance_evaluations += int(ev.sum())
            else:
                to_obst[lo:hi] = _obstacle_distance(rects, obstacles)
                rep.distance_evaluations += hi - lo
    except _NoBound:
        to_obst, to_bounds = _clearances(poses, vehicle, obstacles, bounds)
        rep.distance_evaluations = n
    return to_obst, to_bounds


def _sweep_check(
    local: np.ndarray,
    vehicle: Vehicle,
    polygons: list[np.ndarray],
    bounds,
    rep: VerificationReport,
    origin,
    quantum: float = 0.0,
) -> tuple[Check, Check]:
    """The ``bounds`` and ``collision`` checks over the continuous motion (see the module docstring).

    The answer is that of evaluating the rectangle's exact distance at every
    placement (``tests/reference_impl.py`` keeps that slower form); the work is
    not: the obstacle distance is computed exactly only where a proven lower
    bound cannot rule a placement out (:func:`_bounded_obstacle_clearance`), and
    the independent golden-section searches for the minimum run side by side.
    ``rep.placements`` still counts every placement checked (proven clear, by a
    bound or exactly); ``rep.distance_evaluations`` counts the exact ones.
    """
    if len(local) == 1:
        idx, tau = np.zeros(1, dtype=np.int64), np.zeros(1)
        mot = None
        poses, times = local[:, 1:4].copy(), local[:, 0].copy()
        counts = np.zeros(0, dtype=np.int64)
        step = np.zeros(0)
    else:
        mot = _motions(local, vehicle, quantum)
        with np.errstate(over="ignore", invalid="ignore"):
            need = np.maximum(1.0, np.ceil(mot.disp / STEP))
            total_f = float(need.sum()) + len(need)
        if not math.isfinite(total_f) or total_f > MAX_PLACEMENTS:
            shown = f"{total_f:.3g}" if math.isfinite(total_f) else "unboundedly many"
            msg = (
                f"the path needs {shown} placements at {STEP * 1000:g} mm (more than {MAX_PLACEMENTS:,}); not verified"
            )
            x, y = local[:, 1], local[:, 2]
            out = np.nonzero((x < bounds[0]) | (x > bounds[2]) | (y < bounds[1]) | (y > bounds[3]))[0]
            if len(out):  # the rear axle itself is off the map: no need to look between rows
                j = int(out[0])
                return (
                    Check(
                        "bounds",
                        False,
                        f"the vehicle leaves the map: row {j} (rear axle x = "
                        f"{_num(x[j] + origin[0])}, y = {_num(y[j] + origin[1])}) is outside it",
                    ),
                    Check("collision", False, msg),
                )
            return Check("bounds", False, msg), Check("collision", False, msg)
        counts = need.astype(np.int64)
        # Placements tau = 0, 1/n, ..., 1 on every step (rows appear twice; harmless).
        idx = np.repeat(np.arange(len(counts)), counts + 1)
        start = np.cumsum(counts + 1) - (counts + 1)
        tau = (np.arange(len(idx)) - np.repeat(start, counts + 1)) / np.repeat(counts, counts + 1)
        poses, times = mot.poses(idx, tau), mot.times(idx, tau)
        last = start + counts
        poses[last] = local[1:, 1:4]  # land exactly on the rows
        poses[start] = local[:-1, 1:4]
        step = mot.disp / counts
    obstacles = _obstacle_union(polygons)
    to_obst, to_bounds = _placement_clearances(poses, idx, counts, step, mot, vehicle, obstacles, polygons, bounds, rep)
    rep.placements = len(poses)

    def at(t: float, pose) -> str:
        return f"at t = {t:.3f} s (rear axle x = {pose[0] + origin[0]:.3f}, y = {pose[1] + origin[1]:.3f})"

    def evaluate(pm: np.ndarray, obst: np.ndarray) -> np.ndarray:
        """Clearance of poses ``pm``: to the obstacles where ``obst``, else to the map edge (chunked)."""
        out = np.empty(len(pm))
        for lo in range(0, len(pm), _CHUNK):
            rects = rectangles(pm[lo : lo + _CHUNK], vehicle)
            o = obst[lo : lo + _CHUNK]
            part = np.empty(len(rects))
            if o.any():
                part[o] = _obstacle_distance(rects[o], obstacles)
                rep.distance_evaluations += int(o.sum())
            if not o.all():
                part[~o] = _bounds_clearance(rects[~o], bounds)
            out[lo : lo + _CHUNK] = part
        return out

    def golden(searches: list[tuple[bool, np.ndarray, float, float]]) -> list[tuple]:
        """Golden-section search for the minimum on each (obstacle?, step, tau_a, tau_b), side by side.

        Each search makes the very evaluations, in the very order, that it
        would make alone (30 iterations after the first two points).  Only the
        shapely / numpy calls are shared: each call evaluates, for every
        search, every point the next few iterations can ask for (both
        outcomes of each comparison not yet made), so 30 iterations take a
        dozen calls.  Returns per search ((tau_c, (clearance, pose)), (tau_d,
        (clearance, pose))).
        """
        g = (math.sqrt(5.0) - 1.0) / 2.0
        m_ = len(searches)
        cache: list[dict[float, tuple[float, np.ndarray]]] = [{} for _ in range(m_)]

        def after(a, b, c, d, left: bool):
            """The bracket after one iteration, and the point it evaluates (as the search computes them)."""
            if left:
                b, d = d, c
                c = b - g * (b - a)
                return (a, b, c, d), c
            a, c = c, d
            d = a + g * (b - a)
            return (a, b, c, d), d

        def reach(state, left, depth: int, out: list) -> None:
            for lf in (True, False) if left is None else (left,):
                nxt, t = after(*state, lf)
                out.append(t)
                if depth > 1:
                    reach(nxt, None, depth - 1, out)

        def fill(wanted: list[list[float]]) -> None:
            q_, t_ = [], []
            for q in range(m_):
                for t in wanted[q]:
                    if t not in cache[q]:
                        cache[q][t] = None  # placeholder: each point once
                        q_.append(q)
                        t_.append(t)
            if not q_:
                return
            qa = np.array(q_)
            pm = mot.poses(np.concatenate([searches[q][1] for q in q_]), np.array(t_))
            v = evaluate(pm, np.array([searches[q][0] for q in q_], dtype=bool))
            for n_, (q, t) in enumerate(zip(qa.tolist(), t_)):
                cache[q][t] = (float(v[n_]), pm[n_])

        state = []
        for _, _, a, b in searches:
            c, d = b - g * (b - a), a + g * (b - a)
            state.append((a, b, c, d))
        wanted = []
        for q in range(m_):
            w = [state[q][2], state[q][3]]
            reach(state[q], None, 2, w)
            wanted.append(w)
        fill(wanted)
        fc = [cache[q][state[q][2]] for q in range(m_)]
        fd = [cache[q][state[q][3]] for q in range(m_)]
        done = 0
        while done < 30:
            depth = 2 if done == 0 else min(3, 30 - done)
            if done:
                wanted = []
                for q in range(m_):
                    w: list[float] = []
                    reach(state[q], fc[q][0] < fd[q][0], depth, w)
                    wanted.append(w)
                fill(wanted)
            for _ in range(depth):
                for q in range(m_):
                    left = fc[q][0] < fd[q][0]
                    state[q], t = after(*state[q], left)
                    if left:
                        fd[q], fc[q] = fc[q], cache[q][t]
                    else:
                        fc[q], fd[q] = fd[q], cache[q][t]
            done += depth
        return [((state[q][2], fc[q]), (state[q][3], fd[q])) for q in range(m_)]

    def open_(clear: np.ndarray, what: str):
        """A finished (proven clear, failure text, (min clearance, t, pose)), or the index of the minimum."""
        touch = "leaves the map" if what == "map edge" else "touches an obstacle"
        if np.isnan(clear).any():
            k = int(np.argmax(np.isnan(clear)))
            return (
                False,
                f"the clearance to the {what} cannot be computed {at(float(times[k]), poses[k])}",
                (math.nan, float(times[k]), tuple(poses[k])),
            ), None
        j = int(np.argmin(clear))
        best = (float(clear[j]), float(times[j]), tuple(poses[j]))
        if clear[j] <= 0:
            first = int(np.argmax(clear <= 0))
            return (False, f"the vehicle {touch} {at(float(times[first]), poses[first])}", best), None
        if mot is None:
            return (True, "", best), None
        return None, (j, best)

    def bisect(clear: np.ndarray, what: str, best) -> tuple[bool, str, tuple[float, float, tuple]]:
        """Intervals (k, k+1) within one step whose clearances do not prove them clear
        are bisected, all of them a level at a time."""
        touch = "leaves the map" if what == "map edge" else "touches an obstacle"
        same = idx[1:] == idx[:-1]
        need = step[idx[:-1]]
        q = np.nonzero(same & (clear[:-1] + clear[1:] <= need))[0]
        si, ta, tb = idx[q], tau[q], tau[q + 1]
        ca, cb, d = clear[q], clear[q + 1], need[q]
        budget = MAX_REFINE
        while len(si):
            if float(d.max()) < MIN_STEP or len(si) > budget:
                w = int(np.argmin(np.minimum(ca, cb)))
                tq = float(mot.times(si[w : w + 1], ta[w : w + 1])[0])
                return (
                    False,
                    (
                        f"the vehicle grazes the {what} near t = {tq:.3f} s: clearance "
                        f"{min(ca[w], cb[w]):.2e} m cannot be proven positive"
                    ),
                    best,
                )
            budget -= len(si)
            tm = 0.5 * (ta + tb)
            pm = mot.poses(si, tm)
            cm = evaluate(pm, np.full(len(si), what == "obstacle"))
            rep.placements += len(si)
            w = int(np.argmin(cm))
            if cm[w] < best[0]:
                best = (float(cm[w]), float(mot.times(si[w : w + 1], tm[w : w + 1])[0]), tuple(pm[w]))
            if cm[w] <= 0:
                return False, f"the vehicle {touch} between placements {at(best[1], pm[w])}", best
            d = d / 2.0
            left = ca + cm <= d
            right = cm + cb <= d
            si = np.concatenate([si[left], si[right]])
            ta, tb = np.concatenate([ta[left], tm[right]]), np.concatenate([tm[left], tb[right]])
            ca, cb = np.concatenate([ca[left], cm[right]]), np.concatenate([cm[left], cb[right]])
            d = np.concatenate([d[left], d[right]])
        return True, "", best

    # Map edge first, then obstacles (each on its own; the order only fixes how the work is shared).
    whats = [(to_bounds, "map edge")] + ([(to_obst, "obstacle")] if obstacles is not None else [])
    done, pending = {}, {}
    for clear, what in whats:
        done[what], pending[what] = open_(clear, what)
    searches, owner = [], []
    for _clear, what in whats:
        if pending[what] is None:
            continue
        j = pending[what][0]
        for lo, hi in ((j - 1, j), (j, j + 1)):  # the continuous minimum near placement j, on its two intervals
            if lo < 0 or hi >= len(idx) or idx[lo] != idx[hi]:
                continue
            searches.append((what == "obstacle", idx[lo : lo + 1], float(tau[lo]), float(tau[hi])))
            owner.append(what)
    found = golden(searches) if searches else []
    for clear, what in whats:
        if pending[what] is None:
            continue
        best = pending[what][1]
        for (_, i, _, _), who, res in zip(searches, owner, found):
            if who != what:
                continue
            rep.placements += 32
            for t_, (cv, pv) in res:
                if cv < best[0]:
                    best = (cv, float(mot.times(i, np.array([t_]))[0]), tuple(pv))
        done[what] = bisect(clear, what, best)
    ok_b, why_b, best_b = done["map edge"]
    ok_o, why_o, best_o = done["obstacle"] if obstacles is not None else (True, "", (math.inf, math.nan, ()))
    best, to = (best_o, "obstacle") if best_o[0] <= best_b[0] else (best_b, "map edge")
    rep.min_clearance, rep.min_clearance_t, rep.min_clearance_to = best[0], best[1], to
    rep.min_clearance_xy = (float(best[2][0] + origin[0]), float(best[2][1] + origin[1]))
    cb = Check("bounds", ok_b, f"inside the map, {best_b[0]:.3f} m from its edge at the closest" if ok_b else why_b)
    if obstacles is None:
        co = Check("collision", True, "no obstacles")
    elif ok_o:
        co = Check(
            "collision", True, f"min clearance {best_o[0]:.4f} m at t = {best_o[1]:.2f} s ({rep.placements} placements)"
        )
    else:
        co = Check("collision", False, why_o)
    if mot is not None:
        approx = np.isfinite(mot.resid) & (mot.resid > 0)
        if approx.any():
            note = (
                f"; {int(approx.sum())} step(s) are not one arc (steering changed between rows?): their motion "
                f"is reconstructed to within {float(mot.resid[approx].max()) * 1000:.2f} mm"
            )
            cb.detail += note
            co.detail += note
    return cb, co


def verify_path(
    path: np.ndarray,
    vehicle: Vehicle,
    polygons: list[np.ndarray],
    bounds: tuple[float, float, float, float],
    start: np.ndarray,
    goal: np.ndarray,
    goal_tolerance: tuple[float, float],
    directions: tuple[int, ...],
    exact_goal: bool = False,
) -> VerificationReport:
    """Check ``path`` (n, 6: t, x, y, psi, v, delta) exactly; see the module docstring.

    ``directions`` holds the allowed signs of motion (-1 reverse, +1 forward).
    All geometry is shifted to a local frame (the bounds' corner) first.
    """
    # Hostile rows (coordinates near 1e300) overflow harmlessly into inf: the checks fail on them.
    with np.errstate(over="ignore", invalid="ignore"):
        return _verify(path, vehicle, polygons, bounds, start, goal, goal_tolerance, directions, exact_goal)


def _verify(path, vehicle, polygons, bounds, start, goal, goal_tolerance, directions, exact_goal) -> VerificationReport:
    rep = VerificationReport()
    path = np.asarray(path, dtype=float)
    if path.ndim != 2 or path.shape[1] != 6 or len(path) < 1:
        rep.checks.append(Check("format", False, "path must have rows of t, x, y, psi, v, delta"))
        return rep
    if not np.isfinite(path).all():
        rep.checks.append(Check("format", False, "path holds NaN or infinite values"))
        return rep
    rep.checks.append(Check("format", True, f"{len(path)} rows"))
    origin = np.array([bounds[0], bounds[1]])
    local = path.copy()
    local[:, 1:3] -= origin
    lb = (0.0, 0.0, bounds[2] - bounds[0], bounds[3] - bounds[1])
    lpolys = [np.asarray(p, dtype=float) - origin for p in polygons]
    kmax = vehicle.max_curvature
    # Rounding of the written rows: each coordinate of a row within q / 2 of the computed one, so a chord or a
    # sideways offset between two rows within sqrt(2) q of the computed one.
    q = position_quantum(path)
    q_step = math.sqrt(2.0) * q

    # Time.
    dt = np.diff(local[:, 0])
    t_ok = bool((dt > 0).all())
    rep.checks.append(
        Check(
            "time", t_ok, "t strictly increasing" if t_ok else f"t not increasing at row {int(np.argmin(dt > 0)) + 1}"
        )
    )

    # Start and goal.
    s_err = math.hypot(path[0, 1] - start[0], path[0, 2] - start[1])
    s_herr = abs(float(wrap_angle(path[0, 3] - start[2])))
    rep.checks.append(
        Check(
            "start",
            s_err <= POSE_TOL + q and s_herr <= POSE_TOL,
            f"first row is {s_err:.3g} m / {s_herr:.3g} rad from the start pose",
        )  # .3g: any magnitude
    )
    g_err = math.hypot(path[-1, 1] - goal[0], path[-1, 2] - goal[1])
    g_herr = abs(float(wrap_angle(path[-1, 3] - goal[2])))
    tol_p, tol_h = (POSE_TOL + q, POSE_TOL) if exact_goal else goal_tolerance
    rep.checks.append(
        Check(
            "goal",
            g_err <= tol_p + 1e-12 and g_herr <= tol_h + 1e-12,
            f"last row is {g_err:.4f} m / {g_herr:.4f} rad from the goal (tolerance {tol_p:g} m / {tol_h:g} rad)"
            if g_err < 1e6
            else f"last row is {g_err:.4g} m from the goal (tolerance {tol_p:g} m)",
        )
    )

    # Steering column within the limit.
    dmax = float(np.abs(path[:, 5]).max())
    rep.checks.append(
        Check(
            "steering", dmax <= vehicle.max_steer + 1e-9, f"max |delta| {dmax:.4f} rad (limit {vehicle.max_steer:.4f})"
        )
    )

    # Row-to-row kinematics, vectorised over the steps.
    p0, p1 = local[:-1, 1:4], local[1:, 1:4]
    dx, dy = p1[:, 0] - p0[:, 0], p1[:, 1] - p0[:, 1]
    chord = np.hypot(dx, dy)
    dpsi = np.asarray(wrap_angle(p1[:, 2] - p0[:, 2]), dtype=float).reshape(-1)
    with np.errstate(all="ignore"):
        m = p0[:, 2] + dpsi / 2.0
        lat = np.abs(-np.sin(m) * dx + np.cos(m) * dy)
        lon = np.cos(m) * dx + np.sin(m) * dy
        half = np.abs(dpsi) / 2.0
        arc = np.where(half > 1e-9, chord * half / np.sin(half), chord)
        kk = np.where(chord > 1e-12, np.abs(dpsi) / arc, np.where(np.abs(dpsi) > 1e-9, np.inf, 0.0))
        # The least curvature the rows allow once their rounding (q_step on the chord) is undone.
        kk_least = np.where(chord > 1e-12, np.abs(dpsi) / (arc + q_step), kk)
    moving = chord > 1e-12
    with np.errstate(over="ignore"):
        bad_lat = np.nonzero(moving & (lat > lateral_limit(chord, kmax) + q_step))[0].tolist()
    sign = np.where(lon > 0, 1, -1)
    bad_dir = np.nonzero(moving & ~np.isin(sign, list(directions)))[0].tolist()
    bad_curv = np.nonzero(kk_least > kmax * (1 + 1e-6) + 1e-9)[0].tolist()
    worst_curv = float(kk.max()) if len(kk) else 0.0

    def rows(b: list[int]) -> str:
        return ", ".join(str(i) for i in b[:5]) + (" ..." if len(b) > 5 else "")

    rep.checks.append(
        Check(
            "no_sideways",
            not bad_lat,
            "every step is one a car can make (along its heading)"
            if not bad_lat
            else f"sideways motion at rows {rows(bad_lat)}",
        )
    )
    rep.checks.append(
        Check(
            "curvature",
            not bad_curv,
            f"max curvature {worst_curv:.4f} 1/m (limit {kmax:.4f})"
            if not bad_curv
            else f"curvature above {kmax:.4f} 1/m at rows {rows(bad_curv)}",
        )
    )
    names = {(-1,): "reverse only", (1,): "forward only"}
    rep.checks.append(
        Check(
            "direction",
            not bad_dir,
            names.get(tuple(sorted(directions)), "forward and reverse")
            if not bad_dir
            else f"motion against the allowed direction "
            f"({names.get(tuple(sorted(directions)), 'forward and reverse')}) at rows {rows(bad_dir)}",
        )
    )

    # Bounds and collision: exact rectangles along the continuous motion.
    rep.checks.extend(_sweep_check(local, vehicle, lpolys, lb, rep, origin, q_step))
    return rep

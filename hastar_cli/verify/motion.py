"""The motion between two rows, reconstructed once: every check (kinematic and collision) uses it.

For each step (row i to row i + 1), in this order:

1. **the row's own input** -- the constant-steer arc of signed length ``v * dt`` and curvature
   ``tan(delta) / L`` -- when it lands on the next row (hastar's own paths, exact to 1e-6 m / rad).  Any
   turn angle: a 270 degree arc between two rows is a 270 degree arc, driven in the direction of ``v``.
2. **the circular arc tangent to the first row's heading through the second row** (another planner's
   rows, pose-only rows).  Driven the short way round when that agrees with the sign of ``v`` (or ``v``
   is not given); when ``v`` says the other direction, the same circle driven the long way round -- the
   only arc tangent to the heading that reaches the next row moving that way -- provided that is no
   longer than twice ``|v| dt``; otherwise the rows contradict their own ``v`` (:attr:`Motion.against`).
3. no arc fits (sideways motion): straight interpolation of (x, y, psi), so the collision check still
   sweeps something between the rows; the ``no_sideways`` check fails the step.

``v`` or ``delta`` NaN means the column was not given (a pose-only CSV): case 1 then does not apply and
the direction comes from the motion alone.  Vectorised over the steps; pure.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hastar_cli.geometry.vehicle import Vehicle, curvature, wrap_angle

#: Tolerances for kinematic checks (absolute, metres / radians).
POSE_TOL = 1e-6
LATERAL_TOL = 1e-6
LATERAL_REL = 1e-3
#: A step whose chord is at most this (m) is not moving unless its own arc says it is.
STILL = 1e-12

#: How each step's motion was reconstructed (:attr:`Motion.kind`).
OWN_ARC, SHORT_ARC, LONG_ARC, LINEAR = 0, 1, 2, 3


def position_quantum(path: np.ndarray) -> float:
    """How far (m) a row's position, as written in the scenario's frame, can be from the position that was
    computed: the float64 spacing at the path's largest coordinate (about 2e-9 m at 1e7 m, 1.9e-6 m at
    1e10 m).  Rows far from the origin are rounded to that grid when the local frame's origin is added back,
    so the kinematic checks allow for it; the collision check needs no allowance (it places the rectangle
    exactly where the rows say)."""
    xy = np.abs(np.asarray(path, dtype=float)[:, 1:3])
    return float(np.spacing(xy.max())) if xy.size else 0.0


def lateral_limit(chord, kappa_max: float):
    """Largest sideways offset (m) of a step of length ``chord`` a car can produce.

    Relative to the mean heading of the step's two rows, a path whose curvature
    stays within kappa_max deviates by at most kappa_max * chord / 2 in heading,
    hence by at most kappa_max * chord^2 / 4 sideways (exactly 0 for one arc).
    Anything more is sideways motion.
    """
    return LATERAL_TOL + LATERAL_REL * chord + kappa_max * chord * chord / 4.0


@dataclass
class Motion:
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
    kind: np.ndarray  # (m,) OWN_ARC, SHORT_ARC, LONG_ARC or LINEAR
    sign: np.ndarray  # (m,) direction of travel: +1 forward, -1 reverse, 0 not moving
    against: np.ndarray  # (m,) True: the rows move against the sign of their own v (no arc explains both)
    sideways: np.ndarray  # (m,) True: no arc a car can drive fits the two rows
    kappa: np.ndarray  # (m,) the least curvature the rows allow (rounding undone); own arcs: |k|

    def poses(self, i: np.ndarray, tau: np.ndarray) -> np.ndarray:
        # np.take: the same rows as p0[i], several times faster for thousands of placements
        p0, s, k = np.take(self.p0, i, axis=0), np.take(self.s, i) * tau, np.take(self.k, i)
        half = 0.5 * k * s
        chord = s * np.sinc(half / math.pi)
        mid = p0[:, 2] + half
        out = np.empty_like(p0)  # the arc's pose where the step is an arc, else p0; plus tau * delta
        out[:, 0] = p0[:, 0] + chord * np.cos(mid)
        out[:, 1] = p0[:, 1] + chord * np.sin(mid)
        out[:, 2] = p0[:, 2] + k * s
        linear = ~np.take(self.arc, i)
        if linear.any():
            out[linear] = p0[linear]
        out += tau[:, None] * np.take(self.delta, i, axis=0)
        return out

    def times(self, i: np.ndarray, tau: np.ndarray) -> np.ndarray:
        return self.t0[i] + tau * self.dt[i]


def residual(p0: np.ndarray, p1: np.ndarray, s: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Row p1 minus the end of the arc (s, k) from p0, heading wrapped; (m, 3)."""
    half = 0.5 * k * s
    chord = s * np.sinc(half / math.pi)
    mid = p0[:, 2] + half
    end = np.column_stack([p0[:, 0] + chord * np.cos(mid), p0[:, 1] + chord * np.sin(mid), p0[:, 2] + k * s])
    out = p1 - end
    out[:, 2] = np.asarray(wrap_angle(out[:, 2]), dtype=float).reshape(-1)
    return out


def reconstruct(local: np.ndarray, vehicle: Vehicle, quantum: float = 0.0) -> Motion:
    """The motion of every step of ``local`` (rows t, x, y, psi, v, delta); see the module docstring.

    ``quantum``: how far two written rows can be from the computed ones by rounding alone
    (:func:`position_quantum`); a row's own arc that misses the next row by no more is still that arc.
    """
    corners = vehicle.corners()
    a, b = corners[:, 0], corners[:, 1]
    rmax = float(np.hypot(a, b).max())
    kmax = vehicle.max_curvature
    q_step = math.sqrt(2.0) * quantum
    p0 = local[:-1, 1:4].copy()
    p1 = local[1:, 1:4]
    t0, dt = local[:-1, 0].copy(), np.diff(local[:, 0])
    psi0, v0, d0 = local[:-1, 3], local[:-1, 4], local[:-1, 5]
    dpsi = np.asarray(wrap_angle(p1[:, 2] - psi0), dtype=float).reshape(-1)
    dx, dy = p1[:, 0] - p0[:, 0], p1[:, 1] - p0[:, 1]
    chord = np.hypot(dx, dy)
    given = np.isfinite(v0)
    vsign = np.where(given, np.sign(np.where(given, v0, 0.0)), 0.0)
    with np.errstate(all="ignore"):
        # 1. the row's own input: the constant-steer arc of length v * dt.
        k1 = np.asarray(curvature(np.where(np.isfinite(d0), d0, 0.0), vehicle.wheelbase), dtype=float)
        s1 = np.where(given, v0, 0.0) * dt
        res1 = residual(p0, p1, s1, k1)
        own = (
            given
            & np.isfinite(d0)
            & (np.hypot(res1[:, 0], res1[:, 1]) <= POSE_TOL + quantum)
            & (np.abs(res1[:, 2]) <= POSE_TOL)
        )
        # 2. the circular arc tangent to the first row's heading, through the second row.
        mid = psi0 + dpsi / 2.0
        lat = -np.sin(mid) * dx + np.cos(mid) * dy
        lon = np.cos(mid) * dx + np.sin(mid) * dy
        half = np.abs(dpsi) / 2.0
        arc_len = np.where(half > 1e-9, chord * half / np.sin(half), chord)
        moving = chord > STILL
        fits = moving & (np.abs(lat) <= lateral_limit(chord, kmax))
        s2 = np.copysign(arc_len, lon)
        k2 = np.where(fits, dpsi / np.where(fits, s2, 1.0), 0.0)
        # ... the long way round the same circle when v says the other direction
        wrong_way = fits & (vsign != 0) & (np.sign(s2) != vsign)
        s_long = s2 - np.sign(s2) * 2.0 * math.pi / np.where(k2 != 0, np.abs(k2), np.inf)
        long_ok = wrong_way & (k2 != 0) & (np.abs(s_long) <= 2.0 * np.abs(np.where(given, v0, 0.0)) * dt + POSE_TOL)
        s2 = np.where(long_ok & ~own, s_long, s2)
        res2 = residual(p0, p1, s2, k2)
        is_arc = own | fits
        s = np.where(own, s1, np.where(fits, s2, 0.0))
        k = np.where(own, k1, k2)
        res = np.where(own[:, None], res1, res2)
        r2 = np.hypot(res[:, 0], res[:, 1]) + rmax * np.abs(res[:, 2])
        resid = np.where(own, 0.0, np.where(fits, np.where(r2 > POSE_TOL, r2, 0.0), np.inf))
        # Body point (a, b) travels |s| * sqrt((1 - b k)^2 + (a k)^2) along an arc: largest at a corner.
        f = np.sqrt((1.0 - b[None, :] * k[:, None]) ** 2 + (a[None, :] * k[:, None]) ** 2).max(axis=1)
        disp_arc = np.abs(s) * f + np.hypot(res[:, 0], res[:, 1]) + rmax * np.abs(res[:, 2])
        # 3. no arc fits: interpolate (x, y, psi) linearly.
        linear = np.column_stack([dx, dy, dpsi])
        delta = np.where(is_arc[:, None], res, linear)
        disp = np.where(is_arc, disp_arc, chord + rmax * np.abs(dpsi))
        k = np.where(is_arc, k, 0.0)
        kind = np.where(own, OWN_ARC, np.where(fits, np.where(long_ok, LONG_ARC, SHORT_ARC), LINEAR))
        sign = np.where(own, np.sign(s1), np.where(moving, np.where(lon > 0, 1.0, -1.0), 0.0))
        sign = np.where(~own & long_ok, vsign, sign)
        against = ~own & moving & (vsign != 0) & (sign != vsign)
        # Kinematic measures of the rows as written (rounding of far-away rows undone: q_step on the chord).
        sideways = ~own & moving & (np.abs(lat) > lateral_limit(chord, kmax) + q_step)
        arc_least = arc_len + q_step  # the long way round has the same curvature as the short way
        kappa = np.where(
            own, np.abs(k1), np.where(moving, np.abs(dpsi) / arc_least, np.where(np.abs(dpsi) > 1e-9, np.inf, 0.0))
        )
    return Motion(p0, is_arc, s, k, delta, t0, dt, disp, resid, kind, sign.astype(np.int8), against, sideways, kappa)

"""The row checks: format, time, start, goal, steering, and the motion checks (no_sideways, curvature,
direction) read off the one reconstruction of each step (:mod:`hastar_cli.verify.motion`).  Pure."""

from __future__ import annotations

import math

import numpy as np

from hastar_cli.geometry.vehicle import Vehicle, wrap_angle
from hastar_cli.verify.motion import POSE_TOL, Motion
from hastar_cli.verify.report import Check

DIRECTION_NAMES: dict[tuple[int, ...], str] = {(-1,): "reverse only", (1,): "forward only"}


def _rows(b) -> str:
    b = list(b)
    return ", ".join(str(i) for i in b[:5]) + (" ..." if len(b) > 5 else "")


def format_problem(path: np.ndarray) -> str | None:
    """Why ``path`` is not rows of t, x, y, psi, v, delta (v and delta may be NaN: not given), or None."""
    if path.ndim != 2 or path.shape[1] != 6 or len(path) < 1:
        return "path must have rows of t, x, y, psi, v, delta"
    if not np.isfinite(path[:, :4]).all() or np.isinf(path[:, 4:]).any():
        return "path holds NaN or infinite values"
    return None


def time_check(path: np.ndarray):
    dt = np.diff(path[:, 0])
    ok = bool((dt > 0).all())
    return Check("time", ok, "t strictly increasing" if ok else f"t not increasing at row {int(np.argmin(dt > 0)) + 1}")


def endpoint_checks(path: np.ndarray, start, goal, goal_tolerance, exact_goal: bool, q: float):
    """The ``start`` and ``goal`` checks; ``q`` the rounding of rows written far out."""
    s_err = math.hypot(path[0, 1] - start[0], path[0, 2] - start[1])
    s_herr = abs(float(wrap_angle(path[0, 3] - start[2])))
    c_start = Check(
        "start",
        s_err <= POSE_TOL + q and s_herr <= POSE_TOL,
        f"first row is {s_err:.3g} m / {s_herr:.3g} rad from the start pose",
    )  # .3g: any magnitude
    g_err = math.hypot(path[-1, 1] - goal[0], path[-1, 2] - goal[1])
    g_herr = abs(float(wrap_angle(path[-1, 3] - goal[2])))
    tol_p, tol_h = (POSE_TOL + q, POSE_TOL) if exact_goal else goal_tolerance
    c_goal = Check(
        "goal",
        g_err <= tol_p + 1e-12 and g_herr <= tol_h + 1e-12,
        f"last row is {g_err:.4f} m / {g_herr:.4f} rad from the goal (tolerance {tol_p:g} m / {tol_h:g} rad)"
        if g_err < 1e6
        else f"last row is {g_err:.4g} m from the goal (tolerance {tol_p:g} m)",
    )
    return c_start, c_goal


def steering_check(path: np.ndarray, vehicle: Vehicle):
    delta = path[:, 5]
    given = delta[np.isfinite(delta)]
    if not len(given):
        return Check("steering", True, "no delta column (pose-only rows): the curvature check bounds the steering")
    dmax = float(np.abs(given).max())
    return Check(
        "steering", dmax <= vehicle.max_steer + 1e-9, f"max |delta| {dmax:.4f} rad (limit {vehicle.max_steer:.4f})"
    )


#: ``travel``: how far a step's length may fall outside its speeds' range times its time, relative to that (rows
#: written with rounded times, another planner's own integration), on top of POSE_TOL and the rows' rounding.
TRAVEL_REL = 0.01


def travel_check(local: np.ndarray, mot: Motion | None, q: float, timed: bool = True) -> Check:
    """``travel``: every step whose row gives v covers the distance its speeds drive in its time: between
    min and max of |v| at its two rows, times dt (hastar's rows hold v over the step, so both ends give |v| dt;
    a trajectory's or another planner's rows give the speed at each row, and any speed profile between them
    covers a distance in that range).  A row saying 2 m/s for 1 s whose pose stays put, or a spin in place,
    is not a motion its inputs make.  The length is the reconstructed step's (:mod:`hastar_cli.verify.motion`);
    rows without v, with v 0 on every row (a placeholder), or without times (``timed`` False: the t column holds
    a pose-only CSV's row numbers) are not judged."""
    if mot is None:
        return Check("travel", True, "one row: no step")
    if not timed:
        return Check("travel", True, "no t column: not judged")
    v = np.abs(local[:, 4])
    given = np.isfinite(v[:-1])
    if not given.any():
        return Check("travel", True, "no v column (pose-only rows): not judged")
    if not (v[:-1][given] > 0).any():
        return Check("travel", True, "v is 0 on every row (another planner's placeholder): not judged")
    v0 = np.where(given, v[:-1], 0.0)
    v1 = np.where(np.isfinite(v[1:]), v[1:], v0)
    lo, hi = np.minimum(v0, v1) * mot.dt, np.maximum(v0, v1) * mot.dt
    got = np.where(mot.arc, np.abs(mot.s), np.hypot(mot.delta[:, 0], mot.delta[:, 1]))
    tol = POSE_TOL + 2.0 * math.sqrt(2.0) * q + TRAVEL_REL * hi
    bad = np.nonzero(given & ((got < lo - tol) | (got > hi + tol)))[0].tolist()
    if bad:
        i = bad[0]
        want = f"{lo[i]:.4g} m" if lo[i] == hi[i] else f"{lo[i]:.4g}-{hi[i]:.4g} m"
        return Check(
            "travel",
            False,
            f"steps not as long as their own v drives them at rows {_rows(bad)} (row {i}: |v| dt = {want}, "
            f"the rows move {got[i]:.4g} m)",
        )
    return Check("travel", True, "every step as long as its own v drives it (|v| dt)")


def motion_checks(mot: Motion | None, vehicle: Vehicle, directions: tuple[int, ...]):
    """``no_sideways``, ``curvature`` and ``direction`` of every step, as reconstructed."""
    kmax = vehicle.max_curvature
    if mot is None:
        bad_lat, bad_curv, bad_dir, against, worst = [], [], [], [], 0.0
    else:
        bad_lat = np.nonzero(mot.sideways)[0].tolist()
        bad_curv = np.nonzero(mot.kappa > kmax * (1 + 1e-6) + 1e-9)[0].tolist()
        against = np.nonzero(mot.against)[0].tolist()
        ok_sign = np.zeros(len(mot.sign), dtype=bool)
        for d in directions:
            ok_sign |= mot.sign == d
        bad_dir = np.nonzero((mot.sign != 0) & ~ok_sign)[0].tolist()
        worst = float(mot.kappa[np.isfinite(mot.kappa)].max()) if np.isfinite(mot.kappa).any() else math.inf
        if not np.isfinite(mot.kappa).all():
            worst = math.inf
    allowed = DIRECTION_NAMES.get(tuple(sorted(directions)), "forward and reverse")
    c_lat = Check(
        "no_sideways",
        not bad_lat,
        "every step is one a car can make (along its heading)"
        if not bad_lat
        else f"sideways motion at rows {_rows(bad_lat)}",
    )
    c_curv = Check(
        "curvature",
        not bad_curv,
        f"max curvature {worst:.4f} 1/m (limit {kmax:.4f})"
        if not bad_curv
        else f"curvature above {kmax:.4f} 1/m at rows {_rows(bad_curv)}",
    )
    if against:
        c_dir = Check("direction", False, f"the rows move against the sign of their own v at rows {_rows(against)}")
    elif bad_dir:
        c_dir = Check("direction", False, f"motion against the allowed direction ({allowed}) at rows {_rows(bad_dir)}")
    else:
        c_dir = Check("direction", True, allowed)
    return c_lat, c_curv, c_dir

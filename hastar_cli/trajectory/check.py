"""Exact verification of a trajectory: each limit at every row, and the path checks on its motion.

Checks (each a :class:`hastar_cli.verify.Check`), on rows ``t, x, y, psi, v, a, delta, delta_rate, gear``:

``format``         finite numbers, gear +1 or -1
``time``           t strictly increasing
``rest``           speed 0 at the first and the last row
``speed``          |v| <= max_speed; v has the sign of the gear (or is 0)
``motion``         each step's arc length is the one its speeds drive ((|v_i| + |v_{i+1}|) / 2 * dt), in the gear's direction
``acceleration``   |(v_{i+1} - v_i) / dt| <= max_acceleration, and the a column says so
``steering_rate``  |(delta_{i+1} - delta_i) / dt| <= max_steering_rate, and the delta_rate column says so
``jerk``           with a jerk limit: |(a_{i+1} - a_i) / ((dt_i + dt_{i+1}) / 2)| <= max_jerk, the car at rest
                   (a = 0) before the first row and after the last
``gear_change``    the gear changes only between two rows at standstill at the same pose

then every check of :func:`hastar_cli.verify.verify_path` on the rows' t, x, y, psi, v, delta (start, goal,
steering angle, curvature, sideways motion, direction, bounds, and the exact collision check of the
continuous motion between rows).  A failure names the first offending row (rows count from 0, the
header not included).
"""

from __future__ import annotations

import math
import re

import numpy as np

from hastar_cli.geometry.vehicle import Vehicle
from hastar_cli.trajectory.build import Limits
from hastar_cli.verify.path import Check, VerificationReport, position_quantum, verify_path

#: Relative slack on a limit (float rounding only): 2.5 m/s * (1 + 1e-9).
REL_TOL = 1e-9
#: Absolute slack on a column's consistency with the rows around it.
ABS_TOL = 1e-6


def _first(bad: np.ndarray) -> int:
    return int(np.argmax(bad))


def verify_trajectory(
    rows: np.ndarray,
    vehicle: Vehicle,
    polygons: list[np.ndarray],
    bounds: tuple[float, float, float, float],
    start: np.ndarray,
    goal: np.ndarray,
    goal_tolerance: tuple[float, float],
    directions: tuple[int, ...],
    limits: Limits,
    drawn: list[np.ndarray] = (),  # type: ignore[assignment]
) -> VerificationReport:
    """Check trajectory ``rows`` (n, 9) exactly (see the module docstring).  ``directions``: the allowed signs
    of motion, and ``drawn`` the repaired polygons' rings as drawn, as for
    :func:`hastar_cli.verify.path.verify_path`."""
    rows = np.asarray(rows, dtype=float)
    rep = VerificationReport()
    if rows.ndim != 2 or rows.shape[1] != 9 or len(rows) < 1:
        rep.checks.append(Check("format", False, "rows must hold t, x, y, psi, v, a, delta, delta_rate, gear"))
        return rep
    if not np.isfinite(rows).all():
        rep.checks.append(Check("format", False, f"row {_first(~np.isfinite(rows).all(axis=1))} holds NaN or inf"))
        return rep
    t, x, y, psi, v, a, delta, rate, gear = rows.T
    bad_gear = (gear != 1) & (gear != -1)
    if bad_gear.any():
        rep.checks.append(
            Check("format", False, f"row {_first(bad_gear)}: gear must be 1 or -1, not {gear[bad_gear][0]:g}")
        )
        return rep
    dt = np.diff(t)
    if not (dt > 0).all():
        rep.checks.append(Check("format", True, f"{len(rows)} rows"))
        rep.checks.append(Check("time", False, f"t not increasing at row {_first(~(dt > 0)) + 1}"))
        return rep
    with np.errstate(over="ignore", invalid="ignore"):
        return _checks(rows, rep, vehicle, polygons, bounds, start, goal, goal_tolerance, directions, limits, drawn)


def _checks(rows, rep, vehicle, polygons, bounds, start, goal, goal_tolerance, directions, limits, drawn=()):
    t, _, _, _, v, a, delta, rate, gear = rows.T
    dt = np.diff(t)
    rep.checks.append(Check("format", True, f"{len(rows)} rows"))
    rep.checks.append(Check("time", True, "t strictly increasing"))
    rep.checks.append(_rest(v))
    if _limit(rep, "speed", v, limits.max_speed, "m/s", "v"):
        wrong = v * gear < 0
        if wrong.any():
            c = rep.checks[-1]
            c.passed, c.detail = False, f"row {_first(wrong)}: v = {v[wrong][0]:g} m/s against gear {gear[wrong][0]:g}"
    motion, still = _motion(rows, bounds)
    rep.checks.append(motion)
    acc = np.diff(v) / dt
    _limit(rep, "acceleration", acc, limits.max_acceleration, "m/s^2", "a")
    _column(rep, a[:-1], acc, "a")
    drate = np.diff(delta) / dt
    _limit(rep, "steering_rate", drate, limits.max_steering_rate, "rad/s", "delta_rate")
    _column(rep, rate[:-1], drate, "delta_rate")
    if limits.max_jerk is not None:
        # a per step, from rest before the first row to rest after the last one
        acc0 = np.r_[0.0, acc, 0.0]
        span = 0.5 * (np.r_[0.0, dt] + np.r_[dt, 0.0])
        _limit(rep, "jerk", np.diff(acc0) / span, limits.max_jerk, "m/s^3", "jerk")
    shift = gear[1:] != gear[:-1]
    moving_shift = shift & ((v[:-1] != 0) | (v[1:] != 0) | ~still)
    if moving_shift.any():
        i = _first(moving_shift)
        rep.checks.append(
            Check("gear_change", False, f"row {i}: the gear changes to row {i + 1} without standing still")
        )
    else:
        rep.checks.append(Check("gear_change", True, f"{int(shift.sum())} gear change(s), each at standstill"))
    # every path check, on the motion the rows describe (t, x, y, psi, v, delta)
    prep = verify_path(
        rows[:, [0, 1, 2, 3, 4, 6]], vehicle, polygons, bounds, start, goal, goal_tolerance, directions, drawn=drawn
    )
    for c in prep.checks:
        if c.name in ("format", "time", "travel"):  # (travel: the trajectory's own motion check, stricter)
            continue
        if not c.passed:
            c.detail = _name_row(c.detail, t)
        rep.checks.append(c)
    rep.min_clearance, rep.min_clearance_t = prep.min_clearance, prep.min_clearance_t
    rep.min_clearance_xy, rep.min_clearance_to = prep.min_clearance_xy, prep.min_clearance_to
    rep.placements, rep.distance_evaluations = prep.placements, prep.distance_evaluations
    return rep


def _rest(v: np.ndarray) -> Check:
    if v[0] == 0 and v[-1] == 0:
        return Check("rest", True, "at rest at the first and the last row")
    i = 0 if v[0] != 0 else len(v) - 1
    return Check("rest", False, f"row {i} is not at rest (v = {v[i]:g} m/s)")


def _limit(rep: VerificationReport, name: str, values: np.ndarray, lim: float, unit: str, what: str) -> bool:
    """Append the check |values| <= lim (float rounding allowed for), naming the first row over it."""
    over = np.abs(values) > lim * (1 + REL_TOL)
    if over.any():
        i = _first(over)
        rep.checks.append(
            Check(name, False, f"row {i}: |{what}| = {abs(values[i]):.6g} {unit} above the limit {lim:g} {unit}")
        )
        return False
    top = float(np.abs(values).max()) if len(values) else 0.0
    rep.checks.append(Check(name, True, f"max |{what}| {top:.4f} {unit} (limit {lim:g})"))
    return True


def _column(rep: VerificationReport, col: np.ndarray, actual: np.ndarray, what: str) -> None:
    """The written column must say what the rows do (else the last check fails, naming the row)."""
    off = np.abs(col - actual) > ABS_TOL + 1e-6 * np.abs(actual)
    c = rep.checks[-1]
    if off.any() and c.passed:
        i = _first(off)
        c.passed = False
        c.detail = f"row {i}: the {what} column says {col[i]:.6g}, the rows around it {actual[i]:.6g}"


def _motion(rows: np.ndarray, bounds) -> tuple[Check, np.ndarray]:
    """Each step's arc length against its mean speed times dt, in the gear's direction; also which steps
    stand still (same pose, for the gear-change check).  Lengths allow for the rounding of far-away rows."""
    t, x, y, psi, v, gear = rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3], rows[:, 4], rows[:, 8]
    q = 2.0 * math.sqrt(2.0) * position_quantum(rows[:, :6])
    dx, dy = np.diff(x - float(bounds[0])), np.diff(y - float(bounds[1]))
    chord = np.hypot(dx, dy)
    dpsi = (np.diff(psi) + math.pi) % (2 * math.pi) - math.pi
    half = np.abs(dpsi) / 2.0
    arc = np.where(half > 1e-9, chord * half / np.where(half > 1e-9, np.sin(half), 1.0), chord)
    driven = 0.5 * (np.abs(v[:-1]) + np.abs(v[1:])) * np.diff(t)
    mid = psi[:-1] + dpsi / 2.0
    lon = np.cos(mid) * dx + np.sin(mid) * dy
    still = (chord <= ABS_TOL + q) & (np.abs(dpsi) <= ABS_TOL)
    off = np.abs(arc - driven) > ABS_TOL + 1e-6 * driven + q
    backwards = (chord > ABS_TOL + q) & (np.sign(lon) != gear[:-1])
    if off.any():
        i = _first(off)
        why = f"row {i}: the step to row {i + 1} is {arc[i]:.6g} m long, its speeds drive {driven[i]:.6g} m"
        return Check("motion", False, why), still
    if backwards.any():
        i = _first(backwards)
        return Check("motion", False, f"row {i}: the step to row {i + 1} moves against gear {gear[i]:g}"), still
    return Check("motion", True, "every step as long as its speeds drive, in its gear"), still


def _name_row(detail: str, t: np.ndarray) -> str:
    """Add the row to a path check's "at t = ... s" (the step from that row on)."""
    m = re.search(r"t = (-?[0-9.]+(?:e[-+]?[0-9]+)?) s", detail)
    if not m or detail.startswith("row "):
        return detail
    i = int(np.clip(np.searchsorted(t, float(m.group(1)) + 5e-4, side="right") - 1, 0, len(t) - 1))
    return f"row {i}: {detail}"

"""Exact, grid-independent verification of a path against the obstacles as drawn.

What is checked (each a named :class:`Check`):

``format``       rows of finite t, x, y, psi (v, delta finite or not given)
``time``         t strictly increasing
``start``        the first row is the start pose (1e-6 m / rad)
``goal``         the last row is within the goal tolerance
``steering``     |delta| column within the steering limit
``no_sideways``  every row-to-row step is tangent to the heading (a circular arc)
``curvature``    each step's curvature within tan(delta_max) / L
``direction``    each step moves in an allowed direction (reverse / forward), and as its own v says
``travel``       each step is as long as its own v drives it in its time, |v| dt (where v is given)
``bounds``       the vehicle rectangle never leaves the map bounds
``collision``    the vehicle rectangle never touches an obstacle

Every check reads the same motion between two rows (:mod:`hastar_cli.verify.motion`): the row's own
constant-steer arc when it lands on the next row, any turn angle; otherwise the circular arc through
both rows, driven the way ``v`` says; otherwise straight interpolation.  The direction of a step is the
sign of that motion, never a chord compared with a wrapped heading change.

The obstacles are every obstacle as drawn (:mod:`hastar_cli.verify.obstacles`): the polygons given (the
repaired covers the planner used), and, as lines, the rings the file drew (``drawn``); a polygon that is
a segment or a point in floating point stays a segment or a point; nothing is merged in a union.  The
rectangle's distance to them is computed at placements no more than 5 mm of body travel apart, with a
Lipschitz proof in between and bisection where that does not suffice (:mod:`hastar_cli.verify.sweep`):
exactly (shapely) wherever a decision rests on it, and otherwise bounded by the compiled kernel's
double-precision value when it is built (the reported minimum clearance is that value where it is clear
of contact; the module says which computation gives what).

Works on any path with the ``path.csv`` columns t, x, y, psi, v, delta, so it can check another
planner's output too; ``v`` and ``delta`` may be NaN (a pose-only CSV).  Pure: no files.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from hastar_cli.geometry.vehicle import Vehicle
from hastar_cli.verify import kinematics
from hastar_cli.verify.motion import LATERAL_REL, LATERAL_TOL, POSE_TOL, lateral_limit, position_quantum, reconstruct
from hastar_cli.verify.obstacles import ObstacleSet
from hastar_cli.verify.report import CHECK_NAMES, Check, VerificationReport
from hastar_cli.verify.sweep import MAX_PLACEMENTS, MAX_REFINE, MIN_STEP, STEP, bounds_clearance, rectangles, sweep

__all__ = [
    "CHECK_NAMES",
    "Check",
    "LATERAL_REL",
    "LATERAL_TOL",
    "MAX_PLACEMENTS",
    "MAX_REFINE",
    "MIN_STEP",
    "POSE_TOL",
    "STEP",
    "ObstacleSet",
    "VerificationReport",
    "body_clearance",
    "lateral_limit",
    "position_quantum",
    "rectangles",
    "verify_path",
]


def body_clearance(
    poses: np.ndarray,
    vehicle: Vehicle,
    polygons: list[np.ndarray],
    bounds: tuple[float, float, float, float],
    drawn: Sequence[np.ndarray] = (),
) -> np.ndarray:
    """Exact clearance (m) of the vehicle rectangle at each pose to the obstacles and the bounds' outside.

    0 (or negative, for the bounds) means touching or overlapping.  Every obstacle counts as drawn, a
    zero-area one included (:class:`ObstacleSet`).  Coordinates must share one frame; use a local one for
    maps far from the origin.
    """
    import shapely

    poses = np.asarray(poses, dtype=float).reshape(-1, 3)
    rects = rectangles(poses, vehicle)
    to_bounds = bounds_clearance(rects, bounds)
    obstacles = ObstacleSet(polygons, drawn)
    if not len(obstacles):
        return to_bounds
    with np.errstate(all="ignore"):
        to_obst = obstacles.distance(shapely.polygons(rects))
    return np.minimum(to_obst, to_bounds)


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
    drawn: Sequence[np.ndarray] = (),
    obstacles: ObstacleSet | None = None,
    timed: bool = True,
) -> VerificationReport:
    """Check ``path`` (n, 6: t, x, y, psi, v, delta) exactly; see the module docstring.

    ``timed`` False: the t column holds no times (a pose-only CSV's row numbers), so the ``travel`` check does
    not judge v against it.

    ``polygons``: the obstacles (simple polygons; any ring is taken as drawn); ``drawn``: rings whose edges
    are obstacles too (the rings of repaired polygons as the file wrote them).  ``obstacles``: the same
    two, already made an :class:`ObstacleSet` in the local frame (``polygons - bounds corner``), to build
    it once per map (the planner's world does); ``polygons`` and ``drawn`` are then not read.
    ``directions`` holds the allowed signs of motion (-1 reverse, +1 forward).  All geometry is shifted to
    a local frame (the bounds' corner) first.
    """
    # Hostile rows (coordinates near 1e300) overflow harmlessly into inf: the checks fail on them.
    with np.errstate(over="ignore", invalid="ignore"):
        return _verify(
            np.asarray(path, dtype=float),
            vehicle,
            polygons,
            drawn,
            bounds,
            start,
            goal,
            goal_tolerance,
            directions,
            exact_goal,
            obstacles,
            timed,
        )


def _verify(
    path, vehicle, polygons, drawn, bounds, start, goal, goal_tolerance, directions, exact_goal, obstacles, timed
):
    rep = VerificationReport()
    why = kinematics.format_problem(path)
    if why is not None:
        rep.checks.append(Check("format", False, why))
        return rep
    given = "" if np.isfinite(path[:, 4:]).all() else " (v or delta not given: read from the motion)"
    rep.checks.append(Check("format", True, f"{len(path)} rows{given}"))
    origin = np.array([bounds[0], bounds[1]])
    local = path.copy()
    local[:, 1:3] -= origin
    lb = (0.0, 0.0, bounds[2] - bounds[0], bounds[3] - bounds[1])
    # Rounding of the written rows: each coordinate of a row within q / 2 of the computed one, so a chord or a
    # sideways offset between two rows within sqrt(2) q of the computed one.
    q = position_quantum(path)
    rep.checks.append(kinematics.time_check(path))
    rep.checks.extend(kinematics.endpoint_checks(path, start, goal, goal_tolerance, exact_goal, q))
    rep.checks.append(kinematics.steering_check(path, vehicle))
    mot = reconstruct(local, vehicle, q) if len(local) > 1 else None
    rep.checks.extend(kinematics.motion_checks(mot, vehicle, directions))
    rep.checks.append(kinematics.travel_check(local, mot, q, timed))
    if obstacles is None:
        obstacles = ObstacleSet(
            [np.asarray(p, dtype=float) - origin for p in polygons],
            [np.asarray(p, dtype=float) - origin for p in drawn],
        )
    rep.checks.extend(_swept_checks(local, mot, vehicle, obstacles, lb, rep, origin))
    return rep


def _num(v: float) -> str:
    return f"{v:.3f}" if abs(v) < 1e6 else f"{v:.4g}"


def _swept_checks(local, mot, vehicle, obstacles: ObstacleSet, bounds, rep, origin) -> tuple[Check, Check]:
    """The ``bounds`` and ``collision`` checks from the sweep (:func:`hastar_cli.verify.sweep.sweep`)."""
    done = sweep(local, mot, vehicle, obstacles, bounds, rep, origin)
    if isinstance(done, float):
        shown = f"{done:.3g}" if math.isfinite(done) else "unboundedly many"
        msg = f"the path needs {shown} placements at {STEP * 1000:g} mm (more than {MAX_PLACEMENTS:,}); not verified"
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
    ok_b, why_b, best_b = done["map edge"]
    ok_o, why_o, best_o = (
        done["obstacle"]
        if done["obstacle"] is not None
        else (True, "", (math.inf, math.nan, (math.nan, math.nan, math.nan)))
    )
    best, to = (best_o, "obstacle") if best_o[0] <= best_b[0] else (best_b, "map edge")
    rep.min_clearance, rep.min_clearance_t, rep.min_clearance_to = best[0], best[1], to
    rep.min_clearance_xy = (float(best[2][0] + origin[0]), float(best[2][1] + origin[1]))
    cb = Check("bounds", ok_b, f"inside the map, {best_b[0]:.3f} m from its edge at the closest" if ok_b else why_b)
    if done["obstacle"] is None:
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

"""Exact, grid-independent verification of a path against the scenario's original polygons.

The vehicle rectangle is placed at every path row and at fine steps between
rows (no body point moves more than ``step`` metres between two placements),
and its exact distance to the obstacle polygons and to the outside of the map
bounds is computed with shapely.  A body point between two placements is
within step/2 of itself at one of them, so a minimum clearance above step/2
proves the continuous motion never touches an obstacle.

Kinematics are checked row to row: each step must be a circular arc tangent
to the heading (no sideways motion) whose curvature is within tan(delta_max)/L,
in an allowed direction; the first row must be the start pose and the last
within the goal tolerance.

Works on any path with the ``path.csv`` columns t, x, y, psi, v, delta, so it
can check another planner's output too.  Pure: no files.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .model import Vehicle, arc_poses, body_point_speed_factor, curvature, wrap_angle

#: Largest body-point displacement between two checked placements, metres.
STEP = 0.005
#: Tolerances for kinematic checks (absolute, metres / radians).
POSE_TOL = 1e-6
LATERAL_TOL = 1e-6
LATERAL_REL = 1e-3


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
    placements: int = 0

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def failures(self) -> list[Check]:
        return [c for c in self.checks if not c.passed]


def _interpolate(path: np.ndarray, vehicle: Vehicle, kappa_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Poses at every row and between rows (n, 3) plus their times (n,)."""
    f = body_point_speed_factor(vehicle, max(kappa_max, 1e-12))
    reach = max(abs(vehicle.rear_extent), abs(vehicle.front_extent), vehicle.half_width) + vehicle.half_width
    poses = [path[:1, 1:4]]
    times = [path[:1, 0]]
    for i in range(len(path) - 1):
        t0, x0, y0, p0, v0, d0 = path[i]
        t1 = path[i + 1, 0]
        dt = t1 - t0
        k = float(curvature(d0, vehicle.wheelbase))
        end = arc_poses(path[i, 1:4], np.array([v0 * dt]), k)[0]
        exact = (
            np.hypot(end[0] - path[i + 1, 1], end[1] - path[i + 1, 2]) <= POSE_TOL
            and abs(float(wrap_angle(end[2] - path[i + 1, 3]))) <= POSE_TOL
        )
        if exact:
            n = max(1, int(math.ceil(abs(v0 * dt) * f / STEP)))
            tau = np.arange(1, n + 1) / n
            seg = arc_poses(path[i, 1:4], v0 * dt * tau, k)
            seg[-1] = path[i + 1, 1:4]
        else:
            dpsi = float(wrap_angle(path[i + 1, 3] - p0))
            disp = math.hypot(path[i + 1, 1] - x0, path[i + 1, 2] - y0) + reach * abs(dpsi)
            n = max(1, int(math.ceil(disp / STEP)))
            tau = np.arange(1, n + 1) / n
            seg = np.column_stack(
                [x0 + tau * (path[i + 1, 1] - x0), y0 + tau * (path[i + 1, 2] - y0), p0 + tau * dpsi]
            )
        poses.append(seg)
        times.append(t0 + tau * dt)
    return np.concatenate(poses), np.concatenate(times)


def rectangles(poses: np.ndarray, vehicle: Vehicle) -> np.ndarray:
    """Vehicle body corners (n, 4, 2) for rear-axle poses (n, 3)."""
    corners = vehicle.corners()
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    x = poses[:, 0:1] + c[:, None] * corners[None, :, 0] - s[:, None] * corners[None, :, 1]
    y = poses[:, 1:2] + s[:, None] * corners[None, :, 0] + c[:, None] * corners[None, :, 1]
    return np.stack([x, y], axis=-1)


def body_clearance(
    poses: np.ndarray, vehicle: Vehicle, polygons: list[np.ndarray], bounds: tuple[float, float, float, float]
) -> np.ndarray:
    """Exact clearance (m) of the vehicle rectangle at each pose to obstacles and the bounds' outside.

    0 (or negative, for the bounds) means touching or overlapping.  Coordinates
    must share one frame; use a local one for maps far from the origin.
    """
    import shapely

    rects = rectangles(poses, vehicle)
    xmin, ymin, xmax, ymax = bounds
    cx, cy = rects[..., 0], rects[..., 1]
    to_bounds = np.minimum.reduce([cx - xmin, xmax - cx, cy - ymin, ymax - cy]).min(axis=1)
    if not polygons:
        return to_bounds
    obstacles = shapely.union_all([shapely.Polygon(p) for p in polygons])
    shapely.prepare(obstacles)
    geoms = shapely.polygons(rects)
    d = shapely.distance(geoms, obstacles)
    return np.minimum(d, to_bounds)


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

    # Time.
    dt = np.diff(local[:, 0])
    rep.checks.append(
        Check("time", bool((dt > 0).all()) if len(dt) else True, "t strictly increasing" if (dt > 0).all() else
              f"t not increasing at row {int(np.argmin(dt > 0)) + 1}")
    )

    # Start and goal.
    s_err = math.hypot(path[0, 1] - start[0], path[0, 2] - start[1])
    s_herr = abs(float(wrap_angle(path[0, 3] - start[2])))
    rep.checks.append(
        Check("start", s_err <= POSE_TOL and s_herr <= POSE_TOL,
              f"first row is {s_err:.3g} m / {s_herr:.3g} rad from the start pose")
    )
    g_err = math.hypot(path[-1, 1] - goal[0], path[-1, 2] - goal[1])
    g_herr = abs(float(wrap_angle(path[-1, 3] - goal[2])))
    tol_p, tol_h = (POSE_TOL, POSE_TOL) if exact_goal else goal_tolerance
    rep.checks.append(
        Check("goal", g_err <= tol_p + 1e-12 and g_herr <= tol_h + 1e-12,
              f"last row is {g_err:.4f} m / {g_herr:.4f} rad from the goal (tolerance {tol_p:g} m / {tol_h:g} rad)")
    )

    # Steering column within the limit.
    dmax = float(np.abs(path[:, 5]).max())
    rep.checks.append(
        Check("steering", dmax <= vehicle.max_steer + 1e-9,
              f"max |delta| {dmax:.4f} rad (limit {vehicle.max_steer:.4f})")
    )

    # Row-to-row kinematics.
    bad_lat, bad_curv, bad_dir = [], [], []
    worst_curv = 0.0
    for i in range(len(local) - 1):
        x0, y0, p0 = local[i, 1:4]
        x1, y1, p1 = local[i + 1, 1:4]
        dx, dy = x1 - x0, y1 - y0
        chord = math.hypot(dx, dy)
        dpsi = float(wrap_angle(p1 - p0))
        if chord <= 1e-12:
            if abs(dpsi) > 1e-9:
                bad_curv.append(i)
            continue
        m = p0 + dpsi / 2.0
        lat = abs(-math.sin(m) * dx + math.cos(m) * dy)
        lon = math.cos(m) * dx + math.sin(m) * dy
        if lat > LATERAL_TOL + LATERAL_REL * chord:
            bad_lat.append(i)
        sign = 1 if lon > 0 else -1
        if sign not in directions:
            bad_dir.append(i)
        half = abs(dpsi) / 2.0
        arc = chord * (half / math.sin(half)) if half > 1e-9 else chord
        kk = abs(dpsi) / arc
        worst_curv = max(worst_curv, kk)
        if kk > kmax * (1 + 1e-6) + 1e-9:
            bad_curv.append(i)

    def rows(b: list[int]) -> str:
        return ", ".join(str(i) for i in b[:5]) + (" ..." if len(b) > 5 else "")

    rep.checks.append(Check("no_sideways", not bad_lat, "every step tangent to the heading" if not bad_lat
                            else f"sideways motion at rows {rows(bad_lat)}"))
    rep.checks.append(Check("curvature", not bad_curv,
                            f"max curvature {worst_curv:.4f} 1/m (limit {kmax:.4f})" if not bad_curv
                            else f"curvature above {kmax:.4f} 1/m at rows {rows(bad_curv)}"))
    names = {(-1,): "reverse only", (1,): "forward only"}
    rep.checks.append(Check("direction", not bad_dir,
                            names.get(tuple(sorted(directions)), "forward and reverse") if not bad_dir
                            else f"motion against the allowed direction at rows {rows(bad_dir)}"))

    # Collision: exact rectangles at rows and between rows.
    poses, times = _interpolate(local, vehicle, kmax)
    clear = body_clearance(poses, vehicle, lpolys, lb)
    rep.placements = len(poses)
    k = int(np.argmin(clear))
    rep.min_clearance = float(clear[k])
    rep.min_clearance_t = float(times[k])
    rep.min_clearance_xy = (float(poses[k, 0] + origin[0]), float(poses[k, 1] + origin[1]))
    ok = rep.min_clearance > STEP / 2.0
    if ok:
        detail = (f"min clearance {rep.min_clearance:.3f} m at t = {rep.min_clearance_t:.2f} s "
                  f"({len(poses)} placements)")
    elif rep.min_clearance > 0:
        detail = (f"clearance {rep.min_clearance:.4f} m at t = {rep.min_clearance_t:.2f} s is below the "
                  f"{STEP / 2:.4f} m needed to prove no contact between placements")
    else:
        first = int(np.argmax(clear <= 0))
        detail = (f"vehicle touches an obstacle or leaves the map at t = {float(times[first]):.2f} s "
                  f"(x = {poses[first, 0] + origin[0]:.3f}, y = {poses[first, 1] + origin[1]:.3f})")
    rep.checks.append(Check("collision", ok, detail))
    return rep

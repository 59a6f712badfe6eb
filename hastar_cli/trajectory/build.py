"""A drivable trajectory from a planned path: per gear segment smoothing, then the time-optimal speed profile.

For each gear segment of the path (:func:`~hastar_cli.trajectory.segments.split_segments`):

1. the exact clearance of the vehicle body at the coarse poses (:func:`hastar_cli.verify.path.body_clearance`)
   sets a corridor around them;
2. the steering is smoothed inside it (:func:`~hastar_cli.trajectory.smooth.smooth_segment`), start and end
   poses unchanged, and every smoothed piece must pass the exact check of its continuous motion
   (:func:`hastar_cli.verify.path.verify_path`); a piece that cannot be smoothed keeps its coarse shape
   and the speed profile alone makes it drivable: the car slows to a crawl at each steering jump while
   the wheels turn (``SegmentReport.smoothed`` False, with the reason);
3. the speed profile (:mod:`~hastar_cli.trajectory.profile`): time-optimal under the speed, acceleration
   and steering-rate limits, zero at both ends (with a jerk limit: the fastest profile of one LP whose
   jerk bound is conservative, :func:`~hastar_cli.trajectory.profile.jerk_limited`).

Segments meet at standstill; the wheels turn there, in place, at the rate limit (and the car stands for
at least :data:`GEAR_CHANGE_S` at every gear change).

Rows: ``t, x, y, psi, v, a, delta, delta_rate, gear`` (:data:`TRAJECTORY_HEADER`).  As in a path, row i's
delta (and a) hold over the step to row i + 1, along the exact arc of curvature tan(delta) / L;
delta_rate_i = (delta_{i+1} - delta_i) / (t_{i+1} - t_i).  Pure: no files.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from hastar_cli.geometry.vehicle import Vehicle
from hastar_cli.trajectory.profile import jerk_limited, speed_caps, time_optimal, timing
from hastar_cli.trajectory.segments import Segment, split_segments
from hastar_cli.trajectory.smooth import smooth_segment
from hastar_cli.verify.path import body_clearance, verify_path

TRAJECTORY_HEADER = ["t", "x", "y", "psi", "v", "a", "delta", "delta_rate", "gear"]
#: Longest step between two trajectory rows, metres.
STEP = 0.05
#: Shortest standstill at a gear change, seconds.
GEAR_CHANGE_S = 0.1
#: A smoothed piece keeps at least this share of its segment's least clearance on the path (at most
#: :data:`KEEP_CAP` m): smoothing may not trade the path's margin for comfort (it once took 26 mm down to 1 mm).
KEEP_SHARE = 0.5
KEEP_CAP = 0.05


@dataclass(frozen=True)
class Limits:
    """What the car can do (``trajectory:`` in a scenario): |v| <= max_speed (m/s), |a| <= max_acceleration
    (m/s^2), |d delta / dt| <= max_steering_rate (rad/s), optionally |da/dt| <= max_jerk (m/s^3).  The
    steering angle limit is the vehicle's."""

    max_speed: float
    max_acceleration: float
    max_steering_rate: float
    max_jerk: float | None = None


@dataclass(frozen=True)
class SegmentReport:
    """One gear segment of a trajectory."""

    gear: int  # +1 forward, -1 reverse
    length_m: float
    duration_s: float
    smoothed: bool  # False: (part of) the coarse shape kept, only slowed down
    note: str


@dataclass(frozen=True)
class Trajectory:
    rows: np.ndarray  # (n, 9) TRAJECTORY_HEADER, scenario frame
    segments: tuple[SegmentReport, ...] = field(default_factory=tuple)
    compute_time_s: float = 0.0  # smoothing + speed profile, without the exact checks inside smoothing
    check_time_s: float = 0.0  # the exact checks of the smoothed pieces

    @property
    def duration_s(self) -> float:
        return float(self.rows[-1, 0] - self.rows[0, 0])

    @property
    def smoothed(self) -> bool:
        return all(s.smoothed for s in self.segments)


def motion_clear(
    poses: np.ndarray,
    kappa: np.ndarray,
    gear: int,
    h: np.ndarray,
    vehicle: Vehicle,
    polygons: list[np.ndarray],
    bounds: tuple[float, float, float, float],
    keep: float = 0.0,
) -> tuple[bool, str]:
    """The exact check (``verify_path``'s bounds and collision checks) of a run of constant-curvature steps;
    with ``keep`` > 0 the body must also stay at least that far (m) from every obstacle and the map edge."""
    rows = np.empty((len(poses), 6))
    rows[:, 0] = np.concatenate([[0.0], np.cumsum(h)])  # unit speed: t = arc length
    rows[:, 1:4] = poses
    rows[:, 4] = gear
    rows[:, 5] = np.arctan(np.r_[kappa, kappa[-1]] * vehicle.wheelbase)
    rep = verify_path(rows, vehicle, polygons, bounds, poses[0], poses[-1], (1e-6, 1e-6), (gear,), exact_goal=True)
    bad = [c for c in rep.checks if not c.passed]
    if not bad and rep.min_clearance < keep:
        return False, f"clearance {rep.min_clearance:.4f} m, below the {keep:.4f} m kept (half the path's)"
    return not bad, "; ".join(f"{c.name}: {c.detail}" for c in bad)


def build_trajectory(
    path: np.ndarray,
    vehicle: Vehicle,
    polygons: list[np.ndarray],
    bounds: tuple[float, float, float, float],
    limits: Limits,
    smooth: bool = True,
    goal: np.ndarray | None = None,
    goal_tolerance: tuple[float, float] | None = None,
) -> Trajectory:
    """A trajectory along ``path`` (rows t, x, y, psi, v, delta) within ``limits``; see the module docstring.

    With ``goal`` and ``goal_tolerance`` (metres, radians) the last segment, if it cannot be smoothed with
    its end pose kept, may end anywhere the goal tolerance still allows.  Works in the local frame of the
    bounds' corner (maps far from the origin) and returns the scenario frame."""
    t_start = time.perf_counter()
    check_time = 0.0
    origin = np.array([bounds[0], bounds[1]], dtype=float)
    local = np.asarray(path, dtype=float).copy()
    local[:, 1:3] -= origin
    lbounds = (0.0, 0.0, bounds[2] - bounds[0], bounds[3] - bounds[1])
    lpolys = [np.asarray(p, dtype=float) - origin for p in polygons]
    corners = vehicle.corners()
    rmax = float(np.hypot(corners[:, 0], corners[:, 1]).max())

    keep = 0.0  # the segment being smoothed: the clearance its smoothed pieces must keep

    def check(poses, kap, gear, h):
        nonlocal check_time
        c0 = time.perf_counter()
        try:
            return motion_clear(poses, kap, gear, h, vehicle, lpolys, lbounds, keep)
        finally:
            check_time += time.perf_counter() - c0

    pieces, reports = [], []
    at = local[0, 1:4].copy()
    segments = split_segments(local, vehicle.wheelbase, STEP)
    for k, seg in enumerate(segments):
        seg = Segment(seg.gear, at, seg.h, seg.kappa)  # from where the previous segment really ended
        kappa, notes = seg.kappa, ["smoothing off"]
        if smooth:
            box = None
            if k == len(segments) - 1 and goal is not None and goal_tolerance is not None:
                box = _goal_box(
                    seg.poses()[-1], np.array([goal[0] - origin[0], goal[1] - origin[1], goal[2]]), goal_tolerance
                )
            coarse = body_clearance(seg.poses(), vehicle, lpolys, lbounds)
            keep = min(KEEP_SHARE * float(coarse.min()), KEEP_CAP) if len(coarse) else 0.0
            kappa, notes = smooth_segment(seg, coarse, vehicle.max_curvature, rmax, check, box)
        poses = seg.poses(kappa)
        delta = np.arctan(kappa * vehicle.wheelbase)
        cap = speed_caps(seg.h, delta, limits.max_speed, limits.max_steering_rate)
        if limits.max_jerk is None:
            v = time_optimal(seg.h, cap, limits.max_acceleration)
        else:
            v = jerk_limited(seg.h, cap, limits.max_acceleration, limits.max_jerk)
        dt, a = timing(seg.h, v)
        pieces.append((seg.gear, poses, v, dt, a, delta))
        reports.append(
            SegmentReport(
                seg.gear, seg.length, float(dt.sum()), not notes, "smoothed" if not notes else "; ".join(notes)
            )
        )
        at = poses[-1].copy()
    rows = _assemble(pieces, local[0], limits)
    rows[:, 1:3] += origin
    return Trajectory(rows, tuple(reports), time.perf_counter() - t_start - check_time, check_time)


def _goal_box(end: np.ndarray, goal: np.ndarray, tolerance: tuple[float, float]) -> np.ndarray | None:
    """Half-widths (x, y, psi) of a box around the path's end whose every pose is within the goal
    tolerance (90 % of the room the end leaves); None when it leaves none."""
    room_p = tolerance[0] - math.hypot(end[0] - goal[0], end[1] - goal[1])
    room_h = tolerance[1] - abs(math.remainder(end[2] - goal[2], 2 * math.pi))
    if room_p <= 0 or room_h <= 0:
        return None
    return 0.9 * np.array([room_p / math.sqrt(2.0), room_p / math.sqrt(2.0), room_h])


def _assemble(pieces, first_row: np.ndarray, limits: Limits) -> np.ndarray:
    """Rows of every segment, joined at standstill by an in-place steering step."""
    if not pieces:  # nothing moves: one row at rest
        return np.array([[0.0, first_row[1], first_row[2], first_row[3], 0.0, 0.0, first_row[5], 0.0, 1.0]])
    blocks = []
    t = 0.0
    for k, (gear, poses, v, dt, a, delta) in enumerate(pieces):
        b = np.empty((len(poses), 9))
        b[:, 0] = t + np.concatenate([[0.0], np.cumsum(dt)])
        b[:, 1:4] = poses
        b[:, 4] = gear * v
        b[:, 5] = np.r_[gear * a, 0.0]
        b[:, 6] = np.r_[delta, delta[-1]]
        b[:, 7] = np.r_[np.diff(delta) / dt[:-1], 0.0, 0.0]
        b[:, 8] = gear
        if k + 1 < len(pieces):
            nxt = pieces[k + 1][5][0]
            pause = max(abs(nxt - delta[-1]) / limits.max_steering_rate, GEAR_CHANGE_S)
            b[-1, 7] = (nxt - delta[-1]) / pause
            t = b[-1, 0] + pause
        blocks.append(b)
    return np.vstack(blocks)


def summary(traj: Trajectory, report) -> dict:
    """The ``trajectory`` entry of summary.json (``report``: the trajectory's VerificationReport)."""
    rows = traj.rows
    return {
        "duration_s": round(traj.duration_s, 6),
        "max_abs_acceleration": round(float(np.abs(np.diff(rows[:, 4]) / np.diff(rows[:, 0])).max()), 6)
        if len(rows) > 1
        else 0.0,
        "max_abs_steering_rate": round(float(np.abs(np.diff(rows[:, 6]) / np.diff(rows[:, 0])).max()), 6)
        if len(rows) > 1
        else 0.0,
        "max_abs_speed": round(float(np.abs(rows[:, 4]).max()), 6),
        "min_clearance_m": None if not math.isfinite(report.min_clearance) else round(report.min_clearance, 6),
        "verified": bool(report.passed),
        "rows": len(rows),
        "smoothing_and_profile_time_s": round(traj.compute_time_s, 6),
        "segments": [
            {
                "gear": s.gear,
                "length_m": round(s.length_m, 6),
                "duration_s": round(s.duration_s, 6),
                "smoothed": s.smoothed,
                "note": s.note,
            }
            for s in traj.segments
        ],
        "verification": {c.name: {"passed": c.passed, "detail": c.detail} for c in report.checks},
    }

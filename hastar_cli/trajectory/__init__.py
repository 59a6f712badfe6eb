"""Trajectories a car can drive: per gear segment smoothing, a time-optimal speed profile, and their check.

Pure core (numpy, scipy, clarabel; no files).  Build on a planned path's rows::

    traj = build_trajectory(result.path, vehicle, polygons, bounds, Limits(2.5, 1.0, 0.5))
    report = verify_trajectory(traj.rows, vehicle, polygons, bounds, start, goal, tolerance, directions, limits)
"""

from hastar_cli.trajectory.build import (
    GEAR_CHANGE_S,
    TRAJECTORY_HEADER,
    Limits,
    SegmentReport,
    Trajectory,
    build_trajectory,
    summary,
)
from hastar_cli.trajectory.check import verify_trajectory

__all__ = [
    "GEAR_CHANGE_S",
    "TRAJECTORY_HEADER",
    "Limits",
    "SegmentReport",
    "Trajectory",
    "build_trajectory",
    "summary",
    "verify_trajectory",
]

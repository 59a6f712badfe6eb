"""Analytic expansion: a Reeds-Shepp curve from an expanded node straight to the goal.

``planner.analytic_expansion: true``.  At every ``analytic_interval``-th
expansion the search asks :class:`AnalyticExpander` for the shortest curve
from the popped node to the goal at the minimum turning radius, in the
allowed directions (reverse-only / forward-only curves when ``directions`` is
reverse / forward, :mod:`hastar_cli.planning.reeds_shepp`).  The curve is accepted
when it passes the planner's own collision check with the same semantics as
the primitives: poses no more than the primitives' ``pose_step`` of arc apart
(every segment end, cusps included, is a pose), each checked like a primitive
pose, so the check's margins (:mod:`hastar_cli.planning.collision.footprint`, or the centerline
inflation of :mod:`hastar_cli.planning.occupancy`) hold along the curve -- its
curvature never exceeds the primitives' largest.  The path then ends exactly
at the goal.

Everything here is in the planner's local frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from hastar_cli.geometry.vehicle import Vehicle


@dataclass(frozen=True)
class Shot:
    """An accepted curve: constant-curvature pieces from the node's pose to the goal (local frame)."""

    start: np.ndarray  # (3,)
    goal: np.ndarray  # (3,)
    segments: tuple[tuple[float, float], ...]  # (curvature 1/m, signed arc length m), driving order
    deltas: tuple[float, ...]  # front-wheel angle of each piece, rad
    length: float  # m
    word: str

    @property
    def gear_changes(self) -> int:
        d = [1 if s >= 0 else -1 for _, s in self.segments]
        return sum(1 for a, b in zip(d, d[1:]) if a != b)


def rs_directions(spec) -> str:
    """The Reeds-Shepp restriction matching ``planner.directions`` (and, for reverse, the speed's sign)."""
    if spec.directions == "reverse":
        return "reverse" if spec.speed < 0 else "forward"
    return spec.directions


#: Most expansions between two analytic attempts under the distance schedule.
MAX_WAIT = 25


class CurveChecker(Protocol):
    """What the analytic expansion checks a curve with (the planner's own collision check, for any poses)."""

    def first_collision(self, poses: np.ndarray) -> int:
        """Index of the first pose (local frame, (n, 3)) that fails, or n when all pass."""
        ...

    def curve_free(self, start: np.ndarray, pieces: list[tuple[float, float]], step: float) -> bool:
        """Every pose along the constant-curvature pieces (curvature 1/m, signed length m) driven from
        ``start``, at most ``step`` m of arc apart with every piece's end a pose, passes."""
        ...


def sampled_curve_free(checker: CurveChecker, start: np.ndarray, pieces, step: float) -> bool:
    """:meth:`CurveChecker.curve_free` by sampling the poses and checking them piece by piece (the first failing
    piece stops it)."""
    from hastar_cli.geometry.vehicle import arc_poses

    pose = np.array(start, dtype=float)
    for kappa, length in pieces:
        n = max(1, int(math.ceil(abs(length) / step - 1e-9)))
        poses = arc_poses(pose, np.linspace(0.0, length, n + 1), kappa)
        poses[0] = pose
        if checker.first_collision(poses[1:]) < len(poses) - 1:
            return False
        pose = poses[-1]
    return True


class CenterlinePoses:
    """The paper's centerline check for arbitrary poses (same samples and inflated map as the primitives)."""

    def __init__(self, occ, vehicle: Vehicle, spacing: float):
        self.occ = occ
        self.offsets = vehicle.centerline_offsets(spacing)

    def curve_free(self, start: np.ndarray, pieces: list[tuple[float, float]], step: float) -> bool:
        return sampled_curve_free(self, start, pieces, step)

    def first_collision(self, poses: np.ndarray) -> int:
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        c, s = np.cos(poses[:, 2:3]), np.sin(poses[:, 2:3])
        pts = np.column_stack([(poses[:, 0:1] + c * self.offsets).ravel(), (poses[:, 1:2] + s * self.offsets).ravel()])
        hit = self.occ.occupied_at(pts).reshape(len(poses), -1).any(axis=1)
        return int(hit.argmax()) if hit.any() else len(poses)


class AnalyticExpander:
    """The search's :class:`~hastar_cli.planning.search.AnalyticExpansion`: ``expander(pose)`` -> :class:`Shot`
    or None, tried at every ``interval``-th expansion (:meth:`attempt`).  Counts its attempts."""

    def __init__(
        self,
        goal: np.ndarray,
        vehicle: Vehicle,
        directions: str,
        checker: CurveChecker,
        pose_step: float,
        interval: int = 1,
        spacing: float | None = None,
    ):
        from hastar_cli.planning import reeds_shepp

        self._rs = reeds_shepp
        self.goal = np.asarray(goal, dtype=float)
        self.vehicle = vehicle
        self.radius = vehicle.min_turning_radius
        self.directions = directions
        self.checker = checker
        self.pose_step = float(pose_step)
        self.interval = max(1, int(interval))
        self.spacing = spacing
        self._wait = 0
        self.attempts = 0
        self.collided = 0

    def attempt(self, pose: np.ndarray, expansion: int) -> Shot | None:
        """The curve from ``pose``, popped at the ``expansion``-th expansion (from 1), when an attempt is due.

        Fixed schedule (``spacing`` None): every ``interval``-th expansion.  Scheduled by distance: after an
        attempt from d metres away the next one waits ceil(d / spacing) expansions (at most ``MAX_WAIT``), so
        curves are tried often near the goal, where they succeed, and rarely far from it.
        """
        if self.spacing is None:
            if (expansion - 1) % self.interval:
                return None
            return self(pose)
        self._wait -= 1
        if self._wait > 0:
            return None
        d = math.hypot(float(pose[0]) - self.goal[0], float(pose[1]) - self.goal[1])
        self._wait = min(MAX_WAIT, max(1, math.ceil(d / self.spacing)))
        return self(pose)

    def __call__(self, pose: np.ndarray) -> Shot | None:
        self.attempts += 1
        path = self._rs.shortest_path(pose, self.goal, self.radius, self.directions)  # type: ignore[arg-type]
        segs = [s for s in path.segments if abs(s.length) > 0.0]
        if not segs:
            return Shot(np.array(pose, dtype=float), self.goal.copy(), (), (), 0.0, "")
        pieces = [(s.curvature(self.radius), float(s.length)) for s in segs]
        if not self.checker.curve_free(np.asarray(pose, dtype=float), pieces, self.pose_step):
            self.collided += 1
            return None
        steer = self.vehicle.max_steer
        return Shot(
            start=np.array(pose, dtype=float),
            goal=self.goal.copy(),
            segments=tuple((s.curvature(self.radius), float(s.length)) for s in segs),
            deltas=tuple(float(s.steer) * steer for s in segs),
            length=float(sum(abs(s.length) for s in segs)),
            word=path.word,
        )


def shot_rows(shot: Shot, t0: float, speed: float, time_step: float):
    """Rows along the curve after its start: times (n,), poses (n, 3), and the inputs arriving at each.

    A row every ``time_step`` from ``t0`` (on the same clock as the
    primitives' rows) plus one at every piece's end, so each row-to-row step
    is a single arc driven in one direction.  ``v[i]``, ``delta[i]`` are the
    inputs of the motion from the previous row to row i.  The last pose is the
    goal up to rounding (the caller writes the exact goal there).  Also returns
    the steering rows [t_start, t_end, delta, v], one per piece.
    """
    from hastar_cli.geometry.vehicle import arc_poses

    v_abs = abs(speed)
    times, poses, vs, ds, steer_rows = [], [], [], [], []
    pose = shot.start.astype(float)
    t = t0
    for (kappa, s_len), delta in zip(shot.segments, shot.deltas):
        v = v_abs if s_len >= 0 else -v_abs
        dur = abs(s_len) / v_abs
        k0 = math.floor(t / time_step + 1e-9) + 1
        steps = [
            k * time_step
            for k in range(k0, int(math.ceil((t + dur) / time_step)) + 1)
            if t + 1e-9 < k * time_step < t + dur - 1e-9
        ]
        steps.append(t + dur)
        ts = np.array(steps)
        piece = arc_poses(pose, (ts - t) * v, kappa)
        times.append(ts)
        poses.append(piece)
        vs.append(np.full(len(ts), v))
        ds.append(np.full(len(ts), delta))
        steer_rows.append([t, t + dur, delta, v])
        pose = piece[-1]
        t = t + dur
    if not times:
        return np.zeros(0), np.zeros((0, 3)), np.zeros(0), np.zeros(0), []
    return np.concatenate(times), np.concatenate(poses), np.concatenate(vs), np.concatenate(ds), steer_rows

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

Cost.  The search asks at every expansion, so the "not due" answer is one
integer comparison (:attr:`AnalyticExpander.due`).  A real attempt is one
compiled call when the kernels are built (``ShotKernel`` in
hastar_cli/native/_kernels.c): the shortest word is picked among the compiled
solver's candidates exactly as :func:`~hastar_cli.planning.reeds_shepp.shortest_path`
picks it (the same numbers; candidates that provably cannot be within 1e-9 of
the shortest are not finished), and its poses -- the ones
:func:`sampled_curve_free` checks -- are tested coarse first (every 8th pose,
then the rest), each pose the planner's own test (the footprint kernel's
exact test, or the centerline samples on the inflated map's Chebyshev
distance field), skipping poses that a tested neighbour's clearance proves
free.  The order cannot change the answer: the curve is accepted when every
pose passes.  Without the kernels (``HASTAR_PURE_NUMPY=1``) the same curve and
poses are computed by :mod:`hastar_cli.planning.reeds_shepp` and numpy.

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


#: Most expansions between two analytic attempts under the distance schedule.  (Measured on TPCAP 1-20 and
#: scenarios/stress: waits of at most 5 or 10, half or double the distance-based waits, attempts at every
#: expansion or at each new closest approach all changed the total expansions by under 5 % -- attempting at
#: every expansion saved 4.5 % for 8x the attempts -- so the schedule stays.)
MAX_WAIT = 25


class CurveChecker(Protocol):
    """What the analytic expansion checks a curve with (the planner's own collision check, for any poses)."""

    def first_collision(self, poses: np.ndarray) -> int:
        """Index of the first pose (local frame, (n, 3)) that fails, or n when all pass."""
        ...

    def kernel_args(self, curvature: float) -> tuple | None:
        """The check's part of the compiled :class:`ShotKernel`'s arguments for curves of |curvature| at most
        ``curvature`` (1/m): (speed factor, footprint kernel or None, field, nx, ny, res, inv_res, offsets),
        see hastar_cli/native/_kernels.c; None when the check is not compiled."""
        ...


def sampled_curve_free(checker: CurveChecker, start: np.ndarray, pieces, step: float) -> bool:
    """Every pose along the constant-curvature pieces (curvature 1/m, signed length m) driven from ``start``,
    at most ``step`` m of arc apart with every piece's end a pose, passes ``checker`` (the start pose itself is
    not checked; the first failing piece stops it).  The compiled kernel's ``check`` tests the same poses."""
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
    """The paper's centerline check for arbitrary poses: the primitives' samples along the heading, each in
    the cell floor(coordinate / resolution) of the inflated map (off the grid = occupied), the arithmetic of
    :class:`~hastar_cli.planning.primitives.DenseCenterlineChecker`.  ``field``: the inflated map's Chebyshev
    distance field (``CenterlineChecker.distance_field``) for the compiled check; made when needed if None."""

    def __init__(self, occ, vehicle: Vehicle, spacing: float, field: np.ndarray | None = None):
        self.occ = occ
        self.offsets = vehicle.centerline_offsets(spacing)
        self._flat = occ.inflated.ravel()
        self._ny, self._nx = occ.inflated.shape
        self._inv_res = 1.0 / occ.grid.resolution
        self._field = field

    def first_collision(self, poses: np.ndarray) -> int:
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        c, s = np.cos(poses[:, 2:3]), np.sin(poses[:, 2:3])
        ix = np.floor((poses[:, 0:1] + c * self.offsets) * self._inv_res)
        iy = np.floor((poses[:, 1:2] + s * self.offsets) * self._inv_res)
        off = (ix < 0) | (ix >= self._nx) | (iy < 0) | (iy >= self._ny)
        idx = np.where(off, 0, iy * self._nx + ix).astype(np.int64)
        hit = (self._flat[idx] | off).any(axis=1)
        return int(hit.argmax()) if hit.any() else len(poses)

    def kernel_args(self, curvature: float) -> tuple | None:
        from hastar_cli.native.kernels import KERNELS

        if KERNELS is None:
            return None
        if self._field is None:
            field = np.empty((self._ny, self._nx), dtype=np.uint8)
            KERNELS.chebyshev_field(np.ascontiguousarray(self.occ.inflated, dtype=np.uint8), self._ny, self._nx, field)
            self._field = field
        # a sample at offset a along the heading moves at sqrt(1 + (a kappa)^2) per unit of rear-axle arc
        a = float(np.abs(self.offsets).max())
        speed = math.hypot(1.0, a * curvature) * (1.0 + 1e-9)
        offsets = np.ascontiguousarray(self.offsets, dtype=np.float64)
        field = np.ascontiguousarray(self._field, dtype=np.uint8).ravel()
        return (speed, None, field, self._nx, self._ny, float(self.occ.grid.resolution), self._inv_res, offsets)


def _shot_kernel(goal: np.ndarray, radius: float, directions: str, checker, step: float, lib):
    """The compiled shortest curve + check (ShotKernel in hastar_cli/native/_kernels.c), or None (not built,
    HASTAR_PURE_NUMPY=1, the Reeds-Shepp solver not in use, or a checker without a compiled test)."""
    from hastar_cli.planning import reeds_shepp

    if lib is None or not hasattr(lib, "ShotKernel") or not hasattr(checker, "kernel_args"):
        return None
    tables = reeds_shepp.kernel_tables(directions)  # type: ignore[arg-type]
    args = checker.kernel_args(1.0 / radius)
    if tables is None or args is None:
        return None
    prog, words, flip, rep, sign = tables
    g = [float(v) for v in goal]
    return lib.ShotKernel(*g, float(radius), prog, len(prog), words, flip, rep, sign, float(step), *args)


class AnalyticExpander:
    """The search's :class:`~hastar_cli.planning.search.AnalyticExpansion`: ``expander(x, y, psi)`` ->
    :class:`Shot` or None, tried when due (:meth:`attempt`).  Counts its attempts.

    With the kernels built, the shortest curve is found and checked in one compiled call
    (:func:`_shot_kernel`); otherwise (or ``kernels=None``) by
    :func:`hastar_cli.planning.reeds_shepp.shortest_path` and :func:`sampled_curve_free` (the same curves and
    poses).
    """

    def __init__(
        self,
        goal: np.ndarray,
        vehicle: Vehicle,
        directions: str,
        checker: CurveChecker,
        pose_step: float,
        interval: int = 1,
        spacing: float | None = None,
        kernels="auto",
    ):
        self.goal = np.asarray(goal, dtype=float)
        self._gx, self._gy = float(self.goal[0]), float(self.goal[1])
        self.vehicle = vehicle
        self.radius = vehicle.min_turning_radius
        self.directions = directions
        self.checker = checker
        self.pose_step = float(pose_step)
        self.interval = max(1, int(interval))
        self.spacing = spacing
        #: The next expansion at which an attempt is due (:meth:`attempt` returns None before it).
        self.due = 1
        self.attempts = 0
        self.collided = 0
        from hastar_cli.planning import reeds_shepp

        self._rs = reeds_shepp
        if isinstance(kernels, str) and kernels == "auto":  # None: the interpreted path (the tests compare them)
            from hastar_cli.native.kernels import KERNELS as kernels
        self._kernel = _shot_kernel(self.goal, self.radius, directions, checker, self.pose_step, kernels)

    def attempt(self, x: float, y: float, psi: float, expansion: int) -> Shot | None:
        """The curve from the pose (x, y, psi) popped at the ``expansion``-th expansion (from 1), when due.

        Fixed schedule (``spacing`` None): every ``interval``-th expansion.  Scheduled by distance: after an
        attempt from d metres away the next one waits ceil(d / spacing) expansions (at most ``MAX_WAIT``), so
        curves are tried often near the goal, where they succeed, and rarely far from it.
        """
        if expansion < self.due:
            return None
        if self.spacing is None:
            self.due = expansion + self.interval
        else:
            d = math.hypot(x - self._gx, y - self._gy)
            self.due = expansion + min(MAX_WAIT, max(1, math.ceil(d / self.spacing)))
        return self(x, y, psi)

    def __call__(self, x: float, y: float, psi: float) -> Shot | None:
        self.attempts += 1
        if self._kernel is not None:
            segs = self._kernel.shot(x, y, psi)
            if segs is None:
                self.collided += 1
                return None
            return self._shot(x, y, psi, [(k, s) for k, s, _ in segs], [steer for _, _, steer in segs])
        path = self._rs.shortest_path((x, y, psi), self.goal, self.radius, self.directions)  # type: ignore[arg-type]
        segs = [s for s in path.segments if abs(s.length) > 0.0]
        pieces = [(s.curvature(self.radius), float(s.length)) for s in segs]
        if pieces and not sampled_curve_free(self.checker, np.array([x, y, psi]), pieces, self.pose_step):
            self.collided += 1
            return None
        return self._shot(x, y, psi, pieces, [s.steer for s in segs])

    def _shot(self, x: float, y: float, psi: float, pieces, steers) -> Shot:
        max_steer = self.vehicle.max_steer
        return Shot(
            start=np.array([x, y, psi], dtype=float),
            goal=self.goal.copy(),
            segments=tuple((float(k), float(s)) for k, s in pieces),
            deltas=tuple(float(st) * max_steer for st in steers),
            length=float(sum(abs(s) for _, s in pieces)),
            word="".join("LSR"[1 - int(st)] + ("+" if s >= 0 else "-") for st, (_, s) in zip(steers, pieces)),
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

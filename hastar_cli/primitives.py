"""Motion primitives (paper, Fig. 5) and the centerline collision check (Fig. 6-7).

A primitive is one constant-steer branch of ``duration`` seconds at speed V_R,
integrated exactly (:func:`hastar_cli.model.arc_poses`).  Everything a node
expansion needs is precomputed here in the vehicle frame (start pose at the
origin, heading 0): the path samples every ``time_step`` and the dense
collision samples -- centerline points (Eq. 1-2) at poses no more than
``pose_step`` of arc length apart.  Expanding a node is then one rigid
transform of that table and one lookup in the inflated grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .model import Vehicle, arc_poses, body_point_speed_factor, curvature


@dataclass(frozen=True)
class SamplingPlan:
    """How densely the centerline is checked, and the margin that density costs.

    ``centerline_spacing``: distance between centerline points (<= res/2, as the
    brief asks).  ``pose_step``: arc length of the rear axle between checked poses.
    ``margin``: every point of the continuously swept centerline is within
    ``margin`` metres of some checked point.
    """

    centerline_spacing: float
    pose_step: float
    margin: float


def sampling_plan(vehicle: Vehicle, resolution: float, kappa_max: float) -> SamplingPlan:
    """Centerline samples every res/2, poses every res of arc; margin d = s/2 + ds/2 * F.

    Along the centerline at one pose, a point is within s/2 of a sample.  Between
    two checked poses a body point at offset a travels at most ds * F, with
    F = sqrt(1 + (a kappa)^2) (:func:`body_point_speed_factor`), so it stays within
    ds * F / 2 of its position at one of the two poses.
    """
    s = resolution / 2.0
    n = max(2, int(math.ceil(vehicle.length / s)) + 1)
    s = vehicle.length / (n - 1)
    ds = resolution
    f = body_point_speed_factor(vehicle, kappa_max)
    return SamplingPlan(centerline_spacing=s, pose_step=ds, margin=s / 2.0 + ds * f / 2.0)


@dataclass(frozen=True)
class Primitive:
    """One constant-input branch in the vehicle frame."""

    delta: float  # rad, front-wheel steering
    speed: float  # m/s, signed (negative = reverse)
    kappa: float  # 1/m
    samples: np.ndarray  # (S+1, 3) path samples every time_step, samples[0] = origin
    fine: np.ndarray  # (K, 3) checked poses, fine[k] at arc (k+1)*ds; fine[n_sub*j - 1] == samples[j]
    points: np.ndarray  # (K * C, 2) centerline points of the checked poses, pose-major


@dataclass(frozen=True)
class PrimitiveSet:
    primitives: tuple[Primitive, ...]
    n_samples: int  # S: path samples per primitive after the start
    n_sub: int  # checked poses per time_step
    n_points: int  # C: centerline points per pose
    all_points: np.ndarray  # (P * K * C, 2) every primitive's points, stacked
    sampling: SamplingPlan

    @property
    def n_fine(self) -> int:
        return self.n_samples * self.n_sub


def build_primitives(
    vehicle: Vehicle,
    steering: list[float],
    speeds: list[float],
    duration: float,
    time_step: float,
    sampling: SamplingPlan,
) -> PrimitiveSet:
    """One primitive per (speed, steering angle), in that nested order."""
    n_samples = int(round(duration / time_step))
    offsets = vehicle.centerline_offsets(sampling.centerline_spacing)
    prims = []
    n_sub = max(1, max(int(math.ceil(abs(v) * time_step / sampling.pose_step - 1e-9)) for v in speeds))
    for v in speeds:
        for d in steering:
            k = float(curvature(d, vehicle.wheelbase))
            t = np.arange(n_samples + 1) * time_step
            samples = arc_poses(np.zeros(3), v * t, k)
            tf = np.arange(1, n_samples * n_sub + 1) * (time_step / n_sub)
            fine = arc_poses(np.zeros(3), v * tf, k)
            c, s = np.cos(fine[:, 2]), np.sin(fine[:, 2])
            px = fine[:, 0:1] + c[:, None] * offsets[None, :]
            py = fine[:, 1:2] + s[:, None] * offsets[None, :]
            pts = np.column_stack([px.ravel(), py.ravel()])
            prims.append(Primitive(float(d), float(v), k, samples, fine, pts))
    all_points = np.concatenate([p.points for p in prims])
    return PrimitiveSet(tuple(prims), n_samples, n_sub, len(offsets), all_points, sampling)


class CenterlineChecker:
    """The paper's collision check: centerline samples against the inflated binary map.

    :meth:`free_prefix` returns, for every primitive started at ``pose``, how
    many of its checked poses are collision-free before the first collision
    (``n_fine`` when the whole branch is free).  Points off the grid count as
    occupied.
    """

    def __init__(self, occ, prims: PrimitiveSet):
        self.prims = prims
        self._flat = occ.inflated.ravel()
        self._ny, self._nx = occ.inflated.shape
        self._inv_res = 1.0 / occ.grid.resolution
        self._lx = prims.all_points[:, 0].copy()
        self._ly = prims.all_points[:, 1].copy()
        self._shape = (len(prims.primitives), prims.n_fine, prims.n_points)

    def free_prefix(self, pose: np.ndarray) -> np.ndarray:
        x0, y0, p0 = float(pose[0]), float(pose[1]), float(pose[2])
        c, s = math.cos(p0), math.sin(p0)
        wx = x0 + c * self._lx - s * self._ly
        wy = y0 + s * self._lx + c * self._ly
        ix = np.floor(wx * self._inv_res).astype(np.int64)
        iy = np.floor(wy * self._inv_res).astype(np.int64)
        off = (ix < 0) | (ix >= self._nx) | (iy < 0) | (iy >= self._ny)
        idx = np.where(off, 0, iy * self._nx + ix)
        hit = (self._flat[idx] | off).reshape(self._shape).any(axis=2)  # (P, K)
        return np.where(hit.any(axis=1), hit.argmax(axis=1), self._shape[1])

"""Kinematic single-track model (Eq. 7-9) and the vehicle's geometry.

Reference point: the rear-axle centre (X_R, Y_R); heading psi in radians CCW
from +x; front-wheel steering angle delta; V_R the signed rear-axle speed
(negative = reverse).  Units: metres, seconds, radians.

    dX_R/dt = V_R cos(psi)             (7)
    dY_R/dt = V_R sin(psi)             (8)
    dpsi/dt = V_R / L * tan(delta)     (9)

With constant delta and V_R the solution is a circular arc of curvature
kappa = tan(delta) / L, integrated here in closed form (not by Euler steps).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Vehicle:
    """Rectangular vehicle with front steering; all lengths in metres.

    ``rear_overhang`` is the distance from the rear axle to the rear bumper,
    ``front_overhang`` (derived) from the front axle to the front bumper.
    """

    wheelbase: float
    length: float
    width: float
    rear_overhang: float
    max_steer: float  # rad, largest |delta| the planner may command

    @classmethod
    def from_spec(cls, spec, max_steer: float, padded: bool = True) -> Vehicle:  # spec: scenario.VehicleSpec
        """The body the planner checks and verification proves clear: the rectangle grown by ``spec.padding``
        on every side (``padded=False``: the car itself)."""
        rear = (spec.length - spec.wheelbase) / 2.0 if spec.rear_overhang is None else spec.rear_overhang
        p = float(getattr(spec, "padding", 0.0)) if padded else 0.0
        if p == 0.0:
            return cls(spec.wheelbase, spec.length, spec.width, float(rear), float(max_steer))
        return cls(spec.wheelbase, spec.length + 2.0 * p, spec.width + 2.0 * p, float(rear) + p, float(max_steer))

    @property
    def front_overhang(self) -> float:
        return self.length - self.wheelbase - self.rear_overhang

    @property
    def half_width(self) -> float:
        return self.width / 2.0

    @property
    def max_curvature(self) -> float:
        """1/m: curvature of the rear-axle path at full lock, tan(delta_max) / L."""
        return math.tan(self.max_steer) / self.wheelbase

    @property
    def min_turning_radius(self) -> float:
        """m: rear-axle turning radius at full lock, L / tan(delta_max)."""
        k = self.max_curvature
        return math.inf if k == 0 else 1.0 / k

    @property
    def rear_extent(self) -> float:
        """Longitudinal offset of the rear bumper from the rear axle (negative)."""
        return -self.rear_overhang

    @property
    def front_extent(self) -> float:
        """Longitudinal offset of the front bumper from the rear axle."""
        return self.wheelbase + self.front_overhang

    def centerline_offsets(self, spacing: float) -> np.ndarray:
        """Offsets along the heading, rear bumper to front bumper, at most ``spacing`` apart (Eq. 1-2)."""
        n = max(2, int(math.ceil(self.length / spacing)) + 1)
        return np.linspace(self.rear_extent, self.front_extent, n)

    def corners(self) -> np.ndarray:
        """Body rectangle corners (4, 2) in the vehicle frame (rear axle at origin, +x forward)."""
        r, f, h = self.rear_extent, self.front_extent, self.half_width
        return np.array([[r, -h], [f, -h], [f, h], [r, h]])


def curvature(delta: float | np.ndarray, wheelbase: float) -> float | np.ndarray:
    """Rear-axle path curvature (1/m) for front steering ``delta`` (Eq. 9 divided by V_R)."""
    return np.tan(delta) / wheelbase


def arc_poses(pose: np.ndarray, s: np.ndarray, kappa: float | np.ndarray) -> np.ndarray:
    """Exact poses after signed arc lengths ``s`` (m) from ``pose`` at constant curvature.

    ``pose`` is (x, y, psi); returns (len(s), 3).  s = V_R * t, so a reverse
    motion has s < 0.  Straight line when kappa == 0.  ``kappa`` may also be an
    array as long as ``s`` (one curvature per arc length: every operation is
    elementwise, so each pose gets the numbers of a call with its own kappa).
    """
    x0, y0, p0 = float(pose[0]), float(pose[1]), float(pose[2])
    s = np.asarray(s, dtype=float).reshape(-1)
    half = 0.5 * kappa * s
    # chord = s * sin(half) / half, along the mean heading p0 + half: exact for
    # every kappa and free of the cancellation (sin(p) - sin(p0)) / kappa has
    # when kappa is tiny.  np.sinc(u / pi) = sin(u) / u.
    chord = s * np.sinc(half / math.pi)
    mid = p0 + half
    out = np.empty((s.size, 3))
    out[:, 0] = x0 + chord * np.cos(mid)
    out[:, 1] = y0 + chord * np.sin(mid)
    out[:, 2] = p0 + kappa * s
    return out


def transform(local: np.ndarray, pose: np.ndarray) -> np.ndarray:
    """Rigid transform of vehicle-frame poses (n, 3) to the frame where the vehicle sits at ``pose``."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    out = np.empty_like(local)
    out[:, 0] = pose[0] + c * local[:, 0] - s * local[:, 1]
    out[:, 1] = pose[1] + s * local[:, 0] + c * local[:, 1]
    out[:, 2] = pose[2] + local[:, 2]
    return out


def body_point_speed_factor(vehicle: Vehicle, kappa_max: float) -> float:
    """Largest ratio (body-point displacement) / (rear-axle arc length) over the body.

    A point at longitudinal offset a and lateral offset b of the rigid body
    moves at |V_R| * sqrt((1 - b k)^2 + (a k)^2); on the centreline b = 0.
    """
    a = max(abs(vehicle.rear_extent), abs(vehicle.front_extent))
    return math.sqrt(1.0 + (a * kappa_max) ** 2)


def wrap_angle(a: float | np.ndarray) -> float | np.ndarray:
    """Wrap to (-pi, pi]."""
    w = np.mod(np.asarray(a, dtype=float) + math.pi, 2.0 * math.pi) - math.pi
    w = np.where(w == -math.pi, math.pi, w)
    return float(w) if np.ndim(w) == 0 else w

"""Footprint collision check: the true vehicle rectangle against the uninflated map.

The paper's check (centerline samples on a map inflated by half the vehicle
width, Fig. 6-7) treats the car as a stadium that reaches w/2 beyond both
bumpers.  This check tests the rectangle itself, so a car can stop a
rasterization step or so from a curb.  ``planner.collision: footprint``.

Grid field.  ``lb[iy, ix]`` is a lower bound on the distance (m) from the
centre c of cell (iy, ix) to the nearest obstacle point or point outside the
bounds:

    lb(c) = max(clearance(c), res * edt(c) - h)

``clearance`` is :attr:`OccupancyMap.clearance` (the exact distance, capped,
so never above the true one).  ``edt(c)`` is the Euclidean distance, in cells,
from c to the nearest cell centre of the *original* map (occupied when its
centre is within h = res/sqrt(2) of an obstacle, or outside the bounds); every
obstacle point o lies in a cell whose centre c_o is within h of it, and that
cell is occupied, so |c - o| >= |c - c_o| - h >= res * edt(c) - h.

Slack of a point.  For a point p in the cell with centre c,
``slack(p) = lb(c) - |p - c|`` <= dist(p, obstacles) (triangle inequality).
Points off the grid have slack -inf.

The test of one checked pose.  The rectangle's boundary is sampled with
corners included, neighbours at most ``sigma`` apart along each edge, so every
boundary point is within rho = sigma/2 of a sample.  The pose passes when
every sample has slack > rho + d + EPS, where d is the motion margin below.
Poses far from everything pass sooner: ``n_discs`` discs centred on the
centerline, of radius r, cover the rectangle; when every disc centre has
slack > r + d + EPS no obstacle point is within d of the rectangle at all.

Why the motion between checked poses is safe (the proof).  Consecutive
checked poses are at most ``ds`` of rear-axle arc apart, on arcs of curvature
at most kappa_max.  A body point at (a, b) in the vehicle frame moves at
|V_R| sqrt((1 - b kappa)^2 + (a kappa)^2) <= |V_R| F with
F = sqrt((1 + w/2 kappa_max)^2 + (a_max kappa_max)^2)
(:func:`body_speed_factor`), so at any moment between two checked poses each
body point is within d = ds F / 2 of where it is at one of them.  Take a
boundary point q of the rectangle at such a moment: it is within d of a
boundary point at a checked pose, which is within rho of a sample p, so
dist(q, obstacles) >= slack(p) - rho - d > 0.  So the rectangle's boundary
never touches an obstacle during the whole motion.  The interior cannot meet
one either: for a fixed obstacle point o, the signed distance from o to the
moving rectangle is continuous in time; it is positive at the start (the start
pose is checked completely, interior included, by
:meth:`FootprintChecker.pose_free` in the planner's ``check_endpoints``), so reaching the inside would need a moment with o on the
boundary, which we just excluded.  Every node of the search is reached from
the start by such checked motion, so the argument covers every branch and
every analytic curve (:mod:`hastar_cli.analytic`) checked with the same poses.
How conservative it is.  clearance(c) >= dist(p) - |p - c|, so a sample's
slack is at least dist(p) - 2|p - c| >= dist(p) - 2h: a pose whose rectangle
is farther than rho + d + 2h (+ EPS) from every obstacle always passes
(:attr:`FootprintChecker.margin`; about 0.1 m at resolution 0.05 m with a
0.05 m pose step, typically half that).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.ndimage import distance_transform_edt

from .model import Vehicle, transform
from .occupancy import OccupancyMap

#: Absolute slack (m) against floating-point rounding in the distance field.
EPS = 1e-9


def body_speed_factor(vehicle: Vehicle, kappa_max: float) -> float:
    """Largest (speed of a point of the rectangle) / |V_R| at curvatures up to ``kappa_max``."""
    a = max(abs(vehicle.rear_extent), abs(vehicle.front_extent))
    return math.hypot(1.0 + vehicle.half_width * kappa_max, a * kappa_max)


def motion_margin(vehicle: Vehicle, pose_step: float, kappa_max: float) -> float:
    """d: every body point stays within d of itself at the nearer of two checked poses ``pose_step`` apart."""
    return pose_step * body_speed_factor(vehicle, kappa_max) / 2.0


def boundary_offsets(vehicle: Vehicle, spacing: float) -> tuple[np.ndarray, float]:
    """Samples (n, 2) on the rectangle's boundary, vehicle frame, and rho (max distance to a sample)."""
    corners = vehicle.corners()
    pts = []
    rho = 0.0
    for i in range(4):
        a, b = corners[i], corners[(i + 1) % 4]
        length = float(np.hypot(*(b - a)))
        n = max(1, int(math.ceil(length / spacing - 1e-9)))
        rho = max(rho, length / n / 2.0)
        t = np.arange(n) / n  # the next edge adds this edge's end corner
        pts.append(a[None, :] + t[:, None] * (b - a)[None, :])
    return np.concatenate(pts), rho


def disc_cover(vehicle: Vehicle, n: int) -> tuple[np.ndarray, float]:
    """``n`` disc centres (n, 2) on the centerline and the radius r with which they cover the rectangle."""
    seg = vehicle.length / n
    x = vehicle.rear_extent + seg * (np.arange(n) + 0.5)
    return np.column_stack([x, np.zeros(n)]), math.hypot(seg / 2.0, vehicle.half_width)


def lower_bound_field(occ: OccupancyMap) -> np.ndarray:
    """lb (m) per cell: a lower bound on the distance from its centre to obstacles or the bounds' outside."""
    res = occ.grid.resolution
    h = occ.grid.half_diagonal
    if occ.original.all():
        return np.zeros(occ.original.shape)
    edt = distance_transform_edt(~occ.original) * res - h
    return np.maximum(occ.clearance, edt)


class FootprintChecker:
    """The vehicle rectangle against the original map; same interface as the centerline checker.

    :meth:`free_prefix` (per primitive, the number of checked poses free
    before the first collision) drives the search; :meth:`first_collision`
    checks any sequence of poses no more than ``pose_step`` of arc apart (an
    analytic curve) that starts from a free pose; :meth:`pose_free` checks one
    pose completely (interior included); :meth:`pose_slack` explains a pose.
    """

    def __init__(self, occ: OccupancyMap, prims, vehicle: Vehicle, pose_step: float, kappa_max: float,
                 spacing: float | None = None, n_discs: int = 6):
        res = occ.grid.resolution
        self.prims = prims
        self.vehicle = vehicle
        self.occupancy = occ
        self._lb = lower_bound_field(occ).ravel()
        self._ny, self._nx = occ.original.shape
        self._res = res
        self._inv_res = 1.0 / res
        self.boundary, self.rho = boundary_offsets(vehicle, res / 2.0 if spacing is None else spacing)
        self.discs, self.disc_radius = disc_cover(vehicle, n_discs)
        self.motion_margin = motion_margin(vehicle, pose_step, kappa_max)
        #: A boundary sample passes when its slack exceeds this (m).
        self.threshold = self.rho + self.motion_margin + EPS
        self._disc_threshold = self.disc_radius + self.motion_margin + EPS
        if prims is not None:
            self._fine = np.concatenate([p.fine for p in prims.primitives])  # (P*K, 3) vehicle frame
            self._shape = (len(prims.primitives), prims.n_fine)

    @property
    def margin(self) -> float:
        """Worst-case conservatism (m): a pose may be refused when the rectangle is this close to an obstacle."""
        return self.threshold + 2.0 * self.occupancy.grid.half_diagonal

    def slack(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Lower bound on the distance (m) from each point (local frame) to obstacles; -inf off the grid."""
        fx = x * self._inv_res
        fy = y * self._inv_res
        ix = np.floor(fx)
        iy = np.floor(fy)
        off = (ix < 0) | (ix >= self._nx) | (iy < 0) | (iy >= self._ny)
        idx = np.where(off, 0, iy * self._nx + ix).astype(np.int64)
        v = self._lb[idx] - np.hypot(fx - ix - 0.5, fy - iy - 0.5) * self._res
        v[off] = -np.inf
        return v

    def _hits(self, poses: np.ndarray) -> np.ndarray:
        """True where a pose (local frame) fails the check."""
        c = np.cos(poses[:, 2])[:, None]
        s = np.sin(poses[:, 2])[:, None]
        px, py = poses[:, 0:1], poses[:, 1:2]
        dx, dy = self.discs[:, 0], self.discs[:, 1]
        fast = (self.slack(px + c * dx - s * dy, py + s * dx + c * dy) > self._disc_threshold).all(axis=1)
        hit = np.zeros(len(poses), dtype=bool)
        cand = np.nonzero(~fast)[0]
        if cand.size:
            bx, by = self.boundary[:, 0], self.boundary[:, 1]
            cc, ss = c[cand], s[cand]
            wx = px[cand] + cc * bx - ss * by
            wy = py[cand] + ss * bx + cc * by
            hit[cand] = ~(self.slack(wx, wy) > self.threshold).all(axis=1)
        return hit

    def free_prefix(self, pose: np.ndarray) -> np.ndarray:
        hit = self._hits(transform(self._fine, pose)).reshape(self._shape)
        return np.where(hit.any(axis=1), hit.argmax(axis=1), self._shape[1])

    def first_collision(self, poses: np.ndarray) -> int:
        """Index of the first pose (local frame, (n, 3)) that fails, or n when all pass."""
        hit = self._hits(np.asarray(poses, dtype=float).reshape(-1, 3))
        return int(hit.argmax()) if hit.any() else len(hit)

    def pose_free(self, pose: np.ndarray) -> bool:
        """Complete check of one pose on its own (the start of every motion), interior included.

        The boundary test of :meth:`first_collision` plus: no occupied cell of
        the original map has its centre inside the rectangle grown by
        max(h - d, 0).  With the boundary passing, an obstacle point o inside
        the rectangle lies deeper than d (every boundary point is farther than
        d from obstacles); o's cell is occupied and its centre is within h of
        o, so that centre lies inside the rectangle grown by h - d: found.
        """
        pose = np.asarray(pose, dtype=float)
        if self.first_collision(pose[None, :]) == 0:
            return False
        v = self.vehicle
        grow = max(self.occupancy.grid.half_diagonal - self.motion_margin, 0.0) + EPS
        rect = transform(np.column_stack([v.corners(), np.zeros(4)]), pose)[:, :2]
        # The boundary test keeps the rectangle inside the grid; clip the grown window to it.
        lo = np.maximum(np.floor((rect.min(axis=0) - grow) * self._inv_res).astype(int), 0)
        hi = np.minimum(np.floor((rect.max(axis=0) + grow) * self._inv_res).astype(int),
                        [self._nx - 1, self._ny - 1])
        ix = np.arange(lo[0], hi[0] + 1)
        iy = np.arange(lo[1], hi[1] + 1)
        gx, gy = np.meshgrid((ix + 0.5) * self._res, (iy + 0.5) * self._res)
        c, s = math.cos(pose[2]), math.sin(pose[2])
        ux = c * (gx - pose[0]) + s * (gy - pose[1])
        uy = -s * (gx - pose[0]) + c * (gy - pose[1])
        inside = ((ux >= v.rear_extent - grow) & (ux <= v.front_extent + grow)
                  & (np.abs(uy) <= v.half_width + grow))
        occ = self.occupancy.original[lo[1]:hi[1] + 1, lo[0]:hi[0] + 1]
        return not bool((inside & occ).any())

    def pose_slack(self, pose: np.ndarray) -> float:
        """The smallest boundary-sample slack (m) at one pose; the pose passes when it exceeds ``threshold``."""
        c, s = math.cos(pose[2]), math.sin(pose[2])
        bx, by = self.boundary[:, 0], self.boundary[:, 1]
        return float(self.slack(pose[0] + c * bx - s * by, pose[1] + s * bx + c * by).min())

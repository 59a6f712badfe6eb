"""Motion primitives (paper, Fig. 5) and the centerline collision check (Fig. 6-7).

A primitive is one constant-steer branch of ``duration`` seconds at speed V_R,
integrated exactly (:func:`hastar_cli.geometry.vehicle.arc_poses`).  Everything a node
expansion needs is precomputed here in the vehicle frame (start pose at the
origin, heading 0): the path samples every ``time_step`` and the dense
collision samples -- centerline points (Eq. 1-2) at poses no more than
``pose_step`` of arc length apart.  Expanding a node is then one rigid
transform of that table and one lookup in the inflated grid.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from hastar_cli.geometry.vehicle import Vehicle, arc_poses, body_point_speed_factor, curvature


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


#: m: the longest rear-axle arc between two poses the footprint check tests, whatever the map's resolution.
#: The check's motion margin d = pose_step * F / 2 (:func:`~hastar_cli.planning.collision.footprint.motion_margin`)
#: is a property of that sampling, not of the map; at res/2 a 1 m grid map needed every pose 0.30 m clear of
#: every wall (the karlkurzer car of scenarios/public/zm0612_*.yaml) and refused a 2 m bay for a 1.75 m car.
#: 0.05 m is res/2 of a 0.1 m map, so every map at 0.1 m or finer keeps its poses; coarser maps get the margin
#: of a 0.1 m map (0.030 m for that car, 0.046 m for the TPCAP car at full lock).  Cost, plan() instructions
#: (callgrind) on the 1 m zm0612 dead end / maze / slalom: res/2 340 M / 260 M / 168 M; 0.1 m 311 / 239 / 119;
#: 0.05 m 274 / 248 / 126 (more room, fewer expansions: 3384 / 1753 / 982 -> 2510 / 1502 / 462).
FOOTPRINT_POSE_STEP_CAP = 0.05


def footprint_sampling(centerline: SamplingPlan, resolution: float) -> SamplingPlan:
    """Footprint mode's sampling: poses every min(res/2, :data:`FOOTPRINT_POSE_STEP_CAP`) of arc (the motion
    margin is about 0.6-0.9 * pose_step); the centerline fields are the centerline plan's."""
    return SamplingPlan(
        centerline.centerline_spacing, min(resolution / 2.0, FOOTPRINT_POSE_STEP_CAP), centerline.margin
    )


@dataclass(frozen=True)
class Primitive:
    """One constant-input branch in the vehicle frame."""

    delta: float  # rad, front-wheel steering
    speed: float  # m/s, signed (negative = reverse)
    kappa: float  # 1/m
    samples: np.ndarray  # (S+1, 3) path samples every time_step, samples[0] = origin
    fine: np.ndarray  # (K, 3) checked poses, fine[k] at arc (k+1)*ds; fine[n_sub*j - 1] == samples[j]


@dataclass(frozen=True)
class PrimitiveSet:
    primitives: tuple[Primitive, ...]
    n_samples: int  # S: path samples per primitive after the start
    n_sub: int  # checked poses per time_step
    n_points: int  # C: centerline points per pose
    sampling: SamplingPlan
    offsets: np.ndarray  # (C,) centerline offsets along the heading (vehicle frame)
    all_fine: np.ndarray  # (P * K, 3) every primitive's checked poses, stacked (primitive-major)
    time_step: float  # s between path samples: sample j of a primitive is |speed| * j * time_step of arc along it

    @property
    def n_fine(self) -> int:
        return self.n_samples * self.n_sub

    @functools.cached_property
    def all_points(self) -> np.ndarray:
        """(P * K * C, 2) the centerline points of every checked pose, pose-major (the centerline check's
        samples; built on first use, so the footprint check, which has no use for them, never pays for them)."""
        fine, off = self.all_fine, self.offsets
        c, s = np.cos(fine[:, 2]), np.sin(fine[:, 2])
        px = fine[:, 0:1] + c[:, None] * off[None, :]
        py = fine[:, 1:2] + s[:, None] * off[None, :]
        return np.column_stack([px.ravel(), py.ravel()])


def build_primitives(
    vehicle: Vehicle,
    steering: list[float],
    speeds: list[float],
    duration: float,
    time_step: float,
    sampling: SamplingPlan,
) -> PrimitiveSet:
    """One primitive per (speed, steering angle), in that nested order; all arcs in one vectorised step."""
    n_samples = int(round(duration / time_step))
    offsets = vehicle.centerline_offsets(sampling.centerline_spacing)
    n_sub = max(1, max(int(math.ceil(abs(v) * time_step / sampling.pose_step - 1e-9)) for v in speeds))
    pairs = [(float(v), float(d)) for v in speeds for d in steering]
    kappas = [float(curvature(d, vehicle.wheelbase)) for _, d in pairs]
    t = np.arange(n_samples + 1) * time_step
    tf = np.arange(1, n_samples * n_sub + 1) * (time_step / n_sub)
    v_col = np.array([v for v, _ in pairs])[:, None]
    k_col = np.array(kappas)[:, None]
    # arc_poses is elementwise in (arc length, curvature): one call per table gives each primitive the very
    # numbers a call per primitive would.
    samples = arc_poses(np.zeros(3), (v_col * t).ravel(), np.repeat(k_col, len(t), axis=1).ravel())
    fine = arc_poses(np.zeros(3), (v_col * tf).ravel(), np.repeat(k_col, len(tf), axis=1).ravel())
    S1, K = len(t), len(tf)
    prims = tuple(
        Primitive(d, v, k, samples[i * S1 : (i + 1) * S1], fine[i * K : (i + 1) * K])
        for i, ((v, d), k) in enumerate(zip(pairs, kappas))
    )
    return PrimitiveSet(prims, n_samples, n_sub, len(offsets), sampling, offsets, fine, float(time_step))


class DenseCenterlineChecker:
    """The paper's collision check, point by point: the definition the fast checker must match.

    :meth:`free_prefix` returns, for every primitive started at ``pose``, how
    many of its checked poses are collision-free before the first collision
    (``n_fine`` when the whole branch is free).  A checked pose collides when
    any of its centerline samples lies in an occupied cell of the inflated map
    (cell = floor of the sample's coordinates / resolution); points off the
    grid count as occupied.
    """

    def __init__(self, occ, prims: PrimitiveSet):
        self.prims = prims
        self._flat = occ.inflated.ravel()
        self._ny, self._nx = occ.inflated.shape
        self._inv_res = 1.0 / occ.grid.resolution
        self._lx = prims.all_points[:, 0].copy()
        self._ly = prims.all_points[:, 1].copy()
        self._shape = (len(prims.primitives), prims.n_fine, prims.n_points)

    def free_prefix(self, pose) -> np.ndarray:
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

    def first_hits(self, x0: float, y0: float, psi: float, c: float, s: float) -> list[int]:
        """The search's interface (:class:`~hastar_cli.planning.search.BranchChecker`): :meth:`free_prefix`
        from (x0, y0, psi); c, s = math.cos/sin(psi).  (Replaced per instance by the compiled kernel's.)"""
        return self.free_prefix((x0, y0, psi)).tolist()

    def free_list(self, x0: float, y0: float, psi: float, c: float, s: float) -> list[int]:
        """Primitives (ascending) whose whole branch from (x0, y0, psi) is free; c, s = math.cos/sin(psi).

        The search's fast path: the same answer as ``np.flatnonzero(free_branches(pose))``.  (With the
        compiled kernel this method is replaced, per instance, by the kernel call itself.)
        """
        return np.flatnonzero(self.free_branches((x0, y0, psi))).tolist()

    def free_branches(self, pose) -> np.ndarray:
        """Per primitive: True when the whole branch is free (``free_prefix(pose) == n_fine``)."""
        return self.free_prefix(pose) >= self._shape[1]


def _covering_discs(lx: np.ndarray, ly: np.ndarray, inv_res: float) -> np.ndarray:
    """The compiled kernel's covering discs (proof in hastar_cli/native/_kernels.c), flat (ax, ay, need) triples.

    ``lx``, ``ly`` are the samples' x and y (P, K, C) in the vehicle frame; one disc per primitive holds all its
    samples.  The centre is the middle of their bounding box, r the largest distance from it to a sample;
    ``need`` = M + 1 with M = floor(r / res + 1e-6) + 1, or 256 (never met: the field is capped at 255) when
    larger.  (Discs per checked pose were measured too: on the paper lot they never proved a pose and cost
    12 % more lookups.)
    """
    P = lx.shape[0]
    gx, gy = lx.reshape(P, -1), ly.reshape(P, -1)
    cx = (gx.min(axis=1) + gx.max(axis=1)) / 2.0
    cy = (gy.min(axis=1) + gy.max(axis=1)) / 2.0
    dx, dy = gx - cx[:, None], gy - cy[:, None]
    r = np.sqrt(dx * dx + dy * dy).max(axis=1)
    need = np.floor(r * inv_res + 1e-6) + 2.0
    return np.ascontiguousarray(np.column_stack([cx, cy, np.where(need > 255.0, 256.0, need)]).ravel())


def _erode(free: np.ndarray, m: int) -> np.ndarray:
    """True where every cell within Chebyshev distance ``m`` is True (cells past the array count as False)."""
    out = free.copy()
    for axis in (0, 1):
        n = out.shape[axis]
        span = 1  # out[i] = all(src[i : i + span]) along ``axis`` (windows running past the end are False)
        while span < 2 * m + 1:
            step = min(span, 2 * m + 1 - span)
            lo = [slice(None)] * 2
            hi = [slice(None)] * 2
            lo[axis] = slice(0, n - step)
            hi[axis] = slice(step, n)
            out[tuple(lo)] &= out[tuple(hi)]
            tail = [slice(None)] * 2
            tail[axis] = slice(n - step, n)
            out[tuple(tail)] = False
            span += step
        # Centre the window: out[i] = all(src[i - m : i + m + 1]).
        shifted = np.zeros_like(out)
        dst = [slice(None)] * 2
        src = [slice(None)] * 2
        dst[axis] = slice(m, n)
        src[axis] = slice(0, n - m)
        shifted[tuple(dst)] = out[tuple(src)]
        out = shifted
    return out


class CenterlineChecker(DenseCenterlineChecker):
    """The same check as :class:`DenseCenterlineChecker`, with the same answers, faster.

    Most centerline samples are far from every obstacle, and proving that in
    bulk is cheaper than looking each one up.  Two implementations:

    * Compiled (``hastar_cli.native._kernels``, when built): per primitive, pose by
      pose, samples are looked up in a table holding, for every free cell, its
      Chebyshev distance to the nearest occupied one (or to the grid's edge);
      from a sample at distance d the following samples of its pose that lie
      provably within d - 1 cells are skipped (proof in hastar_cli/native/_kernels.c),
      and a primitive stops at its first colliding pose.  ``kernels=None``
      forces the numpy code.
    * numpy: the samples of each primitive are cut into groups of
      ``group_poses`` consecutive checked poses x ``group_points`` consecutive
      centerline points, each covered by a disc (vehicle frame) of centre a and
      radius r.  A group is *proven free* when every cell within Chebyshev
      distance M of the cell holding a's transformed position is free (an
      erosion of the free cells), with M the smallest integer above
      max r / res + 1e-6.  Only the samples of the other groups are looked up,
      with exactly the arithmetic of the dense check.

    Why a proven group cannot hide a collision.  Let u_q be the value the dense
    check computes for a sample q (world x / res, in floating point) and u_a the
    anchor's.  The transform is rigid, so the true positions are within r of
    each other, and the floating-point values are within 1e-6 cell of the true
    ones (coordinates of a few kilometres carry errors near 1e-12 m), so
    |u_q - u_a| < r / res + 1e-6 < M in x and in y.  For reals,
    |u_q - u_a| < M implies |floor(u_q) - floor(u_a)| <= M.  So q's cell is
    within the (2M+1)-square around a's cell, all of whose cells are free and
    on the grid: the dense check finds q free, exactly as the group proof says.
    Cells past the grid are occupied, as the dense check treats them (the
    compiled kernel tests the bounds; the numpy tables have an occupied
    border, and poses farther than 1 m outside the grid fall back to the
    dense check).
    """

    def __init__(self, occ, prims: PrimitiveSet, group_poses: int = 2, group_points: int = 10, kernels="auto"):
        super().__init__(occ, prims)
        from hastar_cli.native.kernels import KERNELS

        self._c = KERNELS if kernels == "auto" else kernels
        P, K, C = self._shape
        res = occ.grid.resolution
        inv = self._inv_res
        ny, nx = self._ny, self._nx
        self._reach = 1.0  # m: poses farther than this outside the grid use the dense check
        self._width, self._height = nx * res, ny * res
        if self._c is not None:
            field = np.empty((ny, nx), dtype=np.uint8)
            self._c.chebyshev_field(occ.inflated, ny, nx, field)
            self.distance_field = field  # 0 = occupied; else Chebyshev cells to the nearest occupied one / the edge
            self._field = field.ravel()
            # Largest distance (in cells, with a margin far above rounding) between neighbouring samples of one
            # pose: the kernel's proof step.
            lx, ly = self._lx.reshape(P, K, C), self._ly.reshape(P, K, C)
            dx, dy = np.diff(lx, axis=2), np.diff(ly, axis=2)
            along = float(np.sqrt(dx * dx + dy * dy).max()) if C > 1 else 0.0  # (within an ulp of hypot's)
            self._step_sample = max(along, 1e-9) * inv * (1 + 1e-9) + 1e-12
            self._discs = _covering_discs(lx, ly, inv)
            kernel = self._c.CenterlineKernel(
                self._field, nx, ny, self._lx, self._ly, P, K, C, inv, self._step_sample, self._discs
            )
            self.kernel = kernel
            self._first_hits = kernel.first_hits  # (x0, y0, psi, c, s) -> tuple
            self.free_list = kernel.free_primitives  # type: ignore[method-assign]  # same answer as free_list
            self.first_hits = kernel.first_hits  # type: ignore[method-assign]  # the BranchChecker, compiled
            return
        # numpy: groups of kb poses x cb points; a short last block repeats a sample of its own (harmless).
        kb, cb = max(1, min(group_poses, K)), max(1, min(group_points, C))
        nk, nc = -(-K // kb), -(-C // cb)
        kk = np.minimum(np.arange(nk)[:, None] * kb + np.arange(kb)[None, :], K - 1)  # (nk, kb)
        cc = np.minimum(np.arange(nc)[:, None] * cb + np.arange(cb)[None, :], C - 1)  # (nc, cb)
        p_idx = np.arange(P)[:, None, None, None, None]
        k_idx = kk[None, :, None, :, None]
        c_idx = cc[None, None, :, None, :]
        flat = ((p_idx * K + k_idx) * C + c_idx).reshape(P * nk * nc, kb * cb)  # sample indices per group
        g_pts = prims.all_points[flat]  # (G, kb*cb, 2)
        lo, hi = g_pts.min(axis=1), g_pts.max(axis=1)
        centre = (lo + hi) / 2.0
        radius = float(np.sqrt(((g_pts - centre[:, None, :]) ** 2).sum(axis=2)).max())
        self.group_radius = radius
        self.proof_cells = M = int(math.floor(radius * inv + 1e-6)) + 1
        self._g_lx = self._lx[flat]  # (G, kb*cb) sample coordinates per group
        self._g_ly = self._ly[flat]
        self._g_prim = np.repeat(np.arange(P), nk * nc)
        self._s_pose = (np.arange(P * K * C) // C)[flat]  # (G, kb*cb) flat (primitive, pose) index per sample
        rmax = float(np.hypot(self._lx, self._ly).max())
        pad = int(math.ceil((rmax + self._reach) * inv)) + M + 2
        self._pad = pad
        Hp, Wp = ny + 2 * pad, nx + 2 * pad
        self._wp = Wp
        occp = np.ones((Hp, Wp), dtype=bool)
        occp[pad : pad + ny, pad : pad + nx] = occ.inflated
        self._occp = occp.ravel()
        # open_square: some cell within Chebyshev distance M is occupied or off the grid (a group anchored
        # there is not proven free).
        open_sq = np.ones((Hp, Wp), dtype=bool)
        core = (slice(pad - M - 1, pad + ny + M + 1), slice(pad - M - 1, pad + nx + M + 1))
        open_sq[core] = ~_erode(~occp[core], M)
        self.open_square = open_sq
        self._open = open_sq.ravel()
        self._base = float(pad * Wp + pad)
        # Anchors, pre-scaled to cell units and shifted by the padding so that truncation is a floor (all values
        # are positive): [u; v] = T @ [x; y; 1].  Truncating u + pad instead of flooring u moves the anchor's cell
        # only when u is within ~1e-13 of an integer, inside the proof's 1e-6 slack.
        self._anchors = np.vstack([centre.T * inv, np.ones(len(centre))])  # (3, G)

    @property
    def compiled(self) -> bool:
        return self._c is not None

    def _hits(self, pose):
        """numpy: (groups looked up one by one, their samples' hit flags (n, kb*cb)); None when all are proven free."""
        x0, y0, p0 = float(pose[0]), float(pose[1]), float(pose[2])
        c, s = math.cos(p0), math.sin(p0)
        inv, pad = self._inv_res, self._pad
        uv = (np.array([[c, -s, x0 * inv + pad], [s, c, y0 * inv + pad]]) @ self._anchors).astype(np.intp)
        uv[1] *= self._wp
        open_groups = np.flatnonzero(self._open[uv[0] + uv[1]])
        if open_groups.size == 0:
            return None, None
        lx = self._g_lx[open_groups]
        ly = self._g_ly[open_groups]
        # Exactly the dense check's arithmetic for these samples.
        wx = x0 + c * lx - s * ly
        wy = y0 + s * lx + c * ly
        fx = np.floor(wx * inv, out=wx)
        fy = np.floor(wy * inv, out=wy)
        fy *= self._wp
        fy += fx
        fy += self._base
        return open_groups, self._occp[fy.astype(np.intp)]

    def _inside(self, pose) -> bool:
        x, y = float(pose[0]), float(pose[1])
        r = self._reach
        return -r <= x <= self._width + r and -r <= y <= self._height + r

    def free_prefix(self, pose) -> np.ndarray:
        if self._c is not None:
            p0 = float(pose[2])
            return np.array(
                self._first_hits(float(pose[0]), float(pose[1]), p0, math.cos(p0), math.sin(p0)), dtype=np.int64
            )
        if not self._inside(pose):
            return super().free_prefix(pose)
        P, K, _ = self._shape
        groups, hit = self._hits(pose)
        if groups is None:
            return np.full(P, K)
        hit_pose = np.zeros(P * K, dtype=bool)
        hit_pose[self._s_pose[groups][hit]] = True
        hp = hit_pose.reshape(P, K)
        return np.where(hp.any(axis=1), hp.argmax(axis=1), K)

    def free_branches(self, pose) -> np.ndarray:
        if self._c is not None:
            return self.free_prefix(pose) >= self._shape[1]
        if not self._inside(pose):
            return super().free_branches(pose)
        groups, hit = self._hits(pose)
        free = np.ones(self._shape[0], dtype=bool)
        if groups is not None:
            free[self._g_prim[groups[hit.any(axis=1)]]] = False
        return free

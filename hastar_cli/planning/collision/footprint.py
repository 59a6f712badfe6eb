"""Footprint collision check: the true vehicle rectangle against the uninflated map.

The paper's check (centerline samples on a map inflated by half the vehicle
width, Fig. 6-7) treats the car as a stadium that reaches w/2 beyond both
bumpers.  This check tests the rectangle itself, so a car can stop a few
centimetres from a curb.  ``planner.collision: footprint``.

Grid field (the fast part).  ``lb[iy, ix]`` is a lower bound on the distance
(m) from the centre c of cell (iy, ix) to the nearest obstacle point or point
outside the bounds: :attr:`OccupancyMap.clearance`, the exact distance capped
at the map's clearance cap (never above the true one; it was once raised with
a full-grid Euclidean distance transform, which cost more to build than it
saved: far from obstacles the compiled exact test below needs no field).  For a
point p in the cell with centre c, ``slack(p) = lb(c) - |p - c|`` is a lower
bound on dist(p, obstacles) (triangle inequality); off the grid it is -inf.

The test of one checked pose, coarse to fine.  The first two levels only
*accept* early, on a proof; the last one decides exactly:

1. ``n_discs`` discs of radius r centred on the centerline cover the
   rectangle: when every disc centre has slack > r + d + EPS, nothing is
   within d of the rectangle.  Most poses in the open stop here.
2. The boundary is cut into pieces (segments) at most ``piece`` metres long,
   and those into sub-pieces at most ``piece / n_split`` long; a piece or
   sub-piece whose centre has slack > (its half-length) + d + EPS is clear.
3. Exact fallback near obstacles: each remaining sub-piece is measured
   against the obstacle edges (and the bounds' edges) near it, with exact
   segment-segment distances (:func:`segment_distance`, 0 when they cross);
   the pose passes when every such distance exceeds d + EPS.

So a checked pose passes exactly when its rectangle's boundary is farther
than d (+ EPS) from every obstacle boundary; the grid never makes the check
more conservative, it only makes it fast.  One shortcut decides failures
early: where the capped clearance is exact, clearance(c) + |p - c| is an
upper bound on dist(p, obstacles); a (sub-)piece centre with that bound
<= d + EPS is within d of an obstacle, so the pose fails.  When that obstacle
point is not on the boundary (the piece is inside an obstacle), an earlier
pose of the same checked motion already fails the exact test (see the proof
below: the boundary would have crossed the obstacle's), so the index of the
first failing pose is the same with or without the shortcut.

Why the motion between checked poses is safe (the proof).  Consecutive
checked poses are at most ``ds`` of rear-axle arc apart, on arcs of curvature
at most kappa_max.  A body point at (a, b) in the vehicle frame moves at
|V_R| sqrt((1 - b kappa)^2 + (a kappa)^2) <= |V_R| F with
F = sqrt((1 + w/2 kappa_max)^2 + (a_max kappa_max)^2)
(:func:`body_speed_factor`), so at any moment between two checked poses each
body point is within d = ds F / 2 of where it is at one of them.  A boundary
point of the rectangle at such a moment is therefore within d of a boundary
point at a checked pose, which is farther than d from every obstacle
boundary: the rectangle's boundary never meets an obstacle's boundary during
the motion.  Nor can the rectangle and an obstacle overlap without that:
they are disjoint at the start (the start pose is checked completely,
interior included, by :meth:`FootprintChecker.pose_free` in the planner's
``check_endpoints``), both are closed and the motion is continuous, so at a
first moment of contact they would touch along their boundaries.  Every node
of the search is reached from the start by such checked motion, so the
argument covers every branch and every analytic curve
(:mod:`hastar_cli.planning.analytic`) checked with the same pose step.  The check is
conservative by d alone.  The planner's footprint pose step is min(res/2, 0.05 m)
(:func:`hastar_cli.planning.primitives.footprint_sampling`), so d does not grow with a
coarse map: for the TPCAP car at full lock (F = 1.82) about 0.023 m at 0.05 m
resolution and 0.046 m at 0.1 m or coarser; 0.030 m for the karlkurzer car
(F = 1.21) of scenarios/public/zm0612_*.yaml on their 1 m grids.  Nothing in the
argument depends on the grid: ds is only the arc between checked poses (a
primitive's poses are |V_R| time_step / n_sub <= ds apart, an analytic curve's
at most ds), and the grid's cells only bound distances (the levels above).

Compiled.  When hastar_cli/native/_kernels.c is built, ``FootprintKernel`` decides
each pose with this code's arithmetic and reaches the same answer (the
argument is in that file; ``tests/test_kernels_footprint.py`` compares the
two), and the distance field and the edge buckets are built there too.
The search's branch checks (``branch_hits``/``branch_free``) test the solid
rectangle against the edges there (fp_pose_box: the same outcome for any pose
reached from a free one) and measure, along a branch, only the edges whose last
measurement no longer proves them clear (fp_branches_core).
``FootprintChecker(..., kernels=None)`` runs the numpy code.
"""

from __future__ import annotations

import math

import numpy as np

from hastar_cli.geometry.vehicle import Vehicle, transform
from hastar_cli.planning.occupancy import OccupancyMap

#: Absolute slack (m) against floating-point rounding.
EPS = 1e-9
#: m: how far beyond the check's threshold the compiled exact test looks for edges (the most one pose's
#: clearance can prove for the poses after it, see set_box in _kernels.c).  The edges measured at a branch's
#: start pose then cover most of the branch (a corner moves 1-1.8 m along one TPCAP primitive), but a grid map
#: lists every cell edge that far in each bucket.  Search instructions in the branch checks (callgrind): TPCAP
#: case 19 354 M / 300 M / 283 M at 1 / 1.5 / 2 m, scenarios/maps/slam_lot_map.yaml 77 M / 100 M / 125 M.
BOX_SKIP = 1.5


def _lib(lib):
    """The kernels module to use: ``"auto"`` = :data:`hastar_cli.native.kernels.KERNELS` (None when not built)."""
    if isinstance(lib, str) and lib == "auto":
        from hastar_cli.native.kernels import KERNELS

        return KERNELS
    return lib


def body_speed_factor(vehicle: Vehicle, kappa_max: float) -> float:
    """Largest (speed of a point of the rectangle) / |V_R| at curvatures up to ``kappa_max``."""
    a = max(abs(vehicle.rear_extent), abs(vehicle.front_extent))
    return math.hypot(1.0 + vehicle.half_width * kappa_max, a * kappa_max)


def motion_margin(vehicle: Vehicle, pose_step: float, kappa_max: float) -> float:
    """d: every body point stays within d of itself at the nearer of two checked poses ``pose_step`` apart."""
    return pose_step * body_speed_factor(vehicle, kappa_max) / 2.0


def boundary_pieces(vehicle: Vehicle, piece: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    """The rectangle's boundary (vehicle frame) cut into segments at most ``piece`` long: starts, ends (n, 2)."""
    corners = vehicle.corners()
    starts, ends = [], []
    for i in range(4):
        a, b = corners[i], corners[(i + 1) % 4]
        n = max(1, int(math.ceil(float(np.hypot(*(b - a))) / piece - 1e-9)))
        t = np.arange(n + 1) / n
        pts = a[None, :] + t[:, None] * (b - a)[None, :]
        starts.append(pts[:-1])
        ends.append(pts[1:])
    return np.concatenate(starts), np.concatenate(ends)


def disc_cover(vehicle: Vehicle, n: int) -> tuple[np.ndarray, float]:
    """``n`` disc centres (n, 2) on the centerline and the radius r with which they cover the rectangle."""
    seg = vehicle.length / n
    x = vehicle.rear_extent + seg * (np.arange(n) + 0.5)
    return np.column_stack([x, np.zeros(n)]), math.hypot(seg / 2.0, vehicle.half_width)


def point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from points p to segments ab; all (..., 2), broadcast."""
    ab = b - a
    ap = p - a
    den = (ab * ab).sum(-1)
    t = np.clip(np.where(den > 0, (ap * ab).sum(-1) / np.where(den > 0, den, 1.0), 0.0), 0.0, 1.0)
    d = ap - t[..., None] * ab
    return np.sqrt((d * d).sum(-1))


def segment_distance(p1: np.ndarray, p2: np.ndarray, q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Exact distance between segments p1p2 and q1q2 (..., 2), broadcast; 0 when they cross or touch."""

    def orient(a, b, c):
        return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])

    d = np.minimum(
        np.minimum(point_segment_distance(p1, q1, q2), point_segment_distance(p2, q1, q2)),
        np.minimum(point_segment_distance(q1, p1, p2), point_segment_distance(q2, p1, p2)),
    )
    cross = (orient(p1, p2, q1) * orient(p1, p2, q2) < 0) & (orient(q1, q2, p1) * orient(q1, q2, p2) < 0)
    return np.where(cross, 0.0, d)


class EdgeIndex:
    """Obstacle edges (and the bounds' four edges) bucketed on a coarse square grid, local frame.

    ``near(points)`` gives, per point, the indices of every edge within
    ``reach`` of it (padded with a dummy edge far away), so an exact distance
    test needs only a handful of edges.
    """

    FAR = 1e12

    def __init__(
        self, polygons: list[np.ndarray], width: float, height: float, reach: float, bucket: float = 1.0, lib="auto"
    ):
        a, b = [], []
        box = np.array([[0.0, 0.0], [width, 0.0], [width, height], [0.0, height]])
        for poly in [*polygons, box]:
            p = np.asarray(poly, dtype=float)
            a.append(p)
            b.append(np.concatenate([p[1:], p[:1]]))  # each vertex's successor (np.roll(p, -1, axis=0))
        self.a = np.concatenate(a + [np.full((1, 2), self.FAR)])
        self.b = np.concatenate(b + [np.full((1, 2), self.FAR)])
        dummy = len(self.a) - 1
        self.bucket = float(bucket)
        self.nbx = max(1, int(math.ceil(width / bucket)))
        self.nby = max(1, int(math.ceil(height / bucket)))
        radius = reach + bucket / math.sqrt(2.0)
        n_buckets = self.nbx * self.nby
        # An edge within the radius of a centre has its bounding box there (grown by a hair against rounding).
        slack = radius * (1.0 + 1e-9) + 1e-9 * (1.0 + width + height)
        lib = _lib(lib)
        if lib is not None and hasattr(lib, "edge_buckets"):
            # compiled: each edge against the buckets near its bounding box, the same distances and comparison,
            # the lists filled in place (the numpy code's table, padded with the dummy edge)
            a_s, b_s = np.ascontiguousarray(self.a[:dummy]), np.ascontiguousarray(self.b[:dummy])
            n_cols, flat = lib.edge_buckets(a_s, b_s, dummy, self.nbx, self.nby, self.bucket, float(radius), slack)
            self.table = np.frombuffer(flat, dtype=np.int64).reshape(n_buckets, int(n_cols))
            return
        lo_e, hi_e = np.minimum(self.a[:dummy], self.b[:dummy]), np.maximum(self.a[:dummy], self.b[:dummy])
        rows, cols = self._near_rows(lo_e, hi_e, radius, slack)
        counts = np.bincount(rows, minlength=n_buckets)
        self.table = np.full((n_buckets, max(1, int(counts.max(initial=0)))), dummy, dtype=np.int64)
        first = np.cumsum(counts) - counts
        self.table[rows, np.arange(len(rows)) - first[rows]] = cols

    def _near_rows(self, lo_e, hi_e, radius: float, slack: float) -> tuple[np.ndarray, np.ndarray]:
        """numpy: (bucket id, edge) of every edge within ``radius`` of a bucket centre, bucket by bucket, edges
        ascending.  One row of buckets at a time, against only the edges whose bounding box comes within the
        radius of that row, so a grid map's tens of thousands of edges cost each row only its own few."""
        bucket = self.bucket
        cx = (np.arange(self.nbx) + 0.5) * bucket
        cy = (np.arange(self.nby) + 0.5) * bucket
        gx, gy = np.meshgrid(cx, cy)
        centres = np.column_stack([gx.ravel(), gy.ravel()])  # bucket id = iy * nbx + ix
        found_rows, found_cols = [], []
        for iy in range(self.nby):
            row = centres[iy * self.nbx : (iy + 1) * self.nbx]
            x0, x1 = row[0, 0] - slack, row[-1, 0] + slack
            y0, y1 = row[0, 1] - slack, row[0, 1] + slack
            sel = np.flatnonzero((hi_e[:, 0] >= x0) & (lo_e[:, 0] <= x1) & (hi_e[:, 1] >= y0) & (lo_e[:, 1] <= y1))
            if sel.size == 0:
                continue
            a_s, b_s = self.a[sel], self.b[sel]
            step = max(1, 2_000_000 // len(sel))
            for lo in range(0, len(row), step):
                c = row[lo : lo + step]
                r, e = np.nonzero(point_segment_distance(c[:, None, :], a_s[None], b_s[None]) <= radius)
                found_rows.append(r + iy * self.nbx + lo)
                found_cols.append(sel[e])
        rows = np.concatenate(found_rows) if found_rows else np.zeros(0, dtype=np.int64)
        cols = np.concatenate(found_cols) if found_cols else np.zeros(0, dtype=np.int64)
        return rows, cols

    def near(self, points: np.ndarray) -> np.ndarray:
        ix = np.clip(np.floor(points[:, 0] / self.bucket), 0, self.nbx - 1).astype(np.int64)
        iy = np.clip(np.floor(points[:, 1] / self.bucket), 0, self.nby - 1).astype(np.int64)
        return self.table[iy * self.nbx + ix]


class FootprintChecker:
    """The vehicle rectangle against the original map; same interface as the centerline checker.

    :meth:`free_prefix` (per primitive, the number of checked poses free
    before the first collision) drives the search; :meth:`first_collision`
    checks any sequence of poses no more than ``pose_step`` of arc apart (an
    analytic curve) that starts from a free pose; :meth:`pose_free` checks one
    pose completely (interior included); :meth:`pose_clearance` explains one.
    ``polygons`` are the obstacles in the local frame (the map's).
    """

    def __init__(
        # long: the check's tables, grid to exact level, and the kernel bound to them
        self,
        occ: OccupancyMap,
        prims,
        vehicle: Vehicle,
        pose_step: float,
        kappa_max: float,
        polygons: list[np.ndarray],
        n_discs: int = 6,
        piece: float = 0.5,
        n_split: int = 5,
        kernels="auto",
    ):
        res = occ.grid.resolution
        self.prims = prims
        self.vehicle = vehicle
        self.occupancy = occ
        self.polygons = [np.asarray(p, dtype=float) for p in polygons]
        # The compiled kernels (hastar_cli/native/_kernels.c): the same answers, see there.  kernels=None: numpy only.
        lib = _lib(kernels)
        self._lb = np.ascontiguousarray(occ.clearance, dtype=np.float64).ravel()
        self._ny, self._nx = occ.shape
        self._res = res
        self._inv_res = 1.0 / res
        self.piece_a, self.piece_b = boundary_pieces(vehicle, piece)
        self.piece_c = (self.piece_a + self.piece_b) / 2.0
        half = np.hypot(*(self.piece_b - self.piece_a).T) / 2.0
        t = np.arange(n_split + 1) / n_split
        pts = self.piece_a[:, None, :] + t[None, :, None] * (self.piece_b - self.piece_a)[:, None, :]
        self.sub_a, self.sub_b = pts[:, :-1], pts[:, 1:]  # (pieces, n_split, 2)
        self.sub_c = (self.sub_a + self.sub_b) / 2.0
        sub_half = half / n_split
        self._clear = occ.clearance.ravel()
        self._cap = occ.clearance_cap
        self.discs, self.disc_radius = disc_cover(vehicle, n_discs)
        self.motion_margin = motion_margin(vehicle, pose_step, kappa_max)
        #: A pose passes when its boundary is farther than this (m) from every obstacle boundary.
        self.threshold = self.motion_margin + EPS
        self._disc_threshold = self.disc_radius + self.threshold
        self._piece_threshold = half + self.threshold
        self._sub_threshold = sub_half[:, None] + self.threshold  # (pieces, 1)
        g = occ.grid
        # One edge index serves both exact tests: the sub-pieces' (which need every edge within
        # sub_half + threshold of a point) and the whole rectangle's (within its half diagonal + threshold +
        # BOX_SKIP of its centre, see set_box in _kernels.c); the larger reach lists a superset.
        half_diag = math.hypot((vehicle.front_extent - vehicle.rear_extent) / 2.0, vehicle.half_width)
        self._box_reach = max(half_diag + self.threshold + BOX_SKIP, float(sub_half.max()) + self.threshold)
        self.edges = EdgeIndex(self.polygons, g.width, g.height, self._box_reach, lib=lib)
        if prims is not None:
            self._fine = np.ascontiguousarray(prims.all_fine, dtype=np.float64)  # (P*K, 3) vehicle frame
            self._shape = (len(prims.primitives), prims.n_fine)
        # The compiled per-pose test (FootprintKernel).
        self._fk = None
        self._box_edges: EdgeIndex | None = None
        if lib is not None and hasattr(lib, "FootprintKernel"):
            f64 = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
            self._kernel_tables: tuple[np.ndarray, ...] = (  # kept alive with the kernel, which holds their buffers
                f64(self._lb),
                f64(self._clear),
                f64(self.discs),
                f64(self.piece_c),
                f64(self._piece_threshold),
                f64(self.sub_c),
                f64(self.sub_a),
                f64(self.sub_b),
                f64(self._sub_threshold.ravel()),
                f64(self.edges.a),
                f64(self.edges.b),
                np.ascontiguousarray(self.edges.table, dtype=np.int64),
            )
            tables = self._kernel_tables
            # For each piece, the disc whose centre is nearest to all of it and that distance (vehicle frame), over
            # every point of the piece the check uses, rounded up: the kernel skips a piece that disc proves clear.
            pts = np.concatenate([self.sub_a, self.sub_b, self.sub_c, self.piece_c[:, None, :]], axis=1)
            reach = np.sqrt(((pts[None] - self.discs[:, None, None, :]) ** 2).sum(-1)).max(-1)  # (discs, pieces)
            piece_disc = np.ascontiguousarray(reach.argmin(axis=0), dtype=np.int64)
            piece_reach = f64(reach.min(axis=0) * (1.0 + 1e-9) + 1e-9)
            # Rounding errors in coordinates, distances and bounds are ~1e-15 of the map's size; this is 10^6 times that.
            skip_margin = 1e-9 * (1.0 + float(g.width) + float(g.height) + float(vehicle.length))
            self._kernel_tables = (*self._kernel_tables, piece_disc, piece_reach)
            lb, clr, discs, pc, pt, sc, sa, sb, st, ea, eb, table = tables
            self._fk = lib.FootprintKernel(
                lb,
                clr,
                self._nx,
                self._ny,
                float(res),
                float(self._inv_res),
                float(self._cap),
                float(self.threshold),
                float(self._disc_threshold),
                discs,
                len(discs),
                pc,
                pt,
                len(pc),
                sc,
                sa,
                sb,
                st,
                int(n_split),
                ea,
                eb,
                len(ea),
                table,
                table.shape[1],
                self.edges.nbx,
                self.edges.nby,
                self.edges.bucket,
                float(g.width),
                float(g.height),
                piece_disc,
                piece_reach,
                skip_margin,
            )
            if prims is not None:
                self._bind_branches(vehicle)

    def _bind_branches(self, vehicle: Vehicle) -> None:
        """Give the kernel the primitives and the rectangle's edge buckets; the search's checks become its calls."""
        assert self._fk is not None
        # a body point moves at most 2 * motion_margin between consecutive checked poses (see above)
        step_move = 2.0 * self.motion_margin * (1.0 + 1e-9)
        self._fk.set_branches(self._fine, *self._shape, step_move)
        # The whole rectangle against the edges near its centre (fp_pose_box in _kernels.c).
        be = self._box_edges = self.edges
        table = np.ascontiguousarray(be.table, dtype=np.int64)
        self._fk.set_box(
            float(vehicle.rear_extent),
            float(vehicle.front_extent),
            float(vehicle.half_width),
            be.bucket,
            be.nbx,
            be.nby,
            table,
            table.shape[1],
            self._box_reach,
        )
        self.first_hits = self._fk.branch_hits  # type: ignore[method-assign]  # the BranchChecker, compiled
        self.free_list = self._fk.branch_free  # type: ignore[method-assign]

    @property
    def margin(self) -> float:
        """Conservatism (m): a pose whose rectangle is farther than this from every obstacle passes."""
        return self.threshold

    def slack(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Lower bound on the distance (m) from each point (local frame) to obstacles; -inf off the grid."""
        return self.bounds(x, y)[0]

    def bounds(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds on the distance (m) from each point to obstacles (upper: +inf when unknown)."""
        fx = x * self._inv_res
        fy = y * self._inv_res
        ix = np.floor(fx)
        iy = np.floor(fy)
        off = (ix < 0) | (ix >= self._nx) | (iy < 0) | (iy >= self._ny)
        idx = np.where(off, 0, iy * self._nx + ix).astype(np.int64)
        r = np.hypot(fx - ix - 0.5, fy - iy - 0.5) * self._res
        lo = self._lb[idx] - r
        clr = self._clear[idx]
        hi = np.where(clr < self._cap, clr + r, np.inf)
        lo[off] = -np.inf
        hi[off] = 0.0  # off the grid is outside the bounds: an obstacle
        return lo, hi

    def _exact(self, cx, cy, cc, ss, a, b) -> np.ndarray:
        """Exact distance from segments ab (vehicle frame, (Q, 2)) of the given poses to the edges near them;
        0 for a segment not inside the bounds (one wholly outside is far from every edge)."""

        def world(u):
            return np.column_stack([cx + cc * u[:, 0] - ss * u[:, 1], cy + ss * u[:, 0] + cc * u[:, 1]])

        pa, pb = world(a), world(b)
        ids = self.edges.near((pa + pb) / 2.0)  # (Q, E)
        d = segment_distance(pa[:, None, :], pb[:, None, :], self.edges.a[ids], self.edges.b[ids]).min(axis=1)
        g = self.occupancy.grid
        both = np.stack([pa, pb])
        inside = ((both[..., 0] > 0) & (both[..., 0] < g.width) & (both[..., 1] > 0) & (both[..., 1] < g.height)).all(0)
        return np.where(inside, d, 0.0)

    def _hits(self, poses: np.ndarray) -> np.ndarray:
        """True where a pose (local frame) fails the check (levels 1-3 of the module docstring)."""
        c = np.cos(poses[:, 2])
        s = np.sin(poses[:, 2])
        px, py = poses[:, 0], poses[:, 1]
        dx, dy = self.discs[:, 0], self.discs[:, 1]
        lo, _ = self.bounds(
            px[:, None] + c[:, None] * dx - s[:, None] * dy, py[:, None] + s[:, None] * dx + c[:, None] * dy
        )
        hit = np.zeros(len(poses), dtype=bool)
        cand = np.nonzero(~(lo > self._disc_threshold).all(axis=1))[0]
        if cand.size == 0:
            return hit
        # level 2: pieces
        cc, ss, cx, cy = c[cand, None], s[cand, None], px[cand, None], py[cand, None]
        ux, uy = self.piece_c[:, 0], self.piece_c[:, 1]
        lo, hi = self.bounds(cx + cc * ux - ss * uy, cy + ss * ux + cc * uy)  # (M, pieces)
        failed = np.asarray((hi <= self.threshold).any(axis=1))
        hit[cand[failed]] = True
        near = ~(lo > self._piece_threshold) & ~failed[:, None]
        pose_k, piece_k = np.nonzero(near)
        if pose_k.size == 0:
            return hit
        # level 2b: sub-pieces of the near pieces
        cc, ss, cx, cy = c[cand[pose_k], None], s[cand[pose_k], None], px[cand[pose_k], None], py[cand[pose_k], None]
        ux, uy = self.sub_c[piece_k, :, 0], self.sub_c[piece_k, :, 1]  # (Q, n_split)
        lo, hi = self.bounds(cx + cc * ux - ss * uy, cy + ss * ux + cc * uy)
        failed = np.asarray((hi <= self.threshold).any(axis=1))
        hit[cand[pose_k[failed]]] = True
        near = ~(lo > self._sub_threshold[piece_k]) & ~failed[:, None]
        q_k, sub_k = np.nonzero(near)
        if q_k.size == 0:
            return hit
        # level 3: exact
        pk = cand[pose_k[q_k]]
        d = self._exact(px[pk], py[pk], c[pk], s[pk], self.sub_a[piece_k[q_k], sub_k], self.sub_b[piece_k[q_k], sub_k])
        hit[pk[~(d > self.threshold)]] = True
        return hit

    def _first_hits(self, poses: np.ndarray, P: int, K: int) -> np.ndarray:
        """Compiled: per run of K poses (P runs), the index of its first failing pose, K when none."""
        c = np.cos(poses[:, 2])  # the numpy code's cosines and sines, same expression on the same array
        s = np.sin(poses[:, 2])
        out = np.empty(P, dtype=np.int64)
        assert self._fk is not None
        self._fk.first_hits(np.ascontiguousarray(poses), c, s, P, K, out)
        return out

    def free_prefix(self, pose: np.ndarray) -> np.ndarray:
        if self._fk is not None:
            # transform()'s headings, in a (n, 3) array like its output so that cos and sin run on the same
            # kind of view as in _hits; the kernel places the positions itself, with transform's arithmetic.
            x0, y0, p0 = float(pose[0]), float(pose[1]), float(pose[2])
            poses = np.empty(self._fine.shape)
            np.add(p0, self._fine[:, 2], out=poses[:, 2])
            c = np.cos(poses[:, 2])
            s = np.sin(poses[:, 2])
            out = np.empty(self._shape[0], dtype=np.int64)
            self._fk.free_prefix(x0, y0, p0, self._fine, c, s, *self._shape, out)
            return out
        poses = transform(self._fine, pose)
        hit = self._hits(poses).reshape(self._shape)
        return np.where(hit.any(axis=1), hit.argmax(axis=1), self._shape[1])

    def first_hits(self, x0: float, y0: float, psi: float, c: float, s: float) -> list[int]:
        """The search's interface (:class:`~hastar_cli.planning.search.BranchChecker`): :meth:`free_prefix`.
        (Replaced per instance by the compiled kernel's exact test, ``branch_hits``.)"""
        return self.free_prefix(np.array([x0, y0, psi])).tolist()

    def free_list(self, x0: float, y0: float, psi: float, c: float, s: float) -> list[int]:
        """The primitives (ascending) whose whole branch passes (replaced per instance when compiled)."""
        K = self._shape[1]
        return [p for p, k in enumerate(self.first_hits(x0, y0, psi, c, s)) if k >= K]

    def kernel_args(self, curvature: float) -> tuple | None:
        """For analytic curves (:class:`~hastar_cli.planning.analytic.CurveChecker`): the compiled exact test
        (fp_pose_box, as the branches') with the body's speed factor at ``curvature``; None when not compiled."""
        if self._fk is None or self._box_edges is None:
            return None
        return (body_speed_factor(self.vehicle, curvature) * (1.0 + 1e-9), self._fk, None, 0, 0, 0.0, 0.0, None)

    def first_collision(self, poses: np.ndarray) -> int:
        """Index of the first pose (local frame, (n, 3)) that fails, or n when all pass."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        if self._fk is not None:
            return int(self._first_hits(poses, 1, len(poses))[0])
        hit = self._hits(poses)
        return int(hit.argmax()) if hit.any() else len(hit)

    def rectangle(self, pose: np.ndarray) -> np.ndarray:
        """Body corners (4, 2) at one pose, local frame."""
        return transform(np.column_stack([self.vehicle.corners(), np.zeros(4)]), np.asarray(pose, dtype=float))[:, :2]

    def pose_free(self, pose: np.ndarray) -> bool:
        """Complete check of one pose on its own (the start of every motion), interior included.

        The boundary test of :meth:`first_collision` plus: no obstacle vertex
        inside the rectangle and no rectangle corner inside an obstacle (even-odd
        rule).  With the boundaries apart, one of those holds exactly when the
        two overlap (one would contain the other).
        """
        pose = np.asarray(pose, dtype=float)
        if self.first_collision(pose[None, :]) == 0:
            return False
        v = self.vehicle
        c, s = math.cos(pose[2]), math.sin(pose[2])
        if not self.polygons:
            return True
        if not hasattr(self, "_vertices"):  # every polygon's vertices and bounding box, stacked once
            self._vertices = np.concatenate(self.polygons)
            self._boxes = np.array(
                [[p[:, 0].min(), p[:, 1].min(), p[:, 0].max(), p[:, 1].max()] for p in self.polygons]
            )
        # (thousands of polygons for a grid map: one array operation, not a loop)
        pts = self._vertices
        ux = c * (pts[:, 0] - pose[0]) + s * (pts[:, 1] - pose[1])
        uy = -s * (pts[:, 0] - pose[0]) + c * (pts[:, 1] - pose[1])
        if ((ux >= v.rear_extent) & (ux <= v.front_extent) & (np.abs(uy) <= v.half_width)).any():
            return False
        from hastar_cli.geometry.distance import point_polygon_distance

        corners = self.rectangle(pose)
        b = self._boxes
        # only a polygon whose bounding box holds a corner can hold it (the same answers as testing them all)
        holds = (
            (b[:, None, 0] <= corners[None, :, 0])
            & (corners[None, :, 0] <= b[:, None, 2])
            & (b[:, None, 1] <= corners[None, :, 1])
            & (corners[None, :, 1] <= b[:, None, 3])
        ).any(axis=1)
        return not any((point_polygon_distance(corners, self.polygons[i]) == 0).any() for i in np.flatnonzero(holds))

    def pose_clearance(self, pose: np.ndarray) -> float:
        """Exact distance (m) from the rectangle's boundary to the nearest obstacle edge or map edge."""
        r = self.rectangle(pose)
        a, b = r, np.roll(r, -1, axis=0)
        return float(
            segment_distance(a[:, None, :], b[:, None, :], self.edges.a[None, :-1], self.edges.b[None, :-1]).min()
        )

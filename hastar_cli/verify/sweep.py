"""The ``bounds`` and ``collision`` checks: the exact vehicle rectangle along the continuous motion.

The rectangle is placed along the reconstructed motion (:mod:`hastar_cli.verify.motion`) so that no body
point moves more than :data:`STEP` between two placements, and its exact distance to the obstacles'
linework (:mod:`hastar_cli.verify.obstacles`) and, separately, to the outside of the bounds is computed.
Why that proves the continuous motion clear: distance is 1-Lipschitz in body-point motion, so if a body
point moves at most D between placements with clearances c0 and c1, at every moment in between it is
within l0 of where it was at the first and l1 of where it is at the second, with l0 + l1 <= D; it can
only touch an obstacle if c0 <= l0 and c1 <= l1, i.e. c0 + c1 <= D.  Every interval with c0 + c1 <= D
(a graze) is bisected until it is proven or shrinks below :data:`MIN_STEP`; a placement with clearance 0
is contact.  A motion that never touches an obstacle's linework never enters its area, so the area test
is needed at the first placement only.

The work, in the order it is done:

1. :func:`placements` -- tau values along every step, the poses, how far a body point moves between
   consecutive placements;
2. :class:`NearObstacles` -- per window of placements, the few obstacles that can be nearest to any
   placement in it (the obstacles' envelopes against the window's): obstacles far from the path cost
   nothing;
3. :func:`placement_clearances` -- every placement's obstacle distance and map-edge clearance from the
   compiled kernel (hastar_cli/native/_verify.c: the same distances in double precision, a few ulps off),
   taken as bounds; the exact value (shapely, numpy) only where a bound cannot decide anything
   (:func:`decided`: a contact, an interval to bisect, a value that is not finite).  Without the kernel
   (HASTAR_PURE_NUMPY, no C compiler) every placement is evaluated exactly: the same verdicts, slower;
4. the golden-section searches for the continuous minimum near the closest placement, for the report:
   compiled (``_verify.golden``, the kernel's values) when the kernel decided the placements, else
   :func:`golden` with exact values;
5. :func:`bisect` -- the grazing intervals, exactly.

Every verdict and every failure text is the one evaluating every placement exactly gives
(``tests/verify/test_verify_fast.py`` checks it against that slower form; without the kernel the answer is
that form's bit for bit).  The minimum clearance reported is a clearance at a pose of the motion, within
2e-9 m of the least placement's and refined from there.  Which computation gives it: with the kernel, the
kernel's double-precision distance (within the bound's margin, 1e-9 m + 1e-12 of the coordinates, of the
exact one; tests/verify/test_verify_kernel.py holds it within 1e-12 m of shapely's) wherever that value is
above the margin, the exact one (shapely for obstacles, numpy for the map edge) at or near contact and at
every placement or search point evaluated exactly for another reason (a graze being bisected); without the
kernel, always the exact one.  A verification the kernel decides completely -- no contact, no graze, finite
numbers, and a first placement proven off every obstacle's linework and outside every polygon's envelope --
never imports shapely.  Pure: no files.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from hastar_cli.geometry.vehicle import Vehicle
from hastar_cli.verify.motion import Motion
from hastar_cli.verify.obstacles import ObstacleSet, box_of, unique_ints

#: Largest body-point displacement between two checked placements, metres.
STEP = 0.005
#: Bisection of a grazing interval stops below this displacement, metres.
MIN_STEP = 1e-9
#: Most placements one verification evaluates (a 10 km path at STEP).
MAX_PLACEMENTS = 2_000_000
#: Most extra placements bisection may add.
MAX_REFINE = 200_000
#: Placements handled per array operation (bounds memory).
CHUNK = 65_536
#: Placements per window sharing one set of near obstacles (:class:`NearObstacles`), when one window for
#: the whole path would hold more than 4 x FEW obstacles; a map of at most FEW obstacles is one window.
WINDOW = 512
FEW = 64
#: Local coordinates (m) beyond which the bound is not used: every placement is evaluated.
BOUND_SCALE_LIMIT = 1e9


def rectangles(poses: np.ndarray, vehicle: Vehicle) -> np.ndarray:
    """Vehicle body corners (n, 4, 2) for rear-axle poses (n, 3)."""
    corners = vehicle.corners()
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    x = poses[:, 0:1] + c[:, None] * corners[None, :, 0] - s[:, None] * corners[None, :, 1]
    y = poses[:, 1:2] + s[:, None] * corners[None, :, 0] + c[:, None] * corners[None, :, 1]
    return np.stack([x, y], axis=-1)


def bounds_clearance(rects: np.ndarray, bounds) -> np.ndarray:
    """Signed distance of each rectangle (n, 4, 2) to the outside of the axis-aligned bounds."""
    xmin, ymin, xmax, ymax = bounds
    cx, cy = rects[..., 0], rects[..., 1]
    # The rectangle is convex and the bounds axis-aligned: the corners are the extreme points.
    return np.minimum.reduce([cx - xmin, xmax - cx, cy - ymin, ymax - cy]).min(axis=1)


def _polygons(rects: np.ndarray):
    import shapely

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return shapely.polygons(rects)


@dataclass
class Placements:
    """Where the rectangle is placed: step ``idx`` at fraction ``tau``, pose and time; ``step[i]`` the body
    travel between consecutive placements of step i, ``trans[k]`` that between placements k and k + 1
    (0 between the two copies of a row)."""

    idx: np.ndarray
    tau: np.ndarray
    poses: np.ndarray
    times: np.ndarray
    counts: np.ndarray
    step: np.ndarray
    trans: np.ndarray


def placements(local: np.ndarray, mot: Motion | None) -> Placements | float:
    """The placements of the path (rows ``local``), or the number it would need when that is more than
    :data:`MAX_PLACEMENTS` (or not finite)."""
    if mot is None:
        z = np.zeros(0)
        return Placements(
            np.zeros(1, dtype=np.int64),
            np.zeros(1),
            local[:, 1:4].copy(),
            local[:, 0].copy(),
            np.zeros(0, dtype=np.int64),
            z,
            z,
        )
    with np.errstate(over="ignore", invalid="ignore"):
        need = np.maximum(1.0, np.ceil(mot.disp / STEP))
        total = float(need.sum()) + len(need)
    if not math.isfinite(total) or total > MAX_PLACEMENTS:
        return total
    counts = need.astype(np.int64)
    # Placements tau = 0, 1/n, ..., 1 on every step (rows appear twice; harmless).
    idx = np.repeat(np.arange(len(counts)), counts + 1)
    start = np.cumsum(counts + 1) - (counts + 1)
    tau = (np.arange(len(idx)) - np.repeat(start, counts + 1)) / np.repeat(counts, counts + 1)
    poses, times = mot.poses(idx, tau), mot.times(idx, tau)
    poses[start + counts] = local[1:, 1:4]  # land exactly on the rows
    poses[start] = local[:-1, 1:4]
    step = mot.disp / counts
    same = idx[1:] == idx[:-1]
    return Placements(idx, tau, poses, times, counts, step, np.where(same, step[idx[:-1]], 0.0))


class NearObstacles:
    """Exact obstacle distances for placements of one path, looking only at obstacles near it.

    The placements are cut into windows of :data:`WINDOW`.  For a window whose first placement is d from
    its nearest obstacle and whose placements (and the poses between them) are within D body travel of
    that first one, every pose's nearest obstacle is within d + D of it (distance is 1-Lipschitz), hence
    inside the window's envelope grown by d + D: the obstacles meeting that box (``lines_of[w]``; None: all
    of them), joined into one prepared geometry when shapely is asked, give every pose in the window its
    exact distance to all obstacles.  ``trans[k]`` bounds the body travel from placement k to k + 1; a
    window whose numbers are not finite asks the whole set.
    """

    def __init__(
        self, obstacles: ObstacleSet, pl: Placements, vehicle: Vehicle, rep, trans: np.ndarray, margin: float | None
    ) -> None:
        """``margin``: the compiled bounds' (:func:`decided`) when they are used, else None."""
        self.rep, self.obstacles, self.finite = rep, obstacles, True
        self.kernel: Compiled | None = None  # see kernel_of
        n = len(pl.poses)
        self.lines_of: list[np.ndarray | None] = [None]
        self._table: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        if len(obstacles) <= FEW:  # a small map: one window holding every obstacle, nothing to look up
            self._cut(pl, n)
            self._geoms: dict[int, object] = {}
            return
        # One window for the whole path first (obstacles far from it cost nothing); windows of WINDOW
        # placements when that window still holds many obstacles (a grid map's thousands of cells).
        corners = vehicle.corners()
        rmax = float(np.hypot(corners[:, 0], corners[:, 1]).max())
        for size in (n, WINDOW):
            cut = self._cut(pl, size)
            cum = np.concatenate([[0.0], np.cumsum(trans)]) if n > 1 else np.zeros(n)
            d0 = self._first_distance(pl.poses[cut[:-1]], np.diff(cum[cut[:-1]]), vehicle, margin)
            self.lines_of = []
            most = 0
            for w in range(len(cut) - 1):
                a, b = int(cut[w]), int(cut[w + 1])
                travel = float(cum[b - 1] - cum[a]) + (float(trans[a : b - 1].max()) if b - a > 1 else 0.0)
                grow = float(d0[w]) + travel + STEP
                if not math.isfinite(grow):
                    self.lines_of.append(None)
                    continue
                # the rectangles lie within rmax of their rear axles: that envelope grown holds theirs
                hit = obstacles.near_lines(box_of(pl.poses[a:b, :2], grow + rmax))
                self.lines_of.append(hit if len(hit) else None)
                most = max(most, len(hit))
            self.finite = bool(np.isfinite(d0).all())
            if most <= 4 * FEW or size == WINDOW or n <= WINDOW:
                break
        self._geoms = {}

    def _first_distance(
        self, poses: np.ndarray, travel: np.ndarray, vehicle: Vehicle, margin: float | None
    ) -> np.ndarray:
        """At least the distance of each pose's rectangle to the nearest linework: for one pose, the distance
        from a corner of it to the nearest vertex (plus ``margin``: the corner is computed); for several, the
        compiled kernel's value over every segment plus its margin (``travel[k]`` bounds the body travel from
        pose k to k + 1, for its Lipschitz skip); the exact value (shapely) without the kernel."""
        if margin is None:
            d0 = self.obstacles.nearest(_polygons(rectangles(poses, vehicle)))
            self.rep.distance_evaluations += len(d0)
            return d0
        if len(poses) == 1:
            return np.array([self.obstacles.nearest_vertex(rectangles(poses, vehicle)[0, 0]) + margin])
        segs, _ = self.obstacles.segments()
        every = (segs, np.array([0, len(segs)], dtype=np.int64), np.arange(len(segs), dtype=np.int64))
        return (
            Compiled(vehicle, every, (0.0, 0.0, 0.0, 0.0))(poses, travel, np.zeros(len(poses), dtype=np.int64))[0]
            + margin
        )

    def _cut(self, pl: Placements, size: int) -> np.ndarray:
        """Window boundaries (placement indices) for windows of about ``size`` placements, following steps:
        every pose of a step (bisection's too) shares its step's window."""
        n = len(pl.poses)
        if size >= n:  # one window
            self.win_of_step = np.zeros(max(len(pl.counts), 1), dtype=np.int64)
            self.win_of = np.zeros(n, dtype=np.int64)
            return np.array([0, n])
        if len(pl.counts):
            step_first = np.cumsum(pl.counts + 1) - (pl.counts + 1)
            sel = np.searchsorted(step_first, np.arange(0, n, max(size, 1)))
            win_first_step = unique_ints(np.concatenate([[0], sel[sel < len(step_first)]]))
            cut = np.concatenate([step_first[win_first_step], [n]])
            self.win_of_step = np.searchsorted(win_first_step, np.arange(len(pl.counts)), side="right") - 1
        else:
            cut = np.array([0, n])
            self.win_of_step = np.zeros(1, dtype=np.int64)
        self.win_of = np.repeat(np.arange(len(cut) - 1), np.diff(cut))
        return cut

    def _geom(self, w: int):
        """Window ``w``'s near obstacles as one prepared geometry (built when first asked), or None: ask all."""
        if w not in self._geoms:
            import shapely

            lines = self.lines_of[w]
            if lines is None:
                self._geoms[w] = None
            else:
                geom = shapely.geometrycollections(list(self.obstacles.lines[lines]))
                shapely.prepare(geom)
                self._geoms[w] = geom
        return self._geoms[w]

    def table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(segments (m, 4), ``ptr``, ``ids``): window w's segments are ``segments[ids[ptr[w]:ptr[w + 1]]]``
        (a window that asks the whole set: all of them), as the compiled bounds take them."""
        if self._table is not None:
            return self._table
        segs, _ = self.obstacles.segments()
        every = np.arange(len(segs), dtype=np.int64)
        if not self.finite:  # some window's nearest obstacle was not found: every window asks all
            parts = [every] * len(self.lines_of)
        else:
            parts = [every if lines is None else self.obstacles.segment_ids(lines) for lines in self.lines_of]
        ptr = np.concatenate([[0], np.cumsum([len(p) for p in parts])]).astype(np.int64)
        self._table = (segs, ptr, np.concatenate(parts).astype(np.int64))
        return self._table

    def distance(self, rects: np.ndarray, win: np.ndarray) -> np.ndarray:
        """Exact distance of each rectangle (n, 4, 2) in window ``win`` (n,) to the obstacles' linework."""
        import shapely

        out = np.full(len(rects), np.inf)
        if not len(rects):
            return out
        if len(self.lines_of) == 1 and self.lines_of[0] is None:  # one window asking all: the prepared set
            g = np.full(len(rects), self.obstacles.near(None)[0], dtype=object)
        else:
            lookup = np.empty(int(win.max()) + 1, dtype=object)
            for w in unique_ints(win):
                lookup[w] = self._geom(int(w))
            g = lookup[win]
        has = np.array([x is not None for x in g], dtype=bool)
        if has.any():
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                out[has] = shapely.distance(_polygons(rects[has]), g[has])
        if not has.all() or not self.finite:  # a window without near obstacles: ask the whole set
            rest = ~has
            out[rest] = self.obstacles.nearest(_polygons(rects[rest]))
        out[~np.isfinite(out)] = np.nan
        self.rep.distance_evaluations += len(rects)
        return out


def _bound_scale(
    pl: Placements, mot: Motion, vehicle: Vehicle, obstacles: ObstacleSet, bounds
) -> tuple[float, np.ndarray]:
    """(coordinate scale of the problem, per-pair travel bound for the Lipschitz bound)."""
    corners = vehicle.corners()
    rmax = float(np.hypot(corners[:, 0], corners[:, 1]).max())
    with np.errstate(all="ignore"):
        sizes = [float(np.abs(pl.poses[:, :2]).max()), float(np.abs(np.asarray(bounds, dtype=float)).max())]
        if obstacles is not None and len(obstacles):
            sizes.append(obstacles.extent)
        scale = max(sizes) + rmax * (1.0 + float(np.abs(pl.poses[:, 2]).max()))
        # mot.disp bounds the travel of the arc and of the residual separately; the residual's
        # turn also tilts the arc's rotation, by at most rmax * |k s| * |residual heading|.
        extra = np.where(mot.arc, rmax * np.abs(mot.k * mot.s) * np.abs(mot.delta[:, 2]), 0.0)
        lstep = (mot.disp + extra) / pl.counts
    return scale, lstep


def bound_margin(scaled: tuple[float, np.ndarray] | None, n: int) -> float | None:
    """How far (m) the compiled kernel's clearances may be from the exact ones, or None when the kernel is not
    used: not built, a single placement, or numbers a bound cannot rest on (not finite, or beyond
    :data:`BOUND_SCALE_LIMIT` in the local frame).  ``scaled``: :func:`_bound_scale`'s (scale, per-step travel)."""
    from hastar_cli.native import kernels

    if kernels.VERIFY is None or scaled is None or n <= 1:
        return None
    if not (math.isfinite(scaled[0]) and scaled[0] <= BOUND_SCALE_LIMIT and bool(np.isfinite(scaled[1]).all())):
        return None
    return 1e-9 + 1e-12 * scaled[0]


def decided(approx: np.ndarray, margin: float, pair_need: np.ndarray, exact) -> np.ndarray:
    """Clearances from the compiled bounds: exact wherever a bound cannot decide, the kernel's value elsewhere.

    ``approx[k]`` is within ``margin`` of the exact clearance of placement k (:data:`_verify.clearances
    <hastar_cli.native.kernels.VERIFY>`: the same distance in double precision, a few ulps of the
    coordinates off); ``pair_need[k]`` is the bisection threshold of the pair (k, k + 1) (``-inf`` across
    rows); ``exact(sel)`` the exact values of placements ``sel``.  Evaluated exactly: every placement whose
    bound is within ``margin`` of 0 (a contact is found exactly, the first one included), both members of
    every pair whose bounds do not clear ``pair_need`` (the pairs to bisect, with their end values, are
    exactly those of evaluating every placement), and every value that is not finite.  The returned
    ``clear[k]`` is that exact value, else at least ``approx[k] - margin`` (a lower bound), except at the
    placement j of the smallest approximate value: its kernel value ``approx[j]`` (> ``margin``), the minimum
    the sweep reports (and refines), within ``2 margin`` of the least exact clearance of a placement (a
    straight drive along a wall has thousands of placements that tie to rounding: one is reported).  Every
    other value left to the bound is put above ``clear[j]``.
    """
    lower = approx - margin
    finite = np.isfinite(approx)
    ask = ~finite | (lower <= 0.0)
    pair = lower[:-1] + lower[1:] <= pair_need
    ask[:-1] |= pair
    ask[1:] |= pair
    j = int(np.argmin(np.where(finite, approx, np.inf)))
    sel = np.nonzero(ask)[0]
    clear = np.where(finite, lower, np.nan)
    if not ask[j]:
        clear[j] = approx[j]
    if len(sel):
        clear[sel] = exact(sel)
    m = float(clear[j])
    if math.isfinite(m):  # nothing left to the bound is reported below j's value (all of them are > 0 < m)
        low = ~ask & (clear <= m)
        low[j] = False
        clear[low] = np.nextafter(m, math.inf)
    return clear


class Compiled:
    """The compiled kernel (:data:`hastar_cli.native.kernels.VERIFY`) set up for one sweep: the body box,
    the windows' segments, the map bounds.  Its values are approximate (see :func:`decided`)."""

    def __init__(self, vehicle: Vehicle, table: tuple[np.ndarray, np.ndarray, np.ndarray] | None, bounds) -> None:
        """``table``: (segments, ``ptr``, ``ids``) as :meth:`NearObstacles.table` gives them (None: none)."""
        from hastar_cli.native import kernels

        assert kernels.VERIFY is not None
        self.fn = kernels.VERIFY
        corners = vehicle.corners()
        self.box = (
            float(corners[:, 0].min()),
            float(corners[:, 0].max()),
            float(corners[:, 1].min()),
            float(corners[:, 1].max()),
        )
        if table is None:
            self.segs, self.ptr, self.ids = np.zeros((0, 4)), np.zeros(2, dtype=np.int64), np.zeros(0, dtype=np.int64)
        else:
            self.segs, self.ptr, self.ids = table
        self.bounds = tuple(float(b) for b in bounds)

    def __call__(self, poses: np.ndarray, trans: np.ndarray | None, win: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(obstacle distance, map-edge clearance) of each pose; ``trans[k]`` bounds the body travel from pose k
        to k + 1 (None: unrelated poses); ``win[k]`` pose k's window."""
        n = len(poses)
        if trans is None:
            trans = np.full(max(n - 1, 0), np.inf)
        obst, edge = np.empty(n), np.empty(n)
        self.fn.clearances(
            np.ascontiguousarray(poses, dtype=float),
            n,
            np.ascontiguousarray(trans, dtype=float),
            self.box,
            self.segs,
            len(self.segs),
            np.ascontiguousarray(win, dtype=np.int64),
            self.ptr,
            len(self.ptr) - 1,
            self.ids,
            self.bounds,
            obst,
            edge,
        )
        return obst, edge

    def golden(self, searches: list[tuple[bool, np.ndarray, float, float]], mot: Motion, near: NearObstacles | None):
        """:func:`golden`'s searches and answer, made by the kernel with its own values (approximate)."""
        steps = np.array([int(sq[1][0]) for sq in searches], dtype=np.int64)
        q = len(steps)
        m = np.empty((q, 12))
        m[:, 0:3] = mot.p0[steps]
        m[:, 3], m[:, 4] = mot.s[steps], mot.k[steps]
        m[:, 5:8] = mot.delta[steps]
        m[:, 8] = mot.arc[steps]
        m[:, 9:12] = [(float(o), a, b) for o, _, a, b in searches]
        win = near.win_of_step[steps] if near is not None else np.zeros(q, dtype=np.int64)
        out = np.empty((q, 10))
        self.fn.golden(
            m,
            q,
            np.ascontiguousarray(win, dtype=np.int64),
            self.box,
            self.segs,
            len(self.segs),
            self.ptr,
            len(self.ptr) - 1,
            self.ids,
            self.bounds,
            out,
        )
        return [((float(o[0]), (float(o[1]), o[2:5])), (float(o[5]), (float(o[6]), o[7:10]))) for o in out]


def kernel_of(vehicle: Vehicle, near: NearObstacles | None, bounds) -> Compiled:
    """The compiled kernel set up for the sweep's windows (made once per sweep, kept on ``near``)."""
    if near is None:
        return Compiled(vehicle, None, bounds)
    if near.kernel is None:
        near.kernel = Compiled(vehicle, near.table(), bounds)
    return near.kernel


def placement_clearances(
    pl: Placements,
    vehicle: Vehicle,
    near: NearObstacles | None,
    bounds,
    margin: float | None,
    trans: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, bool, float]:
    """(obstacle clearance, signed map-edge clearance per placement, whether the compiled bounds were used, a
    proven lower bound on placement 0's distance to the obstacles' linework (-inf: none)).

    With the compiled kernel (``margin``: :func:`bound_margin`), both are its values taken as bounds, exact
    wherever a bound cannot decide (:func:`decided`).  Without it every placement is evaluated exactly: the
    same verdicts, slower.  ``trans[k]`` the travel bound from placement k to k + 1.
    """
    poses, idx, n = pl.poses, pl.idx, len(pl.poses)
    if margin is not None:
        pair_need = np.where(idx[1:] == idx[:-1], pl.step[idx[:-1]], -np.inf)
        win = near.win_of if near is not None else np.zeros(n, dtype=np.int64)
        r_obst, r_edge = kernel_of(vehicle, near, bounds)(poses, trans, win)
        to_bounds = decided(
            r_edge, margin, pair_need, lambda sel: bounds_clearance(rectangles(poses[sel], vehicle), bounds)
        )
        if near is None:
            return np.full(n, np.inf), to_bounds, True, -math.inf
        to_obst = decided(
            r_obst, margin, pair_need, lambda sel: near.distance(rectangles(poses[sel], vehicle), win[sel])
        )
        if not np.isnan(to_obst).any():
            return to_obst, to_bounds, True, float(r_obst[0] - margin) if math.isfinite(r_obst[0]) else -math.inf
    # Every placement exactly (chunked: bounded memory).
    to_obst = np.full(n, np.inf)
    to_bounds = np.empty(n)
    for lo in range(0, n, CHUNK):
        hi = min(n, lo + CHUNK)
        rects = rectangles(poses[lo:hi], vehicle)
        to_bounds[lo:hi] = bounds_clearance(rects, bounds)
        if near is not None:
            to_obst[lo:hi] = near.distance(rects, near.win_of[lo:hi])
    return to_obst, to_bounds, False, -math.inf


class _Evaluator:
    """Exact clearance of arbitrary poses on the path's steps: to the obstacles or to the map edge."""

    #: how many golden-section iterations one call serves (2^ahead - 1 points per search)
    ahead = 3

    def __init__(self, vehicle: Vehicle, near: NearObstacles | None, bounds) -> None:
        self.vehicle, self.near, self.bounds = vehicle, near, bounds

    def __call__(self, pm: np.ndarray, steps: np.ndarray, obst: np.ndarray) -> np.ndarray:
        """Clearances of poses ``pm`` on ``steps`` (to an obstacle where ``obst``, else to the map edge)."""
        out = np.empty(len(pm))
        for lo in range(0, len(pm), CHUNK):
            rects = rectangles(pm[lo : lo + CHUNK], self.vehicle)
            o = obst[lo : lo + CHUNK]
            part = np.empty(len(rects))
            if o.any():
                assert self.near is not None
                part[o] = self.near.distance(rects[o], self.near.win_of_step[steps[lo : lo + CHUNK][o]])
            if not o.all():
                part[~o] = bounds_clearance(rects[~o], self.bounds)
            out[lo : lo + CHUNK] = part
        return out


def golden(searches: list[tuple[bool, np.ndarray, float, float]], mot: Motion, evaluate: _Evaluator) -> list[tuple]:
    # long: the brackets' state is shared by the nested after/reach/fill helpers that batch the evaluations
    """Golden-section search for the minimum on each (obstacle?, step, tau_a, tau_b), side by side, with exact
    values (without the compiled kernel; with it, ``_verify.golden`` makes the same iterations on its values).

    Each search makes the very evaluations, in the very order, that it
    would make alone (30 iterations after the first two points).  Only the
    distance calls are shared: each call evaluates, for every search, every
    point the next few iterations can ask for (both outcomes of each
    comparison not yet made) -- ``evaluate.ahead`` iterations --, so 30
    iterations take a dozen calls.  Returns
    per search ((tau_c, (clearance, pose)), (tau_d, (clearance, pose))).
    """
    g = (math.sqrt(5.0) - 1.0) / 2.0
    m_ = len(searches)
    cache: list[dict[float, tuple[float, np.ndarray] | None]] = [{} for _ in range(m_)]  # None: placeholder

    def after(a, b, c, d, left: bool):
        """The bracket after one iteration, and the point it evaluates (as the search computes them)."""
        if left:
            b, d = d, c
            c = b - g * (b - a)
            return (a, b, c, d), c
        a, c = c, d
        d = a + g * (b - a)
        return (a, b, c, d), d

    def reach(state: tuple[float, float, float, float], left, depth: int, out: list) -> None:
        for lf in (True, False) if left is None else (left,):
            nxt, t = after(*state, lf)
            out.append(t)
            if depth > 1:
                reach(nxt, None, depth - 1, out)

    step_of = [int(sq[1][0]) for sq in searches]
    obst_of = [bool(sq[0]) for sq in searches]

    def fill(wanted: list[list[float]]) -> None:
        q_, t_ = [], []
        for q in range(m_):
            cq = cache[q]
            for t in wanted[q]:
                if t not in cq:
                    cq[t] = None  # placeholder: each point once
                    q_.append(q)
                    t_.append(t)
        if not q_:
            return
        steps = np.array([step_of[q] for q in q_], dtype=np.int64)
        tq = np.array(t_)
        pm = mot.poses(steps, tq)
        v = evaluate(pm, steps, np.array([obst_of[q] for q in q_], dtype=bool)).tolist()
        for n_, (q, t) in enumerate(zip(q_, t_)):
            cache[q][t] = (v[n_], pm[n_])

    state = []
    for _, _, a, b in searches:
        c, d = b - g * (b - a), a + g * (b - a)
        state.append((a, b, c, d))
    wanted = []
    for q in range(m_):
        w = [state[q][2], state[q][3]]
        reach(state[q], None, 2, w)
        wanted.append(w)
    fill(wanted)

    def value(q: int, t: float) -> tuple[float, np.ndarray]:
        v = cache[q][t]
        assert v is not None  # filled above
        return v

    fc = [value(q, state[q][2]) for q in range(m_)]
    fd = [value(q, state[q][3]) for q in range(m_)]
    done = 0
    while done < 30:
        depth = 2 if done == 0 else min(evaluate.ahead, 30 - done)
        if done:
            wanted = []
            for q in range(m_):
                w = []
                reach(state[q], fc[q][0] < fd[q][0], depth, w)
                wanted.append(w)
            fill(wanted)
        for _ in range(depth):
            for q in range(m_):
                left = fc[q][0] < fd[q][0]
                state[q], t = after(*state[q], left)
                if left:
                    fd[q], fc[q] = fc[q], value(q, t)
                else:
                    fc[q], fd[q] = fd[q], value(q, t)
        done += depth
    return [((state[q][2], fc[q]), (state[q][3], fd[q])) for q in range(m_)]


def _at(t: float, pose, origin) -> str:
    return f"at t = {t:.3f} s (rear axle x = {pose[0] + origin[0]:.3f}, y = {pose[1] + origin[1]:.3f})"


def first_look(clear: np.ndarray, what: str, pl: Placements, mot: Motion | None, origin):
    """A finished (proven clear, failure text, (min clearance, t, pose)), or the index of the minimum."""
    touch = "leaves the map" if what == "map edge" else "touches an obstacle"
    times, poses = pl.times, pl.poses
    if np.isnan(clear).any():
        k = int(np.argmax(np.isnan(clear)))
        return (
            False,
            f"the clearance to the {what} cannot be computed {_at(float(times[k]), poses[k], origin)}",
            (math.nan, float(times[k]), tuple(poses[k])),
        ), None
    j = int(np.argmin(clear))
    best = (float(clear[j]), float(times[j]), tuple(poses[j]))
    if clear[j] <= 0:
        first = int(np.argmax(clear <= 0))
        return (False, f"the vehicle {touch} {_at(float(times[first]), poses[first], origin)}", best), None
    if mot is None:
        return (True, "", best), None
    return None, (j, best)


def bisect(clear: np.ndarray, what: str, best, pl: Placements, mot: Motion, evaluate: _Evaluator, rep, origin):
    """Intervals (k, k+1) within one step whose clearances do not prove them clear
    are bisected, all of them a level at a time."""
    touch = "leaves the map" if what == "map edge" else "touches an obstacle"
    idx, tau = pl.idx, pl.tau
    same = idx[1:] == idx[:-1]
    need = pl.step[idx[:-1]]
    q = np.nonzero(same & (clear[:-1] + clear[1:] <= need))[0]
    si, ta, tb = idx[q], tau[q], tau[q + 1]
    ca, cb, d = clear[q], clear[q + 1], need[q]
    budget = MAX_REFINE
    while len(si):
        if float(d.max()) < MIN_STEP or len(si) > budget:
            w = int(np.argmin(np.minimum(ca, cb)))
            tq = float(mot.times(si[w : w + 1], ta[w : w + 1])[0])
            return (
                False,
                (
                    f"the vehicle grazes the {what} near t = {tq:.3f} s: clearance "
                    f"{min(ca[w], cb[w]):.2e} m cannot be proven positive"
                ),
                best,
            )
        budget -= len(si)
        tm = 0.5 * (ta + tb)
        pm = mot.poses(si, tm)
        cm = evaluate(pm, si, np.full(len(si), what == "obstacle"))
        rep.placements += len(si)
        if np.isnan(cm).any():
            w = int(np.argmax(np.isnan(cm)))
            return (
                False,
                (
                    f"the clearance to the {what} cannot be computed "
                    f"{_at(float(mot.times(si[w : w + 1], tm[w : w + 1])[0]), pm[w], origin)}"
                ),
                best,
            )
        w = int(np.argmin(cm))
        if cm[w] < best[0]:
            best = (float(cm[w]), float(mot.times(si[w : w + 1], tm[w : w + 1])[0]), tuple(pm[w]))
        if cm[w] <= 0:
            return False, f"the vehicle {touch} between placements {_at(best[1], pm[w], origin)}", best
        d = d / 2.0
        left = ca + cm <= d
        right = cm + cb <= d
        si = np.concatenate([si[left], si[right]])
        ta, tb = np.concatenate([ta[left], tm[right]]), np.concatenate([tm[left], tb[right]])
        ca, cb = np.concatenate([ca[left], cm[right]]), np.concatenate([cm[left], cb[right]])
        d = np.concatenate([d[left], d[right]])
    return True, "", best


def _may_start_inside(obstacles: ObstacleSet, rect0: np.ndarray, low0: float, margin: float | None) -> bool:
    """Whether the first placement's rectangle ``rect0`` (1, 4, 2) needs the exact area test (shapely).

    Not when the compiled bounds prove it clear of every linework (``low0 > 0``) and a corner of it lies
    outside every polygon's envelope grown by ``margin``: the computed corner is within a few ulps (far less
    than ``margin``) of the true one, so the true corner is in no area (each lies inside its ring's
    envelope), and a rectangle that meets no linework lies wholly inside an area or wholly outside it.
    """
    return not (margin is not None and low0 > 0.0 and obstacles.outside_areas(rect0[0, 0], margin))


def _exact_near_zero(found: list[tuple], searches: list[tuple], margin: float, evaluate: _Evaluator) -> list[tuple]:
    """The compiled searches' ends, their kernel values kept where they exceed ``margin`` (a clearance known to
    within ``margin``, positive) and evaluated exactly elsewhere (near or at contact, or not finite)."""
    out = []
    for (obst, step, _, _), res in zip(searches, found):
        ends = []
        for t_, (cv, pv) in res:
            if not cv > margin:
                cv = float(evaluate(np.asarray(pv)[None, :], step, np.array([obst]))[0])
            ends.append((t_, (cv, pv)))
        out.append(tuple(ends))
    return out


def sweep(local: np.ndarray, mot: Motion | None, vehicle: Vehicle, obstacles: ObstacleSet, bounds, rep, origin):
    """Results of the sweep: {"map edge": (ok, why, best), "obstacle": (ok, why, best) or None}, or the
    placement count when it is too large (a float)."""
    pl = placements(local, mot)
    if isinstance(pl, float):
        return pl
    has_obst = len(obstacles) > 0
    scaled, trans = None, pl.trans
    if mot is not None:  # the travel bound with the residual's tilt (as the Lipschitz bounds take it)
        with np.errstate(all="ignore"):
            scaled = _bound_scale(pl, mot, vehicle, obstacles, bounds)
            same = pl.idx[1:] == pl.idx[:-1]
            trans = np.where(same, scaled[1][pl.idx[:-1]], 0.0) * (1.0 + 1e-9)
    margin = bound_margin(scaled, len(pl.poses))
    near = NearObstacles(obstacles, pl, vehicle, rep, trans, margin) if has_obst else None
    to_obst, to_bounds, fast, low0 = placement_clearances(pl, vehicle, near, bounds, margin, trans)
    if not fast:
        margin = None
    rep.placements = len(pl.poses)
    if has_obst and _may_start_inside(obstacles, rectangles(pl.poses[:1], vehicle), low0, margin):
        # the first placement inside an obstacle's area touches no linework: contact there
        if obstacles.inside(_polygons(rectangles(pl.poses[:1], vehicle)))[0]:
            to_obst[0] = 0.0
    evaluate = _Evaluator(vehicle, near, bounds)
    whats = [(to_bounds, "map edge")] + ([(to_obst, "obstacle")] if has_obst else [])
    done, pending = {}, {}
    for clear, what in whats:
        done[what], pending[what] = first_look(clear, what, pl, mot, origin)
    searches, owner = [], []
    idx, tau = pl.idx, pl.tau
    for _clear, what in whats:
        if pending[what] is None:
            continue
        j = pending[what][0]
        for lo, hi in ((j - 1, j), (j, j + 1)):  # the continuous minimum near placement j, on its two intervals
            if lo < 0 or hi >= len(idx) or idx[lo] != idx[hi]:
                continue
            searches.append((what == "obstacle", idx[lo : lo + 1], float(tau[lo]), float(tau[hi])))
            owner.append(what)
    assert mot is not None or not searches
    if not searches:
        found = []
    elif margin is not None:  # the compiled searches (the kernel's values), else the interpreted ones (exact)
        assert mot is not None
        found = _exact_near_zero(
            kernel_of(vehicle, near, bounds).golden(searches, mot, near),
            searches,
            margin,
            evaluate,
        )
    else:
        assert mot is not None
        found = golden(searches, mot, evaluate)
    for clear, what in whats:
        if pending[what] is None:
            continue
        assert mot is not None  # a pending search comes from a motion
        best = pending[what][1]
        for (_, i, _, _), who, res in zip(searches, owner, found):
            if who != what:
                continue
            rep.placements += 32
            for t_, (cv, pv) in res:
                if cv < best[0]:
                    best = (cv, float(mot.times(i, np.array([t_]))[0]), tuple(pv))
        done[what] = bisect(clear, what, best, pl, mot, evaluate, rep, origin)
    done.setdefault("obstacle", None)
    return done

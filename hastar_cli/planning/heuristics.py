"""Heuristics and the accumulated cost beyond the paper (``planner.heuristic``, ``reverse_cost``, ...).

The paper orders the queue by J = J_H + K_A N_A (Eq. 10-12) with the
quadratic J_H; that stays the default and is computed exactly as before.

The other heuristics are lengths in metres, so they are combined A*-style
with the cost already paid:

    J = w * h(pose) + g + K_A * N_A

    g = sum over branches of  length * (reverse_cost if reversing else 1)
        + direction_switch_cost * (number of gear changes)

h is ``reeds_shepp`` (the Reeds-Shepp length to the goal at the minimum
turning radius, ignoring obstacles; reverse-only or forward-only curves when
``directions`` is reverse or forward), ``holonomic`` (the 2-D grid distance
from the rear axle to the goal around the obstacles) or ``max`` of the two;
w is ``heuristic_weight`` (1 = A*).  Both are lower bounds of the length still
to drive (the holonomic one up to the grid's octile rounding), and g counts
what was driven, so the search is a true shortest-path search.  K_A N_A keeps
its paper role of telling apart equal-cost partial paths.

With the quadratic heuristic (Eq. 10 mixes m^2 and rad^2, so a length cannot
be added to it) g holds only what the options add: each reverse action costs
K_A * reverse_cost instead of K_A, and every gear change adds
``direction_switch_cost``.  The multiplier and the gear-change cost only act
when ``directions`` is both.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from hastar_cli.planning.occupancy import OccupancyMap


@dataclass(frozen=True)
class CostModel:
    """What a branch adds to g.  ``extra[p]``: a full branch of primitive p; ``direction[p]``: its sign."""

    extra: tuple[float, ...]
    direction: tuple[int, ...]
    switch_cost: float
    n_samples: int

    def child(self, g_parent: float, dir_parent: int, p: int, samples: int) -> float:
        """g of a branch of primitive ``p`` followed for ``samples`` of its samples, from a node with g_parent."""
        g = g_parent + self.extra[p] * (samples / self.n_samples)
        if dir_parent != 0 and dir_parent != self.direction[p]:
            g += self.switch_cost
        return g


def cost_model(spec, primitives, length_cost: bool) -> CostModel | None:
    """The accumulated cost for a planner spec; None when it is the paper's (nothing added)."""
    both = spec.directions == "both"
    rc = spec.reverse_cost if both else 1.0
    sw = spec.direction_switch_cost if both else 0.0
    if not length_cost and rc == 1.0 and sw == 0.0:
        return None
    extra, direction = [], []
    for prim in primitives.primitives:
        rev = prim.speed < 0
        if length_cost:
            e = abs(prim.speed) * spec.duration * (rc if rev else 1.0)
        else:
            e = spec.K_A * (rc - 1.0) if rev else 0.0
        extra.append(float(e))
        direction.append(-1 if rev else 1)
    return CostModel(tuple(extra), tuple(direction), float(sw), primitives.n_samples)


class _Scalar:
    """The search's interface (:class:`~hastar_cli.planning.search.Heuristic`) from the batch call."""

    def value(self, x: float, y: float, psi: float) -> float:
        return float(self(np.array([[x, y, psi]]))[0])  # type: ignore[operator]


class ReedsSheppHeuristic(_Scalar):
    """Reeds-Shepp length (m) from each pose to the goal, obstacles ignored, in the allowed directions."""

    def __init__(self, goal: np.ndarray, radius: float, directions: str):
        from hastar_cli.planning import reeds_shepp

        self._length = reeds_shepp.path_length
        self._solver = reeds_shepp._compiled_solver
        self.goal = np.asarray(goal, dtype=float)
        self.radius = float(radius)
        self.directions = directions

    def __call__(self, poses: np.ndarray) -> np.ndarray:
        poses = np.atleast_2d(poses)
        solver = self._solver()
        if solver is not None:  # path_length's compiled case, called directly (the search calls this per expansion)
            out = solver.lengths(poses, self.goal, self.radius, self.directions)
            if out is not None:
                return out
        return np.atleast_1d(self._length(poses, self.goal, self.radius, self.directions))  # type: ignore[arg-type]


#: The largest ratio of a 16-connected grid path's length to the straight line it follows (1.02749, between
#: the axis, diagonal and knight-move directions); dividing by it makes the grid distance a lower bound of
#: the Euclidean length along the same cells.
GRID16_RATIO = 1.0275


class HolonomicHeuristic(_Scalar):
    """2-D shortest distance (m) from the rear axle to the goal around the obstacles, on a coarse grid.

    A fine cell is blocked when no rear-axle position inside it can be valid: its centre's clearance plus
    the half-diagonal h is at most ``need`` (the clearance any valid pose gives its rear axle).  A coarse cell
    of ``cell`` metres is free when any of its fine cells is, so narrow passages stay open.  Distances run
    over the 16-connected free coarse cells from the goal's cell (the 8 neighbours and the knight moves whose
    two middle cells are free), each move costing its length.  The value at a pose is that distance divided
    by :data:`GRID16_RATIO` minus two coarse diagonals (the pose's and the goal's offsets from their cell
    centres), at least 0, +inf where the goal cannot be reached: a lower bound of the length still to
    drive (``tests/planning/test_heuristic_bound.py`` checks it against exact lattice costs).

    With the compiled kernels the distances are computed lazily, as the search asks for them
    (:class:`~hastar_cli.native._kernels.LengthHeuristic`, see :func:`compile_heuristic`); without, all at
    once with scipy.
    """

    def __init__(self, occ: OccupancyMap, goal: np.ndarray, need: float, cell: float = 0.25, kernels="auto"):
        res = occ.grid.resolution
        k = max(1, int(round(cell / res)))
        self.cell = k * res
        self._lib = _kernels(kernels)
        self._occ, self._k, self._need = occ, k, float(need)
        ny, nx = occ.clearance.shape
        cy, cx = -(-ny // k), -(-nx // k)
        self._gi = (min(max(int(goal[1] // self.cell), 0), cy - 1), min(max(int(goal[0] // self.cell), 0), cx - 1))
        self.source = self._gi[0] * cx + self._gi[1]
        self.scale = 1.0 / GRID16_RATIO
        self.offset = 2.0 * self.cell * math.sqrt(2.0)
        self._shape = (cy, cx)
        self._distance: np.ndarray | None = None

    @functools.cached_property
    def free(self) -> np.ndarray:
        """(cy, cx) bool: the free coarse cells (:func:`coarse_free`), the goal's always.  The compiled heuristic
        tests the cells itself, as its search reaches them (:meth:`grid_args`), and never needs this."""
        free = coarse_free(self._occ, self._k, self._need, self._lib)
        free[self._gi] = True
        return free

    @property
    def distance(self) -> np.ndarray:
        """(cy, cx) m from each coarse cell centre to the goal's, inf where unreachable (all of it, by scipy)."""
        if self._distance is None:
            self._distance = grid16_distances(self.free, self.source, self.cell).reshape(self._shape)
        return self._distance

    def grid_args(self) -> tuple:
        """The ``grid`` argument of the compiled LengthHeuristic: the fine clearance grid and
        :func:`coarse_free`'s rule, which it applies to each coarse cell as its lazy search reaches it."""
        occ = self._occ
        ny, nx = occ.clearance.shape
        cl = np.ascontiguousarray(occ.clearance, dtype=np.float64)
        h, need = float(occ.grid.half_diagonal), self._need
        return (cl, ny, nx, self._k, h, need, float(self.cell), int(self.source), float(self.scale), float(self.offset))

    def __call__(self, poses: np.ndarray) -> np.ndarray:
        poses = np.atleast_2d(poses)
        cy, cx = self._shape
        with np.errstate(invalid="ignore"):
            qx, qy = np.floor(poses[:, 0] / self.cell), np.floor(poses[:, 1] / self.cell)
        ok = (qx >= 0) & (qx < cx) & (qy >= 0) & (qy < cy)
        out = np.full(len(poses), np.inf)
        d = self.distance[qy[ok].astype(np.int64), qx[ok].astype(np.int64)]
        with np.errstate(invalid="ignore"):
            out[ok] = np.where(np.isinf(d), np.inf, np.maximum(d * self.scale - self.offset, 0.0))
        return out


def coarse_free(occ: OccupancyMap, k: int, need: float, lib=None) -> np.ndarray:
    """(ceil(ny / k), ceil(nx / k)) bool: True where some fine cell of the k x k block has clearance + h > need
    (cells past the grid count as blocked).  Compiled (``coarse_free`` in hastar_cli/native/_kernels.c, one
    pass that stops each block at its first such cell) when ``lib`` has it, else numpy; the same values."""
    ny, nx = occ.clearance.shape
    cy, cx = -(-ny // k), -(-nx // k)
    h = occ.grid.half_diagonal
    if lib is not None and hasattr(lib, "coarse_free"):
        out = np.empty((cy, cx), dtype=np.uint8)
        lib.coarse_free(np.ascontiguousarray(occ.clearance, dtype=np.float64), ny, nx, k, float(h), float(need), out)
        return out.view(bool)
    pad = np.zeros((cy * k, cx * k), dtype=bool)
    pad[:ny, :nx] = occ.clearance + h > need
    return np.asarray(pad.reshape(cy, k, cx, k).any(axis=(1, 3)))


#: The 16-connected moves (dx, dy) of :class:`HolonomicHeuristic`, each undirected pair once.
_MOVES16 = ((1, 0), (0, 1), (1, 1), (1, -1), (2, 1), (2, -1), (1, 2), (1, -2))


def grid16_distances(free: np.ndarray, source: int, cell: float) -> np.ndarray:
    """Shortest distances (m, flat) from cell ``source`` over the 16-connected free cells (scipy's Dijkstra)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    cy, cx = free.shape
    idx = np.arange(cy * cx).reshape(cy, cx)
    rows, cols, w = [], [], []
    for dx, dy in _MOVES16:
        src = (_from(cy, dy), _from(cx, dx))
        dst = (_to(cy, dy), _to(cx, dx))
        ok = free[src] & free[dst]
        if abs(dx) == 2 or abs(dy) == 2:  # a knight move: the two cells between its ends must be free
            sx, sy = (1 if dx > 0 else -1), (1 if dy > 0 else -1)
            m1 = (sx if abs(dx) == 2 else 0, 0 if abs(dx) == 2 else sy)
            m2 = (sx if abs(dx) == 2 else dx, dy if abs(dx) == 2 else sy)
            for mx, my in (m1, m2):
                sh = np.zeros_like(free)
                ys, xs = _to(cy, my), _to(cx, mx)
                sh[_from(cy, my), _from(cx, mx)] = free[ys, xs]
                ok &= sh[src]
        rows.append(idx[src][ok])
        cols.append(idx[dst][ok])
        w.append(np.full(int(ok.sum()), cell * math.hypot(dx, dy)))
    graph = coo_matrix((np.concatenate(w), (np.concatenate(rows), np.concatenate(cols))), shape=(cy * cx, cy * cx))
    return dijkstra(graph.tocsr(), directed=False, indices=int(source))


def _kernels(kernels):
    """The kernels module: ``"auto"`` = :data:`hastar_cli.native.kernels.KERNELS` (None when not built)."""
    if isinstance(kernels, str) and kernels == "auto":
        from hastar_cli.native.kernels import KERNELS

        return KERNELS
    return kernels


def _from(n: int, d: int) -> slice:
    """Indices i of an axis of length n with i + d also on it."""
    return slice(max(0, -d), n - max(0, d))


def _to(n: int, d: int) -> slice:
    """The indices i + d for :func:`_from`."""
    return slice(max(0, d), n + min(0, d))


class MaxHeuristic(_Scalar):
    """The larger of several heuristics (each a lower bound, so the maximum is one too)."""

    def __init__(self, *parts):
        self.parts = parts

    def __call__(self, poses: np.ndarray) -> np.ndarray:
        out = self.parts[0](poses)
        for h in self.parts[1:]:
            out = np.maximum(out, h(poses))
        return out


class WeightedHeuristic(_Scalar):
    """w * h (weighted A*: faster, at most w times longer than the best path in the graph)."""

    def __init__(self, h, weight: float):
        self.h = h
        self.weight = float(weight)

    def __call__(self, poses: np.ndarray) -> np.ndarray:
        return self.weight * self.h(poses)


def compile_heuristic(h, kernels="auto"):
    """``h`` as one compiled object (:class:`~hastar_cli.native._kernels.LengthHeuristic`, whose ``value`` the
    search calls per pose) when it is one of the compositions the planner builds (Reeds-Shepp and / or
    holonomic, the holonomic part possibly shifted (:class:`ShiftedHeuristic`), Reeds-Shepp first under Max,
    optionally weighted) and the kernels can give its values
    (Reeds-Shepp: only when :func:`hastar_cli.planning.reeds_shepp._compiled_solver` is in use); otherwise ``h``."""
    lib = _kernels(kernels)
    if h is None or lib is None or not hasattr(lib, "LengthHeuristic"):
        return h
    inner, weight = h, 1.0
    if isinstance(inner, WeightedHeuristic):
        inner, weight = inner.h, inner.weight
    parts = list(inner.parts) if isinstance(inner, MaxHeuristic) else [inner]
    shift: tuple[float, ...] = ()
    if parts and isinstance(parts[-1], ShiftedHeuristic) and isinstance(parts[-1].h, HolonomicHeuristic):
        shift = (parts[-1].d, parts[-1].factor)  # measured ahead of the rear axle: the grid part's shift
        parts[-1] = parts[-1].h
    kinds = [type(p) for p in parts]
    if kinds not in ([ReedsSheppHeuristic], [HolonomicHeuristic], [ReedsSheppHeuristic, HolonomicHeuristic]):
        return h
    rs = grid = None
    for p in parts:
        if isinstance(p, ReedsSheppHeuristic):
            solver = p._solver()
            if solver is None or solver.lib is not lib:
                return h
            which = "rs" if p.directions == "both" else "dubins"
            flip, rep = solver._mode(p.directions, which)
            prog = solver.programs[which]
            g = p.goal
            rs = (float(g[0]), float(g[1]), float(g[2]), float(p.radius), prog, len(prog), flip, rep)
        else:
            grid = p.grid_args() + shift
    return lib.LengthHeuristic(rs, grid, float(weight))


class ShiftedHeuristic(_Scalar):
    """``h`` measured at the point ``d`` metres ahead of the rear axle along the heading, divided by
    sqrt(1 + (d kmax)^2): a lower bound of the rear axle's remaining length when ``h`` lower-bounds that point's.

    That point moves sqrt(1 + (d k)^2) times as fast as the rear axle on an arc of curvature k, so its path is at
    most that factor (at full lock ``kmax``) longer.  For a car whose rear axle sits at its rear bumper (rear
    overhang ~ 0) the rear axle can touch a wall, so a heuristic measured there sees no wall at all; a point a
    half width ahead keeps a half width of clearance (:func:`hastar_cli.planning.planner.holonomic_point`)."""

    def __init__(self, h, d: float, kmax: float):
        self.h = h
        self.d = float(d)
        self.factor = math.sqrt(1.0 + (self.d * float(kmax)) ** 2)

    def __call__(self, poses: np.ndarray) -> np.ndarray:
        poses = np.array(np.atleast_2d(poses), dtype=float)
        poses[:, 0] += self.d * np.cos(poses[:, 2])
        poses[:, 1] += self.d * np.sin(poses[:, 2])
        return self.h(poses) / self.factor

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


class ReedsSheppHeuristic:
    """Reeds-Shepp length (m) from each pose to the goal, obstacles ignored, in the allowed directions."""

    def __init__(self, goal: np.ndarray, radius: float, directions: tuple[int, ...]):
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
        return np.atleast_1d(self._length(poses, self.goal, self.radius, self.directions))


class HolonomicHeuristic:
    """2-D shortest distance (m) from the rear axle to the goal around the obstacles, on a coarse grid.

    Computed once per plan.  A fine cell is blocked when no rear-axle
    position inside it can be valid: its centre's clearance plus the
    half-diagonal h is at most ``need`` (the clearance any valid pose gives
    its rear axle).  A coarse cell of ``cell`` metres is free when any of its
    fine cells is, so narrow passages stay open.  Dijkstra over the 8-connected
    free coarse cells from the goal's cell; the value at a pose is that
    distance minus one coarse diagonal (so the goal's neighbourhood reads 0),
    +inf where the goal cannot be reached.
    """

    def __init__(self, occ: OccupancyMap, goal: np.ndarray, need: float, cell: float = 0.25, kernels="auto"):
        res = occ.grid.resolution
        k = max(1, int(round(cell / res)))
        self.cell = k * res
        ny, nx = occ.clearance.shape
        free_fine = occ.clearance + occ.grid.half_diagonal > need
        cy, cx = -(-ny // k), -(-nx // k)
        pad = np.zeros((cy * k, cx * k), dtype=bool)
        pad[:ny, :nx] = free_fine
        free = pad.reshape(cy, k, cx, k).any(axis=(1, 3))
        gi = (min(int(goal[1] // self.cell), cy - 1), min(int(goal[0] // self.cell), cx - 1))
        free[gi] = True
        idx = np.arange(cy * cx).reshape(cy, cx)
        dist = _grid_distances(free, int(idx[gi]), self.cell * math.hypot(0, 1), self.cell * math.hypot(1, 1), kernels)
        if dist is None:
            from scipy.sparse import coo_matrix
            from scipy.sparse.csgraph import dijkstra

            rows, cols, w = [], [], []
            for dy, dx in ((0, 1), (1, 0), (1, 1), (1, -1)):  # each undirected neighbour pair once
                src = (_from(cy, dy), _from(cx, dx))
                dst = (_to(cy, dy), _to(cx, dx))
                both = free[src] & free[dst]
                rows.append(idx[src][both])
                cols.append(idx[dst][both])
                w.append(np.full(int(both.sum()), self.cell * math.hypot(dx, dy)))
            r = np.concatenate(rows)
            c = np.concatenate(cols)
            ww = np.concatenate(w)
            graph = coo_matrix((ww, (r, c)), shape=(cy * cx, cy * cx)).tocsr()
            dist = dijkstra(graph, directed=False, indices=int(idx[gi]))
        self.distance = dist.reshape(cy, cx)  # m, between coarse cell centres; inf where unreachable
        self._offset = self.cell * math.sqrt(2.0)
        self._shape = (cy, cx)
        self._rows = self.distance.tolist()  # for the per-pose loop of __call__
        lib = _kernels(kernels)
        self._lookup = getattr(lib, "holonomic_lookup", None)
        self._flat = np.ascontiguousarray(self.distance.ravel())

    def __call__(self, poses: np.ndarray) -> np.ndarray:
        poses = np.atleast_2d(poses)
        if self._lookup is not None and poses.dtype == np.float64 and poses.shape[1:] == (3,):
            out = np.empty(len(poses))  # compiled: the same quotient, floor, lookup, difference and clamp
            self._lookup(
                np.ascontiguousarray(poses), len(poses), self.cell, self._offset, self._flat, *self._shape, out
            )
            return out
        if len(poses) <= 32:
            # The search's batches (one expansion's children), per pose on Python floats: the same
            # quotient, floor, lookup, difference and clamp as the array code below.
            cy, cx = self._shape
            cell, off, rows = self.cell, self._offset, self._rows
            out = []
            for x, y in poses[:, :2].tolist():
                qx, qy = x / cell, y / cell
                if not (math.isfinite(qx) and math.isfinite(qy)):  # the array code's int64 cast: off the grid
                    out.append(math.inf)
                    continue
                iy, ix = math.floor(qy), math.floor(qx)
                if 0 <= ix < cx and 0 <= iy < cy:
                    v = rows[iy][ix] - off
                    out.append(v if v > 0.0 else 0.0)  # np.maximum(v, 0.0); v is never NaN
                else:
                    out.append(math.inf)
            return np.array(out, dtype=float)
        iy = np.floor(poses[:, 1] / self.cell).astype(np.int64)
        ix = np.floor(poses[:, 0] / self.cell).astype(np.int64)
        cy, cx = self._shape
        ok = (ix >= 0) & (ix < cx) & (iy >= 0) & (iy < cy)
        out = np.full(len(poses), np.inf)
        out[ok] = np.maximum(self.distance[iy[ok], ix[ok]] - self._offset, 0.0)
        return out


def _kernels(kernels):
    """The kernels module: ``"auto"`` = :data:`hastar_cli.native.kernels.KERNELS` (None when not built)."""
    if isinstance(kernels, str) and kernels == "auto":
        from hastar_cli.native.kernels import KERNELS

        return KERNELS
    return kernels


def _grid_distances(free: np.ndarray, source: int, w_axis: float, w_diag: float, kernels="auto"):
    """Dijkstra distances from ``source`` over the 8-connected free cells (flat, inf where unreachable) by the
    compiled kernel (hastar_cli/native/_kernels.c, grid_dijkstra: scipy's numbers, bit for bit, see there), or None
    when it is not built (the caller then builds the graph for scipy)."""
    kernels = _kernels(kernels)
    if kernels is None or not hasattr(kernels, "grid_dijkstra"):
        return None
    cy, cx = free.shape
    out = np.empty(cy * cx)
    if not kernels.grid_dijkstra(np.ascontiguousarray(free, dtype=np.uint8), cy, cx, source, w_axis, w_diag, out):
        return None
    return out


def _from(n: int, d: int) -> slice:
    """Indices i of an axis of length n with i + d also on it."""
    return slice(max(0, -d), n - max(0, d))


def _to(n: int, d: int) -> slice:
    """The indices i + d for :func:`_from`."""
    return slice(max(0, d), n + min(0, d))


class MaxHeuristic:
    """The larger of several heuristics (each a lower bound, so the maximum is one too)."""

    def __init__(self, *parts):
        self.parts = parts

    def __call__(self, poses: np.ndarray) -> np.ndarray:
        out = self.parts[0](poses)
        for h in self.parts[1:]:
            out = np.maximum(out, h(poses))
        return out


class WeightedHeuristic:
    """w * h (weighted A*: faster, at most w times longer than the best path in the graph)."""

    def __init__(self, h, weight: float):
        self.h = h
        self.weight = float(weight)

    def __call__(self, poses: np.ndarray) -> np.ndarray:
        return self.weight * self.h(poses)


class CompiledHeuristic:
    """The planner's length heuristic in one compiled call (hastar_cli/native/_kernels.c, heuristic_eval), value for
    value: ReedsShepp, Holonomic, Max(ReedsShepp, Holonomic), each optionally weighted (see
    :func:`compile_heuristic`).  ``source`` is the heuristic it stands for."""

    def __init__(self, source, lib, rs, hol, weight):
        self.source = source
        self._eval = lib.heuristic_eval
        self._rs, self._hol, self._weight = rs, hol, weight
        self._keep = (rs, hol)  # the buffers the tuples hold

    def __call__(self, poses: np.ndarray) -> np.ndarray:
        poses = np.ascontiguousarray(np.atleast_2d(poses), dtype=np.float64)
        if poses.shape[1:] != (3,):
            return self.source(poses)
        out = np.empty(len(poses))
        self._eval(poses, len(poses), self._rs, self._hol, self._weight, out)
        return out


def compile_heuristic(h, kernels="auto"):
    """``h`` as one compiled call when it is one of the compositions the planner builds (Reeds-Shepp and / or
    holonomic, Reeds-Shepp first under Max, optionally weighted) and the kernels can give its values
    (Reeds-Shepp: only when :func:`hastar_cli.planning.reeds_shepp._compiled_solver` is in use); otherwise ``h``."""
    lib = _kernels(kernels)
    if h is None or lib is None or not hasattr(lib, "heuristic_eval"):
        return h
    inner, weight = h, None
    if isinstance(inner, WeightedHeuristic):
        inner, weight = inner.h, inner.weight
    parts = list(inner.parts) if isinstance(inner, MaxHeuristic) else [inner]
    kinds = [type(p) for p in parts]
    if kinds not in ([ReedsSheppHeuristic], [HolonomicHeuristic], [ReedsSheppHeuristic, HolonomicHeuristic]):
        return h
    rs = hol = None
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
            cy, cx = p._shape
            hol = (float(p.cell), float(p._offset), p._flat, cy, cx)
    return CompiledHeuristic(h, lib, rs, hol, None if weight is None else float(weight))

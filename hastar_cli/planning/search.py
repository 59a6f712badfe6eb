"""The Hybrid A* search: one loop for the paper's method and every option beyond it (paper, Fig. 3, Table 2).

Pop the partial path with the lowest J; generate one branch per motion primitive from its terminal node;
collision-check each; push the survivors; a node whose branches all collide simply yields to the next best.
The search ends when a branch comes within the goal tolerance at one of its samples (the path ends at that
sample), when the analytic expansion connects a popped node to the goal, or when the queue,
``max_expansions`` or ``time_limit`` runs out (``no_path``).

The parts that differ between configurations are collaborators with small typed interfaces (the way
nav2_smac_planner templates one A* over its node types):

* :class:`BranchChecker` -- per primitive, how many checked poses of its branch are free (the paper's
  centerline check, :class:`~hastar_cli.planning.primitives.CenterlineChecker`, or the rectangle,
  :class:`~hastar_cli.planning.collision.footprint.FootprintChecker`);
* :class:`Heuristic` -- J_H of a pose (Eq. 10, :class:`QuadraticHeuristic`, or a length,
  :mod:`hastar_cli.planning.heuristics`); +inf marks a pose that cannot reach the goal (not queued).  A
  heuristic may also have ``bound(x, y, psi)``: never above ``value``, +inf exactly where it is, cheap (the
  compiled length heuristic's grid part and straight-line distance); a child whose bound already loses to its
  revisit cell's best cost is pruned without the value (the same decision: rounding is monotone);
* :class:`AnalyticExpansion` -- a direct curve from a popped node to the goal, or None
  (:class:`~hastar_cli.planning.analytic.AnalyticExpander`, which also decides when to try);
* the accumulated cost g -- :class:`~hastar_cli.planning.heuristics.CostModel`, data: what a branch of each
  primitive adds, its direction and the gear-change cost (None = the paper's J = J_H + K_A N_A).

J = J_H + K_A * N_A + g.  Queue entries are (J, insertion counter, node id): ties break by insertion
order, so the search is deterministic.  Revisits (as Hybrid A* does): the (x, y, psi) space is cut into
cells of ``xy_cell`` x ``xy_cell`` x ``heading_cell``; a branch whose end falls in a cell already reached at
a cost <= its own is pruned, and a queued node whose cell was since reached more cheaply is skipped when
popped.

Compiled.  This file is written in Cython's pure-Python mode: setup.py compiles it when Cython and a C
compiler are available (C doubles, libm's floor/cos/sin, no boxing in the inner loop); otherwise it is
imported as the Python it is, with the same operations (``hastar_cli.native.backend_name()`` says which).
The arithmetic is IEEE double either way, in the same order; Python's float ``%`` and Cython's (cdivision
off) are the same fmod-based definition.  ``tests/reference_impl.py`` holds a straightforward numpy
version that the tests compare this loop with.
"""

from __future__ import annotations

import gc
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np

try:
    import cython
except ImportError:  # interpreted without Cython installed
    from hastar_cli.native.cython_shim import cython

if cython.compiled:
    from cython.cimports.cpython.exc import PyErr_CheckSignals
    from cython.cimports.hastar_cli.native.length_api import (
        hastar_length_api,
        hastar_length_api_of,
        hastar_length_bound,
        hastar_length_last_curve,
        hastar_length_value,
    )
    from cython.cimports.libc.math import cos, fabs, floor, hypot, sin
else:
    from math import cos, fabs, floor, hypot, sin

    def PyErr_CheckSignals() -> int:
        return 0


if TYPE_CHECKING:
    from hastar_cli.planning.analytic import Shot

QUEUE_EMPTY = "the search queue ran empty: every branch collides or revisits a cell"


@dataclass(frozen=True)
class SearchSettings:
    Q: np.ndarray
    k_a: float
    goal_position_tol: float
    goal_heading_tol: float
    xy_cell: float
    heading_cell: float
    max_expansions: int
    time_limit: float
    #: The accumulated cost g (:class:`~hastar_cli.planning.heuristics.CostModel`); None = the paper's.
    costs: CostTable | None = None
    partial_branches: bool = False  # keep colliding branches up to their last free sample


class CostTable(Protocol):
    """What a branch adds to g: ``extra[p]`` for a full branch of primitive p (a partial one pays its
    share), and ``switch_cost`` when ``direction[p]`` differs from the previous branch's."""

    @property
    def extra(self) -> tuple[float, ...]: ...

    @property
    def direction(self) -> tuple[int, ...]: ...

    @property
    def switch_cost(self) -> float: ...


class BranchChecker(Protocol):
    """The collision check of the branches leaving one pose."""

    def first_hits(self, x: float, y: float, psi: float, c: float, s: float) -> Sequence[int]:
        """Per primitive started at (x, y, psi), c and s = cos, sin(psi): how many of its checked poses are
        free before the first collision (``n_fine`` when the whole branch is free)."""
        ...

    def free_list(self, x: float, y: float, psi: float, c: float, s: float) -> Sequence[int]:
        """The primitives (ascending) whose whole branch is free: ``first_hits``' full ones, possibly found
        faster (a branch may be given up at any colliding pose).  The search asks this far from the goal
        when it keeps no partial branches."""
        ...


class Heuristic(Protocol):
    def value(self, x: float, y: float, psi: float) -> float:
        """J_H of one pose; +inf when the goal cannot be reached from it."""
        ...


class AnalyticExpansion(Protocol):
    def attempt(self, x: float, y: float, psi: float, expansion: int) -> Shot | None:
        """At the ``expansion``-th expansion (from 1), popping the pose (x, y, psi): a collision-free curve to
        the goal (:class:`~hastar_cli.planning.analytic.Shot`) or None (not due, no curve, or it collides)."""
        ...


@cython.cclass
class QuadraticHeuristic:
    """Eq. 10 as the search's heuristic: J_H = e^T Q e, the nonzero terms summed in
    :func:`~hastar_cli.planning.cost.quadratic_rows`' order (so J is the same float as the array code's)."""

    gx: cython.double
    gy: cython.double
    gpsi: cython.double
    n_terms: cython.int
    ti: list
    tj: list
    tq: list

    def __init__(self, goal: np.ndarray, Q: np.ndarray) -> None:
        from hastar_cli.planning.cost import quadratic_terms

        self.gx, self.gy, self.gpsi = float(goal[0]), float(goal[1]), float(goal[2])
        terms = quadratic_terms(Q)
        self.n_terms = len(terms)
        self.ti = [int(t[0]) for t in terms]
        self.tj = [int(t[1]) for t in terms]
        self.tq = [float(t[2]) for t in terms]

    @cython.ccall
    def value(self, x: cython.double, y: cython.double, psi: cython.double) -> cython.double:
        e0: cython.double = x - self.gx
        e1: cython.double = y - self.gy
        e2: cython.double = wrap(psi - self.gpsi)
        acc: cython.double = 0.0
        k: cython.int
        a: cython.double
        b: cython.double
        for k in range(self.n_terms):
            i: cython.int = self.ti[k]
            j: cython.int = self.tj[k]
            a = e0 if i == 0 else (e1 if i == 1 else e2)
            b = e0 if j == 0 else (e1 if j == 1 else e2)
            acc += (a * cython.cast(cython.double, self.tq[k])) * b
        return acc

    def __call__(self, poses: np.ndarray) -> np.ndarray:
        poses = np.atleast_2d(poses)
        return np.array([self.value(float(p[0]), float(p[1]), float(p[2])) for p in poses])


# C doubles when compiled (as Python globals, every use boxed a float and looked the name up: _cell and wrap
# were ~600 instructions a call); the same values interpreted.
TWO_PI = cython.declare(cython.double, 2.0 * math.pi)
PI = cython.declare(cython.double, math.pi)
_INF = cython.declare(cython.double, math.inf)


@cython.cfunc
@cython.inline
def wrap(a: cython.double) -> cython.double:
    """:func:`hastar_cli.geometry.vehicle.wrap_angle` on one float: (-pi, pi], the same bits."""
    w: cython.double = (a + PI) % TWO_PI - PI
    return PI if w == -PI else w


@dataclass
class SearchTree:
    """Every node the search created.  Node 0 is the start; others end a collision-free branch."""

    pose: list = field(default_factory=list)  # terminal node states (x, y, psi)
    parent: list = field(default_factory=list)  # parent node id, -1 for the start
    prim: list = field(default_factory=list)  # primitive index of the branch into the node, -1 for the start
    n_actions: list = field(default_factory=list)  # N_A
    cost: list = field(default_factory=list)  # J
    heuristic: list = field(default_factory=list)  # J_H
    branch: list | BranchRows = field(default_factory=list)  # (S+1, 3) expanded branch trajectory; None for the start

    def branch_array(self) -> np.ndarray:
        """Every node's branch but the start's, as one (n - 1, S + 1, 3) array."""
        if isinstance(self.branch, BranchRows):
            return self.branch.array
        return np.stack(list(self.branch[1:]))

    def path_nodes(self, node: int) -> list[int]:
        """Node ids from the start to ``node``."""
        out = []
        while node >= 0:
            out.append(node)
            node = self.parent[node]
        return out[::-1]


class BranchRows(Sequence):
    """:attr:`SearchTree.branch` over one (n - 1, S + 1, 3) array: item k is row k - 1, item 0 (the start) None.
    (A list of n row views cost the search ~20k instructions per expansion to make.)"""

    def __init__(self, array: np.ndarray) -> None:
        self.array = array

    def __len__(self) -> int:
        return len(self.array) + 1

    def __getitem__(self, k):
        if isinstance(k, slice):
            return [self[i] for i in range(*k.indices(len(self)))]
        k = k + len(self) if k < 0 else k
        if not 0 <= k < len(self):
            raise IndexError(k)
        return None if k == 0 else self.array[k - 1]

    def __setitem__(self, k: int, value: np.ndarray) -> None:
        self.array[k - 1] = value


@dataclass
class SearchOutcome:
    status: str  # "success" | "no_path"
    reason: str
    tree: SearchTree
    goal_node: int  # node whose branch reaches the goal (success) or the best partial node
    goal_sample: int  # sample index in that node's branch where the path ends
    expansions: int
    generated: int
    collision_free: int
    pruned: int
    search_time_s: float
    analytic: Shot | None = (
        None  # the accepted analytic curve (hastar_cli.planning.analytic.Shot), when it ended the search
    )
    branch_samples: dict = field(default_factory=dict)  # node id -> samples used, for partial branches only


@cython.final
@cython.cclass
class _Nodes:
    """The tree as columns (Table 2): terminal pose, parent, primitive, N_A, J, J_H, g, direction, and cos/sin of
    the heading of every expanded node; numpy arrays grown by doubling (C arrays to the compiled loop)."""

    n: cython.Py_ssize_t
    cap: cython.Py_ssize_t
    x: cython.double[::1]
    y: cython.double[::1]
    p: cython.double[::1]
    cost: cython.double[::1]
    heur: cython.double[::1]
    g: cython.double[::1]
    cs: cython.double[::1]
    sn: cython.double[::1]
    parent: cython.longlong[::1]
    prim: cython.longlong[::1]
    na: cython.longlong[::1]
    dirn: cython.longlong[::1]
    curve: cython.double[::1]
    cut: dict
    arrays: list

    def __init__(self) -> None:
        self.n = 0
        self.cap = 0
        self.cut = {}
        self._grow(1024)

    @cython.cfunc
    def _grow(self, cap: cython.Py_ssize_t) -> cython.int:
        n: cython.Py_ssize_t = self.n
        old = self.arrays if self.cap > 0 else None
        new = [np.empty(cap, dtype=np.float64) for _ in range(8)] + [np.empty(cap, dtype=np.int64) for _ in range(4)]
        new.append(np.empty(cap, dtype=np.float64))
        if old is not None:
            for a, b in zip(old, new):
                b[:n] = a[:n]
        self.arrays = new
        self.x, self.y, self.p, self.cost, self.heur, self.g, self.cs, self.sn = new[:8]
        self.parent, self.prim, self.na, self.dirn = new[8:12]
        self.curve = new[12]
        self.cap = cap
        return 0

    @cython.ccall
    def add(
        self,
        x: cython.double,
        y: cython.double,
        p: cython.double,
        parent: cython.Py_ssize_t,
        prim: cython.Py_ssize_t,
        na: cython.Py_ssize_t,
        cost: cython.double,
        heur: cython.double,
        g: cython.double,
        dirn: cython.int,
    ) -> cython.Py_ssize_t:
        n: cython.Py_ssize_t = self.n
        if n == self.cap:
            self._grow(2 * self.cap)
        self.x[n] = x
        self.y[n] = y
        self.p[n] = p
        self.parent[n] = parent
        self.prim[n] = prim
        self.na[n] = na
        self.cost[n] = cost
        self.heur[n] = heur
        self.g[n] = g
        self.dirn[n] = dirn
        self.n = n + 1
        return n

    def column(self, k: int) -> np.ndarray:
        """Column ``k`` of :attr:`arrays` (x, y, p, cost, heur, g, cos, sin, parent, prim, na, dirn, curve), its used
        part (curve: the heuristic's ``last_curve`` at the node, set only when the search uses it)."""
        return self.arrays[k][: self.n]


@cython.final
@cython.cclass
class _Queue:
    """A binary min-heap of (J, insertion counter, node id) in arrays: what heapq does with tuples, without them.
    The counter is unique, so (J, counter) orders the entries totally and the pops are heapq's."""

    n: cython.Py_ssize_t
    cap: cython.Py_ssize_t
    key: cython.double[::1]
    order: cython.longlong[::1]
    node: cython.longlong[::1]
    top_key: cython.double

    def __init__(self) -> None:
        self.n = 0
        self.top_key = 0.0
        self.cap = 1024
        self.key = np.empty(self.cap, dtype=np.float64)
        self.order = np.empty(self.cap, dtype=np.int64)
        self.node = np.empty(self.cap, dtype=np.int64)

    @cython.cfunc
    @cython.inline
    def _less(self, a: cython.Py_ssize_t, j: cython.double, c: cython.longlong) -> cython.bint:
        """Entry a orders before (j, c)."""
        ka: cython.double = self.key[a]
        return ka < j or (ka == j and self.order[a] < c)

    @cython.ccall
    def push(self, j: cython.double, c: cython.longlong, node: cython.longlong) -> cython.int:
        i: cython.Py_ssize_t = self.n
        up: cython.Py_ssize_t
        if i == self.cap:
            self.cap *= 2
            self.key = np.concatenate([self.key, np.empty(i)])
            self.order = np.concatenate([self.order, np.empty(i, dtype=np.int64)])
            self.node = np.concatenate([self.node, np.empty(i, dtype=np.int64)])
        self.n = i + 1
        while i > 0:
            up = (i - 1) >> 1
            if not self._less(up, j, c):
                self.key[i] = self.key[up]
                self.order[i] = self.order[up]
                self.node[i] = self.node[up]
                i = up
            else:
                break
        self.key[i] = j
        self.order[i] = c
        self.node[i] = node
        return 0

    @cython.ccall
    def pop(self) -> cython.longlong:
        """Remove the first entry; its node id (its J stays readable as :attr:`top_key` until the next pop)."""
        top: cython.longlong = self.node[0]
        self.top_key = self.key[0]
        n: cython.Py_ssize_t = self.n - 1
        self.n = n
        if n == 0:
            return top
        j: cython.double = self.key[n]
        c: cython.longlong = self.order[n]
        v: cython.longlong = self.node[n]
        i: cython.Py_ssize_t = 0
        m: cython.Py_ssize_t
        r: cython.Py_ssize_t
        while True:
            m = 2 * i + 1
            if m >= n:
                break
            r = m + 1
            if r < n and self._less(r, self.key[m], self.order[m]):
                m = r
            if self._less(m, j, c):
                self.key[i] = self.key[m]
                self.order[i] = self.order[m]
                self.node[i] = self.node[m]
                i = m
            else:
                break
        self.key[i] = j
        self.order[i] = c
        self.node[i] = v
        return top


@cython.final
@cython.cclass
class _CellCosts:
    """The best J reached so far in each revisit cell (Hybrid A*'s pruning table), keyed by :func:`_cell`'s
    packed int.  Compiled: an open-addressing table of C int64 keys and doubles (linear probing, at most half
    full) -- a Python dict of those ints cost ~1,000 instructions per child (making the int, hashing, the
    lookup); interpreted, and for the tuple keys of poses beyond the packing range: a dict.  Either way
    ``get`` is +inf for a cell never reached, and the answers are the same."""

    keys: cython.longlong[::1]
    vals: cython.double[::1]
    mask: cython.Py_ssize_t
    n: cython.Py_ssize_t
    other: dict
    xy_cell: cython.double
    h_cell: cython.double
    n_heading: cython.longlong

    def __init__(self, xy_cell: float, h_cell: float, n_heading: int) -> None:
        self.xy_cell = xy_cell
        self.h_cell = h_cell
        self.n_heading = n_heading
        self.other = {}
        self.n = 0
        self._alloc(4096)

    @cython.cfunc
    def _alloc(self, cap: cython.Py_ssize_t) -> cython.int:
        self.keys = np.full(cap, -1, dtype=np.int64)
        self.vals = np.empty(cap, dtype=np.float64)
        self.mask = cap - 1
        return 0

    @cython.cfunc
    @cython.inline
    def _slot(self, k: cython.longlong) -> cython.Py_ssize_t:
        """The slot holding packed key k (>= 0), or the empty one where it would go."""
        h: cython.ulonglong = cython.cast(cython.ulonglong, k) * cython.cast(cython.ulonglong, 0x9E3779B97F4A7C15)
        i: cython.Py_ssize_t = cython.cast(cython.Py_ssize_t, h >> 32) & self.mask
        while self.keys[i] != k and self.keys[i] != -1:
            i = (i + 1) & self.mask
        return i

    @cython.ccall
    def get(self, x: cython.double, y: cython.double, psi: cython.double) -> cython.double:
        """The best J of the pose's cell so far; +inf when none."""
        if cython.compiled:
            k: cython.longlong = _packed(x, y, psi, self.xy_cell, self.h_cell, self.n_heading)
            if k >= 0:
                i: cython.Py_ssize_t = self._slot(k)
                return self.vals[i] if self.keys[i] == k else _INF
        return self.other.get(_cell(x, y, psi, self.xy_cell, self.h_cell, self.n_heading), math.inf)

    @cython.ccall
    def put(self, x: cython.double, y: cython.double, psi: cython.double, j: cython.double) -> cython.int:
        """Record J for the pose's cell (replacing what it held)."""
        if cython.compiled:
            k: cython.longlong = _packed(x, y, psi, self.xy_cell, self.h_cell, self.n_heading)
            if k >= 0:
                i: cython.Py_ssize_t = self._slot(k)
                if self.keys[i] == -1:
                    if 2 * (self.n + 1) > self.mask + 1:
                        self._grow()
                        i = self._slot(k)
                    self.keys[i] = k
                    self.n += 1
                self.vals[i] = j
                return 0
        self.other[_cell(x, y, psi, self.xy_cell, self.h_cell, self.n_heading)] = j
        return 0

    @cython.cfunc
    def _grow(self) -> cython.int:
        old_k = self.keys
        old_v = self.vals
        ok: cython.longlong[::1] = old_k
        ov: cython.double[::1] = old_v
        self._alloc(2 * (self.mask + 1))
        i: cython.Py_ssize_t
        t: cython.Py_ssize_t
        for i in range(ok.shape[0]):
            if ok[i] != -1:
                t = self._slot(ok[i])
                self.keys[t] = ok[i]
                self.vals[t] = ov[i]
        return 0


def search(
    start: np.ndarray,
    goal: np.ndarray,
    prims,
    checker: BranchChecker,
    settings: SearchSettings,
    heuristic: Heuristic | None = None,
    analytic: AnalyticExpansion | None = None,
    clock: Callable[[], float] = time.perf_counter,
    progress: Callable[[int], object] | None = None,
) -> SearchOutcome:
    """Run the search in the map's local frame; ``start`` and ``goal`` are (x, y, psi).

    ``prims`` is the :class:`~hastar_cli.planning.primitives.PrimitiveSet` the checker was built for;
    ``heuristic`` defaults to Eq. 10 with ``settings.Q``.  Python's cyclic garbage collector is paused
    meanwhile: the search makes hundreds of thousands of small tuples and lists, none of which can form a
    cycle, and the collector's passes over them were a tenth of a search's time.  ``progress``, when given, is
    called with the expansion count every 1,024 expansions (the CLI's progress line on a terminal).
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        return _search(start, goal, prims, checker, settings, heuristic, analytic, clock, progress)
    finally:
        if enabled:
            gc.enable()


def _search(start, goal, prims, checker, settings, heuristic, analytic, clock, progress) -> SearchOutcome:
    # long: one loop
    """:func:`search`'s loop (its arguments, in its order).  Long because it is the inner loop: compiled,
    its locals are C values, and splitting it further would pass a dozen of them through every call."""
    t0: cython.double = clock()
    if heuristic is None:
        heuristic = QuadraticHeuristic(goal, settings.Q)
    P: cython.Py_ssize_t = len(prims.primitives)
    S: cython.Py_ssize_t = prims.n_samples
    n_sub: cython.Py_ssize_t = prims.n_sub
    n_fine: cython.Py_ssize_t = prims.n_fine
    local = np.ascontiguousarray(np.stack([prim.samples for prim in prims.primitives]), dtype=np.float64)  # (P, S+1, 3)
    samp: cython.double[:, :, ::1] = local
    reach: cython.double = float(np.hypot(local[..., 0], local[..., 1]).max())
    n_heading: cython.longlong = max(1, int(math.ceil(2 * math.pi / settings.heading_cell - 1e-9)))
    xy_cell: cython.double = settings.xy_cell
    h_cell: cython.double = settings.heading_cell
    tol_p2: cython.double = settings.goal_position_tol**2
    tol_h: cython.double = settings.goal_heading_tol
    near: cython.double = reach + settings.goal_position_tol + 1e-6  # farther, no sample can pass the goal test
    k_a: cython.double = settings.k_a
    gx: cython.double = float(goal[0])
    gy: cython.double = float(goal[1])
    gpsi: cython.double = float(goal[2])
    max_exp: cython.longlong = settings.max_expansions
    time_limit: cython.double = settings.time_limit
    partial: cython.bint = settings.partial_branches
    costs = settings.costs
    has_costs: cython.bint = costs is not None
    extra = np.zeros(P) if costs is None else np.asarray(costs.extra, dtype=np.float64)
    extra_v: cython.double[::1] = extra
    direction = np.zeros(P, dtype=np.int64) if costs is None else np.asarray(costs.direction, dtype=np.int64)
    dir_v: cython.longlong[::1] = direction
    switch: cython.double = 0.0 if costs is None else float(costs.switch_cost)

    start = np.asarray(start, dtype=float)
    goal = np.asarray(goal, dtype=float)
    xs: cython.double = float(start[0])
    ys: cython.double = float(start[1])
    ps: cython.double = float(start[2])
    nodes: _Nodes = _Nodes()
    # Eq. 10 called as C when it is the heuristic; a cheap lower bound first, when the heuristic has one (its
    # ``bound(x, y, psi)`` <= value, +inf exactly where value is): a child whose bound already loses to its
    # cell's best cost is pruned as it would be with the value, without computing the value.
    quad: QuadraticHeuristic = heuristic if isinstance(heuristic, QuadraticHeuristic) else None  # type: ignore[assignment]  # (a Cython extension-type variable may be None)
    bound = getattr(heuristic, "bound", None) if quad is None else None
    has_bound: cython.bint = bound is not None
    value = heuristic.value  # bound methods looked up once (a lookup per call was a tenth of a child's cost)
    # Compiled, the compiled length heuristic's value, bound and last_curve are called as C functions when it
    # has them (hastar_cli/native/length_api.h): the same numbers, without a Python float made or parsed per call
    # (those were a tenth of the search's instructions).
    api: cython.pointer[hastar_length_api]
    has_api: cython.bint = False
    if cython.compiled:
        api = cython.NULL
        if quad is None:
            api = hastar_length_api_of(heuristic)
        has_api = api != cython.NULL
    first_hits = checker.first_hits
    free_list = checker.free_list
    # With a Reeds-Shepp length in the heuristic, a child's is at least its parent's less the arc between them
    # (the triangle inequality; ``bound``'s parent term): each node keeps the length its value call computed.
    radius: cython.double = float(getattr(heuristic, "curve_radius", 0.0)) if has_bound else 0.0
    kmax: cython.double = max(abs(float(prim.kappa)) for prim in prims.primitives)
    has_floor: cython.bint = radius > 0.0 and kmax * radius <= 1.0 + 1e-12
    arc = np.array([abs(float(prim.speed)) * prims.time_step for prim in prims.primitives], dtype=np.float64)
    arc_v: cython.double[::1] = arc  # rear-axle arc per path sample, per primitive
    curve_parent: cython.double = -math.inf
    h0: cython.double = heuristic.value(xs, ys, ps)
    nodes.add(xs, ys, ps, -1, -1, 0, h0, h0, 0.0, 0)
    nodes.curve[0] = float(heuristic.last_curve) if has_floor else -math.inf
    best_cost: _CellCosts = _CellCosts(xy_cell, h_cell, n_heading)
    best_cost.put(xs, ys, ps, h0)
    queue: _Queue = _Queue()
    queue.push(h0, 0, 0)
    counter: cython.longlong = 1
    expansions: cython.longlong = 0
    generated: cython.longlong = 0
    collision_free: cython.longlong = 0
    pruned: cython.longlong = 0
    best_partial: cython.Py_ssize_t = 0
    best_err: cython.double = hypot(xs - gx, ys - gy) + fabs(wrap(ps - gpsi))
    reason = QUEUE_EMPTY
    INF: cython.double = math.inf  # (compiled, math.inf is a module attribute lookup at every use)

    def finish(status: str, why: str, goal_node: int, goal_sample: int, goal_branch=None, shot=None):
        tree = _build_tree(start, nodes, local)
        if goal_branch is not None:
            tree.branch[goal_node] = goal_branch
        return SearchOutcome(
            status,
            why,
            tree,
            goal_node,
            goal_sample,
            expansions,
            generated,
            collision_free,
            pruned,
            clock() - t0,
            analytic=shot,
            branch_samples=dict(nodes.cut),
        )

    if (xs - gx) ** 2 + (ys - gy) ** 2 <= tol_p2 and fabs(wrap(ps - gpsi)) <= tol_h:
        return finish("success", "start is within the goal tolerance", 0, 0)

    node: cython.Py_ssize_t
    new: cython.Py_ssize_t
    p: cython.Py_ssize_t
    q: cython.Py_ssize_t
    is_near: cython.bint
    hit: cython.Py_ssize_t
    j: cython.Py_ssize_t
    m: cython.Py_ssize_t
    fh: cython.Py_ssize_t
    na_child: cython.Py_ssize_t
    dir_parent: cython.longlong
    x0: cython.double
    y0: cython.double
    p0: cython.double
    c: cython.double
    s: cython.double
    ex: cython.double
    ey: cython.double
    ep: cython.double
    h: cython.double
    g: cython.double
    g_parent: cython.double
    j_cost: cython.double
    cost: cython.double
    err: cython.double
    lb: cython.double
    c_na: cython.double
    b: cython.double
    while queue.n > 0:
        if expansions >= max_exp:
            reason = f"max_expansions ({settings.max_expansions}) reached"
            break
        if clock() - t0 > time_limit:
            reason = f"time_limit ({settings.time_limit:g} s) reached"
            break
        if (expansions & 1023) == 1023:
            if PyErr_CheckSignals() != 0:
                raise KeyboardInterrupt
            if progress is not None:
                progress(expansions)  # every 1,024 expansions (the caller decides what to show, and when)
        node = queue.pop()
        cost = queue.top_key
        x0 = nodes.x[node]
        y0 = nodes.y[node]
        p0 = nodes.p[node]
        if best_cost.get(x0, y0, p0) < cost:
            continue  # its cell was reached more cheaply since it was queued
        expansions += 1
        if analytic is not None:
            shot = analytic.attempt(x0, y0, p0, expansions)
            if shot is not None:
                return finish("success", "analytic curve reached the goal", node, nodes.cut.get(node, S), shot=shot)
        c = cos(p0)
        s = sin(p0)
        nodes.cs[node] = c
        nodes.sn[node] = s
        is_near = hypot(x0 - gx, y0 - gy) <= near
        full = None  # far from the goal, without partial branches, only the wholly free branches matter
        if is_near or partial:
            first = first_hits(x0, y0, p0, c, s)
        else:
            full = free_list(x0, y0, p0, c, s)
        generated += P
        na_child = nodes.na[node] + 1
        g_parent = nodes.g[node]
        dir_parent = nodes.dirn[node]
        curve_parent = nodes.curve[node]
        if is_near:
            # The goal test: the earliest path sample within tolerance, before the branch's first collision;
            # ties go to the lowest primitive.
            hit = _goal_sample(first, samp, P, S, n_sub, x0, y0, p0, c, s, gx, gy, gpsi, tol_p2, tol_h)
            if hit >= 0:
                p = hit // (S + 1)
                j = hit % (S + 1)
                branch = np.column_stack(
                    [
                        x0 + c * local[p, :, 0] - s * local[p, :, 1],
                        y0 + s * local[p, :, 0] + c * local[p, :, 1],
                        p0 + local[p, :, 2],
                    ]
                )
                ex, ey, ep = float(branch[j, 0]), float(branch[j, 1]), float(branch[j, 2])
                h = quad.value(ex, ey, ep) if quad is not None else value(ex, ey, ep)
                g = _child_cost(has_costs, g_parent, dir_parent, extra_v[p], dir_v[p], switch, j, S)
                new = nodes.add(ex, ey, ep, node, p, na_child, h + k_a * na_child + g, h, g, dir_v[p])
                collision_free += 1
                return finish("success", "goal reached", new, j, goal_branch=branch)
        n_children: cython.Py_ssize_t = len(full) if full is not None else (2 * P if partial else P)
        for q in range(n_children):
            # Full branches first (ascending), then, with partial_branches, the colliding ones that have a free
            # sample, cut at their last free sample.
            if full is not None:
                p = full[q]
                m = S
            elif q < P:
                p = q
                fh = first[p]  # (a C integer: compared as one)
                if fh < n_fine:
                    continue
                m = S
            else:
                p = q - P
                fh = first[p]
                if fh >= n_fine or fh // n_sub < 1:
                    continue
                m = fh // n_sub
            ex = x0 + c * samp[p, m, 0] - s * samp[p, m, 1]
            ey = y0 + s * samp[p, m, 0] + c * samp[p, m, 1]
            ep = p0 + samp[p, m, 2]
            g = _child_cost(has_costs, g_parent, dir_parent, extra_v[p], dir_v[p], switch, m, S)
            c_na = k_a * na_child
            b = best_cost.get(ex, ey, ep)  # the cell's best J so far (looked up once)
            if has_bound:
                if has_api:
                    lb = hastar_length_bound(api, heuristic, ex, ey, ep, curve_parent, arc_v[p] * m, has_floor)
                elif has_floor:
                    lb = bound(ex, ey, ep, curve_parent, arc_v[p] * m)  # type: ignore[misc]  # has_bound: not None
                else:
                    lb = bound(ex, ey, ep)  # type: ignore[misc]
                if lb == INF or b <= lb + c_na + g:
                    pruned += 1  # as the value would (rounding is monotone: lb + c_na + g <= J)
                    continue
            if quad is not None:
                h = quad.value(ex, ey, ep)
            elif has_api:
                h = hastar_length_value(api, heuristic, ex, ey, ep)
            else:
                h = value(ex, ey, ep)
            if h == INF:
                pruned += 1  # the goal cannot be reached from there
                continue
            j_cost = h + c_na + g
            if b <= j_cost:
                pruned += 1
                continue
            best_cost.put(ex, ey, ep, j_cost)
            new = nodes.add(ex, ey, ep, node, p, na_child, j_cost, h, g, dir_v[p])
            if has_floor:
                nodes.curve[new] = hastar_length_last_curve(api, heuristic) if has_api else float(heuristic.last_curve)
            else:
                nodes.curve[new] = -INF
            if m < S:
                nodes.cut[new] = m
            collision_free += 1
            err = hypot(ex - gx, ey - gy) + fabs(wrap(ep - gpsi))
            if err < best_err:
                best_partial = new
                best_err = err
            queue.push(j_cost, counter, new)
            counter += 1
    return finish("no_path", reason, best_partial, nodes.cut.get(best_partial, S) if best_partial else 0)


@cython.cfunc
def _goal_sample(
    first,
    samp: cython.double[:, :, ::1],
    P: cython.Py_ssize_t,
    S: cython.Py_ssize_t,
    n_sub: cython.Py_ssize_t,
    x0: cython.double,
    y0: cython.double,
    p0: cython.double,
    c: cython.double,
    s: cython.double,
    gx: cython.double,
    gy: cython.double,
    gpsi: cython.double,
    tol_p2: cython.double,
    tol_h: cython.double,
) -> cython.Py_ssize_t:
    """The goal test of the branches from (x0, y0, p0): the earliest path sample j (1..S) within tolerance,
    before the branch's first collision (``first[p]`` free checked poses); ties go to the lowest primitive.
    Returns p * (S + 1) + j, or -1 when no sample passes."""
    best_j: cython.Py_ssize_t = S + 1
    best_p: cython.Py_ssize_t = -1
    p: cython.Py_ssize_t
    j: cython.Py_ssize_t
    fh: cython.Py_ssize_t
    bx: cython.double
    by: cython.double
    w: cython.double
    for p in range(P):
        fh = first[p]
        j = 0
        while j < S and j < best_j:
            if (j + 1) * n_sub > fh:
                break
            bx = x0 + c * samp[p, j + 1, 0] - s * samp[p, j + 1, 1]
            by = y0 + s * samp[p, j + 1, 0] + c * samp[p, j + 1, 1]
            w = wrap(p0 + samp[p, j + 1, 2] - gpsi)
            if (bx - gx) * (bx - gx) + (by - gy) * (by - gy) <= tol_p2 and fabs(w) <= tol_h:
                best_j = j
                best_p = p
                break
            j += 1
    return -1 if best_p < 0 else best_p * (S + 1) + best_j + 1


@cython.cfunc
@cython.inline
def _child_cost(
    has_costs: cython.bint,
    g_parent: cython.double,
    dir_parent: cython.longlong,
    extra: cython.double,
    dirn: cython.longlong,
    switch: cython.double,
    samples: cython.Py_ssize_t,
    S: cython.Py_ssize_t,
) -> cython.double:
    """g after a branch followed for ``samples`` of its S samples (0 for the paper's cost)."""
    if not has_costs:
        return 0.0
    g: cython.double = g_parent + extra * (cython.cast(cython.double, samples) / cython.cast(cython.double, S))
    if dir_parent != 0 and dir_parent != dirn:
        g += switch
    return g


@cython.cfunc
@cython.inline
def _packed(
    x: cython.double,
    y: cython.double,
    psi: cython.double,
    xy_cell: cython.double,
    h_cell: cython.double,
    n_heading: cython.longlong,
) -> cython.longlong:
    """The revisit cell of a pose, (ix, iy, heading index) packed in 25 + 25 + 13 bits into one int >= 0 (every
    cell of a map is far inside that range); -1 for a pose beyond it."""
    kh: cython.longlong = _heading_index(psi, h_cell, n_heading)
    fx: cython.double = floor(x / xy_cell)
    fy: cython.double = floor(y / xy_cell)
    if fabs(fx) < 16777216.0 and fabs(fy) < 16777216.0 and n_heading <= 8192:
        kx: cython.longlong = cython.cast(cython.longlong, fx) + 16777216
        ky: cython.longlong = cython.cast(cython.longlong, fy) + 16777216
        return ((kx << 25) | ky) * 8192 + kh
    return -1


@cython.cfunc
def _cell(
    x: cython.double,
    y: cython.double,
    psi: cython.double,
    xy_cell: cython.double,
    h_cell: cython.double,
    n_heading: cython.longlong,
) -> object:
    """:func:`_packed` as a Python key: the int, or the tuple (ix, iy, heading index), which no int equals, for a
    pose beyond the packing range."""
    k: cython.longlong = _packed(x, y, psi, xy_cell, h_cell, n_heading)
    if k >= 0:
        return k
    ix: cython.longlong = cython.cast(cython.longlong, floor(x / xy_cell))
    iy: cython.longlong = cython.cast(cython.longlong, floor(y / xy_cell))
    return (ix, iy, _heading_index(psi, h_cell, n_heading))


@cython.cfunc
@cython.inline
def _heading_index(psi: cython.double, h_cell: cython.double, n_heading: cython.longlong) -> cython.longlong:
    """The heading's revisit cell, 0 .. n_heading - 1."""
    return cython.cast(cython.longlong, floor((psi % TWO_PI) / h_cell)) % n_heading


def _build_tree(start: np.ndarray, nodes: _Nodes, local: np.ndarray) -> SearchTree:
    """The :class:`SearchTree`: node columns, and every branch trajectory rebuilt from its parent's pose and
    primitive (a partial branch stands still after its last sample)."""
    tree = SearchTree()
    n = nodes.n
    poses = np.column_stack([nodes.column(0), nodes.column(1), nodes.column(2)])
    parent = nodes.column(8)
    poses[0] = start
    tree.pose = poses  # type: ignore[assignment]  # rows, as the reference's list of poses
    tree.parent = parent.tolist()
    tree.prim = nodes.column(9).tolist()
    tree.n_actions = nodes.column(10).tolist()
    tree.cost = nodes.column(3).tolist()
    tree.heuristic = nodes.column(4).tolist()
    br = np.empty((max(0, n - 1), local.shape[1], 3))
    _branch_rows(nodes, local, br)
    tree.branch = BranchRows(br)
    return tree


@cython.cfunc
def _branch_rows(nodes: _Nodes, samp: cython.double[:, :, ::1], out: cython.double[:, :, ::1]) -> cython.int:
    """out[k - 1] = node k's branch: its primitive's samples placed at its parent's pose (x + c u - s v,
    y + s u + c v, psi + a), rows past a partial branch's last sample m repeating row m."""
    S1: cython.Py_ssize_t = samp.shape[1]
    k: cython.Py_ssize_t
    j: cython.Py_ssize_t
    jj: cython.Py_ssize_t
    m: cython.Py_ssize_t
    par: cython.Py_ssize_t
    p: cython.Py_ssize_t
    x0: cython.double
    y0: cython.double
    p0: cython.double
    c: cython.double
    s: cython.double
    cut = nodes.cut
    for k in range(1, nodes.n):
        par = nodes.parent[k]
        p = nodes.prim[k]
        x0 = nodes.x[par]
        y0 = nodes.y[par]
        p0 = nodes.p[par]
        c = nodes.cs[par]
        s = nodes.sn[par]
        m = cut.get(k, S1 - 1) if cut else S1 - 1
        for j in range(S1):
            jj = j if j <= m else m
            out[k - 1, j, 0] = x0 + c * samp[p, jj, 0] - s * samp[p, jj, 1]
            out[k - 1, j, 1] = y0 + s * samp[p, jj, 0] + c * samp[p, jj, 1]
            out[k - 1, j, 2] = p0 + samp[p, jj, 2]
    return 0

"""The modified Hybrid A* search (paper, Fig. 3 and Table 2).

Pop the partial path with the lowest J (Eq. 12); generate one branch per
motion primitive from its terminal node; collision-check each against the
inflated map; push the survivors; a node whose branches all collide simply
yields to the next best.  The search ends when a branch comes within the goal
tolerance at one of its samples (the path ends at that sample), or when the
queue, ``max_expansions`` or ``time_limit`` runs out (``no_path``).

Queue entries are (J, insertion counter, node id): ties break by insertion
order, so the search is deterministic.  Table 2's fields are all kept, as
arrays indexed by node id: action sequence = the chain of ``prim`` values up
the ``parent`` links; cost ``cost``; terminal node states ``pose``; expanded
branch trajectory ``branch``; the overall trajectory and input history are
recovered by following ``parent`` (:meth:`SearchTree.path_nodes`).

This is the readable definition; :func:`hastar_cli.planning.planner.plan` runs
:func:`hastar_cli.planning.search_fast.search_fast` (the paper's method) or
:func:`hastar_cli.planning.search_fast.search_beyond_fast` (any option beyond it), the
same loop with the per-expansion overhead taken out, which
``tests/test_search_fast.py`` and ``tests/test_search_beyond_fast.py`` hold to
identical outcomes (tree, counts, path) on random lots.

Revisits (as Hybrid A* does): the (x, y, psi) space is cut into cells of
``xy_cell`` x ``xy_cell`` x ``heading_cell``; a branch whose end falls in a cell
already reached at a cost <= its own is pruned, and a queued node whose cell
was since reached more cheaply is skipped when popped.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field

import numpy as np

from hastar_cli.geometry.vehicle import wrap_angle
from hastar_cli.planning.cost import heuristic_cost
from hastar_cli.planning.primitives import PrimitiveSet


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
    # --- Beyond the paper (hastar_cli.planning.heuristics.CostModel); None = the paper's J = J_H + K_A * N_A.
    costs: object = None
    analytic_interval: int = 1  # try the analytic hook at every N-th expansion
    partial_branches: bool = False  # keep colliding branches up to their last free sample


@dataclass
class SearchTree:
    """Every node the search created.  Node 0 is the start; others end a collision-free branch."""

    pose: list = field(default_factory=list)  # terminal node states (x, y, psi)
    parent: list = field(default_factory=list)  # parent node id, -1 for the start
    prim: list = field(default_factory=list)  # primitive index of the branch into the node, -1 for the start
    n_actions: list = field(default_factory=list)  # N_A
    cost: list = field(default_factory=list)  # J
    heuristic: list = field(default_factory=list)  # J_H
    branch: list = field(default_factory=list)  # (S+1, 3) expanded branch trajectory; None for the start

    def add(self, pose, parent, prim, n_actions, cost, heur, branch) -> int:
        self.pose.append(pose)
        self.parent.append(parent)
        self.prim.append(prim)
        self.n_actions.append(n_actions)
        self.cost.append(cost)
        self.heuristic.append(heur)
        self.branch.append(branch)
        return len(self.pose) - 1

    def path_nodes(self, node: int) -> list[int]:
        """Node ids from the start to ``node``."""
        out = []
        while node >= 0:
            out.append(node)
            node = self.parent[node]
        return out[::-1]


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
    analytic: object = None  # the accepted analytic curve (hastar_cli.planning.analytic.Shot), when it ended the search
    branch_samples: dict = field(default_factory=dict)  # node id -> samples used, for partial branches only


class QuadraticHeuristic:
    """Eq. 10 as the search's heuristic: J_H for many poses at once."""

    def __init__(self, goal: np.ndarray, Q: np.ndarray):
        self.goal = np.asarray(goal, dtype=float)
        self.Q = np.asarray(Q, dtype=float)

    def __call__(self, poses: np.ndarray) -> np.ndarray:
        return np.atleast_1d(heuristic_cost(poses, self.goal, self.Q))


def search(
    start: np.ndarray,
    goal: np.ndarray,
    prims: PrimitiveSet,
    checker,
    settings: SearchSettings,
    heuristic=None,
    clock=time.perf_counter,
    analytic=None,
) -> SearchOutcome:
    """Run the search in the map's local frame; ``start`` and ``goal`` are (x, y, psi).

    ``checker.free_prefix(pose)`` gives, per primitive, the number of checked
    poses free before the first collision (see
    :class:`~hastar_cli.planning.primitives.CenterlineChecker`); ``heuristic(poses)``
    gives J_H for an (n, 3) array (default: Eq. 10 with ``settings.Q``).

    Beyond the paper: ``settings.costs`` (a :class:`~hastar_cli.planning.heuristics.CostModel`)
    adds an accumulated cost g to J (travelled length, reverse multiplier, gear
    changes); ``analytic(pose)`` is tried on the popped node at every
    ``settings.analytic_interval``-th expansion and ends the search when it
    returns a curve to the goal.  A heuristic of +inf marks a node that cannot
    reach the goal: it is not queued.
    """
    t0 = clock()
    if heuristic is None:
        heuristic = QuadraticHeuristic(goal, settings.Q)
    P = len(prims.primitives)
    S = prims.n_samples
    n_sub = prims.n_sub
    local_samples = np.stack([p.samples for p in prims.primitives])  # (P, S+1, 3)
    sx, sy, spsi = local_samples[..., 0], local_samples[..., 1], local_samples[..., 2]
    sample_fine = np.arange(1, S + 1) * n_sub  # checked poses up to and including sample j
    n_heading = max(1, int(math.ceil(2 * math.pi / settings.heading_cell - 1e-9)))
    tol_p2 = settings.goal_position_tol**2
    tol_h = settings.goal_heading_tol
    gx, gy, gpsi = float(goal[0]), float(goal[1]), float(goal[2])

    def cell_key(x: float, y: float, psi: float) -> tuple[int, int, int]:
        h = int(math.floor((psi % (2 * math.pi)) / settings.heading_cell)) % n_heading
        return (int(math.floor(x / settings.xy_cell)), int(math.floor(y / settings.xy_cell)), h)

    tree = SearchTree()
    start = np.asarray(start, dtype=float)
    h0 = float(heuristic(start[None, :])[0])
    root = tree.add(start, -1, -1, 0, h0, h0, None)
    # >>> beyond the paper: accumulated cost g and direction of the last branch, per node id
    costs = settings.costs
    g_node = [0.0]
    dir_node = [0]
    branch_samples: dict[int, int] = {}  # node id -> samples of its branch, for partial branches
    # <<<
    best_cost: dict[tuple[int, int, int], float] = {cell_key(*start): h0}
    heap: list[tuple[float, int, int]] = [(h0, 0, root)]
    counter = 1
    expansions = generated = collision_free = pruned = 0
    best_partial = root
    best_partial_err = _goal_distance(start, goal)
    reason = "the search queue ran empty: every branch collides or revisits a cell"

    # The start pose itself within tolerance: the path is the start alone.
    e0 = start - goal
    if e0[0] ** 2 + e0[1] ** 2 <= tol_p2 and abs(float(wrap_angle(e0[2]))) <= tol_h:
        return SearchOutcome("success", "start is within the goal tolerance", tree, root, 0, 0, 0, 0, 0, clock() - t0)

    while heap:
        if expansions >= settings.max_expansions:
            reason = f"max_expansions ({settings.max_expansions}) reached"
            break
        if clock() - t0 > settings.time_limit:
            reason = f"time_limit ({settings.time_limit:g} s) reached"
            break
        cost, _, node = heapq.heappop(heap)
        pose = tree.pose[node]
        if best_cost.get(cell_key(*pose), math.inf) < cost:
            continue  # its cell was reached more cheaply since it was queued
        expansions += 1
        # >>> beyond the paper: analytic expansion (a direct curve to the goal)
        if analytic is not None and (expansions - 1) % settings.analytic_interval == 0:
            shot = analytic(pose)
            if shot is not None:
                return SearchOutcome(
                    "success",
                    "analytic curve reached the goal",
                    tree,
                    node,
                    branch_samples.get(node, S),
                    expansions,
                    generated,
                    collision_free,
                    pruned,
                    clock() - t0,
                    analytic=shot,
                    branch_samples=branch_samples,
                )
        # <<<
        first_hit = checker.free_prefix(pose)
        generated += P
        x0, y0, p0 = float(pose[0]), float(pose[1]), float(pose[2])
        c, s = math.cos(p0), math.sin(p0)
        # Path samples of every branch in the world frame.
        bx = x0 + c * sx - s * sy
        by = y0 + s * sx + c * sy
        bpsi = p0 + spsi
        # Goal test at the samples reached before any collision.
        dx = bx[:, 1:] - gx
        dy = by[:, 1:] - gy
        dpsi = np.abs(wrap_angle(bpsi[:, 1:] - gpsi))
        ok = sample_fine[None, :] <= first_hit[:, None]
        at_goal = ok & (dx * dx + dy * dy <= tol_p2) & (dpsi <= tol_h)
        n_a = tree.n_actions[node] + 1
        if at_goal.any():
            js = np.where(at_goal.any(axis=1), at_goal.argmax(axis=1), S + 1)
            p = int(np.argmin(js))  # earliest sample; ties go to the first primitive
            j = int(js[p]) + 1
            branch = np.column_stack([bx[p], by[p], bpsi[p]])
            h = float(heuristic(branch[j][None, :])[0])
            g = 0.0 if costs is None else costs.child(g_node[node], dir_node[node], p, j)
            goal_node = tree.add(branch[j].copy(), node, p, n_a, h + settings.k_a * n_a + g, h, branch)
            collision_free += 1
            return SearchOutcome(
                "success",
                "goal reached",
                tree,
                goal_node,
                j,
                expansions,
                generated,
                collision_free,
                pruned,
                clock() - t0,
                branch_samples=branch_samples,
            )
        free = np.nonzero(first_hit >= prims.n_fine)[0]
        # >>> beyond the paper: a colliding branch kept up to its last free sample (partial_branches)
        cut = None
        if settings.partial_branches:
            last_free = first_hit // n_sub
            part = np.nonzero((first_hit < prims.n_fine) & (last_free >= 1))[0]
            cut = np.concatenate([np.full(free.size, S), last_free[part]])
            free = np.concatenate([free, part])
        # <<<
        if free.size == 0:
            continue
        if cut is None:
            ends = np.column_stack([bx[free, -1], by[free, -1], bpsi[free, -1]])
        else:
            ends = np.column_stack([bx[free, cut], by[free, cut], bpsi[free, cut]])
        heur = heuristic(ends)
        for k, p in enumerate(free):
            end = ends[k]
            h = float(heur[k])
            # >>> beyond the paper: g (0.0 for the paper, so J is bit-identical); +inf heuristic = dead end
            m = S if cut is None else int(cut[k])
            g = 0.0 if costs is None else costs.child(g_node[node], dir_node[node], int(p), m)
            if h == math.inf:
                pruned += 1
                continue
            j_cost = h + settings.k_a * n_a + g
            # <<<
            key = cell_key(end[0], end[1], end[2])
            if best_cost.get(key, math.inf) <= j_cost:
                pruned += 1
                continue
            best_cost[key] = j_cost
            branch = np.column_stack([bx[p], by[p], bpsi[p]])
            if m < S:
                branch[m + 1 :] = branch[m]  # a partial branch stands still after its last free sample
            new = tree.add(end.copy(), node, int(p), n_a, j_cost, h, branch)
            if m < S:
                branch_samples[new] = m
            g_node.append(g)
            dir_node.append(0 if costs is None else costs.direction[p])
            collision_free += 1
            err = _goal_distance(end, goal)
            if err < best_partial_err:
                best_partial, best_partial_err = new, err
            heapq.heappush(heap, (j_cost, counter, new))
            counter += 1
    return SearchOutcome(
        "no_path",
        reason,
        tree,
        best_partial,
        branch_samples.get(best_partial, S) if best_partial else 0,
        expansions,
        generated,
        collision_free,
        pruned,
        clock() - t0,
        branch_samples=branch_samples,
    )


def _goal_distance(pose: np.ndarray, goal: np.ndarray) -> float:
    """Closeness used to pick the best partial path: position error plus heading error (rad as m)."""
    return math.hypot(pose[0] - goal[0], pose[1] - goal[1]) + abs(float(wrap_angle(pose[2] - goal[2])))

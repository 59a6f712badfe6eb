"""The paper's search (:func:`hastar_cli.planning.search.search`) with the per-expansion overhead taken out.

Same algorithm, same queue order, same tree, same counts, bit for bit: the
straightforward :func:`~hastar_cli.planning.search.search` stays the definition (and
the one extensions hook into); this loop is what :func:`hastar_cli.planning.planner.plan`
runs for the paper's method, and ``tests/test_search_fast.py`` holds the two
to identical outcomes on random lots.  It covers the paper's configuration
only: Eq. 10 as the heuristic, no analytic curve, no accumulated cost, no
partial branches; for anything else ``planner.plan`` runs
:func:`search_beyond_fast` (end of this file), ``search`` with the same
bookkeeping taken out.  Any
checker works; one without ``free_list`` (the footprint check) gets the
reference's per-expansion ``free_prefix`` call and goal test.

Where the time went, and what changed (see the README's "Performance"):

* The goal test built (P, S) arrays at every expansion.  Every path sample of
  a branch lies within ``reach`` (the longest sample offset of any primitive)
  of the expanded pose, so when the pose is farther than reach + position
  tolerance from the goal no sample can pass; the test is skipped.  Near the
  goal it runs exactly as before.
* Far from the goal only "is the whole branch free" matters
  (:meth:`~hastar_cli.planning.primitives.CenterlineChecker.free_list`).
* J_H, the revisit cell and the best-partial distance of each child are
  computed on Python floats with the same IEEE operations, in the same
  order, as the array code (``cost.quadratic_rows``, ``model.wrap_angle``:
  Python's float ``%`` and numpy's ``np.mod`` are the same fmod-based
  definition).
* The (S+1, 3) branch trajectory of every node is built once at the end, from
  the parent pose and primitive, with the same array expression; nothing is
  allocated per child during the search.
* With the compiled centerline kernel (``hastar_cli/native/_kernels.c``) the loop
  below runs in C (``CenterlineKernel.search``, :func:`_search_compiled`): the
  same operations in the same order, Python's ``%``, ``math.floor`` and heap
  order reproduced exactly (see the C file), so the same tree again.  This
  Python loop is then the documentation of that one, and what runs with the
  numpy checker (``HASTAR_PURE_NUMPY=1``), any other checker or a custom clock.
"""

from __future__ import annotations

import heapq
import math
import time

import numpy as np

from hastar_cli.planning.cost import quadratic_terms
from hastar_cli.planning.primitives import PrimitiveSet
from hastar_cli.planning.search import SearchOutcome, SearchSettings, SearchTree

_TWO_PI = 2.0 * math.pi


def _wrap(a: float) -> float:
    """:func:`hastar_cli.geometry.vehicle.wrap_angle` on one float, bit for bit."""
    w = (a + math.pi) % _TWO_PI - math.pi
    return math.pi if w == -math.pi else w


def _loop_constants(prims: PrimitiveSet, settings: SearchSettings, goal):
    """What both loops below read before their first expansion: table sizes, the primitives' sample
    offsets in the vehicle frame (``local`` (P, S+1, 3) and its columns sx, sy, spsi), the fine index of each path sample,
    ``reach`` (the longest sample offset), the revisit lattice, the goal tolerances, ``near`` (farther
    than this from the goal no sample of any branch can pass the goal test), K_A and the goal."""
    P = len(prims.primitives)
    S = prims.n_samples
    local = np.stack([p.samples for p in prims.primitives])  # (P, S+1, 3)
    sx, sy, spsi = local[..., 0], local[..., 1], local[..., 2]
    reach = float(np.hypot(sx, sy).max())
    n_heading = max(1, int(math.ceil(2 * math.pi / settings.heading_cell - 1e-9)))
    return (
        P,
        S,
        prims.n_sub,
        prims.n_fine,
        local,
        sx,
        sy,
        spsi,
        np.arange(1, S + 1) * prims.n_sub,
        reach,
        n_heading,
        settings.xy_cell,
        settings.heading_cell,
        settings.goal_position_tol**2,
        settings.goal_heading_tol,
        reach + settings.goal_position_tol + 1e-6,
        settings.k_a,
        float(goal[0]),
        float(goal[1]),
        float(goal[2]),
    )


def search_fast(
    start: np.ndarray,
    goal: np.ndarray,
    prims: PrimitiveSet,
    checker,
    settings: SearchSettings,
    clock=time.perf_counter,
) -> SearchOutcome:
    """:func:`hastar_cli.planning.search.search` with the default heuristic (Eq. 10), faster; same outcome."""
    t0 = clock()
    (
        P,
        S,
        n_sub,
        n_fine,
        local,
        sx,
        sy,
        spsi,
        sample_fine,
        reach,
        n_heading,
        xy_cell,
        h_cell,
        tol_p2,
        tol_h,
        near,
        k_a,
        gx,
        gy,
        gpsi,
    ) = _loop_constants(prims, settings, goal)
    ex_, ey_, ep_ = sx[:, -1].tolist(), sy[:, -1].tolist(), spsi[:, -1].tolist()
    terms = quadratic_terms(settings.Q)
    free_list = getattr(checker, "free_list", None)

    def j_h(x: float, y: float, psi: float) -> float:
        e = (x - gx, y - gy, _wrap(psi - gpsi))
        acc = 0.0
        for i, j, q in terms:
            acc += (e[i] * q) * e[j]
        return acc

    def cell_key(x: float, y: float, psi: float) -> tuple[int, int, int]:
        h = int(math.floor((psi % _TWO_PI) / h_cell)) % n_heading
        return (int(math.floor(x / xy_cell)), int(math.floor(y / xy_cell)), h)

    start = np.asarray(start, dtype=float)
    x_s, y_s, p_s = float(start[0]), float(start[1]), float(start[2])
    # Per node id: terminal pose, parent, primitive, N_A, J, J_H (Table 2); the branch is rebuilt at the end.
    nx_, ny_, np_ = [x_s], [y_s], [p_s]
    parent_, prim_, na_ = [-1], [-1], [0]
    h0 = j_h(x_s, y_s, p_s)
    cost_, heur_ = [h0], [h0]
    key_ = [cell_key(x_s, y_s, p_s)]
    best_cost: dict[tuple[int, int, int], float] = {key_[0]: h0}
    heap: list[tuple[float, int, int]] = [(h0, 0, 0)]
    counter = 1
    expansions = generated = collision_free = pruned = 0
    best_partial = 0
    best_partial_err = math.hypot(x_s - gx, y_s - gy) + abs(_wrap(p_s - gpsi))
    reason = _QUEUE_EMPTY

    cos_: dict[int, float] = {}  # cos and sin of the heading of every expanded node (the parents)
    sin_: dict[int, float] = {}

    def finish(status, why, goal_node, goal_sample, goal_branch=None):
        tree = _build_tree(start, nx_, ny_, np_, parent_, prim_, na_, cost_, heur_, sx, sy, spsi, cos_, sin_)
        if goal_branch is not None:
            tree.branch[goal_node] = goal_branch
        return SearchOutcome(
            status, why, tree, goal_node, goal_sample, expansions, generated, collision_free, pruned, clock() - t0
        )

    e0 = start - goal
    if e0[0] ** 2 + e0[1] ** 2 <= tol_p2 and abs(_wrap(float(e0[2]))) <= tol_h:
        return finish("success", "start is within the goal tolerance", 0, 0)

    kernel = getattr(checker, "kernel", None)
    if kernel is not None and clock is time.perf_counter:
        # The same loop in C (hastar_cli/native/_kernels.c, CenterlineKernel.search): same operations, same tree.
        return _search_compiled(
            kernel,
            start,
            (gx, gy, gpsi),
            h0,
            key_[0],
            best_partial_err,
            local,
            terms,
            n_sub,
            n_fine,
            n_heading,
            near,
            settings,
            j_h,
            t0,
        )

    pop, push = heapq.heappop, heapq.heappush
    inf, pi, two_pi, floor, hypot = math.inf, math.pi, _TWO_PI, math.floor, math.hypot
    diagonal = [(i, j) for i, j, _ in terms] == [(0, 0), (1, 1), (2, 2)]
    q0, q1, q2 = (q for _, _, q in terms) if diagonal else (0.0, 0.0, 0.0)
    while heap:
        if expansions >= settings.max_expansions:
            reason = f"max_expansions ({settings.max_expansions}) reached"
            break
        if clock() - t0 > settings.time_limit:
            reason = f"time_limit ({settings.time_limit:g} s) reached"
            break
        cost, _, node = pop(heap)
        if best_cost.get(key_[node], inf) < cost:
            continue  # its cell was reached more cheaply since it was queued
        expansions += 1
        generated += P
        x0, y0, p0 = nx_[node], ny_[node], np_[node]
        c, s = math.cos(p0), math.sin(p0)
        cos_[node], sin_[node] = c, s
        n_a = na_[node] + 1
        pose = (x0, y0, p0)
        if math.hypot(x0 - gx, y0 - gy) <= near or free_list is None:
            # The reference's goal test, unchanged.
            first_hit = checker.free_prefix(pose)
            bx = x0 + c * sx - s * sy
            by = y0 + s * sx + c * sy
            bpsi = p0 + spsi
            dx = bx[:, 1:] - gx
            dy = by[:, 1:] - gy
            dpsi = np.abs(_wrap_array(bpsi[:, 1:] - gpsi))
            ok = sample_fine[None, :] <= first_hit[:, None]
            at_goal = ok & (dx * dx + dy * dy <= tol_p2) & (dpsi <= tol_h)
            if at_goal.any():
                js = np.where(at_goal.any(axis=1), at_goal.argmax(axis=1), S + 1)
                p = int(np.argmin(js))
                j = int(js[p]) + 1
                branch = np.column_stack([bx[p], by[p], bpsi[p]])
                gxj, gyj, gpj = (float(v) for v in branch[j])
                h = j_h(gxj, gyj, gpj)
                nx_.append(gxj), ny_.append(gyj), np_.append(gpj)
                parent_.append(node), prim_.append(p), na_.append(n_a)
                cost_.append(h + k_a * n_a), heur_.append(h)
                collision_free += 1
                return finish("success", "goal reached", len(nx_) - 1, j, branch)
            free = np.flatnonzero(first_hit >= n_fine).tolist()
        else:
            free = free_list(x0, y0, p0, c, s)
        for p in free:
            # Branch end = the reference's bx[p, -1], by[p, -1], bpsi[p, -1].
            ex = x0 + c * ex_[p] - s * ey_[p]
            ey = y0 + s * ex_[p] + c * ey_[p]
            ep = p0 + ep_[p]
            # J_H (Eq. 10) in quadratic_rows' order; wrap_angle inlined.
            dx, dy = ex - gx, ey - gy
            w = (ep - gpsi + pi) % two_pi - pi
            if w == -pi:
                w = pi
            if diagonal:
                h = 0.0 + (dx * q0) * dx
                h += (dy * q1) * dy
                h += (w * q2) * w
            else:
                h = j_h(ex, ey, ep)
            j_cost = h + k_a * n_a
            key = (floor(ex / xy_cell), floor(ey / xy_cell), floor((ep % two_pi) / h_cell) % n_heading)
            if best_cost.get(key, inf) <= j_cost:
                pruned += 1
                continue
            best_cost[key] = j_cost
            new = len(nx_)
            nx_.append(ex), ny_.append(ey), np_.append(ep)
            parent_.append(node), prim_.append(p), na_.append(n_a)
            cost_.append(j_cost), heur_.append(h), key_.append(key)
            collision_free += 1
            err = hypot(dx, dy) + abs(w)  # = the reference's _goal_distance
            if err < best_partial_err:
                best_partial, best_partial_err = new, err
            push(heap, (j_cost, counter, new))
            counter += 1
    return finish("no_path", reason, best_partial, S if best_partial else 0)


_QUEUE_EMPTY = "the search queue ran empty: every branch collides or revisits a cell"


def _search_compiled(
    kernel,
    start,
    goal,
    h0,
    key0,
    best_err0,
    local,
    terms,
    n_sub,
    n_fine,
    n_heading,
    near,
    settings: SearchSettings,
    j_h,
    t0,
) -> SearchOutcome:
    """The loop of :func:`search_fast` run by the compiled kernel (``CenterlineKernel.search``), same outcome.

    The arguments are the values search_fast has set up; the kernel returns the node columns, and the goal
    node and the tree are made here exactly as search_fast makes them.
    """
    S = local.shape[1] - 1
    ends = np.ascontiguousarray(local[:, -1, :], dtype=np.float64)
    term_table = np.array(terms, dtype=np.float64).reshape(-1, 3)
    r = kernel.search(
        tuple(float(v) for v in start),
        goal,
        h0,
        key0,
        best_err0,
        ends.tobytes(),
        np.ascontiguousarray(local, dtype=np.float64).tobytes(),
        term_table.tobytes(),
        S,
        n_sub,
        n_fine,
        settings.k_a,
        settings.goal_position_tol**2,
        settings.goal_heading_tol,
        near,
        settings.xy_cell,
        settings.heading_cell,
        n_heading,
        int(settings.max_expansions),
        float(settings.time_limit),
        t0,
        math.hypot,
    )
    (
        status,
        why,
        goal_node,
        goal_prim,
        goal_sample,
        best_partial,
        expansions,
        generated,
        collision_free,
        pruned,
        *cols,
    ) = r
    f64 = [np.frombuffer(b, dtype=np.float64) for b in cols]
    i64 = [np.frombuffer(b, dtype=np.int64) for b in cols[3:6]]
    nx_, ny_, np_ = f64[0].tolist(), f64[1].tolist(), f64[2].tolist()
    parent_, prim_, na_ = (a.tolist() for a in i64)
    cost_, heur_ = f64[6].tolist(), f64[7].tolist()
    cosv, sinv = f64[8].tolist(), f64[9].tolist()
    sx, sy, spsi = local[..., 0], local[..., 1], local[..., 2]
    clock = time.perf_counter
    if status == 1:
        # The goal node, as search_fast appends it.
        node, p, j = goal_node, goal_prim, goal_sample
        x0, y0, p0 = nx_[node], ny_[node], np_[node]
        c, s = cosv[node], sinv[node]
        bx = x0 + c * sx[p] - s * sy[p]
        by = y0 + s * sx[p] + c * sy[p]
        bpsi = p0 + spsi[p]
        branch = np.column_stack([bx, by, bpsi])
        gxj, gyj, gpj = (float(val) for val in branch[j])
        h = j_h(gxj, gyj, gpj)
        n_a = na_[node] + 1
        nx_.append(gxj), ny_.append(gyj), np_.append(gpj)
        parent_.append(node), prim_.append(p), na_.append(n_a)
        cost_.append(h + settings.k_a * n_a), heur_.append(h)
        collision_free += 1
        tree = _build_tree(start, nx_, ny_, np_, parent_, prim_, na_, cost_, heur_, sx, sy, spsi, cosv, sinv)
        tree.branch[-1] = branch
        return SearchOutcome(
            "success",
            "goal reached",
            tree,
            len(nx_) - 1,
            j,
            expansions,
            generated,
            collision_free,
            pruned,
            clock() - t0,
        )
    if why == 1:
        reason = f"max_expansions ({settings.max_expansions}) reached"
    elif why == 2:
        reason = f"time_limit ({settings.time_limit:g} s) reached"
    else:
        reason = _QUEUE_EMPTY
    tree = _build_tree(start, nx_, ny_, np_, parent_, prim_, na_, cost_, heur_, sx, sy, spsi, cosv, sinv)
    return SearchOutcome(
        "no_path",
        reason,
        tree,
        best_partial,
        S if best_partial else 0,
        expansions,
        generated,
        collision_free,
        pruned,
        clock() - t0,
    )


def _wrap_array(a: np.ndarray) -> np.ndarray:
    w = np.mod(a + math.pi, 2.0 * math.pi) - math.pi
    return np.where(w == -math.pi, math.pi, w)


def _build_tree(start, nx_, ny_, np_, parent_, prim_, na_, cost_, heur_, sx, sy, spsi, cos_, sin_) -> SearchTree:
    """The :class:`SearchTree` the reference search would have built, branches included.

    ``cos_``/``sin_`` hold math.cos/sin of every parent's heading, as the search computed them.
    """
    tree = SearchTree()
    n = len(nx_)
    poses = np.column_stack([nx_, ny_, np_])
    tree.pose = [start] + list(poses[1:])
    tree.parent = list(parent_)
    tree.prim = list(prim_)
    tree.n_actions = list(na_)
    tree.cost = list(cost_)
    tree.heuristic = list(heur_)
    tree.branch = [None] * n
    if n > 1:
        par = np.array(parent_[1:])
        pr = np.array(prim_[1:])
        px0, py0, pp0 = poses[par, 0:1], poses[par, 1:2], poses[par, 2:3]
        c = np.array([cos_[q] for q in parent_[1:]])[:, None]
        s = np.array([sin_[q] for q in parent_[1:]])[:, None]
        bx = px0 + c * sx[pr] - s * sy[pr]
        by = py0 + s * sx[pr] + c * sy[pr]
        bpsi = pp0 + spsi[pr]
        br = np.stack([bx, by, bpsi], axis=2)  # (n-1, S+1, 3)
        tree.branch[1:] = list(br)
    return tree


def search_beyond_fast(
    start: np.ndarray,
    goal: np.ndarray,
    prims: PrimitiveSet,
    checker,
    settings: SearchSettings,
    heuristic=None,
    clock=time.perf_counter,
    analytic=None,
) -> SearchOutcome:
    """:func:`hastar_cli.planning.search.search` with every option beyond the paper, faster; the same outcome.

    The options (a length heuristic, the accumulated cost g, analytic expansion, partial branches) are
    :func:`~hastar_cli.planning.search.search`'s, called the same way: ``checker.free_prefix`` once per expansion,
    ``heuristic`` once per expansion on the same (n, 3) array of branch ends (same rows, same order),
    ``analytic`` on the same poses.  What changes is the bookkeeping around them, on Python floats with
    the reference's IEEE operations in the same order:

    * branch ends x0 + c*sx - s*sy, y0 + s*sx + c*sy, p0 + spsi per child instead of (P, S+1) arrays;
    * the revisit cell (``math.floor`` of the same quotients; Python's float ``%`` is numpy's),
      J = h + K_A N_A + g, and the best-partial distance (``_wrap`` is ``wrap_angle`` bit for bit);
    * the goal test is skipped when the expanded pose is farther than reach + tolerance from the goal
      (no sample of any branch can pass it then, see :func:`search_fast`); near the goal it runs as the
      reference's, on the reference's arrays;
    * the (S+1, 3) branch trajectories (partial ones standing still after their last sample) are built
      once at the end, with the reference's array expression.

    ``tests/test_search_fast.py`` holds it to :func:`~hastar_cli.planning.search.search`'s tree, counts and
    outcome on random lots with every option.
    """
    from hastar_cli.planning.search import QuadraticHeuristic

    t0 = clock()
    if heuristic is None:
        heuristic = QuadraticHeuristic(goal, settings.Q)
    (
        P,
        S,
        n_sub,
        n_fine,
        local,
        sx,
        sy,
        spsi,
        sample_fine,
        reach,
        n_heading,
        xy_cell,
        h_cell,
        tol_p2,
        tol_h,
        near,
        k_a,
        gx,
        gy,
        gpsi,
    ) = _loop_constants(prims, settings, goal)
    sxl, syl, spl = sx.tolist(), sy.tolist(), spsi.tolist()
    goal = np.asarray(goal, dtype=float)
    costs = settings.costs
    partial = settings.partial_branches
    interval = settings.analytic_interval
    floor, hypot, inf, two_pi = math.floor, math.hypot, math.inf, _TWO_PI

    def cell_key(x: float, y: float, psi: float) -> tuple[int, int, int]:
        return (floor(x / xy_cell), floor(y / xy_cell), floor((psi % two_pi) / h_cell) % n_heading)

    start = np.asarray(start, dtype=float)
    x_s, y_s, p_s = float(start[0]), float(start[1]), float(start[2])
    h0 = float(heuristic(start[None, :])[0])
    # Per node id (Table 2): terminal pose, parent, primitive, N_A, J, J_H; g and the last direction.
    nx_, ny_, np_ = [x_s], [y_s], [p_s]
    parent_, prim_, na_, cost_, heur_ = [-1], [-1], [0], [h0], [h0]
    g_node, dir_node = [0.0], [0]
    branch_samples: dict[int, int] = {}
    cos_: dict[int, float] = {}  # math.cos/sin of the heading of every expanded node (the parents)
    sin_: dict[int, float] = {}
    best_cost: dict[tuple[int, int, int], float] = {cell_key(x_s, y_s, p_s): h0}
    heap: list[tuple[float, int, int]] = [(h0, 0, 0)]
    counter = 1
    expansions = generated = collision_free = pruned = 0
    best_partial = 0
    best_partial_err = hypot(x_s - gx, y_s - gy) + abs(_wrap(p_s - gpsi))
    reason = _QUEUE_EMPTY

    def finish(status, why, goal_node, goal_sample, goal_branch=None, shot=None):
        tree = _build_tree(start, nx_, ny_, np_, parent_, prim_, na_, cost_, heur_, sx, sy, spsi, cos_, sin_)
        for n, m in branch_samples.items():
            tree.branch[n][m + 1 :] = tree.branch[n][m]  # a partial branch stands still after its last sample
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
            branch_samples=branch_samples,
        )

    e0 = start - goal
    if e0[0] ** 2 + e0[1] ** 2 <= tol_p2 and abs(_wrap(float(e0[2]))) <= tol_h:
        return finish("success", "start is within the goal tolerance", 0, 0)

    pop, push = heapq.heappop, heapq.heappush
    while heap:
        if expansions >= settings.max_expansions:
            reason = f"max_expansions ({settings.max_expansions}) reached"
            break
        if clock() - t0 > settings.time_limit:
            reason = f"time_limit ({settings.time_limit:g} s) reached"
            break
        cost, _, node = pop(heap)
        x0, y0, p0 = nx_[node], ny_[node], np_[node]
        if best_cost.get(cell_key(x0, y0, p0), inf) < cost:
            continue  # its cell was reached more cheaply since it was queued
        expansions += 1
        pose = start if node == 0 else np.array([x0, y0, p0])
        if analytic is not None and (expansions - 1) % interval == 0:
            shot = analytic(pose)
            if shot is not None:
                return finish(
                    "success", "analytic curve reached the goal", node, branch_samples.get(node, S), shot=shot
                )
        first_hit = checker.free_prefix(pose)
        generated += P
        c, s = math.cos(p0), math.sin(p0)
        cos_[node], sin_[node] = c, s
        n_a = na_[node] + 1
        if hypot(x0 - gx, y0 - gy) <= near:
            # The reference's goal test, unchanged.
            bx = x0 + c * sx - s * sy
            by = y0 + s * sx + c * sy
            bpsi = p0 + spsi
            dx = bx[:, 1:] - gx
            dy = by[:, 1:] - gy
            dpsi = np.abs(_wrap_array(bpsi[:, 1:] - gpsi))
            ok = sample_fine[None, :] <= np.asarray(first_hit)[:, None]
            at_goal = ok & (dx * dx + dy * dy <= tol_p2) & (dpsi <= tol_h)
            if at_goal.any():
                js = np.where(at_goal.any(axis=1), at_goal.argmax(axis=1), S + 1)
                p = int(np.argmin(js))  # earliest sample; ties go to the first primitive
                j = int(js[p]) + 1
                branch = np.column_stack([bx[p], by[p], bpsi[p]])
                h = float(heuristic(branch[j][None, :])[0])
                g = 0.0 if costs is None else costs.child(g_node[node], dir_node[node], p, j)
                gxj, gyj, gpj = (float(v) for v in branch[j])
                nx_.append(gxj), ny_.append(gyj), np_.append(gpj)
                parent_.append(node), prim_.append(p), na_.append(n_a)
                cost_.append(h + k_a * n_a + g), heur_.append(h)
                collision_free += 1
                return finish("success", "goal reached", len(nx_) - 1, j, goal_branch=branch)
        fh = [int(v) for v in first_hit]
        free = [p for p in range(P) if fh[p] >= n_fine]
        cut = [S] * len(free)
        if partial:  # a colliding branch kept up to its last free sample
            for p in range(P):
                if fh[p] < n_fine and fh[p] // n_sub >= 1:
                    free.append(p)
                    cut.append(fh[p] // n_sub)
        if not free:
            continue
        ends = []
        for p, m in zip(free, cut):
            a, b = sxl[p][m], syl[p][m]
            ends.append((x0 + c * a - s * b, y0 + s * a + c * b, p0 + spl[p][m]))
        heur = heuristic(np.array(ends)).tolist()
        for p, m, (ex, ey, ep), h in zip(free, cut, ends, heur):
            g = 0.0 if costs is None else costs.child(g_node[node], dir_node[node], p, m)
            if h == inf:
                pruned += 1
                continue
            j_cost = h + k_a * n_a + g
            key = cell_key(ex, ey, ep)
            if best_cost.get(key, inf) <= j_cost:
                pruned += 1
                continue
            best_cost[key] = j_cost
            new = len(nx_)
            nx_.append(ex), ny_.append(ey), np_.append(ep)
            parent_.append(node), prim_.append(p), na_.append(n_a)
            cost_.append(j_cost), heur_.append(h)
            if m < S:
                branch_samples[new] = m
            g_node.append(g)
            dir_node.append(0 if costs is None else costs.direction[p])
            collision_free += 1
            err = hypot(ex - gx, ey - gy) + abs(_wrap(ep - gpsi))  # = the reference's _goal_distance
            if err < best_partial_err:
                best_partial, best_partial_err = new, err
            push(heap, (j_cost, counter, new))
            counter += 1
    return finish("no_path", reason, best_partial, branch_samples.get(best_partial, S) if best_partial else 0)

"""The straightforward implementations the fast ones must match.

Copied verbatim (modulo names) from the code as it was before the speed work,
so that tests can compare the optimised map builder, collision checker and
search loop against them on random inputs.  :func:`reference_search` is the
Hybrid A* loop as it was written before the compiled core
(:func:`hastar_cli.planning.search.search`): numpy arrays per expansion, the
same collaborators (checker, heuristic, analytic expansion, cost model).
"""

from __future__ import annotations

import heapq
import math
import time

import numpy as np

from hastar_cli.geometry.distance import point_polygon_distance
from hastar_cli.geometry.vehicle import wrap_angle


def reference_clearance(grid, polygons, inflation_radius):
    """(clearance, original, inflated) exactly as build_occupancy computed them before the speed work."""
    h = grid.half_diagonal
    res = grid.resolution
    cap = inflation_radius + h + res
    cx = grid.centers_x()
    cy = grid.centers_y()
    dx = np.minimum(cx, grid.width - cx)
    dy = np.minimum(cy, grid.height - cy)
    clearance = np.minimum(dy[:, None], dx[None, :]).astype(np.float64)
    np.minimum(clearance, cap, out=clearance)
    for poly in polygons:
        lo = poly.min(axis=0) - cap
        hi = poly.max(axis=0) + cap
        ix0 = max(0, int(math.floor(lo[0] / res)))
        ix1 = min(grid.nx, int(math.ceil(hi[0] / res)) + 1)
        iy0 = max(0, int(math.floor(lo[1] / res)))
        iy1 = min(grid.ny, int(math.ceil(hi[1] / res)) + 1)
        if ix0 >= ix1 or iy0 >= iy1:
            continue
        gx, gy = np.meshgrid(cx[ix0:ix1], cy[iy0:iy1])
        pts = np.column_stack([gx.ravel(), gy.ravel()])
        d = point_polygon_distance(pts, poly).reshape(gx.shape)
        window = clearance[iy0:iy1, ix0:ix1]
        np.minimum(window, d, out=window)
    eps = 1e-9  # the thresholds as build_occupancy defines them (widened by a few ulps)
    return (
        clearance,
        clearance <= h * (1 + eps) + eps * res,
        clearance <= (inflation_radius + h) * (1 + eps) + eps * res,
    )


def reference_free_prefix(inflated, resolution, all_points, shape, pose):
    """The dense centerline check: every sample's cell looked up, off-grid = occupied."""
    flat = inflated.ravel()
    ny, nx = inflated.shape
    inv_res = 1.0 / resolution
    lx = all_points[:, 0].copy()
    ly = all_points[:, 1].copy()
    x0, y0, p0 = float(pose[0]), float(pose[1]), float(pose[2])
    c, s = math.cos(p0), math.sin(p0)
    wx = x0 + c * lx - s * ly
    wy = y0 + s * lx + c * ly
    ix = np.floor(wx * inv_res).astype(np.int64)
    iy = np.floor(wy * inv_res).astype(np.int64)
    off = (ix < 0) | (ix >= nx) | (iy < 0) | (iy >= ny)
    idx = np.where(off, 0, iy * nx + ix)
    hit = (flat[idx] | off).reshape(shape).any(axis=2)
    return np.where(hit.any(axis=1), hit.argmax(axis=1), shape[1])


def backend_params():
    """pytest params for the two implementations: numpy, and the compiled kernels when built."""
    import pytest

    from hastar_cli.native.kernels import KERNELS

    return [
        pytest.param(None, id="numpy"),
        pytest.param(
            KERNELS,
            id="compiled",
            marks=pytest.mark.skipif(KERNELS is None, reason="hastar_cli.native._kernels not built"),
        ),
    ]


# ---------------------------------------------------------------- exact path verification
# hastar_cli.verify's sweep in its slow form: every placement's distance to every obstacle, area and
# linework each on its own (no window, no bound, no first-placement-only area test), one golden-section
# evaluation per call.  It shares only the motion reconstruction and the obstacle geometries
# (ObstacleSet.lines / .areas) with the fast form.

import shapely  # noqa: E402

from hastar_cli.geometry.vehicle import Vehicle  # noqa: E402
from hastar_cli.verify.path import _num  # noqa: E402
from hastar_cli.verify.report import Check, VerificationReport  # noqa: E402
from hastar_cli.verify.sweep import MAX_PLACEMENTS, MAX_REFINE, MIN_STEP, STEP, bounds_clearance, rectangles  # noqa: E402


def _clearances(poses, vehicle, geoms, bounds):
    rects = rectangles(poses, vehicle)
    to_bounds = bounds_clearance(rects, bounds)
    if geoms is None:
        return np.full(len(poses), np.inf), to_bounds
    with np.errstate(all="ignore"):
        polys = shapely.polygons(rects)
        d = shapely.distance(polys[:, None], geoms[None, :]).min(axis=1)
    return d, to_bounds


def reference_swept_checks(local, mot, vehicle: Vehicle, obstacles, bounds, rep: VerificationReport, origin):
    """The ``bounds`` and ``collision`` checks over the continuous motion, every placement exactly."""
    if len(local) == 1:
        idx, tau = np.zeros(1, dtype=np.int64), np.zeros(1)
        poses, times = local[:, 1:4].copy(), local[:, 0].copy()
        step = np.zeros(0)
    else:
        with np.errstate(over="ignore", invalid="ignore"):
            need = np.maximum(1.0, np.ceil(mot.disp / STEP))
            total_f = float(need.sum()) + len(need)
        if not math.isfinite(total_f) or total_f > MAX_PLACEMENTS:
            shown = f"{total_f:.3g}" if math.isfinite(total_f) else "unboundedly many"
            msg = (
                f"the path needs {shown} placements at {STEP * 1000:g} mm (more than {MAX_PLACEMENTS:,}); not verified"
            )
            x, y = local[:, 1], local[:, 2]
            out = np.nonzero((x < bounds[0]) | (x > bounds[2]) | (y < bounds[1]) | (y > bounds[3]))[0]
            if len(out):  # the rear axle itself is off the map: no need to look between rows
                j = int(out[0])
                return (
                    Check(
                        "bounds",
                        False,
                        f"the vehicle leaves the map: row {j} (rear axle x = "
                        f"{_num(x[j] + origin[0])}, y = {_num(y[j] + origin[1])}) is outside it",
                    ),
                    Check("collision", False, msg),
                )
            return Check("bounds", False, msg), Check("collision", False, msg)
        counts = need.astype(np.int64)
        # Placements tau = 0, 1/n, ..., 1 on every step (rows appear twice; harmless).
        idx = np.repeat(np.arange(len(counts)), counts + 1)
        start = np.cumsum(counts + 1) - (counts + 1)
        tau = (np.arange(len(idx)) - np.repeat(start, counts + 1)) / np.repeat(counts, counts + 1)
        poses, times = mot.poses(idx, tau), mot.times(idx, tau)
        last = start + counts
        poses[last] = local[1:, 1:4]  # land exactly on the rows
        poses[start] = local[:-1, 1:4]
        step = mot.disp / counts
    geoms = np.concatenate([obstacles.areas, obstacles.lines]) if len(obstacles) else None
    to_obst, to_bounds = _clearances(poses, vehicle, geoms, bounds)
    rep.placements = len(poses)

    def at(t: float, pose) -> str:
        return f"at t = {t:.3f} s (rear axle x = {pose[0] + origin[0]:.3f}, y = {pose[1] + origin[1]:.3f})"

    def refine_min(clear: np.ndarray, j: int, what: str, best):
        """The continuous minimum near placement j, by golden-section search on its two intervals."""
        g = (math.sqrt(5.0) - 1.0) / 2.0
        for lo, hi in ((j - 1, j), (j, j + 1)):
            if lo < 0 or hi >= len(idx) or idx[lo] != idx[hi]:
                continue
            i = idx[lo : lo + 1]
            a_, b_ = float(tau[lo]), float(tau[hi])

            def f(t: float) -> tuple[float, np.ndarray]:
                pm = mot.poses(i, np.array([t]))  # noqa: B023 (called at once, inside the loop)
                o, bd = _clearances(pm, vehicle, geoms, bounds)
                return float(o[0] if what == "obstacle" else bd[0]), pm[0]

            c_ = b_ - g * (b_ - a_)
            d_ = a_ + g * (b_ - a_)
            fc, fd = f(c_), f(d_)
            for _ in range(30):
                if fc[0] < fd[0]:
                    b_, d_, fd = d_, c_, fc
                    c_ = b_ - g * (b_ - a_)
                    fc = f(c_)
                else:
                    a_, c_, fc = c_, d_, fd
                    d_ = a_ + g * (b_ - a_)
                    fd = f(d_)
            rep.placements += 32
            for t_, (cv, pv) in ((c_, fc), (d_, fd)):
                if cv < best[0]:
                    best = (cv, float(mot.times(i, np.array([t_]))[0]), tuple(pv))
        return best

    def prove(clear: np.ndarray, what: str) -> tuple[bool, str, tuple[float, float, tuple]]:
        """Contact anywhere?  Returns (proven clear, failure text, (min clearance, t, pose))."""
        touch = "leaves the map" if what == "map edge" else "touches an obstacle"
        if np.isnan(clear).any():
            k = int(np.argmax(np.isnan(clear)))
            return (
                False,
                f"the clearance to the {what} cannot be computed {at(float(times[k]), poses[k])}",
                (math.nan, float(times[k]), tuple(poses[k])),
            )
        j = int(np.argmin(clear))
        best = (float(clear[j]), float(times[j]), tuple(poses[j]))
        if clear[j] <= 0:
            first = int(np.argmax(clear <= 0))
            return False, f"the vehicle {touch} {at(float(times[first]), poses[first])}", best
        if mot is None:
            return True, "", best
        best = refine_min(clear, j, what, best)
        # Intervals (k, k+1) within one step whose clearances do not prove them clear
        # are bisected, all of them a level at a time.
        same = idx[1:] == idx[:-1]
        need = step[idx[:-1]]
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
            o, bd = _clearances(pm, vehicle, geoms, bounds)
            cm = o if what == "obstacle" else bd
            rep.placements += len(si)
            w = int(np.argmin(cm))
            if cm[w] < best[0]:
                best = (float(cm[w]), float(mot.times(si[w : w + 1], tm[w : w + 1])[0]), tuple(pm[w]))
            if cm[w] <= 0:
                return False, f"the vehicle {touch} between placements {at(best[1], pm[w])}", best
            d = d / 2.0
            left = ca + cm <= d
            right = cm + cb <= d
            si = np.concatenate([si[left], si[right]])
            ta, tb = np.concatenate([ta[left], tm[right]]), np.concatenate([tm[left], tb[right]])
            ca, cb = np.concatenate([ca[left], cm[right]]), np.concatenate([cm[left], cb[right]])
            d = np.concatenate([d[left], d[right]])
        return True, "", best

    ok_b, why_b, best_b = prove(to_bounds, "map edge")
    ok_o, why_o, best_o = prove(to_obst, "obstacle") if geoms is not None else (True, "", (math.inf, math.nan, ()))
    best, to = (best_o, "obstacle") if best_o[0] <= best_b[0] else (best_b, "map edge")
    rep.min_clearance, rep.min_clearance_t, rep.min_clearance_to = best[0], best[1], to
    rep.min_clearance_xy = (float(best[2][0] + origin[0]), float(best[2][1] + origin[1]))
    cb = Check("bounds", ok_b, f"inside the map, {best_b[0]:.3f} m from its edge at the closest" if ok_b else why_b)
    if geoms is None:
        co = Check("collision", True, "no obstacles")
    elif ok_o:
        co = Check(
            "collision", True, f"min clearance {best_o[0]:.4f} m at t = {best_o[1]:.2f} s ({rep.placements} placements)"
        )
    else:
        co = Check("collision", False, why_o)
    if mot is not None:
        approx = np.isfinite(mot.resid) & (mot.resid > 0)
        if approx.any():
            note = (
                f"; {int(approx.sum())} step(s) are not one arc (steering changed between rows?): their motion "
                f"is reconstructed to within {float(mot.resid[approx].max()) * 1000:.2f} mm"
            )
            cb.detail += note
            co.detail += note
    return cb, co


def reference_verify_path(*args, **kwargs):
    """:func:`hastar_cli.verify.path.verify_path` with the sweep check above (the slow oracle)."""
    import hastar_cli.verify.path as verify_mod

    saved = verify_mod._swept_checks
    verify_mod._swept_checks = reference_swept_checks
    try:
        return verify_mod.verify_path(*args, **kwargs)
    finally:
        verify_mod._swept_checks = saved


# --- the search loop, before the compiled core ------------------------------------------------


def reference_search(
    start: np.ndarray,
    goal: np.ndarray,
    prims,
    checker,
    settings,
    heuristic=None,
    clock=time.perf_counter,
    analytic=None,
):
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
    from hastar_cli.planning.search import QuadraticHeuristic, SearchOutcome, SearchTree

    t0 = clock()
    if heuristic is None:
        heuristic = QuadraticHeuristic(goal, settings.Q)

    def heur_rows(rows):
        return np.array([heuristic.value(float(r[0]), float(r[1]), float(r[2])) for r in np.atleast_2d(rows)])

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
    h0 = float(heur_rows(start[None, :])[0])
    root = _tree_add(tree, start, -1, -1, 0, h0, h0, None)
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
        if analytic is not None:
            shot = analytic.attempt(float(pose[0]), float(pose[1]), float(pose[2]), expansions)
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
        p0_ = float(pose[2])
        first_hit = np.array(checker.first_hits(float(pose[0]), float(pose[1]), p0_, math.cos(p0_), math.sin(p0_)))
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
            h = float(heur_rows(branch[j][None, :])[0])
            g = 0.0 if costs is None else costs.child(g_node[node], dir_node[node], p, j)
            goal_node = _tree_add(tree, branch[j].copy(), node, p, n_a, h + settings.k_a * n_a + g, h, branch)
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
        heur = heur_rows(ends)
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
            new = _tree_add(tree, end.copy(), node, int(p), n_a, j_cost, h, branch)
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


def _tree_add(tree, pose, parent, prim, n_actions, cost, heur, branch) -> int:
    tree.pose.append(pose)
    tree.parent.append(parent)
    tree.prim.append(prim)
    tree.n_actions.append(n_actions)
    tree.cost.append(cost)
    tree.heuristic.append(heur)
    tree.branch.append(branch)
    return len(tree.pose) - 1

"""Time-optimal speed along one segment under the speed, acceleration and steering-rate limits.

The segment is N steps of lengths h_j, each driven at a constant steering
delta_j (rows hold the steering of the step that follows them).  Between rows
j and j + 1 the speed changes at constant acceleration, so the step takes
dt_j = 2 h_j / (v_j + v_{j+1}) and

    a_j = (v_{j+1}^2 - v_j^2) / (2 h_j),       delta_rate_j = (delta_{j+1} - delta_j) / dt_j.

|delta_rate_j| <= rate holds when both ends of step j are at most
rate * h_j / |delta_{j+1} - delta_j| (a speed cap at nodes j and j + 1).  With
the caps, |v| <= max_speed and zero speed at both ends, the classic forward /
backward pass (v_{j+1}^2 <= v_j^2 + 2 a_max h_j each way) gives the fastest
profile: every node at the largest speed any admissible profile reaches there.
"""

from __future__ import annotations

import numpy as np


def speed_caps(h: np.ndarray, delta: np.ndarray, max_speed: float, max_rate: float) -> np.ndarray:
    """Per-node speed cap (N + 1,): the speed limit, the steering-rate caps, 0 at both ends."""
    N = len(h)
    cap = np.full(N + 1, float(max_speed))
    if N > 1:
        dd = np.abs(np.diff(delta))
        with np.errstate(divide="ignore", over="ignore"):  # a change of 1e-310 rad caps nothing: inf
            c = np.where(dd > 0, max_rate * h[:-1] / np.where(dd > 0, dd, 1.0), np.inf)
        # step j (nodes j, j + 1) carries the change delta_{j+1} - delta_j
        cap[:-2] = np.minimum(cap[:-2], c)
        cap[1:-1] = np.minimum(cap[1:-1], c)
    cap[0] = cap[-1] = 0.0
    return cap


def time_optimal(h: np.ndarray, cap: np.ndarray, max_accel: float) -> np.ndarray:
    """Fastest node speeds (N + 1,) under ``cap`` and |a| <= ``max_accel`` (forward, then backward pass)."""
    v = cap.astype(float).copy()
    two_a_h = 2.0 * max_accel * h
    for j in range(len(h)):
        w = np.sqrt(v[j] * v[j] + two_a_h[j])
        if w < v[j + 1]:
            v[j + 1] = w
    for j in range(len(h) - 1, -1, -1):
        w = np.sqrt(v[j + 1] * v[j + 1] + two_a_h[j])
        if w < v[j]:
            v[j] = w
    return v


def timing(h: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(dt per step (N,), acceleration per step (N,)) for node speeds ``v``."""
    dt = 2.0 * h / (v[:-1] + v[1:])
    a = (v[1:] - v[:-1]) / dt
    return dt, a


def jerk_limited(h: np.ndarray, cap: np.ndarray, max_accel: float, max_jerk: float) -> np.ndarray:
    """Node speeds under ``cap``, |a| <= ``max_accel`` and |jerk| <= ``max_jerk``, one LP in b = v^2.

    With b the unknowns, a_j = (b_{j+1} - b_j) / (2 h_j) is linear.  Jerk between steps j and j + 1 is
    (a_{j+1} - a_j) / ((dt_j + dt_{j+1}) / 2), and dt_j = 2 h_j / (v_j + v_{j+1}) >= h_j / max(v̄_j, v̄_{j+1})
    for any speeds below the accel-limited profile v̄ (:func:`time_optimal`, which bounds every
    admissible profile).  So |a_{j+1} - a_j| <= max_jerk * (that bound) is linear and sufficient; the
    first and last step also ramp from and to a = 0 (standing still before and after).  Maximising
    sum b h picks the fastest such profile in this (conservative) sense."""
    from hastar_cli.trajectory.qp import solve_qp

    vbar = time_optimal(h, cap, max_accel)
    n = len(h)
    ub = np.minimum(cap, vbar) ** 2 * (1.0 - 1e-9)
    ub[0] = ub[-1] = 0.0
    vm = np.maximum(vbar[:-1], vbar[1:])
    with np.errstate(divide="ignore"):
        dt_min = np.where(vm > 0, h / np.where(vm > 0, vm, 1.0), np.inf)
    jerk = max_jerk * (1.0 - 1e-6)
    rows, cols, vals, lo, hi = [], [], [], [], []
    r = 0

    def accel_row(j: int, scale: float) -> None:  # scale * a_j = scale * (b_{j+1} - b_j) / (2 h_j)
        rows.extend([r, r])
        cols.extend([j + 1, j])
        vals.extend([scale / (2 * h[j]), -scale / (2 * h[j])])

    for j in range(n):  # |a_j| <= max_accel
        accel_row(j, 1.0)
        lo.append(-max_accel * (1.0 - 1e-9))
        hi.append(max_accel * (1.0 - 1e-9))
        r += 1
    for j in range(n - 1):  # |a_{j+1} - a_j| <= jerk * (dt_j + dt_{j+1}) / 2
        bound = jerk * 0.5 * (dt_min[j] + dt_min[j + 1])
        if not np.isfinite(bound):
            continue
        accel_row(j + 1, 1.0)
        accel_row(j, -1.0)
        lo.append(-bound)
        hi.append(bound)
        r += 1
    for j in (0, n - 1):  # from and to standing still (a = 0)
        bound = jerk * 0.5 * dt_min[j]
        if np.isfinite(bound):
            accel_row(j, 1.0)
            lo.append(-bound)
            hi.append(bound)
            r += 1
    rows.extend(range(r, r + n + 1))
    cols.extend(range(n + 1))
    vals.extend([1.0] * (n + 1))
    import scipy.sparse as sp

    A = sp.coo_matrix((vals, (rows, cols)), shape=(r + n + 1, n + 1))
    weight = 0.5 * (np.r_[h, 0.0] + np.r_[0.0, h])
    b, _ = solve_qp(sp.coo_matrix((n + 1, n + 1)), -weight, A, np.r_[lo, np.zeros(n + 1)], np.r_[hi, ub])
    if b is None:
        raise RuntimeError("the jerk-limited speed profile has no solution")  # b = 0 is always feasible
    # Solver rounding: a last accel-limited pass under the LP's speeds (it only lowers them, by ~1e-9).
    return time_optimal(h, np.minimum(cap, np.sqrt(np.clip(b, 0.0, None))), max_accel)

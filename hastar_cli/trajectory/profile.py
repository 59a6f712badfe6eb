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
        with np.errstate(divide="ignore"):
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

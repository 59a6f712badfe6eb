"""Gear segments of a path as arc-length steps of constant curvature, and their exact integration.

A path row ``t, x, y, psi, v, delta`` drives the step to the next row along the
constant-steer arc of signed length ``v * dt`` and curvature ``tan(delta) / L``
(how hastar writes paths, :mod:`hastar_cli.verify`).  A *segment* is a maximal
run of steps in one gear; its steps are subdivided to at most ``h_target``
metres so that the coarse shape is represented exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Segment:
    """One gear's run of constant-curvature steps, in a local frame.

    ``gear`` +1 forward, -1 reverse; ``start`` (3,) pose x, y, psi; ``h`` (N,)
    step lengths (m, > 0); ``kappa`` (N,) curvature of each step (1/m, signed,
    positive turns left when driving forward).
    """

    gear: int
    start: np.ndarray
    h: np.ndarray
    kappa: np.ndarray

    @property
    def length(self) -> float:
        return float(self.h.sum())

    def poses(self, kappa: np.ndarray | None = None, start: np.ndarray | None = None) -> np.ndarray:
        """Poses (N + 1, 3) at the step ends for curvatures ``kappa`` (default: the segment's own)."""
        return integrate(
            self.start if start is None else start, self.gear * self.h, self.kappa if kappa is None else kappa
        )


def integrate(start: np.ndarray, s: np.ndarray, kappa: np.ndarray) -> np.ndarray:
    """Exact poses (N + 1, 3) after consecutive arcs of signed lengths ``s`` and curvatures ``kappa``."""
    turn = kappa * s
    psi = float(start[2]) + np.concatenate([[0.0], np.cumsum(turn)])
    half = 0.5 * turn
    chord = s * np.sinc(half / math.pi)
    mid = psi[:-1] + half
    out = np.empty((len(s) + 1, 3))
    out[:, 0] = float(start[0]) + np.concatenate([[0.0], np.cumsum(chord * np.cos(mid))])
    out[:, 1] = float(start[1]) + np.concatenate([[0.0], np.cumsum(chord * np.sin(mid))])
    out[:, 2] = psi
    return out


def step_jacobians(poses: np.ndarray, s: np.ndarray, kappa: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Derivatives of each step's end pose: w.r.t. its start heading (N, 2) and its curvature (N, 3)."""
    d = poses[1:] - poses[:-1]
    dpsi = np.column_stack([-d[:, 1], d[:, 0]])  # rotating the step about its start
    u = 0.5 * kappa * s
    with np.errstate(invalid="ignore", divide="ignore"):
        g = np.sinc(u / math.pi)
        dg = np.where(np.abs(u) < 1e-4, -u / 3.0, (u * np.cos(u) - np.sin(u)) / (u * u))
    mid = poses[:-1, 2] + u
    # chord = s g(u), u = kappa s / 2: d chord / d kappa = s * g'(u) * s / 2; d mid / d kappa = s / 2.
    dchord = s * dg * s / 2.0
    chord = s * g
    dk = np.column_stack(
        [
            dchord * np.cos(mid) - chord * np.sin(mid) * s / 2.0,
            dchord * np.sin(mid) + chord * np.cos(mid) * s / 2.0,
            s,
        ]
    )
    return dpsi, dk


def split_segments(local_path: np.ndarray, wheelbase: float, h_target: float) -> list[Segment]:
    """The gear segments of path rows (n, 6) already in a local frame; zero-length steps are dropped."""
    if len(local_path) < 2:
        return []
    v = local_path[:-1, 4]
    dt = np.diff(local_path[:, 0])
    length = np.abs(v) * dt
    kappa = np.tan(local_path[:-1, 5]) / wheelbase
    gear = np.sign(v).astype(int)
    moving = length > 0
    segs: list[Segment] = []
    i, n = 0, len(v)
    while i < n:
        if not moving[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and (not moving[j + 1] or gear[j + 1] == gear[i]):
            j += 1
        idx = np.arange(i, j + 1)
        idx = idx[moving[idx]]
        m = np.maximum(1, np.ceil(length[idx] / h_target - 1e-9)).astype(int)
        if m.sum() == 1:
            m[0] = 2  # a segment of one step would have no node between its two stops
        h = np.repeat(length[idx] / m, m)
        k = np.repeat(kappa[idx], m)
        segs.append(Segment(int(gear[i]), local_path[i, 1:4].astype(float).copy(), h, k))
        i = j + 1
    return segs

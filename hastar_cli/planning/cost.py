"""Cost of a partial path's terminal node (paper, Eq. 10-12).

    J_H = e^T Q e,  e = (X_R - X_goal, Y_R - Y_goal, wrap(psi - psi_goal))   (10)
    J_A = K_A * N_A                                                          (11)
    J   = J_H + J_A                                                          (12)

The heading error is wrapped to (-pi, pi] so that headings 2 pi apart cost the same.
"""

from __future__ import annotations

import numpy as np

from hastar_cli.geometry.vehicle import wrap_angle


def pose_error(pose: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """e for one pose (3,) or many (n, 3); heading component wrapped."""
    e = np.asarray(pose, dtype=float) - np.asarray(goal, dtype=float)
    e = np.array(e, copy=True)
    e[..., 2] = wrap_angle(e[..., 2])
    return e


def heuristic_cost(pose: np.ndarray, goal: np.ndarray, Q: np.ndarray) -> np.ndarray | float:
    """Eq. 10: quadratic distance to the goal."""
    e = pose_error(pose, goal)
    if e.ndim == 1:
        return float(e @ Q @ e)
    return quadratic_rows(e, Q)


def quadratic_rows(e: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """e_n^T Q e_n for every row of ``e`` (n, 3), summed in one fixed order.

    The order is that of ``np.einsum("ni,ij,nj->n", e, Q, e)`` (what this
    function replaced): start from 0.0 and add (e_i * Q_ij) * e_j for i, then j,
    ascending.  Fixing it in code lets the search's scalar fast path
    (:func:`quadratic_terms`) reproduce every J bit for bit.
    """
    e = np.asarray(e, dtype=float)
    Q = np.asarray(Q, dtype=float)
    acc = np.zeros(e.shape[0])
    for i in range(Q.shape[0]):
        for j in range(Q.shape[1]):
            acc += (e[:, i] * Q[i, j]) * e[:, j]
    return acc


def quadratic_terms(Q: np.ndarray) -> tuple[tuple[int, int, float], ...]:
    """The nonzero terms (i, j, Q_ij) of :func:`quadratic_rows`, in its order, for scalar evaluation.

    Leaving out a zero term changes nothing: (e_i * 0) * e_j is +-0 for finite
    e, and adding +-0 to the running sum (which starts at +0.0 and so is never
    -0.0) returns it unchanged.
    """
    Q = np.asarray(Q, dtype=float)
    return tuple((i, j, float(Q[i, j])) for i in range(Q.shape[0]) for j in range(Q.shape[1]) if Q[i, j] != 0.0)


def action_cost(n_actions: int, k_a: float) -> float:
    """Eq. 11: accumulated action cost."""
    return k_a * n_actions


def total_cost(pose: np.ndarray, goal: np.ndarray, Q: np.ndarray, n_actions: int, k_a: float) -> float:
    """Eq. 12."""
    return float(heuristic_cost(pose, goal, Q)) + action_cost(n_actions, k_a)

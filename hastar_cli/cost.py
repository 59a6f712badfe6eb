"""Cost of a partial path's terminal node (paper, Eq. 10-12).

    J_H = e^T Q e,  e = (X_R - X_goal, Y_R - Y_goal, wrap(psi - psi_goal))   (10)
    J_A = K_A * N_A                                                          (11)
    J   = J_H + J_A                                                          (12)

The heading error is wrapped to (-pi, pi] so that headings 2 pi apart cost the same.
"""

from __future__ import annotations

import numpy as np

from .model import wrap_angle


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
    return np.einsum("ni,ij,nj->n", e, Q, e)


def action_cost(n_actions: int, k_a: float) -> float:
    """Eq. 11: accumulated action cost."""
    return k_a * n_actions


def total_cost(pose: np.ndarray, goal: np.ndarray, Q: np.ndarray, n_actions: int, k_a: float) -> float:
    """Eq. 12."""
    return float(heuristic_cost(pose, goal, Q)) + action_cost(n_actions, k_a)

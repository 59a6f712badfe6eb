"""Cost (Eq. 10-12) on hand-computed cases."""

import math

import numpy as np
import pytest

from hastar_cli.planning.cost import action_cost, heuristic_cost, total_cost

Q = np.diag([1.0, 5.0, 1.0])


def test_quadratic_heuristic_by_hand():
    goal = np.array([13.65, 1.35, math.pi / 2])
    pose = np.array([15.65, 2.35, math.pi / 2 + 0.5])
    # e = (2, 1, 0.5): 1*4 + 5*1 + 1*0.25
    assert heuristic_cost(pose, goal, Q) == pytest.approx(9.25)


def test_off_diagonal_q():
    q = np.array([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 1.0]])
    # e = (1, 1, 0): [1 1] [[2 1][1 2]] [1 1]^T = 6
    assert heuristic_cost(np.array([1.0, 1.0, 0.0]), np.zeros(3), q) == pytest.approx(6.0)


def test_heading_error_wraps_around():
    goal = np.array([0.0, 0.0, math.pi - 0.1])
    pose = np.array([0.0, 0.0, -math.pi + 0.1])  # 0.2 rad away the short way
    assert heuristic_cost(pose, goal, Q) == pytest.approx(0.04)
    assert heuristic_cost(np.array([0, 0, 2 * math.pi]), np.zeros(3), Q) == pytest.approx(0.0, abs=1e-20)


def test_action_cost_and_total():
    assert action_cost(7, 0.1) == pytest.approx(0.7)
    pose = np.array([1.0, 0.0, 0.0])
    assert total_cost(pose, np.zeros(3), Q, 3, 0.1) == pytest.approx(1.0 + 0.3)


def test_vectorised_matches_scalar():
    rng = np.random.default_rng(0)
    poses = rng.normal(size=(20, 3)) * 5
    goal = np.array([1.0, -2.0, 3.0])
    vec = heuristic_cost(poses, goal, Q)
    assert np.allclose(vec, [heuristic_cost(p, goal, Q) for p in poses])

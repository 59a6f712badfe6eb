"""Kinematic model (Eq. 7-9): closed-form arcs against numerical integration; hand-checkable geometry."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hastar_cli.geometry.vehicle import Vehicle, arc_poses, curvature, wrap_angle
from hastar_cli.planning.primitives import build_primitives, sampling_plan

L = 2.896


def rk4(pose, v, delta, T, n=4000):
    """Fine RK4 integration of Eq. 7-9."""

    def f(s):
        return np.array([v * math.cos(s[2]), v * math.sin(s[2]), v / L * math.tan(delta)])

    s = np.array(pose, dtype=float)
    h = T / n
    for _ in range(n):
        k1 = f(s)
        k2 = f(s + h / 2 * k1)
        k3 = f(s + h / 2 * k2)
        k4 = f(s + h * k3)
        s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return s


@pytest.mark.slow
@given(
    x=st.floats(-50, 50),
    y=st.floats(-50, 50),
    psi=st.floats(-math.pi, math.pi),
    v=st.sampled_from([-1.0, -0.5, 1.0, 2.0]),
    delta=st.floats(-0.75, 0.75),
    T=st.floats(0.1, 3.0),
)
def test_closed_form_arc_matches_numerical_integration(x, y, psi, v, delta, T):
    exact = arc_poses(np.array([x, y, psi]), np.array([v * T]), curvature(delta, L))[0]
    num = rk4([x, y, psi], v, delta, T, n=400)
    assert np.allclose(exact, num, atol=1e-7)


def test_full_lock_quarter_turn_has_length_pi_r_over_2():
    delta = 0.75
    R = L / math.tan(delta)
    k = 1 / R
    s = math.pi * R / 2  # quarter turn
    end = arc_poses(np.zeros(3), np.array([s]), k)[0]
    # Turning left from the origin heading +x: the centre is (0, R); a quarter turn ends at (R, R).
    assert end == pytest.approx([R, R, math.pi / 2], abs=1e-12)
    # Arc length from dense samples equals pi R / 2.
    pts = arc_poses(np.zeros(3), np.linspace(0, s, 20001), k)
    assert np.hypot(*np.diff(pts[:, :2], axis=0).T).sum() == pytest.approx(math.pi * R / 2, rel=1e-8)


def test_reverse_straight_moves_backwards():
    end = arc_poses(np.array([1.0, 2.0, math.pi / 2]), np.array([-3.0]), 0.0)[0]
    assert end == pytest.approx([1.0, -1.0, math.pi / 2])


def test_primitive_samples_every_time_step_and_length():
    veh = Vehicle(L, 4.878, 1.935, 0.991, 0.75)
    sp = sampling_plan(veh, 0.05, veh.max_curvature)
    prims = build_primitives(veh, [-0.75, -0.35, 0.0, 0.35, 0.75], [-1.0], 1.0, 0.1, sp)
    assert len(prims.primitives) == 5
    for p in prims.primitives:
        assert p.samples.shape == (11, 3)
        assert np.hypot(*np.diff(p.samples[:, :2], axis=0).T).sum() == pytest.approx(1.0, rel=1e-3)
        # Reverse: the rear axle moves to -x in the vehicle frame.
        assert p.samples[-1, 0] < 0
        # Heading change = V_R / L tan(delta) * T (Eq. 9).
        assert p.samples[-1, 2] == pytest.approx(-1.0 / L * math.tan(p.delta))
        # Checked poses coincide with the path samples.
        assert np.allclose(p.fine[prims.n_sub - 1 :: prims.n_sub], p.samples[1:])
    # Centerline samples no further apart than half a cell.
    assert sp.centerline_spacing <= 0.025 + 1e-12


def test_wrap_angle_range():
    assert wrap_angle(math.pi) == pytest.approx(math.pi)
    assert wrap_angle(-math.pi) == pytest.approx(math.pi)
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap_angle(0.1 + 4 * math.pi) == pytest.approx(0.1)

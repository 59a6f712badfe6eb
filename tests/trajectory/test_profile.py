"""The speed profile: every limit at every node, zero at both ends, and the fastest such profile."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hastar_cli.trajectory.profile import speed_caps, time_optimal, timing

steps = st.lists(st.floats(0.005, 0.2), min_size=2, max_size=60)
angles = st.floats(-0.75, 0.75)
limits = st.tuples(st.floats(0.2, 5.0), st.floats(0.1, 3.0), st.floats(0.05, 2.0))


@pytest.mark.slow
@given(steps, st.data(), limits)
def test_every_limit_holds_at_every_step(h, data, lim):
    h = np.array(h)
    delta = np.array(data.draw(st.lists(angles, min_size=len(h), max_size=len(h))))
    vmax, amax, rate = lim
    v = time_optimal(h, speed_caps(h, delta, vmax, rate), amax)
    dt, a = timing(h, v)
    assert v[0] == 0.0 and v[-1] == 0.0
    assert (v >= 0).all() and (v <= vmax * (1 + 1e-12)).all()
    assert (np.abs(a) <= amax * (1 + 1e-9)).all()
    assert (np.abs(np.diff(delta)) / dt[:-1] <= rate * (1 + 1e-9)).all()
    assert np.allclose(dt * (v[:-1] + v[1:]) / 2, h)  # each step driven at its speeds


@pytest.mark.slow
@given(steps, st.data(), limits, st.floats(1.0, 3.0))
def test_a_looser_limit_is_never_slower(h, data, lim, factor):
    h = np.array(h)
    delta = np.array(data.draw(st.lists(angles, min_size=len(h), max_size=len(h))))
    vmax, amax, rate = lim
    base = timing(h, time_optimal(h, speed_caps(h, delta, vmax, rate), amax))[0].sum()
    for looser in ((vmax * factor, amax, rate), (vmax, amax * factor, rate), (vmax, amax, rate * factor)):
        t = timing(h, time_optimal(h, speed_caps(h, delta, looser[0], looser[2]), looser[1]))[0].sum()
        assert t <= base * (1 + 1e-12)


def test_straight_run_is_the_textbook_trapezoid():
    # 10 m straight, 1 m/s^2, 2 m/s: 2 s up, 6 m cruise (3 s), 2 s down = 7 s.
    h = np.full(1000, 0.01)
    v = time_optimal(h, speed_caps(h, np.zeros(1000), 2.0, 0.5), 1.0)
    assert abs(timing(h, v)[0].sum() - 7.0) < 1e-9
    # too short to reach the speed limit: a triangle, 2 * sqrt(2 m / 1 m/s^2) for 2 m
    h = np.full(200, 0.01)
    v = time_optimal(h, speed_caps(h, np.zeros(200), 2.0, 0.5), 1.0)
    assert abs(timing(h, v)[0].sum() - 2.0 * np.sqrt(2.0)) < 1e-9


def test_a_steering_jump_takes_the_time_the_rate_allows():
    h = np.full(100, 0.05)
    delta = np.r_[np.full(50, -0.75), np.full(50, 0.75)]
    v = time_optimal(h, speed_caps(h, delta, 2.5, 0.5), 1.0)
    dt, _ = timing(h, v)
    assert dt[49] >= 1.5 / 0.5 * (1 - 1e-12)  # 1.5 rad at 0.5 rad/s over the step where it happens


@pytest.mark.slow
@given(steps, st.data(), limits, st.floats(0.2, 20.0))
def test_the_jerk_limited_profile_keeps_every_limit(h, data, lim, jmax):
    from hastar_cli.trajectory.profile import jerk_limited

    h = np.array(h)
    delta = np.array(data.draw(st.lists(angles, min_size=len(h), max_size=len(h))))
    vmax, amax, rate = lim
    cap = speed_caps(h, delta, vmax, rate)
    v = jerk_limited(h, cap, amax, jmax)
    dt, a = timing(h, v)
    assert v[0] == 0.0 and v[-1] == 0.0 and (v <= cap + 1e-12).all()
    assert (np.abs(a) <= amax * (1 + 1e-9)).all()
    assert (np.abs(np.diff(delta)) / dt[:-1] <= rate * (1 + 1e-9)).all()
    acc0 = np.r_[0.0, a, 0.0]
    span = 0.5 * (np.r_[0.0, dt] + np.r_[dt, 0.0])
    assert (np.abs(np.diff(acc0)) / span <= jmax * (1 + 1e-9)).all()
    # never faster than without the jerk limit
    assert dt.sum() >= timing(h, time_optimal(h, cap, amax))[0].sum() * (1 - 1e-12)

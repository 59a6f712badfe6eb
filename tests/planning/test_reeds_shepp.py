"""Reeds-Shepp and single-direction shortest paths: hand-checkable lengths, exact endpoints, relations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hastar_cli.geometry.vehicle import wrap_angle
from hastar_cli.planning.reeds_shepp import (
    DIRECTIONS,
    RSPath,
    Segment,
    _min_lengths,
    _shortest_path,
    path_length,
    shortest_path,
)

PI = math.pi
ORIGIN = (0.0, 0.0, 0.0)

# --------------------------------------------------------------------- hand-checkable cases


@pytest.mark.parametrize("radius", [1.0, 2.5])
@pytest.mark.parametrize("directions", ["both", "forward"])
def test_goal_straight_ahead_is_a_straight_of_that_length(radius, directions):
    p = shortest_path(ORIGIN, (7.0, 0.0, 0.0), radius, directions)
    assert p.length == pytest.approx(7.0, abs=1e-12)
    assert [(s.kind, round(s.length, 12)) for s in p.segments] == [("S", 7.0)]


@pytest.mark.parametrize("directions", ["both", "reverse"])
def test_goal_straight_behind_is_one_reverse_straight(directions):
    p = shortest_path((1.0, 2.0, PI / 2), (1.0, -1.0, PI / 2), 3.0, directions)  # 3 m behind, facing +y
    assert p.length == pytest.approx(3.0, abs=1e-12)
    assert [(s.kind, round(s.length, 12)) for s in p.segments] == [("S", -3.0)]
    assert p.segments[0].direction == -1 and p.gear_changes == 0


def test_turn_around_in_place_is_three_arcs_of_a_third_of_pi():
    """Heading change pi needs arc length >= pi R (|dpsi| <= ds / R); L+ R- L+ of pi/3 each reaches it."""
    for radius in (1.0, 2.0):
        p = shortest_path(ORIGIN, (0.0, 0.0, PI), radius)
        assert p.length == pytest.approx(PI * radius, abs=1e-9)
        assert [s.kind for s in p.segments] in (["L", "R", "L"], ["R", "L", "R"])
        assert all(abs(s.length) == pytest.approx(PI * radius / 3, abs=1e-9) for s in p.segments)
        assert p.gear_changes == 2


@pytest.mark.parametrize("directions", ["forward", "reverse"])
def test_turn_around_in_place_in_one_direction_is_a_keyhole(directions):
    """Dubins: arcs pi/3, 5pi/3, pi/3 (a loop around a circle tangent to both turning circles)."""
    p = shortest_path(ORIGIN, (0.0, 0.0, PI), 1.0, directions)
    assert p.length == pytest.approx(7 * PI / 3, abs=1e-9)
    assert sorted(round(abs(s.length), 9) for s in p.segments) == sorted(
        round(v, 9) for v in (PI / 3, PI / 3, 5 * PI / 3)
    )


@pytest.mark.parametrize("directions", DIRECTIONS)
def test_u_turn_to_the_left_is_half_a_circle(directions):
    """Goal 2R to the left, facing back: half a left circle, driven either way (>= pi R by the heading bound)."""
    p = shortest_path(ORIGIN, (0.0, 4.0, PI), 2.0, directions)
    assert p.length == pytest.approx(2.0 * PI, abs=1e-9)
    assert len(p.segments) == 1 and p.segments[0].kind == "L"
    if directions == "reverse":
        assert p.segments[0].length < 0


def test_quarter_turn_and_its_reverse_only_equivalent():
    assert path_length(ORIGIN, (1.5, 1.5, PI / 2), 1.5) == pytest.approx(1.5 * PI / 2, abs=1e-12)
    assert path_length(ORIGIN, (1.5, 1.5, PI / 2), 1.5, "forward") == pytest.approx(1.5 * PI / 2, abs=1e-12)
    # Backwards, the same circle the other way round: three quarters of it.
    p = shortest_path(ORIGIN, (1.5, 1.5, PI / 2), 1.5, "reverse")
    assert p.length == pytest.approx(1.5 * 3 * PI / 2, abs=1e-9)
    assert p.word == "L-"


@pytest.mark.parametrize("directions", DIRECTIONS)
def test_zero_length_path(directions):
    p = shortest_path((3.0, 4.0, 1.0), (3.0, 4.0, 1.0 + 2 * PI), 1.0, directions)
    assert p.length == 0.0 and p.segments == ()
    rows = p.sample(0.1)
    assert rows.shape == (1, 4) and tuple(rows[0, :3]) == (3.0, 4.0, 1.0)


def test_segment_controls():
    left, right, straight = Segment("L", -2.0), Segment("R", 1.0), Segment("S", 3.0)
    assert (left.direction, left.steer, left.curvature(4.0)) == (-1, 1, 0.25)
    assert (right.direction, right.steer, right.curvature(4.0)) == (1, -1, -0.25)
    assert straight.steer == 0 and straight.steering_angle(2.7, 4.0) == 0.0
    assert left.steering_angle(2.7, 4.0) == pytest.approx(math.atan(2.7 / 4.0))
    assert right.steering_angle(2.7, 4.0) == pytest.approx(-math.atan(2.7 / 4.0))


def test_rejects_bad_arguments():
    with pytest.raises(ValueError, match="radius"):
        path_length(ORIGIN, (1.0, 0.0, 0.0), 0.0)
    with pytest.raises(ValueError, match="radius"):
        shortest_path(ORIGIN, (1.0, 0.0, 0.0), math.inf)
    with pytest.raises(ValueError, match="directions"):
        shortest_path(ORIGIN, (1.0, 0.0, 0.0), 1.0, "sideways")
    with pytest.raises(ValueError, match="step"):
        shortest_path(ORIGIN, (1.0, 0.0, 0.0), 1.0).sample(0.0)


# --------------------------------------------------------------------- properties

_special = st.sampled_from([0.0, 1.0, -1.0, 2.0, -2.0, 4.0, PI / 2, -PI / 2, PI, -PI])
coord = st.one_of(_special, st.floats(-10.0, 10.0, allow_nan=False))
angle = st.one_of(_special, st.floats(-PI, PI, allow_nan=False))
pose = st.tuples(coord, coord, angle)
radius_st = st.one_of(st.sampled_from([1.0, 2.0]), st.floats(0.5, 5.0))
directions_st = st.sampled_from(DIRECTIONS)


def _check_samples(p: RSPath, step: float) -> None:
    rows = p.sample(step)
    assert np.array_equal(rows[0, :3], np.array(p.start))
    assert math.hypot(rows[-1, 0] - p.goal[0], rows[-1, 1] - p.goal[1]) < 1e-9
    assert abs(wrap_angle(rows[-1, 2] - p.goal[2])) < 1e-9
    if not p.segments:
        assert rows.shape == (1, 4)
        return
    # Every consecutive pair lies on one segment: a chord of a circle of radius p.radius tangent
    # to both headings (or a straight at constant heading), at most `step` of arc apart.
    d = np.diff(rows[:, :3], axis=0)
    chord = np.hypot(d[:, 0], d[:, 1])
    dpsi = d[:, 2]
    kinds = np.concatenate([np.full(len(q) - 1, s.steer) for s, q in zip(p.segments, p.segment_poses(step))])
    assert kinds.shape == dpsi.shape
    turning = kinds != 0
    assert np.all(np.abs(dpsi[~turning]) < 1e-12)
    assert np.all(chord[~turning] <= step + 1e-9)
    assert np.all(np.abs(dpsi[turning]) <= step / p.radius + 1e-9)  # curvature bound 1 / radius
    np.testing.assert_allclose(chord[turning], 2 * p.radius * np.sin(np.abs(dpsi[turning]) / 2), atol=1e-9)
    moving = chord > 1e-9
    mid = rows[:-1, 2] + dpsi / 2
    tangent_err = np.abs(np.sin(np.arctan2(d[:, 1], d[:, 0]) - mid))  # chord along the mean heading (mod pi)
    assert np.all(tangent_err[moving] < 1e-6)
    # Direction column: +1 / -1 per segment, consistent with the motion along the mean heading.
    along = d[:, 0] * np.cos(mid) + d[:, 1] * np.sin(mid)
    assert np.all(np.sign(along[moving]) == rows[1:, 3][moving])


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(pose, pose, radius_st, directions_st)
def test_sampled_path_reaches_goal_exactly_within_curvature_bound(start, goal, radius, directions):
    p = shortest_path(start, goal, radius, directions)
    assert p.length == pytest.approx(path_length(start, goal, radius, directions), abs=1e-9)
    if directions == "forward":
        assert all(s.length > 0 for s in p.segments)
    if directions == "reverse":
        assert all(s.length < 0 for s in p.segments)
    _check_samples(p, step=0.3 * radius)


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(pose, pose, radius_st)
def test_length_relations(start, goal, radius):
    both = path_length(start, goal, radius)
    fwd = path_length(start, goal, radius, "forward")
    rev = path_length(start, goal, radius, "reverse")
    euclid = math.hypot(goal[0] - start[0], goal[1] - start[1])
    turn = abs(wrap_angle(goal[2] - start[2])) * radius
    assert both <= fwd + 1e-9 and both <= rev + 1e-9
    assert both >= max(euclid, turn) - 1e-9
    assert fwd >= euclid - 1e-9
    # Driving a path backwards in time: reverse-only A -> B is forward-only B -> A; RS is symmetric.
    assert rev == pytest.approx(path_length(goal, start, radius, "forward"), abs=1e-9)
    assert both == pytest.approx(path_length(goal, start, radius), abs=1e-9)


@pytest.mark.slow
@settings(max_examples=100, deadline=None)
@given(pose, pose, radius_st, st.floats(-PI, PI), st.floats(-50, 50), st.floats(-50, 50), st.floats(0.25, 4.0))
def test_length_invariant_under_rigid_motion_and_scales_with_radius(start, goal, radius, rot, tx, ty, k):
    c, s = math.cos(rot), math.sin(rot)

    def move(q):
        return (c * q[0] - s * q[1] + tx, s * q[0] + c * q[1] + ty, q[2] + rot)

    for d in DIRECTIONS:
        base = path_length(start, goal, radius, d)
        assert path_length(move(start), move(goal), radius, d) == pytest.approx(base, abs=1e-8)
        scaled = path_length((k * start[0], k * start[1], start[2]), (k * goal[0], k * goal[1], goal[2]), k * radius, d)
        assert scaled == pytest.approx(k * base, rel=1e-9, abs=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("directions", DIRECTIONS)
def test_fast_candidate_sets_equal_the_full_generic_set(directions):
    """The pruned Reeds-Shepp set and the Dubins set give the same minimum as every word, sign and root."""
    rng = np.random.default_rng(8)
    n = 4000
    x, y = rng.uniform(-6, 6, n), rng.uniform(-6, 6, n)
    phi = rng.uniform(-PI, PI, n)
    # Near-degenerate goals too: on the axes, at quarter headings, small distances.
    x[:500] = np.round(x[:500])
    y[:500] = np.round(y[:500])
    phi[:1000] = rng.choice([0.0, PI / 2, -PI / 2, -PI], 1000)
    x[1000:1500] *= 1e-3
    fast = _min_lengths(x, y, phi, directions)
    full = _min_lengths(x, y, phi, directions, "full")
    np.testing.assert_allclose(fast, full, atol=1e-9)
    assert np.all(np.isfinite(fast))


@pytest.mark.parametrize("directions", DIRECTIONS)
def test_full_set_paths_reach_the_goal(directions):
    rng = np.random.default_rng(3)
    for _ in range(40):
        goal = (rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(-PI, PI))
        p = _shortest_path(ORIGIN, goal, 1.3, directions, "full")
        assert p.length == pytest.approx(path_length(ORIGIN, goal, 1.3, directions), abs=1e-9)
        _check_samples(p, step=0.5)


def test_vectorised_length_matches_single_calls():
    rng = np.random.default_rng(5)
    starts = np.column_stack([rng.uniform(-5, 5, 50), rng.uniform(-5, 5, 50), rng.uniform(-PI, PI, 50)])
    goal = np.array([1.0, -2.0, 0.7])
    for d in DIRECTIONS:
        many = path_length(starts, goal, 2.0, d)
        assert many.shape == (50,)
        single = [shortest_path(s, goal, 2.0, d).length for s in starts]
        np.testing.assert_allclose(many, single, atol=1e-9)


def test_sample_spacing_and_cusps():
    p = shortest_path(ORIGIN, (0.0, 0.0, PI), 1.0)  # three arcs of pi/3 with two cusps
    rows = p.sample(0.1)
    ends = np.cumsum([abs(s.length) for s in p.segments])
    assert rows.shape[0] == 1 + sum(math.ceil(abs(s.length) / 0.1) for s in p.segments)
    flips = np.nonzero(np.diff(rows[:, 3]) != 0)[0]
    assert len(flips) == 2  # the direction changes right after each cusp sample
    assert ends[-1] == pytest.approx(PI)


def _compiled_solver_or_skip():
    from hastar_cli.native.kernels import KERNELS
    from hastar_cli.planning import reeds_shepp

    if KERNELS is None or not hasattr(KERNELS, "rs_lengths"):
        pytest.skip("hastar_cli.native._kernels not built")
    return reeds_shepp._CompiledSolver(KERNELS)  # the kernel itself, whether or not its start-up probe passed


def _assert_lengths_are_the_full_minimum(solver, x, y, phi, directions):
    """solver's pruned lengths (goal at the origin, radius 1) against numpy's minimum over every candidate."""
    from hastar_cli.planning import reeds_shepp

    poses = np.column_stack([x, y, phi])
    goal = np.zeros(3)
    xr, yr, pr, _ = reeds_shepp._relative(poses, goal, 1.0)
    with np.errstate(all="ignore"):
        want = reeds_shepp._min_lengths_numpy(xr, yr, pr, directions)
    got = solver.lengths(poses, goal, 1.0, directions)
    assert np.array_equal(np.isnan(want), np.isnan(got))
    ok = ~np.isnan(want)
    bad = np.flatnonzero(want[ok].view(np.int64) != got[ok].view(np.int64))
    assert bad.size == 0, f"first differing pose {poses[ok][bad[0]]}: {want[ok][bad[0]]!r} != {got[ok][bad[0]]!r}"


@pytest.mark.parametrize("directions", ["both", "forward", "reverse"])
def test_compiled_lengths_at_degenerate_goals_are_the_full_minimum(directions):
    """The compiled length skips a word when a lower bound of its length (from an estimate of its first arc,
    good to 1e-6 rad) already loses.  Where that estimate is undefined or on a seam -- a circle centre on the
    goal (the arc's angle is atan2(0, 0)), headings of exactly +-pi, goals on the start, goals a thousand radii
    away or a billionth of one, straight ahead and behind -- the length is still the minimum over every word,
    bit for bit."""
    solver = _compiled_solver_or_skip()
    rng = np.random.default_rng(11)
    phi = rng.uniform(-PI, PI, 400)
    phi[:40] = rng.choice([0.0, PI, -PI, PI / 2, -PI / 2], 40)
    sgn = rng.choice([-1.0, 1.0], (400, 2))
    # the start's turning circle centres at the goal's (relative to the start: (-+sin, 1 -+ cos) pattern)
    cx = np.concatenate([sgn[:, 0] * np.sin(phi), sgn[:, 0] * np.sin(phi) * (1 + 1e-12)])
    cy = np.concatenate([1.0 + sgn[:, 1] * np.cos(phi), 1.0 - sgn[:, 1] * np.cos(phi)])
    ph = np.concatenate([phi, phi])
    tiny = rng.uniform(-1e-9, 1e-9, (200, 2))
    far = rng.uniform(-1e3, 1e3, (200, 2))
    axis = np.column_stack([rng.uniform(-30, 30, 200), np.zeros(200)])
    x = np.concatenate([cx, -cx, tiny[:, 0], far[:, 0], axis[:, 0], np.zeros(5)])
    y = np.concatenate([cy, cy - 2.0, tiny[:, 1], far[:, 1], axis[:, 1], np.zeros(5)])
    p = np.concatenate(
        [
            ph,
            -ph,
            rng.uniform(-PI, PI, 200),
            rng.uniform(-PI, PI, 200),
            rng.choice([0.0, PI, -PI], 200),
            [0.0, PI, -PI, 1e-300, -1e-300],
        ]
    )
    _assert_lengths_are_the_full_minimum(solver, x, y, p, directions)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.floats(-40, 40, allow_nan=False),
            st.floats(-40, 40, allow_nan=False),
            st.floats(-PI, PI, allow_nan=False),
        ),
        min_size=1,
        max_size=40,
    ),
    st.sampled_from(["both", "forward", "reverse"]),
)
def test_compiled_lengths_are_the_full_minimum_property(poses, directions):
    solver = _compiled_solver_or_skip()
    a = np.array(poses, dtype=float)
    _assert_lengths_are_the_full_minimum(solver, a[:, 0], a[:, 1], a[:, 2], directions)


@pytest.mark.parametrize("directions", ["both", "forward", "reverse"])
def test_compiled_lengths_equal_the_numpy_minimum_bit_for_bit(directions):
    """The compiled length (which skips words whose lower bound -- |u| terms plus an estimate of the arcs' --
    already loses, and words with no solution) is numpy's full minimum, bit for bit, over random goals near
    and far, headings on and off the axes, and the tangency cases."""
    from hastar_cli.planning import reeds_shepp

    solver = _compiled_solver_or_skip()
    rng = np.random.default_rng(7)
    n = 3000
    scale = rng.choice([0.05, 0.3, 1.0, 3.0, 10.0, 60.0], n)
    poses = np.column_stack([rng.uniform(-1, 1, (n, 2)) * scale[:, None], rng.uniform(-PI, PI, n)])
    poses[:300, 2] = rng.choice([0.0, PI / 2, -PI / 2, PI, -PI], 300)  # exact quarter turns
    poses[300:400, :2] = np.round(poses[300:400, :2] * 2.0) / 2.0  # on the grid of half radii: tangencies
    goal = np.array([0.4, -0.9, 0.7])
    radius = 2.5
    x, y, phi, _ = reeds_shepp._relative(poses, goal, radius)
    with np.errstate(all="ignore"):
        want = reeds_shepp._min_lengths_numpy(x, y, phi, directions) * radius
    got = solver.lengths(poses, goal, radius, directions)
    assert np.array_equal(np.isnan(want), np.isnan(got))
    ok = ~np.isnan(want)
    assert np.array_equal(want[ok].view(np.int64), got[ok].view(np.int64))

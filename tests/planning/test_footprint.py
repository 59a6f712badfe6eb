"""The footprint check is conservative: whenever the grid check passes, the exact polygon test passes.

Random star-shaped (often non-convex) polygons, random poses near them, a few
grid resolutions.  Single poses use :meth:`FootprintChecker.pose_free`;
motions (a checked start pose, then poses every ``pose_step`` along an arc
at up to full lock) use :meth:`FootprintChecker.first_collision`, and the
exact test then runs at 5 mm steps along the whole continuous arc.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hastar_cli.geometry.vehicle import Vehicle, arc_poses
from hastar_cli.planning.collision.footprint import (
    FootprintChecker,
    body_speed_factor,
    boundary_pieces,
    segment_distance,
)
from hastar_cli.planning.occupancy import GridSpec, build_occupancy
from hastar_cli.verify.path import body_clearance

VEH = Vehicle(wheelbase=2.8, length=4.689, width=1.942, rear_overhang=0.929, max_steer=0.75)
SIZE = 12.0  # m, square map


def star_polygon(rng: np.random.Generator, centre: np.ndarray, n: int, r_max: float) -> np.ndarray:
    ang = np.sort(rng.uniform(0, 2 * math.pi, n))
    rad = rng.uniform(0.05, r_max, n)
    pts = centre + np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])
    if rng.random() < 0.5:
        pts = pts[::-1]  # mixed orientation
    return pts


def world(seed: int, res: float):
    rng = np.random.default_rng(seed)
    polys = []
    for _ in range(int(rng.integers(1, 4))):
        p = star_polygon(rng, rng.uniform(2, SIZE - 2, 2), int(rng.integers(3, 9)), float(rng.uniform(0.1, 2.5)))
        if shapely.Polygon(p).is_valid and shapely.Polygon(p).area > 1e-3:
            polys.append(p)
    occ = build_occupancy(GridSpec(SIZE, SIZE, res), polys, VEH.half_width + 0.1)
    return rng, polys, occ


def exact_clearance(poses: np.ndarray, polys) -> np.ndarray:
    return body_clearance(poses, VEH, polys, (0.0, 0.0, SIZE, SIZE))


def near_poses(rng, polys, n: int, band: float = 0.3) -> np.ndarray:
    """Up to ``n`` poses whose body is within ``band`` of an obstacle (or overlapping one slightly)."""
    out = []
    for _ in range(20):
        k = rng.integers(len(polys), size=200) if polys else np.zeros(200, dtype=int)
        anchor = np.array([polys[i][0] for i in k]) if polys else np.full((200, 2), SIZE / 2)
        cand = np.column_stack([anchor + rng.uniform(-3.5, 3.5, (200, 2)), rng.uniform(-math.pi, math.pi, 200)])
        clr = exact_clearance(cand, polys)
        out.extend(cand[(clr > -0.05) & (clr < band)])
        if len(out) >= n:
            break
    return np.array(out[:n]).reshape(-1, 3)


CASES = settings(max_examples=30, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])


@pytest.mark.slow
@CASES
@given(seed=st.integers(0, 2**31 - 1), res=st.sampled_from([0.05, 0.1, 0.2]), piece=st.sampled_from([0.5, 5.0]))
def test_single_pose_passes_only_when_exactly_free(seed, res, piece):
    rng, polys, occ = world(seed, res)
    chk = FootprintChecker(occ, None, VEH, pose_step=res, kappa_max=VEH.max_curvature, polygons=polys, piece=piece)
    poses = near_poses(rng, polys, 40, band=chk.margin + 0.1)
    free = np.array([chk.pose_free(p) for p in poses], dtype=bool)
    exact = exact_clearance(poses, polys)
    assert (exact[free] > 0).all()
    # and it is not much more conservative than the rasterization: far enough means free
    assert free[exact > chk.margin].all()


@pytest.mark.slow
@CASES
@given(
    seed=st.integers(0, 2**31 - 1),
    res=st.sampled_from([0.05, 0.1]),
    ds=st.sampled_from([0.05, 0.1, 0.6]),
    piece=st.sampled_from([0.5, 5.0]),
)
def test_checked_motion_is_exactly_free_throughout(seed, res, ds, piece):
    rng, polys, occ = world(seed, res)
    chk = FootprintChecker(occ, None, VEH, pose_step=ds, kappa_max=VEH.max_curvature, polygons=polys, piece=piece)
    for start in near_poses(rng, polys, 30, band=1.0):
        if not chk.pose_free(start):
            continue
        kappa = float(rng.choice([-1.0, -0.5, 0.0, 0.5, 1.0])) * VEH.max_curvature
        length = float(rng.uniform(0.2, 3.0)) * float(rng.choice([-1, 1]))
        n = int(math.ceil(abs(length) / ds))
        checked = arc_poses(start, np.arange(1, n + 1) * (length / n), kappa)
        if chk.first_collision(checked) < n:
            continue
        dense = arc_poses(start, np.linspace(0.0, length, int(abs(length) / 0.005) + 2), kappa)
        assert exact_clearance(dense, polys).min() > 0


@pytest.mark.slow
@CASES
@given(seed=st.integers(0, 2**31 - 1), res=st.sampled_from([0.05, 0.2]), ds=st.sampled_from([0.025, 0.3]))
def test_a_free_pose_passes_exactly_when_its_boundary_clears_d(seed, res, ds):
    """The grid only speeds the check up: for a pose not overlapping anything, pass <=> exact distance > d."""
    rng, polys, occ = world(seed, res)
    chk = FootprintChecker(occ, None, VEH, pose_step=ds, kappa_max=VEH.max_curvature, polygons=polys)
    poses = near_poses(rng, polys, 40, band=chk.threshold + 0.3)
    poses = poses[exact_clearance(poses, polys) > 0]
    for p in poses:
        passed = chk.first_collision(p[None, :]) == 1
        assert passed == (chk.pose_clearance(p) > chk.threshold)


def test_some_motions_pass_and_some_fail():
    """The motion property above is not vacuous: over these seeds, checked motions both pass and fail."""
    passed = failed = 0
    for seed in range(10):
        rng, polys, occ = world(seed, 0.1)
        chk = FootprintChecker(occ, None, VEH, pose_step=0.1, kappa_max=VEH.max_curvature, polygons=polys)
        for start in near_poses(rng, polys, 20, band=1.0):
            if not chk.pose_free(start):
                continue
            checked = arc_poses(start, np.arange(1, 21) * 0.1, VEH.max_curvature)
            if chk.first_collision(checked) == 20:
                passed += 1
            else:
                failed += 1
    assert passed > 5 and failed > 5


def test_small_obstacle_inside_the_rectangle_is_found():
    """An obstacle wholly inside the body is far from its boundary; pose_free still refuses it."""
    pebble = np.array([[5.0, 5.0], [5.1, 5.0], [5.1, 5.1], [5.0, 5.1]])
    occ = build_occupancy(GridSpec(SIZE, SIZE, 0.05), [pebble], 1.1)
    chk = FootprintChecker(occ, None, VEH, pose_step=0.05, kappa_max=VEH.max_curvature, polygons=[pebble])
    pose = np.array([4.0, 5.05, 0.0])  # rear axle 1 m behind the pebble, which is on the centerline
    assert chk.first_collision(pose[None, :]) == 1  # boundary alone: clear
    assert not chk.pose_free(pose)
    assert chk.pose_free(np.array([4.0, 8.0, 0.0]))
    # and the car inside a big obstacle: no obstacle vertex inside the car, but a car corner inside the obstacle
    slab = np.array([[1.0, 1.0], [11.0, 1.0], [11.0, 11.0], [1.0, 11.0]])
    occ = build_occupancy(GridSpec(SIZE, SIZE, 0.05), [slab], 1.1)
    chk = FootprintChecker(occ, None, VEH, pose_step=0.05, kappa_max=VEH.max_curvature, polygons=[slab])
    assert not chk.pose_free(np.array([5.0, 6.0, 0.3]))


def test_stops_close_to_a_curb():
    """A curb 3 cm behind the rear bumper is fine for the footprint check: it is conservative by d alone."""
    curb = np.array([[0.0, 0.0], [SIZE, 0.0], [SIZE, 0.2], [0.0, 0.2]])
    occ = build_occupancy(GridSpec(SIZE, SIZE, 0.05), [curb], 1.1)
    chk = FootprintChecker(occ, None, VEH, pose_step=0.025, kappa_max=VEH.max_curvature, polygons=[curb])
    assert chk.margin == pytest.approx(0.025 * math.hypot(1 + 0.971 * VEH.max_curvature, 3.76 * VEH.max_curvature) / 2)
    y = 0.2 + VEH.rear_overhang
    assert chk.pose_free(np.array([6.0, y + 0.03, math.pi / 2]))
    assert not chk.pose_free(np.array([6.0, y + 0.02, math.pi / 2]))
    assert chk.pose_clearance(np.array([6.0, y + 0.03, math.pi / 2])) == pytest.approx(0.03)


def test_pieces_cover_the_boundary():
    """The boundary pieces are the rectangle's four sides cut into segments of at most 0.5 m."""
    a, b = boundary_pieces(VEH, 0.5)
    lengths = np.hypot(*(b - a).T)
    assert lengths.max() <= 0.5 + 1e-12
    assert lengths.sum() == pytest.approx(2 * (VEH.length + VEH.width))
    assert len(a) == 2 * (10 + 4)
    k = VEH.max_curvature
    assert body_speed_factor(VEH, k) == pytest.approx(math.hypot(1 + 0.971 * k, 3.76 * k))


def test_segment_distance_by_hand():
    p1, p2 = np.array([0.0, 0.0]), np.array([2.0, 0.0])
    assert segment_distance(p1, p2, np.array([1.0, 1.0]), np.array([1.0, 3.0])) == pytest.approx(1.0)
    assert segment_distance(p1, p2, np.array([1.0, -1.0]), np.array([1.0, 3.0])) == 0.0  # crossing
    assert segment_distance(p1, p2, np.array([3.0, 4.0]), np.array([5.0, 4.0])) == pytest.approx(math.sqrt(17.0))
    assert segment_distance(p1, p2, np.array([0.5, 0.0]), np.array([1.5, 0.0])) == 0.0  # overlapping


def test_coarse_pose_steps_cannot_jump_over_a_pole():
    """Between two checked poses a small pole would pass the bumper into the body; the motion margin catches it.

    Both poses alone have every boundary sample well clear of the pole (0.35 m ahead of the bumper, then
    0.35 m inside the body), so only the margin d = ds F / 2 for the motion between them refuses the step.
    """
    pole = np.array([[8.0, 5.7], [8.05, 5.7], [8.05, 5.75], [8.0, 5.75]])
    occ = build_occupancy(GridSpec(SIZE, SIZE, 0.05), [pole], 1.1)
    ds = 0.7
    chk = FootprintChecker(occ, None, VEH, pose_step=ds, kappa_max=VEH.max_curvature, polygons=[pole])
    x0 = 8.0 - 0.35 - VEH.front_extent
    poses = np.array([[x0, 5.0, 0.0], [x0 + ds, 5.0, 0.0]])
    assert chk.first_collision(poses) < 2
    assert exact_clearance(poses, [pole])[0] > 0.3  # the first pose alone is clear by 0.35 m


def test_a_pose_off_the_map_fails():
    """The outside of the bounds is obstacle, even for a rectangle far from every edge."""
    occ = build_occupancy(GridSpec(SIZE, SIZE, 0.05), [], 1.1)
    chk = FootprintChecker(occ, None, VEH, pose_step=0.05, kappa_max=VEH.max_curvature, polygons=[])
    assert chk.first_collision(np.array([[6.0, 6.0, 0.0]])) == 1
    assert chk.first_collision(np.array([[6.0, 6.0, 0.0], [30.0, 30.0, 0.0]])) == 1
    assert chk.first_collision(np.array([[SIZE - 3.0, 6.0, 0.0]])) == 0  # the nose sticks out

"""The compiled verification kernel (hastar_cli/native/_verify.c) is within rounding of the exact values.

Verification takes its values as bounds with a margin of 1e-9 m (:func:`hastar_cli.verify.sweep.decided`):
here every value must be within 1e-12 m of shapely's distance (obstacles) and numpy's corner test (map
edge), on rectangles placed at random against segments that cross, touch, lie inside, are points, are
1e-300 m long, and with the per-segment Lipschitz skipping on (consecutive poses) and off.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hastar_cli.geometry.vehicle import Vehicle
from hastar_cli.native import kernels
from hastar_cli.scenario.spec import VehicleSpec
from hastar_cli.verify.obstacles import ObstacleSet
from hastar_cli.verify.sweep import Compiled, bounds_clearance, rectangles

pytestmark = pytest.mark.skipif(kernels.VERIFY is None, reason="hastar_cli.native._verify not built")

VEHICLE = Vehicle.from_spec(VehicleSpec(), 0.75)
BOUNDS = (0.0, 0.0, 30.0, 20.0)


def one_window(obstacles: ObstacleSet):
    """One window holding every segment (what NearObstacles gives a small map), as Compiled takes it."""
    segs, _ = obstacles.segments()
    return segs, np.array([0, len(segs)], dtype=np.int64), np.arange(len(segs), dtype=np.int64)


def exact(poses: np.ndarray, obstacles: ObstacleSet) -> tuple[np.ndarray, np.ndarray]:
    rects = rectangles(poses, VEHICLE)
    geom = shapely.geometrycollections(list(obstacles.lines))
    return shapely.distance(shapely.polygons(rects), geom), bounds_clearance(rects, BOUNDS)


def shapes(draw, centre) -> list[np.ndarray]:
    out = []
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["box", "segment", "point", "thin", "inside"]))
        c = np.asarray(centre) + [draw(st.floats(-6, 6)), draw(st.floats(-4, 4))]
        a = draw(st.floats(0, math.pi))
        u = np.array([math.cos(a), math.sin(a)])
        n = np.array([-u[1], u[0]])
        if kind == "box":
            w, h = draw(st.floats(0.05, 3.0)), draw(st.floats(0.05, 3.0))
            out.append(np.array([c - w * u - h * n, c + w * u - h * n, c + w * u + h * n, c - w * u + h * n]))
        elif kind == "segment":  # a ring that is a segment (zero area)
            ln = draw(st.floats(0.01, 5.0))
            out.append(np.array([c, c + ln * u, c]))
        elif kind == "point":
            out.append(np.array([c, c, c]))
        elif kind == "thin":  # a rectangle 1e-300 m wide
            ln = draw(st.floats(0.01, 5.0))
            out.append(np.array([c, c + ln * u, c + ln * u + 1e-300 * n, c + 1e-300 * n]))
        else:  # small, near the centre: often inside the vehicle
            r = draw(st.floats(0.01, 0.3))
            c = np.asarray(centre) + [draw(st.floats(-1, 1)), draw(st.floats(-0.5, 0.5))]
            out.append(np.array([c - r * u, c + r * u, c + r * n]))
    return out


@st.composite
def cases(draw):
    x, y, psi = draw(st.floats(8, 22)), draw(st.floats(6, 14)), draw(st.floats(-math.pi, math.pi))
    rings = shapes(draw, (x, y))
    n = draw(st.integers(1, 40))
    step = draw(st.sampled_from([0.0, 1e-6, 0.002, 0.005]))
    turn = draw(st.floats(-0.3, 0.3))
    t = np.arange(n)
    poses = np.column_stack([x + step * t * math.cos(psi), y + step * t * math.sin(psi), psi + turn * step * t])
    return poses, rings


@settings(max_examples=200, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cases())
def test_kernel_values_are_within_rounding_of_the_exact_ones(case):
    poses, rings = case
    obstacles = ObstacleSet(rings)
    k = Compiled(VEHICLE, one_window(obstacles), BOUNDS)
    win = np.zeros(len(poses), dtype=np.int64)
    d_exact, e_exact = exact(poses, obstacles)
    rmax = float(np.hypot(*VEHICLE.corners().T).max())
    travel = np.abs(np.diff(poses[:, :2], axis=0)).sum(axis=1) + rmax * np.abs(np.diff(poses[:, 2]))
    for trans in (travel * (1 + 1e-9) + 1e-15, None):  # the Lipschitz skipping on, and off
        d, e = k(poses, trans, win)
        assert np.abs(d - d_exact).max() <= 1e-12, (d, d_exact)
        assert np.abs(e - e_exact).max() <= 1e-12


def test_a_segment_inside_the_body_is_at_distance_zero():
    obstacles = ObstacleSet([np.array([[10.0, 10.0], [10.5, 10.0], [10.0, 10.0]])])
    k = Compiled(VEHICLE, one_window(obstacles), BOUNDS)
    d, _ = k(np.array([[9.5, 10.0, 0.0]]), None, np.zeros(1, dtype=np.int64))
    assert d[0] == 0.0


@settings(max_examples=100, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    cases(),
    st.sampled_from([(1.0, 0.4), (-1.0, -0.75), (2.0, 0.0)]),
    st.booleans(),
    st.floats(0.0, 0.9),
)
def test_compiled_searches_end_on_the_motion_with_the_kernels_values(case, drive, obst, a):
    # The compiled golden-section search: its ends are poses of the step at their fractions, their values
    # the kernel's clearances there (within 1e-12 m of the exact ones), and no worse than where it started.
    from hastar_cli.geometry.vehicle import arc_poses, curvature
    from hastar_cli.verify.motion import reconstruct

    poses, rings = case
    v, delta = drive
    p0 = poses[0]
    p1 = arc_poses(p0, np.array([v * 0.5]), float(curvature(delta, VEHICLE.wheelbase)))[0]
    rows = np.array([[0.0, *p0, v, delta], [0.5, *p1, v, delta]])
    mot = reconstruct(rows, VEHICLE)
    obstacles = ObstacleSet(rings)
    k = Compiled(VEHICLE, one_window(obstacles), BOUNDS)
    b = a + 0.1
    (tc, (fc, pc)), (td, (fd, pd)) = k.golden([(obst, np.array([0]), a, b)], mot, None)[0]
    for t_, f_, p_ in ((tc, fc, pc), (td, fd, pd)):
        assert a <= t_ <= b
        assert np.abs(p_ - mot.poses(np.array([0]), np.array([t_]))[0]).max() <= 1e-12
        d_exact, e_exact = exact(p_[None, :], obstacles)
        assert abs(f_ - (d_exact[0] if obst else e_exact[0])) <= 1e-12
    g = (math.sqrt(5.0) - 1.0) / 2.0
    start = mot.poses(np.zeros(2, dtype=np.int64), np.array([b - g * (b - a), a + g * (b - a)]))
    o, e = k(start, None, np.zeros(2, dtype=np.int64))
    assert min(fc, fd) <= (o if obst else e).min() + 1e-12

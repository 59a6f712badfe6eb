"""The obstacle set built from the rings alone (numpy) says what shapely's geometries of it say.

:class:`hastar_cli.verify.obstacles.ObstacleSet` gives the compiled bounds their segments and the
near-obstacle windows their envelopes without shapely, and decides the first placement's area test without
it when a corner lies outside every polygon's envelope.  Here each is held against shapely on random rings
(points, segments, retraced and self-crossing rings, rings with repeated vertices, empty ones), and a
verification the compiled bounds decide is shown to import no shapely at all.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hastar_cli.native import kernels
from hastar_cli.verify.obstacles import ObstacleSet

SETTINGS = dict(derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def rings(draw):
    out = []
    for _ in range(draw(st.integers(0, 8))):
        kind = draw(st.sampled_from(["random", "point", "repeat", "segment", "empty"]))
        n = draw(st.integers(1, 7))
        pts = np.array(draw(st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5)), min_size=n, max_size=n)))
        if kind == "point":
            pts = np.repeat(pts[:1], n, axis=0)
        elif kind == "repeat":  # consecutive repeated vertices, and the first one again
            pts = np.concatenate([pts[:1], pts, pts[-1:], pts[:1]])
        elif kind == "segment":
            pts = np.array([pts[0], pts[-1], pts[0]])
        elif kind == "empty":
            pts = np.zeros((0, 2))
        out.append(pts)
    return out


def shapely_segments(obstacles: ObstacleSet) -> tuple[np.ndarray, np.ndarray]:
    """Every linework's segments from shapely's coordinates of it (the segments as GEOS holds them)."""
    lines = obstacles.lines
    coords, which = shapely.get_coordinates(lines, return_index=True)
    count = np.bincount(which, minlength=len(lines))
    pair = np.nonzero(which[1:] == which[:-1])[0]
    single = np.nonzero(count == 1)[0]
    first = np.cumsum(count) - count
    a = np.concatenate([coords[pair], coords[first[single]]])
    b = np.concatenate([coords[pair + 1], coords[first[single]]])
    line = np.concatenate([which[pair], single])
    order = np.argsort(line, kind="stable")
    ptr = np.concatenate([[0], np.cumsum(np.bincount(line, minlength=len(lines)))]).astype(np.int64)
    return np.hstack([a, b])[order].reshape(-1, 4), ptr


@settings(max_examples=150, **SETTINGS)
@given(rings(), rings())
def test_segments_are_the_lineworks_coordinates(polygons, drawn):
    obstacles = ObstacleSet(polygons, drawn)
    segs, ptr = obstacles.segments()
    want_segs, want_ptr = shapely_segments(obstacles)
    assert len(obstacles) == len(obstacles.lines)
    assert np.array_equal(ptr, want_ptr)
    assert np.array_equal(segs, want_segs)


@settings(max_examples=150, **SETTINGS)
@given(rings(), st.tuples(st.floats(-6, 6), st.floats(-6, 6), st.floats(0, 4), st.floats(0, 4)))
def test_near_lines_are_those_the_strtree_finds(polygons, box):
    obstacles = ObstacleSet(polygons)
    if not len(obstacles):
        return
    x, y, w, h = box
    b = (x, y, x + w, y + h)
    tree = shapely.STRtree(obstacles.lines)
    assert np.array_equal(obstacles.near_lines(b), np.sort(tree.query(shapely.box(*b))))


@settings(max_examples=200, **SETTINGS)
@given(rings(), st.tuples(st.floats(-6, 6), st.floats(-6, 6)), st.sampled_from([0.0, 1e-9, 0.5]))
def test_a_point_outside_every_envelope_is_in_no_area(polygons, point, grow):
    obstacles = ObstacleSet(polygons)
    if obstacles.outside_areas(np.array(point), grow):
        areas = obstacles.areas
        assert not shapely.intersects(areas, shapely.Point(point)).any() if len(areas) else True


def test_a_point_inside_a_polygon_is_never_called_outside():
    square = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]])
    twice = np.concatenate([square, square])  # a doubly wound ring: shapely's area is the square
    for ring in (square, twice):
        assert not ObstacleSet([ring]).outside_areas(np.array([2.0, 2.0]), 0.0)
    assert ObstacleSet([square]).outside_areas(np.array([5.0, 2.0]), 0.5)
    assert not ObstacleSet([square]).outside_areas(np.array([4.4, 2.0]), 0.5)
    assert not ObstacleSet([square + np.nan]).outside_areas(np.array([5.0, 2.0]), 0.0)
    assert ObstacleSet([square[[0, 2]]]).outside_areas(np.array([2.0, 2.0]), 0.0)  # a wall of 2 vertices


DECIDED = r"""
import math, sys
import numpy as np
from hastar_cli.geometry.vehicle import Vehicle, arc_poses, curvature
from hastar_cli.verify.path import verify_path

veh = Vehicle(2.6, 4.5, 1.8, 0.9, 0.6)
rows, pose, t = [], np.array([5.0, 5.0, 0.3]), 0.0
rows.append([0.0, *pose, 1.0, 0.4])
for p in arc_poses(pose, 0.1 * np.arange(1, 31), float(curvature(0.4, veh.wheelbase))):
    t += 0.1
    rows.append([t, *p, 1.0, 0.4])
path = np.array(rows)
box = np.array([[12.0, 12.0], [14.0, 12.0], [14.0, 13.0], [12.0, 13.0]])
rep = verify_path(path, veh, [box, box + [-9.0, 0.5]], (0.0, 0.0, 30.0, 20.0), path[0, 1:4], path[-1, 1:4],
                  (0.3, 0.05), (1,))
assert rep.passed, rep.failures()
print(rep.distance_evaluations, "shapely" in sys.modules)
"""


@pytest.mark.skipif(kernels.VERIFY is None, reason="hastar_cli.native._verify not built")
def test_a_verification_the_bounds_decide_imports_no_shapely():
    out = subprocess.run([sys.executable, "-c", DECIDED], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["0", "False"]


PAPER_WITHOUT_SHAPELY = r"""
import sys
from hastar_cli.scenario.loader import load_scenario

problem = load_scenario(sys.argv[1]).to_problem()  # the loader checks the rings with shapely
for name in [m for m in sys.modules if m == "shapely" or m.startswith("shapely.")]:
    del sys.modules[name]


class Block:
    def find_spec(self, name, path=None, target=None):
        if name == "shapely" or name.startswith("shapely."):
            raise ImportError("shapely is not to be imported here")


sys.meta_path.insert(0, Block())
from hastar_cli.planning.planner import plan

r = plan(problem)
print(r.status.value, r.verification.passed, r.verification.distance_evaluations)
"""


@pytest.mark.skipif(kernels.VERIFY is None, reason="hastar_cli.native._verify not built")
def test_planning_the_paper_lot_needs_no_shapely_after_loading():
    from conftest import PAPER

    out = subprocess.run(
        [sys.executable, "-c", PAPER_WITHOUT_SHAPELY, str(PAPER)], capture_output=True, text=True, check=True
    ).stdout
    assert out.split() == ["success", "True", "0"]

"""Regression tests for the four ways to a wrong "verified" (issue 14, items 1-4), each from its cause.

1. a repair that drops drawn edges (a spike whose return edge crosses the outgoing one by 1e-13 m);
2. zero-area obstacles lost in a union (a rectangle 1e-300 m wide, a ring that is a segment or a point);
3. direction read from the chord and the wrapped heading change (a forward 270 degree arc);
4. the rows' own v ignored when the step's arc is reconstructed (the short reverse arc swept for rows that
   drove the long way round forward).

Every path here is also checked by this file's own test of the rectangle against the obstacles as drawn.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.geometry.vehicle import Vehicle, arc_poses, curvature
from hastar_cli.scenario.loader import parse_scenario
from hastar_cli.scenario.spec import VehicleSpec
from hastar_cli.verify.path import body_clearance, verify_path

VEHICLE = Vehicle.from_spec(VehicleSpec(), 0.75)
WB = VEHICLE.wheelbase
KMAX = VEHICLE.max_curvature
BOUNDS = (0.0, 0.0, 40.0, 40.0)


def straight(x0: float, x1: float, y: float, v: float = 1.0, dt: float = 0.1) -> np.ndarray:
    """Rows t, x, y, psi, v, delta driving straight along +x (v > 0) or backwards along +x at heading pi."""
    n = int(round(abs(x1 - x0) / (abs(v) * dt)))
    t = np.arange(n + 1) * dt
    x = x0 + np.sign(x1 - x0) * abs(v) * t
    psi = 0.0 if v > 0 else math.pi
    return np.column_stack([t, x, np.full_like(t, y), np.full_like(t, psi), np.full_like(t, v), np.zeros_like(t)])


def run(path, polygons, directions=(-1, 1), drawn=(), bounds=BOUNDS):
    return verify_path(
        path, VEHICLE, polygons, bounds, path[0, 1:4], path[-1, 1:4], (0.3, 0.05), directions, drawn=drawn
    )


def touches_as_drawn(path: np.ndarray, rings: list[np.ndarray], substeps: int = 50) -> bool:
    """Own check: the rectangle at every row and along each row's constant-steer arc against the rings'
    edges and their even-odd interiors (shapely, rings as written)."""
    lines = [
        shapely.LineString(np.vstack([r, r[:1]])) if len(np.unique(r, axis=0)) > 1 else shapely.Point(r[0])
        for r in rings
    ]
    areas = [shapely.make_valid(shapely.Polygon(r)) for r in rings if len(r) >= 3]
    geoms = lines + areas
    for i in range(len(path) - 1):
        t, x, y, psi, v, d = path[i]
        dt = path[i + 1, 0] - t
        poses = arc_poses(np.array([x, y, psi]), v * dt * np.linspace(0, 1, substeps + 1), float(curvature(d, WB)))
        for p in poses:
            c, s = math.cos(p[2]), math.sin(p[2])
            loc = VEHICLE.corners()
            body = shapely.Polygon(
                np.column_stack([p[0] + c * loc[:, 0] - s * loc[:, 1], p[1] + s * loc[:, 0] + c * loc[:, 1]])
            )
            if any(body.intersects(g) for g in geoms):
                return True
    return False


# ----------------------------------------------------------------------------------- 1. repair


SPIKE_EPS = [0.0, 1e-13, 1e-11, 1e-9]


def spike_wall(eps: float, x: float = 20.0) -> list[list[float]]:
    """A footing block at the bottom and a 'wall' drawn as a spike up to y = 39 and back, the return edge
    crossing the outgoing one by ``eps`` (a CAD export)."""
    return [
        [x - 1, 0.5],
        [x + 1, 0.5],
        [x + 1, 1.5],
        [x, 1.5],
        [x, 39.0],
        [x + eps, 39.0],
        [x - eps, 1.5],
        [x - 1, 1.5],
    ]


@pytest.mark.slow
@pytest.mark.parametrize("eps", SPIKE_EPS)
def test_a_path_through_a_crossing_spike_is_not_verified(eps):
    """The repaired cover reaches the spike's tip, and the drawn edges are checked too."""
    doc = {
        "map": {"bounds": list(BOUNDS), "resolution": 0.1, "obstacles": [spike_wall(eps)]},
        "start": {"x": 5, "y": 30, "psi": 0},
        "goal": {"x": 35, "y": 30, "psi": 0},
    }
    sc = parse_scenario(yaml.safe_dump(doc), "spike.yaml")
    cover = shapely.union_all([shapely.Polygon(p) for p in sc.map.polygons()])
    assert cover.covers(shapely.LineString([(20.0, 1.5), (20.0, 39.0)]))
    path = straight(5.0, 35.0, 30.0)
    assert touches_as_drawn(path, [np.array(spike_wall(eps))])
    rep = run(path, sc.map.polygons(), drawn=sc.map.drawn())
    assert not rep.check("collision").passed
    # the drawn edges alone already stop it (verification does not rest on the repair)
    rep = run(path, [], drawn=[np.array(spike_wall(eps))])
    assert not rep.check("collision").passed


def test_plan_never_drives_through_a_crossing_spike():
    """End to end: the planner goes round the spike's tip or finds nothing; it never drives through it."""
    from hastar_cli.planning.planner import plan

    doc = {
        "map": {
            "bounds": [0, 0, 30, 20],
            "resolution": 0.1,
            "obstacles": [[[14, 0], [16, 0], [16, 1], [15, 1], [15, 20], [15 + 1e-13, 20], [15 - 1e-13, 1], [14, 1]]],
        },
        "vehicle": {"wheelbase": 2.896, "length": 4.878, "width": 1.935},
        "planner": {
            "speed": 1.0,
            "directions": "forward",
            "collision": "footprint",
            "heuristic": "max",
            "analytic_expansion": True,
            "max_expansions": 3000,
        },
        "start": {"x": 5, "y": 5, "psi": 0},
        "goal": {"x": 25, "y": 5, "psi": 0},
    }
    sc = parse_scenario(yaml.safe_dump(doc), "spike.yaml")
    r = plan(sc)
    assert r.status != "success" or not touches_as_drawn(r.path, [np.array(doc["map"]["obstacles"][0])])
    assert r.status != "success"  # the wall spans the lot: there is no way round


# ------------------------------------------------------------------------------- 2. zero area


THIN = [1e-300, 1e-200, 1e-30, 1e-16]


@pytest.mark.parametrize("width", THIN)
@pytest.mark.parametrize("others", [0, 1, 50])
def test_a_wall_as_thin_as_a_float_is_still_a_wall(width, others):
    """A rectangle whose corners collapse to a segment in floating point is kept as that segment, whatever
    else is in the map (a union of polygons used to drop it when other obstacles existed)."""
    doc = {
        "map": {
            "bounds": list(BOUNDS),
            "resolution": 0.1,
            "obstacles": [{"center": [20, 20], "size": [width, 40], "heading": 0.0}]
            + [{"center": [1.0 + 0.7 * (i % 10), 38.0 - 0.7 * (i // 10)], "size": [0.3, 0.3]} for i in range(others)],
        },
        "start": {"x": 5, "y": 20, "psi": 0},
        "goal": {"x": 35, "y": 20, "psi": 0},
    }
    sc = parse_scenario(yaml.safe_dump(doc), "thin.yaml")
    path = straight(5.0, 35.0, 20.0)
    rep = run(path, sc.map.polygons())
    assert not rep.check("collision").passed and rep.min_clearance == 0.0
    pose = np.array([[20.0 - 3.0, 20.0, 0.0]])  # the body across the wall
    assert body_clearance(pose, VEHICLE, sc.map.polygons(), BOUNDS)[0] == 0.0
    near = np.array([[20.0 - VEHICLE.front_extent - 0.25, 20.0, 0.0]])  # 0.25 m short of it
    assert body_clearance(near, VEHICLE, sc.map.polygons(), BOUNDS)[0] == pytest.approx(0.25, abs=1e-9)


@pytest.mark.parametrize(
    "ring",
    [
        [[20.0, 5.0], [20.0, 35.0], [20.0, 5.0]],  # a segment given as a ring
        [[20.0, 5.0], [20.0, 20.0], [20.0, 35.0], [20.0, 20.0]],  # collinear, retraced
        [[20.0, 20.0]] * 3,  # a point
    ],
)
def test_degenerate_rings_given_to_verification_are_obstacles(ring):
    ring = np.array(ring)
    path = straight(5.0, 35.0, 20.0)
    assert not run(path, [ring, np.array([[1.0, 1.0], [2.0, 1.0], [2.0, 2.0]])]).check("collision").passed
    assert not run(path, [], drawn=[ring]).check("collision").passed


@pytest.mark.parametrize(
    "walls",
    [
        [[[15.0, 0.0], [15.0, 12.0]], [[20.0, 20.0], [20.0, 8.0]]],  # two walls drawn as 2-point lines
        [[[15.0, 0.0], [15.0, 6.0], [15.0, 12.0]]],  # collinear vertices
        [[[15.0, 0.0], [15.0, 12.0], [12.0, 12.0], [18.0, 12.0], [15.0, 12.0]]],  # a T of retraced edges
    ],
)
def test_walls_drawn_as_lines_are_planned_around(walls):
    """A ring that encloses no area is loaded as the wall of no thickness it draws (with a warning), and a
    plan across the lot goes round it: the returned path verifies and touches no drawn edge."""
    from hastar_cli.planning.planner import plan

    doc = {
        "map": {"bounds": [0, 0, 30, 20], "resolution": 0.1, "obstacles": walls},
        "vehicle": {"wheelbase": 2.896, "length": 4.878, "width": 1.935},
        "planner": {"collision": "footprint", "directions": "both", "heuristic": "max", "analytic_expansion": True},
        "start": {"x": 5, "y": 5, "psi": 0},
        "goal": {"x": 25, "y": 5, "psi": 0},
    }
    sc = parse_scenario(yaml.safe_dump(doc), "walls.yaml")
    ambiguous = [w for w in walls if len(w) > 2]  # a 2-point line is a wall as plainly as it can be drawn
    assert len(sc.map.repairs()) == len(ambiguous) and all("encloses no area" in n for n in sc.map.repairs())
    r = plan(sc)
    assert r.status == "success" and r.verification is not None and r.verification.passed
    assert not touches_as_drawn(r.path, [np.array(w) for w in walls])
    assert r.path[:, 1].min() < 15.0 < r.path[:, 1].max()  # it did cross the line of the first wall


def test_validate_distances_agree_for_a_start_touching_a_thin_wall(tmp_path):
    """The message must not call a start in collision and its body clear, nor ask to move it a negative
    distance: both distances see the thin wall."""
    doc = {
        "map": {
            "bounds": list(BOUNDS),
            "resolution": 0.1,
            "obstacles": [
                {"center": [20, 20], "size": [1e-300, 40], "heading": 0.0},
                {"center": [2, 38], "size": [1, 1]},
            ],
        },
        "start": {"x": 20.0 - VEHICLE.front_extent, "y": 20.0, "psi": 0.0},
        "goal": {"x": 10, "y": 5, "psi": 0},
    }
    for collision in ("centerline", "footprint"):
        doc["planner"] = {"collision": collision}
        f = tmp_path / f"touch_{collision}.yaml"
        f.write_text(yaml.safe_dump(doc))
        r = CliRunner().invoke(app, ["validate", str(f)])
        assert r.exit_code == 2, r.stdout + r.stderr
        msg = r.stderr
        assert "in collision" in msg
        assert " m clear" not in msg.split("in collision", 1)[1] or "overlaps" in msg, msg
        assert "move it -" not in msg, msg


# ------------------------------------------------------------------------------- 3. direction


def arc_rows(turn: float, v: float, delta: float, rows: int, start=(20.0, 20.0, 0.0)) -> np.ndarray:
    """``rows`` + 1 rows along one constant-steer arc turning ``turn`` radians of heading (signed by v's
    direction and delta), rows as far apart as ``turn / rows``."""
    k = float(curvature(delta, WB))
    s_total = turn / abs(k) * np.sign(v)
    s = s_total * np.arange(rows + 1) / rows
    poses = arc_poses(np.array(start), s, k)
    t = np.abs(s) / abs(v)
    return np.column_stack([t, poses, np.full(rows + 1, v), np.full(rows + 1, delta)])


@pytest.mark.slow
@settings(max_examples=60, deadline=None)
@given(turn=st.floats(0.05, 2 * math.pi - 0.05), rows=st.integers(1, 4), left=st.booleans())
def test_forward_arcs_of_any_turn_fail_a_reverse_only_check(turn, rows, left):
    """Any turn angle between two rows (rows far apart): direction is the motion's own sign."""
    delta = 0.75 if left else -0.75
    fwd = arc_rows(turn, 1.0, delta, rows)
    assert not run(fwd, [], directions=(-1,)).check("direction").passed
    assert run(fwd, [], directions=(1,)).check("direction").passed
    rev = arc_rows(turn, -1.0, delta, rows)
    assert run(rev, [], directions=(-1,)).check("direction").passed
    assert not run(rev, [], directions=(1,)).check("direction").passed


@pytest.mark.parametrize("rows", [1, 2, 3])
def test_a_full_circle_between_rows_is_a_motion(rows):
    """Rows that return to where they started after a full circle are not standing still."""
    path = arc_rows(2 * math.pi, 1.0, 0.75, rows)
    rep = run(path, [], directions=(-1,))
    assert not rep.check("direction").passed
    assert rep.placements > 100  # the circle is swept, not a standstill


# ----------------------------------------------------------------------------- 4. v and the arc


def test_rows_that_drove_the_long_way_round_are_swept_the_long_way():
    """Two rows 270 degrees apart on a forward full-lock arc, delta written rounded so the row's own arc
    misses the next row: the circle through both rows driven forward (as v says) is the long way round,
    and an obstacle on that part of the circle is hit."""
    path = arc_rows(math.radians(270), 1.0, 0.75, 1)
    path[:, 5] = 0.7499  # rounded in the file: the row's own arc now misses by 2.5 cm
    r = 1.0 / float(curvature(0.75, WB))
    block = np.array(
        [
            [20 + r - 0.3, 20 + r - 0.3],
            [20 + r + 0.3, 20 + r - 0.3],
            [20 + r + 0.3, 20 + r + 0.3],
            [20 + r - 0.3, 20 + r + 0.3],
        ]
    )  # on the forward (left, counter-clockwise) quarter only
    rep = run(path, [block])
    assert not rep.check("collision").passed
    assert rep.check("direction").passed  # forward, as v says, in a both-directions lot
    exact = arc_rows(math.radians(270), 1.0, 0.75, 1)
    assert touches_as_drawn(exact, [block])


def test_rows_moving_against_their_own_v_fail_direction():
    """A straight step backwards with v > 0: no arc tangent to the heading explains both."""
    path = straight(10.0, 20.0, 20.0)
    path[:, 1] = path[::-1, 1]  # x decreasing at heading 0: reverse motion
    path[:, 4] = 1.0
    rep = run(path, [], directions=(-1, 1))
    assert not rep.check("direction").passed and "own v" in rep.check("direction").detail
    path[:, 4] = np.nan  # v not given: the motion decides (reverse), allowed
    assert run(path, [], directions=(-1, 1)).check("direction").passed

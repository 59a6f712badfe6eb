"""Start or goal in collision, goal outside the map, goal unreachable: clear messages, right numbers, right exits.

Lot used here (20 x 10 m, 0.1 m cells): a wall along y in [6, 7].  A pose at
heading 0 and height y, far from the map's sides, has its centerline (the
segment from rear to front bumper) exactly 6 - y from the wall, and its body
6 - y - 0.9675 from it.
"""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.errors import PoseInCollision, ScenarioError
from hastar_cli.planning.planner import build_world, check_endpoints, plan
from hastar_cli.scenario.loader import parse_scenario

WALL = """
map: {{bounds: [0, 0, 20, 10], resolution: 0.1, obstacles: [[[0, 6], [20, 6], [20, 7], [0, 7]]]}}
planner: {{speed: 1.0}}
start: {{x: 5, y: {y}, psi: 0}}
goal: {{x: 12, y: 2, psi: 0}}
"""


def world_at(y: float):
    return build_world(parse_scenario(WALL.format(y=y), "wall.yaml"))


@pytest.mark.parametrize("y", [4.60, 4.75, 4.85, 4.905, 4.925, 4.95, 5.0, 5.3])
def test_start_in_collision_reports_the_true_clearance_and_a_shortfall_that_frees_it(y):
    w = world_at(y)
    R = w.occupancy.inflation_radius
    two_h = 2 * w.occupancy.grid.half_diagonal
    try:
        check_endpoints(w, "wall.yaml")
    except PoseInCollision as exc:
        assert exc.which == "start" and exc.field == "start"
        assert exc.clearance == pytest.approx(6.0 - y, abs=1e-9)  # the centerline's exact distance to the wall
        assert exc.required == pytest.approx(R + two_h)
        short = float(str(exc).split("move it ")[1].split(" m")[0])
        assert short > 0  # the old message said "short by -0.023 m" for y = 4.905
        assert short == pytest.approx(R + two_h - (6.0 - y), abs=1e-3)
        body = 6.0 - y - 0.9675
        if body > 0:
            shown = float(str(exc).split("the vehicle body itself is ")[1].split(" m")[0])
            assert shown == pytest.approx(body, abs=6e-4)
        else:
            assert "the vehicle body itself overlaps an obstacle" in str(exc)
        # Moving the pose by the reported amount (rounded up) frees it.
        check_endpoints(world_at(y - short - 1e-3), "wall.yaml")
    else:
        # Only a pose whose centerline clears R can pass the check.
        assert 6.0 - y > R


def test_a_centerline_within_the_inflation_radius_always_collides():
    w = world_at(5.0)
    R = w.occupancy.inflation_radius
    for y in np.linspace(6.0 - R + 1e-3, 5.9, 7):
        with pytest.raises(PoseInCollision):
            check_endpoints(world_at(float(y)))


def test_start_overlapping_the_wall_says_so():
    with pytest.raises(PoseInCollision) as info:
        check_endpoints(world_at(6.5), "wall.yaml")
    msg = str(info.value)
    assert msg.startswith("wall.yaml: start: start pose (5, 6.5, 0) is in collision: its centerline crosses")
    assert "the vehicle body itself overlaps an obstacle" in msg


def test_goal_in_collision_names_the_goal():
    sc = parse_scenario(WALL.format(y=2).replace("goal: {x: 12, y: 2", "goal: {x: 12, y: 5.5"), "wall.yaml")
    with pytest.raises(PoseInCollision) as info:
        plan(sc, source="wall.yaml")
    assert info.value.which == "goal"
    assert str(info.value).startswith("wall.yaml: goal: goal pose (12, 5.5, 0) is in collision")


def test_goal_outside_the_bounds_is_invalid_input():
    with pytest.raises(ScenarioError) as info:
        parse_scenario(WALL.format(y=2).replace("goal: {x: 12, y: 2", "goal: {x: 25, y: 2"), "wall.yaml")
    assert info.value.field == "goal"
    assert "goal (25, 2) is outside the map bounds [0, 0, 20, 10]" in str(info.value)


def test_cli_exit_2_for_collision(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(WALL.format(y=5.5))
    r = CliRunner().invoke(app, ["plan", str(p), "--out", str(tmp_path / "out"), "--no-render"])
    assert r.exit_code == 2
    # one line for the mistake (an interpreted build also prints its one "note:" line about speed first)
    errors = [line for line in r.stderr.splitlines() if not line.startswith("note: ")]
    assert len(errors) == 1 and errors[0].startswith(f"{p}: start: start pose (5, 5.5, 0) is in collision")
    assert not (tmp_path / "out").exists()


# A closed garage: the goal pose inside is free, but walls on all four sides
# leave no way in.  Outside, an open 60 x 40 m lot with a fine revisit lattice,
# so the search never runs out of places to try.
GARAGE = """
map:
  bounds: [0, 0, 60, 40]
  resolution: 0.1
  obstacles:
    - [[40, 10], [52, 10], [52, 10.3], [40, 10.3]]
    - [[40, 17.7], [52, 17.7], [52, 18], [40, 18]]
    - [[40, 10], [40.3, 10], [40.3, 18], [40, 18]]
    - [[51.7, 10], [52, 10], [52, 18], [51.7, 18]]
planner: {{speed: 1.0, max_expansions: {n}, time_limit: {t}, xy_cell: 0.2, heading_cell: 0.03}}
start: {{x: 10, y: 30, psi: 0}}
goal: {{x: 44, y: 14, psi: 0}}
"""


def test_unreachable_goal_ends_with_no_path_at_max_expansions():
    sc = parse_scenario(GARAGE.format(n=300, t=60), "garage.yaml")
    res = plan(sc)  # the goal pose itself passes check_endpoints
    assert res.status == "no_path"
    assert res.reason == "max_expansions (300) reached"
    assert res.expansions == 300
    assert res.verification is None


@pytest.mark.slow
def test_unreachable_goal_ends_with_no_path_within_the_time_limit():
    sc = parse_scenario(GARAGE.format(n=100_000_000, t=0.5), "garage.yaml")
    res = plan(sc)
    assert res.status == "no_path" and res.reason == "time_limit (0.5 s) reached"
    # The limit is checked before every expansion (each takes about a millisecond here),
    # so the search stops just after 0.5 s; the bound below only guards against a hang.
    assert 0.5 <= res.search_time_s < 0.5 + 2.0


def test_cli_exit_1_for_no_path_and_partial_files(tmp_path):
    p = tmp_path / "garage.yaml"
    p.write_text(GARAGE.format(n=200, t=60))
    out = tmp_path / "out"
    r = CliRunner().invoke(app, ["plan", str(p), "--out", str(out), "--no-render"])
    assert r.exit_code == 1
    assert r.stdout.startswith("no_path: ") and "(max_expansions (200) reached)" in r.stdout
    assert (out / "partial_path.csv").is_file() and not (out / "path.csv").exists()

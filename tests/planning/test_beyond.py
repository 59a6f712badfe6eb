"""Planner options beyond the paper: directions, costs, heuristics, analytic expansion, the curb lot.

Fixtures drawn small:

    parallel lot (20 m x 10 m), car driving +x:

        y=10 +---------------------------------------------+
             |                 start ->                    |   street
        y=2.4|  [ rear car ]                 [ front car ] |
             |  [  4.7 m   ]  <- 7.0 m slot -> [  4.7 m  ] |
        y=0.2+=============================================+   curb
"""

from __future__ import annotations

import hashlib
import math

import numpy as np
import pytest
import yaml
from conftest import PAPER, SCENARIOS, exact_path_check
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.errors import PoseInCollision
from hastar_cli.planning.planner import build_world, check_endpoints, directions_of, plan
from hastar_cli.scenario.loader import load_scenario, scenario_from_data

runner = CliRunner()
TPCAP_CAR = {"wheelbase": 2.8, "length": 4.689, "width": 1.942, "rear_overhang": 0.929}

#: sha256 of path.csv / steering.csv of the paper scenario, planned by main before this work.
PAPER_PATH_SHA = "74fd2076a60ab49ce0197450d0a5fe0aba2003617285b3f7848722ab9847338e"
PAPER_STEERING_SHA = "ca9f7957e5921e582db333f0573dd5d02bb746bbbe9fd99d8ea4415eb129c32a"


def parallel_lot(**planner) -> dict:
    gap = 7.0
    rear_c = 0.3 + 2.35
    front_c = rear_c + 4.7 + gap
    goal_x = rear_c + 2.35 + (gap - TPCAP_CAR["length"]) / 2 + TPCAP_CAR["rear_overhang"]
    return {
        "name": "parallel_lot",
        "map": {
            "bounds": [0.0, 0.0, 20.0, 10.0],
            "resolution": 0.05,
            "obstacles": [
                [[0, 0], [20, 0], [20, 0.2], [0, 0.2]],
                {"center": [rear_c, 1.4], "size": [4.7, 1.9], "heading": 0.0},
                {"center": [front_c, 1.4], "size": [4.7, 1.9], "heading": 0.0},
            ],
        },
        "vehicle": TPCAP_CAR,
        "planner": {
            "speed": -1.0,
            "steering_angles": [-0.75, -0.375, 0.0, 0.375, 0.75],
            "collision": "footprint",
            "directions": "both",
            "heuristic": "max",
            "heuristic_weight": 2.0,
            "direction_switch_cost": 2.0,
            "analytic_expansion": True,
            "time_limit": 60.0,
            "goal_tolerance": {"position": 0.02, "heading": 0.01},  # only the analytic curve gets there
            **planner,
        },
        "start": {"x": 4.0, "y": 5.0, "psi": 0.0},
        "goal": {"x": goal_x, "y": 1.4, "psi": 0.0},
    }


# ------------------------------------------------------------------------------------------ the paper


def test_paper_default_result_is_unchanged(paper_result):
    from hastar_cli.io.folders import PATH_HEADER, STEERING_HEADER, csv_text

    path = csv_text(PATH_HEADER, paper_result.path)
    steer = csv_text(STEERING_HEADER, paper_result.steering, int_cols=(0,))
    assert hashlib.sha256(path.encode()).hexdigest() == PAPER_PATH_SHA
    assert hashlib.sha256(steer.encode()).hexdigest() == PAPER_STEERING_SHA
    assert paper_result.gear_changes == 0


def test_paper_defaults_spelled_out_give_the_same_path(paper_scenario, paper_result):
    spec = paper_scenario.planner.model_copy(
        update={
            "collision": "centerline",
            "directions": "reverse",
            "reverse_cost": 1.0,
            "direction_switch_cost": 0.0,
            "heuristic": "quadratic",
            "analytic_expansion": False,
            "partial_branches": False,
        }
    )
    r = plan(paper_scenario.model_copy(update={"planner": spec}))
    assert np.array_equal(r.path, paper_result.path) and r.expansions == paper_result.expansions


def test_directions_of_follows_the_option(paper_scenario):
    spec = paper_scenario.planner
    assert directions_of(spec) == (-1,)
    assert directions_of(spec.model_copy(update={"speed": 2.0})) == (1,)  # reverse = the speed as given
    assert directions_of(spec.model_copy(update={"directions": "forward"})) == (1,)
    assert directions_of(spec.model_copy(update={"directions": "both"})) == (-1, 1)
    assert spec.model_copy(update={"directions": "both", "speed": 1.5}).speeds == [-1.5, 1.5]


# ------------------------------------------------------------------------------------------ both directions


@pytest.fixture(scope="module")
def parallel_result():
    sc = scenario_from_data(parallel_lot())
    return sc, plan(sc)


def test_both_directions_parks_in_a_parallel_slot(parallel_result):
    sc, r = parallel_result
    assert r.success, r.reason
    assert r.verification.passed
    v = r.path[:, 4]
    assert (v > 0).any() and (v < 0).any()  # it drives forward past the slot, then backs in
    assert r.gear_changes >= 1
    assert r.gear_changes == int(np.count_nonzero(np.diff(np.sign(r.steering[:, 4]))))
    # analytic expansion: the last row is the goal itself
    assert tuple(r.path[-1, 1:3]) == (sc.goal.x, sc.goal.y)
    assert r.goal_position_error == 0.0 and r.goal_heading_error < 1e-12
    assert exact_path_check(r.path, sc) > 0.0


def test_summary_reports_gear_changes_and_the_analytic_curve(parallel_result):
    from hastar_cli.io.plan_files import summary_dict

    sc, r = parallel_result
    s = summary_dict(r, sc)
    assert s["gear_changes"] == r.gear_changes
    assert s["analytic_expansion"]["used"] is True and s["analytic_expansion"]["curve_length_m"] > 0
    assert s["verification"]["goal"]["passed"] and "tolerance 1e-06 m" in s["verification"]["goal"]["detail"]


def test_path_rows_every_time_step_plus_curve_breaks(parallel_result):
    _, r = parallel_result
    t = r.path[:, 0]
    assert (np.diff(t) > 0).all() and (np.diff(t) <= 0.1 + 1e-9).all()
    # steering rows tile the time axis
    st = r.steering
    assert st[0, 1] == 0.0 and st[-1, 2] == pytest.approx(t[-1])
    assert np.allclose(st[1:, 1], st[:-1, 2])


@pytest.mark.slow
def test_analytic_curve_on_the_paper_lot_is_reverse_only_and_exact(paper_scenario):
    d = paper_scenario.model_dump(mode="json")
    d["planner"].update(analytic_expansion=True, goal_tolerance={"position": 0.01, "heading": 0.01})
    sc = scenario_from_data(d)
    r = plan(sc)
    assert r.success and r.verification.passed and r.extra["analytic_expansion"]["used"]
    assert (r.path[:, 4] < 0).all()  # the Reeds-Shepp curve is restricted to reverse
    assert r.goal_position_error == 0.0
    assert exact_path_check(r.path, sc) > 0.0


def test_forward_only_never_reverses():
    sc = scenario_from_data(parallel_lot(directions="forward", heuristic="reeds_shepp", analytic_expansion=True))
    sc = sc.model_copy(update={"goal": sc.start.model_copy(update={"x": 15.0, "y": 6.0, "psi": 0.5})})
    r = plan(sc)
    assert r.success and r.verification.passed
    assert (r.path[:, 4] > 0).all() and r.gear_changes == 0


def test_reverse_cost_and_switch_cost_add_to_g():
    from hastar_cli.planning.heuristics import cost_model

    sc = scenario_from_data(parallel_lot(reverse_cost=2.0, direction_switch_cost=3.0, heuristic="holonomic"))
    world = build_world(sc)
    cm = cost_model(sc.planner, world.primitives, length_cost=True)
    prims = world.primitives.primitives
    rev = next(i for i, p in enumerate(prims) if p.speed < 0)
    fwd = next(i for i, p in enumerate(prims) if p.speed > 0)
    assert cm.child(0.0, 0, rev, 10) == pytest.approx(2.0 * 1.0)  # 1 m of reverse at twice the cost
    assert cm.child(0.0, -1, fwd, 10) == pytest.approx(1.0 + 3.0)  # a gear change
    assert cm.child(0.0, 1, fwd, 5) == pytest.approx(0.5)  # half a branch
    # the paper's combination needs no cost model at all (J stays bit-identical)
    assert cost_model(load_scenario(PAPER).planner, world.primitives, length_cost=False) is None


@pytest.mark.slow
def test_partial_branches_keep_the_free_part_of_a_colliding_branch():
    sc = scenario_from_data(parallel_lot(partial_branches=True))
    r = plan(sc)
    assert r.success and r.verification.passed
    assert exact_path_check(r.path, sc) > 0.0


@pytest.mark.slow
def test_search_from_the_goal_gives_a_path_from_the_start():
    sc = scenario_from_data(parallel_lot(search_from="goal", partial_branches=True))
    r = plan(sc)
    assert r.success and r.verification.passed
    assert tuple(r.path[0, 1:4]) == (sc.start.x, sc.start.y, sc.start.psi)
    assert tuple(r.path[-1, 1:3]) == (sc.goal.x, sc.goal.y)
    assert exact_path_check(r.path, sc) > 0.0
    assert r.steering[0, 1] == 0.0 and r.steering[-1, 2] == pytest.approx(r.path[-1, 0])


def test_search_from_goal_needs_both_directions_and_the_analytic_curve():
    from hastar_cli.errors import ScenarioError

    with pytest.raises(ScenarioError, match="search_from: goal needs directions: both"):
        scenario_from_data(parallel_lot(search_from="goal", analytic_expansion=False))


def test_reverse_path_drives_the_same_arcs_backwards(parallel_result):
    from hastar_cli.planning.planner import reverse_path

    sc, r = parallel_result
    back, st = reverse_path(r.path, r.steering)
    assert np.allclose(back[::-1, 1:4], r.path[:, 1:4])
    assert back[0, 0] == 0.0 and back[-1, 0] == pytest.approx(r.path[-1, 0])
    # driving the reversed path from the goal ends at the start: an exact check of every row's arc
    rev = sc.model_copy(update={"start": sc.goal, "goal": sc.start})
    assert exact_path_check(back, rev) > 0.0
    again, st2 = reverse_path(back, st)
    assert np.allclose(again, r.path) and np.allclose(st2, r.steering)


# ------------------------------------------------------------------------------------------ the curb lot


@pytest.mark.slow
def test_paper_curb_plans_with_the_footprint_check():
    sc = load_scenario(SCENARIOS / "paper_curb.yaml")
    assert sc.planner.collision == "footprint"
    r = plan(sc)
    assert r.success and r.verification.passed
    assert exact_path_check(r.path, sc) > 0.0


def test_paper_curb_centerline_goal_is_refused_at_once():
    sc = load_scenario(SCENARIOS / "paper_curb.yaml")
    sc = sc.model_copy(update={"planner": sc.planner.model_copy(update={"collision": "centerline"})})
    with pytest.raises(PoseInCollision) as err:
        check_endpoints(build_world(sc), "curb")
    assert err.value.which == "goal"
    assert "the vehicle body itself is 0.159 m clear" in str(err.value)


def test_paper_curb_centerline_cli_exits_2_with_a_collision_message(tmp_path):
    data = yaml.safe_load((SCENARIOS / "paper_curb.yaml").read_text())
    data["planner"]["collision"] = "centerline"
    f = tmp_path / "curb_centerline.yaml"
    f.write_text(yaml.safe_dump(data))
    res = runner.invoke(app, ["plan", str(f), "--out", str(tmp_path / "out"), "--no-render"])
    assert res.exit_code == 2
    assert "goal pose (13.65, 1.35, 1.5708) is in collision" in res.stderr
    assert not (tmp_path / "out").exists()


# ------------------------------------------------------------------------------------------ heuristics


def test_holonomic_heuristic_by_hand():
    """Open 20 x 10 m lot: just below the straight-line distance (a lower bound: the grid's 2.75 % and two
    cell diagonals taken off); a wall makes it go round; a sealed box is inf."""
    from hastar_cli.planning.heuristics import HolonomicHeuristic
    from hastar_cli.planning.occupancy import GridSpec, build_occupancy

    grid = GridSpec(20.0, 10.0, 0.05)
    occ = build_occupancy(grid, [], 1.0)
    h = HolonomicHeuristic(occ, np.array([15.0, 5.0, 0.0]), need=0.9)
    d = h(np.array([[5.0, 5.0, 0.0], [15.0, 5.0, 1.0], [5.0, 2.0, 0.0]]))
    assert 10.0 - 1.1 <= d[0] <= 10.0
    assert d[1] == 0.0
    assert math.hypot(10, 3) - 1.2 <= d[2] <= math.hypot(10, 3)
    wall = [np.array([[9.9, 0.0], [10.1, 0.0], [10.1, 8.0], [9.9, 8.0]])]
    h = HolonomicHeuristic(build_occupancy(grid, wall, 1.0), np.array([15.0, 2.0, 0.0]), need=0.9)
    around = math.hypot(5, 7.0) * 2  # up to the gap above the wall and down again
    assert around - 2.0 <= h(np.array([[5.0, 2.0, 0.0]]))[0] <= around
    box = [
        np.array([[12.0, 1.0], [18.0, 1.0], [18.0, 9.0], [12.0, 9.0]]),
    ]
    h = HolonomicHeuristic(build_occupancy(grid, box, 1.0), np.array([15.0, 5.0, 0.0]), need=0.9)
    assert h(np.array([[5.0, 5.0, 0.0]]))[0] == math.inf


def test_reeds_shepp_heuristic_is_the_rs_length():
    from hastar_cli.planning import reeds_shepp
    from hastar_cli.planning.heuristics import ReedsSheppHeuristic

    goal = np.array([3.0, 1.0, 0.5])
    poses = np.array([[0.0, 0.0, 0.0], [5.0, -2.0, 3.0]])
    for d in ("both", "reverse", "forward"):
        h = ReedsSheppHeuristic(goal, 3.0, d)(poses)
        assert h == pytest.approx([reeds_shepp.path_length(p, goal, 3.0, d) for p in poses])


def test_analytic_rows_end_exactly_on_a_known_curve():
    """A quarter circle at full lock, reverse: rows every 0.1 s and one at the end (pi R / 2 = 4.727 m)."""
    from hastar_cli.planning.analytic import Shot, shot_rows

    R = 2.8 / math.tan(0.75)
    goal = np.array([R, R, math.pi / 2])  # a left quarter circle, forward, from the origin
    shot = Shot(np.zeros(3), goal, ((1 / R, math.pi * R / 2),), (0.75,), math.pi * R / 2, "L+")
    t, poses, v, d, steer = shot_rows(shot, 0.0, -1.0, 0.1)
    assert len(t) == int(math.floor(math.pi * R / 2 / 0.1)) + 1
    assert t[-1] == pytest.approx(math.pi * R / 2) and np.allclose(poses[-1], goal)
    assert (v == 1.0).all() and (d == 0.75).all()
    assert steer == [[0.0, pytest.approx(math.pi * R / 2), 0.75, 1.0]]


def test_footprint_endpoint_message_says_how_close():
    sc = load_scenario(SCENARIOS / "paper_curb.yaml")
    y = 0.2 + (sc.vehicle.length - sc.vehicle.wheelbase) / 2 + 0.01  # rear bumper 1 cm from the curb
    sc = sc.model_copy(update={"goal": sc.goal.model_copy(update={"y": y})})
    with pytest.raises(PoseInCollision) as err:
        check_endpoints(build_world(sc), "curb")
    msg = str(err.value)
    assert "the vehicle body is 0.010 m clear" in msg and "footprint check" in msg
    assert err.value.required == pytest.approx(build_world(sc).checker.margin)

"""The footprint check on coarse grid maps: its pose step, and so its motion margin, does not grow with the cells.

The check's margin d = pose_step * F / 2 is a property of how densely it samples the motion, not of the map
(collision/footprint.py's proof uses the grid only to bound distances).  With pose_step = res/2 a 1 m grid map
needed every pose ~0.3 m clear of every wall and refused a 2 m bay for a 1.75 m car; the step is now
min(res/2, FOOTPRINT_POSE_STEP_CAP) (primitives.footprint_sampling), the same for the primitives' checked poses,
the analytic curves and every retry stage.

* a bay 0.2 m wider than the car on each side, on 1 m cells: the goal is accepted, the plan succeeds and the
  path clears the occupied squares as drawn (conftest's independent shapely check);
* every part of the planner that samples poses uses the one step, at every resolution, and a primitive's
  checked poses are never farther apart than it;
* a pose that is too close is still refused, with a message naming the step and the margin.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
import yaml
from conftest import exact_path_check

from hastar_cli.errors import PoseInCollision
from hastar_cli.planning.collision.footprint import body_speed_factor
from hastar_cli.planning.planner import build_world, plan, search_setup, stage_world, stages
from hastar_cli.planning.primitives import FOOTPRINT_POSE_STEP_CAP
from hastar_cli.planning.problem import Status
from hastar_cli.scenario.loader import load_scenario

#: The karlkurzer car of scenarios/public/zm0612_*.yaml, 1.6 m wide instead of 1.75 (a 2 m bay: 0.2 m each side).
CAR = {"wheelbase": 2.0, "length": 2.65, "width": 1.6, "rear_overhang": 0.325}
BAY_Y = (6.0, 8.0)  # the bay's free cells, y in [6, 8]; walls y in [4, 6] and [8, 10], x in [10, 16]; back x 16


def _bay_lot(tmp_path: Path, start: dict, goal: dict, resolution: float = 1.0) -> Path:
    """A 24 x 16 m grid map (row 0 at the bottom) with one bay, x in [10, 16], y in [6, 8], open towards -x."""
    k = int(round(1.0 / resolution))
    cells = np.zeros((16, 24), dtype=bool)
    cells[4:6, 10:16] = True
    cells[8:10, 10:16] = True
    cells[4:10, 16] = True
    np.save(tmp_path / "bay.npy", np.repeat(np.repeat(cells, k, axis=0), k, axis=1))
    doc = {
        "name": "coarse_bay",
        "map": {"array": "bay.npy", "resolution": resolution},
        "vehicle": CAR,
        "planner": {
            "speed": 1.0,
            "steering_angles": [-0.3217, -0.1608, 0.0, 0.1608, 0.3217],
            "collision": "footprint",
            "directions": "both",
            "heuristic": "max",
            "analytic_expansion": True,
            "max_expansions": 20000,
            "time_limit": 3600.0,  # the outcome, not the clock (the interpreted build is far slower)
        },
        "start": start,
        "goal": goal,
    }
    path = tmp_path / "lot.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def _occupied_squares(tmp_path: Path) -> list:
    """The map's occupied cells as drawn (1 m squares), read back from the array file."""
    cells = np.load(tmp_path / "bay.npy")
    rows, cols = np.nonzero(cells)
    return [shapely.box(c, r, c + 1.0, r + 1.0) for r, c in zip(rows, cols)]


GOAL = {"x": 13.0, "y": 7.0, "psi": math.pi}  # the body x in [10.675, 13.325], y in [6.2, 7.8]: 0.2 m spare


def test_a_bay_0_2_m_wider_than_the_car_on_1_m_cells_is_accepted_and_planned(tmp_path):
    """With res/2 (0.5 m of arc between checked poses) the goal needed 0.30 m of clearance and was refused;
    the capped step needs 0.030 m.  The car comes down the open side, turns and reverses in."""
    sc = load_scenario(_bay_lot(tmp_path, {"x": 4.0, "y": 13.0, "psi": -math.pi / 2}, GOAL))
    r = plan(sc)  # res/2: PoseInCollision, the goal 0.2 m clear where the check needed 0.30 m
    assert build_world(sc.to_problem()).checker.margin < 0.2 - 0.15  # the spare on each side, with room
    assert r.status == Status.SUCCESS, r.reason
    assert r.verification is not None and r.verification.passed
    assert r.goal_position_error <= sc.planner.goal_tolerance.position
    clearance = exact_path_check(r.path, sc, substeps=20, obstacles=_occupied_squares(tmp_path))
    assert 0.0 < clearance <= 0.2 + 1e-9  # clear of every square, and it did go into the bay


@pytest.mark.parametrize("resolution", [0.05, 0.1, 0.25, 0.5, 1.0])
def test_every_pose_sampler_uses_the_one_capped_step(tmp_path, resolution):
    """Primitives (n_sub), the footprint checker's margin, the analytic curves and every retry stage share the
    step min(res/2, cap); the primitives' checked poses are at most that far apart (so the proof's ds holds)."""
    start = {"x": 4.0, "y": 13.0, "psi": -math.pi / 2}
    sc = load_scenario(_bay_lot(tmp_path, start, GOAL, resolution))
    world = build_world(sc.to_problem())
    step = min(resolution / 2.0, FOOTPRINT_POSE_STEP_CAP)
    veh = world.vehicle
    want_margin = step * body_speed_factor(veh, veh.max_curvature) / 2.0
    plan_stages = stages(world.problem.planner)
    assert len(plan_stages) > 1  # a general configuration: the retry stages are part of the check
    for k, spec in enumerate(plan_stages):
        w = world if k == 0 else stage_world(world, spec)
        prims = w.primitives
        assert prims.sampling.pose_step == step
        assert w.checker.motion_margin == pytest.approx(want_margin, rel=1e-12)
        # arc between consecutive checked poses, the start (origin) included
        arc = abs(spec.speed) * spec.time_step / prims.n_sub
        assert arc <= step * (1 + 1e-12)
        for prim in prims.primitives:
            pts = np.vstack([np.zeros((1, 3)), prim.fine])
            chord = np.hypot(*np.diff(pts[:, :2], axis=0).T)
            assert chord.max() <= step * (1 + 1e-9)
        analytic = search_setup(w, w.problem).analytic
        assert analytic is not None and analytic.pose_step == step


def test_a_pose_too_close_is_still_refused_and_the_message_names_the_step(tmp_path):
    """Conservative still: 0.02 m from a wall is less than the 0.030 m margin; the message gives both numbers."""
    half = CAR["width"] / 2.0
    goal = {"x": 13.0, "y": BAY_Y[0] + half + 0.02, "psi": math.pi}
    sc = load_scenario(_bay_lot(tmp_path, {"x": 4.0, "y": 13.0, "psi": -math.pi / 2}, goal))
    with pytest.raises(PoseInCollision) as err:
        plan(sc)
    msg = str(err.value)
    assert "the vehicle body is 0.020 m clear" in msg
    assert f"poses every {FOOTPRINT_POSE_STEP_CAP:g} m of arc" in msg and "needs more than 0.030 m" in msg

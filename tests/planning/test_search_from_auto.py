"""``search_from: auto`` (the default beyond the paper): the tree grows from the goal when the goal is the tight
end, else from the start; the choice is reported, and the paper's configuration never gets it."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from hastar_cli.planning.planner import TIGHT_GOAL_SHARE, build_world, plan, resolve_search_from
from hastar_cli.scenario.loader import load_scenario, scenario_from_data

ROOT = Path(__file__).resolve().parents[2]
CAR = {"wheelbase": 2.8, "length": 4.689, "width": 1.942, "rear_overhang": 0.929}


def _slot_lot(start: dict, goal: dict, planner: dict | None = None) -> dict:
    """A 40 x 20 m lot with two parked cars along the bottom edge and a 6.4 m slot between them."""
    cars = [{"center": [x, 2.0], "size": [4.7, 1.95], "heading": 0.0} for x in (13.0, 24.1)]
    return {
        "name": "slot",
        "map": {"bounds": [0.0, 0.0, 40.0, 20.0], "resolution": 0.1, "obstacles": cars},
        "vehicle": CAR,
        "planner": planner if planner is not None else {"collision": "footprint", "directions": "both"},
        "start": start,
        "goal": goal,
    }


SLOT = {"x": 17.6, "y": 2.0, "psi": 0.0}  # rear axle in the slot: 0.3-0.45 m to the cars ahead and behind
OPEN = {"x": 8.0, "y": 12.0, "psi": 0.0}


def test_the_default_beyond_the_paper_is_auto_and_the_paper_keeps_start():
    sc = scenario_from_data(_slot_lot(OPEN, SLOT))
    assert sc.planner.search_from == "auto"
    paper = load_scenario(ROOT / "scenarios" / "paper_reverse_parking.yaml")
    assert paper.planner.search_from == "start" and "search_from" not in plan(paper).extra


@pytest.mark.parametrize(
    ("start", "goal", "want"),
    [(OPEN, SLOT, "goal"), (SLOT, OPEN, "start"), (OPEN, {"x": 30.0, "y": 12.0, "psi": 0.0}, "start")],
)
def test_auto_grows_the_tree_from_the_tight_end(start, goal, want):
    sc = scenario_from_data(_slot_lot(start, goal))
    world = build_world(sc.to_problem())
    assert resolve_search_from(world) == want
    result = plan(sc)
    assert result.success and result.verification.passed
    assert result.extra["search_from"] == want and result.problem.planner.search_from == want
    # the path runs from the start to the goal whichever end the tree grew from
    assert abs(result.path[0, 1] - start["x"]) < 1e-9 and abs(result.path[0, 2] - start["y"]) < 1e-9


def test_auto_needs_both_directions_and_analytic_expansion_to_grow_from_the_goal():
    planner = {"collision": "footprint", "directions": "reverse", "speed": -1.0}
    sc = scenario_from_data(_slot_lot(OPEN, SLOT, planner))
    assert sc.planner.search_from == "auto"
    assert resolve_search_from(build_world(sc.to_problem())) == "start"
    planner = {"collision": "footprint", "directions": "both", "analytic_expansion": False}
    sc = scenario_from_data(_slot_lot(OPEN, SLOT, planner))
    assert resolve_search_from(build_world(sc.to_problem())) == "start"


def test_a_file_that_sets_search_from_keeps_it():
    for side in ("start", "goal"):
        sc = scenario_from_data(
            _slot_lot(OPEN, SLOT, {"collision": "footprint", "directions": "both", "search_from": side})
        )
        result = plan(sc)
        assert result.problem.planner.search_from == side and "search_from" not in result.extra


def test_zm0612_parking_bay_is_searched_from_the_goal():
    """The 2 m bay for the 1.75 m car: 0.125 m of clearance at the goal, far below a quarter of the width."""
    sc = load_scenario(ROOT / "scenarios" / "public" / "zm0612_map_parking.yaml")
    world = build_world(sc.to_problem())
    assert resolve_search_from(world) == "goal"
    assert TIGHT_GOAL_SHARE * world.vehicle.width > 0.125
    doc = yaml.safe_load((ROOT / "scenarios" / "public" / "zm0612_map_parking.yaml").read_text())
    assert "search_from" not in doc["planner"]  # the default chose it

"""Retries of general configurations: finer stages when no path is found, reported, bounded; never for the paper.

Also: on random lots with the general configuration every path plan() returns verifies (the status is never
``verification_failed``).
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import replace
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from hastar_cli.errors import PoseInCollision
from hastar_cli.io.plan_files import plan_files
from hastar_cli.planning.planner import CUT_OFF, RETRY_STAGES, STAGE_SHARE, plan, stages
from hastar_cli.planning.problem import Status
from hastar_cli.scenario.loader import load_scenario, scenario_from_data
from hastar_cli.scenario.tpcap import TPCAP_PLANNER

ROOT = Path(__file__).resolve().parents[2]


def _case7_plain() -> dict:
    """TPCAP case 7 (a parallel slot 0.3 m longer than the car needs) as plain ``import-tpcap`` writes it."""
    d = yaml.safe_load((ROOT / "scenarios" / "tpcap" / "case7.yaml").read_text())
    d["planner"] = copy.deepcopy(TPCAP_PLANNER)
    return d


def test_the_paper_configuration_is_one_search():
    sc = load_scenario(ROOT / "scenarios" / "paper_reverse_parking.yaml")
    spec = sc.to_problem().planner
    assert not spec.general and stages(spec) == [spec]
    assert "stages" not in plan(sc).extra


def test_stage_settings_get_finer_within_the_budget():
    spec = scenario_from_data(_case7_plain()).to_problem().planner
    assert spec.general
    st_ = stages(spec)
    assert len(st_) == 1 + RETRY_STAGES
    for a, b in zip(st_, st_[1:]):
        assert b.duration < a.duration and b.xy_cell < a.xy_cell and b.heading_cell < a.heading_cell
        assert b.samples_per_primitive == a.samples_per_primitive
    assert sum(s.max_expansions for s in st_) <= spec.max_expansions
    assert sum(s.time_limit for s in st_) <= spec.time_limit * (1 + 1e-12)
    off = replace(spec, retry=False)
    assert stages(off) == [off]


def test_a_narrow_slot_is_solved_by_a_retry_and_reported():
    d = _case7_plain()
    sc = scenario_from_data(d)
    result = plan(sc)
    assert result.status == Status.SUCCESS and result.verification.passed
    report = result.extra["stages"]
    assert report[0]["status"] == "no_path" and report[-1]["status"] == "success"
    assert all(r["expansions"] <= r["max_expansions"] for r in report)
    summary = json.loads(plan_files(result, sc)["summary.json"])
    assert summary["stages"] == report
    d["planner"]["retry"] = False  # one search only: the coarse lattice cannot enter the slot
    single = plan(scenario_from_data(d))
    assert single.status == Status.NO_PATH and "stages" not in single.extra


def test_each_stage_gets_its_share_of_what_the_stages_before_it_left():
    """Case 7's coarse stages run empty within a few dozen expansions: the later stages get what they left."""
    d = _case7_plain()
    result = plan(scenario_from_data(d))
    report = result.extra["stages"]
    total = scenario_from_data(d).to_problem().planner.max_expansions
    used = 0
    for k, r in enumerate(report):
        left = total - used
        assert r["max_expansions"] == (left if k == len(report) - 1 else int(left * STAGE_SHARE))
        used += r["expansions"]
    assert report[0]["expansions"] < report[0]["max_expansions"] and len(report) == 1 + RETRY_STAGES
    assert report[-1]["max_expansions"] > total * (1 - STAGE_SHARE)  # nearly all of it reaches the finest stage


def test_no_stage_runs_after_the_heuristic_proves_the_goal_cut_off():
    """A closed room around the goal: the obstacle-aware heuristic is +inf at the search's start, a proof that no
    route exists, so the first stage stops at once and says why; no finer stage is tried."""
    d = _case7_plain()
    gx, gy = d["goal"]["x"], d["goal"]["y"]
    walls = [(1.4, -3.85, 8.0, 0.3), (1.4, 3.85, 8.0, 0.3), (-2.45, 0.0, 0.3, 8.0), (5.25, 0.0, 0.3, 8.0)]
    d["map"]["obstacles"] = [{"center": [gx + x, gy + y], "size": [ln, wd], "heading": 0.0} for x, y, ln, wd in walls]
    d["goal"]["psi"] = 0.0
    d["start"] = {"x": gx - 9.0, "y": gy, "psi": 0.0}
    d["map"]["bounds"] = [gx - 14.0, gy - 8.0, gx + 9.0, gy + 8.0]
    result = plan(scenario_from_data(d))
    assert result.status == Status.NO_PATH and result.reason == CUT_OFF
    report = result.extra["stages"]
    assert len(report) == 1 and report[0]["status"] == "no_path" and report[0]["reason"] == CUT_OFF
    # grown from the goal, the partial path ends at the goal: what is missing is at the start, and says so
    from hastar_cli.io.plan_files import summary_line

    assert result.problem.planner.search_from == "goal" and result.goal_position_error == 0.0
    assert result.start_position_error > 1.0
    assert f"start gap {result.start_position_error:.3f} m" in summary_line(result)
    assert "goal error" not in summary_line(result)


def _open_ground_40() -> dict:
    """Case 7's car on open ground, the start 25 m from the goal, no analytic curve, 40 expansions: far fewer
    than reaching the goal takes, so every stage runs out of its budget."""
    d = _case7_plain()
    gx, gy = d["goal"]["x"], d["goal"]["y"]
    d["map"]["obstacles"] = []
    d["start"] = {"x": gx - 25.0, "y": gy, "psi": 0.0}
    d["map"]["bounds"] = [gx - 40.0, gy - 20.0, gx + 20.0, gy + 20.0]
    d["planner"].update(max_expansions=40, search_from="start", analytic_expansion=False)
    return d


def test_retries_stop_and_report_when_every_stage_fails():
    result = plan(scenario_from_data(_open_ground_40()))
    assert result.status == Status.NO_PATH
    report = result.extra["stages"]
    assert len(report) == 1 + RETRY_STAGES and all(r["status"] == "no_path" for r in report)
    # the counts are every stage's work (the user's budget), each stage's in summary.json's stages
    assert result.expansions == sum(r["expansions"] for r in report) == 40
    assert result.reason.startswith(
        f"no path in {len(report)} stages, {result.expansions} expansions in all; the last: "
    )


def test_each_stage_stops_at_its_share_of_the_budget():
    """A stage that spends its budget stops there (the first one once ran on the whole budget)."""
    d = _open_ground_40()
    result = plan(scenario_from_data(d))
    assert result.status == Status.NO_PATH
    report = result.extra["stages"]
    budgets = [s.max_expansions for s in stages(scenario_from_data(d).to_problem().planner)]
    assert [r["max_expansions"] for r in report] == budgets and sum(budgets) <= 40
    assert [r["expansions"] for r in report] == budgets
    assert all(r["reason"] == f"max_expansions ({b}) reached" for r, b in zip(report, budgets))


CAR = {"wheelbase": 2.8, "length": 4.689, "width": 1.942, "rear_overhang": 0.929}
boxes = st.lists(
    st.tuples(st.floats(2, 22), st.floats(2, 12), st.floats(0.5, 5), st.floats(0.5, 3), st.floats(-math.pi, math.pi)),
    min_size=1,
    max_size=5,
)
poses = st.tuples(st.floats(3, 21), st.floats(3, 11), st.floats(-math.pi, math.pi))


@pytest.mark.slow
@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(boxes, poses, poses, st.sampled_from(["start", "goal"]))
def test_every_path_of_the_general_configuration_verifies(bx, start, goal, search_from):
    planner = {**copy.deepcopy(TPCAP_PLANNER), "max_expansions": 400, "time_limit": 60.0, "search_from": search_from}
    data = {
        "name": "random_general",
        "map": {
            "bounds": [0.0, 0.0, 24.0, 14.0],
            "resolution": 0.1,
            "obstacles": [{"center": [x, y], "size": [ln, wd], "heading": hd} for x, y, ln, wd, hd in bx],
        },
        "vehicle": CAR,
        "planner": planner,
        "start": dict(zip("x y psi".split(), start)),
        "goal": dict(zip("x y psi".split(), goal)),
    }
    try:
        result = plan(scenario_from_data(data))
    except PoseInCollision:
        assume(False)
        return
    assert result.status in (Status.SUCCESS, Status.NO_PATH)
    if result.status == Status.SUCCESS:
        assert result.verification.passed

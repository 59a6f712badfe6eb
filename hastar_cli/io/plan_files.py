"""A plan result as the contents of its output files (pure: builds bytes, writes nothing)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import yaml

from hastar_cli import __version__
from hastar_cli.io.folders import PATH_HEADER, STEERING_HEADER, csv_text, json_text, npz_bytes
from hastar_cli.planning.planner import PlanResult
from hastar_cli.scenario.spec import Scenario
from hastar_cli.verify.path import VerificationReport

if TYPE_CHECKING:  # the trajectory code (scipy.sparse, the QP solver) loads only for a trajectory: section
    from hastar_cli.trajectory import Trajectory

#: summary.json fields that vary between identical runs.
TIMING_FIELDS = ("planning_time_s", "map_time_s", "search_time_s")


def _r(v: float, nd: int = 6) -> float:
    return round(float(v), nd)


def summary_dict(
    result: PlanResult, scenario: Scenario, trajectory: tuple[Trajectory, VerificationReport] | None = None
) -> dict:
    sc = scenario
    fp = result.final_pose
    rep = result.verification
    d = {
        "status": result.status,
        "reason": result.reason,
        "scenario": sc.name,
        "planning_time_s": _r(result.planning_time_s),
        "map_time_s": _r(result.map_time_s),
        "search_time_s": _r(result.search_time_s),
        "expansions": result.expansions,
        "generated": result.generated,
        "collision_free": result.collision_free,
        "pruned": result.pruned,
        "path_length_m": _r(result.path_length_m),
        "actions": result.actions,
        "gear_changes": result.gear_changes,
        "duration_s": _r(result.path[-1, 0]),
        "final_pose": {"x": float(fp[0]), "y": float(fp[1]), "psi": float(fp[2])},
        "goal_position_error": _r(result.goal_position_error, 9),
        "goal_heading_error": _r(result.goal_heading_error, 9),
        "start_position_error": _r(result.start_position_error, 9),
        "start_heading_error": _r(result.start_heading_error, 9),
        "partial": not result.success,
        "verified": bool(rep is not None and rep.passed),
        "min_clearance_m": None if rep is None else _r(rep.min_clearance),
        "min_clearance_t_s": None if rep is None else _r(rep.min_clearance_t),
        "verification": None if rep is None else {c.name: {"passed": c.passed, "detail": c.detail} for c in rep.checks},
        "inflation_radius_m": _r(result.inflation_radius),
        "hastar_version": __version__,
        "obstacle_repairs": sc.map.repairs(),
        "parameters": sc.model_dump(mode="json"),
    }
    d.update(result.extra)
    if trajectory is not None:
        from hastar_cli.trajectory import summary as trajectory_summary

        d["trajectory"] = trajectory_summary(*trajectory)
    return d


def scenario_yaml(scenario: Scenario) -> str:
    """The scenario as planned.  Obstacles stay as the input wrote them: the repair of a polygon that is not
    simple is a pure function of the polygon, so re-loading this file repairs it again, identically, and
    the obstacle numbers in the notes keep naming the input's polygons."""
    notes = "".join(f"# note: {n}\n" for n in scenario.map.repairs())
    return (
        "# The scenario exactly as planned (defaults filled in), written by hastar.\n"
        + notes
        + yaml.dump(scenario.model_dump(mode="json"), Dumper=_DUMPER, sort_keys=False, default_flow_style=None)
    )


#: libyaml's emitter when PyYAML has it (3x faster than the Python one; the same text on every bundled and
#: TPCAP scenario), else PyYAML's own.
_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


def plan_trajectory(result: PlanResult, scenario: Scenario) -> tuple[Trajectory, VerificationReport] | None:
    """The drivable trajectory along a successful plan and its exact check, when the scenario has a
    ``trajectory:`` section (else None)."""
    if scenario.trajectory is None or not result.success:
        return None
    from hastar_cli.trajectory import build_trajectory, verify_trajectory

    problem = scenario.to_problem()
    limits = scenario.trajectory.limits()
    polygons = list(problem.polygons)
    tol = problem.planner.goal_tolerance
    traj = build_trajectory(
        result.path,
        problem.vehicle,
        polygons,
        problem.bounds,
        limits,
        goal=problem.goal.as_array(),
        goal_tolerance=(tol.position, tol.heading),
    )
    # the rings as drawn too, as plan's own verification and `hastar verify` check them
    report = verify_trajectory(traj.rows, **problem.check_inputs(), limits=limits)
    return traj, report


def plan_files(
    result: PlanResult, scenario: Scenario, trajectory: tuple[Trajectory, VerificationReport] | None = None
) -> dict[str, bytes | str]:
    """File name -> contents for a plan of ``scenario``'s output folder (see :mod:`hastar_cli.io.folders`);
    with ``trajectory`` (:func:`plan_trajectory`) also ``trajectory.csv`` and summary.json's ``trajectory``."""
    path_name = "path.csv" if result.success else "partial_path.csv"
    files: dict[str, bytes | str] = {
        path_name: csv_text(PATH_HEADER, result.path),
        "steering.csv": csv_text(STEERING_HEADER, result.steering, int_cols=(0,)),
        "summary.json": json_text(summary_dict(result, scenario, trajectory)),
        "branches.npz": npz_bytes(
            samples=result.branches,
            parent=result.branch_parent,
            delta=result.branch_delta,
            speed=result.branch_speed,
            path=result.path_branches,
        ),
        "scenario.yaml": scenario_yaml(scenario),
    }
    if trajectory is not None:
        from hastar_cli.trajectory import TRAJECTORY_HEADER

        files["trajectory.csv"] = csv_text(TRAJECTORY_HEADER, trajectory[0].rows, int_cols=(8,))
    return files


def summary_line(result: PlanResult) -> str:
    """One line for humans."""
    rep = result.verification
    clr = f", clearance {rep.min_clearance:.3f} m" if rep is not None else ""
    if not result.success and result.problem.planner.search_from == "goal":
        # the tree grew from the goal: its partial path ends at the goal and falls short at the start
        gap = f"start gap {result.start_position_error:.3f} m / {result.start_heading_error:.4f} rad"
    else:
        gap = f"goal error {result.goal_position_error:.3f} m / {result.goal_heading_error:.4f} rad"
    base = (
        f"{result.status}: {result.planning_time_s * 1000:.0f} ms, {result.expansions} expansions, "
        f"path {result.path_length_m:.2f} m in {result.actions} actions, {gap}{clr}"
    )
    stages = result.extra.get("stages") or []
    if result.success and len(stages) > 1:  # found by the last stage run
        st = stages[-1]
        base += (
            f" (retry stage {len(stages)}: {st['duration_s']:g} s primitives, rows every {st['time_step_s']:g} s, "
            f"revisit cells {st['xy_cell_m']:g} m)"
        )
    if not result.success:
        base += f" ({result.reason})"
    return base


def trajectory_line(traj: Trajectory, report: VerificationReport) -> str:
    """One line for humans about the trajectory."""
    kept = [s for s in traj.segments if not s.smoothed]
    smooth = f"{len(traj.segments) - len(kept)} of {len(traj.segments)} gear segments smoothed"
    if report.passed:
        return (
            f"trajectory: {traj.duration_s:.2f} s, {smooth}, clearance {report.min_clearance:.3f} m, verified "
            f"({traj.compute_time_s * 1000:.0f} ms)"
        )
    return "trajectory NOT verified: " + "; ".join(f"{c.name}: {c.detail}" for c in report.failures())

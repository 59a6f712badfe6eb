"""``plan(problem)``: build the map, search, assemble and verify the path.

Pure: takes a :class:`~hastar_cli.planning.problem.Problem` (or a validated scenario, which states one), returns a
:class:`PlanResult`; never touches files, never imports plotting code.
Internally everything runs in a local frame whose origin is the bounds'
lower-left corner; results are reported in the scenario's own frame.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np

from hastar_cli.errors import PoseInCollision, num
from hastar_cli.geometry.vehicle import Vehicle, wrap_angle
from hastar_cli.planning.analytic import AnalyticExpander, CurveChecker
from hastar_cli.planning.heuristics import cost_model
from hastar_cli.planning.occupancy import GridSpec, OccupancyMap, build_occupancy
from hastar_cli.planning.primitives import (
    CenterlineChecker,
    PrimitiveSet,
    build_primitives,
    footprint_sampling,
    sampling_plan,
)
from hastar_cli.planning.problem import (
    Directions,
    PlannerSettings,
    Problem,
    ProblemSource,
    Status,
    as_problem,
    motion_signs,
)
from hastar_cli.planning.search import BranchChecker, Heuristic, SearchOutcome, SearchSettings, search
from hastar_cli.verify.obstacles import ObstacleSet
from hastar_cli.verify.path import VerificationReport, body_clearance, verify_path


@dataclass
class World:
    """The scenario made ready for planning: vehicle, local-frame geometry, map and primitives."""

    problem: Problem
    vehicle: Vehicle
    origin: np.ndarray  # scenario-frame coordinates of the local origin
    polygons: list[np.ndarray]  # local frame
    occupancy: OccupancyMap
    primitives: PrimitiveSet
    checker: BranchChecker  # the centerline check (the paper's) or the footprint check
    build_time_s: float  # s, everything below (map + primitives + checkers)
    #: Checks arbitrary pose sequences with the search's semantics (``first_collision``), for analytic curves.
    pose_checker: CurveChecker | None = None
    occupancy_time_s: float = 0.0  # s, of which rasterizing and inflating the map
    #: Maps derived from ``occupancy`` once and shared by the worlds ``replace`` makes of this one (retry
    #: stages, a sweep's poses): :func:`heuristic_occupancy`'s finer map by ``need``, with the occupancy it
    #: was made from.
    derived_maps: dict = field(default_factory=dict, repr=False, compare=False)

    def to_local(self, pose: np.ndarray) -> np.ndarray:
        p = np.array(pose, dtype=float)
        p[..., 0:2] -= self.origin
        return p

    def to_scenario(self, pose: np.ndarray) -> np.ndarray:
        p = np.array(pose, dtype=float)
        p[..., 0:2] += self.origin
        return p

    @property
    def local_bounds(self) -> tuple[float, float, float, float]:
        g = self.occupancy.grid
        return (0.0, 0.0, g.width, g.height)

    @functools.cached_property
    def obstacles(self) -> ObstacleSet:
        """Every obstacle as drawn (local frame), as verification checks them: built once per map."""
        return ObstacleSet([p - self.origin for p in self.problem.polygons], _drawn(self))


@dataclass
class PlanResult:
    """What a plan produced.  ``path`` rows are t, x, y, psi, v, delta in the scenario frame."""

    problem: Problem
    status: Status
    reason: str
    path: np.ndarray  # (n, 6); the best partial path when status is no_path
    steering: np.ndarray  # (m, 5): index, t_start, t_end, delta, v
    expansions: int
    generated: int
    collision_free: int
    pruned: int
    map_time_s: float
    search_time_s: float
    verification: VerificationReport | None
    branches: np.ndarray  # (B, S+1, 3) every collision-free branch, scenario frame
    branch_parent: np.ndarray  # (B,) index of the parent branch, -1 when it leaves the start
    branch_delta: np.ndarray  # (B,)
    branch_speed: np.ndarray  # (B,)
    path_branches: np.ndarray  # indices of the branches the path follows, in order
    inflation_radius: float
    extra: dict = field(default_factory=dict)

    @property
    def success(self) -> bool:
        return self.status == Status.SUCCESS

    @property
    def planning_time_s(self) -> float:
        return self.map_time_s + self.search_time_s

    @property
    def final_pose(self) -> np.ndarray:
        return self.path[-1, 1:4]

    @property
    def path_length_m(self) -> float:
        """The distance the rear axle drives: |v| x the time of each row-to-row arc (the chords between rows fall
        short on the arcs: 115.13 m driven read as 109.28 m with 2 s rows)."""
        if len(self.path) < 2:
            return 0.0
        return float(np.abs(self.path[:-1, 4]) @ np.diff(self.path[:, 0]))

    @property
    def actions(self) -> int:
        return len(self.steering)

    @property
    def gear_changes(self) -> int:
        """Number of direction reversals (sign changes of v between consecutive actions)."""
        v = np.sign(self.steering[:, 4]) if len(self.steering) else np.zeros(0)
        return int(np.count_nonzero(v[1:] != v[:-1]))

    @property
    def goal_position_error(self) -> float:
        g = self.problem.goal
        return float(math.hypot(self.path[-1, 1] - g.x, self.path[-1, 2] - g.y))

    @property
    def start_position_error(self) -> float:
        """m from the start to the path's first row (0 but for a partial path grown from the goal)."""
        s = self.problem.start
        return float(math.hypot(self.path[0, 1] - s.x, self.path[0, 2] - s.y))

    @property
    def start_heading_error(self) -> float:
        return abs(float(wrap_angle(self.path[0, 3] - self.problem.start.psi)))

    @property
    def goal_heading_error(self) -> float:
        return abs(float(wrap_angle(self.path[-1, 3] - self.problem.goal.psi)))


def build_world(source: Problem | ProblemSource) -> World:
    """Rasterize and inflate the map and precompute the primitives (the part a sweep shares)."""
    t0 = time.perf_counter()
    problem = as_problem(source)
    vehicle = problem.vehicle
    xmin, ymin, xmax, ymax = problem.bounds
    origin = np.array([xmin, ymin], dtype=float)
    polygons = [p - origin for p in problem.polygons]
    res = problem.resolution
    sampling = sampling_plan(vehicle, res, vehicle.max_curvature)
    grid = GridSpec(xmax - xmin, ymax - ymin, res)
    t_occ = time.perf_counter()
    # A grid map's cells are measured as squares on the grid itself (their rectangles are for verification).
    raster = polygons if problem.cells_from is None else polygons[: problem.cells_from]
    occ = build_occupancy(grid, raster, vehicle.half_width + sampling.margin, cells=problem.cells)
    t_occ = time.perf_counter() - t_occ
    prims, checker, pose_checker = _search_parts(problem, occ, polygons)
    return World(
        problem,
        vehicle,
        origin,
        polygons,
        occ,
        prims,
        checker,
        time.perf_counter() - t0,
        pose_checker=pose_checker,
        occupancy_time_s=t_occ,
    )


def _search_parts(problem: Problem, occ: OccupancyMap, polygons: list[np.ndarray]):
    """The primitives, the branch checker and the pose checker (analytic curves) for ``problem`` on ``occ``."""
    spec = problem.planner
    vehicle = problem.vehicle
    res = problem.resolution
    sampling = sampling_plan(vehicle, res, vehicle.max_curvature)
    if spec.collision == "footprint":
        # >>> beyond the paper: the rectangle against the original map (hastar_cli.planning.collision.footprint)
        from hastar_cli.planning.collision.footprint import FootprintChecker

        sampling = footprint_sampling(sampling, res)
        prims = build_primitives(
            vehicle, list(spec.steering_angles), spec.speeds, spec.duration, spec.time_step, sampling
        )
        checker = FootprintChecker(occ, prims, vehicle, sampling.pose_step, vehicle.max_curvature, polygons)
        return prims, checker, checker
    prims = build_primitives(vehicle, list(spec.steering_angles), spec.speeds, spec.duration, spec.time_step, sampling)
    from hastar_cli.planning.analytic import CenterlinePoses

    centerline = CenterlineChecker(occ, prims)
    field = getattr(centerline, "distance_field", None)  # the compiled curve check uses the same field
    return prims, centerline, CenterlinePoses(occ, vehicle, sampling.centerline_spacing, field)


def pose_collides(world: World, local_pose: np.ndarray) -> bool:
    """The planner's own check of one pose: any centerline sample in an inflated cell (footprint: see below)."""
    if world.problem.planner.collision == "footprint":
        from hastar_cli.planning.collision.footprint import FootprintChecker

        assert isinstance(world.checker, FootprintChecker)
        return not world.checker.pose_free(local_pose)
    offs = world.vehicle.centerline_offsets(world.primitives.sampling.centerline_spacing)
    x, y, p = local_pose
    pts = np.column_stack([x + offs * math.cos(p), y + offs * math.sin(p)])
    return bool(world.occupancy.occupied_at(pts).any())


def check_endpoints(world: World, source: str = "scenario") -> None:
    """Raise :class:`PoseInCollision` when the start or goal fails the planner's collision check.

    The message says how far the pose is from being free.  The check is the
    paper's (centerline samples against the inflated grid, inflation radius R),
    so it is conservative: a pose whose centerline clears R may still land a
    sample in an inflated cell, but one whose centerline clears R + 2h (h the
    cell half-diagonal) never does -- a sample p lies within h of its cell's
    centre, which is then farther than R + h from every obstacle.  The
    shortfall reported is (R + 2h) - clearance: moving the pose that much
    farther away always frees it.
    """
    sc = world.problem
    for which, pose in (("start", sc.start), ("goal", sc.goal)):
        local = world.to_local(pose.as_array())
        if not pose_collides(world, local):
            continue
        if sc.planner.collision == "footprint":
            _footprint_collision(world, source, which, pose, local)
        R = world.occupancy.inflation_radius
        two_h = 2.0 * world.occupancy.grid.half_diagonal
        offs = np.array([world.vehicle.rear_extent, world.vehicle.front_extent])
        seg = np.column_stack([local[0] + offs * math.cos(local[2]), local[1] + offs * math.sin(local[2])])
        clear_line = _segment_clearance(seg, world)
        body = float(
            body_clearance(local[None, :], world.vehicle, world.polygons, world.local_bounds, _drawn(world))[0]
        )
        if body <= 0:
            body_txt = f"the vehicle body itself {_overlap(world, local)}"
        else:
            body_txt = f"the vehicle body itself is {body:.3f} m clear"
        free_at = R + two_h
        if clear_line > 0:
            where = f"its centerline is {clear_line:.3f} m from the nearest obstacle or map edge"
            fix = f"move it {free_at - clear_line:.3f} m farther away"
        else:
            where = "its centerline crosses an obstacle or leaves the map"
            fix = f"it must be moved until its centerline is {free_at:.3f} m clear"
        raise PoseInCollision(
            source,
            which,
            f"{which} pose ({num(pose.x)}, {num(pose.y)}, {num(pose.psi)}) is in collision: {where} ({body_txt}); "
            f"the planner's check frees every pose whose centerline clears {free_at:.3f} m (inflation "
            f"{R:.3f} m = half width {world.vehicle.half_width:.3f} m + sampling margin "
            f"{R - world.vehicle.half_width:.3f} m, plus {two_h:.3f} m for the "
            f"{world.occupancy.grid.resolution:g} m grid): {fix}",
            clearance=clear_line,
            required=free_at,
        )


def _footprint_collision(world: World, source: str, which: str, pose, local: np.ndarray) -> None:
    from hastar_cli.planning.collision.footprint import FootprintChecker

    chk = world.checker
    assert isinstance(chk, FootprintChecker)
    body = float(body_clearance(local[None, :], world.vehicle, world.polygons, world.local_bounds, _drawn(world))[0])
    if body <= 0:
        body_txt = f"the vehicle body {_overlap(world, local)}"
    else:
        body_txt = (
            f"the vehicle body is {body:.3f} m clear; the footprint check (poses every "
            f"{world.primitives.sampling.pose_step:g} m of arc) needs more than {chk.margin:.3f} m"
        )
    raise PoseInCollision(
        source,
        which,
        f"{which} pose ({num(pose.x)}, {num(pose.y)}, {num(pose.psi)}) is in collision: {body_txt}",
        clearance=body,
        required=chk.margin,
    )


def _overlap(world: World, local: np.ndarray) -> str:
    """What the body at ``local`` (a pose whose body is not clear) runs into, in words: how far it leaves the map,
    or the obstacle it overlaps, where (scenario frame) and by how much."""
    import shapely

    from hastar_cli.verify.sweep import bounds_clearance, rectangles

    rect = rectangles(local[None, :], world.vehicle)
    if (inside := float(bounds_clearance(rect, world.local_bounds)[0])) < 0:
        return f"leaves the map by {-inside:.3f} m"
    body = shapely.Polygon(rect[0])
    hits = world.obstacles.meeting(body)  # the obstacles as verification sees them (STRtrees: a grid map's thousands)
    if not hits:
        return "touches an obstacle or the map edge"
    part = max((g.intersection(body) for g in hits), key=lambda g: (g.area, g.length))
    at = np.asarray(part.representative_point().coords[0]) + world.origin
    how = f"by {part.area:.3f} m^2" if part.area > 0 else "along an edge"
    return f"overlaps an obstacle at ({at[0]:.3f}, {at[1]:.3f}), {how}"


def _drawn(world: World) -> list[np.ndarray]:
    """The repaired polygons' rings as drawn, local frame (verification counts their edges as obstacles)."""
    return [d - world.origin for d in world.problem.drawn]


def _segment_clearance(seg: np.ndarray, world: World) -> float:
    import shapely

    line = shapely.LineString(seg)
    gx, gy = world.occupancy.grid.width, world.occupancy.grid.height
    to_bounds = float(np.minimum.reduce([seg[:, 0], gx - seg[:, 0], seg[:, 1], gy - seg[:, 1]]).min())
    if not world.polygons:
        return to_bounds
    # Every obstacle as drawn, a zero-area one included (a union would drop it): verification's own set.
    return min(float(world.obstacles.distance(np.array([line]))[0]), to_bounds)


def plan(
    problem: Problem | ProblemSource,
    world: World | None = None,
    source: str = "scenario",
    progress: Callable[[int, int, int], object] | None = None,
) -> PlanResult:
    """Plan ``problem`` (or the problem a scenario states) with the paper's modified Hybrid A*.

    Raises :class:`~hastar_cli.errors.PoseInCollision` for an invalid start or
    goal; otherwise returns a result whose ``status`` says what happened.
    ``world`` may be passed in to share one map across many plans (sweeps).  ``progress(stage, stages,
    expansions)``, when given, is called every 1,024 expansions of a search (stage counts from 1).
    """
    problem = as_problem(problem) if world is None else world.problem
    if world is None:
        world = build_world(problem)
        map_time = world.build_time_s
    else:
        map_time = 0.0
    check_endpoints(world, source)
    auto = problem.planner.search_from == "auto"
    if auto:
        problem = replace(problem, planner=replace(problem.planner, search_from=resolve_search_from(world)))
        world = replace(world, problem=problem)
    backwards = problem.planner.search_from == "goal"
    plan_stages = stages(problem.planner)
    report = []
    search_time = 0.0
    used = 0
    for k, spec in enumerate(plan_stages):
        if len(plan_stages) > 1:  # what is left of the user's budget, not what a stage might have left
            spec = stage_budget(spec, problem.planner, used, search_time, last=k == len(plan_stages) - 1)
        if k > 0:
            t0 = time.perf_counter()
            world = stage_world(world, spec)  # the same map; primitives and checker for the finer settings
            map_time += time.perf_counter() - t0
        # the stage's own budget (the first stage's primitives and checker are the world's own)
        start, goal, settings, heuristic, analytic, prep_time = search_setup(
            world, replace(world.problem, planner=spec)
        )
        tick = None if progress is None else functools.partial(progress, k + 1, len(plan_stages))
        out = search(
            start,
            goal,
            world.primitives,
            world.checker,
            settings,
            heuristic=heuristic,
            analytic=analytic,
            progress=tick,
        )
        out.search_time_s += prep_time
        search_time += out.search_time_s
        used += out.expansions
        cut = out.status != Status.SUCCESS and heuristic is not None and _cut_off(heuristic, start)
        if cut:
            out.reason = CUT_OFF  # the obstacle-aware heuristic proves it: no finer stage can do better
        report.append(_stage_report(spec, out))
        if cut or out.status == Status.SUCCESS:
            break
    out.search_time_s = search_time
    _combine_stages(out, report)
    result = assemble(world, out, map_time, backwards=backwards)
    if auto:
        result.extra["search_from"] = problem.planner.search_from  # what auto chose (summary.json)
    if len(plan_stages) > 1:
        result.extra["stages"] = report
    if analytic is not None:
        result.extra["analytic_expansion"] = {
            "attempts": analytic.attempts,
            "collided": analytic.collided,
            "used": out.analytic is not None,
            "curve": None if out.analytic is None else out.analytic.word,
            "curve_length_m": None if out.analytic is None else round(out.analytic.length, 6),
        }
    return result


def _combine_stages(out: SearchOutcome, report: list[dict]) -> None:
    """After retries, ``out`` (the last stage's) counts every stage's work, the budget the user gave (each
    stage's own is in summary.json's ``stages``), and a failure's reason names the stages; the reports lose
    their raw counts."""
    if len(report) > 1:
        out.expansions = sum(r["expansions"] for r in report)
        out.generated, out.collision_free, out.pruned = (sum(x) for x in zip(*(r["counts"] for r in report)))
        if out.status != Status.SUCCESS:
            out.reason = f"no path in {len(report)} stages, {out.expansions} expansions in all; the last: {out.reason}"
    for r in report:
        r.pop("counts")


CUT_OFF = (
    "no route around the obstacles joins the start and the goal: the obstacle-aware heuristic is infinite at the "
    "start (no chain of cells a valid rear axle can be in links them), so no search can find a path"
)


def _cut_off(heuristic: Heuristic, start: np.ndarray) -> bool:
    """The heuristic is +inf at the search's start: the goal cannot be reached at all (the obstacle-aware
    heuristic is +inf only where no rear-axle route around the obstacles reaches the goal, a proof, not an
    estimate: :class:`~hastar_cli.planning.heuristics.HolonomicHeuristic`)."""
    return math.isinf(float(heuristic.value(float(start[0]), float(start[1]), float(start[2]))))


#: ``search_from: auto`` grows the tree from the goal when the goal's body clearance is below this share of
#: the vehicle's width and below the start's: a slot is easier to leave than to find, while an open goal
#: (a dead end's far side, the end of a long route) is found faster from the start.
TIGHT_GOAL_SHARE = 0.25


def resolve_search_from(world: World) -> str:
    """``search_from: auto`` for one plan: "goal" when the goal is the tight end (:data:`TIGHT_GOAL_SHARE`) and
    the tree may grow from it (both directions, analytic expansion to meet the start), else "start"."""
    spec = world.problem.planner
    if not (str(Directions(spec.directions)) == "both" and spec.analytic_expansion):
        return "start"
    sc = world.problem
    poses = np.array([world.to_local(sc.start.as_array()), world.to_local(sc.goal.as_array())])
    start_c, goal_c = body_clearance(poses, world.vehicle, world.polygons, world.local_bounds, _drawn(world))
    tight = goal_c < TIGHT_GOAL_SHARE * world.vehicle.width and goal_c < start_c
    return "goal" if tight else "start"


#: Finer stages after the first when a general configuration finds no path (``planner.retry``).
RETRY_STAGES = 2
#: Share of what is left of the expansion and time budget each stage but the last may spend (the last spends
#: all that is left).  A half: a long route on the coarse lattice gets half the budget, and a tight slot,
#: where the coarse stages' queues run empty within a few hundred expansions, leaves the finest stage nearly
#: all of it.
STAGE_SHARE = 0.5


def stages(spec: PlannerSettings) -> list[PlannerSettings]:
    """The searches :func:`plan` runs in turn until one finds a path: the settings as given, then (for a
    general configuration with ``retry``) up to :data:`RETRY_STAGES` finer ones, each with primitives half as
    long (the same samples per primitive), a revisit lattice four times finer in x and y and twice in heading.
    Each stage's ``max_expansions`` and ``time_limit`` here are the most it may spend, when every stage
    before it spent all of its own: :data:`STAGE_SHARE` of what is left, the last stage all of it; :func:`plan`
    gives each stage that share of what the stages before it actually left (:func:`stage_budget`).  The paper's
    configuration is one search, as given."""
    if not (spec.general and spec.retry):
        return [spec]
    out = [spec]
    for _ in range(RETRY_STAGES):
        p = out[-1]
        out.append(
            replace(
                p,
                duration=p.duration / 2.0,
                time_step=p.time_step / 2.0,
                xy_cell=p.xy_cell / 4.0,
                heading_cell=p.heading_cell / 2.0,
            )
        )
    n = len(out)
    budgets, used, used_t = [], 0, 0.0
    for k, p in enumerate(out):
        b = stage_budget(p, spec, used, used_t, last=k == n - 1)
        used += b.max_expansions
        used_t += b.time_limit
        budgets.append(b)
    return budgets


def stage_budget(stage: PlannerSettings, spec: PlannerSettings, used: int, used_time: float, last: bool):
    """``stage`` with its budget: of what is left of ``spec``'s ``max_expansions`` and ``time_limit`` after
    ``used`` expansions and ``used_time`` seconds, :data:`STAGE_SHARE` (at least 1 expansion), or all of it for
    the ``last`` stage."""
    left = max(1, spec.max_expansions - used)
    left_t = max(0.0, spec.time_limit - used_time)
    return replace(
        stage,
        max_expansions=left if last else max(1, int(left * STAGE_SHARE)),
        time_limit=left_t if last else left_t * STAGE_SHARE,
    )


def stage_world(world: World, spec: PlannerSettings) -> World:
    """``world`` for other search settings: the same map, the primitives and checkers ``spec`` needs."""
    problem = replace(world.problem, planner=spec)
    t0 = time.perf_counter()
    prims, checker, pose_checker = _search_parts(problem, world.occupancy, world.polygons)
    return replace(
        world,
        problem=problem,
        primitives=prims,
        checker=checker,
        pose_checker=pose_checker,
        build_time_s=time.perf_counter() - t0,
    )


def _stage_report(spec: PlannerSettings, out: SearchOutcome) -> dict:
    """One entry of summary.json's ``stages``: the settings that changed, the work done and the outcome."""
    return {
        "duration_s": round(spec.duration, 6),
        "time_step_s": round(spec.time_step, 6),
        "xy_cell_m": round(spec.xy_cell, 6),
        "heading_cell_rad": round(spec.heading_cell, 6),
        "max_expansions": spec.max_expansions,
        "time_limit_s": round(spec.time_limit, 6),
        "expansions": out.expansions,
        "status": str(out.status),
        "reason": out.reason,
        "counts": (out.generated, out.collision_free, out.pruned),  # summed by plan, then dropped
    }


class SearchSetup(NamedTuple):
    """What :func:`plan` hands the search: local start and goal (swapped for ``search_from: goal``), the
    settings, the heuristic and analytic expander (None = the paper's), and the seconds spent making them."""

    start: np.ndarray
    goal: np.ndarray
    settings: SearchSettings
    heuristic: Heuristic | None
    analytic: AnalyticExpander | None
    prep_time_s: float


def search_setup(world: World, problem: Problem) -> SearchSetup:
    """The :class:`SearchSetup` for ``problem`` on ``world``."""
    spec = problem.planner
    settings = SearchSettings(
        Q=np.asarray(spec.Q, dtype=float),
        k_a=spec.K_A,
        goal_position_tol=spec.goal_tolerance.position,
        goal_heading_tol=spec.goal_tolerance.heading,
        xy_cell=spec.xy_cell,
        heading_cell=spec.heading_cell,
        max_expansions=spec.max_expansions,
        time_limit=spec.time_limit,
    )
    start = world.to_local(problem.start.as_array())
    goal = world.to_local(problem.goal.as_array())
    if spec.search_from == "goal":
        # >>> beyond the paper: grow the tree from the goal; only an analytic curve may end it, exactly
        # at the start; the path is then driven in reverse order (see reverse_path)
        start, goal = goal, start
        settings = replace(settings, goal_position_tol=0.0, goal_heading_tol=0.0)
    t_prep = time.perf_counter()
    heuristic, analytic = beyond_the_paper(world, goal)
    settings = replace(
        settings,
        costs=cost_model(spec, world.primitives, spec.heuristic != "quadratic"),
        partial_branches=spec.partial_branches,
    )
    return SearchSetup(start, goal, settings, heuristic, analytic, time.perf_counter() - t_prep)


def beyond_the_paper(world: World, goal: np.ndarray):
    """The heuristic (None = Eq. 10) and the analytic expander (None = off) a planner spec asks for."""
    from hastar_cli.planning.analytic import rs_directions
    from hastar_cli.planning.heuristics import (
        HolonomicHeuristic,
        MaxHeuristic,
        ReedsSheppHeuristic,
        ShiftedHeuristic,
        WeightedHeuristic,
        compile_heuristic,
    )

    spec = world.problem.planner
    veh = world.vehicle
    heuristic: Heuristic | None = None
    if spec.heuristic != "quadratic":
        parts: list[Heuristic] = []
        if spec.heuristic in ("reeds_shepp", "max"):
            parts.append(ReedsSheppHeuristic(goal, veh.min_turning_radius, rs_directions(spec)))
        if spec.heuristic in ("holonomic", "max"):
            d, need = holonomic_point(world)
            if d == 0.0:
                parts.append(HolonomicHeuristic(heuristic_occupancy(world, need), goal, need))
            else:  # measured ahead of the rear axle (a rear axle at the bumper can touch a wall)
                at = np.array([goal[0] + d * math.cos(goal[2]), goal[1] + d * math.sin(goal[2]), goal[2]])
                grid = HolonomicHeuristic(heuristic_occupancy(world, need), at, need)
                parts.append(ShiftedHeuristic(grid, d, veh.max_curvature))
        heuristic = parts[0] if len(parts) == 1 else MaxHeuristic(*parts)
        if spec.heuristic_weight != 1.0:
            heuristic = WeightedHeuristic(heuristic, spec.heuristic_weight)
        heuristic = compile_heuristic(heuristic)  # the same values in one compiled call, when the kernels allow
    analytic = None
    if spec.analytic_expansion:
        assert world.pose_checker is not None
        analytic = AnalyticExpander(
            goal,
            veh,
            rs_directions(spec),
            world.pose_checker,
            world.primitives.sampling.pose_step,
            spec.analytic_interval,
            # general configurations: attempts scheduled by the distance to the goal, one primitive apart
            spacing=abs(spec.speed) * spec.duration if spec.general else None,
        )
    return heuristic, analytic


#: Most cells of the finer map :func:`heuristic_occupancy` may build (a coarse map's heuristic grid).
HEURISTIC_MAP_CELLS = 4_000_000


def heuristic_occupancy(world: World, need: float) -> OccupancyMap:
    """The map the obstacle-aware heuristic blocks its cells on: the world's own, unless its cells are so coarse
    that a cell wholly inside an obstacle looks free (its centre's clearance, 0, plus the half-diagonal h
    exceeds ``need``: a 1 m grid map's one-cell walls vanished from the heuristic, and a 165 m route spent
    100,000 expansions against one).  Then the same obstacles measured on a grid fine enough that h <= need / 2
    (a grid map's cells split into equal squares, exactly the same area), within :data:`HEURISTIC_MAP_CELLS`."""
    occ = world.occupancy
    res = occ.grid.resolution
    if occ.grid.half_diagonal <= need / 2.0 or need <= 0.0:
        return occ
    m = math.ceil(res / (need * math.sqrt(2.0) / 2.0))
    while m > 1 and occ.grid.nx * occ.grid.ny * m * m > HEURISTIC_MAP_CELLS:
        m -= 1
    if m <= 1:
        return occ
    hit = world.derived_maps.get(need)
    if hit is None or hit[0] is not occ:  # made once per map (retry stages and a sweep's poses share it)
        hit = world.derived_maps[need] = (occ, _finer_occupancy(world, m, need))
    return hit[1]


def _finer_occupancy(world: World, m: int, need: float) -> OccupancyMap:
    """``world``'s obstacles measured on a grid m times finer (a grid map's cells split into m x m squares),
    distances exact up to ``need`` and beyond."""
    occ, res = world.occupancy, world.occupancy.grid.resolution
    problem = world.problem
    grid = GridSpec(occ.grid.width, occ.grid.height, res / m)
    raster = world.polygons if problem.cells_from is None else world.polygons[: problem.cells_from]
    cells = None if problem.cells is None else np.repeat(np.repeat(problem.cells, m, axis=0), m, axis=1)
    if cells is not None and cells.shape != (grid.ny, grid.nx):  # rounding of the finer grid's size
        fine = np.zeros((grid.ny, grid.nx), dtype=bool)
        ny, nx = min(grid.ny, cells.shape[0]), min(grid.nx, cells.shape[1])
        fine[:ny, :nx] = cells[:ny, :nx]
        cells = fine
    return build_occupancy(grid, raster, need, cells=cells)


#: The footprint check's obstacle-aware heuristic is measured at the rear axle unless the rear axle's guaranteed
#: clearance is below this share of the half width (a rear axle at the rear bumper): then at the point on the
#: centerline with the most (:func:`holonomic_point`).
SHIFT_BELOW = 0.1


def holonomic_point(world: World) -> tuple[float, float]:
    """Where the obstacle-aware heuristic is measured and what clearance every valid pose gives that point:
    (d metres ahead of the rear axle along the heading, the clearance).  d = 0 (the rear axle,
    :func:`rear_axle_clearance`) unless the footprint check's rear overhang leaves it less than
    :data:`SHIFT_BELOW` of the half width: then the point of the centerline a half width from the rear
    bumper (or the body's middle, if shorter), whose clearance is the smaller of its distances to the
    rectangle's sides, rear and front."""
    need = rear_axle_clearance(world)
    veh = world.vehicle
    if world.problem.planner.collision != "footprint" or need >= SHIFT_BELOW * veh.half_width:
        return 0.0, need
    d = min(veh.half_width, (veh.front_extent - veh.rear_extent) / 2.0) - veh.rear_overhang
    if d <= 0.0:
        return 0.0, need
    return d, min(veh.rear_overhang + d, veh.half_width, veh.front_extent - d)


def rear_axle_clearance(world: World) -> float:
    """A distance (m) from the rear axle to every obstacle that any pose passing the check guarantees."""
    veh = world.vehicle
    if world.problem.planner.collision == "footprint":
        return min(veh.rear_overhang, veh.half_width)
    # every centerline sample is farther than R; the rear axle is within half a spacing of one
    return world.occupancy.inflation_radius - world.primitives.sampling.centerline_spacing / 2.0


def assemble(world: World, out: SearchOutcome, map_time: float, backwards: bool = False) -> PlanResult:
    """Turn the search tree into path rows, the input history and the branch table, and verify the path.

    ``backwards``: the tree was grown from the goal (``search_from: goal``); the
    path found runs goal -> start and is reversed (:func:`reverse_path`).
    """
    sc = world.problem
    path, steering, nodes = _path_rows(world, out, backwards)
    branches, parent, bdelta, bspeed, path_branches = _branch_table(world, out, nodes, backwards)
    status, reason, report = Status(out.status), out.reason, None
    extra: dict = {}
    if status == Status.SUCCESS:
        report = _verify(world, path, world.vehicle, exact_goal=out.analytic is not None)
        if not report.passed:
            status = Status.VERIFICATION_FAILED
            reason = "; ".join(f"{c.name}: {c.detail}" for c in report.failures())
        if sc.padding > 0.0:
            # vehicle.padding: the padded body is what was checked and verified; the car itself is at least
            # ``padding`` farther from everything, and its own clearance is reported beside.
            body = _verify(world, path, sc.body, exact_goal=out.analytic is not None)
            extra = {"padding_m": sc.padding, "min_clearance_body_m": round(float(body.min_clearance), 6)}
    return PlanResult(
        problem=sc,
        status=status,
        reason=reason,
        path=path,
        steering=steering,
        expansions=out.expansions,
        generated=out.generated,
        collision_free=out.collision_free,
        pruned=out.pruned,
        map_time_s=map_time,
        search_time_s=out.search_time_s,
        verification=report,
        branches=branches,
        branch_parent=parent,
        branch_delta=bdelta,
        branch_speed=bspeed,
        path_branches=path_branches,
        inflation_radius=world.occupancy.inflation_radius,
        extra=extra,
    )


def _path_rows(world: World, out: SearchOutcome, backwards: bool) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """Path rows t, x, y, psi, v, delta (scenario frame), the steering history, and the tree nodes followed."""
    sc = world.problem
    spec = sc.planner
    tree = out.tree
    prims = world.primitives.primitives
    dt = spec.time_step
    nodes = tree.path_nodes(out.goal_node)
    rows = [tree.pose[0][None, :]]
    steer_rows = []
    t = 0.0
    deltas: list[float] = []
    speeds: list[float] = []
    for k, n in enumerate(nodes[1:]):
        last = k == len(nodes) - 2
        m = out.goal_sample if last else out.branch_samples.get(n, world.primitives.n_samples)
        br = tree.branch[n][1 : m + 1]
        prim = prims[tree.prim[n]]
        rows.append(br)
        deltas.extend([prim.delta] * m)
        speeds.extend([prim.speed] * m)
        steer_rows.append([k, t, t + m * dt, prim.delta, prim.speed])
        t += m * dt
    poses = np.concatenate(rows)
    times = np.arange(len(poses)) * dt
    if out.analytic is not None:
        # >>> beyond the paper: the analytic curve to the goal, rows every time_step and at each piece's end
        from hastar_cli.planning.analytic import shot_rows

        ts, sp, sv, sd, srows = shot_rows(out.analytic, float(times[-1]), spec.speed, dt)
        times = np.concatenate([times, ts])
        poses = np.concatenate([poses, sp])
        speeds.extend(sv.tolist())
        deltas.extend(sd.tolist())
        for r in srows:
            steer_rows.append([len(steer_rows), *r])
    path = np.zeros((len(poses), 6))
    path[:, 0] = times
    path[:, 1:4] = world.to_scenario(poses)
    if out.analytic is not None:
        _end_exactly_at(path, sc.start if backwards else sc.goal)
    if deltas:
        path[:-1, 4] = speeds
        path[:-1, 5] = deltas
        path[-1, 4:6] = path[-2, 4:6]
    else:
        path[:, 4] = spec.speed
    steering = np.array(steer_rows, dtype=float).reshape(-1, 5)
    if backwards:
        path, steering = reverse_path(path, steering)
        _end_exactly_at(path, sc.goal)
    return path, steering, nodes


def _end_exactly_at(path: np.ndarray, g) -> None:
    """The last row is the pose ``g`` itself (an analytic curve ends there), its heading kept continuous."""
    path[-1, 1:4] = (g.x, g.y, g.psi + 2 * math.pi * round((path[-1, 3] - g.psi) / (2 * math.pi)))


def _branch_table(world: World, out: SearchOutcome, nodes: list[int], backwards: bool) -> tuple[np.ndarray, ...]:
    """Every collision-free branch (Fig. 9) in the scenario frame, its parent, delta and speed, and the
    indices of the branches the path follows, in driving order."""
    tree = out.tree
    prims = world.primitives.primitives
    # Branch b ends at node b + 1 (node 0, the start, has no branch).
    if len(tree.pose) > 1:
        branches = world.to_scenario(tree.branch_array())
        parent = np.array(tree.parent[1:], dtype=np.int64) - 1
        bdelta = np.array([prims[p].delta for p in tree.prim[1:]])
        bspeed = np.array([prims[p].speed for p in tree.prim[1:]])
    else:
        s1 = world.primitives.n_samples + 1
        branches = np.zeros((0, s1, 3))
        parent = np.zeros(0, dtype=np.int64)
        bdelta = bspeed = np.zeros(0)
    path_branches = np.array(nodes[1:], dtype=np.int64) - 1
    if backwards:
        path_branches = path_branches[::-1].copy()  # in driving order (each branch drawn as the tree grew it)
    return branches, parent, bdelta, bspeed, path_branches


def _verify(world: World, path: np.ndarray, vehicle: Vehicle, exact_goal: bool) -> VerificationReport:
    """The exact check of ``path`` for ``vehicle`` against the problem's obstacles as drawn (scenario frame)."""
    inputs = {**world.problem.check_inputs(), "vehicle": vehicle}
    return verify_path(path, **inputs, exact_goal=exact_goal, obstacles=world.obstacles)


def reverse_path(path: np.ndarray, steering: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The same motion driven the other way round: rows in reverse order, each step backwards in time.

    Row i of ``path`` holds the inputs (v, delta) from row i to row i + 1; the
    step from row i + 1 back to row i follows the same arc at -v with the same
    delta.  Times become T - t.  Steering rows likewise, re-indexed.
    """
    T = float(path[-1, 0])
    out = path[::-1].copy()
    out[:, 0] = T - out[:, 0]
    out[0, 0] = 0.0
    if len(path) > 1:
        out[:-1, 4] = -path[::-1][1:, 4]
        out[:-1, 5] = path[::-1][1:, 5]
        out[-1, 4:6] = out[-2, 4:6]
    st = steering[::-1].copy()
    if len(st):
        st[:, 0] = np.arange(len(st))
        st[:, 1], st[:, 2] = T - steering[::-1, 2], T - steering[::-1, 1]
        st[:, 4] = -st[:, 4]
    return out, st


def directions_of(spec) -> tuple[int, ...]:
    """Allowed signs of motion for planner settings (-1 reverse, +1 forward), following ``directions``
    (``reverse`` drives at ``speed`` as given, so a positive speed there means forward)."""
    return motion_signs(spec.speeds)

"""``plan(scenario)``: build the map, search, assemble and verify the path.

Pure: takes a validated :class:`~hastar_cli.scenario.Scenario`, returns a
:class:`PlanResult`; never touches files, never imports plotting code.
Internally everything runs in a local frame whose origin is the bounds'
lower-left corner; results are reported in the scenario's own frame.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .errors import PoseInCollision
from .model import Vehicle, wrap_angle
from .occupancy import GridSpec, OccupancyMap, build_occupancy
from .primitives import CenterlineChecker, PrimitiveSet, build_primitives, sampling_plan
from .scenario import Scenario
from .search import SearchOutcome, SearchSettings
from .search_fast import search_fast
from .verify import VerificationReport, body_clearance, verify_path


@dataclass
class World:
    """The scenario made ready for planning: vehicle, local-frame geometry, map and primitives."""

    scenario: Scenario
    vehicle: Vehicle
    origin: np.ndarray  # scenario-frame coordinates of the local origin
    polygons: list[np.ndarray]  # local frame
    occupancy: OccupancyMap
    primitives: PrimitiveSet
    checker: CenterlineChecker
    build_time_s: float  # s, everything below (map + primitives + checker)
    occupancy_time_s: float = 0.0  # s, of which rasterizing and inflating the map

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


@dataclass
class PlanResult:
    """What a plan produced.  ``path`` rows are t, x, y, psi, v, delta in the scenario frame."""

    scenario: Scenario
    status: str  # success | no_path | verification_failed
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
        return self.status == "success"

    @property
    def planning_time_s(self) -> float:
        return self.map_time_s + self.search_time_s

    @property
    def final_pose(self) -> np.ndarray:
        return self.path[-1, 1:4]

    @property
    def path_length_m(self) -> float:
        return float(np.hypot(np.diff(self.path[:, 1]), np.diff(self.path[:, 2])).sum()) if len(self.path) > 1 else 0.0

    @property
    def actions(self) -> int:
        return len(self.steering)

    @property
    def goal_position_error(self) -> float:
        g = self.scenario.goal
        return float(math.hypot(self.path[-1, 1] - g.x, self.path[-1, 2] - g.y))

    @property
    def goal_heading_error(self) -> float:
        return abs(float(wrap_angle(self.path[-1, 3] - self.scenario.goal.psi)))


def build_world(scenario: Scenario) -> World:
    """Rasterize and inflate the map and precompute the primitives (the part a sweep shares)."""
    t0 = time.perf_counter()
    spec = scenario.planner
    vehicle = Vehicle.from_spec(scenario.vehicle, spec.max_steer)
    xmin, ymin, xmax, ymax = scenario.map.bounds
    origin = np.array([xmin, ymin], dtype=float)
    polygons = [p - origin for p in scenario.map.polygons()]
    res = scenario.map.resolution
    sampling = sampling_plan(vehicle, res, vehicle.max_curvature)
    grid = GridSpec(xmax - xmin, ymax - ymin, res)
    t_occ = time.perf_counter()
    occ = build_occupancy(grid, polygons, vehicle.half_width + sampling.margin)
    t_occ = time.perf_counter() - t_occ
    prims = build_primitives(vehicle, spec.steering_angles, [spec.speed], spec.duration, spec.time_step, sampling)
    checker = CenterlineChecker(occ, prims)
    return World(scenario, vehicle, origin, polygons, occ, prims, checker, time.perf_counter() - t0, t_occ)


def pose_collides(world: World, local_pose: np.ndarray) -> bool:
    """The planner's own check of one pose: any centerline sample in an inflated cell."""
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
    sc = world.scenario
    for which, pose in (("start", sc.start), ("goal", sc.goal)):
        local = world.to_local(pose.as_array())
        if not pose_collides(world, local):
            continue
        R = world.occupancy.inflation_radius
        two_h = 2.0 * world.occupancy.grid.half_diagonal
        offs = np.array([world.vehicle.rear_extent, world.vehicle.front_extent])
        seg = np.column_stack([local[0] + offs * math.cos(local[2]), local[1] + offs * math.sin(local[2])])
        clear_line = _segment_clearance(seg, world)
        body = float(body_clearance(local[None, :], world.vehicle, world.polygons, world.local_bounds)[0])
        if body <= 0:
            body_txt = "the vehicle body itself overlaps an obstacle or leaves the map"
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
            f"{which} pose ({pose.x:g}, {pose.y:g}, {pose.psi:g}) is in collision: {where} ({body_txt}); "
            f"the planner's check frees every pose whose centerline clears {free_at:.3f} m (inflation "
            f"{R:.3f} m = half width {world.vehicle.half_width:.3f} m + sampling margin "
            f"{R - world.vehicle.half_width:.3f} m, plus {two_h:.3f} m for the "
            f"{world.occupancy.grid.resolution:g} m grid): {fix}",
            clearance=clear_line,
            required=free_at,
        )


def _segment_clearance(seg: np.ndarray, world: World) -> float:
    import shapely

    line = shapely.LineString(seg)
    gx, gy = world.occupancy.grid.width, world.occupancy.grid.height
    to_bounds = float(np.minimum.reduce([seg[:, 0], gx - seg[:, 0], seg[:, 1], gy - seg[:, 1]]).min())
    if not world.polygons:
        return to_bounds
    obst = shapely.union_all([shapely.Polygon(p) for p in world.polygons])
    return min(float(shapely.distance(line, obst)), to_bounds)


def plan(scenario: Scenario, world: World | None = None, source: str = "scenario") -> PlanResult:
    """Plan ``scenario`` with the paper's modified Hybrid A*.

    Raises :class:`~hastar_cli.errors.PoseInCollision` for an invalid start or
    goal; otherwise returns a result whose ``status`` says what happened.
    ``world`` may be passed in to share one map across many plans (sweeps).
    """
    if world is None:
        world = build_world(scenario)
        map_time = world.build_time_s
    else:
        map_time = 0.0
    check_endpoints(world, source)
    spec = scenario.planner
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
    start = world.to_local(scenario.start.as_array())
    goal = world.to_local(scenario.goal.as_array())
    out = search_fast(start, goal, world.primitives, world.checker, settings)  # = search(), faster
    return assemble(world, out, map_time)


def assemble(world: World, out: SearchOutcome, map_time: float) -> PlanResult:
    """Turn the search tree into path rows, the input history, the branch table, and verify."""
    sc = world.scenario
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
        m = out.goal_sample if last else world.primitives.n_samples
        br = tree.branch[n][1 : m + 1]
        prim = prims[tree.prim[n]]
        rows.append(br)
        deltas.extend([prim.delta] * m)
        speeds.extend([prim.speed] * m)
        steer_rows.append([k, t, t + m * dt, prim.delta, prim.speed])
        t += m * dt
    poses = np.concatenate(rows)
    n = len(poses)
    path = np.zeros((n, 6))
    path[:, 0] = np.arange(n) * dt
    path[:, 1:4] = world.to_scenario(poses)
    if deltas:
        path[:-1, 4] = speeds
        path[:-1, 5] = deltas
        path[-1, 4:6] = path[-2, 4:6]
    else:
        path[:, 4] = spec.speed
    steering = np.array(steer_rows, dtype=float).reshape(-1, 5)
    # Branch b ends at node b + 1 (node 0, the start, has no branch).
    if len(tree.pose) > 1:
        branches = world.to_scenario(np.stack(tree.branch[1:]))
        parent = np.array(tree.parent[1:], dtype=np.int64) - 1
        bdelta = np.array([prims[p].delta for p in tree.prim[1:]])
        bspeed = np.array([prims[p].speed for p in tree.prim[1:]])
    else:
        s1 = world.primitives.n_samples + 1
        branches = np.zeros((0, s1, 3))
        parent = np.zeros(0, dtype=np.int64)
        bdelta = bspeed = np.zeros(0)
    path_branches = np.array(nodes[1:], dtype=np.int64) - 1

    status, reason, report = out.status, out.reason, None
    if status == "success":
        report = verify_path(
            path, world.vehicle, [p + world.origin for p in world.polygons], tuple(sc.map.bounds),
            sc.start.as_array(), sc.goal.as_array(),
            (spec.goal_tolerance.position, spec.goal_tolerance.heading), directions_of(spec),
        )
        if not report.passed:
            status = "verification_failed"
            reason = "; ".join(f"{c.name}: {c.detail}" for c in report.failures())
    return PlanResult(
        scenario=sc, status=status, reason=reason, path=path, steering=steering,
        expansions=out.expansions, generated=out.generated, collision_free=out.collision_free,
        pruned=out.pruned, map_time_s=map_time, search_time_s=out.search_time_s, verification=report,
        branches=branches, branch_parent=parent, branch_delta=bdelta, branch_speed=bspeed,
        path_branches=path_branches, inflation_radius=world.occupancy.inflation_radius,
    )


def directions_of(spec) -> tuple[int, ...]:
    """Allowed signs of motion for a planner spec (-1 reverse, +1 forward)."""
    return tuple(sorted({1 if v > 0 else -1 for v in [spec.speed]}))

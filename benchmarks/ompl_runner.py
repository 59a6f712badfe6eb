"""OMPL RRTConnect on a hastar scenario: the yardstick of issue 13.

    python benchmarks/ompl_runner.py SCENARIO.yaml [--seed N] [--time-limit S] [--segment M] [--json]

What it sets up, from the scenario as ``hastar_cli.load_scenario`` reads it:

* state space: OMPL's Reeds-Shepp space (``ompl.base.ReedsSheppStateSpace``) with the vehicle's
  minimum turning radius ``wheelbase / tan(max_steer)`` (rear axle at full lock, as hastar's
  vehicle model derives it; ``max_steer`` = the largest ``|planner.steering_angles|``), x/y bounds
  = ``map.bounds``; forward and reverse motion.
* validity: the exact vehicle rectangle (rear axle at the state; from ``-rear_overhang`` to
  ``length - rear_overhang`` along the heading, ``width`` across; ``rear_overhang`` defaults to
  ``(length - wheelbase) / 2`` as in hastar) must lie inside the bounds and must not touch any
  obstacle polygon as drawn (``map.polygons()``: rectangles as their vertices, self-intersecting
  polygons as hastar's covering repair), tested with shapely on the prepared union of the polygons; touching is a
  collision, as in ``hastar verify``.
* motion validation: OMPL's discrete motion validator along the Reeds-Shepp curve, one state every
  ``--segment`` metres of rear-axle arc (default 0.02 m, about hastar's footprint pose step of
  half a 0.05 m cell; the longest-valid-segment fraction is set
  from the space's maximum extent so that this holds on every map size).
* planner: RRTConnect (OMPL defaults), stopped at its first exact solution or after ``--time-limit``
  seconds of CPU time (default 30; CPU, not wall, so the limit does not depend on the load).
  No simplification (the first solution is what is timed and measured).
* time: ``time.process_time()`` of this process around ``SimpleSetup.solve`` (setup included; the
  validity checker runs in Python, so it is counted) and the wall time.
* length: ``PathGeometric.length()`` (sum of Reeds-Shepp distances = metres driven by the rear
  axle).
* verification: the solution is interpolated along its Reeds-Shepp curves so consecutive states are
  at most ``--verify-step`` m (default 0.005 m) of rear-axle arc apart, and every rectangle is
  tested exactly (vectorised shapely); ``verified`` also requires the ends to be the scenario's
  start and goal. This is a dense sampling, not a proof of the continuous motion.

Seeds: OMPL's global seed can only be set before its first random number generator exists, so one
process plans one seed; ``benchmarks/compare.py`` starts one subprocess per (scenario, seed).
The same seed, scenario and OMPL build give the same result (RRTConnect is single-threaded).

Exit code 0 when it printed a result (solved or not), 2 when the scenario or OMPL is missing.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np


def _geometry(ring: np.ndarray):
    """An obstacle as shapely sees it: its polygon, or, for a ring that encloses no area (a wall drawn as a
    line; a union would drop it), the ring's edges."""
    import shapely

    if len(ring) >= 3:
        poly = shapely.Polygon(ring)
        if poly.area > 0:
            return poly
    return shapely.LineString(np.vstack([ring, ring[:1]]))


@dataclass
class OmplResult:
    scenario: str
    planner: str
    seed: int | None
    solved: bool  # an exact solution was found within the time limit
    status: str  # OMPL's PlannerStatus string
    cpu_s: float  # process CPU time around solve()
    wall_s: float
    path_length_m: float | None
    states: int  # states in the first solution (before interpolation)
    cusps: int | None  # gear changes along the solution (from the dense poses)
    verified: bool | None  # dense exact check of the solution; None when not solved
    verify_samples: int
    min_clearance_m: float | None  # smallest exact rectangle-obstacle distance over the samples
    validity_checks: int  # calls of the validity checker during solve()
    turning_radius_m: float
    segment_m: float


class RectangleChecker:
    """Exact vehicle rectangle vs. obstacle polygons and bounds (shapely, prepared)."""

    def __init__(self, scenario):
        import shapely

        veh = scenario.vehicle
        rear = (veh.length - veh.wheelbase) / 2.0 if veh.rear_overhang is None else float(veh.rear_overhang)
        self.rear, self.front, self.half = -rear, veh.length - rear, veh.width / 2.0
        self.corners = np.array(
            [[self.rear, -self.half], [self.front, -self.half], [self.front, self.half], [self.rear, self.half]]
        )
        self.bounds = tuple(float(b) for b in scenario.map.bounds)
        polys = [_geometry(np.asarray(p, dtype=float)) for p in scenario.map.polygons()]
        self.polys = polys
        self.union = shapely.union_all(polys) if polys else shapely.Polygon()
        shapely.prepare(self.union)  # prepared: intersects() is a fast predicate
        self.empty = self.union.is_empty
        self._rect = shapely.Polygon(self.corners)
        self.calls = 0

    def free(self, x: float, y: float, psi: float) -> bool:
        """True when the rectangle at rear-axle pose (x, y, psi) is strictly inside the bounds and
        touches no obstacle (about 8 us: plain floats, then one prepared shapely predicate)."""
        import shapely

        self.calls += 1
        c, s = math.cos(psi), math.sin(psi)
        r, f, h = self.rear, self.front, self.half
        k = [
            (x + c * r + s * h, y + s * r - c * h),
            (x + c * f + s * h, y + s * f - c * h),
            (x + c * f - s * h, y + s * f + c * h),
            (x + c * r - s * h, y + s * r + c * h),
        ]
        xmin, ymin, xmax, ymax = self.bounds
        for px, py in k:
            if not (xmin < px < xmax and ymin < py < ymax):
                return False
        if self.empty:
            return True
        k.append(k[0])
        # set_coordinates returns a new polygon for a scalar geometry: faster than Polygon(k)
        return not self.union.intersects(shapely.set_coordinates(self._rect, k))

    def clearances(self, poses: np.ndarray) -> np.ndarray:
        """Exact distance of each pose's rectangle to the obstacles and to the bounds' edges (<= 0: not free)."""
        import shapely

        poses = np.asarray(poses, dtype=float)
        c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        k = self.corners
        xs = poses[:, 0:1] + c[:, None] * k[None, :, 0] - s[:, None] * k[None, :, 1]
        ys = poses[:, 1:2] + s[:, None] * k[None, :, 0] + c[:, None] * k[None, :, 1]
        rects = shapely.polygons(np.stack((xs, ys), axis=-1))
        xmin, ymin, xmax, ymax = self.bounds
        edge = np.minimum.reduce([xs.min(1) - xmin, xmax - xs.max(1), ys.min(1) - ymin, ymax - ys.max(1)])
        if self.union.is_empty:
            return edge
        hit = shapely.intersects(self.union, rects)
        dist = shapely.distance(self.union, rects)
        dist = np.where(hit, 0.0, dist)
        return np.minimum(dist, edge)


def turning_radius(scenario) -> float:
    """Rear-axle radius at full lock: wheelbase / tan(max |steering angle|) (hastar's Vehicle)."""
    max_steer = max(abs(float(d)) for d in scenario.planner.steering_angles)
    return scenario.vehicle.wheelbase / math.tan(max_steer)


def _import_ompl():
    try:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise SystemExit(f"ompl is not installed ({exc}); pip install -e '.[bench]'") from None
    return ob, og, ou


def solve(
    scenario,
    source: str = "scenario",
    seed: int | None = None,
    time_limit: float = 30.0,
    segment: float = 0.02,
    verify_step: float = 0.005,
) -> OmplResult:
    """Plan ``scenario`` (a loaded hastar Scenario) with RRTConnect to its first solution."""
    ob, og, ou = _import_ompl()
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    if seed is not None:
        ou.RNG.setSeed(int(seed))  # effective only before OMPL's first RNG: one seed per process
    checker = RectangleChecker(scenario)
    radius = turning_radius(scenario)
    space = ob.ReedsSheppStateSpace(radius)
    xmin, ymin, xmax, ymax = checker.bounds
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, xmin)
    bounds.setLow(1, ymin)
    bounds.setHigh(0, xmax)
    bounds.setHigh(1, ymax)
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)

    def valid(state) -> bool:
        return checker.free(state.getX(), state.getY(), state.getYaw())

    ss.setStateValidityChecker(valid)
    si = ss.getSpaceInformation()
    # longest valid segment = fraction * maximum extent (metres of Reeds-Shepp distance)
    si.setStateValidityCheckingResolution(segment / space.getMaximumExtent())
    start, goal = space.allocState(), space.allocState()
    for st, pose in ((start, scenario.start), (goal, scenario.goal)):
        st.setX(float(pose.x))
        st.setY(float(pose.y))
        st.setYaw(_wrap(float(pose.psi)))  # OMPL's SO(2) bounds are [-pi, pi)
    ss.setStartAndGoalStates(start, goal)
    planner = og.RRTConnect(si)
    ss.setPlanner(planner)

    checker.calls = 0
    c0, w0 = time.process_time(), time.perf_counter()
    # the limit is CPU time of this process, so an unsolved run costs the same on a busy machine;
    # the condition is evaluated by the planner between iterations (no watcher thread)
    limit = float(time_limit)
    status = ss.solve(ob.PlannerTerminationCondition(lambda: time.process_time() - c0 >= limit))
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    calls = checker.calls
    solved = bool(status) and ss.haveExactSolutionPath()
    length = cusps = verified = min_clear = None
    n_states, n_verify = 0, 0
    if solved:
        path = ss.getSolutionPath()
        length = float(path.length())
        n_states = int(path.getStateCount())
        poses = _dense_poses(space, path, verify_step)
        cusps = _count_cusps(poses)
        n_verify = len(poses)
        clear = checker.clearances(poses)
        min_clear = float(clear.min())
        ends_ok = np.allclose(
            poses[0], [scenario.start.x, scenario.start.y, _wrap(scenario.start.psi)], atol=1e-6
        ) and _pose_close(poses[-1], scenario.goal)
        verified = bool(min_clear > 0.0 and ends_ok)
    return OmplResult(
        source,
        "RRTConnect",
        seed,
        solved,
        status.asString(),
        cpu,
        wall,
        length,
        n_states,
        cusps,
        verified,
        n_verify,
        min_clear,
        calls,
        radius,
        segment,
    )


def _wrap(a: float) -> float:
    """Angle in [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def _pose_close(p: np.ndarray, pose) -> bool:
    return math.hypot(p[0] - pose.x, p[1] - pose.y) <= 1e-6 and abs(_wrap(p[2] - pose.psi)) <= 1e-6


def _dense_poses(space, path, step: float) -> np.ndarray:
    """Poses along every Reeds-Shepp piece of ``path``, at most ``step`` m apart, both ends included."""
    out = []
    tmp = space.allocState()
    states = path.getStates()
    for i in range(len(states) - 1):
        a, b = states[i], states[i + 1]
        d = space.distance(a, b)
        n = max(1, int(math.ceil(d / step)))
        for j in range(n):
            space.interpolate(a, b, j / n, tmp)
            out.append((tmp.getX(), tmp.getY(), tmp.getYaw()))
    last = states[-1]
    out.append((last.getX(), last.getY(), last.getYaw()))
    return np.array(out)


def _count_cusps(poses: np.ndarray) -> int:
    """Gear changes along dense poses: sign changes of the motion along the heading (steps > 0.1 mm)."""
    d = np.diff(poses[:, :2], axis=0)
    along = d[:, 0] * np.cos(poses[:-1, 2]) + d[:, 1] * np.sin(poses[:-1, 2])
    signs = np.sign(along[np.abs(along) > 1e-4])
    return int(np.count_nonzero(signs[1:] != signs[:-1]))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario", type=Path)
    ap.add_argument("--seed", type=int, default=None, help="OMPL RNG seed (deterministic); default: OMPL's own")
    ap.add_argument("--time-limit", type=float, default=30.0, help="CPU seconds of solve() before giving up")
    ap.add_argument("--segment", type=float, default=0.02, help="motion check: metres of rear-axle arc per state")
    ap.add_argument("--verify-step", type=float, default=0.005, help="metres between verified poses")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    import hastar_cli
    from hastar_cli.errors import HastarError

    try:
        sc = hastar_cli.load_scenario(a.scenario)
    except HastarError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    r = solve(sc, str(a.scenario), a.seed, a.time_limit, a.segment, a.verify_step)
    if a.json:
        print(json.dumps(asdict(r)))
    else:
        ln = "-" if r.path_length_m is None else f"{r.path_length_m:.2f} m"
        print(
            f"{r.scenario}: {'solved' if r.solved else 'not solved'} ({r.status}), cpu {r.cpu_s:.3f} s, "
            f"wall {r.wall_s:.3f} s, length {ln}, cusps {r.cusps}, verified {r.verified} "
            f"({r.verify_samples} poses, min clearance {r.min_clearance_m}), {r.validity_checks} checks, "
            f"turning radius {r.turning_radius_m:.3f} m, seed {r.seed}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())

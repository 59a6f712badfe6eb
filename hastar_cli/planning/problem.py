"""The planning problem as the core receives it: frozen, typed values, no pydantic, no files.

The scenario layer (:mod:`hastar_cli.scenario`) validates a YAML file and turns it into a
:class:`Problem` (:meth:`hastar_cli.scenario.spec.Scenario.to_problem`); everything below that line
(planning, verification) reads only these objects.  Units: metres, seconds, radians; poses are
rear-axle poses in the scenario frame, heading ``psi`` counter-clockwise from +x.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from hastar_cli.geometry.vehicle import Vehicle


class Status(str, enum.Enum):
    """How a plan ended.  A ``str`` enum: ``Status.SUCCESS == "success"``, and it is written as its value."""

    SUCCESS = "success"
    NO_PATH = "no_path"
    VERIFICATION_FAILED = "verification_failed"

    def __str__(self) -> str:
        return self.value

    def __format__(self, spec: str) -> str:
        return format(self.value, spec)


class Directions(str, enum.Enum):
    """Which speeds the primitives use (``planner.directions``): ``speed`` as given (the paper's reverse), |speed| forward, or both."""

    REVERSE = "reverse"
    FORWARD = "forward"
    BOTH = "both"

    def __str__(self) -> str:
        return self.value

    def __format__(self, spec: str) -> str:
        return format(self.value, spec)


def leaves_the_paper(collision: str, directions: str, heuristic: str, analytic_expansion: bool) -> bool:
    """The settings leave the paper's configuration: the footprint check, both directions, a length heuristic
    or analytic expansion (what :attr:`PlannerSettings.general` and the scenario layer's defaults ask)."""
    return collision == "footprint" or directions == "both" or heuristic != "quadratic" or analytic_expansion is True


@dataclass(frozen=True)
class Pose:
    """A rear-axle pose: x, y in metres, psi in radians CCW from +x."""

    x: float
    y: float
    psi: float

    def as_array(self) -> np.ndarray:
        return np.array([self.x, self.y, self.psi], dtype=float)


@dataclass(frozen=True)
class GoalTolerance:
    """How close the path's last pose must come to the goal: metres and radians (|wrapped error|)."""

    position: float
    heading: float


def samples_per_primitive(duration: float, time_step: float) -> int:
    """Samples of one primitive after its start (duration is a whole number of time steps)."""
    return int(round(duration / time_step))


def full_lock(steering_angles) -> float:
    """rad: the largest steering magnitude among the primitives."""
    return max(abs(d) for d in steering_angles)


def primitive_speeds(speed: float, directions: str) -> list[float]:
    """Signed primitive speeds (m/s), in primitive order: ``speed`` as given (reverse, the paper's), |speed|
    forward, or both."""
    v = abs(speed)
    return {Directions.REVERSE: [speed], Directions.FORWARD: [v], Directions.BOTH: [-v, v]}[Directions(directions)]


def motion_signs(speeds) -> tuple[int, ...]:
    """The allowed signs of motion (-1 reverse, +1 forward) of primitives with these signed speeds."""
    return tuple(sorted({1 if v > 0 else -1 for v in speeds}))


@dataclass(frozen=True)
class PlannerSettings:
    """Search settings (``planner:`` in a scenario; Table 3's values are the scenario layer's defaults)."""

    Q: tuple[tuple[float, float, float], ...]  # Eq. 10's weight matrix, 3 x 3
    K_A: float  # Eq. 11's weight on the number of actions
    speed: float  # m/s, signed: negative = reverse (the paper's -1)
    duration: float  # s, one primitive
    steering_angles: tuple[float, ...]  # rad
    time_step: float  # s, between samples of a primitive
    goal_tolerance: GoalTolerance
    max_expansions: int
    time_limit: float  # s
    xy_cell: float  # m, revisit lattice
    heading_cell: float  # rad, revisit lattice
    collision: str = "centerline"  # centerline | footprint
    directions: Directions = Directions.REVERSE
    reverse_cost: float = 1.0
    direction_switch_cost: float = 0.0
    heuristic: str = "quadratic"  # quadratic | reeds_shepp | holonomic | max
    heuristic_weight: float = 1.0
    analytic_expansion: bool = False
    analytic_interval: int = 1
    partial_branches: bool = False
    search_from: str = "start"  # start | goal | auto (planner.resolve_search_from picks one per plan)
    retry: bool = True  # general configurations: retry finer when no path is found (see planner.stages)

    @property
    def general(self) -> bool:
        """True when the settings leave the paper's configuration (the footprint check, both directions, a
        length heuristic or analytic expansion): the planner then schedules analytic expansion by distance
        and retries on a finer lattice (:func:`hastar_cli.planning.planner.stages`)."""
        return leaves_the_paper(
            self.collision, str(Directions(self.directions)), self.heuristic, self.analytic_expansion
        )

    @property
    def samples_per_primitive(self) -> int:
        return samples_per_primitive(self.duration, self.time_step)

    @property
    def max_steer(self) -> float:
        """rad: the largest steering magnitude among the primitives (full lock)."""
        return full_lock(self.steering_angles)

    @property
    def speeds(self) -> list[float]:
        """Signed primitive speeds (m/s), in primitive order, for ``directions``."""
        return primitive_speeds(self.speed, self.directions)


@dataclass(frozen=True)
class Problem:
    """One planning problem: the lot, the vehicle, the two poses and the search settings."""

    name: str
    bounds: tuple[float, float, float, float]  # xmin, ymin, xmax, ymax (m); outside is occupied
    resolution: float  # m per occupancy cell
    polygons: tuple[np.ndarray, ...]  # simple (n, 2) obstacle rings, scenario frame (repaired where needed)
    vehicle: Vehicle  # the body checked and verified: the car grown by ``padding`` on every side
    start: Pose
    goal: Pose
    planner: PlannerSettings
    #: Occupied cells of a grid map on this problem's own grid (bool, [iy, ix], cell (0, 0) at the bounds'
    #: lower-left corner), each the closed square it covers; their rectangles are in ``polygons`` too (for
    #: verification), but the map measures the squares directly.  None: no grid map, or a rotated one (whose
    #: cells are ordinary polygons).
    cells: np.ndarray | None = None
    #: Where ``cells``' rectangles start in ``polygons`` (they are the last ones); None: no such rectangles.
    cells_from: int | None = None
    padding: float = 0.0  # m, the margin ``vehicle`` includes (``vehicle.padding``)

    def rasterized_polygons(self) -> tuple[np.ndarray, ...]:
        """The polygons the map must measure as polygons: all but ``cells``' own rectangles."""
        return self.polygons if self.cells_from is None else self.polygons[: self.cells_from]

    @property
    def body(self) -> Vehicle:
        """The car itself, without ``padding``."""
        if self.padding == 0.0:
            return self.vehicle
        v, p = self.vehicle, self.padding
        return Vehicle(v.wheelbase, v.length - 2.0 * p, v.width - 2.0 * p, v.rear_overhang - p, v.max_steer)

    drawn: tuple[np.ndarray, ...] = ()  # rings of the repaired polygons as drawn (verification checks their edges)

    def check_inputs(self) -> dict:
        """What the exact checks (:func:`~hastar_cli.verify.path.verify_path`, and the trajectory check) take
        besides the rows, as keyword arguments: the vehicle, the obstacles and bounds, start, goal, goal
        tolerance, the allowed signs of motion and the repaired polygons' rings as drawn -- the scenario's own
        numbers.  The one definition ``plan``, ``hastar verify`` and the trajectory check share."""
        tol = self.planner.goal_tolerance
        return {
            "vehicle": self.vehicle,
            "polygons": list(self.polygons),
            "bounds": self.bounds,
            "start": self.start.as_array(),
            "goal": self.goal.as_array(),
            "goal_tolerance": (tol.position, tol.heading),
            "directions": motion_signs(self.planner.speeds),
            "drawn": list(self.drawn),
        }

    def with_start(self, x: float, y: float, psi: float) -> Problem:
        """The same problem from another start pose (sweeps)."""
        from dataclasses import replace

        return replace(self, start=Pose(float(x), float(y), float(psi)))


@runtime_checkable
class ProblemSource(Protocol):
    """Anything that can state a :class:`Problem` (a validated scenario does)."""

    def to_problem(self) -> Problem: ...


def as_problem(source: Problem | ProblemSource) -> Problem:
    """The problem itself, or the one a scenario states."""
    return source if isinstance(source, Problem) else source.to_problem()

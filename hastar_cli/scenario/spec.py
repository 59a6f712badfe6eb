"""The scenario file's schema: pydantic models, validated at the boundary.

Everything a user can get wrong is rejected here with the field's path, so the
core receives frozen, typed, finite values.  Units: metres, seconds, radians;
headings counter-clockwise from +x; poses are the rear-axle centre.

This module never touches the file system (see :mod:`hastar_cli.scenario.loader`).  Its annotations are
evaluated as the classes are built (no ``from __future__ import annotations``): pydantic then reads the
types themselves instead of compiling 70 strings at every start (1 % of ``hastar plan``); names defined
later in the file are quoted.
"""

import math
import re
from typing import TYPE_CHECKING, Annotated, Literal

import numpy as np

from hastar_cli.errors import num

if TYPE_CHECKING:
    from hastar_cli.planning.problem import Problem
    from hastar_cli.scenario.gridmap import GridView

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    PrivateAttr,
    Tag,
    ValidationInfo,
    WithJsonSchema,
    field_validator,
    model_serializer,
    model_validator,
)

#: A finite float; ints are accepted, strings and booleans are not.
Num = Annotated[float, Field(strict=True, allow_inf_nan=False)]
PosNum = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0)]
#: Largest number of occupancy cells we agree to allocate (about 20 M cells,
#: a few hundred MB of working arrays at most).
MAX_CELLS = 20_000_000
#: Coordinates beyond this magnitude are refused.  UTM-sized maps (1e7 m) are far inside it, and so are
#: the TPCAP cases 13-15 (up to 8.7e9 m); planning runs in a local frame, and float64 still resolves
#: 0.12 mm at 1e12 m, the grid the written rows are rounded to (verification allows for it, see
#: ``verify.position_quantum``).
MAX_COORD = 1e12
#: ``_clean_polygon``'s reason for a ring that encloses no area (its vertices all on one line, or its edges
#: only retracing each other): it is kept as drawn, the segments of a wall of no thickness (the map, the
#: planner's checks and verification all treat a zero-area ring as its edges).
ZERO_AREA = "zero area"
#: Largest |entry| of Q and largest K_A: far above any sensible weight, and
#: small enough that J (Eq. 10-12) can never overflow to inf or NaN.
MAX_WEIGHT = 1e9
#: Most centerline points in the primitive table (steering angles x checked
#: poses x points per pose); every expansion transforms all of them once.
#: The paper's scenario needs 19 700.
MAX_PRIMITIVE_POINTS = 2_000_000
#: Most (cell centre, polygon edge) distance evaluations building the map may
#: cost (each obstacle's window of cells times its edges); about 10-50 s at
#: the limit.  The paper's lot needs 1.0 M.
MAX_MAP_WORK = 200_000_000
#: rad: the largest steering angle accepted (80 degrees; cars lock at 30-45).  At 1.5707 rad the rear axle turns
#: on a 0.3 mm radius and every pose needed a 349 m clearance, reported as a start in collision.
MAX_STEERING_ANGLE = 1.4
#: Smallest vehicle dimension accepted, metres.
MIN_VEHICLE_DIM = 0.1
#: Finest map resolution accepted, metres (below it cell and sample counts overflow).
MIN_RESOLUTION = 1e-3
#: Finest revisit lattice accepted (metres, radians): cell indices stay exact integers.
MIN_LATTICE = 1e-4


class FieldError(ValueError):
    """A cross-field problem attributed to one field (pydantic puts model-level errors at the top level)."""

    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field = field


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _check_coord(v: float) -> float:
    if abs(v) > MAX_COORD:
        raise ValueError(f"coordinate {v:g} is beyond ±{MAX_COORD:g} m")
    return v


def _check_heading(v: float) -> float:
    if abs(v) > 1000:
        raise ValueError("heading magnitude above 1000 rad is not plausible")
    return v


Point = Annotated[list[Num], Field(min_length=2, max_length=2)]


class Rectangle(_Model):
    """An oriented rectangle: ``size`` = [length along heading, width]."""

    center: Point
    size: Annotated[
        list[Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0, le=MAX_COORD)]],
        Field(min_length=2, max_length=2),
    ]
    heading: Num = 0.0

    @field_validator("center")
    @classmethod
    def _center(cls, v: list[float]) -> list[float]:
        for c in v:
            _check_coord(c)
        return v

    @field_validator("heading")
    @classmethod
    def _heading(cls, v: float) -> float:
        return _check_heading(v)

    def vertices(self) -> np.ndarray:
        """Corners (4, 2), counter-clockwise."""
        (cx, cy), (ln, wd) = self.center, self.size
        c, s = math.cos(self.heading), math.sin(self.heading)
        local = np.array([[-ln, -wd], [ln, -wd], [ln, wd], [-ln, wd]]) / 2.0
        rot = np.array([[c, -s], [s, c]])
        return local @ rot.T + np.array([cx, cy])


def _clean_polygon(pts: list[list[float]]) -> tuple[list[np.ndarray], str | None]:
    """Drop repeated (consecutive, and closing) vertices; validate the rest; repair a ring that is not simple.

    Returns (simple polygons, None) -- for a simple ring, one array with the file's exact numbers -- or,
    for a ring whose edges cross or touch, (the simple polygons covering all of its enclosed area, the
    reason it is not simple); see :mod:`hastar_cli.geometry.polygons`.  A ring that encloses no area (a
    wall drawn as a line: two vertices, all on one line, or edges that only retrace each other) is kept
    as written, with the reason :data:`ZERO_AREA` (a line of two vertices without one: it is unambiguous).
    """
    if len(pts) <= 32:  # the common case, in plain Python: numpy's per-call overhead dominates here
        flat = [float(c) for p in pts for c in p]
        for c in flat:
            _check_coord(c)
        pairs = list(zip(flat[0::2], flat[1::2]))
        kept = [q for i, q in enumerate(pairs) if i == 0 or q != pairs[i - 1]]
        if len(kept) > 1 and kept[0] == kept[-1]:
            kept.pop()
        if len(set(kept)) < 2:
            raise ValueError("a polygon needs at least 2 distinct vertices (a single point is not an obstacle)")
        arr = np.array(kept, dtype=float)
        if len(kept) == 2:  # a wall drawn as a line: nothing to repair or warn about
            return [arr], None
        x0, y0 = min(q[0] for q in kept), min(q[1] for q in kept)
        local_pts = [(qx - x0, qy - y0) for qx, qy in kept]
        extent = max(max(q[0] for q in local_pts), max(q[1] for q in local_pts))
        if _collinear([q[0] - local_pts[0][0] for q in local_pts], [q[1] - local_pts[0][1] for q in local_pts], extent):
            return [arr], ZERO_AREA
        if len(kept) > 3:  # a triangle of non-zero area is always simple
            return _repair_if_needed(arr, np.array(local_pts, dtype=float), (x0, y0))
        return [arr], None
    else:
        arr = np.asarray(pts, dtype=float).reshape(-1, 2)
        far = np.abs(arr) > MAX_COORD
        if far.any():
            _check_coord(float(arr.ravel()[np.argmax(far.ravel())]))
        # Drop consecutive repeats, then a closing one.
        keep = np.ones(len(arr), dtype=bool)
        keep[1:] = (arr[1:] != arr[:-1]).any(axis=1)
        arr = arr[keep]
        if len(arr) > 1 and np.array_equal(arr[0], arr[-1]):
            arr = arr[:-1]
        if len(np.unique(arr, axis=0)) < 2:
            raise ValueError("a polygon needs at least 2 distinct vertices (a single point is not an obstacle)")
    from hastar_cli.geometry.polygons import is_flat

    if is_flat(arr):
        return [arr], ZERO_AREA
    # Geometry checks run in a local frame so far-from-origin coordinates keep their precision.
    lo = arr.min(axis=0)
    return _repair_if_needed(arr, arr - lo, (float(lo[0]), float(lo[1])))


def _collinear(dx: list[float], dy: list[float], extent: float) -> bool:
    """Every vertex on the line from the first vertex to the farthest one (O(n)): a ring of zero area.
    :func:`hastar_cli.geometry.polygons.is_flat`'s measure in plain Python, for the short rings."""
    k = max(range(len(dx)), key=lambda i: dx[i] * dx[i] + dy[i] * dy[i])
    fx, fy = dx[k], dy[k]
    return max(abs(fx * y - fy * x) for x, y in zip(dx, dy)) <= 1e-12 * max(extent, 1.0) ** 2


def _repair_if_needed(
    arr: np.ndarray, local: np.ndarray, offset: tuple[float, float]
) -> tuple[list[np.ndarray], str | None]:
    """``arr`` as it is when simple, else its conservative repair and why; ``local`` = ``arr`` - ``offset``."""
    from hastar_cli.geometry.polygons import covering_polygons, simplicity_problem

    why = simplicity_problem(local, offset)
    if why is None:
        return [arr], None
    try:
        return covering_polygons(arr), why
    except ValueError as exc:
        if "encloses no area" in str(exc):  # its edges only retrace each other: kept as those segments
            return [arr], ZERO_AREA
        raise


def _check_obstacle(ob):
    if not isinstance(ob, Rectangle):
        _clean_polygon(ob)
    return ob


Polygon = Annotated[list[Point], Field(min_length=2, max_length=100_000)]


def _obstacle_kind(v: object) -> str | None:
    if isinstance(v, (list, tuple)):
        return "polygon"
    if isinstance(v, (dict, Rectangle)):
        return "rectangle"
    return None


Obstacle = Annotated[
    Annotated[Polygon, Tag("polygon")] | Annotated[Rectangle, Tag("rectangle")],
    Discriminator(
        _obstacle_kind,
        custom_error_type="obstacle_kind",
        custom_error_message="an obstacle is a polygon (list of [x, y]) or a rectangle {center, size, heading}",
    ),
    AfterValidator(_check_obstacle),
]


#: The ``map`` keys naming a grid map file (README "Grid maps"); at most one per scenario.
GRID_SOURCES = ("ros_map", "image", "array")
#: Keys that describe how an ``image`` or ``array`` becomes cells (a ``ros_map`` file holds its own).
GRID_SETTINGS = ("origin", "occupied_thresh", "free_thresh", "negate", "mode")
_Fraction = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0.0, le=1.0)]


def _without_grid_required(schema: dict) -> None:
    # bounds and resolution come from the map file when the scenario names one (ros_map, image, array).
    schema["required"] = [k for k in schema.get("required", []) if k not in ("bounds", "resolution")]


class MapSpec(_Model):
    """The lot: bounds (outside is occupied), grid resolution, obstacles; or a grid map read from a file."""

    model_config = ConfigDict(extra="forbid", frozen=True, json_schema_extra=_without_grid_required)

    bounds: Annotated[list[Num], Field(min_length=4, max_length=4)]
    resolution: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=MIN_RESOLUTION)]
    obstacles: Annotated[list[Obstacle], Field(max_length=100_000)] = []
    # --- Grid maps (hastar_cli.scenario.gridmap reads the files; README "Grid maps").
    #: A ROS map_server map file (YAML naming the image), relative to the scenario file.
    ros_map: Annotated[str, Field(strict=True, min_length=1, max_length=4096)] | None = None
    #: An 8-bit grayscale image (PGM, PNG, BMP): first row the top; ``resolution`` is its pixel size.
    image: Annotated[str, Field(strict=True, min_length=1, max_length=4096)] | None = None
    #: A numpy ``.npy`` grid: bool (True occupied) or integers 0-100 (-1 unknown); row 0 the bottom.
    array: Annotated[str, Field(strict=True, min_length=1, max_length=4096)] | None = None
    #: image / array: [x, y, yaw] of the lower-left cell's outer corner (map_server's origin); default [0, 0, 0].
    origin: Annotated[list[Num], Field(min_length=3, max_length=3)] | None = None
    #: image / array: occupancy at or above it is occupied (map_server's occupied_thresh; default 0.65).
    occupied_thresh: _Fraction | None = None
    #: image / array: occupancy below it is free (map_server's free_thresh; default 0.196).
    free_thresh: _Fraction | None = None
    #: image: white is occupied (map_server's negate; default false).
    negate: Annotated[bool, Field(strict=True)] | None = None
    #: image: map_server's mode (default trinary).
    mode: Literal["trinary", "scale", "raw"] | None = None
    #: What a cell between the thresholds (or outside the map file, inside the bounds) is.
    unknown: Literal["occupied", "free"] = "occupied"
    _polygons: tuple | None = PrivateAttr(default=None)
    _grid: "GridView | None" = PrivateAttr(default=None)  # set by _grid_source from the loader's context

    @field_validator("obstacles", mode="before")
    @classmethod
    def _no_obstacles(cls, v):
        # `obstacles:` with every item commented out reads as null in YAML: an empty lot, not an error.
        return [] if v is None else v

    @field_validator("bounds")
    @classmethod
    def _bounds(cls, v: list[float]) -> list[float]:
        for c in v:
            _check_coord(c)
        if not (v[0] < v[2] and v[1] < v[3]):
            raise ValueError("bounds must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax")
        return v

    @model_validator(mode="after")
    def _grid_size(self, info: ValidationInfo) -> "MapSpec":
        xmin, ymin, xmax, ymax = self.bounds
        nx = (xmax - xmin) / self.resolution
        ny = (ymax - ymin) / self.resolution
        if nx * ny > MAX_CELLS:
            source = self.grid_source
            if source is not None:
                raise FieldError(
                    "bounds" if (info.context or {}).get("bounds_given") else source,
                    f"the map is {nx:.0f} x {ny:.0f} = {nx * ny:.3g} cells; the planning grid's limit is "
                    f"{MAX_CELLS:.0e}: crop it with map.bounds: [xmin, ymin, xmax, ymax] (metres, on the map's "
                    f"{num(self.resolution)} m cells) around the maneuver",
                )
            raise ValueError(
                f"grid would need {nx * ny:.3g} cells ({nx:.0f} x {ny:.0f}); the limit is "
                f"{MAX_CELLS:.0e}: shrink the bounds or coarsen the resolution"
            )
        if nx < 2 or ny < 2:
            raise ValueError("grid must be at least 2 x 2 cells: the resolution is coarser than the bounds")
        return self

    def _cleaned(self) -> tuple:
        # Keyed by the obstacle list itself: model_copy(update={"obstacles": ...}) copies private state.
        if self._polygons is None or self._polygons[0] is not self.obstacles:
            from hastar_cli.geometry.polygons import repair_note, segment_note

            polys, notes, drawn = [], [], []
            for i, ob in enumerate(self.obstacles):
                if isinstance(ob, Rectangle):
                    polys.append(ob.vertices())
                    continue
                parts, why = _clean_polygon(ob)
                polys.extend(parts)
                if why is ZERO_AREA:
                    notes.append(segment_note(f"obstacle {i} (map.obstacles[{i}])"))
                elif why is not None:
                    notes.append(repair_note(f"obstacle {i} (map.obstacles[{i}])", why, len(parts)))
                    drawn.append(np.asarray(ob, dtype=float).reshape(-1, 2))
            self._polygons = (self.obstacles, polys, notes, drawn)
        return self._polygons

    def polygons(self) -> list[np.ndarray]:
        """Every obstacle as simple (n, 2) vertex arrays in scenario coordinates (computed once, then copied).

        A polygon that is not simple is replaced by the simple polygons covering all of its enclosed area
        (:mod:`hastar_cli.geometry.polygons`; :meth:`repairs` says which), so the list may be longer than ``obstacles``.
        A grid map's occupied cells follow, as rectangles (:meth:`cell_polygons`): this is every obstacle as the
        verification sees it.
        """
        polys = [p.copy() for p in self._cleaned()[1]]
        return polys + self.cell_polygons() if self._grid is not None else polys

    def repairs(self) -> list[str]:
        """One human-readable line per obstacle polygon that was not simple and was repaired (empty: none)."""
        return list(self._cleaned()[2])

    # --- Grid maps -------------------------------------------------------------------------------------

    @model_serializer(mode="wrap")
    def _dump(self, handler):
        # A map without a grid file is written as before (no grid keys); with one, only the keys in use.
        out = handler(self)
        if isinstance(out, dict):
            for key in (*GRID_SOURCES, *GRID_SETTINGS):
                if out.get(key) is None:
                    out.pop(key, None)
            if self.grid_source is None:
                out.pop("unknown", None)
        return out

    @property
    def grid_source(self) -> str | None:
        """``"ros_map"``, ``"image"`` or ``"array"`` when the map comes from a grid file, else None."""
        for key in GRID_SOURCES:
            if getattr(self, key) is not None:
                return key
        return None

    @model_validator(mode="after")
    def _grid_source(self, info: ValidationInfo) -> "MapSpec":
        given = [k for k in GRID_SOURCES if getattr(self, k) is not None]
        if len(given) > 1:
            raise FieldError(given[1], f"give one grid map: {given[0]} or {given[1]}, not both")
        settings = [k for k in GRID_SETTINGS if getattr(self, k) is not None]
        if not given:
            stray = settings + (["unknown"] if "unknown" in self.model_fields_set else [])
            if stray:
                raise FieldError(stray[0], "only used with a grid map (map.ros_map, map.image or map.array)")
            return self
        if given[0] == "ros_map" and settings:
            raise FieldError(settings[0], "a ros_map file sets it itself (remove it here, or edit the map file)")
        if given[0] == "array" and any(k in settings for k in ("negate", "mode")):
            raise FieldError(next(k for k in ("negate", "mode") if k in settings), "only used with map.image")
        grid = (info.context or {}).get("grid") if info is not None else None
        if grid is None:
            raise FieldError(
                given[0],
                "grid map files are read by hastar_cli.load_scenario / parse_scenario "
                "(relative to the scenario file); Scenario.model_validate alone cannot read them",
            )
        from hastar_cli.scenario.gridmap import view_for

        try:
            self._grid = view_for(grid, self.bounds, self.resolution, self.unknown == "occupied")
        except ValueError as exc:
            field = "bounds" if "bounds" in str(exc).split(":")[0] else "resolution"
            raise FieldError(field, str(exc).split(": ", 1)[1]) from None
        return self

    @property
    def grid(self):
        """The grid map as planned on (:class:`~hastar_cli.scenario.gridmap.GridView`), or None."""
        return self._grid

    def cell_mask(self) -> np.ndarray | None:
        """Occupied cells (bool, [iy, ix], row 0 at ``bounds``' ymin) on the planning grid, when the grid map's cells
        are the planning grid's (yaw 0); None otherwise (no grid map, or a rotated one: see
        :meth:`rasterized_polygons`)."""
        g = self._grid
        return None if g is None or g.mask is None else g.mask

    def cell_polygons(self) -> list[np.ndarray]:
        """The grid map's occupied cells as disjoint rectangles (4, 2), scenario frame (runs merged); [] without."""
        g = self._grid
        return [] if g is None else g.polygons()

    def drawn_polygons(self) -> list[np.ndarray]:
        """The ``obstacles`` only (repaired as :meth:`polygons` does), without the grid map's cells."""
        return [p.copy() for p in self._cleaned()[1]]

    def rasterized_polygons(self) -> list[np.ndarray]:
        """What the planner measures as polygons: the ``obstacles``, plus the grid's cells when they are not
        the planning grid's own (a rotated map); with :meth:`cell_mask`, everything :meth:`polygons` holds."""
        g = self._grid
        if g is None or g.mask is not None:
            return self.drawn_polygons()
        return self.drawn_polygons() + g.polygons()

    def drawn(self) -> list[np.ndarray]:
        """The rings of the repaired polygons as the file draws them: verification checks their edges too."""
        return [p.copy() for p in self._cleaned()[3]]


class VehicleSpec(_Model):
    """Vehicle geometry (Table 3).  ``rear_overhang``: rear axle to rear bumper."""

    wheelbase: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=MIN_VEHICLE_DIM)] = 2.896
    length: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=MIN_VEHICLE_DIM)] = 4.878
    width: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=MIN_VEHICLE_DIM)] = 1.935
    rear_overhang: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0.0)] | None = None
    #: Safety margin, metres: the collision check and the verification use the body grown by it on every side.
    padding: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0.0, le=10.0)] = 0.0

    @model_serializer(mode="wrap")
    def _dump(self, handler):
        # No padding is written as before (no key): scenario.yaml and summary.json of existing scenarios stay
        # the same.
        out = handler(self)
        if isinstance(out, dict) and out.get("padding") == 0.0:
            out.pop("padding")
        return out

    @model_validator(mode="after")
    def _fits(self) -> "VehicleSpec":
        if self.length <= self.wheelbase:
            raise ValueError("length must exceed wheelbase")
        if self.rear_overhang is not None and self.rear_overhang > self.length - self.wheelbase:
            raise ValueError("rear_overhang must be at most length - wheelbase")
        if self.length > 1000 or self.width > 1000:
            raise ValueError("vehicle dimensions above 1000 m are not plausible")
        return self


class GoalTolerance(_Model):
    """How close the path's last pose must come to the goal: metres and radians (|wrapped error|)."""

    position: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0, le=MAX_COORD)] = 0.3
    heading: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0, le=math.pi)] = 0.05


def _q_matrix(v: object) -> list[list[float]]:
    if isinstance(v, list) and len(v) == 3 and all(not isinstance(e, list) for e in v):
        return [[v[0], 0, 0], [0, v[1], 0], [0, 0, v[2]]]  # a 3-list is the diagonal
    return v  # type: ignore[return-value]


_ROW3 = {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3}
#: Q's JSON Schema: the validator also accepts a 3-list as the diagonal (:func:`_q_matrix`).
_Q_SCHEMA = {
    "anyOf": [
        {"type": "array", "items": _ROW3, "minItems": 3, "maxItems": 3},
        {**_ROW3, "description": "the diagonal [q_x, q_y, q_psi]"},
    ]
}


#: What a planner section that leaves the paper's configuration gets when it does not say
#: (PlannerSpec._general_defaults).
GENERAL_DEFAULTS = {"heuristic": "max", "analytic_expansion": True, "search_from": "auto"}


def leaves_the_paper(planner: dict) -> bool:
    """A planner section (as written) that sets the footprint check, both directions, a length heuristic or
    analytic expansion (:func:`hastar_cli.planning.problem.leaves_the_paper`, on the keys it has)."""
    from hastar_cli.planning.problem import leaves_the_paper as leaves

    return leaves(
        planner.get("collision", "centerline"),
        planner.get("directions", "reverse"),
        planner.get("heuristic", "quadratic"),
        planner.get("analytic_expansion") is True,
    )


class PlannerSpec(_Model):
    """Search settings; every default is the paper's (Table 3) or documented in the README."""

    Q: Annotated[
        list[Annotated[list[Num], Field(min_length=3, max_length=3)]],
        Field(min_length=3, max_length=3),
        WithJsonSchema(_Q_SCHEMA),
    ] = [
        [1.0, 0.0, 0.0],
        [0.0, 5.0, 0.0],
        [0.0, 0.0, 1.0],
    ]
    K_A: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0.0, le=MAX_WEIGHT)] = 0.1
    speed: Num = -1.0
    duration: PosNum = 1.0
    steering_angles: Annotated[list[Num], Field(min_length=1, max_length=64)] = [-0.75, -0.35, 0.0, 0.35, 0.75]
    time_step: PosNum = 0.1
    goal_tolerance: GoalTolerance = GoalTolerance()
    max_expansions: Annotated[int, Field(strict=True, ge=1, le=100_000_000)] = 200_000
    time_limit: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0, le=86_400.0)] = 30.0
    #: Revisit pruning: cell size of the (x, y) lattice, metres.
    xy_cell: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=MIN_LATTICE)] = 0.5
    #: Revisit pruning: cell size of the heading lattice, radians.
    heading_cell: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=MIN_LATTICE)] = math.radians(5.0)

    # --- Beyond the paper (README "Planner options beyond the paper"); the defaults are the paper's method.
    #: centerline: the paper's centerline samples on the inflated map (Fig. 6-7); footprint: the vehicle
    #: rectangle against the uninflated map (:mod:`hastar_cli.planning.collision.footprint`).
    collision: Literal["centerline", "footprint"] = "centerline"
    #: reverse: one speed, exactly ``speed`` (the paper; reverse when it is negative); forward: +|speed|;
    #: both: -|speed| and +|speed| (gear changes allowed).
    directions: Literal["reverse", "forward", "both"] = "reverse"
    #: Multiplier on the cost of reverse motion when ``directions`` is both (>= 1 keeps the
    #: length heuristics optimistic).
    reverse_cost: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=1.0, le=100.0)] = 1.0
    #: Added to J at every gear change (cost units: metres for the length heuristics).
    direction_switch_cost: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0.0, le=1e6)] = 0.0
    #: quadratic: Eq. 10 (the paper); reeds_shepp / holonomic / max: lengths in metres, combined with the
    #: travelled length as an A* cost (:mod:`hastar_cli.planning.heuristics`).  Default max when the section
    #: leaves the paper's configuration (see _general_defaults), else quadratic.
    heuristic: Literal["quadratic", "reeds_shepp", "holonomic", "max"] = "quadratic"
    #: Scales the length heuristics (1 = plain A*; above 1 trades optimality for speed; the quadratic
    #: heuristic does not use it).  2 by default: with 1, lots of 100 m routes (PythonRobotics' Hybrid A*
    #: demo scene) spend 200,000 expansions without a path; the heuristic itself stays a lower bound.
    heuristic_weight: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=1.0, le=100.0)] = 2.0
    #: Try a Reeds-Shepp curve from expanded nodes straight to the goal (the path then ends exactly there).
    #: Default true when the section leaves the paper's configuration, else false.
    analytic_expansion: Annotated[bool, Field(strict=True)] = False
    #: Try it at every N-th expansion (1 = every expansion).
    analytic_interval: Annotated[int, Field(strict=True, ge=1, le=1_000_000)] = 1
    #: Keep a branch that collides up to its last free path sample, as a shorter branch (the
    #: multi-point turns of tight slots: drive up to the obstacle, then change gear).
    partial_branches: Annotated[bool, Field(strict=True)] = False
    #: start (the paper): grow the tree from the start; goal: grow it from the goal and connect to the
    #: start with an analytic curve (a tight goal is easier to leave than to find), then drive it in
    #: reverse order.  Needs ``directions: both`` and ``analytic_expansion: true``.
    #: auto (the default beyond the paper): from the goal when it is the tight end (see
    #: hastar_cli.planning.planner.resolve_search_from), else from the start.
    search_from: Literal["start", "goal", "auto"] = "start"
    #: When a search that leaves the paper's configuration finds no path (queue empty, budget spent), try
    #: again on a finer lattice with shorter primitives (summary.json ``stages``).  false: one search only.
    #: The paper's configuration is never retried.
    retry: Annotated[bool, Field(strict=True)] = True

    @model_validator(mode="before")
    @classmethod
    def _general_defaults(cls, data: object) -> object:
        """A planner section that leaves the paper's configuration (the footprint check, both directions, a
        length heuristic or analytic expansion) gets what real lots need without new keys (issue 13): the
        obstacle-aware heuristic combined with the curve length (``heuristic: max``), analytic expansion and
        the tree grown from the tighter end (``search_from: auto``), unless the file sets them
        (``heuristic: quadratic`` / ``analytic_expansion: false`` / ``search_from: start`` keep them off).
        The paper's configuration keeps the paper's defaults."""
        if isinstance(data, dict) and leaves_the_paper(data):
            data = {**data}
            for key, value in GENERAL_DEFAULTS.items():
                data.setdefault(key, value)
        return data

    @field_validator("Q", mode="before")
    @classmethod
    def _q_diag(cls, v: object) -> object:
        return _q_matrix(v)

    @field_validator("Q")
    @classmethod
    def _q_spd(cls, v: list[list[float]]) -> list[list[float]]:
        q = np.asarray(v, dtype=float)
        if float(np.abs(q).max()) > MAX_WEIGHT:
            raise ValueError(f"Q entries must be at most {MAX_WEIGHT:g} in magnitude")
        if not np.allclose(q, q.T, rtol=0, atol=1e-12 * max(1.0, float(np.abs(q).max()))):
            raise ValueError("Q must be symmetric")
        if float(np.linalg.eigvalsh(q).min()) <= 0.0:
            raise ValueError("Q must be positive definite (all eigenvalues > 0)")
        return v

    @field_validator("speed")
    @classmethod
    def _speed(cls, v: float) -> float:
        if v == 0.0:
            raise ValueError("speed must be non-zero (negative = reverse)")
        if abs(v) > 100:
            raise ValueError("speed above 100 m/s is not a parking speed")
        return v

    @field_validator("steering_angles")
    @classmethod
    def _steer(cls, v: list[float]) -> list[float]:
        for d in v:
            if not abs(d) < math.pi / 2:
                hint = f" (degrees? {d:g} degrees is {math.radians(d):.4g} rad)" if abs(d) < 90 else ""
                raise ValueError(f"steering angle {d:g} rad is not within (-pi/2, pi/2){hint}")
            if abs(d) > MAX_STEERING_ANGLE:
                raise ValueError(
                    f"steering angle {d:g} rad ({math.degrees(d):.1f} degrees) is beyond any car's lock (at most "
                    f"{MAX_STEERING_ANGLE:g} rad, {math.degrees(MAX_STEERING_ANGLE):.0f} degrees): near 90 degrees "
                    "the turning radius goes to 0 and the collision check's sampling margin grows without bound"
                )
        if len(set(v)) != len(v):
            raise ValueError("steering angles must be distinct")
        return v

    @model_validator(mode="after")
    def _from_goal(self) -> "PlannerSpec":
        if self.search_from == "goal" and not (self.directions == "both" and self.analytic_expansion):
            raise ValueError(
                "search_from: goal needs directions: both and analytic_expansion: true "
                "(the path must start exactly at the start and may be driven either way)"
            )
        return self

    @model_validator(mode="after")
    def _steps(self) -> "PlannerSpec":
        if self.time_step > self.duration:
            raise ValueError("time_step must not exceed duration")
        n = self.duration / self.time_step
        if not n <= 10_000.5:  # also catches inf from a denormal time_step
            raise ValueError("duration / time_step is above 10000 samples per primitive")
        if abs(n - round(n)) > 1e-6:
            raise ValueError("duration must be a whole number of time_steps")
        return self

    @property
    def samples_per_primitive(self) -> int:
        from hastar_cli.planning.problem import samples_per_primitive

        return samples_per_primitive(self.duration, self.time_step)

    @property
    def max_steer(self) -> float:
        from hastar_cli.planning.problem import full_lock

        return full_lock(self.steering_angles)

    @property
    def speeds(self) -> list[float]:
        """Signed primitive speeds (m/s), in primitive order, for ``directions`` (one definition, in the core)."""
        from hastar_cli.planning.problem import primitive_speeds

        return primitive_speeds(self.speed, self.directions)


class Pose(_Model):
    """A rear-axle pose: position in metres, heading ``psi`` in radians CCW from +x."""

    x: Num
    y: Num
    psi: Num

    @field_validator("x", "y")
    @classmethod
    def _coord(cls, v: float) -> float:
        return _check_coord(v)

    @field_validator("psi")
    @classmethod
    def _psi(cls, v: float) -> float:
        return _check_heading(v)

    def as_array(self) -> np.ndarray:
        return np.array([self.x, self.y, self.psi], dtype=float)


#: Largest number of start poses one sweep may define.
MAX_SWEEP_POSES = 1_000_000


def parse_axis(value: object) -> "AxisRange":
    """One sweep coordinate from the file's or the command line's forms.

    ``"START:STOP:COUNT"`` or ``[START, STOP, COUNT]`` (a grid of COUNT evenly
    spaced values, ends included), ``"START:STOP"`` or ``[START, STOP]`` (a
    range for random sampling), or a single number (the coordinate is fixed).
    Raises ValueError with a one-line message.
    """
    if isinstance(value, AxisRange):
        return value
    if isinstance(value, dict):
        return AxisRange.model_validate(value)
    if isinstance(value, bool):
        raise ValueError("expected START:STOP:COUNT, START:STOP or a number, got a boolean")
    if isinstance(value, (int, float)):
        parts: list = [value]
    elif isinstance(value, str):
        text = value.strip()
        parts = [p.strip() for p in text.split(":")]
        if not text or len(parts) > 3:
            raise ValueError("expected START:STOP:COUNT, START:STOP or a number")
        try:
            nums = [float(p) for p in parts[:2]]
        except ValueError:
            raise ValueError("START and STOP must be numbers (expected START:STOP:COUNT)") from None
        if len(parts) == 3:
            try:
                count = int(parts[2])
            except ValueError:
                raise ValueError("COUNT must be a whole number (expected START:STOP:COUNT)") from None
            parts = [*nums, count]
        else:
            parts = nums
    elif isinstance(value, list):
        parts = value
        if not 1 <= len(parts) <= 3 or any(isinstance(p, bool) or not isinstance(p, (int, float)) for p in parts):
            raise ValueError("expected [START, STOP, COUNT], [START, STOP] or a number")
        if len(parts) == 3 and parts[2] != int(parts[2]):
            raise ValueError("COUNT must be a whole number")
        if len(parts) == 3:
            parts = [parts[0], parts[1], int(parts[2])]
    else:
        raise ValueError(f"expected START:STOP:COUNT, START:STOP or a number, got {type(value).__name__}")
    for v in parts[:2]:
        if not math.isfinite(float(v)):
            raise ValueError("START and STOP must be finite")
    if len(parts) == 1:
        return AxisRange(start=float(parts[0]), stop=float(parts[0]), count=1)
    if float(parts[1]) <= float(parts[0]):
        raise ValueError(f"STOP ({float(parts[1]):g}) must be greater than START ({float(parts[0]):g})")
    if len(parts) == 2:
        return AxisRange(start=float(parts[0]), stop=float(parts[1]), count=None)
    if parts[2] < 2:
        raise ValueError("COUNT must be at least 2 (give a single number to fix the coordinate)")
    if parts[2] > MAX_SWEEP_POSES:
        raise ValueError(f"COUNT above {MAX_SWEEP_POSES} is not supported")
    return AxisRange(start=float(parts[0]), stop=float(parts[1]), count=int(parts[2]))


class AxisRange(_Model):
    """One swept coordinate: ``count`` values from ``start`` to ``stop`` (both included).

    ``count == 1`` (with ``start == stop``) fixes the coordinate; ``count``
    None is a range usable only for random sampling.
    """

    start: Num
    stop: Num
    count: Annotated[int, Field(strict=True, ge=1, le=MAX_SWEEP_POSES)] | None = None

    @model_validator(mode="after")
    def _consistent(self) -> "AxisRange":
        if self.count == 1 and self.start != self.stop:
            raise ValueError("count 1 needs start == stop (a fixed coordinate)")
        if self.count != 1 and not self.stop > self.start:
            raise ValueError("stop must be greater than start")
        return self

    @property
    def fixed(self) -> bool:
        return self.start == self.stop

    def text(self) -> str:
        """The command-line form."""
        if self.fixed:
            return repr(self.start)
        base = f"{self.start!r}:{self.stop!r}"
        return base if self.count is None else f"{base}:{self.count}"


def _axis(v: object) -> object:
    return None if v is None else parse_axis(v)


_NUMBER_TEXT = r"\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*"
#: What a file may write for one swept coordinate (the JSON Schema editors see).
AXIS_JSON_SCHEMA = {
    "anyOf": [
        {"type": "string", "pattern": f"^{_NUMBER_TEXT}(:{_NUMBER_TEXT}){{0,2}}$"},
        {"type": "array", "items": {"type": "number"}, "minItems": 1, "maxItems": 3},
        {"type": "number"},
        {
            "type": "object",
            "properties": {
                "start": {"type": "number"},
                "stop": {"type": "number"},
                "count": {"anyOf": [{"type": "integer", "minimum": 1}, {"type": "null"}]},
            },
            "required": ["start", "stop"],
            "additionalProperties": False,
        },
        {"type": "null"},
    ],
    "default": None,
}


def _axis_field(name: str, unit: str):
    return Field(
        default=None,
        description=f"Swept {name} ({unit}): 'START:STOP:COUNT' (a grid, ends included), 'START:STOP' "
        "(random form), [START, STOP, COUNT], or one number (fixed); omitted: the start's value.",
    )


SweptAxis = Annotated[AxisRange | None, WithJsonSchema(AXIS_JSON_SCHEMA)]


class SweepSpec(_Model):
    """A scenario's own sweep of start poses (``hastar sweep``; command-line values override it).

    Each of ``x``, ``y`` (metres, scenario frame) and ``psi`` (radians) is
    ``START:STOP:COUNT``, ``START:STOP``, a list of those numbers, or one
    number; an omitted one keeps the scenario's start value.  ``samples``
    switches to random poses drawn uniformly in the ranges with ``seed``.
    """

    x: SweptAxis = _axis_field("x", "metres, scenario frame")
    y: SweptAxis = _axis_field("y", "metres, scenario frame")
    psi: SweptAxis = _axis_field("heading psi", "radians")
    samples: Annotated[int, Field(strict=True, ge=1, le=MAX_SWEEP_POSES)] | None = Field(
        default=None, description="Random form: this many start poses drawn uniformly in the ranges."
    )
    seed: Annotated[int, Field(strict=True, ge=0)] | None = Field(
        default=None, description="Random form: numpy default_rng seed (default 0); needs samples."
    )

    @field_validator("x", "y", "psi", mode="before")
    @classmethod
    def _parse(cls, v: object) -> object:
        return _axis(v)

    @model_validator(mode="after")
    def _seed_needs_samples(self) -> "SweepSpec":
        if self.seed is not None and self.samples is None:
            raise ValueError("seed is used only with samples (random poses)")
        return self


#: TPCAP's vehicle limits (the parking benchmark's trajectories were judged against them).
TPCAP_LIMITS = {"max_speed": 2.5, "max_acceleration": 1.0, "max_steering_rate": 0.5}


class TrajectorySpec(_Model):
    """Beyond the paper: a trajectory a car can drive, written beside the path (``trajectory.csv``).

    The planned path is smoothed per gear segment (a continuous steering profile) and given the fastest
    speed profile within these limits; the steering angle limit is the planner's full lock.  Defaults:
    TPCAP's limits.  The car stops at every gear change (``stop_at_gear_change`` must be true)."""

    max_speed: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0, le=50.0)] = Field(
        default=TPCAP_LIMITS["max_speed"], description="Largest |v|, m/s, forward and reverse."
    )
    max_acceleration: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0, le=50.0)] = Field(
        default=TPCAP_LIMITS["max_acceleration"], description="Largest |dv/dt|, m/s^2."
    )
    max_steering_rate: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0, le=50.0)] = Field(
        default=TPCAP_LIMITS["max_steering_rate"], description="Largest |d delta/dt|, rad/s."
    )
    max_jerk: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0, le=1000.0)] | None = Field(
        default=None, description="Optional: largest |da/dt|, m/s^3 (default: no jerk limit)."
    )
    stop_at_gear_change: Annotated[bool, Field(strict=True)] = Field(
        default=True, description="The car stands still at every gear change (only true is supported)."
    )

    @field_validator("stop_at_gear_change")
    @classmethod
    def _stops(cls, v: bool) -> bool:
        if v is not True:
            raise ValueError("only true is supported: a trajectory stops at every gear change")
        return v

    def limits(self):
        """The limits as the trajectory core takes them (:class:`hastar_cli.trajectory.Limits`)."""
        from hastar_cli.trajectory import Limits

        return Limits(self.max_speed, self.max_acceleration, self.max_steering_rate, self.max_jerk)


#: Letters and digits of any script (str.isalnum's, as regex \w), '_', '.', '-'; not starting with '.' or '-'.
_NAME = re.compile(r"\w[\w.\-]*")


class Scenario(_Model):
    """One parking problem: the lot, the vehicle, the planner settings, start and goal."""

    #: Names the default output folder ``outputs/<name>/``, so it may hold no
    #: path separators and cannot be ``.`` or ``..``.
    name: (
        Annotated[str, Field(strict=True, max_length=200, json_schema_extra={"pattern": "^\\w[\\w.\\-]*$"})] | None
    ) = None
    map: MapSpec
    vehicle: VehicleSpec = VehicleSpec()
    planner: PlannerSpec = PlannerSpec()
    start: Pose
    goal: Pose
    #: Optional: the start poses ``hastar sweep`` plans from (see :class:`SweepSpec`).
    sweep: SweepSpec | None = Field(
        default=None, description="Optional: the start poses `hastar sweep` plans from (x, y, psi, samples, seed)."
    )
    #: Optional, beyond the paper: a drivable trajectory beside the path (see :class:`TrajectorySpec`).
    trajectory: TrajectorySpec | None = Field(
        default=None,
        description="Optional: also write trajectory.csv, the path smoothed and timed within these limits.",
    )

    @field_validator("name")
    @classmethod
    def _name(cls, v: str | None) -> str | None:
        if v is not None and not _NAME.fullmatch(v):
            raise ValueError(
                "name may hold only letters, digits, '_', '.' and '-', and must not start with '.' or '-' "
                "(it names the output folder)"
            )
        return v

    def warnings(self) -> list[str]:
        """What the user should know but is not an error: repaired obstacle polygons, and a start or goal
        heading or a rectangle obstacle's heading larger than a full turn (headings are radians; 90 is far more
        likely meant as degrees)."""
        headings = [(f"{label}.psi", pose.psi) for label, pose in (("start", self.start), ("goal", self.goal))]
        headings += [
            (f"map.obstacles[{i}].heading", ob.heading)
            for i, ob in enumerate(self.map.obstacles)
            if isinstance(ob, Rectangle)
        ]
        return self.map.repairs() + [
            f"{field} = {v:.12g} is more than a full turn: headings are in radians "
            f"(if degrees were meant, write {math.radians(v):.6g})"
            for field, v in headings
            if abs(v) > 2.0 * math.pi + 1e-9
        ]

    def to_problem(self) -> "Problem":
        """The problem this scenario states, as the planning core takes it (frozen, no pydantic)."""
        from hastar_cli.geometry.vehicle import Vehicle
        from hastar_cli.planning.problem import Directions, GoalTolerance, PlannerSettings, Pose, Problem

        p = self.planner
        settings = PlannerSettings(
            Q=tuple((float(a), float(b), float(c)) for a, b, c in p.Q),
            K_A=p.K_A,
            speed=p.speed,
            duration=p.duration,
            steering_angles=tuple(p.steering_angles),
            time_step=p.time_step,
            goal_tolerance=GoalTolerance(p.goal_tolerance.position, p.goal_tolerance.heading),
            max_expansions=p.max_expansions,
            time_limit=p.time_limit,
            xy_cell=p.xy_cell,
            heading_cell=p.heading_cell,
            collision=p.collision,
            directions=Directions(p.directions),
            reverse_cost=p.reverse_cost,
            direction_switch_cost=p.direction_switch_cost,
            heuristic=p.heuristic,
            heuristic_weight=p.heuristic_weight,
            analytic_expansion=p.analytic_expansion,
            analytic_interval=p.analytic_interval,
            partial_branches=p.partial_branches,
            search_from=p.search_from,
            retry=p.retry,
        )
        return Problem(
            name=self.name or "scenario",
            bounds=tuple(float(b) for b in self.map.bounds),  # type: ignore[arg-type]
            resolution=self.map.resolution,
            polygons=tuple(self.map.polygons()),
            drawn=tuple(self.map.drawn()),
            vehicle=Vehicle.from_spec(self.vehicle, p.max_steer),
            start=Pose(self.start.x, self.start.y, self.start.psi),
            goal=Pose(self.goal.x, self.goal.y, self.goal.psi),
            planner=settings,
            cells=self.map.cell_mask(),
            cells_from=None if self.map.cell_mask() is None else len(self.map.drawn_polygons()),
            padding=self.vehicle.padding,
        )

    @model_validator(mode="after")
    def _inside(self) -> "Scenario":
        xmin, ymin, xmax, ymax = self.map.bounds
        for label, p in (("start", self.start), ("goal", self.goal)):
            if not (xmin <= p.x <= xmax and ymin <= p.y <= ymax):
                raise FieldError(
                    label,
                    f"{label} ({num(p.x)}, {num(p.y)}) is outside the map bounds "
                    f"[{num(xmin)}, {num(ymin)}, {num(xmax)}, {num(ymax)}]",
                )
        if self.sweep is not None:
            for axis in ("x", "y"):
                msg = axis_outside_bounds(axis, getattr(self.sweep, axis), self.map.bounds)
                if msg:
                    raise ValueError(f"sweep.{msg}")
        _check_work(self)
        return self


def axis_outside_bounds(axis: str, rng: AxisRange | None, bounds: list[float]) -> str | None:
    """A message when a swept x or y range leaves the map bounds, else None."""
    if rng is None:
        return None
    lo, hi = (bounds[0], bounds[2]) if axis == "x" else (bounds[1], bounds[3])
    if rng.start < lo or rng.stop > hi:
        return f"{axis}: {num(rng.start)}..{num(rng.stop)} leaves the map bounds ({num(lo)}..{num(hi)})"
    return None


def estimate_work(sc: Scenario) -> tuple[int, float]:
    """(collision points in the primitive table, distance evaluations to rasterize the map).

    Uses the planner's own formulas (:func:`~hastar_cli.planning.primitives.sampling_plan`,
    :meth:`~hastar_cli.geometry.vehicle.Vehicle.centerline_offsets`, the windows of
    :func:`~hastar_cli.planning.occupancy.build_occupancy`), so the first number is the
    real table size, not a guess.
    """
    from hastar_cli.geometry.vehicle import Vehicle
    from hastar_cli.planning.primitives import footprint_sampling, sampling_plan

    spec, res = sc.planner, sc.map.resolution
    vehicle = Vehicle.from_spec(sc.vehicle, spec.max_steer)
    sampling = sampling_plan(vehicle, res, vehicle.max_curvature)
    per_pose = max(2, math.ceil(vehicle.length / sampling.centerline_spacing) + 1)
    # footprint mode checks poses more densely (primitives.footprint_sampling); both directions double P
    pose_step = footprint_sampling(sampling, res).pose_step if spec.collision == "footprint" else sampling.pose_step
    n_sub = max(1, math.ceil(abs(spec.speed) * spec.time_step / pose_step - 1e-9))
    points = len(spec.speeds) * len(spec.steering_angles) * spec.samples_per_primitive * n_sub * per_pose
    # Every edge is measured from the cell centres within its bounding box grown by the inflation radius plus a
    # cell (occupancy.polygon_window_distances), and its even-odd crossings tested on the rows between its ends,
    # across its polygon's window; both clipped to the grid.  (Counting every edge on the polygon's whole
    # window refused a 400-vertex building, which takes milliseconds.)
    xmin, ymin, xmax, ymax = sc.map.bounds
    h = res / math.sqrt(2.0)
    cap = vehicle.half_width + sampling.margin + h + res
    nx, ny = math.ceil((xmax - xmin) / res), math.ceil((ymax - ymin) / res)
    work = 0.0
    for poly in sc.map.rasterized_polygons():  # a grid map's own cells are measured directly, not as polygons
        p = np.asarray(poly, dtype=float) - (xmin, ymin)
        lo = p.min(axis=0) - cap
        hi = p.max(axis=0) + cap
        wx = min(nx, math.ceil(hi[0] / res) + 1) - max(0, math.floor(lo[0] / res))
        if wx <= 0 or min(ny, math.ceil(hi[1] / res) + 1) - max(0, math.floor(lo[1] / res)) <= 0:
            continue
        q = np.roll(p, -1, axis=0)
        e_lo, e_hi = np.minimum(p, q), np.maximum(p, q)
        cols = np.clip(np.ceil((e_hi[:, 0] + cap) / res) + 2, 0, nx) - np.clip(
            np.floor((e_lo[:, 0] - cap) / res) - 1, 0, nx
        )
        rows = np.clip(np.ceil((e_hi[:, 1] + cap) / res) + 2, 0, ny) - np.clip(
            np.floor((e_lo[:, 1] - cap) / res) - 1, 0, ny
        )
        spans = np.clip(np.ceil(e_hi[:, 1] / res) + 2, 0, ny) - np.clip(np.floor(e_lo[:, 1] / res) - 1, 0, ny)
        work += float((cols * rows).sum()) + float(spans.sum()) * wx
    return points, work


def _check_work(sc: Scenario) -> None:
    """Refuse scenarios whose primitive table or map rasterization would be unreasonably large."""
    points, work = estimate_work(sc)
    if points > MAX_PRIMITIVE_POINTS:
        raise FieldError(
            "planner",
            f"the motion primitives would need {points:.3g} collision points (limit {MAX_PRIMITIVE_POINTS:.0e}): "
            "coarsen map.resolution, shorten planner.duration or lower |planner.speed|",
        )
    if work > MAX_MAP_WORK:
        raise FieldError(
            "map.obstacles",
            f"rasterizing the obstacles would take {work:.3g} distance evaluations (limit {MAX_MAP_WORK:.0e}): "
            "coarsen map.resolution or simplify the obstacle polygons",
        )

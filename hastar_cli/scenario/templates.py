"""Scenario templates: a complete, commented scenario YAML for a common lot, one function call away.

Three lot types, each a frozen options class whose fields carry the default
and the help text the ``hastar new`` command shows:

* :class:`PerpendicularLot` -- a row of stalls at 90 degrees to the aisle, one
  free, parked cars across the aisle; reverse-in (the paper's situation).
* :class:`AngledLot` -- the same with stalls slanted at ``angle`` degrees.
* :class:`ParallelLot` -- curbside parking along a street, one free slot
  between parked cars; needs forward and reverse moves.

Coordinates: x along the aisle (or street), y away from the stalls' back line
(or the curb), which is y = 0; metres and radians, headings counter-clockwise
from +x, poses at the rear-axle centre (as everywhere in hastar).

Goal: the rear-axle pose of the car parked in the free slot.  For the
reverse-in lots the car faces out of the stall and its rear bumper is on the
stall's back line (for a slanted stall: its rearmost corner), so the rear axle
is ``rear_overhang`` inside the slot.  Start: in the aisle, past the free stall,
heading +x along the aisle, so that backing up and turning is exactly the
reverse-only maneuver of the paper.

The paper's centerline check treats the car as a stadium reaching half a
vehicle width beyond both bumpers, so the ground behind the stalls is left open
(``behind`` metres); a lot with a wall or curb right behind the stall has no
solution in that mode.

Pure: the generators return text and never touch files.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar

from hastar_cli.errors import HastarError

#: Table 3's planner settings, written out in every template so users see what they can tune.
_PAPER_PLANNER = [
    ("  Q: [[1, 0, 0], [0, 5, 0], [0, 0, 1]]", "Eq. 10 weights on x, y, heading error (a 3-list = diagonal)"),
    ("  K_A: 0.1", "Eq. 12: cost per action (primitive) taken"),
    ("  speed: -1.0", "V_R, m/s; negative = reverse"),
    ("  duration: 1.0", "s per motion primitive"),
    ("  steering_angles: [-0.75, -0.35, 0.0, 0.35, 0.75]", "rad, front wheel"),
    ("  time_step: 0.1", "s between path samples"),
    ("  goal_tolerance: {position: 0.3, heading: 0.05}", "m, rad"),
    ("  max_expansions: 200000", ""),
    ("  time_limit: 30.0", "s"),
]
#: The largest steering angle in _PAPER_PLANNER, rad: it sets the sampling margin of the inflation.
_MAX_STEER = 0.75
#: Column where end-of-line comments start.
_COMMENT_COL = 44
#: Extra room (m) beyond the inflation radius kept between the start pose's body and the map edge.
_EDGE_ROOM = 0.5


class TemplateError(HastarError):
    """Template options that cannot make a lot (e.g. the free stall index beyond the row)."""

    def __init__(self, message: str):
        super().__init__(message)


def option(default: Any, help: str, *, min: float | None = None, max: float | None = None, flag: str | None = None):
    """A dataclass field carrying the CLI's help text and limits (read by ``hastar new``)."""
    meta = {"help": help, "min": min, "max": max, "flag": flag}
    return field(default=default, metadata=meta)


@dataclass(frozen=True)
class CommonOptions:
    """Options every lot has: the name, the grid, the vehicle to park and the parked cars."""

    kind: ClassVar[str] = ""  # the lot type, as in ``hastar new KIND``
    name: str | None = option(None, "Scenario name (default: the lot type, e.g. perpendicular_lot).")
    resolution: float = option(0.05, "Occupancy grid cell size, m.", min=0.005, max=1.0)
    wheelbase: float = option(2.896, "Vehicle wheelbase L, m (Table 3).", min=0.5, max=20.0)
    length: float = option(4.878, "Vehicle length, bumper to bumper, m (Table 3).", min=1.0, max=30.0)
    width: float = option(1.935, "Vehicle width, m (Table 3).", min=0.5, max=5.0)
    rear_overhang: float | None = option(
        None, "Rear axle to rear bumper, m (default: (length - wheelbase) / 2).", min=0.0, max=10.0
    )
    parked_length: float = option(4.8, "Length of the parked cars, m.", min=1.0, max=30.0)
    parked_width: float = option(1.9, "Width of the parked cars, m.", min=0.5, max=5.0)

    @property
    def rear(self) -> float:
        return (self.length - self.wheelbase) / 2.0 if self.rear_overhang is None else self.rear_overhang

    @property
    def front_extent(self) -> float:
        """Rear axle to front bumper, m."""
        return self.length - self.rear

    def _check_vehicle(self) -> None:
        if self.length <= self.wheelbase:
            raise TemplateError(f"length ({self.length:g}) must exceed wheelbase ({self.wheelbase:g})")
        if self.rear > self.length - self.wheelbase:
            raise TemplateError("rear_overhang must be at most length - wheelbase")

    def inflation_radius(self) -> float:
        """R the planner will use, m: half width + the sampling margin (see primitives.sampling_plan)."""
        from hastar_cli.geometry.vehicle import Vehicle
        from hastar_cli.planning.primitives import sampling_plan

        v = Vehicle(self.wheelbase, self.length, self.width, self.rear, _MAX_STEER)
        return v.half_width + sampling_plan(v, self.resolution, v.max_curvature).margin


@dataclass(frozen=True)
class _RowLot(CommonOptions):
    """Fields shared by the perpendicular and angled lots (defaults: the paper lot's layout)."""

    stall_width: float = option(2.7, "Stall width, measured square to the stall's axis, m.", min=1.0, max=10.0)
    stall_depth: float = option(5.5, "Stall depth (back line to aisle), m.", min=1.0, max=20.0)
    aisle: float = option(6.5, "Aisle width between the two rows' stall ends, m.", min=2.0, max=50.0)
    stalls: int = option(10, "Number of stalls in the row.", min=1, max=200)
    empty: int = option(4, "Index of the free stall, 0 = leftmost (smallest x).", min=0, max=199)
    opposite: bool = option(
        True,
        "A full row of parked cars across the aisle (else the aisle's far side is the map edge).",
        flag="--opposite/--no-opposite",
    )
    start_offset: float = option(
        8.35,
        "Start: distance along the aisle from the free stall's axis to the rear axle, m; "
        "negative = start on the other side, facing -x.",
        min=-100.0,
        max=100.0,
    )
    behind: float = option(
        3.0,
        "Open ground behind the stalls, m (the centerline check needs more than half a width + margin).",
        min=0.0,
        max=50.0,
    )
    end_margin: float = option(1.5, "Free space at each end of the row, m.", min=0.0, max=50.0)


@dataclass(frozen=True)
class PerpendicularLot(_RowLot):
    """Stalls square to the aisle; reverse-in (the defaults follow the paper's lot, Fig. 8)."""

    kind: ClassVar[str] = "perpendicular"


@dataclass(frozen=True)
class AngledLot(_RowLot):
    """Stalls slanted at an angle to the aisle (parallelograms); reverse-in."""

    angle: float = option(60.0, "Stall angle to the aisle, degrees (90 = perpendicular).", min=20.0, max=160.0)
    stall_depth: float = option(
        6.0, "Stall depth square to the aisle (back line to aisle), m.", min=1.0, max=20.0
    )  # redefined: deeper than the perpendicular default, so a 45-degree row still holds a car

    kind: ClassVar[str] = "angled"


@dataclass(frozen=True)
class ParallelLot(CommonOptions):
    """Curbside parallel parking: one free slot between parked cars; forward and reverse."""

    slot_length: float = option(7.0, "Free slot length, bumper to bumper of the cars around it, m.", min=1.0, max=50.0)
    curb: bool = option(False, "A curb right at the slot's side (else open ground beyond it).", flag="--curb/--no-curb")
    cars_before: int = option(2, "Parked cars behind the slot (smaller x).", min=0, max=50)
    cars_after: int = option(2, "Parked cars ahead of the slot (larger x).", min=0, max=50)
    car_gap: float = option(1.0, "Bumper-to-bumper gap between the other parked cars, m.", min=0.0, max=20.0)
    curb_gap: float = option(0.25, "Gap between the curb line (y = 0) and a parked car's side, m.", min=0.0, max=5.0)
    street_width: float = option(7.0, "Curb line to the street's far edge (the map edge), m.", min=3.0, max=50.0)
    start_offset: float = option(
        1.0, "Start: rear axle this far ahead of the front car's rear bumper, m.", min=-50.0, max=50.0
    )
    start_gap: float = option(1.0, "Start: side gap between the car and the parked cars, m.", min=0.0, max=20.0)
    behind: float = option(3.0, "Without --curb: open ground beyond the curb line, m.", min=0.0, max=50.0)
    end_margin: float = option(1.5, "Free space at each end of the street, m.", min=0.0, max=50.0)

    kind: ClassVar[str] = "parallel"


LOTS: dict[str, type[CommonOptions]] = {"perpendicular": PerpendicularLot, "parallel": ParallelLot, "angled": AngledLot}


# --------------------------------------------------------------------------------------------- text helpers


def num(v: float) -> str:
    """A number as short YAML: 4 decimals at most, -0 as 0."""
    r = round(float(v), 4)
    if r == 0:
        r = 0.0
    s = f"{r:.4f}".rstrip("0")
    return s + "0" if s.endswith(".") else s


def _rect(cx: float, cy: float, ln: float, wd: float, heading: float) -> str:
    return f"{{center: [{num(cx)}, {num(cy)}], size: [{num(ln)}, {num(wd)}], heading: {num(heading)}}}"


def _pose(x: float, y: float, psi: float) -> str:
    return f"{{x: {num(x)}, y: {num(y)}, psi: {num(psi)}}}"


class _Doc:
    """YAML text built line by line, end-of-line comments aligned at one column."""

    def __init__(self) -> None:
        self.lines: list[str] = []

    def add(self, text: str, comment: str = "") -> None:
        if comment:
            text = (
                f"{text:<{_COMMENT_COL - 1}} # {comment}" if len(text) < _COMMENT_COL - 1 else f"{text}   # {comment}"
            )
        self.lines.append(text)

    def note(self, comment: str, indent: int = 0) -> None:
        self.lines.append(" " * indent + ("# " + comment if comment else "#"))

    def text(self) -> str:
        return "\n".join(self.lines) + "\n"


def command_line(opts: CommonOptions) -> str:
    """The ``hastar new`` command that reproduces ``opts`` exactly (the options that differ from the defaults;
    floats as their shortest round-trip repr)."""
    parts = ["hastar new", opts.kind]
    for f in fields(opts):
        value = getattr(opts, f.name)
        if value == f.default:
            continue
        flag = f.metadata.get("flag") or f"--{f.name.replace('_', '-')}"
        if isinstance(value, bool):
            on, off = flag.split("/")
            parts.append(on if value else off)
        else:
            parts.append(f"{flag} {value!r}" if isinstance(value, float) else f"{flag} {value}")
    return " ".join(parts)


def _header(doc: _Doc, o: CommonOptions, lines: list[str]) -> None:
    from hastar_cli import __version__

    doc.note(f"generated by: {command_line(o)}  (hastar {__version__})")
    for ln in lines:
        doc.note(ln)
    doc.note("Units: metres, radians; headings counter-clockwise from +x; poses at the rear-axle centre.")
    doc.note("Check it with `hastar validate FILE`, plan it with `hastar plan FILE`.")
    doc.add(f"name: {o.name or o.kind + '_lot'}")


def _map_head(doc: _Doc, o: CommonOptions, bounds: tuple[float, float, float, float]) -> None:
    doc.add("map:")
    doc.add(f"  bounds: [{', '.join(num(b) for b in bounds)}]", "xmin, ymin, xmax, ymax; outside is occupied")
    doc.add(f"  resolution: {num(o.resolution)}", "m per occupancy cell")
    doc.add("  obstacles:", "polygons [[x, y], ...] or rectangles {center, size: [length, width], heading}")


def _vehicle(doc: _Doc, o: CommonOptions) -> None:
    doc.add("vehicle:", "the car to park (Table 3 by default)")
    doc.add(f"  wheelbase: {num(o.wheelbase)}")
    doc.add(f"  length: {num(o.length)}")
    doc.add(f"  width: {num(o.width)}")
    doc.add(f"  rear_overhang: {num(o.rear)}", "rear axle to rear bumper")


def _paper_planner(doc: _Doc) -> None:
    for text, comment in _PAPER_PLANNER:
        doc.add(text, comment)


# --------------------------------------------------------------------------------------------- row lots


def _trajectory(doc: _Doc) -> None:
    """TPCAP's vehicle limits: ``hastar plan`` also writes trajectory.csv (beyond the paper)."""
    doc.add(
        "trajectory: {max_speed: 2.5, max_acceleration: 1.0, max_steering_rate: 0.5}",
        "m/s, m/s^2, rad/s (TPCAP's); also writes trajectory.csv; delete to plan the path only",
    )


def _row_geometry(o: _RowLot, angle_deg: float) -> dict:
    """Stalls, parked cars, start and goal of a row lot with stalls at ``angle_deg`` to the aisle.

    A stall is a parallelogram: its back line (y = 0) and front line (y = depth)
    run along the aisle, its sides along the stall axis u = (cos a, sin a);
    ``stall_width`` is measured square to u, so stalls repeat every width / sin a
    along the aisle.  Parked cars sit centred on the axis, halfway up the stall.
    """
    o._check_vehicle()
    if not 0 <= o.empty < o.stalls:
        raise TemplateError(f"--empty {o.empty} is not a stall: the row has stalls 0 to {o.stalls - 1}")
    a = math.radians(angle_deg)
    s, c = math.sin(a), math.cos(a)
    c = 0.0 if abs(c) < 1e-12 else c
    cot = c / s
    depth, w = o.stall_depth, o.stall_width
    if o.parked_width >= w:
        raise TemplateError(f"parked cars ({o.parked_width:g} m wide) do not fit a {w:g} m stall")
    # Height of a car's rectangle square to the aisle when it lies along u.
    need = o.parked_length * s + o.parked_width * abs(c)
    if need > depth + 1e-9:
        raise TemplateError(
            f"parked cars ({o.parked_length:g} x {o.parked_width:g} m) at {angle_deg:g} degrees need a stall "
            f"depth of {need:.2f} m, the stall is {depth:g} m deep"
        )
    pitch = w / s
    # The back line's left end sits end_margin from x = 0; slanting shifts the front line.
    x_front0 = o.end_margin + max(depth * cot, 0.0)

    def axis_x(i: int, y: float) -> float:
        """x of stall i's axis at height y."""
        return x_front0 + (i + 0.5) * pitch - (depth - y) * cot

    parked = [(i, axis_x(i, depth / 2), depth / 2) for i in range(o.stalls) if i != o.empty]
    # Goal: facing out of the stall (heading a), the body's rearmost corner on the back line.
    y_rear = o.width / 2 * abs(c)
    gx = axis_x(o.empty, y_rear) + o.rear * c
    gy = y_rear + o.rear * s
    yc = depth + o.aisle / 2
    opposite = [(i, axis_x(i, depth / 2), 2 * yc - depth / 2) for i in range(o.stalls)] if o.opposite else []
    sx = gx + o.start_offset
    spsi = 0.0 if o.start_offset >= 0 else math.pi
    row_end = x_front0 + o.stalls * pitch + max(-depth * cot, 0.0) + o.end_margin
    top = 2 * depth + o.aisle + 1.0 if o.opposite else depth + o.aisle
    # Keep the start pose's stadium (R beyond the bumpers) inside the map with room to spare.
    room = o.inflation_radius() + _EDGE_ROOM
    back, ahead = (o.rear, o.front_extent) if spsi == 0 else (o.front_extent, o.rear)
    bounds = (min(0.0, sx - back - room), -o.behind, max(row_end, sx + ahead + room), top)
    return dict(parked=parked, opposite=opposite, goal=(gx, gy, a), start=(sx, yc, spsi), bounds=bounds)


def _row_lot_text(o: _RowLot, angle_deg: float, title: str) -> str:
    g = _row_geometry(o, angle_deg)
    a, depth = math.radians(angle_deg), o.stall_depth
    gx, gy, gpsi = g["goal"]
    sx, sy, spsi = g["start"]
    slant = f" at {num(angle_deg)} degrees to the aisle" if angle_deg != 90 else ""
    doc = _Doc()
    _header(
        doc,
        o,
        [
            f"{title}: {o.stalls} stalls {num(o.stall_width)} m wide, {num(depth)} m deep{slant}; "
            f"stall {o.empty} (0 = leftmost) is free.",
            f"Stall back line y = 0; aisle y in [{num(depth)}, {num(depth + o.aisle)}]"
            + ("; a full row of parked cars across it." if o.opposite else "; its far side is the map edge (a wall)."),
            f"The ground behind the stalls is open ({num(o.behind)} m): the paper's centerline check needs half a",
            "vehicle width of free space beyond both bumpers, so with a wall right behind the stall",
            "the goal itself would fail the check.",
        ],
    )
    _map_head(doc, o, g["bounds"])
    doc.note(f"the stall row (stall {o.empty} is the free one)", 4)
    for i, x, y in g["parked"]:
        doc.add(f"    - {_rect(x, y, o.parked_length, o.parked_width, a % math.pi)}", f"stall {i}")
    if g["opposite"]:
        doc.note("across the aisle, mirrored: every stall taken", 4)
        for _, x, y in g["opposite"]:
            doc.add(f"    - {_rect(x, y, o.parked_length, o.parked_width, -a % math.pi)}")
    _vehicle(doc, o)
    doc.add("planner:", "the paper's method: reverse only, centerline check")
    _paper_planner(doc)
    side = "+x" if spsi == 0 else "-x"
    doc.add(f"start: {_pose(sx, sy, spsi)}", f"aisle centre, past the free stall, facing {side}")
    doc.add(f"goal: {_pose(gx, gy, gpsi)}", f"in stall {o.empty}, facing out, rear on the back line")
    _trajectory(doc)
    return doc.text()


def perpendicular(opts: PerpendicularLot | None = None, **kwargs: Any) -> str:
    """Commented scenario YAML of a perpendicular lot (see :class:`PerpendicularLot` for the options)."""
    o = opts if opts is not None else PerpendicularLot(**kwargs)
    return _row_lot_text(o, 90.0, "Perpendicular lot")


def angled(opts: AngledLot | None = None, **kwargs: Any) -> str:
    """Commented scenario YAML of an angled lot (see :class:`AngledLot` for the options)."""
    o = opts if opts is not None else AngledLot(**kwargs)
    return _row_lot_text(o, o.angle, "Angled lot")


# --------------------------------------------------------------------------------------------- parallel

#: The documented general configuration's search options (README "Beyond the paper"): what ``hastar
#: import-tpcap`` writes (with TPCAP's car, steering angles and goal tolerance around them) and what ``hastar
#: new parallel`` writes.  With only directions / reeds_shepp / analytic expansion, parallel slots up to 5.5 m
#: long (0.6 m more than the car) found no path within 100,000 expansions.
GENERAL_SEARCH: dict[str, Any] = {
    "collision": "footprint",
    "directions": "both",
    "reverse_cost": 1.0,
    "direction_switch_cost": 2.0,
    "heuristic": "max",
    "heuristic_weight": 2.0,
    "analytic_expansion": True,
    "analytic_interval": 5,
    "partial_branches": True,
    "search_from": "goal",
    "xy_cell": 0.4,
}

#: The comment ``hastar new parallel`` writes beside each of them (``collision``'s is the lot's own).
_GENERAL_COMMENTS = {
    "directions": "forward and reverse primitives (+|speed| and -|speed|)",
    "reverse_cost": "multiplier on reverse metres",
    "direction_switch_cost": "added to J per gear change (m)",
    "heuristic": "path lengths, not Eq. 10: the Reeds-Shepp length or the way round obstacles",
    "heuristic_weight": "weighted A* (1 = plain A*)",
    "analytic_expansion": "try a direct Reeds-Shepp curve to the goal ...",
    "analytic_interval": "... at every 5th expansion (more often near the goal)",
    "partial_branches": "keep a colliding branch up to its last free sample: multi-point turns",
    "search_from": "grow the tree out of the slot; an analytic curve meets the start",
    "xy_cell": "m, the revisit lattice",
}


def _yaml_scalar(v: Any) -> str:
    return ("true" if v else "false") if isinstance(v, bool) else str(v)


def _parallel_geometry(o: ParallelLot) -> dict:
    o._check_vehicle()
    if o.slot_length <= o.length:
        raise TemplateError(f"a {o.slot_length:g} m slot is not longer than the car ({o.length:g} m)")
    step = o.parked_length + o.car_gap
    slot0 = o.end_margin + o.cars_before * step
    slot1 = slot0 + o.slot_length
    yp = o.curb_gap + o.parked_width / 2
    before = [(slot0 - j * step - o.parked_length / 2, yp) for j in range(o.cars_before)][::-1]
    after = [(slot1 + j * step + o.parked_length / 2, yp) for j in range(o.cars_after)]
    gx = slot0 + (o.slot_length - o.length) / 2 + o.rear
    gy = o.curb_gap + o.width / 2
    sx = slot1 + o.start_offset
    sy = o.curb_gap + o.parked_width + o.start_gap + o.width / 2
    if sy + o.width / 2 >= o.street_width:
        raise TemplateError(f"the start pose (y = {sy:.2f}) does not fit a {o.street_width:g} m street")
    room = o.inflation_radius() + _EDGE_ROOM
    end = slot1 + max(o.cars_after * step - o.car_gap, 0.0) + o.end_margin
    bounds = (
        min(0.0, sx - o.rear - room),
        -0.5 if o.curb else -o.behind,
        max(end, sx + o.front_extent + room),
        o.street_width,
    )
    return dict(slot=(slot0, slot1), parked=before + after, goal=(gx, gy, 0.0), start=(sx, sy, 0.0), bounds=bounds)


def parallel(opts: ParallelLot | None = None, **kwargs: Any) -> str:
    """Commented scenario YAML of a curbside parallel slot (see :class:`ParallelLot`).

    Sets ``directions: both`` (a reverse-only search cannot straighten the car
    in a short slot) and ``collision: footprint``: the paper's centerline check
    keeps R (half width + sampling margin, about 1.02 m) free beyond both bumpers,
    which eats the very room a parallel maneuver needs, and a curb 0.25 m from the
    car's side fails it outright.
    """
    o = opts if opts is not None else ParallelLot(**kwargs)
    g = _parallel_geometry(o)
    xmin, ymin, xmax, _ = g["bounds"]
    slot0, slot1 = g["slot"]
    gx, gy, _ = g["goal"]
    sx, sy, _ = g["start"]
    doc = _Doc()
    _header(
        doc,
        o,
        [
            f"Parallel parking: a free slot x in [{num(slot0)}, {num(slot1)}] ({num(o.slot_length)} m) between parked "
            f"cars, {o.cars_before} behind it and {o.cars_after} ahead;",
            f"curb line y = 0, street up to y = {num(o.street_width)}; "
            + (
                "a curb (y < 0) beside the slot."
                if o.curb
                else f"open ground beyond the curb line ({num(o.behind)} m)."
            ),
            "The car starts beside the car ahead of the slot; backing in and straightening up takes",
            "forward and reverse moves, which the paper's reverse-only search does not make, so this",
            "scenario uses hastar's planner extensions (directions, collision, heuristic, analytic_expansion).",
        ],
    )
    _map_head(doc, o, g["bounds"])
    if o.curb:
        curb = [[xmin, ymin], [xmax, ymin], [xmax, 0.0], [xmin, 0.0]]
        doc.add(f"    - [{', '.join(f'[{num(x)}, {num(y)}]' for x, y in curb)}]", "the curb")
    doc.note(f"parked cars along the curb: {o.cars_before} behind the free slot, {o.cars_after} ahead of it", 4)
    for x, y in g["parked"]:
        doc.add(f"    - {_rect(x, y, o.parked_length, o.parked_width, 0.0)}")
    _vehicle(doc, o)
    doc.add("planner:")
    r = o.inflation_radius()
    doc.add(
        f"  collision: {GENERAL_SEARCH['collision']}",
        f"the true rectangle; centerline keeps {r:.2f} m free beyond the bumpers",
    )
    for key, comment in _GENERAL_COMMENTS.items():
        doc.add(f"  {key}: {_yaml_scalar(GENERAL_SEARCH[key])}", comment)
    _paper_planner(doc)
    doc.add(f"start: {_pose(sx, sy, 0.0)}", "in the lane beside the car ahead, facing +x")
    doc.add(f"goal: {_pose(gx, gy, 0.0)}", f"centred in the slot, {num(o.curb_gap)} m off the curb line")
    _trajectory(doc)
    return doc.text()


GENERATORS: dict[str, Callable[[Any], str]] = {"perpendicular": perpendicular, "parallel": parallel, "angled": angled}


def generate(kind: str, **kwargs: Any) -> str:
    """The template of lot type ``kind`` with the given options (the Python face of ``hastar new``)."""
    if kind not in LOTS:
        raise TemplateError(f"unknown lot type {kind!r}; choose one of {', '.join(LOTS)}")
    return GENERATORS[kind](LOTS[kind](**kwargs))


def option_fields(kind: str) -> list:
    """The options of lot type ``kind`` in help order: those only this lot has, the other lot options,
    then the grid and vehicle options."""
    cls = LOTS[kind]
    common = {f.name for f in fields(CommonOptions)}
    inherited = {f.name for f in fields(cls.__mro__[1])}
    fs = fields(cls)
    own = [f for f in fs if f.name not in inherited]
    return own + [f for f in fs if f.name not in common and f not in own] + [f for f in fs if f.name in common]

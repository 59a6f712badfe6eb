"""Import a TPCAP benchmark case (Trajectory Planning Competition for Automated Parking) as a scenario.

Format (shared/benchmarks/tpcap/README.md): one flat list of numbers --
start x, y, theta; goal x, y, theta; m; the m vertex counts; then every
polygon's vertices as interleaved x, y.  Poses are the rear-axle midpoint.

What real map files contain, and what the importer does with it:

* mixed orientation, non-convex and overlapping polygons: kept as they are
  (the schema accepts them; the occupancy map is their union);
* repeated vertices and zero-length edges: the repeats are dropped
  (consecutive and closing duplicates); collinear vertices are harmless and
  kept (a zero-width spike makes the polygon non-simple: see the next point);
* a polygon that is not simple (self-intersecting): replaced by simple
  polygons covering all of its enclosed area, holes filled -- the same
  conservative repair the scenario loader applies
  (:func:`hastar_cli.geometry.polygons.covering_polygons`); the import notes say so;
* a degenerate polygon (all vertices on one line, i.e. a wall drawn as a
  segment): kept as a 1 cm wide strip around the segment, never dropped;
* coordinates far from the origin (surveyed or UTM maps at 10^6 m and
  beyond): all geometry is done relative to a local origin (the rounded
  minimum corner) and the scenario keeps the file's own frame.

Pure: text in, a scenario document (dict) out; the CLI writes the YAML.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np

from hastar_cli.errors import ScenarioError
from hastar_cli.scenario.spec import TPCAP_LIMITS
from hastar_cli.scenario.templates import GENERAL_SEARCH

#: The benchmark's vehicle (the organisers' viewers): rear axle to rear bumper 0.929 m,
#: wheelbase 2.8 m, front overhang 0.96 m, width 1.942 m; steering up to 0.75 rad.
TPCAP_VEHICLE = {"wheelbase": 2.8, "length": 4.689, "width": 1.942, "rear_overhang": 0.929}
TPCAP_MAX_STEER = 0.75

#: Planner settings for a forward-and-reverse, footprint-checked search (README "TPCAP"): the general
#: configuration's search options between the benchmark's own primitives, tolerance and budget.
TPCAP_PLANNER = {
    "speed": -1.0,
    "duration": 1.0,
    "time_step": 0.1,
    "steering_angles": [-0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75],
    "goal_tolerance": {"position": 0.1, "heading": 0.05},
    **GENERAL_SEARCH,
    "max_expansions": 200000,
    "time_limit": 120.0,
}

#: ``--tight``: for slots only a few centimetres longer than the manoeuvre needs (TPCAP case 7,
#: 0.3 m ahead and 0.2 m behind a parallel slot): 0.24 m primitives, a 2 cm / 0.5 degree revisit
#: lattice and five steering angles, so the search can find a many-point turn.
TIGHT_PLANNER = {
    "duration": 0.24,
    "time_step": 0.03,
    "steering_angles": [-0.75, -0.375, 0.0, 0.375, 0.75],
    "xy_cell": 0.02,
    "heading_cell": 0.008726646259971648,  # 0.5 degree
    "time_limit": 300.0,
}

#: Strip half-width (m) given to an obstacle that is a line segment.
SEGMENT_HALF_WIDTH = 0.005


@dataclass
class TpcapCase:
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    polygons: list[np.ndarray]  # as in the file
    notes: list[str] = field(default_factory=list)


def parse_tpcap(text: str, source: str = "case") -> TpcapCase:
    """Parse the flat number list; every inconsistency is a one-line ScenarioError."""
    text = text.lstrip("\ufeff")  # a byte-order mark (spreadsheet exports), as hastar verify reads CSVs
    tokens = [t for t in re.split(r"[,\s;]+", text.strip()) if t]
    try:
        v = [float(t) for t in tokens]
    except ValueError:
        bad = next(t for t in tokens if not _is_number(t))
        raise ScenarioError(source, "", f"not a number: {bad[:40]!r}") from None
    if not all(math.isfinite(x) for x in v):
        raise ScenarioError(source, "", "NaN or infinite value")
    if len(v) < 7:
        raise ScenarioError(source, "", f"{len(v)} numbers; a TPCAP case needs at least 7 (start, goal, m)")
    m = v[6]
    if m != int(m) or m < 0:
        raise ScenarioError(source, "entry 7", f"polygon count must be a non-negative integer, got {m:g}")
    m = int(m)
    if len(v) < 7 + m:
        raise ScenarioError(source, "", f"{m} polygons announced but only {len(v) - 7} numbers follow")
    counts = v[7 : 7 + m]
    if any(c != int(c) or c < 1 for c in counts):
        raise ScenarioError(source, "vertex counts", "every vertex count must be a positive integer")
    sizes = [int(c) for c in counts]
    need = 7 + m + 2 * sum(sizes)
    if len(v) != need:
        raise ScenarioError(source, "", f"{len(v)} numbers, expected 7 + m + 2 * sum(n_i) = {need}")
    pts = np.array(v[7 + m :], dtype=float).reshape(-1, 2)
    polys, k = [], 0
    for n in sizes:
        polys.append(pts[k : k + n])
        k += n
    return TpcapCase((v[0], v[1], v[2]), (v[3], v[4], v[5]), polys)


def _is_number(t: str) -> bool:
    try:
        float(t)
        return True
    except ValueError:
        return False


def clean_polygons(polys: list[np.ndarray], origin: np.ndarray, notes: list[str]) -> list[np.ndarray]:
    """Simple polygons (each (n, 2), file frame) covering every obstacle; see the module docstring.

    A polygon that only loses repeated vertices keeps the file's exact numbers;
    repaired ones are computed relative to ``origin`` and shifted back.
    """
    import shapely

    from hastar_cli.geometry.polygons import covering_polygons, repair_note, simplicity_problem

    out = []
    for i, raw in enumerate(polys):
        raw = np.asarray(raw, dtype=float)
        keep = [0]
        for j in range(1, len(raw)):
            if not np.array_equal(raw[j], raw[keep[-1]]):
                keep.append(j)
        if len(keep) > 1 and np.array_equal(raw[keep[0]], raw[keep[-1]]):
            keep.pop()
        if len(keep) < len(raw):
            notes.append(f"polygon {i}: dropped {len(raw) - len(keep)} repeated vertices")
        exact = raw[keep]
        local = exact - origin
        extent = max(1.0, float(np.ptp(local, axis=0).max()))
        poly = shapely.Polygon(local) if len(local) >= 3 else None
        if len(np.unique(local, axis=0)) == 1:
            notes.append(f"polygon {i}: a single point; kept as a {200 * SEGMENT_HALF_WIDTH:g} cm square")
            parts = [shapely.Point(local[0]).buffer(SEGMENT_HALF_WIDTH, cap_style="square")]
        elif poly is None or _collinear(local, extent):
            notes.append(f"polygon {i}: zero area (a segment); kept as a {200 * SEGMENT_HALF_WIDTH:g} cm wide strip")
            parts = [shapely.LineString(local).buffer(SEGMENT_HALF_WIDTH, cap_style="square", join_style="mitre")]
        elif not poly.is_valid:
            why = simplicity_problem(local, (float(origin[0]), float(origin[1])))
            try:
                fixed = covering_polygons(exact)
            except ValueError as exc:
                if "tangled" in str(exc):  # too many crossings to node: its convex hull covers it all
                    notes.append(
                        f"polygon {i}: not simple and too tangled to repair exactly; replaced by its convex hull"
                    )
                    out.append(
                        np.asarray(shapely.convex_hull(shapely.multipoints(local)).exterior.coords)[:-1] + origin
                    )
                    continue
                # encloses no area (retraced edges): keep it as a strip, like a segment
                notes.append(f"polygon {i}: encloses no area; kept as a {200 * SEGMENT_HALF_WIDTH:g} cm wide strip")
                parts = [
                    shapely.LineString(np.vstack([local, local[:1]])).buffer(
                        SEGMENT_HALF_WIDTH, cap_style="square", join_style="mitre"
                    )
                ]
            else:
                notes.append(repair_note(f"polygon {i}", why or "invalid", len(fixed)))
                out.extend(fixed)
                continue
        else:
            out.append(exact)
            continue
        for part in parts:
            xy = np.asarray(part.exterior.coords)[:-1]
            if len(xy) >= 3:
                out.append(xy + origin)
    return out


def _collinear(pts: np.ndarray, extent: float) -> bool:
    """All vertices on one line (up to rounding): the polygon is a segment.  (A zero *signed* area is not
    enough: a bow-tie has one.)"""
    centred = pts - pts.mean(axis=0)
    return float(np.linalg.svd(centred, compute_uv=False)[-1]) <= 1e-9 * extent


def _body_corners(pose: tuple[float, float, float]) -> np.ndarray:
    r, f, h = (
        -TPCAP_VEHICLE["rear_overhang"],
        TPCAP_VEHICLE["length"] - TPCAP_VEHICLE["rear_overhang"],
        TPCAP_VEHICLE["width"] / 2.0,
    )
    x, y, p = pose
    c, s = math.cos(p), math.sin(p)
    loc = np.array([[r, -h], [f, -h], [f, h], [r, h]])
    return np.column_stack([x + c * loc[:, 0] - s * loc[:, 1], y + s * loc[:, 0] + c * loc[:, 1]])


def tpcap_scenario(
    case: TpcapCase, name: str, margin: float = 5.0, resolution: float = 0.05, reach: float = 40.0, tight: bool = False
) -> dict:
    """The scenario document (dict, file frame) for a parsed case.

    Bounds: the bounding box of the start and goal bodies and the obstacles,
    grown by ``margin`` metres, and clipped to ``reach`` metres around the
    start and goal bodies (an obstacle running far away cannot blow up the
    grid; the outside of the bounds counts as obstacle, so clipping is safe).
    """
    ends = np.vstack([_body_corners(case.start), _body_corners(case.goal)])
    origin = np.floor(ends.min(axis=0))
    notes = case.notes
    polys = clean_polygons(case.polygons, origin, notes)
    pts = np.vstack([ends] + polys) if polys else ends
    lo = np.maximum(pts.min(axis=0) - margin, ends.min(axis=0) - reach)
    hi = np.minimum(pts.max(axis=0) + margin, ends.max(axis=0) + reach)
    lo, hi = np.floor(lo), np.ceil(hi)  # whole metres: a shifted copy of the case gets the same grid
    bounds = [float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])]
    return {
        "name": name,
        "map": {
            "bounds": bounds,
            "resolution": resolution,
            "obstacles": [[[float(x), float(y)] for x, y in p] for p in polys],
        },
        "vehicle": dict(TPCAP_VEHICLE),
        "planner": {**TPCAP_PLANNER, **(TIGHT_PLANNER if tight else {})},
        "start": {"x": case.start[0], "y": case.start[1], "psi": case.start[2]},
        "goal": {"x": case.goal[0], "y": case.goal[1], "psi": case.goal[2]},
        "trajectory": dict(TPCAP_LIMITS),
    }


def scenario_yaml(doc: dict, source: str, notes: list[str], tight: bool = False) -> str:
    import yaml

    how = "hastar import-tpcap --tight" if tight else "hastar import-tpcap"
    head = [
        f"# Imported from the TPCAP case {source} by `{how}`.",
        "# Vehicle: the benchmark's (wheelbase 2.8, overhangs 0.96 front / 0.929 rear, width 1.942,",
        "# steering up to 0.75 rad); bounds: start, goal and obstacles plus a margin.",
        "# trajectory: TPCAP's limits (|v| <= 2.5 m/s, |a| <= 1 m/s^2, steering rate <= 0.5 rad/s): hastar plan",
        "# also writes trajectory.csv, the path smoothed and timed within them.",
    ]
    if tight:
        head.append("# --tight: short primitives and a fine revisit lattice for a very narrow slot.")
    head += [f"# note: {n}" for n in notes] or ["# The polygons needed no repair."]
    body = yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=120)
    return "\n".join(head) + "\n" + body

"""Stress run: many varied scenarios through the CLI, every returned path checked independently.

Not collected by pytest (slow; minutes).  Reproducible: the scenario set is a
function of ``--seed`` and the files under ``scenarios/`` and the TPCAP CSVs.

    .venv/bin/python tests/stress/stress.py --out /tmp/hastar-stress            # the full run
    .venv/bin/python tests/stress/stress.py --out /tmp/hastar-stress --only messy,translated
    .venv/bin/python tests/stress/stress.py --out /tmp/hastar-stress --list     # what would run

For every scenario it runs ``hastar validate`` and ``hastar plan --no-render``
(``HASTAR_DEBUG=1``, so an internal error shows its traceback), and flags:

* any traceback, exit code 3, or an exit-2 message that is not exactly one
  line naming the file;
* ``success`` whose path fails this script's own check -- shapely rectangles
  built here from the scenario file's raw polygons (the file as written, not
  hastar's cleaned copy) at every row and at sub-steps along the row's
  constant-steer arc so that no corner moves more than 1 cm; the bounds; the
  curvature limit tan(delta_max)/L; no sideways motion; the direction of
  travel; the start pose; the goal tolerance;
* ``validate`` and ``plan`` disagreeing on whether the file is valid;
* a variant that should be equivalent to its base (translated, rotated by a
  multiple of 90 degrees with Q rotated along, or the same obstacles written
  messily) whose status differs from the base's; differences in expansions
  or path are listed as notes.

Results: ``OUT/results.json`` (one record per scenario) and a table on stdout.
"""

from __future__ import annotations

import argparse
import copy
import csv
import json
import math
import os
import random
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import shapely
import yaml

ROOT = Path(__file__).resolve().parents[2]
HASTAR = [sys.executable, "-m", "hastar_cli.cli.app"]
TPCAP_DIR = Path(os.environ.get("HASTAR_TPCAP_DIR", ROOT.parent / "shared" / "benchmarks" / "tpcap"))
#: Far-from-origin offsets (UTM-like and larger).
FAR = [(512345.6, 5401234.5), (-3210987.25, 987654.125), (1e6 + 0.1, -1e6 - 0.3)]

DEFAULT_VEHICLE = {"wheelbase": 2.896, "length": 4.878, "width": 1.935}
DEFAULT_STEER = [-0.75, -0.35, 0.0, 0.35, 0.75]


# --------------------------------------------------------------------------- the independent check


def rect_corners(center, size, heading):
    c, s = math.cos(heading), math.sin(heading)
    ln, wd = size
    return [
        (center[0] + c * a - s * b, center[1] + s * a + c * b)
        for a, b in ((-ln / 2, -wd / 2), (ln / 2, -wd / 2), (ln / 2, wd / 2), (-ln / 2, wd / 2))
    ]


def raw_obstacles(doc: dict, origin) -> list:
    """The file's obstacles as shapely polygons in a local frame (origin subtracted), as written.

    A polygon shapely calls invalid (bow-tie) is taken as ``make_valid`` of it,
    i.e. the region its even-odd fill covers.
    """
    ox, oy = origin
    out = []
    raw = doc.get("__raw_obstacles__")  # the CSV's polygons, for an imported TPCAP case
    for ob in (doc["map"].get("obstacles") or []) if raw is None else raw:
        if isinstance(ob, dict):
            pts = rect_corners(ob["center"], ob["size"], ob.get("heading", 0.0))
        else:
            pts = [tuple(p) for p in ob]
        pts = [(x - ox, y - oy) for x, y in pts]
        if len(set(pts)) == 1:
            g = shapely.Point(pts[0])
        elif len(pts) == 2:
            g = shapely.LineString(pts)
        else:
            g = shapely.Polygon(pts)
            if not g.is_valid:
                g = shapely.make_valid(g)
        out.append(g)
    return out


def check_path(doc: dict, path: np.ndarray, corner_step: float = 0.01) -> dict:
    """This script's own check of a ``path.csv`` (t, x, y, psi, v, delta) against the raw scenario."""
    veh = {**DEFAULT_VEHICLE, **(doc.get("vehicle") or {})}
    L, length, width = veh["wheelbase"], veh["length"], veh["width"]
    rear = veh.get("rear_overhang")
    rear = (length - L) / 2 if rear is None else rear
    front = length - rear
    pl = doc.get("planner") or {}
    steer = pl.get("steering_angles", DEFAULT_STEER)
    dmax = max(abs(d) for d in steer)
    kmax = math.tan(dmax) / L
    speed = pl.get("speed", -1.0)
    directions = pl.get("directions", "reverse")
    allowed = {"reverse": {int(math.copysign(1, speed))}, "forward": {1}, "both": {-1, 1}}[directions]
    if directions == "reverse":
        allowed = {int(math.copysign(1, speed))}
    tol = pl.get("goal_tolerance") or {}
    tol_p, tol_h = tol.get("position", 0.3), tol.get("heading", 0.05)
    xmin, ymin, xmax, ymax = doc["map"]["bounds"]
    origin = (xmin, ymin)
    obst = raw_obstacles(doc, origin)
    world = shapely.union_all(obst) if obst else None
    if world is not None:
        shapely.prepare(world)
    W, H = xmax - xmin, ymax - ymin
    problems: list[str] = []
    P = path.copy()
    P[:, 1] -= xmin
    P[:, 2] -= ymin
    # start / goal
    st, gl = doc["start"], doc["goal"]
    wrap = lambda a: (a + math.pi) % (2 * math.pi) - math.pi  # noqa: E731
    if math.hypot(path[0, 1] - st["x"], path[0, 2] - st["y"]) > 1e-6 or abs(wrap(path[0, 3] - st["psi"])) > 1e-6:
        problems.append("first row is not the start pose")
    gp = math.hypot(path[-1, 1] - gl["x"], path[-1, 2] - gl["y"])
    gh = abs(wrap(path[-1, 3] - gl["psi"]))
    if gp > tol_p + 1e-9 or gh > tol_h + 1e-9:
        problems.append(f"goal missed: {gp:.4f} m / {gh:.4f} rad (tolerance {tol_p} / {tol_h})")
    if np.any(np.diff(path[:, 0]) <= 0):
        problems.append("time not increasing")
    if np.abs(path[:, 5]).max() > dmax + 1e-9:
        problems.append("steering above the limit")
    # corner speed factor along an arc of curvature k
    cx = np.array([-rear, front, front, -rear])
    cy = np.array([-width / 2, -width / 2, width / 2, width / 2])
    poses = [P[0, 1:4]]
    worst_land = 0.0
    # Rows far from the origin are written rounded to the float64 grid there (1.9e-6 m at 8.7e9 m, TPCAP
    # cases 13-15): a chord or sideways offset between two rows carries up to sqrt(2) grid steps of it.
    q = math.sqrt(2.0) * float(np.spacing(np.abs(path[:, 1:3]).max()))
    for i in range(len(P) - 1):
        t, x, y, psi, v, d = P[i]
        dt = P[i + 1, 0] - t
        k = math.tan(d) / L
        s_tot = v * dt
        # geometry of the step, independent of the row's inputs
        dx, dy = P[i + 1, 1] - x, P[i + 1, 2] - y
        chord = math.hypot(dx, dy)
        dpsi = wrap(P[i + 1, 3] - psi)
        if chord > 1e-12:
            mid = psi + dpsi / 2
            lat = -math.sin(mid) * dx + math.cos(mid) * dy
            lon = math.cos(mid) * dx + math.sin(mid) * dy
            half = abs(dpsi) / 2
            arc = chord * half / math.sin(half) if half > 1e-9 else chord
            if abs(dpsi) / (arc + q) > kmax * (1 + 1e-6) + 1e-9:
                problems.append(f"curvature {abs(dpsi) / arc:.4f} > {kmax:.4f} at row {i}")
            if abs(lat) > 1e-6 + 1e-4 * chord + q:
                problems.append(f"sideways motion {lat:.2e} m at row {i}")
            if int(math.copysign(1, lon)) not in allowed:
                problems.append(f"direction {lon:+.3f} not allowed at row {i}")
            if abs(v) > 0 and int(math.copysign(1, lon)) != int(math.copysign(1, v)):
                problems.append(f"row {i}: v has the wrong sign for the motion")
        elif abs(dpsi) > 1e-9:
            problems.append(f"turn on the spot at row {i}")
        # the row's own input must land on the next row (constant-steer arc)
        n = max(
            1,
            math.ceil(
                abs(s_tot) * math.sqrt((1 + abs(k) * width / 2) ** 2 + (k * max(rear, front)) ** 2) / corner_step
            ),
        )
        ss = s_tot * np.arange(1, n + 1) / n
        ang = psi + k * ss
        if k == 0:
            px, py = x + ss * math.cos(psi), y + ss * math.sin(psi)
        else:
            px = x + (np.sin(ang) - math.sin(psi)) / k
            py = y - (np.cos(ang) - math.cos(psi)) / k
        land = math.hypot(px[-1] - P[i + 1, 1], py[-1] - P[i + 1, 2]) + abs(wrap(ang[-1] - P[i + 1, 3]))
        worst_land = max(worst_land, land)
        if land > 1e-5 + q:
            problems.append(f"row {i}: its v, delta do not lead to row {i + 1} (off by {land:.2e})")
            # fall back to linear interpolation for the collision samples
            tau = np.arange(1, n + 1) / n
            px, py = x + tau * dx, y + tau * dy
            ang = psi + tau * dpsi
        poses.extend(np.column_stack([px, py, ang]))
        poses.append(P[i + 1, 1:4])
    poses = np.array(poses)
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    bx = poses[:, 0:1] + c[:, None] * cx[None] - s[:, None] * cy[None]
    by = poses[:, 1:2] + s[:, None] * cx[None] + c[:, None] * cy[None]
    to_edge = np.minimum.reduce([bx.min(1), by.min(1), W - bx.max(1), H - by.max(1)])
    out = {"placements": len(poses), "min_edge": float(to_edge.min()), "worst_landing": worst_land}
    if to_edge.min() <= 0:
        j = int(np.argmax(to_edge <= 0))
        problems.append(f"leaves the bounds (placement {j}, {to_edge.min():.4f} m)")
    if world is not None:
        rects = shapely.polygons(np.stack([bx, by], axis=-1))
        dist = shapely.distance(rects, world)
        out["min_clearance"] = float(dist.min())
        if dist.min() <= 0:
            j = int(np.argmax(dist <= 0))
            problems.append(
                f"collides (placement {j} of {len(poses)}, rear axle local {poses[j, :2].round(3).tolist()})"
            )
    out["problems"] = problems
    return out


# --------------------------------------------------------------------------- scenario generation


def dump(doc: dict) -> str:
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=140)


def new_template(kind: str, opts: dict) -> dict | None:
    """``hastar new KIND`` with options; None when the options cannot make a lot (exit 2)."""
    args = []
    for k, v in opts.items():
        flag = "--" + k.replace("_", "-")
        if isinstance(v, bool):
            args.append(flag if v else "--no-" + k.replace("_", "-"))
        else:
            args += [flag, repr(v) if isinstance(v, float) else str(v)]
    r = subprocess.run(HASTAR + ["new", kind, *args], capture_output=True, text=True, cwd=ROOT)
    if r.returncode != 0:
        return {"__error__": (r.returncode, r.stderr.strip())}
    doc = yaml.safe_load(r.stdout)
    doc["__warning__"] = r.stderr.strip()
    return doc


def cap(doc: dict, expansions: int = 30000, time_limit: float = 20.0) -> dict:
    pl = doc.setdefault("planner", {})
    pl["max_expansions"] = min(pl.get("max_expansions", expansions), expansions)
    pl["time_limit"] = min(pl.get("time_limit", time_limit), time_limit)
    return doc


def load_bundled(name: str) -> dict:
    return yaml.safe_load((ROOT / "scenarios" / name).read_text())


def obstacles_as_polygons(doc: dict) -> dict:
    """Every rectangle written out as its 4-vertex polygon (counter-clockwise)."""
    d = copy.deepcopy(doc)
    d["map"]["obstacles"] = [
        [list(p) for p in rect_corners(o["center"], o["size"], o.get("heading", 0.0))] if isinstance(o, dict) else o
        for o in d["map"].get("obstacles") or []
    ]
    return d


def translate(doc: dict, dx: float, dy: float) -> dict:
    d = copy.deepcopy(doc)
    b = d["map"]["bounds"]
    d["map"]["bounds"] = [b[0] + dx, b[1] + dy, b[2] + dx, b[3] + dy]
    obs = []
    for o in d["map"].get("obstacles") or []:
        if isinstance(o, dict):
            o = dict(o)
            o["center"] = [o["center"][0] + dx, o["center"][1] + dy]
            obs.append(o)
        else:
            obs.append([[p[0] + dx, p[1] + dy] for p in o])
    d["map"]["obstacles"] = obs
    for k in ("start", "goal"):
        d[k] = {**d[k], "x": d[k]["x"] + dx, "y": d[k]["y"] + dy}
    d.pop("sweep", None)
    return d


#: Exact cos / sin for quarter turns.
QUARTER = {0: (1, 0), 1: (0, 1), 2: (-1, 0), 3: (0, -1)}


def rotate(doc: dict, quarter: int | None = None, angle: float | None = None) -> dict:
    """Rotate the whole scenario about the origin: by ``quarter`` * 90 degrees exactly, or by ``angle`` rad.

    Q's x-y block is rotated along (Q' = R Q R^T), so the cost is the same function of the pose.  For a
    general angle the bounds become the rotated bounds' bounding box and the four corner triangles
    outside the rotated lot become obstacles: the free space is exactly the rotated free space.
    """
    d = copy.deepcopy(doc)
    if quarter is not None:
        c, s = QUARTER[quarter % 4]
        th = quarter * math.pi / 2
    else:
        c, s, th = math.cos(angle), math.sin(angle), angle
    rot = lambda x, y: [c * x - s * y, s * x + c * y]  # noqa: E731
    xmin, ymin, xmax, ymax = d["map"]["bounds"]
    corners = [rot(xmin, ymin), rot(xmax, ymin), rot(xmax, ymax), rot(xmin, ymax)]
    xs, ys = [p[0] for p in corners], [p[1] for p in corners]
    nb = [min(xs), min(ys), max(xs), max(ys)]
    d["map"]["bounds"] = nb
    obs = []
    for o in d["map"].get("obstacles") or []:
        if isinstance(o, dict):
            o = dict(o)
            o["center"] = rot(*o["center"])
            o["heading"] = o.get("heading", 0.0) + th
            obs.append(o)
        else:
            obs.append([rot(*p) for p in o])
    if quarter is None:  # the corner triangles outside the rotated lot
        outside = shapely.box(*nb).difference(shapely.Polygon(corners))
        for g in getattr(outside, "geoms", [outside]):
            if g.area > 1e-9:
                obs.append([list(p) for p in list(g.exterior.coords)[:-1]])
    d["map"]["obstacles"] = obs
    for k in ("start", "goal"):
        x, y = rot(d[k]["x"], d[k]["y"])
        d[k] = {"x": x, "y": y, "psi": d[k]["psi"] + th}
    pl = d.setdefault("planner", {})
    Q = np.array(pl.get("Q", [[1, 0, 0], [0, 5, 0], [0, 0, 1]]), dtype=float)
    if Q.ndim == 1:
        Q = np.diag(Q)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]], dtype=float)
    Qr = R @ Q @ R.T
    Qr = (Qr + Qr.T) / 2
    pl["Q"] = [[float(v) for v in row] for row in Qr]
    d.pop("sweep", None)
    return d


def scale(doc: dict, k: float) -> dict:
    """The whole problem scaled by ``k`` about the origin: lot, vehicle, speed (so primitives scale), grid,
    revisit lattice, goal tolerance and Q's x-y weights (by 1/k^2, so J is the same function of the pose).
    For k a power of two every floating-point operation scales exactly: the search must be the same."""
    d = copy.deepcopy(doc)
    d["map"]["bounds"] = [v * k for v in d["map"]["bounds"]]
    d["map"]["resolution"] = d["map"]["resolution"] * k
    obs = []
    for o in d["map"].get("obstacles") or []:
        if isinstance(o, dict):
            o = dict(o)
            o["center"] = [v * k for v in o["center"]]
            o["size"] = [v * k for v in o["size"]]
            obs.append(o)
        else:
            obs.append([[p[0] * k, p[1] * k] for p in o])
    d["map"]["obstacles"] = obs
    veh = {**DEFAULT_VEHICLE, **(d.get("vehicle") or {})}
    d["vehicle"] = {a: b * k for a, b in veh.items() if b is not None}
    pl = d.setdefault("planner", {})
    pl["speed"] = pl.get("speed", -1.0) * k
    pl["xy_cell"] = pl.get("xy_cell", 0.5) * k
    tol = dict(pl.get("goal_tolerance") or {"position": 0.3, "heading": 0.05})
    tol["position"] = tol.get("position", 0.3) * k
    pl["goal_tolerance"] = tol
    Q = np.array(pl.get("Q", [[1, 0, 0], [0, 5, 0], [0, 0, 1]]), dtype=float)
    if Q.ndim == 1:
        Q = np.diag(Q)
    S = np.diag([1 / k, 1 / k, 1.0])
    pl["Q"] = [[float(v) for v in row] for row in S @ Q @ S]
    for a in ("reverse_cost", "direction_switch_cost"):
        if a == "direction_switch_cost" and a in pl:
            pl[a] = pl[a] * k
    for w in ("start", "goal"):
        d[w] = {**d[w], "x": d[w]["x"] * k, "y": d[w]["y"] * k}
    d.pop("sweep", None)
    return d


def ring_variants(pts: list) -> dict[str, list]:
    """Messy but equivalent ways to write the same simple polygon ``pts`` (CCW, no repeats)."""
    p = [list(map(float, q)) for q in pts]
    n = len(p)
    out = {
        "cw": p[::-1],
        "closed": p + [p[0]],
        "cw_closed": p[::-1] + [p[-1]],
        "dup_vertex": [q for i, q in enumerate(p) for _ in range(2 if i == 1 else 1)],
        "dup_all": [q for q in p for _ in range(2)] + [p[0]],
        "collinear_mid": [
            r for i in range(n) for r in (p[i], [(p[i][0] + p[(i + 1) % n][0]) / 2, (p[i][1] + p[(i + 1) % n][1]) / 2])
        ],
        "rotated_start": p[2:] + p[:2],
    }
    many = []
    for i in range(n):
        a, b = p[i], p[(i + 1) % n]
        for j in range(40):  # 40 collinear points per edge: 160 vertices (the > 32 vertex code path)
            many.append([a[0] + (b[0] - a[0]) * j / 40, a[1] + (b[1] - a[1]) * j / 40])
    out["many_vertices"] = many
    out["many_vertices_cw_closed"] = many[::-1] + [many[-1]]
    return out


def messy_docs(base: dict, tag: str) -> list[tuple[str, dict, str]]:
    """(name, doc, expectation) variants of ``base`` whose obstacles are written messily.

    expectation: "same" (equivalent geometry: the status must equal the base's), "any" (different
    geometry; only crashes and wrong answers count), "reject_or_same" (a bow-tie etc.).
    """
    polys = obstacles_as_polygons(base)
    obs = polys["map"]["obstacles"]
    out = [(f"{tag}_polygons", polys, "same")]
    variants = ring_variants(obs[1]) if len(obs) > 1 else {}
    for vname in variants:
        d = copy.deepcopy(polys)
        # every obstacle written the same messy way
        d["map"]["obstacles"] = [list(ring_variants(o)[vname]) for o in obs]
        out.append((f"{tag}_{vname}", d, "same"))
    # each car split into two touching halves (shared edge), and into two overlapping halves
    for how in ("touching", "overlapping"):
        d = copy.deepcopy(polys)
        new = []
        for o in obs:
            a, b, c_, e = [np.array(q) for q in o]
            m1, m2 = (a + b) / 2, (e + c_) / 2
            if how == "overlapping":
                m1o, m2o = a + (b - a) * 0.6, e + (c_ - e) * 0.6
                new.append([a.tolist(), m1o.tolist(), m2o.tolist(), e.tolist()])
                m1, m2 = a + (b - a) * 0.4, e + (c_ - e) * 0.4
                new.append([m1.tolist(), b.tolist(), c_.tolist(), m2.tolist()])
            else:
                new.append([a.tolist(), m1.tolist(), m2.tolist(), e.tolist()])
                new.append([m1.tolist(), b.tolist(), c_.tolist(), m2.tolist()])
        d["map"]["obstacles"] = new
        out.append((f"{tag}_{how}_halves", d, "same"))
    # concave: every car with a 0.2 m x 0.3 m notch cut into one long side (different geometry: "any")
    d = copy.deepcopy(polys)
    new = []
    for o in obs:
        a, b = np.array(o[0]), np.array(o[1])
        e = np.array(o[3])
        thick = float(np.linalg.norm(e - a))
        u, w = (b - a), (e - a) / thick
        dep = min(0.2, 0.4 * thick)
        notch = shapely.Polygon(
            [a + 0.4 * u - 0.1 * w, a + 0.6 * u - 0.1 * w, a + 0.6 * u + dep * w, a + 0.4 * u + dep * w]
        )
        g = shapely.Polygon(o).difference(notch)
        new.append([list(q) for q in list(g.exterior.coords)[:-1]])
    d["map"]["obstacles"] = new
    out.append((f"{tag}_concave_notch", d, "any"))
    # a thin sliver (2 mm wide, 3 m long) in an open area, and a sliver only 1e-7 m wide
    for w_, nm in ((0.002, "sliver_2mm"), (1e-7, "sliver_1e-7")):
        d = copy.deepcopy(polys)
        xmin, ymin, xmax, ymax = d["map"]["bounds"]
        x0, y0 = xmin + 0.5, ymin + 0.5
        d["map"]["obstacles"] = d["map"]["obstacles"] + [[[x0, y0], [x0 + 3, y0], [x0 + 3, y0 + w_], [x0, y0 + w_]]]
        out.append((f"{tag}_{nm}", d, "any"))
    # obstacles partly outside the bounds: the top wall extended 5 m beyond the map on three sides
    d = copy.deepcopy(polys)
    xmin, ymin, xmax, ymax = d["map"]["bounds"]
    d["map"]["obstacles"] = d["map"]["obstacles"] + [
        [[xmin - 5, ymax - 0.1], [xmax + 5, ymax - 0.1], [xmax + 5, ymax + 5], [xmin - 5, ymax + 5]]
    ]
    out.append((f"{tag}_outside_wall", d, "any"))
    # an obstacle entirely outside the bounds (must change nothing)
    d = copy.deepcopy(polys)
    d["map"]["obstacles"] = d["map"]["obstacles"] + [
        [[xmax + 10, ymax + 10], [xmax + 12, ymax + 10], [xmax + 12, ymax + 12]]
    ]
    out.append((f"{tag}_outside_entirely", d, "same"))
    # a bow-tie (self-intersecting) in an open corner: a clear rejection, or a conservative acceptance
    d = copy.deepcopy(polys)
    x0, y0 = xmin + 0.5, ymin + 0.5
    d["map"]["obstacles"] = d["map"]["obstacles"] + [[[x0, y0], [x0 + 1, y0 + 1], [x0 + 1, y0], [x0, y0 + 1]]]
    out.append((f"{tag}_bowtie", d, "reject_or_same"))
    # a polygon that touches itself at a vertex (two squares sharing a corner, one ring)
    d = copy.deepcopy(polys)
    d["map"]["obstacles"] = d["map"]["obstacles"] + [
        [
            [x0, y0],
            [x0 + 1, y0],
            [x0 + 1, y0 + 1],
            [x0 + 2, y0 + 1],
            [x0 + 2, y0 + 2],
            [x0 + 1, y0 + 2],
            [x0 + 1, y0 + 1],
            [x0, y0 + 1],
        ]
    ]
    out.append((f"{tag}_touching_self", d, "reject_or_same"))
    # every obstacle listed twice, and a smaller copy nested inside each (overlap, containment)
    d = copy.deepcopy(polys)
    d["map"]["obstacles"] = obs + obs
    out.append((f"{tag}_listed_twice", d, "same"))
    d = copy.deepcopy(polys)
    nested = []
    for o in obs:
        c0 = np.mean(np.array(o), axis=0)
        nested.append([[float(c0[0] + 0.5 * (q[0] - c0[0])), float(c0[1] + 0.5 * (q[1] - c0[1]))] for q in o][::-1])
    d["map"]["obstacles"] = obs + nested
    out.append((f"{tag}_nested", d, "same"))
    # nearly-duplicate consecutive vertices (1e-12 m apart)
    d = copy.deepcopy(polys)
    # (depending on the corner's orientation this is a genuine, if tiny, self-intersection: it may be refused)
    d["map"]["obstacles"] = [[o[0], [o[0][0] + 1e-12, o[0][1]], *o[1:]] for o in obs]
    out.append((f"{tag}_near_dup", d, "reject_or_same"))
    return out


def rng_choice(rng: random.Random, lo: float, hi: float, nd: int = 2) -> float:
    return round(rng.uniform(lo, hi), nd)


def random_vehicle(rng: random.Random) -> dict:
    wb = rng_choice(rng, 2.3, 3.2)
    return {"wheelbase": wb, "length": round(wb + rng.uniform(1.3, 2.3), 2), "width": rng_choice(rng, 1.6, 2.1)}


def gen_templates(rng: random.Random, n: int) -> list[tuple[str, str, dict, str]]:
    out = []
    kinds = ["perpendicular", "angled", "parallel"]
    for i in range(n):
        kind = kinds[i % 3]
        o: dict = {}
        if rng.random() < 0.5:
            o.update(random_vehicle(rng))
        o["resolution"] = rng.choice([0.05, 0.05, 0.1, 0.04, 0.025])
        if kind in ("perpendicular", "angled"):
            o["stall_width"] = rng_choice(rng, 2.3, 3.8)
            o["stall_depth"] = rng_choice(rng, 4.8, 6.5)
            o["aisle"] = rng_choice(rng, 4.5, 10.0)
            o["stalls"] = rng.randint(2, 12)
            o["empty"] = rng.randint(0, o["stalls"] - 1)
            o["opposite"] = rng.random() < 0.7
            o["start_offset"] = rng.choice([-1, 1]) * rng_choice(rng, 3.0, 14.0)
            o["behind"] = rng_choice(rng, 0.0, 4.0)
            o["end_margin"] = rng_choice(rng, 0.0, 3.0)
            if kind == "angled":
                o["angle"] = rng_choice(rng, 30.0, 150.0, 1)
        else:
            o["slot_length"] = rng_choice(rng, 5.5, 10.0)
            o["curb"] = rng.random() < 0.5
            o["cars_before"] = rng.randint(0, 3)
            o["cars_after"] = rng.randint(0, 3)
            o["street_width"] = rng_choice(rng, 4.0, 9.0)
            o["start_offset"] = rng_choice(rng, -2.0, 4.0)
            o["start_gap"] = rng_choice(rng, 0.3, 2.0)
        doc = new_template(kind, o)
        out.append((f"new_{kind}_{i:03d}", f"new_{kind}", doc, json.dumps(o)))
    return out


def hand_written() -> list[tuple[str, dict, str]]:
    """Hand-written YAML variants a user might write."""
    base = load_bundled("paper_reverse_parking.yaml")
    base.pop("sweep", None)
    out = []
    d = copy.deepcopy(base)
    d["map"]["obstacles"] = []
    out.append(("hw_empty_lot", d, "any"))
    d = copy.deepcopy(base)
    d["map"].pop("obstacles")
    out.append(("hw_no_obstacles_key", d, "any"))
    d = copy.deepcopy(base)
    d["goal"] = dict(d["goal"], psi=1.5708 + 2 * math.pi)
    out.append(("hw_goal_psi_plus_2pi", d, "same"))
    d = copy.deepcopy(base)
    d["goal"] = dict(d["goal"], psi=1.5708 - 2 * math.pi)
    out.append(("hw_goal_psi_minus_2pi", d, "same"))
    d = copy.deepcopy(base)
    d["start"] = dict(d["start"], psi=4 * math.pi)
    out.append(("hw_start_psi_4pi", d, "same"))
    d = copy.deepcopy(base)
    d["goal"] = dict(d["goal"], psi=math.pi / 2)
    out.append(("hw_goal_exact_half_pi", d, "any"))
    d = copy.deepcopy(base)
    d["map"]["resolution"] = 0.1
    out.append(("hw_res_0.1", d, "any"))
    d = copy.deepcopy(base)
    d["map"]["resolution"] = 0.03
    out.append(("hw_res_0.03", d, "any"))
    d = copy.deepcopy(base)
    d["map"]["resolution"] = 0.07  # bounds not a multiple of the resolution
    out.append(("hw_res_0.07", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["Q"] = [1, 5, 1]
    out.append(("hw_q_diag_list", d, "same"))
    d = copy.deepcopy(base)
    d["planner"]["steering_angles"] = [0.75, 0.35, 0.0, -0.35, -0.75]
    out.append(("hw_steering_reversed_order", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["steering_angles"] = [-0.6, -0.3, 0.0, 0.3, 0.6, -0.15, 0.15]
    out.append(("hw_steering_7", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["duration"], d["planner"]["time_step"] = 0.5, 0.05
    out.append(("hw_short_primitives", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["time_step"] = 0.25
    out.append(("hw_time_step_0.25", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["speed"] = -2.0
    out.append(("hw_speed_-2", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["speed"] = -0.3
    out.append(("hw_speed_-0.3", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["goal_tolerance"] = {"position": 0.05, "heading": 0.01}
    out.append(("hw_tight_tolerance", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["collision"] = "footprint"
    out.append(("hw_footprint", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["directions"] = "both"
    out.append(("hw_both", d, "any"))
    d = copy.deepcopy(base)
    d["planner"].update({"directions": "both", "heuristic": "reeds_shepp", "analytic_expansion": True})
    out.append(("hw_both_rs_analytic", d, "any"))
    d = copy.deepcopy(base)
    d["planner"].update({"directions": "both", "heuristic": "holonomic", "partial_branches": True})
    out.append(("hw_both_holonomic_partial", d, "any"))
    d = copy.deepcopy(base)
    d["planner"].update(
        {
            "directions": "both",
            "analytic_expansion": True,
            "search_from": "goal",
            "collision": "footprint",
            "heuristic": "max",
        }
    )
    out.append(("hw_from_goal_footprint", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["speed"] = 1.0  # forward-only into the stall (front first)
    d["goal"] = {"x": 13.65, "y": 4.0, "psi": -1.5708}
    d["start"] = {"x": 6.0, "y": 8.75, "psi": 0.0}
    out.append(("hw_forward_in", d, "any"))
    d = copy.deepcopy(base)
    d["vehicle"]["rear_overhang"] = 0.0
    out.append(("hw_rear_overhang_0", d, "any"))
    d = copy.deepcopy(base)
    d["vehicle"]["rear_overhang"] = d["vehicle"]["length"] - d["vehicle"]["wheelbase"]
    out.append(("hw_rear_overhang_max", d, "any"))
    d = copy.deepcopy(base)
    d["start"] = {"x": 22.0, "y": 8.75, "psi": math.pi}  # facing the other way: reverse-only must go away first
    out.append(("hw_start_facing_away", d, "any"))
    d = copy.deepcopy(base)
    d["start"] = dict(d["goal"])  # start == goal: already parked
    out.append(("hw_start_is_goal", d, "any"))
    d = copy.deepcopy(base)
    d["start"] = {"x": 13.65, "y": 1.5, "psi": 1.5708}  # start within tolerance of the goal
    out.append(("hw_start_within_tol", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["max_expansions"] = 5
    out.append(("hw_budget_5_expansions", d, "any"))
    d = copy.deepcopy(base)
    d["planner"]["time_limit"] = 0.001
    out.append(("hw_budget_1ms", d, "any"))
    d = copy.deepcopy(base)
    d["map"]["bounds"] = [0.0, -3.0, 30.0, 20.0]
    d["map"]["obstacles"] = d["map"]["obstacles"] + [[[0, -3], [30, -3], [30, -2.9]]]  # a sliver triangle
    out.append(("hw_sliver_triangle", d, "any"))
    return out


def _shape(kind: str, x: float, y: float, ang: float) -> list:
    """A messy obstacle centred at (x, y), its long axis at ``ang``."""
    x, y, ang = float(x), float(y), float(ang)
    c, s = math.cos(ang), math.sin(ang)
    R = lambda u, v: [float(x + c * u - s * v), float(y + s * u + c * v)]  # noqa: E731
    if kind == "sliver_2mm":
        return [R(-1.2, -0.001), R(1.2, -0.001), R(1.2, 0.001), R(-1.2, 0.001)]
    if kind == "sliver_1um":
        return [R(-1.2, -5e-7), R(1.2, -5e-7), R(1.2, 5e-7), R(-1.2, 5e-7)]
    if kind == "spike":  # a needle triangle, clockwise, closing vertex repeated
        return [R(-1.5, 0.0), R(1.5, 0.002), R(1.5, -0.002), R(-1.5, 0.0)]
    if kind == "circle_cw":
        return [R(0.25 * math.cos(-t), 0.25 * math.sin(-t)) for t in np.linspace(0, 2 * math.pi, 300, endpoint=False)]
    if kind == "star_concave":
        return [
            R(
                (0.6 if i % 2 == 0 else 0.15) * math.cos(i * math.pi / 7),
                (0.6 if i % 2 == 0 else 0.15) * math.sin(i * math.pi / 7),
            )
            for i in range(14)
        ] + [R(0.6, 0.0)]
    if kind == "c_shape":  # concave, duplicate vertices, collinear points
        pts = [
            (-0.8, -0.8),
            (0.8, -0.8),
            (0.8, -0.6),
            (-0.6, -0.6),
            (-0.6, 0.0),
            (-0.6, 0.0),
            (-0.6, 0.6),
            (0.8, 0.6),
            (0.8, 0.8),
            (0.0, 0.8),
            (-0.8, 0.8),
        ]
        return [R(u, v) for u, v in pts]
    # TPCAP-only (the importer repairs these)
    if kind == "bowtie":
        return [R(-0.6, -0.6), R(0.6, 0.6), R(0.6, -0.6), R(-0.6, 0.6)]
    if kind == "segment":
        return [R(-1.0, 0.0), R(1.0, 0.0)]
    if kind == "collinear3":
        return [R(-1.0, 0.0), R(0.2, 0.0), R(1.0, 0.0)]
    if kind == "point":
        return [R(0.0, 0.0)]
    if kind == "keyhole":  # outer square with a slit to an inner square hole (touches itself)
        return [
            R(-0.7, -0.7),
            R(0.7, -0.7),
            R(0.7, 0.7),
            R(0.0, 0.7),
            R(0.0, 0.3),
            R(0.3, 0.3),
            R(0.3, -0.3),
            R(-0.3, -0.3),
            R(-0.3, 0.3),
            R(0.0, 0.3),
            R(0.0, 0.7),
            R(-0.7, 0.7),
        ]
    raise KeyError(kind)


YAML_SHAPES = ["sliver_2mm", "sliver_1um", "spike", "circle_cw", "star_concave", "c_shape"]
CSV_SHAPES = ["bowtie", "segment", "collinear3", "point", "keyhole", "sliver_1um", "spike"]


def injected(
    base_doc: dict, base_path: np.ndarray, tag: str, shapes: list[str], rows: list[int], planners: dict[str, dict]
) -> list[tuple[str, dict]]:
    """The base lot with one messy obstacle dropped on the base path (at the rear axle of row k)."""
    out = []
    for k in rows:
        if k >= len(base_path):
            continue
        x, y, psi = base_path[k, 1:4]
        for shp in shapes:
            for pname, pl in planners.items():
                d = copy.deepcopy(base_doc)
                d["map"]["obstacles"] = list(d["map"].get("obstacles") or []) + [_shape(shp, x, y, psi + math.pi / 2)]
                d.setdefault("planner", {}).update(pl)
                out.append((f"{tag}_{shp}_row{k}_{pname}", d))
    return out


def tpcap_injected(out_dir: Path, base_path: np.ndarray, rows: list[int]) -> list[tuple[str, dict]]:
    """TPCAP case 2 with one messy CSV polygon on its path, through ``hastar import-tpcap`` (which repairs)."""
    res = []
    csv_path = TPCAP_DIR / "Case2.csv"
    if not csv_path.exists():
        return res
    vals = [float(t) for t in csv_path.read_text().replace("\n", ",").split(",") if t.strip()]
    m = int(vals[6])
    counts = [int(c) for c in vals[7 : 7 + m]]
    pts = np.array(vals[7 + m :]).reshape(-1, 2)
    polys, k0 = [], 0
    for c in counts:
        polys.append(pts[k0 : k0 + c].tolist())
        k0 += c
    src_dir = out_dir / "tpcap_csv"
    src_dir.mkdir(parents=True, exist_ok=True)
    for k in rows:
        if k >= len(base_path):
            continue
        x, y, psi = base_path[k, 1:4]
        for shp in CSV_SHAPES:
            pl = polys + [_shape(shp, x, y, psi + math.pi / 2)]
            flat = vals[:6] + [len(pl)] + [len(p) for p in pl] + [c for p in pl for q in p for c in q]
            f = src_dir / f"Case2_{shp}_row{k}.csv"
            f.write_text(",".join(repr(float(v)) for v in flat) + "\r\n")
            r = subprocess.run(
                HASTAR + ["import-tpcap", str(f)],
                capture_output=True,
                text=True,
                cwd=ROOT,
                env={**os.environ, "HASTAR_DEBUG": "1"},
            )
            name = f"inj_tpcap2_{shp}_row{k}"
            if r.returncode != 0:
                res.append((name, {"__error__": (r.returncode, r.stderr.strip())}))
                continue
            doc = yaml.safe_load(r.stdout)
            doc["planner"]["time_limit"] = 60.0
            doc["__raw_obstacles__"] = pl
            res.append((name, doc))
    return res


def tpcap_imports(out_dir: Path, shift: bool = True) -> list[tuple[str, str, dict, str]]:
    """Each TPCAP CSV imported, and shifted by 500 km and messily rewritten (CW, closed, duplicates)."""
    res = []
    if not TPCAP_DIR.exists():
        return res
    src_dir = out_dir / "tpcap_csv"
    src_dir.mkdir(parents=True, exist_ok=True)
    for n in range(1, 21):  # the bundled 1-10; 11-20 when HASTAR_TPCAP_DIR holds them
        csv_path = TPCAP_DIR / f"Case{n}.csv"
        if not csv_path.exists():
            continue
        vals = [float(t) for t in csv_path.read_text().replace("\n", ",").split(",") if t.strip()]
        m = int(vals[6])
        counts = [int(c) for c in vals[7 : 7 + m]]
        pts = np.array(vals[7 + m :]).reshape(-1, 2)
        polys, k = [], 0
        for c in counts:
            polys.append(pts[k : k + c])
            k += c
        variants = {"plain": (0.0, 0.0, polys)}
        if shift:
            # whole metres: the importer rounds the bounds out to whole metres, so only a whole-metre shift keeps
            # the grid where it was (an equivalent problem); a fractional shift moves the grid ("any")
            variants["far"] = (512345.0, 5401234.0, polys)
            variants["farfrac"] = (512345.6, 5401234.5, polys)
            # messy: clockwise, closing vertex repeated, first vertex duplicated
            messy = [np.vstack([p[::-1][:1], p[::-1], p[::-1][:1]]) for p in polys]
            variants["messy"] = (0.0, 0.0, messy)
        for vname, (dx, dy, pl) in variants.items():
            start = [vals[0] + dx, vals[1] + dy, vals[2]]
            goal = [vals[3] + dx, vals[4] + dy, vals[5]]
            flat = (
                start
                + goal
                + [len(pl)]
                + [len(p) for p in pl]
                + [c for p in pl for q in p for c in (q[0] + dx, q[1] + dy)]
            )
            f = src_dir / f"Case{n}_{vname}.csv"
            f.write_text(
                ",".join(
                    repr(float(v)) if not float(v).is_integer() or i > 6 + len(pl) else str(int(v))
                    for i, v in enumerate(flat)
                )
                + "\r\n"
            )
            args = ["import-tpcap", str(f)] + (["--tight"] if n == 7 else [])
            r = subprocess.run(
                HASTAR + args, capture_output=True, text=True, cwd=ROOT, env={**os.environ, "HASTAR_DEBUG": "1"}
            )
            if r.returncode != 0:
                res.append((f"tpcap{n}_{vname}", "tpcap", {"__error__": (r.returncode, r.stderr.strip())}, vname))
                continue
            doc = yaml.safe_load(r.stdout)
            res.append((f"tpcap{n}_{vname}", "tpcap", doc, vname))
    return res


# --------------------------------------------------------------------------- running


def run_one(name: str, category: str, doc: dict, out_dir: Path, expect: str, base: str | None) -> dict:
    rec = {"name": name, "category": category, "expect": expect, "base": base, "issues": [], "notes": []}
    if "__error__" in doc:
        code, err = doc["__error__"]
        rec["status"] = f"generator_exit_{code}"
        rec["notes"].append(err)
        if code not in (0, 1, 2) or "Traceback" in err or len(err.splitlines()) != 1:
            rec["issues"].append(f"generator: exit {code}: {err[-400:]}")
        return rec
    warn = doc.pop("__warning__", "")
    if warn:
        rec["notes"].append(warn)
    scen = out_dir / "scenarios" / f"{name}.yaml"
    scen.parent.mkdir(parents=True, exist_ok=True)
    doc = dict(doc)
    doc["name"] = name
    check_doc = doc
    doc = {k: v for k, v in doc.items() if not k.startswith("__")}
    scen.write_text(dump(doc))
    env = {**os.environ, "HASTAR_DEBUG": "1", "MPLBACKEND": "Agg"}
    t0 = time.perf_counter()
    v = subprocess.run(HASTAR + ["validate", str(scen)], capture_output=True, text=True, cwd=ROOT, env=env)
    pdir = out_dir / "plans" / name
    p = subprocess.run(
        HASTAR + ["plan", str(scen), "--no-render", "--out", str(pdir)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
    )
    rec["wall_s"] = round(time.perf_counter() - t0, 2)
    rec["validate_exit"], rec["plan_exit"] = v.returncode, p.returncode
    for label, r in (("validate", v), ("plan", p)):
        if "Traceback" in r.stderr or r.returncode not in (0, 1, 2):
            rec["issues"].append(f"{label}: exit {r.returncode}: {r.stderr.strip()[-1500:]}")
        elif r.returncode == 2:
            lines = r.stderr.strip().splitlines()
            if len(lines) != 1 or not lines[0].startswith(str(scen)):
                rec["issues"].append(
                    f"{label}: exit 2 message is not one line naming the file: {r.stderr.strip()[:400]}"
                )
    if (v.returncode == 2) != (p.returncode == 2) and "cannot be written" not in p.stderr:
        rec["issues"].append(
            f"validate exit {v.returncode} but plan exit {p.returncode}: {v.stderr.strip()[:200]} | "
            f"{p.stderr.strip()[:200]}"
        )
    if p.returncode == 2:
        rec["status"] = "invalid"
        rec["message"] = p.stderr.strip()
        return rec
    summ_path = pdir / "summary.json"
    if not summ_path.exists():
        rec["status"] = "no_summary"
        return rec
    summ = json.loads(summ_path.read_text())
    rec["status"] = summ["status"]
    rec["reason"] = summ.get("reason")
    rec["line"] = p.stdout.strip().splitlines()[0] if p.stdout.strip() else ""
    for k in ("expansions", "path_length_m", "actions", "goal_position_error", "min_clearance_m", "planning_time_s"):
        rec[k] = summ.get(k)
    if summ["status"] == "verification_failed":
        rec["issues"].append(f"verification_failed: {summ.get('reason')}")
    if summ["status"] == "success":
        with open(pdir / "path.csv") as fh:
            rows = list(csv.DictReader(fh))
        path = np.array([[float(r[c]) for c in ("t", "x", "y", "psi", "v", "delta")] for r in rows])
        chk = check_path(check_doc, path)
        rec["own_check"] = {k: v for k, v in chk.items() if k != "problems"}
        if chk["problems"]:
            rec["issues"].append("own check: " + "; ".join(chk["problems"][:6]))
        mc = chk.get("min_clearance")
        if mc is not None and summ.get("min_clearance_m") is not None and summ["min_clearance_m"] > mc + 0.006:
            # hastar's continuous minimum can never exceed a sampled one (by more than sampling slack)
            rec["issues"].append(
                f"hastar reports clearance {summ['min_clearance_m']:.4f} m but a placement here has {mc:.4f} m"
            )
        ver = subprocess.run(
            HASTAR + ["verify", str(scen), str(pdir / "path.csv")], capture_output=True, text=True, cwd=ROOT, env=env
        )
        rec["verify_exit"] = ver.returncode
        if ver.returncode != 0:
            rec["issues"].append(
                f"hastar verify exit {ver.returncode}: {ver.stdout.strip()[-300:]} {ver.stderr.strip()[-300:]}"
            )
        rec["path_rows"] = path.tolist() if len(path) <= 400 else None
    return rec


def compare(base: dict, var: dict, transform=None) -> list[str]:
    """Differences between an equivalent variant and its base: (issues, notes)."""
    issues, notes = [], []
    sb, sv = base.get("status"), var.get("status")
    if sb != sv:
        issues.append(f"status {sv} differs from base {base['name']}'s {sb}")
        return issues, notes
    if sb == "success":
        if base.get("expansions") != var.get("expansions"):
            notes.append(f"expansions {var.get('expansions')} vs base {base.get('expansions')}")
        pb, pv = base.get("path_rows"), var.get("path_rows")
        if pb is not None and pv is not None:
            pb, pv = np.array(pb), np.array(pv)
            if pb.shape != pv.shape:
                notes.append(f"path rows {len(pv)} vs base {len(pb)}")
            elif transform is not None:
                dev = float(np.abs(transform(pv) - pb)[:, 1:4].max())
                if dev > 1e-6:
                    notes.append(f"path deviates from the base's by {dev:.3g} after mapping back")
    return issues, notes


def base_path_of(doc: dict, out_dir: Path, tag: str) -> np.ndarray:
    """Plan ``doc`` once (CLI) and return its path rows, to place injected obstacles on."""
    f = out_dir / "scenarios" / f"_basepath_{tag}.yaml"
    f.parent.mkdir(parents=True, exist_ok=True)
    f.write_text(dump({**doc, "name": f"_basepath_{tag}"}))
    o = out_dir / "plans" / f"_basepath_{tag}"
    subprocess.run(HASTAR + ["plan", str(f), "--no-render", "--quiet", "--out", str(o)], cwd=ROOT, check=True)
    with open(o / "path.csv") as fh:
        rows = list(csv.DictReader(fh))
    return np.array([[float(r[c]) for c in ("t", "x", "y", "psi", "v", "delta")] for r in rows])


def build_cases(seed: int, out_dir: Path, only: set[str] | None, n_templates: int):
    """(name, category, doc, expect, base, inverse-transform) for every case."""
    rng = random.Random(seed)
    cases = []

    def want(cat: str) -> bool:
        return only is None or cat in only

    bundled = ["paper_reverse_parking.yaml", "paper_curb.yaml"] + [f"tpcap/case{n}.yaml" for n in (1, 2, 4, 5, 8, 10)]
    bases = {}
    for b in bundled:
        doc = load_bundled(b)
        doc.pop("sweep", None)
        nm = "base_" + b.replace("/", "_").replace(".yaml", "")
        bases[nm] = doc
    if any(want(c) for c in ("translated", "rotated", "messy", "base", "scaled", "messy_fp")):
        for nm, doc in bases.items():
            cases.append((nm, "base", doc, "any", None, None))
    if want("translated"):
        for nm, doc in bases.items():
            for j, (dx, dy) in enumerate(FAR if nm == "base_paper_reverse_parking" else FAR[:1]):
                inv = (lambda dx, dy: lambda p: p - np.array([0, dx, dy, 0, 0, 0]))(dx, dy)  # noqa: B023 (bound by the outer lambda)
                cases.append((f"{nm}_far{j}", "translated", translate(doc, dx, dy), "same", nm, inv))
            # small shifts that are not multiples of the resolution or the lattice: a genuinely different grid
            cases.append((f"{nm}_shift_0.013", "translated_offgrid", translate(doc, 0.013, -0.027), "any", nm, None))
    if want("rotated"):
        for nm in ("base_paper_reverse_parking", "base_paper_curb", "base_tpcap_case2", "base_tpcap_case10"):
            doc = bases[nm]
            for q in (1, 2, 3):

                def inv(p, q=q):
                    c, s = QUARTER[(-q) % 4]
                    out = p.copy()
                    out[:, 1], out[:, 2] = c * p[:, 1] - s * p[:, 2], s * p[:, 1] + c * p[:, 2]
                    out[:, 3] = p[:, 3] - q * math.pi / 2
                    return out

                cases.append((f"{nm}_rot{q * 90}", "rotated90", rotate(doc, quarter=q), "same", nm, inv))
            for ang in (0.3, -1.1, 2.5):
                cases.append((f"{nm}_rot{ang}", "rotated_any", rotate(doc, angle=ang), "any", nm, None))
            cases.append((f"{nm}_rot90_far", "rotated90", translate(rotate(doc, quarter=1), *FAR[0]), "same", nm, None))
    if want("messy"):
        for nm in ("base_paper_reverse_parking", "base_tpcap_case2"):
            for vname, d, exp in messy_docs(bases[nm], nm.replace("base_", "m_")):
                cases.append((vname, "messy", d, exp, nm, (lambda p: p)))
        # messy and far away at once
        for vname, d, exp in messy_docs(translate(bases["base_paper_reverse_parking"], *FAR[0]), "mfar_paper"):
            if exp == "same":
                cases.append(
                    (
                        vname,
                        "messy_far",
                        d,
                        exp,
                        "base_paper_reverse_parking",
                        lambda p: p - np.array([0, FAR[0][0], FAR[0][1], 0, 0, 0]),
                    )
                )
    if want("scaled"):
        for nm in ("base_paper_reverse_parking", "base_paper_curb"):
            for k in (0.25, 0.5, 2.0, 4.0):

                def inv(p, k=k):
                    out = p.copy()
                    out[:, 1:3] /= k
                    out[:, 4] /= k
                    return out

                cases.append((f"{nm}_scale{k:g}", "scaled_pow2", scale(bases[nm], k), "same", nm, inv))
            for k in (0.3, 3.0):
                cases.append((f"{nm}_scale{k:g}", "scaled_other", scale(bases[nm], k), "same", nm, None))
    if want("messy_fp"):
        for vname, d, exp in messy_docs(bases["base_paper_curb"], "mfp_curb"):
            cases.append((vname, "messy_footprint", d, exp, "base_paper_curb", (lambda p: p)))
    if want("hand"):
        for nm, d, exp in hand_written():
            cases.append(
                (
                    nm,
                    "hand",
                    d,
                    exp,
                    "base_paper_reverse_parking" if exp == "same" else None,
                    (lambda p: p) if exp == "same" else None,
                )
            )
        if "base_paper_reverse_parking" not in {c[0] for c in cases}:
            cases.insert(
                0, ("base_paper_reverse_parking", "base", bases["base_paper_reverse_parking"], "any", None, None)
            )
    if want("templates"):
        for nm, cat, d, _opts in gen_templates(rng, n_templates):
            cases.append((nm, cat, d if "__error__" in d else cap(d), "any", None, None))
            if "__error__" not in d and rng.random() < 0.5:
                cases.append(
                    (
                        nm + "_far",
                        cat + "_far",
                        cap(translate(d, *FAR[0])),
                        "same",
                        nm,
                        lambda p: p - np.array([0, FAR[0][0], FAR[0][1], 0, 0, 0]),
                    )
                )
    if want("inject"):
        paper = bases["base_paper_reverse_parking"]
        ppath = base_path_of(paper, out_dir, "paper")
        planners = {
            "paper": {"max_expansions": 30000},
            "both": {"directions": "both", "max_expansions": 30000},
            "footprint_both": {
                "collision": "footprint",
                "directions": "both",
                "max_expansions": 30000,
                "time_limit": 20.0,
            },
        }
        for nm, d in injected(paper, ppath, "inj_paper", YAML_SHAPES, [30, 60, 90], planners):
            cases.append((nm, "inject_yaml", d, "any", None, None))
        far = translate(paper, *FAR[0])
        fpath = ppath.copy()
        fpath[:, 1] += FAR[0][0]
        fpath[:, 2] += FAR[0][1]
        for nm, d in injected(far, fpath, "inj_far_paper", YAML_SHAPES, [60], {"both": planners["both"]}):
            cases.append((nm, "inject_yaml_far", d, "any", None, None))
        t2 = load_bundled("tpcap/case2.yaml")
        t2path = base_path_of(t2, out_dir, "tpcap2")
        for nm, d in tpcap_injected(out_dir, t2path, [40, 100, 160]):
            cases.append((nm, "inject_tpcap", d, "any", None, None))
    if want("tpcap"):
        imp = tpcap_imports(out_dir)
        for nm, _cat, d, vname in imp:
            if "__error__" not in d:
                d["planner"]["time_limit"] = 60.0
            base = None if vname == "plain" else nm.rsplit("_", 1)[0] + "_plain"
            inv = None
            if vname == "far":
                inv = lambda p: p - np.array([0, 512345.0, 5401234.0, 0, 0, 0])  # noqa: E731
            elif vname == "messy":
                inv = lambda p: p  # noqa: E731
            cases.append((nm, "tpcap_" + vname, d, "any" if vname in ("plain", "farfrac") else "same", base, inv))
    return cases


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=Path("/tmp/hastar-stress"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--templates", type=int, default=60, help="number of `hastar new` lots")
    ap.add_argument(
        "--only",
        default=None,
        help="comma list of: base, translated, rotated, messy, messy_fp, scaled, hand, templates, tpcap, inject",
    )
    ap.add_argument("--list", action="store_true")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    only = set(args.only.split(",")) if args.only else None
    cases = build_cases(args.seed, args.out, only, args.templates)
    if args.list:
        for c in cases:
            print(c[1], c[0], c[3], c[4] or "")
        return 0
    results: dict[str, dict] = {}
    t_all = time.perf_counter()
    for k, (nm, cat, doc, exp, base, inv) in enumerate(cases):
        rec = run_one(nm, cat, doc, args.out, exp, base)
        if base is not None and base in results and exp == "same":
            iss, notes = compare(results[base], rec, inv)
            rec["issues"] += iss
            rec["notes"] += notes
        if exp == "reject_or_same" and rec.get("status") not in ("invalid",) and base in results:
            iss, notes = compare(results[base], rec, None)
            rec["issues"] += iss
            rec["notes"] += notes
        results[nm] = rec
        flag = "  ISSUE" if rec["issues"] else ""
        print(
            f"[{k + 1}/{len(cases)}] {cat:22s} {nm:45s} {rec.get('status', '?'):20s} "
            f"{rec.get('expansions', '')!s:>7s} {rec.get('wall_s', '')!s:>6s}s{flag}",
            flush=True,
        )
        for i in rec["issues"]:
            print("      ISSUE:", i[:600], flush=True)
    for r in results.values():
        r.pop("path_rows", None)
    (args.out / "results.json").write_text(json.dumps(list(results.values()), indent=1))
    # table
    cats: dict[str, dict[str, int]] = {}
    for r in results.values():
        c = cats.setdefault(r["category"], {})
        c[r.get("status", "?")] = c.get(r.get("status", "?"), 0) + 1
        c["issues"] = c.get("issues", 0) + (1 if r["issues"] else 0)
    print(f"\n{len(results)} scenarios in {time.perf_counter() - t_all:.0f} s")
    for cat, c in sorted(cats.items()):
        print(f"  {cat:22s} " + ", ".join(f"{k} {v}" for k, v in sorted(c.items())))
    n_issues = sum(1 for r in results.values() if r["issues"])
    print(f"scenarios with issues: {n_issues}")
    return 1 if n_issues else 0


if __name__ == "__main__":
    sys.exit(main())

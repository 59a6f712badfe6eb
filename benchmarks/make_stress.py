"""Write the stress set ``scenarios/stress/*.yaml``: lots of the kinds issue 13 describes.

    python benchmarks/make_stress.py [--out scenarios/stress] [--check]

Four kinds, each at several sizes and seeds (nothing is tuned to one file; the numbers below are
the only knobs and apply to the whole kind):

* ``maze_*`` -- 60 x 60 m perfect mazes (randomised depth-first search over square cells of 6,
  7.5, 10, 12 or 15 m; 0.3 m walls) with a few walls knocked out on some, so there are loops as
  well as dead ends; start in a corner cell (``_turn``: facing away from the route), goal in the
  cell whose route from it is closest to 100 m.
* ``costmap_*`` -- 24, 30 and 36 m square lots drawn like an occupancy-grid costmap: obstacles are
  unions of 0.5 m cells (random blobs, one wall across the middle); the goal is behind that wall,
  reached through a gap at one end (6.5 m, or 4 m with denser clutter).
* ``parallel_*`` -- a 6 m parallel slot between parked cars along a curb (1.31 m longer than the
  car), entered from the far side of the road: the car starts in the opposite lane, ahead of or
  behind the slot; road 5-8 m between the parked rows.
* ``perp_*`` -- Apollo-style perpendicular slots (2.5-2.9 m wide, 5.3-5.5 m deep) off a narrow
  driveway (5.0-6.5 m, wall on the far side); neighbouring slots hold parked cars, the goal is
  reversed into the empty one.

The vehicle is TPCAP's car (what ``hastar import-tpcap`` writes: wheelbase 2.8 m, length 4.689 m,
width 1.942 m, rear overhang 0.929 m, steering up to 0.75 rad), and the planner block is the
forward-and-reverse, footprint-checked configuration that ``hastar import-tpcap`` writes (the README's
"Beyond the paper" keys: ``collision: footprint``, ``directions: both``, ``heuristic: max``,
``analytic_expansion``), with a 60 s time limit. Every lot is solvable: OMPL's RRTConnect solves
each (``benchmarks/compare.py``; ``benchmarks/README.md``), and the
start and goal pass ``hastar validate`` (``--check`` runs it on every file written).

Pure function of the constants and seeds below: running it again rewrites identical files.
"""

from __future__ import annotations

import argparse
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
from hastar_entry import hastar_command

from hastar_cli.scenario.tpcap import TPCAP_PLANNER, TPCAP_VEHICLE

#: TPCAP's car and the planner block ``hastar import-tpcap`` writes (no --tight), with a 60 s time limit.
VEHICLE = dict(TPCAP_VEHICLE)
REAR, LENGTH, WIDTH = VEHICLE["rear_overhang"], VEHICLE["length"], VEHICLE["width"]
PLANNER = {**TPCAP_PLANNER, "time_limit": 60.0}


# ----------------------------------------------------------------------------- writing


def _num(v: float) -> str:
    v = round(float(v), 6)
    if v == 0:
        v = 0.0
    return repr(v)


def _yaml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, float):
        return _num(v)
    if isinstance(v, str):
        return v
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_yaml_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_yaml_value(x) for x in v) + "]"
    raise TypeError(type(v))


def _wrap(a: float) -> float:
    """Heading in (-pi, pi]."""
    a = math.atan2(math.sin(a), math.cos(a))
    return a


def write_scenario(
    path: Path, name: str, comment: str, bounds, resolution: float, obstacles: list, start, goal
) -> None:
    """obstacles: list of ("rect", (cx, cy), (length, width), heading) or ("poly", [(x, y), ...])."""
    lines = [f"# {line}".rstrip() for line in comment.strip().splitlines()]
    lines.append("# Written by benchmarks/make_stress.py; regenerate rather than edit.")
    lines.append(f"name: {name}")
    lines.append("map:")
    lines.append(f"  bounds: {_yaml_value([float(b) for b in bounds])}")
    lines.append(f"  resolution: {_num(resolution)}")
    lines.append("  obstacles:")
    for ob in obstacles:
        if ob[0] == "rect":
            _, c, size, heading = ob
            lines.append(
                f"  - {{center: [{_num(c[0])}, {_num(c[1])}], size: [{_num(size[0])}, {_num(size[1])}], "
                f"heading: {_num(heading)}}}"
            )
        else:
            pts = ", ".join(f"[{_num(x)}, {_num(y)}]" for x, y in ob[1])
            lines.append(f"  - [{pts}]")
    if not obstacles:
        lines[-1] = "  obstacles: []"
    lines.append(f"vehicle: {_yaml_value(VEHICLE)}")
    lines.append("planner:")
    for k, v in PLANNER.items():
        lines.append(f"  {k}: {_yaml_value(v)}")
    start = (start[0], start[1], _wrap(start[2]))
    goal = (goal[0], goal[1], _wrap(goal[2]))
    lines.append(f"start: {{x: {_num(start[0])}, y: {_num(start[1])}, psi: {_num(start[2])}}}")
    lines.append(f"goal: {{x: {_num(goal[0])}, y: {_num(goal[1])}, psi: {_num(goal[2])}}}")
    path.write_text("\n".join(lines) + "\n")


# ----------------------------------------------------------------------------- mazes


def maze(seed: int, cell: float, size: float = 60.0, wall: float = 0.3, knock: int = 0, turn_around: bool = False):
    """A perfect maze of ``size / cell`` square cells (DFS), minus ``knock`` extra walls.

    ``turn_around``: the start faces away from the route (into a wall or a dead end), so the car
    must turn in a corridor first.
    """
    rng = np.random.default_rng(seed)
    n = int(round(size / cell))
    # walls: east[i][j] between (i, j) and (i+1, j); north[i][j] between (i, j) and (i, j+1)
    east = np.ones((n - 1, n), bool)
    north = np.ones((n, n - 1), bool)
    seen = np.zeros((n, n), bool)
    stack = [(0, 0)]
    seen[0, 0] = True
    while stack:
        i, j = stack[-1]
        nbrs = [
            (a, b)
            for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1))
            if 0 <= a < n and 0 <= b < n and not seen[a, b]
        ]
        if not nbrs:
            stack.pop()
            continue
        a, b = nbrs[rng.integers(len(nbrs))]
        if a != i:
            east[min(a, i), j] = False
        else:
            north[i, min(b, j)] = False
        seen[a, b] = True
        stack.append((a, b))
    for _ in range(knock):  # loops: remove random interior walls
        if rng.random() < 0.5:
            idx = np.argwhere(east)
            i, j = idx[rng.integers(len(idx))]
            east[i, j] = False
        else:
            idx = np.argwhere(north)
            i, j = idx[rng.integers(len(idx))]
            north[i, j] = False

    def open_nbrs(i, j):
        out = []
        if i + 1 < n and not east[i, j]:
            out.append((i + 1, j))
        if i > 0 and not east[i - 1, j]:
            out.append((i - 1, j))
        if j + 1 < n and not north[i, j]:
            out.append((i, j + 1))
        if j > 0 and not north[i, j - 1]:
            out.append((i, j - 1))
        return out

    # BFS route lengths (cells) from the start cell
    dist = {(0, 0): 0}
    parent = {(0, 0): None}
    queue = [(0, 0)]
    for c in queue:
        for d in open_nbrs(*c):
            if d not in dist:
                dist[d] = dist[c] + 1
                parent[d] = c
                queue.append(d)
    want = 100.0 / cell
    goal_cell = min(dist, key=lambda c: (abs(dist[c] - want), c))
    route = [goal_cell]
    while parent[route[-1]] is not None:
        route.append(parent[route[-1]])
    route.reverse()
    obstacles = []
    t = wall
    # outer walls drawn inside the bounds
    obstacles += [
        ("rect", (size / 2, t / 2), (size, t), 0.0),
        ("rect", (size / 2, size - t / 2), (size, t), 0.0),
        ("rect", (t / 2, size / 2), (size - 2 * t, t), math.pi / 2),
        ("rect", (size - t / 2, size / 2), (size - 2 * t, t), math.pi / 2),
    ]
    for i in range(n - 1):
        for j in range(n):
            if east[i, j]:
                obstacles.append(("rect", ((i + 1) * cell, (j + 0.5) * cell), (cell + t, t), math.pi / 2))
    for i in range(n):
        for j in range(n - 1):
            if north[i, j]:
                obstacles.append(("rect", ((i + 0.5) * cell, (j + 1) * cell), (cell + t, t), 0.0))

    def heading(a, b):
        return math.atan2(b[1] - a[1], b[0] - a[0])

    # start: centre of cell (0, 0), facing the first cell of the route; rear axle set back so the
    # body is centred in the cell.  goal: centre of the goal cell, facing the way the route arrives.
    mid = LENGTH / 2 - REAR
    h0 = heading(route[0], route[1]) + (math.pi if turn_around else 0.0)
    h1 = heading(route[-2], route[-1])
    sx = (route[0][0] + 0.5) * cell - mid * math.cos(h0)
    sy = (route[0][1] + 0.5) * cell - mid * math.sin(h0)
    gx = (route[-1][0] + 0.5) * cell - mid * math.cos(h1)
    gy = (route[-1][1] + 0.5) * cell - mid * math.sin(h1)
    info = f"{n} x {n} cells of {cell:g} m, {knock} extra openings; route {len(route) - 1} cells (~{(len(route) - 1) * cell:.0f} m centre to centre)"
    return [0.0, 0.0, size, size], obstacles, (sx, sy, h0), (gx, gy, h1), info


# ----------------------------------------------------------------------------- costmap lots


def _cells_polygon(cells: set[tuple[int, int]], res: float) -> list[list[tuple[float, float]]]:
    """Exterior rings (holes filled) of the union of grid cells: a costmap's obstacle outline."""
    import shapely

    boxes = [shapely.box(i * res, j * res, (i + 1) * res, (j + 1) * res) for i, j in sorted(cells)]
    u = shapely.union_all(boxes)
    u = shapely.simplify(u, 0.0)  # merge collinear vertices, shape unchanged
    geoms = list(u.geoms) if hasattr(u, "geoms") else [u]
    return [[(float(x), float(y)) for x, y in g.exterior.coords[:-1]] for g in geoms]


def costmap(seed: int, size: float, density: float = 0.12, cell: float = 0.5, gap: float = 6.5):
    """A square costmap-like lot: random 0.5 m-cell blobs and a wall across the middle with a gap.

    The start faces along the wall in the lower half; the goal is right behind the wall (upper half).
    Blobs keep clear of disks around the start, the goal and the gap, so the lot stays solvable.
    """
    rng = np.random.default_rng(seed)
    n = int(round(size / cell))
    wall_j = n // 2
    gap_cells = int(round(gap / cell))
    gap_left = bool(rng.integers(2))
    near = np.zeros((n, n), bool)  # cells within 6 cells (Chebyshev) of the wall or a blob
    wall = set()
    for i in range(n):
        inside_gap = i < gap_cells if gap_left else i >= n - gap_cells
        if not inside_gap:
            wall.add((i, wall_j))

    def mark(cells):
        for a, b in cells:
            near[max(a - 6, 0) : a + 7, max(b - 6, 0) : b + 7] = True

    mark(wall)
    # start and goal: on opposite sides of the wall, away from the gap
    far = size * (0.72 if gap_left else 0.28)
    wall_y = (wall_j + 0.5) * cell
    heading = math.pi if gap_left else 0.0  # start drives towards the gap
    sx = far - (LENGTH / 2 - REAR) * math.cos(heading)
    sy = wall_y - 4.0 - rng.uniform(0.0, size * 0.1)
    gpsi = heading + math.pi  # goal: come back along the other side of the wall
    gx = far - (LENGTH / 2 - REAR) * math.cos(gpsi)
    gy = wall_y + 3.5 + rng.uniform(0.0, size * 0.1)
    gap_x = (gap_cells * cell / 2) if gap_left else size - gap_cells * cell / 2
    keep = [((sx, sy), 5.0), ((gx, gy), 5.0), ((gap_x, wall_y), 6.0)]

    def clear(x, y):
        return all(math.hypot(x - cx, y - cy) > r for (cx, cy), r in keep)

    blobs = []
    n_blobs = int(density * size * size / 4.0)  # attempts are capped: the spacing rule decides
    tries = 0
    while len(blobs) < n_blobs and tries < 50 * n_blobs:
        tries += 1
        i, j = int(rng.integers(1, n - 1)), int(rng.integers(1, n - 1))
        blob = {(i, j)}
        for _ in range(int(rng.integers(3, 30))):  # random walk of cells
            ci, cj = sorted(blob)[int(rng.integers(len(blob)))]
            di, dj = ((1, 0), (-1, 0), (0, 1), (0, -1))[int(rng.integers(4))]
            blob.add((min(max(ci + di, 1), n - 2), min(max(cj + dj, 1), n - 2)))
        pts = [((a + 0.5) * cell, (b + 0.5) * cell) for a, b in blob]
        if not all(clear(x, y) for x, y in pts):
            continue
        # no blob within 3 m of the wall or another blob: corridors wide enough for the car
        if any(near[a, b] for a, b in blob):
            continue
        mark(blob)
        blobs.append(blob)
    obstacles = [("poly", ring) for ring in _cells_polygon(wall, cell)]
    for blob in blobs:
        obstacles += [("poly", ring) for ring in _cells_polygon(blob, cell)]
    info = f"{size:g} m square, {len(blobs)} blobs of 0.5 m cells, wall at y = {wall_y:g} m with a {gap:g} m gap on the {'left' if gap_left else 'right'}"
    return [0.0, 0.0, size, size], obstacles, (sx, sy, heading), (gx, gy, gpsi), info


# ----------------------------------------------------------------------------- parallel slots


def parallel(seed: int, road: float, slot: float = 6.0, before: bool = True):
    """Parked cars along a curb (y = 0), one slot of length ``slot``; start in the far lane."""
    rng = np.random.default_rng(seed)
    curb = 0.25
    car_l, car_w = 4.6, 1.9
    y_car = curb + 0.2 + car_w / 2
    x0 = 12.0
    obstacles = []
    xs = []  # parked cars' rear bumpers, near row
    x = 1.0
    while x < x0 - car_l - 0.6:
        xs.append(x)
        x += car_l + rng.uniform(0.8, 1.4)
    # the cars bounding the slot: one ending at x0, the next starting at x0 + slot
    xs.append(x0 - car_l)
    x = x0 + slot
    length = x0 + slot + 16.0
    while x + car_l < length - 1.0:
        xs.append(x)
        x += car_l + rng.uniform(0.8, 1.4)
    for xr in xs:
        dy = 0.0 if xr in (x0 - car_l, x0 + slot) else rng.uniform(-0.1, 0.1)
        obstacles.append(("rect", (xr + car_l / 2, y_car + dy), (car_l, car_w), float(rng.uniform(-0.02, 0.02))))
    # far row: parked cars along the opposite curb, leaving the road between them
    y_far_inner = y_car + car_w / 2 + road
    top = y_far_inner + car_w + 0.2 + curb
    x = rng.uniform(0.5, 2.0)
    while x + car_l < length - 0.5:
        if rng.random() < 0.75:
            obstacles.append(("rect", (x + car_l / 2, y_far_inner + car_w / 2), (car_l, car_w), 0.0))
        x += car_l + rng.uniform(1.0, 2.5)
    obstacles.append(("rect", (length / 2, curb / 2), (length, curb), 0.0))
    obstacles.append(("rect", (length / 2, top - curb / 2), (length, curb), 0.0))
    # goal: centred in the slot, heading +x (the near lane's direction)
    gx = x0 + (slot - LENGTH) / 2 + REAR
    gy = curb + 0.3 + WIDTH / 2
    # start: in the far lane (1.3 m off the far row), ahead of or behind the slot
    sy = y_far_inner - 1.3 - WIDTH / 2
    if before:
        sx, spsi = x0 - 8.0, 0.0
    else:
        sx, spsi = x0 + slot + 8.0, math.pi  # driving towards -x in the far lane
    info = f"{slot:g} m slot, road {road:g} m between the parked rows, start {'behind' if before else 'ahead of'} the slot in the far lane"
    return [0.0, 0.0, length, top], obstacles, (sx, sy, spsi), (gx, gy, 0.0), info


# ----------------------------------------------------------------------------- perpendicular slots


def perpendicular(seed: int, driveway: float, slot_w: float, depth: float, n_slots: int = 9):
    """A row of perpendicular slots (y < 0) off a driveway (0 < y < driveway) with a wall beyond."""
    rng = np.random.default_rng(seed)
    car_l, car_w = 4.6, 1.9
    target = n_slots // 2 + int(rng.integers(-1, 2))
    x_left = 2.0
    width = x_left * 2 + n_slots * slot_w
    obstacles = []
    for k in range(n_slots):
        if k == target or rng.random() < 0.15:  # the target, and a few other empty slots
            continue
        cx = x_left + (k + 0.5) * slot_w + rng.uniform(-0.15, 0.15)
        cy = -depth + 0.25 + car_l / 2 + rng.uniform(0.0, 0.3)
        obstacles.append(("rect", (cx, cy), (car_l, car_w), math.pi / 2 + rng.uniform(-0.03, 0.03)))
    back = 0.3
    obstacles.append(("rect", (width / 2, -depth - back / 2), (width, back), 0.0))  # curb behind the slots
    # the lot's short ends beside the row: walls, so the slots are a row off the driveway
    obstacles.append(("rect", (x_left / 2, -depth / 2), (x_left, depth), 0.0))
    obstacles.append(("rect", (width - x_left / 2, -depth / 2), (x_left, depth), 0.0))
    wall = 0.3
    obstacles.append(("rect", (width / 2, driveway + wall / 2), (width, wall), 0.0))
    gx = x_left + (target + 0.5) * slot_w
    gy = -depth + 0.3 + REAR
    goal = (gx, gy, math.pi / 2)  # reversed in: nose towards the driveway
    start = (x_left + 1.0 + REAR, driveway / 2 + rng.uniform(-0.3, 0.3), 0.0)
    info = f"{n_slots} slots {slot_w:g} x {depth:g} m off a {driveway:g} m driveway, target slot {target}"
    return [0.0, -depth - back, width, driveway + wall], obstacles, start, goal, info


# ----------------------------------------------------------------------------- the set

#: (file stem, generator, keyword arguments, resolution): the whole stress set.
SET = [
    ("maze_c10_s1", maze, {"seed": 1, "cell": 10.0}, 0.1),
    ("maze_c12_s2", maze, {"seed": 2, "cell": 12.0}, 0.1),
    ("maze_c15_s3", maze, {"seed": 3, "cell": 15.0}, 0.1),
    ("maze_c12_s4_loops", maze, {"seed": 4, "cell": 12.0, "knock": 4}, 0.1),
    ("maze_c6_s5_turn", maze, {"seed": 5, "cell": 6.0, "turn_around": True}, 0.1),
    ("maze_c7p5_s6_turn", maze, {"seed": 6, "cell": 7.5, "knock": 6, "turn_around": True}, 0.1),
    ("costmap_24_s1", costmap, {"seed": 1, "size": 24.0}, 0.05),
    ("costmap_30_s2", costmap, {"seed": 2, "size": 30.0}, 0.05),
    ("costmap_30_s3", costmap, {"seed": 3, "size": 30.0}, 0.05),
    ("costmap_36_s4", costmap, {"seed": 4, "size": 36.0}, 0.05),
    ("costmap_30_s5_gap4", costmap, {"seed": 5, "size": 30.0, "gap": 4.0}, 0.05),
    ("costmap_36_s6_gap4", costmap, {"seed": 6, "size": 36.0, "gap": 4.0, "density": 0.2}, 0.05),
    ("parallel_r6_s1", parallel, {"seed": 1, "road": 6.0, "before": True}, 0.05),
    ("parallel_r7_s2", parallel, {"seed": 2, "road": 7.0, "before": False}, 0.05),
    ("parallel_r8_s3", parallel, {"seed": 3, "road": 8.0, "before": True}, 0.05),
    ("parallel_r6_s4", parallel, {"seed": 4, "road": 6.5, "before": False}, 0.05),
    ("parallel_r5_s5", parallel, {"seed": 5, "road": 5.0, "before": False}, 0.05),
    ("parallel_r5_s6", parallel, {"seed": 6, "road": 5.0, "before": True}, 0.05),
    ("perp_d55_s1", perpendicular, {"seed": 1, "driveway": 5.5, "slot_w": 2.9, "depth": 5.5}, 0.05),
    ("perp_d60_s2", perpendicular, {"seed": 2, "driveway": 6.0, "slot_w": 2.7, "depth": 5.3}, 0.05),
    ("perp_d65_s3", perpendicular, {"seed": 3, "driveway": 6.5, "slot_w": 2.6, "depth": 5.4}, 0.05),
    ("perp_d60_s4", perpendicular, {"seed": 4, "driveway": 6.0, "slot_w": 2.8, "depth": 5.5}, 0.05),
    ("perp_d50_s5", perpendicular, {"seed": 5, "driveway": 5.0, "slot_w": 2.6, "depth": 5.3}, 0.05),
    ("perp_d50_s6", perpendicular, {"seed": 6, "driveway": 5.0, "slot_w": 2.5, "depth": 5.5}, 0.05),
]


def generate(out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for stem, fn, kw, res in SET:
        bounds, obstacles, start, goal, info = fn(**kw)
        args = ", ".join(f"{k}={v}" for k, v in kw.items())
        comment = (
            f"Stress lot (issue 13): {fn.__name__}({args}).\n{info}.\n"
            "Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s)."
        )
        path = out / f"{stem}.yaml"
        write_scenario(path, f"stress_{stem}", comment, bounds, res, obstacles, start, goal)
        written.append(path)
    return written


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "scenarios" / "stress")
    ap.add_argument("--check", action="store_true", help="run `hastar validate` on every file written")
    a = ap.parse_args(argv)
    paths = generate(a.out)
    bad = 0
    for p in paths:
        if a.check:
            r = subprocess.run(hastar_command("validate", str(p)), capture_output=True, text=True)
            if r.returncode != 0:
                bad += 1
                print(f"INVALID {p}: {(r.stderr or r.stdout).strip().splitlines()[-1:]}")
                continue
        print(f"wrote {p} ({p.stat().st_size} bytes)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

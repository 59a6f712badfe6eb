"""Make the bundled grid maps of ``scenarios/maps/`` (run from the repository root):

    python scenarios/maps/make_maps.py

* ``paper_lot.pgm`` + ``paper_lot.yaml``: the paper lot (``scenarios/paper_reverse_parking.yaml``)
  rasterized at 0.05 m: a pixel is black (occupied) when its square meets the inside of an obstacle
  polygon, so the occupied squares cover every polygon; everything else is white (free).
* ``slam_lot.png`` + ``slam_lot.yaml``: an irregular lot the way a SLAM run leaves it: walls that wander
  and break up, parked cars as ragged blobs, clutter (posts, bins, sensor speckle), unknown (gray 205)
  regions behind the walls and in shadows; one stall free.  Drawn from a fixed seed, so the files
  are the same on every run.

Pure numpy + shapely + Pillow; writes only those four files, beside this script.

    python scenarios/maps/make_maps.py --big DIR

writes the scale benchmark of the README ("Grid maps"): a 200 x 200 m lot at 0.05 m (4000 x 4000 cells,
a 16 MB PGM, not bundled) with its map file and a scenario reversing 40 m into a free stall.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
RES = 0.05
FREE_PX, OCC_PX, UNKNOWN_PX = 254, 0, 205  # what map_saver writes


def covering_pixels(polygons, bounds, res):
    """Occupied mask (rows, cols), row 0 at the bottom: cells whose square meets a polygon's interior."""
    import shapely

    xmin, ymin, xmax, ymax = bounds
    nx, ny = round((xmax - xmin) / res), round((ymax - ymin) / res)
    occ = np.zeros((ny, nx), dtype=bool)
    for poly in polygons:
        p = shapely.Polygon(poly)
        lo, hi = np.min(poly, axis=0), np.max(poly, axis=0)
        c0, c1 = max(0, math.floor((lo[0] - xmin) / res) - 1), min(nx, math.ceil((hi[0] - xmin) / res) + 1)
        r0, r1 = max(0, math.floor((lo[1] - ymin) / res) - 1), min(ny, math.ceil((hi[1] - ymin) / res) + 1)
        cc, rr = np.meshgrid(np.arange(c0, c1), np.arange(r0, r1))
        boxes = shapely.box(xmin + cc * res, ymin + rr * res, xmin + (cc + 1) * res, ymin + (rr + 1) * res)
        hit = shapely.area(shapely.intersection(boxes, p)) > 0.0
        occ[rr[hit], cc[hit]] = True
    return occ


def write_pgm(path: Path, rows_top_first: np.ndarray) -> None:
    h, w = rows_top_first.shape
    path.write_bytes(
        b"P5\n# hastar scenarios/maps/make_maps.py\n%d %d\n255\n" % (w, h)
        + np.ascontiguousarray(rows_top_first, dtype=np.uint8).tobytes()
    )


def ros_yaml(image: str, origin, note: str, free_thresh=0.25) -> str:
    return (
        f"# {note}\n"
        f"image: {image}\nmode: trinary\nresolution: {RES}\n"
        f"origin: [{origin[0]}, {origin[1]}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: {free_thresh}\n"
    )


def paper_lot() -> None:
    import sys

    sys.path.insert(0, str(HERE.parents[1]))
    from hastar_cli.scenario.loader import load_scenario

    sc = load_scenario(HERE.parent / "paper_reverse_parking.yaml")
    bounds = sc.map.bounds
    occ = covering_pixels(sc.map.polygons(), bounds, RES)
    img = np.where(occ, OCC_PX, FREE_PX).astype(np.uint8)[::-1]  # first image row = the top
    write_pgm(HERE / "paper_lot.pgm", img)
    (HERE / "paper_lot.yaml").write_text(
        ros_yaml(
            "paper_lot.pgm",
            bounds[:2],
            "The paper lot (scenarios/paper_reverse_parking.yaml) rasterized at 0.05 m by make_maps.py",
        )
    )


def slam_lot() -> None:
    from PIL import Image

    rng = np.random.default_rng(20261217)
    W, H = 36.0, 20.0
    nx, ny = round(W / RES), round(H / RES)
    y, x = (np.mgrid[0:ny, 0:nx] + 0.5) * RES  # row 0 at the bottom while drawing
    img = np.full((ny, nx), FREE_PX, dtype=np.uint8)

    def wobble(n, amp, smooth):
        w = np.cumsum(rng.normal(0, amp, n))
        k = np.ones(smooth) / smooth
        return np.convolve(w - np.linspace(w[0], w[-1], n), k, mode="same")

    # Outer walls (about 0.15 m thick, wandering by a few cm), unknown beyond them.
    yb = 0.6 + wobble(nx, 0.004, 25)[None, :]
    yt = H - 0.7 + wobble(nx, 0.004, 25)[None, :]
    xl = 0.5 + wobble(ny, 0.004, 25)[:, None]
    xr = W - 0.6 + wobble(ny, 0.004, 25)[:, None]
    outside = (y < yb) | (y > yt) | (x < xl) | (x > xr)
    wall = (
        ((y >= yb) & (y < yb + 0.15))
        | ((y <= yt) & (y > yt - 0.15))
        | ((x >= xl) & (x < xl + 0.15))
        | ((x <= xr) & (x > xr - 0.15))
    ) & ~outside
    img[outside] = UNKNOWN_PX
    img[wall] = OCC_PX
    # A gap in the top wall seen through: a wedge of unknown behind it.
    gap = (x > 20.0) & (x < 22.5) & (y > yt - 0.2)
    img[gap & ~outside] = FREE_PX
    # Two rows of stalls (2.7 m wide), cars as ragged blobs; one stall free in the bottom row.
    stall_w, car_l, car_w = 2.7, 4.7, 1.85
    free_stall = 6
    for row_y, facing in ((0.75 + 0.15 + 0.3, 1), (H - 0.7 - 0.15 - 0.3, -1)):
        for k in range(12):
            cx = 1.6 + stall_w / 2 + k * stall_w
            if facing == 1 and k == free_stall:
                continue
            if rng.random() < 0.12 and facing == -1:
                continue  # an empty stall across the driveway too
            cy = row_y + facing * car_l / 2 + rng.normal(0, 0.08)
            ang = math.pi / 2 + rng.normal(0, 0.03)
            ox, oy = cx + rng.normal(0, 0.1), cy
            u = (x - ox) * math.cos(ang) + (y - oy) * math.sin(ang)
            v = -(x - ox) * math.sin(ang) + (y - oy) * math.cos(ang)
            body = (np.abs(u) <= car_l / 2) & (np.abs(v) <= car_w / 2)
            # A lidar sees the outline: occupied rim, unknown inside.
            rim = body & ~((np.abs(u) <= car_l / 2 - 0.12) & (np.abs(v) <= car_w / 2 - 0.12))
            img[body] = UNKNOWN_PX
            img[rim] = OCC_PX
    # Stall separators: short painted-over kerbs (thin posts at the stall corners).
    for k in range(13):
        px = 1.6 + k * stall_w
        for py in (1.15, H - 1.25):
            img[(np.abs(x - px) < 0.1) & (np.abs(y - py) < 0.1)] = OCC_PX
    # Clutter in the driveway's margins: a pillar, bins, a kerb stone.
    for ox, oy, r in ((9.4, 10.0, 0.35), (27.0, 10.3, 0.3)):
        img[(x - ox) ** 2 + (y - oy) ** 2 <= r * r] = OCC_PX
    img[(np.abs(x - 33.2) < 0.6) & (np.abs(y - 12.6) < 0.25)] = OCC_PX
    # Sensor speckle: stray occupied and unknown pixels along the surfaces the lidar saw (within 0.25 m of
    # a wall or car), and a few unknown shadows beside the cars.
    occ = img == OCC_PX
    near = np.zeros_like(occ)
    k = round(0.25 / RES)
    for dy in range(-k, k + 1):
        for dx in range(-k, k + 1):
            near |= np.roll(np.roll(occ, dy, axis=0), dx, axis=1)
    near &= (img == FREE_PX) & ~outside
    r = rng.random((ny, nx))
    img[near & (r < 0.02)] = OCC_PX
    img[near & (r > 0.97)] = UNKNOWN_PX
    Image.fromarray(img[::-1]).save(HERE / "slam_lot.png", optimize=True)
    (HERE / "slam_lot.yaml").write_text(
        ros_yaml(
            "slam_lot.png",
            (0.0, 0.0),
            "A SLAM-like lot (noise, clutter, unknown regions) drawn by make_maps.py from a fixed seed",
            0.196,
        )
    )


BIG_SCENARIO = """# A 200 x 200 m lot as a 4000 x 4000 cell map_server map (make_maps.py --big): rows of stalls every
# 20 m, about one stall in ten free, sensor speckle along the cars.  Reverse 40 m down a driveway into a
# free stall (the README's scale benchmark).
name: big_lot_map
map:
  ros_map: big_lot.yaml
start: {x: 100.0, y: 51.0, psi: 0.0}
goal: {x: 59.7, y: 43.4, psi: 1.5708}
"""


def big_lot(out: Path) -> None:
    """The scale benchmark's map (16 MB, not bundled): big_lot.pgm + big_lot.yaml + big_lot_map.yaml in ``out``."""
    rng = np.random.default_rng(4000)
    n = 4000
    occ = np.zeros((n, n), dtype=bool)  # row 0 at the bottom
    for r0 in np.arange(2.0, 196.0, 20.0):
        for side, y0 in ((0, r0), (1, r0 + 13.0)):
            for k in range(70):
                cx = 3.0 + k * 2.7
                goal_stall = r0 == 42.0 and side == 0 and k == 21
                if goal_stall or rng.random() < 0.1:
                    continue
                c0, c1 = round((cx - 0.95) / RES), round((cx + 0.95) / RES)
                j0, j1 = round((y0 + rng.normal(0, 0.05)) / RES), round((y0 + 4.8) / RES)
                occ[j0:j1, c0:c1] = True
    # speckle: stray returns within 0.3 m of a car
    near = np.zeros_like(occ)
    k = round(0.3 / RES)
    near[:, k:] |= occ[:, :-k]
    near[:, :-k] |= occ[:, k:]
    near &= ~occ
    occ |= near & (rng.random((n, n)) < 0.01)
    occ[:4] = occ[-4:] = True
    occ[:, :4] = occ[:, -4:] = True
    out.mkdir(parents=True, exist_ok=True)
    write_pgm(out / "big_lot.pgm", np.where(occ, OCC_PX, FREE_PX).astype(np.uint8)[::-1])
    (out / "big_lot.yaml").write_text(ros_yaml("big_lot.pgm", (0.0, 0.0), "200 x 200 m at 0.05 m (make_maps.py --big)"))
    (out / "big_lot_map.yaml").write_text(BIG_SCENARIO)


if __name__ == "__main__":
    import sys

    if len(sys.argv) == 3 and sys.argv[1] == "--big":
        big_lot(Path(sys.argv[2]))
    else:
        paper_lot()
        slam_lot()

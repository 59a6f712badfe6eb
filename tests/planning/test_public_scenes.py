"""Other planners' demo scenes and test maps (scenarios/public/): each plans with hastar's defaults for the
options it sets, and the path clears the walls as drawn -- polygons, or a grid map's occupied cells read
from the image here -- by this file's own check (shapely, the car's rectangle along every row's
constant-steer arc)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
import yaml

from hastar_cli.geometry.vehicle import Vehicle, arc_poses, curvature
from hastar_cli.planning.planner import plan
from hastar_cli.planning.problem import Status
from hastar_cli.scenario.loader import load_scenario

SCENES = sorted((Path(__file__).resolve().parents[2] / "scenarios" / "public").glob("*.yaml"))


def obstacles_as_drawn(scene: Path) -> list:
    doc = yaml.safe_load(scene.read_text())["map"]
    if "ros_map" not in doc:
        return [shapely.LineString(w + w[:1]) for w in doc["obstacles"]]
    import imageio.v3 as iio

    meta_path = scene.parent / doc["ros_map"]
    meta = yaml.safe_load(meta_path.read_text())
    img = np.asarray(iio.imread(meta_path.parent / meta["image"]), dtype=float)
    img = img[..., :3].mean(axis=-1) if img.ndim == 3 else img
    occupied = (255.0 - img) / 255.0 > meta["occupied_thresh"]  # map_server, negate 0
    res, (ox, oy, _) = meta["resolution"], meta["origin"]
    rows, cols = np.nonzero(occupied)
    h = occupied.shape[0]
    return [
        shapely.box(ox + c * res, oy + (h - 1 - r) * res, ox + (c + 1) * res, oy + (h - r) * res)
        for r, c in zip(rows, cols)
    ]


def clearance_as_drawn(path: np.ndarray, obstacles: list, vehicle: Vehicle, substeps: int = 10) -> float:
    tree = shapely.STRtree(obstacles)
    loc = vehicle.corners()
    worst = math.inf
    for i in range(len(path) - 1):
        t, x, y, psi, v, d = path[i]
        dt = path[i + 1, 0] - t
        ds = v * dt * np.linspace(0, 1, substeps + 1)
        for p in arc_poses(np.array([x, y, psi]), ds, float(curvature(d, vehicle.wheelbase))):
            c, s = math.cos(p[2]), math.sin(p[2])
            body = shapely.Polygon(
                np.column_stack([p[0] + c * loc[:, 0] - s * loc[:, 1], p[1] + s * loc[:, 0] + c * loc[:, 1]])
            )
            near = tree.query_nearest(body, return_distance=True)[1]
            worst = min(worst, float(near.min()))
    return worst


@pytest.mark.slow
@pytest.mark.parametrize("scene", SCENES, ids=[p.stem for p in SCENES])
def test_public_demo_scene_plans_with_the_defaults(scene):
    assert SCENES, "scenarios/public/ holds the demo scenes"
    sc = load_scenario(scene)
    r = plan(sc)
    assert r.status == Status.SUCCESS and r.verification is not None and r.verification.passed
    vehicle = Vehicle.from_spec(sc.vehicle, sc.planner.max_steer, padded=False)
    assert clearance_as_drawn(r.path, obstacles_as_drawn(scene), vehicle) > 0.0
    x0, y0, x1, y1 = sc.map.bounds
    assert r.path[:, 1].min() > x0 and r.path[:, 1].max() < x1 and r.path[:, 2].min() > y0 and r.path[:, 2].max() < y1

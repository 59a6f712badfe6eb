"""Other planners' demo scenes (scenarios/public/): each plans with hastar's defaults for the options it
sets, and the path clears the walls as drawn by this file's own check (shapely, the car's rectangle
along every row's constant-steer arc)."""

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


def clearance_as_drawn(path: np.ndarray, walls: list[list[list[float]]], vehicle: Vehicle, substeps: int = 10) -> float:
    lines = [shapely.LineString(w + w[:1]) for w in walls]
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
            worst = min(worst, min(body.distance(g) for g in lines))
    return worst


@pytest.mark.slow
@pytest.mark.parametrize("scene", SCENES, ids=[p.stem for p in SCENES])
def test_public_demo_scene_plans_with_the_defaults(scene):
    assert SCENES, "scenarios/public/ holds the demo scenes"
    sc = load_scenario(scene)
    r = plan(sc)
    assert r.status == Status.SUCCESS and r.verification is not None and r.verification.passed
    walls = yaml.safe_load(scene.read_text())["map"]["obstacles"]
    vehicle = Vehicle.from_spec(sc.vehicle, sc.planner.max_steer, padded=False)
    assert clearance_as_drawn(r.path, walls, vehicle) > 0.0
    x0, y0, x1, y1 = sc.map.bounds
    assert r.path[:, 1].min() > x0 and r.path[:, 1].max() < x1 and r.path[:, 2].min() > y0 and r.path[:, 2].max() < y1

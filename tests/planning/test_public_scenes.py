"""Other planners' demo scenes and test maps (scenarios/public/): each plans with hastar's defaults for the
options it sets, and the path clears the walls as drawn -- the file's polygons, or a grid map's occupied
cells read from the image here -- by conftest's independent check (shapely, the car's rectangle along every
row's constant-steer arc, kinematics held)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import shapely
import yaml
from conftest import exact_path_check

from hastar_cli.planning.planner import plan
from hastar_cli.planning.problem import Status
from hastar_cli.scenario.loader import load_scenario

SCENES = sorted((Path(__file__).resolve().parents[2] / "scenarios" / "public").glob("*.yaml"))


def obstacles_as_drawn(scene: Path) -> list | None:
    """A grid map's occupied cells as squares, read from its image by map_server's rule; None for a polygon
    map (the check reads the scenario's own polygons)."""
    doc = yaml.safe_load(scene.read_text())["map"]
    if "ros_map" not in doc:
        return None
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


@pytest.mark.slow
@pytest.mark.parametrize("scene", SCENES, ids=[p.stem for p in SCENES])
def test_public_demo_scene_plans_with_the_defaults(scene):
    assert SCENES, "scenarios/public/ holds the demo scenes"
    # The outcome, not the clock: the interpreted build (HASTAR_PURE_NUMPY=1) on a busy machine needs longer than
    # the 30 s default (a stage gets a share of it); max_expansions stays the bound.
    doc = yaml.safe_load(scene.read_text())
    doc["planner"]["time_limit"] = 3600.0
    sc = load_scenario(scene, text=yaml.safe_dump(doc))
    r = plan(sc)
    assert r.status == Status.SUCCESS and r.verification is not None and r.verification.passed
    assert exact_path_check(r.path, sc, substeps=10, obstacles=obstacles_as_drawn(scene)) > 0.0
    x0, y0, x1, y1 = sc.map.bounds
    assert r.path[:, 1].min() > x0 and r.path[:, 1].max() < x1 and r.path[:, 2].min() > y0 and r.path[:, 2].max() < y1

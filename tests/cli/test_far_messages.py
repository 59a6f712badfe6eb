"""Messages about scenarios far from the origin (UTM-like coordinates) must name the numbers the file holds.

With ``:g`` (six significant digits) a start 0.4 m outside bounds at y = 5 401 234.5 read
"start (512368, 5.40123e+06) is outside the map bounds [512346, 5.40123e+06, ...]": nothing
in the line says what is wrong.  Polygon validity is checked in a local frame; the location
shapely reports must be shifted back to the file's frame.
"""

from __future__ import annotations

import numpy as np
import pytest

from hastar_cli.errors import PoseInCollision, ScenarioError
from hastar_cli.planning.planner import build_world, check_endpoints
from hastar_cli.scenario.loader import parse_scenario

FAR = """
map:
  bounds: [512345.6, 5401234.5, 512365.6, 5401244.5]
  resolution: 0.1
  obstacles:
    - [[512353.6, 5401240.5], [512357.6, 5401240.5], [512357.6, 5401244.5], [512353.6, 5401244.5]]
planner: {{speed: 1.0, max_expansions: 2000}}
start: {{x: 512350.6, y: {y}, psi: 0}}
goal: {{x: 512359.6, y: 5401237.5, psi: 0}}
"""


def test_start_outside_far_bounds_names_the_file_numbers():
    with pytest.raises(ScenarioError) as info:
        parse_scenario(FAR.format(y=5401234.1), "far.yaml")
    assert str(info.value) == (
        "far.yaml: start: start (512350.6, 5401234.1) is outside the map bounds "
        "[512345.6, 5401234.5, 512365.6, 5401244.5]"
    )


def test_pose_in_collision_far_names_the_file_numbers():
    sc = parse_scenario(FAR.format(y=5401240.7), "far.yaml")
    with pytest.raises(PoseInCollision) as info:
        check_endpoints(build_world(sc), "far.yaml")
    assert str(info.value).startswith("far.yaml: start: start pose (512350.6, 5401240.7, 0) is in collision")


def test_self_intersection_location_is_in_the_file_frame():
    text = FAR.format(y=5401237.5).replace(
        "[[512353.6, 5401240.5], [512357.6, 5401240.5], [512357.6, 5401244.5], [512353.6, 5401244.5]]",
        "[[512353.5, 5401240.5], [512357.5, 5401244.5], [512357.5, 5401240.5], [512353.5, 5401244.5]]",
    )
    sc = parse_scenario(text, "far.yaml")  # a bow-tie is repaired, not refused
    (note,) = sc.map.repairs()
    assert note.startswith("obstacle 0 (map.obstacles[0]): not simple (Self-intersection at ")
    assert "[512355.5 5401242.5]" in note  # where the two edges cross, as the file writes coordinates
    assert "covered by 1 simple polygon " in note  # the two triangles joined by the strips along their edges


def test_validate_shows_far_bounds_in_full():
    from hastar_cli.cli.lotinfo import lot_info

    sc = parse_scenario(FAR.format(y=5401237.5), "far.yaml")
    text = "\n".join(lot_info(build_world(sc), sc).lines())
    assert "bounds      [512345.6, 5401234.5, 512365.6, 5401244.5]: 20 x 10 m" in text


def test_a_nearly_repeated_closing_vertex_is_named():
    """A closing vertex a nanometre off the first one makes a spike; the repair note says so (and where)."""
    text = FAR.format(y=5401237.5).replace(
        "[[512353.6, 5401240.5], [512357.6, 5401240.5], [512357.6, 5401244.5], [512353.6, 5401244.5]]",
        "[[512353.5, 5401240.5], [512357.5, 5401240.5], [512357.5, 5401244.5], [512353.5, 5401244.5], "
        "[512353.5, 5401240.4999999995]]",
    )
    sc = parse_scenario(text, "far.yaml")
    (note,) = sc.map.repairs()
    # 5401240.4999999995 is stored as the nearest double, 9.3e-10 m below 5401240.5
    assert "two consecutive vertices (near [512353.5 5401240.5]) are only 9.3e-10 m apart" in note
    assert "covered by 1 simple polygon " in note and "\n" not in note
    (poly,) = sc.map.polygons()  # the square itself and a 1 cm strip along its drawn edges (the spike's too)
    import shapely

    lo = np.array([512353.5, 5401240.5])
    cover = shapely.Polygon(poly - lo)
    assert cover.buffer(1e-8).covers(shapely.box(0.0, 0.0, 4.0, 4.0))
    assert cover.area - 16.0 < 16 * 0.0051 and cover.bounds[0] > -0.0051 and cover.bounds[1] > -0.0051

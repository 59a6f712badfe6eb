"""Grid maps in the scenario: map_server's conventions read exactly, and every bad input one line, exit 2.

Conventions (ROS map_server / Nav2 map_io): the image's first row is the map's top; ``origin`` is the
lower-left pixel's outer corner; ``p = 1 - gray/255`` (``p = gray/255`` with negate); occupied when
p >= occupied_thresh, free when p < free_thresh, unknown in between; raw mode: the gray value is the
percentage; alpha < 255 is unknown; ``yaw`` rotates the map about the origin.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.errors import ScenarioError
from hastar_cli.scenario.gridmap import FREE, OCCUPIED, UNKNOWN, Thresholds, classify
from hastar_cli.scenario.loader import load_scenario

runner = CliRunner()


def pgm(path, rows_top_first, maxval=255):
    a = np.asarray(rows_top_first)
    h, w = a.shape
    if maxval > 255:
        data = a.astype(">u2").tobytes()
    else:
        data = a.astype(np.uint8).tobytes()
    path.write_bytes(b"P5\n%d %d\n%d\n" % (w, h, maxval) + data)


ROS = """image: {image}
resolution: {res}
origin: [{ox}, {oy}, {yaw}]
negate: {negate}
occupied_thresh: 0.65
free_thresh: 0.25
{extra}"""

SCEN = """map:
  ros_map: {ros}
{map_extra}start: {{x: {sx}, y: {sy}, psi: 0.0}}
goal: {{x: {gx}, y: {gy}, psi: 0.0}}
"""


def write_ros(tmp_path, img, res=0.5, origin=(0.0, 0.0, 0.0), negate=0, extra="", name="m"):
    pgm(tmp_path / f"{name}.pgm", img)
    (tmp_path / f"{name}.yaml").write_text(
        ROS.format(image=f"{name}.pgm", res=res, ox=origin[0], oy=origin[1], yaw=origin[2], negate=negate, extra=extra)
    )
    return tmp_path / f"{name}.yaml"


def scenario(tmp_path, ros="m.yaml", map_extra="", start=(1.0, 1.0), goal=(2.0, 1.0), name="s.yaml"):
    p = tmp_path / name
    p.write_text(SCEN.format(ros=ros, map_extra=map_extra, sx=start[0], sy=start[1], gx=goal[0], gy=goal[1]))
    return p


def test_classification_follows_map_server():
    g = np.arange(256, dtype=np.uint8)
    tri = classify(g, Thresholds(0.65, 0.25))
    p = 1.0 - g / 255.0
    assert (tri[p >= 0.65] == OCCUPIED).all() and (tri[p < 0.25] == FREE).all()
    assert (tri[(p < 0.65) & (p >= 0.25)] == UNKNOWN).all()
    # the values map_saver writes: 0 occupied, 205 unknown, 254 free; 205 reads as unknown only with a
    # free_thresh at most 0.196 (1 - 205/255 = 0.19608): with 0.25, map_server itself calls it free
    assert tri[0] == OCCUPIED and tri[205] == FREE and tri[254] == FREE and tri[255] == FREE
    assert classify(np.array([205], dtype=np.uint8), Thresholds(0.65, 0.196))[0] == UNKNOWN
    neg = classify(g, Thresholds(0.65, 0.25, negate=True))
    assert neg[255] == OCCUPIED and neg[0] == FREE
    raw = classify(g, Thresholds(0.65, 0.25, mode="raw"))
    assert raw[100] == OCCUPIED and raw[65] == OCCUPIED and raw[64] == UNKNOWN and raw[0] == FREE
    assert raw[24] == FREE and raw[25] == UNKNOWN and (raw[101:] == UNKNOWN).all()
    # a threshold exactly on a gray level: the safer reading (occupied at occupied_thresh)
    exact = classify(np.array([51], dtype=np.uint8), Thresholds(0.8, 0.2))  # p = 204/255 = 0.8
    assert exact[0] == OCCUPIED


def test_first_row_is_top_and_origin_is_lower_left_corner(tmp_path):
    img = np.full((4, 6), 254)
    img[0, 5] = 0  # first image row, last column: the map's top-right cell
    write_ros(tmp_path, img, res=0.5, origin=(10.0, -2.0, 0.0))
    sc = load_scenario(scenario(tmp_path, start=(11.0, -1.0), goal=(11.5, -1.0)))
    assert sc.map.bounds == [10.0, -2.0, 13.0, 0.0]  # the image's extent
    assert sc.map.resolution == 0.5
    mask = sc.map.cell_mask()
    assert mask.shape == (4, 6) and mask.sum() == 1 and mask[3, 5]  # row 0 of the mask is the bottom
    (rect,) = sc.map.cell_polygons()
    assert np.allclose(np.sort(rect, axis=0)[[0, -1]], [[12.5, -0.5], [13.0, 0.0]])


@pytest.mark.parametrize("res", [0.05, 0.1])
@pytest.mark.parametrize("oy", [4_000_000.0, 4_123_456.05, -3_456_789.35])
def test_a_map_at_utm_sized_coordinates_keeps_its_cells(tmp_path, res, oy):
    """An image of any height at a UTM-like origin: the bounds it spans hold exactly its rows and columns
    (the difference of two such bounds carries ~1e-9 m of rounding; 30 % of heights used to count one row
    more than the image and were refused with "bounds: span ... planning cells but ... map cells")."""
    for rows in (157, 123, 311, 64):
        img = np.full((rows, 17), 254)
        img[0, 16] = 0  # the top-right cell
        write_ros(tmp_path, img, res=res, origin=(500_000.05, oy, 0.0))
        x0, y0 = 500_000.05, oy
        sc = load_scenario(scenario(tmp_path, start=(x0 + 0.3, y0 + 0.3), goal=(x0 + 0.4, y0 + 0.3)))
        mask = sc.map.cell_mask()
        assert mask.shape == (rows, 17) and mask.sum() == 1 and mask[rows - 1, 16]


def test_yaw_rotates_the_map_about_its_origin(tmp_path):
    img = np.full((2, 4), 254)
    img[1, 0] = 0  # bottom-left cell
    write_ros(tmp_path, img, res=1.0, origin=(5.0, 5.0, math.pi / 2))
    sc = load_scenario(scenario(tmp_path, start=(4.5, 8.0), goal=(3.5, 8.0), map_extra="  unknown: free\n"))
    assert np.allclose(sc.map.bounds, [3.0, 5.0, 5.0, 9.0])  # 4 x 2 m turned a quarter left
    assert sc.map.cell_mask() is None  # rotated: the cells are polygons for the planner
    (rect,) = sc.map.cell_polygons()
    assert np.allclose(np.sort(rect, axis=0)[[0, -1]], [[4.0, 5.0], [5.0, 6.0]])


def test_bounds_crop_and_pad_with_unknown(tmp_path):
    img = np.full((4, 4), 254)
    write_ros(tmp_path, img, res=1.0)
    # bounds beyond the image: the extra cells are unknown, so occupied by default and free on request
    extra = "  bounds: [-1, 0, 4, 4]\n  resolution: 1.0\n"
    sc = load_scenario(scenario(tmp_path, map_extra=extra, start=(1.5, 2.0), goal=(2.5, 2.0)))
    assert sc.map.cell_mask()[:, 0].all() and not sc.map.cell_mask()[:, 1:].any()
    sc = load_scenario(scenario(tmp_path, map_extra=extra + "  unknown: free\n", start=(1.5, 2.0), goal=(2.5, 2.0)))
    assert not sc.map.cell_mask().any()


def test_alpha_and_gray_rgb_images(tmp_path):
    rgba = np.zeros((3, 3, 4), dtype=np.uint8)
    rgba[..., :3] = 254
    rgba[..., 3] = 255
    rgba[0, 0, :3] = 0  # top-left occupied
    rgba[2, 2, 3] = 100  # bottom-right transparent: unknown
    Image.fromarray(rgba, "RGBA").save(tmp_path / "a.png")
    (tmp_path / "s.yaml").write_text(
        "map: {image: a.png, resolution: 1.0, unknown: occupied}\n"
        "start: {x: 1.5, y: 1.5, psi: 0}\ngoal: {x: 1.6, y: 1.5, psi: 0}\n"
    )
    sc = load_scenario(tmp_path / "s.yaml")
    m = sc.map.cell_mask()
    assert m[2, 0] and m[0, 2] and m.sum() == 2


def test_array_rows_start_at_the_bottom(tmp_path):
    a = np.zeros((3, 5), dtype=np.int8)
    a[0, 4] = 100
    a[2, 0] = -1
    np.save(tmp_path / "g.npy", a)
    (tmp_path / "s.yaml").write_text(
        "map: {array: g.npy, resolution: 0.5, origin: [1, 2, 0]}\n"
        "start: {x: 2.0, y: 2.7, psi: 0}\ngoal: {x: 2.2, y: 2.7, psi: 0}\n"
    )
    sc = load_scenario(tmp_path / "s.yaml")
    assert sc.map.bounds == [1.0, 2.0, 3.5, 3.5]
    m = sc.map.cell_mask()
    assert m[0, 4] and m[2, 0] and m.sum() == 2
    np.save(tmp_path / "g.npy", a > 50)  # bool arrays: True occupied
    assert load_scenario(tmp_path / "s.yaml").map.cell_mask().sum() == 1


def test_saved_scenario_reloads(tmp_path):
    """The scenario as written into an output folder (absolute map path, bounds and resolution filled in)
    loads again from anywhere, to the same cells."""
    import yaml

    img = np.full((4, 6), 254)
    img[1, 2] = 0
    write_ros(tmp_path, img, res=0.5)
    sc = load_scenario(scenario(tmp_path, start=(0.5, 0.5), goal=(0.7, 0.5)))
    dumped = sc.model_dump(mode="json")
    assert "image" not in dumped["map"] and dumped["map"]["ros_map"].startswith("/")
    other = tmp_path / "elsewhere"
    other.mkdir()
    (other / "scenario.yaml").write_text(yaml.safe_dump(dumped))
    again = load_scenario(other / "scenario.yaml")
    assert (again.map.cell_mask() == sc.map.cell_mask()).all()


def test_polygon_scenarios_dump_as_before(paper_scenario):
    """Without a grid map or padding, scenario.yaml and summary.json's parameters hold no new keys."""
    dumped = paper_scenario.model_dump(mode="json")
    assert set(dumped["map"]) == {"bounds", "resolution", "obstacles"}
    assert set(dumped["vehicle"]) == {"wheelbase", "length", "width", "rear_overhang"}


# ----------------------------------------------------------------------------------------------- bad input


def _bad(tmp_path, case):
    """Write the files of one bad-input case; return the scenario path."""
    img = np.full((6, 8), 254)
    kind = case
    map_extra = ""
    ros = "m.yaml"
    if kind == "missing image":
        write_ros(tmp_path, img)
        (tmp_path / "m.pgm").unlink()
    elif kind == "missing map file":
        ros = "nope.yaml"
    elif kind == "unsupported format":
        write_ros(tmp_path, img)
        Image.fromarray(np.full((6, 8), 254, dtype=np.uint8)).save(tmp_path / "m.gif")
        (tmp_path / "m.yaml").write_text((tmp_path / "m.yaml").read_text().replace("m.pgm", "m.gif"))
    elif kind == "jpeg":
        write_ros(tmp_path, img)
        Image.fromarray(np.full((6, 8), 254, dtype=np.uint8)).save(tmp_path / "m.jpg")
        (tmp_path / "m.yaml").write_text((tmp_path / "m.yaml").read_text().replace("m.pgm", "m.jpg"))
    elif kind == "not an image":
        write_ros(tmp_path, img)
        (tmp_path / "m.pgm").write_text("hello")
    elif kind == "16-bit pgm":
        write_ros(tmp_path, img)
        pgm(tmp_path / "m.pgm", img * 256, maxval=65535)
    elif kind == "free above occupied":
        write_ros(tmp_path, img)
        (tmp_path / "m.yaml").write_text(
            (tmp_path / "m.yaml").read_text().replace("free_thresh: 0.25", "free_thresh: 0.7")
        )
    elif kind == "threshold above 1":
        write_ros(tmp_path, img)
        t = (tmp_path / "m.yaml").read_text().replace("occupied_thresh: 0.65", "occupied_thresh: 65")
        (tmp_path / "m.yaml").write_text(t)
    elif kind == "unknown yaml key":
        write_ros(tmp_path, img, extra="occupied_threshold: 0.6\n")
    elif kind == "missing yaml key":
        write_ros(tmp_path, img)
        (tmp_path / "m.yaml").write_text((tmp_path / "m.yaml").read_text().replace("negate: 0\n", ""))
    elif kind == "bad mode":
        write_ros(tmp_path, img, extra="mode: binary\n")
    elif kind == "origin two numbers":
        write_ros(tmp_path, img)
        (tmp_path / "m.yaml").write_text(
            (tmp_path / "m.yaml").read_text().replace("origin: [0.0, 0.0, 0.0]", "origin: [0, 0]")
        )
    elif kind == "rgb photo":
        write_ros(tmp_path, img)
        rng = np.random.default_rng(0)
        Image.fromarray(rng.integers(0, 256, (6, 8, 3), dtype=np.uint8), "RGB").save(tmp_path / "m.png")
        (tmp_path / "m.yaml").write_text((tmp_path / "m.yaml").read_text().replace("m.pgm", "m.png"))
    elif kind == "over the pixel cap":
        write_ros(tmp_path, img)
        (tmp_path / "m.pgm").write_bytes(b"P5\n20000 20000\n255\n" + bytes(100))  # the header alone says too big
    elif kind == "over the cell cap":
        write_ros(tmp_path, img, res=0.01)
        (tmp_path / "m.pgm").write_bytes(b"P5\n5000 5000\n255\n" + bytes([254]) * 25_000_000)
    elif kind == "bounds off the cells":
        write_ros(tmp_path, img)
        map_extra = "  bounds: [0.1, 0, 4, 3]\n"
    elif kind == "resolution differs":
        write_ros(tmp_path, img)
        map_extra = "  resolution: 0.1\n"
    elif kind == "threshold in a ros_map scenario":
        write_ros(tmp_path, img)
        map_extra = "  occupied_thresh: 0.5\n"
    elif kind == "two sources":
        write_ros(tmp_path, img)
        map_extra = "  image: m.pgm\n"
    elif kind == "unknown without a grid":
        (tmp_path / "s.yaml").write_text(
            "map: {bounds: [0, 0, 10, 10], resolution: 0.5, unknown: free}\n"
            "start: {x: 2, y: 2, psi: 0}\ngoal: {x: 3, y: 2, psi: 0}\n"
        )
        return tmp_path / "s.yaml"
    elif kind == "array of floats":
        np.save(tmp_path / "g.npy", np.zeros((4, 4)))
        (tmp_path / "s.yaml").write_text(
            "map: {array: g.npy, resolution: 1}\nstart: {x: 1, y: 1, psi: 0}\ngoal: {x: 2, y: 1, psi: 0}\n"
        )
        return tmp_path / "s.yaml"
    elif kind == "array value 200":
        np.save(tmp_path / "g.npy", np.full((4, 4), 200, dtype=np.int16))
        (tmp_path / "s.yaml").write_text(
            "map: {array: g.npy, resolution: 1}\nstart: {x: 1, y: 1, psi: 0}\ngoal: {x: 2, y: 1, psi: 0}\n"
        )
        return tmp_path / "s.yaml"
    elif kind == "fifo as image":
        import os

        write_ros(tmp_path, img)
        (tmp_path / "m.pgm").unlink()
        os.mkfifo(tmp_path / "m.pgm")
    elif kind == "image without resolution":
        pgm(tmp_path / "m.pgm", img)
        (tmp_path / "s.yaml").write_text(
            "map: {image: m.pgm}\nstart: {x: 1, y: 1, psi: 0}\ngoal: {x: 2, y: 1, psi: 0}\n"
        )
        return tmp_path / "s.yaml"
    else:
        raise AssertionError(kind)
    return scenario(tmp_path, ros=ros, map_extra=map_extra, start=(1.0, 1.5), goal=(1.5, 1.5))


#: case -> (the file the line must name, the field, words the problem must contain)
BAD = {
    "missing image": ("m.yaml", "image", "no such file"),
    "missing map file": ("s.yaml", "map.ros_map", "no such file"),
    "unsupported format": ("m.yaml", "image", "GIF images are not supported"),
    "jpeg": ("m.yaml", "image", "JPEG images are not supported"),
    "not an image": ("m.yaml", "image", "not an image"),
    "16-bit pgm": ("m.yaml", "image", "16-bit"),
    "free above occupied": ("m.yaml", "free_thresh", "must be below occupied_thresh"),
    "threshold above 1": ("m.yaml", "occupied_thresh", "not between 0 and 1"),
    "unknown yaml key": ("m.yaml", "occupied_threshold", "unknown key"),
    "missing yaml key": ("m.yaml", "negate", "missing"),
    "bad mode": ("m.yaml", "mode", "not one of trinary, scale, raw"),
    "origin two numbers": ("m.yaml", "origin", "[x, y, yaw]"),
    "rgb photo": ("m.yaml", "image", "a colour image"),
    "over the pixel cap": ("m.yaml", "image", "pixel limit"),
    "over the cell cap": ("s.yaml", "map.ros_map", "crop it with map.bounds"),
    "bounds off the cells": ("s.yaml", "map.bounds", "must lie on the map's cell lines"),
    "resolution differs": ("s.yaml", "map.resolution", "the map's cells are 0.5 m"),
    "threshold in a ros_map scenario": ("s.yaml", "map.occupied_thresh", "a ros_map file sets it itself"),
    "two sources": ("s.yaml", "map.image", "give one grid map"),
    "unknown without a grid": ("s.yaml", "map.unknown", "only used with a grid map"),
    "array of floats": ("s.yaml", "map.array", "dtype float64"),
    "array value 200": ("s.yaml", "map.array", "value 200 at row 0, column 0"),
    "image without resolution": ("s.yaml", "map.resolution", "required"),
    "fifo as image": ("m.yaml", "image", "not a regular file"),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_is_one_line_naming_file_and_field(tmp_path, case):
    path = _bad(tmp_path, case)
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    line = str(err.value)
    file, field, words = BAD[case]
    assert "\n" not in line
    assert line.split(": ")[0].endswith(file), line
    assert f": {field}: " in line, line
    assert words in line, line
    res = runner.invoke(app, ["validate", str(path)])
    assert res.exit_code == 2, res.output
    assert res.output.strip() == line and "Traceback" not in res.output

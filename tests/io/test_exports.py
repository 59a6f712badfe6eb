"""Path exports (hastar_cli.io.exports, `hastar export`): each format read back with the reader its users have
(csv, yaml.safe_load, json, scipy.io.loadmat), never with hastar's own code, gives the poses and directions of
path.csv."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st
from scipy.io import loadmat
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.io.exports import FORMATS, export_bytes
from hastar_cli.io.folders import PATH_HEADER, read_csv_table, read_manifest

runner = CliRunner()
SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
CASE1 = str(SCENARIOS / "tpcap" / "case1.yaml")
PAPER = str(SCENARIOS / "paper_reverse_parking.yaml")


def _wrap(a: np.ndarray) -> np.ndarray:
    return np.array([math.remainder(v, 2 * math.pi) for v in a])


def _expected(path: np.ndarray):
    return path[:, 0], path[:, 1], path[:, 2], _wrap(path[:, 3]), np.where(path[:, 4] < 0, -1, 1)


def read_csv_xyyaw(data: bytes):
    rows = list(csv.DictReader(io.StringIO(data.decode())))
    cols = {k: np.array([float(r[k]) for r in rows]) for k in ("x", "y", "yaw", "direction", "t")}
    return cols["t"], cols["x"], cols["y"], cols["yaw"], cols["direction"]


def read_ros(data: bytes):
    text = data.decode()
    msg = yaml.safe_load(text)
    poses = msg["poses"]
    t = np.array([p["header"]["stamp"]["sec"] + p["header"]["stamp"]["nanosec"] * 1e-9 for p in poses])
    x = np.array([p["pose"]["position"]["x"] for p in poses])
    y = np.array([p["pose"]["position"]["y"] for p in poses])
    q = [p["pose"]["orientation"] for p in poses]
    yaw = np.array(
        [math.atan2(2 * (o["w"] * o["z"] + o["x"] * o["y"]), 1 - 2 * (o["y"] ** 2 + o["z"] ** 2)) for o in q]
    )
    assert all(o["x"] == 0 and o["y"] == 0 and abs(math.hypot(o["z"], o["w"]) - 1) < 1e-12 for o in q)
    assert {p["header"]["frame_id"] for p in poses} == {msg["header"]["frame_id"]}
    line = next(ln for ln in text.splitlines() if ln.startswith("# directions per pose"))
    direction = np.array([int(v) for v in line.split(":")[1].split()])
    return t, x, y, yaw, direction


def read_geojson(data: bytes):
    doc = json.loads(data)
    assert doc["type"] == "FeatureCollection"
    points = [f for f in doc["features"] if f["geometry"]["type"] == "Point"]
    segments = [f for f in doc["features"] if f["geometry"]["type"] == "LineString"]
    t = np.array([f["properties"]["t"] for f in points])
    x = np.array([f["geometry"]["coordinates"][0] for f in points])
    y = np.array([f["geometry"]["coordinates"][1] for f in points])
    yaw = np.array([f["properties"]["yaw"] for f in points])
    direction = np.array([f["properties"]["direction"] for f in points])
    # The LineStrings cover the path in order, one per stretch of one direction, sharing their end points.
    coords = [tuple(c) for c in segments[0]["geometry"]["coordinates"]]
    for seg in segments[1:]:
        c = [tuple(p) for p in seg["geometry"]["coordinates"]]
        assert c[0] == coords[-1]
        coords += c[1:]
    if len(points) > 1:
        assert coords == list(zip(x.tolist(), y.tolist()))
    words = [s["properties"]["direction"] for s in segments]
    assert all(a != b for a, b in zip(words, words[1:]))  # a new segment only where the direction changes
    return t, x, y, yaw, direction


def read_matlab(data: bytes):
    m = loadmat(io.BytesIO(data))
    states, d, t = m["states"], m["directions"], m["t"]
    assert states.shape == (len(t), 3) and d.shape == (len(t), 1)
    return t[:, 0], states[:, 0], states[:, 1], states[:, 2], d[:, 0]


READERS = {"csv-xyyaw": read_csv_xyyaw, "ros-path-yaml": read_ros, "geojson": read_geojson, "matlab": read_matlab}


def _check(path: np.ndarray, fmt: str) -> None:
    got = READERS[fmt](export_bytes(path, fmt))
    want = _expected(path)
    for name, g, w in zip(("t", "x", "y", "yaw", "direction"), got, want):
        assert len(g) == len(path), name
        tol = 1e-9 if (fmt == "ros-path-yaml" and name in ("t", "yaw")) else 0.0
        if name == "yaw":  # the same heading: compare on the circle (+pi and -pi are one angle)
            assert np.all(np.abs(np.remainder(g - w + math.pi, 2 * math.pi) - math.pi) <= max(tol, 1e-15)), name
            assert np.all(np.abs(g) <= math.pi + 1e-12)
        elif tol:
            assert np.allclose(g, w, rtol=0, atol=tol), name
        else:
            assert np.array_equal(g, w), name  # exact: every writer keeps float64's shortest round-trip digits


def test_the_registry_matches_the_readers():
    assert set(FORMATS) == set(READERS)


@pytest.mark.parametrize("fmt", list(FORMATS))
def test_paper_path_round_trips(paper_result, fmt):
    _check(paper_result.path, fmt)


@pytest.mark.parametrize("fmt", list(FORMATS))
def test_same_path_same_bytes(paper_result, fmt):
    assert export_bytes(paper_result.path, fmt) == export_bytes(paper_result.path.copy(), fmt)


rows = st.lists(
    st.tuples(
        st.floats(-1e6, 1e6),
        st.floats(-1e6, 1e6),
        st.floats(-50, 50),
        st.sampled_from([-1.0, 1.0, -0.5, 2.0]),
        st.floats(-0.7, 0.7),
    ),
    min_size=1,
    max_size=40,
)


@pytest.mark.slow
@given(rows=rows, fmt=st.sampled_from(list(FORMATS)))
def test_any_path_round_trips(rows, fmt):
    """Random poses (continuous headings over many turns, far-away coordinates) and gear changes."""
    t = np.cumsum([0.0] + [0.1] * (len(rows) - 1))
    path = np.column_stack([t, np.array(rows, dtype=float)])
    path[-1, 4] = path[-2, 4] if len(path) > 1 else path[-1, 4]  # the last row repeats the one before
    _check(path, fmt)


@pytest.mark.slow
def test_cli_export_into_the_folder_joins_the_manifest(tmp_path):
    out = tmp_path / "plan"
    assert runner.invoke(app, ["plan", CASE1, "--no-render", "-q", "-o", str(out)]).exit_code == 0
    args = ["export", str(out)] + [a for f in FORMATS for a in ("--format", f)]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    assert all((out / f.filename).is_file() for f in FORMATS.values())
    assert {f.filename for f in FORMATS.values()} <= read_manifest(out)
    path = read_csv_table(out / "path.csv", PATH_HEADER)
    assert len({int(d) for d in _expected(path)[4]}) == 2  # TPCAP case 1 drives forward and reverse
    for fmt, f in FORMATS.items():
        got = READERS[fmt]((out / f.filename).read_bytes())
        assert np.array_equal(got[4], _expected(path)[4]), fmt
    # A new plan into the folder removes the exports of the old one (they are in its manifest).
    assert runner.invoke(app, ["plan", CASE1, "--no-render", "-q", "-o", str(out)]).exit_code == 0
    assert not any((out / f.filename).exists() for f in FORMATS.values())


def test_cli_export_to_stdout_and_to_a_file(tmp_path, paper_result, paper_scenario):
    from hastar_cli.io.folders import write_files
    from hastar_cli.io.plan_files import plan_files

    out = tmp_path / "plan"
    write_files(out, plan_files(paper_result, paper_scenario))
    res = runner.invoke(app, ["export", str(out), "-f", "csv-xyyaw", "-o", "-"])
    assert res.exit_code == 0 and res.stdout.encode() == export_bytes(paper_result.path, "csv-xyyaw")
    res = runner.invoke(app, ["export", str(out), "-f", "matlab", "-o", str(tmp_path / "m" / "p.mat")])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "m" / "p.mat").read_bytes() == export_bytes(paper_result.path, "matlab")


@pytest.mark.parametrize(
    ("args", "expect"),
    [
        (["-f", "kml"], "--format kml: unknown format; choose from csv-xyyaw, ros-path-yaml, geojson, matlab"),
        (["-f", "matlab", "-o", "-"], "--format matlab is binary: give a file with --out, not '-'"),
        (["-f", "geojson", "-f", "matlab", "-o", "x"], "--out takes one --format"),
    ],
)
def test_cli_export_bad_options_are_one_line(tmp_path, paper_result, paper_scenario, args, expect):
    from hastar_cli.io.folders import write_files
    from hastar_cli.io.plan_files import plan_files

    out = tmp_path / "plan"
    write_files(out, plan_files(paper_result, paper_scenario))
    res = runner.invoke(app, ["export", str(out), *args])
    assert res.exit_code == 2 and res.stderr.count("\n") == 1 and expect in res.stderr, res.output


def test_cli_export_of_a_plan_without_a_path_says_why(tmp_path):
    out = tmp_path / "nopath"
    res = runner.invoke(app, ["plan", PAPER, "--set", "planner.max_expansions=5", "--no-render", "-q", "-o", str(out)])
    assert res.exit_code == 1
    res = runner.invoke(app, ["export", str(out), "-f", "geojson"])
    assert res.exit_code == 2
    assert res.stderr.strip() == (
        f"{out / 'path.csv'}: no such file (the plan's status is no_path: there is no "
        "path to export (partial_path.csv is the best partial path))"
    )


def test_hastar_verify_reads_its_own_xyyaw_export(tmp_path):
    """export -f csv-xyyaw names the heading yaw; hastar verify takes it as psi (the probe found it refused)."""
    out = tmp_path / "plan"
    assert runner.invoke(app, ["plan", CASE1, "--no-render", "-q", "-o", str(out)]).exit_code == 0
    csv_path = tmp_path / "xy.csv"
    assert runner.invoke(app, ["export", str(out), "-f", "csv-xyyaw", "-o", str(csv_path)]).exit_code == 0
    assert csv_path.read_text().splitlines()[0].split(",")[:3] == ["x", "y", "yaw"]
    res = runner.invoke(app, ["verify", CASE1, str(csv_path)])
    assert res.exit_code == 0, res.output
    assert "verified" in res.output
    # a path that hits the obstacles under the same header is still refused
    rows = csv_path.read_text().splitlines()
    x0, y0 = (float(v) for v in rows[1].split(",")[:2])
    bad = [
        rows[0],
        *rows[1:2],
        *(",".join([f"{x0 + 0.1 * k:.6f}", f"{y0:.6f}", *r.split(",")[2:]]) for k, r in enumerate(rows[2:], 1)),
    ]
    csv_path.write_text("\n".join(bad) + "\n")
    assert runner.invoke(app, ["verify", CASE1, str(csv_path)]).exit_code != 0

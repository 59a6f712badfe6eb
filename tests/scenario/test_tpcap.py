"""TPCAP import (`hastar import-tpcap`) and the shipped cases.

The tests rebuild each case's number list from the shipped scenario (start,
goal, polygons), so they need no file from outside the repository.  Three
fast cases plan here; all ten plan when HASTAR_BENCHMARK=1 is set (about
1-2 s each, case 7 about 20 s).
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
import yaml
from conftest import SCENARIOS, exact_path_check
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.errors import ScenarioError
from hastar_cli.planning.planner import plan
from hastar_cli.scenario.loader import load_scenario, scenario_from_data
from hastar_cli.scenario.tpcap import parse_tpcap, tpcap_scenario

runner = CliRunner()
CASES = [SCENARIOS / "tpcap" / f"case{i}.yaml" for i in range(1, 11)]
FAST = {4, 5, 10}
BENCH = bool(os.environ.get("HASTAR_BENCHMARK"))


def case_text(sc, shift: float = 0.0) -> str:
    """The TPCAP number list of a scenario (the file's format), optionally shifted by ``shift`` metres."""
    polys = [np.asarray(p) + shift for p in sc.map.polygons()]
    s, g = sc.start, sc.goal
    head = [s.x + shift, s.y + shift, s.psi, g.x + shift, g.y + shift, g.psi]
    coords = [float(v) for p in polys for v in p.ravel()]
    counts = [len(polys)] + [len(p) for p in polys]
    return ",".join([repr(v) for v in head] + [str(n) for n in counts] + [repr(v) for v in coords]) + "\r\n"


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_shipped_case_is_what_the_importer_makes(path):
    sc = load_scenario(path)
    tight = "import-tpcap --tight" in path.read_text().splitlines()[0]
    assert tight == (path.stem == "case7")  # the one very narrow slot (README: TPCAP)
    doc = tpcap_scenario(parse_tpcap(case_text(sc)), sc.name, tight=tight)
    assert scenario_from_data(doc).model_dump() == sc.model_dump()
    assert sc.vehicle.wheelbase == 2.8 and sc.vehicle.length == pytest.approx(4.689)
    assert sc.vehicle.rear_overhang == 0.929 and sc.planner.max_steer == 0.75
    p = sc.planner
    assert (p.collision, p.directions, p.analytic_expansion, p.search_from) == ("footprint", "both", True, "goal")


@pytest.mark.slow
@pytest.mark.parametrize("i", sorted(FAST) if not BENCH else range(1, 11))
def test_case_plans_and_passes_the_exact_check(i):
    sc = load_scenario(CASES[i - 1])
    r = plan(sc)
    assert r.success, r.reason
    assert r.verification.passed
    assert r.goal_position_error <= 0.1 and r.goal_heading_error <= 0.05
    assert exact_path_check(r.path, sc) > 0.0


def test_far_from_the_origin_plans_the_same_relative_path():
    """Case 10 shifted by +1e6 m in x and y: same search, same path (shifted), outputs in the file's frame."""
    sc = load_scenario(CASES[9])
    far = scenario_from_data(tpcap_scenario(parse_tpcap(case_text(sc, 1e6)), "far"))
    assert far.map.bounds[0] == sc.map.bounds[0] + 1e6
    a, b = plan(sc), plan(far)
    assert a.success and b.success and b.verification.passed
    assert b.expansions == a.expansions and len(b.path) == len(a.path)
    rel = b.path.copy()
    rel[:, 1:3] -= 1e6
    assert np.allclose(rel, a.path, rtol=0, atol=1e-6)
    assert b.path[-1, 1] == far.goal.x and b.path[-1, 2] == far.goal.y


def test_cli_import_writes_a_loadable_scenario(tmp_path):
    sc = load_scenario(CASES[0])
    src = tmp_path / "Case1.csv"
    src.write_text(case_text(sc))
    out = tmp_path / "c1.yaml"
    res = runner.invoke(app, ["import-tpcap", str(src), "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert load_scenario(out).model_dump() == {**sc.model_dump(), "name": "tpcap_case1"}
    res = runner.invoke(app, ["import-tpcap", str(src)])
    assert res.exit_code == 0 and yaml.safe_load(res.stdout)["name"] == "tpcap_case1"
    # -o: a missing folder is created; a folder in the way is one line and exit 2, never an internal error.
    res = runner.invoke(app, ["import-tpcap", str(src), "-o", str(tmp_path / "new" / "c1.yaml")])
    assert res.exit_code == 0 and load_scenario(tmp_path / "new" / "c1.yaml").name == "tpcap_case1"
    res = runner.invoke(app, ["import-tpcap", str(src), "-o", str(tmp_path / "new")])
    assert res.exit_code == 2 and len(res.stderr.strip().splitlines()) == 1
    assert "is a folder; give the file name to write" in res.stderr
    assert sorted(p.name for p in (tmp_path / "new").iterdir()) == ["c1.yaml"]


# ------------------------------------------------------------------------------------------ messy files


def messy(polys) -> str:
    start, goal = (0.0, 0.0, 0.0), (8.0, 0.0, 0.0)
    vals = [*start, *goal, len(polys), *[len(p) for p in polys]]
    for p in polys:
        vals += [float(v) for xy in p for v in xy]
    return ",".join(repr(float(v)) for v in vals)


def test_repairs_are_deliberate_and_noted():
    bowtie = [(0, 5), (2, 7), (2, 5), (0, 7)]  # self-intersecting
    repeated = [(5, 5), (5, 5), (7, 5), (7, 7), (7, 7), (5, 7), (5, 5)]  # repeated and closing vertices
    collinear = [(10, 5), (11, 5), (12, 5), (12, 7), (10, 7)]
    segment = [(0, -5), (3, -5), (6, -5)]  # zero area: a wall drawn as a line
    clockwise = [(10, -5), (10, -3), (12, -3), (12, -5)]
    case = parse_tpcap(messy([bowtie, repeated, collinear, segment, clockwise]))
    doc = tpcap_scenario(case, "messy")
    sc = scenario_from_data(doc)  # every obstacle is a valid simple polygon now
    notes = " | ".join(case.notes)
    assert "polygon 0: not simple" in notes and "covered by 1 simple polygon" in notes  # triangles + edge strips
    assert sc.map.repairs() == []  # the imported polygons are simple: loading repairs nothing again
    assert "polygon 1: dropped 3 repeated vertices" in notes
    assert "polygon 3: zero area (a segment)" in notes
    polys = sc.map.polygons()
    assert len(polys) == 1 + 1 + 1 + 1 + 1
    import shapely

    union = shapely.union_all([shapely.Polygon(p) for p in polys])
    assert union.contains(shapely.LineString(segment))  # the wall is still an obstacle
    assert union.buffer(1e-9).contains(shapely.Polygon(bowtie).buffer(0))  # the bow-tie's area is covered
    # untouched polygons keep the file's exact numbers
    assert any(np.array_equal(p, np.array(clockwise, dtype=float)) for p in polys)


@pytest.mark.parametrize(
    "text, msg",
    [
        ("1,2,3", "a TPCAP case needs at least 7"),
        ("0,0,0,1,1,0,1,3,0,0,1,0", "expected 7 + m + 2 * sum(n_i) = 14"),
        ("0,0,0,1,1,0,1.5,3,0,0,1,0,1,1", "polygon count must be a non-negative integer"),
        ("0,0,0,1,1,0,x", "not a number"),
        ("0,0,0,1,1,0,nan", "NaN or infinite"),
    ],
)
def test_bad_files_are_one_line_errors(text, msg):
    with pytest.raises(ScenarioError) as err:
        parse_tpcap(text, "bad.csv")
    assert msg in str(err.value) and "\n" not in str(err.value) and str(err.value).startswith("bad.csv")


def test_orientation_and_overlap_are_kept():
    """Mixed orientation and overlapping polygons are legal obstacles: imported as they are."""
    a = [(0, 3), (4, 3), (4, 5), (0, 5)]
    b = [(3, 4), (3, 6), (6, 6), (6, 4)][::-1]
    case = parse_tpcap(messy([a, b]))
    sc = scenario_from_data(tpcap_scenario(case, "overlap"))
    assert case.notes == [] and len(sc.map.polygons()) == 2
    assert math.isclose(sc.map.bounds[0], math.floor(-0.929 - 5.0))


def test_a_byte_order_mark_is_not_part_of_the_first_number(tmp_path):
    """Spreadsheet exports (Excel's "CSV UTF-8") start with a BOM; the case is the same case."""
    sc = load_scenario(CASES[0])
    src = tmp_path / "Case1.csv"
    src.write_bytes(b"\xef\xbb\xbf" + case_text(sc).encode())
    out = tmp_path / "c1.yaml"
    res = runner.invoke(app, ["import-tpcap", str(src), "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert load_scenario(out).model_dump() == {**sc.model_dump(), "name": "tpcap_case1"}
    assert parse_tpcap("\ufeff" + case_text(sc)).start == parse_tpcap(case_text(sc)).start

"""The benchmark tools in benchmarks/: the stress set is what make_stress.py writes and every lot is a
valid scenario of the general configuration; compare.py runs (hastar alone, and beside OMPL when
it is installed); the OMPL runner's collision check is the exact rectangle.  No timing is asserted."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

REPO = Path(__file__).resolve().parents[2]
STRESS = REPO / "scenarios" / "stress"
sys.path.insert(0, str(REPO / "benchmarks"))

import compare  # noqa: E402
import hastar_entry  # noqa: E402
import make_stress  # noqa: E402
import ompl_runner  # noqa: E402

import hastar_cli  # noqa: E402

STRESS_FILES = sorted(STRESS.glob("*.yaml"))
SMALL = STRESS / "perp_d55_s1.yaml"


@pytest.mark.slow
def test_committed_stress_set_is_what_make_stress_writes(tmp_path):
    written = make_stress.generate(tmp_path)
    assert sorted(p.name for p in written) == [p.name for p in STRESS_FILES]
    for p in written:
        assert p.read_bytes() == (STRESS / p.name).read_bytes(), f"{p.name}: re-run benchmarks/make_stress.py"


def test_stress_set_covers_the_four_kinds_at_several_sizes():
    assert len(STRESS_FILES) >= 12
    kinds = {p.stem.split("_")[0] for p in STRESS_FILES}
    assert kinds == {"maze", "costmap", "parallel", "perp"}
    sizes = {}
    for p in STRESS_FILES:
        b = hastar_cli.load_scenario(p).map.bounds
        sizes.setdefault(p.stem.split("_")[0], set()).add((round(b[2] - b[0], 1), round(b[3] - b[1], 1)))
    assert all(len(v) >= 2 or k == "maze" for k, v in sizes.items()), sizes  # mazes: 60 x 60, cells vary


@pytest.mark.parametrize("path", STRESS_FILES, ids=lambda p: p.stem)
def test_stress_lot_validates(path, monkeypatch, capsys):
    """`hastar validate` exits 0, and the lot leaves the paper's configuration with TPCAP's car."""
    main = hastar_entry.hastar_main()
    monkeypatch.setattr(sys, "argv", ["hastar", "validate", str(path)])
    with pytest.raises(SystemExit) as exc:
        main()
    assert exc.value.code in (0, None), capsys.readouterr()
    sc = hastar_cli.load_scenario(path)
    assert sc.planner.collision == "footprint" and sc.planner.directions == "both"
    assert sc.planner.analytic_expansion and sc.planner.heuristic != "quadratic"
    assert (sc.vehicle.wheelbase, sc.vehicle.length, sc.vehicle.width) == (2.8, 4.689, 1.942)
    assert sc.map.repairs() == []
    # start and goal bodies are free under the exact rectangle check (not only hastar's)
    checker = ompl_runner.RectangleChecker(sc)
    poses = np.array([[sc.start.x, sc.start.y, sc.start.psi], [sc.goal.x, sc.goal.y, sc.goal.psi]])
    assert (checker.clearances(poses) > 0).all()
    assert all(checker.free(*p) for p in poses)


def _reference_free(sc, x, y, psi) -> bool:
    """Independent exact test: shapely box moved by affine transforms, against each polygon."""
    from shapely import affinity

    v = sc.vehicle
    rear = (v.length - v.wheelbase) / 2 if v.rear_overhang is None else v.rear_overhang
    body = shapely.box(-rear, -v.width / 2, v.length - rear, v.width / 2)
    body = affinity.translate(affinity.rotate(body, psi, origin=(0, 0), use_radians=True), x, y)
    xmin, ymin, xmax, ymax = sc.map.bounds
    inside = shapely.box(xmin, ymin, xmax, ymax).contains_properly(body)
    return inside and not any(shapely.Polygon(p).intersects(body) for p in sc.map.polygons())


_PERP = hastar_cli.load_scenario(SMALL)
_CHECKER = ompl_runner.RectangleChecker(_PERP)


@pytest.mark.slow
@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(-math.pi, math.pi))
def test_runner_check_is_the_exact_rectangle(u, w, psi):
    xmin, ymin, xmax, ymax = _PERP.map.bounds
    x, y = xmin + u * (xmax - xmin), ymin + w * (ymax - ymin)
    free = _CHECKER.free(x, y, psi)
    assert free == _reference_free(_PERP, x, y, psi)
    clearance = _CHECKER.clearances(np.array([[x, y, psi]]))[0]
    assert (clearance > 0) == free


def test_turning_radius_is_wheelbase_over_tan_max_steer():
    assert ompl_runner.turning_radius(_PERP) == pytest.approx(2.8 / math.tan(0.75))


@pytest.mark.slow
def test_compare_runs_hastar_only(capsys):
    assert compare.main([str(SMALL), "--no-ompl", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    (row,) = doc["rows"]
    h = row["hastar"]
    assert h["status"] in ("success", "no_path")
    assert "ompl" not in row and doc["meta"]["ompl"] is False
    if h["status"] == "success":
        assert h["verified"] is True and h["path_length_m"] > 0
    assert h["plan_s"] > 0 and h["expansions"] >= 0
    assert doc["summary"]["scenarios"] == 1


@pytest.mark.slow
def test_compare_table_names_every_scenario(capsys):
    assert compare.main([str(SMALL), "--no-ompl"]) == 0
    out = capsys.readouterr().out
    assert "| perp_d55_s1 |" in out and ("hastar: 1/1 solved" in out or "hastar: 0/1 solved" in out)
    assert "OMPL solved" not in out


@pytest.mark.skipif(not compare.ompl_available(), reason="ompl not installed (pip install -e '.[bench]')")
def test_compare_with_ompl_solves_and_verifies(capsys):
    assert compare.main([str(SMALL), "--seeds", "1", "--ompl-time-limit", "20", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    o = doc["rows"][0]["ompl"]
    assert o["solved"] == 1 and o["verified"] == 1
    (run,) = o["runs"]
    # the Reeds-Shepp path is at least as long as the straight line between the rear axles
    sc = _PERP
    assert run["path_length_m"] >= math.hypot(sc.goal.x - sc.start.x, sc.goal.y - sc.start.y)
    assert run["turning_radius_m"] == pytest.approx(2.8 / math.tan(0.75))

"""The conservative repair of non-simple polygons (hastar_cli.geometry.polygons) and its use by the loader and the CLI.

The repair must cover the polygon's region under *either* fill rule (even-odd and nonzero winding): a
reader of the file may fill it either way, and a path clear of the repair must be clear of the polygon.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import shapely
import yaml
from conftest import PAPER
from hypothesis import given, settings
from hypothesis import strategies as st

from hastar_cli.errors import ScenarioError
from hastar_cli.geometry.polygons import STRIP_HALF_WIDTH, covering_polygons
from hastar_cli.scenario.loader import parse_scenario
from hastar_cli.scenario.spec import ZERO_AREA, _clean_polygon

FAR = np.array([512345.0, 5401234.0])


def winding(ring: np.ndarray, p: np.ndarray) -> int:
    """Winding number of the closed ring around p (our own, independent of shapely)."""
    w = 0
    x, y = p
    for (x0, y0), (x1, y1) in zip(ring, np.roll(ring, -1, axis=0)):
        side = (x1 - x0) * (y - y0) - (x - x0) * (y1 - y0)
        if y0 <= y < y1 and side > 0:
            w += 1
        elif y1 <= y < y0 and side < 0:
            w -= 1
    return w


def crossings_odd(ring: np.ndarray, p: np.ndarray) -> bool:
    """Even-odd rule: an odd number of edges crossed by the ray to +x."""
    x, y = p
    n = 0
    for (x0, y0), (x1, y1) in zip(ring, np.roll(ring, -1, axis=0)):
        if (y0 <= y) != (y1 <= y):
            xi = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
            if xi > x:
                n += 1
    return n % 2 == 1


def near_edge(ring: np.ndarray, p: np.ndarray, tol: float) -> bool:
    return shapely.distance(shapely.LinearRing(ring), shapely.Point(p)) <= tol


def assert_covers(ring: np.ndarray, parts: list[np.ndarray], pts: np.ndarray, tol: float = 1e-9) -> None:
    cover = shapely.union_all([shapely.Polygon(p) for p in parts])
    for p in pts:
        if winding(ring, p) != 0 or crossings_odd(ring, p):
            assert cover.covers(shapely.Point(p)) or near_edge(ring, p, tol), (ring.tolist(), p)


def strip_cover(ring: np.ndarray, width: float) -> shapely.Geometry:
    """What the repair promises, built independently: the ring's faces (every bounded face of its noded
    edges) and every point within ``width`` of a drawn edge."""
    closed = np.vstack([ring, ring[:1]])
    edges = shapely.multilinestrings([shapely.LineString(closed[i : i + 2]) for i in range(len(ring))])
    faces = shapely.polygonize(shapely.get_parts(shapely.node(shapely.LineString(closed))))
    return shapely.union(faces, shapely.buffer(edges, width, quad_segs=16))


def assert_is_strip_cover(ring: np.ndarray, parts, shift) -> None:
    """The parts cover the faces and 0.9 of the strip around every drawn edge, and hardly more than the
    faces and the whole strip (not a convex hull)."""
    ring = np.asarray(ring, dtype=float)
    cover = shapely.union_all([shapely.Polygon(p - shift) for p in parts])
    assert cover.buffer(1e-7).covers(strip_cover(ring, 0.9 * STRIP_HALF_WIDTH))
    assert cover.difference(strip_cover(ring, 1.01 * STRIP_HALF_WIDTH)).area < 1e-9


def simple_parts(parts):
    for p in parts:
        assert shapely.is_valid(shapely.Polygon(p)), p
        assert shapely.Polygon(p).area > 0


BOWTIE = np.array([[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]])
PENTAGRAM = np.array(
    [
        [10 * math.cos(math.pi / 2 + 4 * math.pi * k / 5), 10 * math.sin(math.pi / 2 + 4 * math.pi * k / 5)]
        for k in range(5)
    ]
)
TOUCHING = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 0.0], [0.0, 4.0]])  # a vertex on an edge
SQUARE = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]])
SPIKE = np.vstack([SQUARE, [[0.0, -1e-9]]])  # closing vertex a nanometre off the first


@pytest.mark.parametrize("shift", [np.zeros(2), FAR], ids=["origin", "far"])
def test_bowtie_becomes_its_two_triangles(shift):
    parts, why = _clean_polygon((BOWTIE + shift).tolist())
    assert why.startswith("Self-intersection at [")
    simple_parts(parts)
    assert len(parts) == 1  # the two triangles, joined by the strips along their edges at the crossing
    assert_is_strip_cover(BOWTIE, parts, shift)
    grid = np.stack(np.meshgrid(np.linspace(0, 2, 21), np.linspace(0, 2, 21)), -1).reshape(-1, 2)
    assert_covers(BOWTIE + shift, parts, grid + shift, tol=1e-8 if shift.any() else 1e-9)


@pytest.mark.parametrize("shift", [np.zeros(2), FAR], ids=["origin", "far"])
def test_pentagram_covers_the_centre(shift):
    parts, why = _clean_polygon((PENTAGRAM + shift).tolist())
    assert why is not None
    simple_parts(parts)
    (star,) = parts
    poly = shapely.Polygon(star - shift)
    assert poly.contains(shapely.Point(0, 0))  # nonzero winding fills the centre; even-odd does not
    assert crossings_odd(PENTAGRAM, np.zeros(2)) is False and winding(PENTAGRAM, np.zeros(2)) != 0
    assert_is_strip_cover(PENTAGRAM, parts, shift)
    rng = np.random.default_rng(1)
    assert_covers(PENTAGRAM + shift, parts, rng.uniform(-10, 10, (500, 2)) + shift, tol=1e-8 if shift.any() else 1e-9)


@pytest.mark.parametrize("shift", [np.zeros(2), FAR], ids=["origin", "far"])
def test_self_touching_ring(shift):
    parts, why = _clean_polygon((TOUCHING + shift).tolist())
    assert "Self-intersection" in why
    simple_parts(parts)
    assert_is_strip_cover(TOUCHING, parts, shift)
    rng = np.random.default_rng(2)
    assert_covers(TOUCHING + shift, parts, rng.uniform(0, 4, (400, 2)) + shift, tol=1e-8 if shift.any() else 1e-9)


@pytest.mark.parametrize("shift", [np.zeros(2), FAR], ids=["origin", "far"])
def test_nanometre_spike_is_essentially_the_polygon(shift):
    ring = SPIKE + shift
    parts, why = _clean_polygon(ring.tolist())
    assert "apart" in why
    simple_parts(parts)
    cover = shapely.union_all([shapely.Polygon(p - shift) for p in parts])
    square = shapely.Polygon(SQUARE)
    # The square and a 1 cm strip along its drawn edges (the spike's 1 nm among them).
    assert cover.covers(square) and cover.covers(shapely.Point(SPIKE[-1]))
    assert cover.difference(square).area < 16 * 0.0051
    assert_is_strip_cover(SPIKE, parts, shift)


@pytest.mark.parametrize("ring", [SQUARE, SQUARE[::-1], PENTAGRAM[[0, 3, 1, 4, 2]], SQUARE + FAR + 0.1])
def test_simple_polygons_are_kept_bit_identical(ring):
    parts, why = _clean_polygon(ring.tolist())
    assert why is None and len(parts) == 1 and np.array_equal(parts[0], ring)
    assert parts[0].tobytes() == np.asarray(ring, dtype=float).tobytes()


def _ring_as_loaded(pts) -> np.ndarray:
    """The ring the loader tests: consecutive and closing repeats dropped, relative to its minimum corner."""
    kept = [q for i, q in enumerate(pts) if i == 0 or q != pts[i - 1]]
    if len(kept) > 1 and kept[0] == kept[-1]:
        kept.pop()
    ring = np.array(kept, dtype=float).reshape(-1, 2)
    return ring - ring.min(axis=0) if len(ring) else ring


@settings(derandomize=True, max_examples=400, deadline=None)
@given(
    st.lists(st.tuples(st.integers(0, 5), st.integers(0, 5)), min_size=3, max_size=17),
    st.sampled_from([1.0, 1e-7, 3.3, 1e5]),
    st.floats(0, 1e-12),
)
def test_clearly_simple_never_calls_a_ring_that_shapely_rejects_simple(pts, scale, nudge):
    """Rings on a small grid (touching, collinear, retraced, crossing; the last vertex nudged by a rounding
    error): whenever the fast test proves a ring simple, shapely finds its polygon valid."""
    from hastar_cli.geometry.polygons import clearly_simple

    pts = [[x * scale, y * scale] for x, y in pts]
    pts[-1][0] += nudge * scale
    ring = _ring_as_loaded(pts)
    if len(ring) >= 3 and clearly_simple(ring):
        assert shapely.is_valid(shapely.polygons(ring)), ring.tolist()


@pytest.mark.parametrize(
    "ring, proven",
    [
        (SQUARE, True),
        (SQUARE[::-1], True),
        (PENTAGRAM[[0, 3, 1, 4, 2]], True),  # the convex pentagon
        (np.array([[0.0, 0.0], [30.0, 0.0], [30.0, 0.2], [0.0, 0.2]]), True),  # the paper lot's wall
        (np.array([[0.0, 0.0], [4.0, 0.0], [1.0, 1.0], [0.0, 4.0]]), True),  # concave
        (BOWTIE, False),
        (PENTAGRAM, False),
        (TOUCHING, False),
        (np.array([[0.0, 0.0], [2.0, 0.0], [4.0, 0.0], [4.0, 4.0]]), False),  # a straight vertex: shapely decides
        (
            np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0 + 1e-300, 1e-300], [0.0, 1.0]]),
            False,
        ),  # too close to call
    ],
)
def test_clearly_simple_proves_plain_rings_and_leaves_the_rest_to_shapely(ring, proven):
    from hastar_cli.geometry.polygons import clearly_simple, simplicity_problem

    assert clearly_simple(ring - ring.min(axis=0)) is proven
    assert (simplicity_problem(ring - ring.min(axis=0)) is None) is bool(shapely.is_valid(shapely.Polygon(ring)))


LOAD_PAPER = r"""
import sys
from hastar_cli.scenario.loader import load_scenario

load_scenario(sys.argv[1])
print("shapely" in sys.modules)
"""


def test_loading_the_paper_lot_imports_no_shapely():
    """Its rings are proven simple without shapely (importing shapely is ~3 % of the instructions of `hastar plan --no-render`)."""
    out = subprocess.run([sys.executable, "-c", LOAD_PAPER, str(PAPER)], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False"]


def test_retraced_ring_is_refused():
    with pytest.raises(ValueError, match="encloses no area"):
        covering_polygons(np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [2.0, 0.0]]))


rings = st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=4, max_size=9)
jitter = st.floats(0, 1e-6)


@pytest.mark.slow
@settings(derandomize=True, max_examples=300, deadline=None)
@given(rings, st.booleans(), st.integers(0, 2**31 - 1))
def test_repair_covers_every_fill_rule(pts, far, seed):
    """Random rings on a small grid (mostly self-intersecting, often touching and overlapping)."""
    ring = np.array(pts, dtype=float)
    if far:
        ring = ring * 1.37 + FAR
    try:
        parts, why = _clean_polygon(ring.tolist())
    except ValueError as exc:  # a single point: nothing to cover
        assert "distinct" in str(exc)
        return
    # the ring as the loader sees it (repeats dropped)
    kept_list = [q for i, q in enumerate(ring.tolist()) if i == 0 or q != ring.tolist()[i - 1]]
    if len(kept_list) > 1 and kept_list[0] == kept_list[-1]:
        kept_list.pop()
    if len(kept_list) == 2:  # a line: kept as drawn, no note
        assert why is None and [p.tolist() for p in parts] == [kept_list]
        return
    if why is ZERO_AREA:  # encloses no area (collinear, or retraced edges): kept as drawn, its segments
        assert len(parts) == 1 and parts[0].tolist() == kept_list
        extent = float(np.ptp(np.array(kept_list), axis=0).max())
        assert (
            shapely.make_valid(shapely.Polygon(np.array(kept_list) - np.array(kept_list).min(axis=0))).area
            <= 1e-9 * extent**2
        )
        return
    simple_parts(parts)
    kept = np.array(kept_list)
    rng = np.random.default_rng(seed)
    lo, hi = kept.min(axis=0), kept.max(axis=0)
    sample = rng.uniform(lo, hi, (200, 2))
    # also points just next to every vertex, where slivers hide
    sample = np.vstack([sample, (kept[:, None, :] + rng.uniform(-1e-3, 1e-3, (len(kept), 4, 2))).reshape(-1, 2)])
    assert_covers(kept, parts, sample, tol=1e-9 * (1e3 if far else 1))
    if why is None:
        assert len(parts) == 1 and np.array_equal(parts[0], kept)


def test_scenario_records_repairs_keeps_walls_drawn_as_lines_and_refuses_points():
    data = yaml.safe_load(PAPER.read_text())
    data["map"]["obstacles"].append([[1, -2], [3, -1], [3, -2], [1, -1]])
    sc = parse_scenario(yaml.safe_dump(data), "lot.yaml")
    (note,) = sc.map.repairs()
    n = len(data["map"]["obstacles"]) - 1
    assert note == (
        f"obstacle {n} (map.obstacles[{n}]): not simple (Self-intersection at [2 -1.5]); covered by 1 "
        "simple polygon (all enclosed area, holes filled, and every drawn edge within 1 cm wide strips)"
    )
    assert len(sc.map.polygons()) == len(data["map"]["obstacles"])
    assert [d.tolist() for d in sc.map.drawn()] == [data["map"]["obstacles"][-1]]
    data["map"]["obstacles"][-1] = [[1, -2], [3, -2], [3, -1], [3, -2]]  # encloses no area: kept as drawn
    sc = parse_scenario(yaml.safe_dump(data), "lot.yaml")
    assert sc.map.repairs() == [
        f"obstacle {n} (map.obstacles[{n}]): encloses no area (its vertices on one line, or its edges retracing "
        "each other); kept as the segments it draws, a wall of no thickness"
    ]
    assert sc.map.polygons()[-1].tolist() == [[1, -2], [3, -2], [3, -1], [3, -2]] and sc.map.drawn() == []
    data["map"]["obstacles"][-1] = [[1, -2]] * 3
    with pytest.raises(ScenarioError) as info:
        parse_scenario(yaml.safe_dump(data), "lot.yaml")
    assert str(info.value) == (
        f"lot.yaml: map.obstacles[{n}]: a polygon needs at least 2 distinct vertices (a single point is not an obstacle)"
    )


@pytest.mark.slow
def test_plan_with_a_bowtie_obstacle_end_to_end(tmp_path):
    """A parked car drawn as a bow-tie: plan warns, verifies, and the path clears both triangles."""
    data = yaml.safe_load(PAPER.read_text())
    obstacles = data["map"]["obstacles"]
    k = next(i for i, ob in enumerate(obstacles) if isinstance(ob, dict) and ob["center"] == [16.35, 2.75])
    bowtie = [[15.4, 0.35], [17.3, 5.15], [17.3, 0.35], [15.4, 5.15]]  # the car's box, corners crossed
    obstacles[k] = bowtie
    data["name"] = "bowtie_lot"
    scen = tmp_path / "bowtie.yaml"
    scen.write_text(yaml.safe_dump(data, default_flow_style=None))
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-m", "hastar_cli.cli.app", "plan", str(scen), "-o", str(out), "--no-render"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    want = (
        f"warning: {scen}: obstacle {k} (map.obstacles[{k}]): not simple (Self-intersection at [16.35 2.75]); "
        "covered by 1 simple polygon (all enclosed area, holes filled, and every drawn edge within 1 cm wide strips)\n"
    )
    assert proc.stderr == want
    summary = json.loads((out / "summary.json").read_text())
    assert summary["verified"] is True and summary["obstacle_repairs"] == [want.split(": ", 2)[2].rstrip("\n")]
    # the saved scenario keeps the bow-tie as written and repairs it again identically
    saved = parse_scenario((out / "scenario.yaml").read_text(), "saved.yaml")
    assert saved.map.obstacles[k] == bowtie
    original = parse_scenario(scen.read_text(), "bowtie.yaml")
    assert all(np.array_equal(a, b) for a, b in zip(saved.map.polygons(), original.map.polygons()))
    ver = subprocess.run(
        [sys.executable, "-m", "hastar_cli.cli.app", "verify", str(out / "scenario.yaml"), str(out / "path.csv")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert ver.returncode == 0 and ver.stdout.rstrip().endswith("verified"), ver.stdout + ver.stderr
    assert ver.stderr.startswith("warning: ")
    val = subprocess.run(
        [sys.executable, "-m", "hastar_cli.cli.app", "validate", str(scen)], capture_output=True, text=True, timeout=300
    )
    assert val.returncode == 0 and val.stderr == want
    # our own check: the vehicle body at every row clears both triangles of the original bow-tie
    triangles = [
        shapely.Polygon([[15.4, 0.35], [16.35, 2.75], [15.4, 5.15]]),
        shapely.Polygon([[17.3, 0.35], [16.35, 2.75], [17.3, 5.15]]),
    ]
    path = np.loadtxt(out / "path.csv", delimiter=",", skiprows=1)
    v = data["vehicle"]
    rear = (v["length"] - v["wheelbase"]) / 2.0
    for t, x, y, psi, *_ in path:
        c, s = math.cos(psi), math.sin(psi)
        loc = np.array(
            [
                [-rear, -v["width"] / 2],
                [v["length"] - rear, -v["width"] / 2],
                [v["length"] - rear, v["width"] / 2],
                [-rear, v["width"] / 2],
            ]
        )
        body = shapely.Polygon(np.column_stack([x + c * loc[:, 0] - s * loc[:, 1], y + s * loc[:, 0] + c * loc[:, 1]]))
        for tri in triangles:
            assert not body.intersects(tri), (t, x, y, psi)


@pytest.mark.slow
def test_a_hopelessly_tangled_ring_is_refused_before_noding():
    """Every edge crossing every other would make n^2 / 2 vertices: counted in bounded memory, then refused."""
    rng = np.random.default_rng(3)
    ring = rng.uniform(0, 100, (2000, 2))
    with pytest.raises(ValueError, match="too tangled to repair"):
        _clean_polygon(ring.tolist())


def test_tpcap_import_uses_the_same_repair():
    from hastar_cli.scenario.tpcap import clean_polygons

    for shift in (np.zeros(2), FAR):
        notes: list[str] = []
        out = clean_polygons([PENTAGRAM + shift], np.floor(shift), notes)
        parts, why = _clean_polygon((PENTAGRAM + shift).tolist())
        assert len(out) == len(parts) and all(np.array_equal(a, b) for a, b in zip(out, parts))
        assert notes and "covered by 1 simple polygon " in notes[0]


def test_a_zero_width_spike_is_kept_as_a_strip_not_hulled():
    """A 1 m spike of zero width encloses nothing, but a reader testing the ring's edges hits it: the repair
    is the square plus a 1 cm strip along the spike, not the convex hull."""
    ring = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [5.0, 2.0], [4.0, 2.0], [4.0, 4.0], [0.0, 4.0]])
    spike = shapely.LineString([(4.0, 2.0), (5.0, 2.0)])
    for shift in (np.zeros(2), FAR):
        parts, why = _clean_polygon((ring + shift).tolist())
        assert why is not None
        simple_parts(parts)
        cover = shapely.union_all([shapely.Polygon(p - shift) for p in parts])
        assert cover.buffer(1e-8).covers(shapely.Polygon(SQUARE))
        assert cover.buffer(1e-8).covers(spike)
        extra = cover.difference(shapely.Polygon(SQUARE)).area
        assert extra < 17 * 0.0101  # 1 cm strips along the 17 m of drawn edges, not the 4 m^2 hull growth
        assert_is_strip_cover(ring, parts, shift)

"""The repair of a non-simple ring covers every point of every edge as drawn (spikes, retraced edges,
near-touching vertices, far from the origin)."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from hastar_cli.geometry.polygons import covering_polygons, is_simple

FAR = np.array([512345.0, 5401234.0])
EPS = [0.0, 1e-13, 1e-11, 1e-9, 1e-6]


def _ring(draw) -> np.ndarray:
    n = draw(st.integers(3, 8))
    if draw(st.booleans()):  # a convex-ish base: points on a circle
        ang = np.sort(np.array(draw(st.lists(st.floats(0, 2 * np.pi), min_size=n, max_size=n, unique=True))))
        r = draw(st.floats(1.0, 20.0))
        ring = np.column_stack([r * np.cos(ang), r * np.sin(ang)])
    else:  # random grid points: mostly self-intersecting already
        ring = np.array(
            draw(st.lists(st.tuples(st.integers(0, 8), st.integers(0, 8)), min_size=n, max_size=n)), dtype=float
        )
    for _ in range(draw(st.integers(0, 3))):
        kind = draw(st.sampled_from(["spike", "retrace", "touch"]))
        i = draw(st.integers(0, len(ring) - 1))
        p = ring[i]
        eps = draw(st.sampled_from(EPS))
        if kind == "spike":  # out and back, the return edge crossing the outgoing one by eps
            a = draw(st.floats(0, 2 * np.pi))
            length = draw(st.floats(0.5, 30.0))
            d = np.array([np.cos(a), np.sin(a)])
            nrm = np.array([-d[1], d[0]])
            tip = p + length * d
            ins = [tip, tip + eps * nrm, p - eps * nrm] if eps else [tip, p]
            ring = np.vstack([ring[: i + 1], ins, ring[i + 1 :]])
        elif kind == "retrace":  # walk back along the previous edge and forth again
            q = ring[i - 1]
            f = draw(st.floats(0.1, 1.0))
            ring = np.vstack([ring[: i + 1], [p + f * (q - p), p], ring[i + 1 :]])
        else:  # move a vertex to within eps of the middle of another edge
            j = draw(st.integers(0, len(ring) - 1))
            a, b = ring[j], ring[(j + 1) % len(ring)]
            if j in (i, (i - 1) % len(ring)) or np.allclose(a, b):
                continue
            m = 0.5 * (a + b)
            t = b - a
            nrm = np.array([-t[1], t[0]]) / np.hypot(*t)
            ring = ring.copy()
            ring[i] = m + eps * nrm
    return ring


@st.composite
def rings(draw):
    ring = _ring(draw)
    if draw(st.booleans()):
        ring = ring + FAR
    return ring


@pytest.mark.slow
@settings(max_examples=400, deadline=None)
@given(rings())
def test_every_point_of_every_drawn_edge_is_inside_the_cover(ring):
    keep = np.r_[True, (np.diff(ring, axis=0) != 0).any(axis=1)]
    ring = ring[keep]
    if len(ring) > 1 and np.array_equal(ring[0], ring[-1]):
        ring = ring[:-1]
    if len(np.unique(ring, axis=0)) < 3 or is_simple(ring):
        return
    try:
        parts = covering_polygons(ring)
    except ValueError as exc:
        assert "encloses no area" in str(exc) or "tangled" in str(exc)
        return
    lo = ring.min(axis=0)
    cover = shapely.union_all([shapely.Polygon(p - lo) for p in parts])
    for p in parts:
        assert is_simple(p)
    local = ring - lo
    edges = shapely.linestrings(np.stack([local, np.roll(local, -1, axis=0)], axis=1))
    inside = shapely.covers(cover, edges)  # exact predicates on the edge itself, not sampled points
    assert inside.all(), local[~inside].tolist()
    # and every point sampled along them is within rounding of the cover (float points are off the edge)
    nxt = np.roll(local, -1, axis=0)
    f = np.linspace(0.0, 1.0, 33)
    pts = (local[:, None, :] + f[None, :, None] * (nxt - local)[:, None, :]).reshape(-1, 2)
    scale = float(np.abs(ring).max())
    assert (shapely.distance(cover, shapely.points(pts)) <= 4e-16 * scale).all()


def _star(n: int, k: int) -> np.ndarray:
    a = 2 * np.pi * k * np.arange(n) / n
    return np.column_stack([15 + 10 * np.cos(a), 10 + 10 * np.sin(a)]).round(6)


def test_a_tangled_star_is_refused_by_its_crossing_count_before_any_repair():
    """{301/30} (8,700 crossings) and {301/150} (45,000) are over the cap: refused, not noded (the repair's
    work grows with the crossings: 8 s for the second before the cap was lowered)."""
    from hastar_cli.geometry.polygons import MAX_REPAIR_CROSSINGS, count_crossings

    for k in (30, 150):
        ring = _star(301, k)
        assert count_crossings(ring - ring.min(axis=0), MAX_REPAIR_CROSSINGS) > MAX_REPAIR_CROSSINGS
        try:
            covering_polygons(ring)
        except ValueError as exc:
            assert "too tangled to repair" in str(exc)
        else:
            raise AssertionError("a ring over the crossing cap was repaired")


def test_a_star_under_the_cap_is_repaired_and_counted_exactly():
    from hastar_cli.geometry.polygons import count_crossings

    ring = _star(61, 6)  # each edge crosses 10 others: 61 * 10 / 2 = 305 crossings
    assert count_crossings(ring - ring.min(axis=0), 10_000) == 305
    (part,) = covering_polygons(ring)
    assert shapely.Polygon(part).covers(shapely.Point(15, 10))


@pytest.mark.slow
def test_one_file_s_repairs_share_a_bounded_budget():
    """Many rings each just under the per-ring cap would add up (a 1 MB file holds hundreds): the loader's
    budget for the whole file refuses the ring that exhausts it, naming it, in one line."""
    import yaml

    from hastar_cli.errors import ScenarioError
    from hastar_cli.geometry.polygons import MAX_FILE_REPAIR_CROSSINGS
    from hastar_cli.scenario.loader import parse_scenario

    star = _star(97, 20)  # 97 x 19 = 1,843 crossings: under the per-ring cap
    rings = [(star + [3.0 * i, 0.0]).tolist() for i in range(MAX_FILE_REPAIR_CROSSINGS // 1843 + 2)]
    doc = {
        "map": {"bounds": [-20, -20, 100, 60], "resolution": 0.5, "obstacles": rings},
        "start": {"x": -15, "y": 50, "psi": 0},
        "goal": {"x": 90, "y": 50, "psi": 0},
    }
    try:
        parse_scenario(yaml.safe_dump(doc), "many.yaml")
    except ScenarioError as exc:
        msg = str(exc)
    else:
        raise AssertionError("the budget did not stop the repairs")
    k = MAX_FILE_REPAIR_CROSSINGS // 1843
    assert msg.startswith(f"many.yaml: map.obstacles[{k}]: ") and "in all: too tangled to repair" in msg, msg
    assert "\n" not in msg
    parse_scenario(yaml.safe_dump({**doc, "map": {**doc["map"], "obstacles": rings[:k]}}), "few.yaml")

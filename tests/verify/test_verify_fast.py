"""The compiled bounds give the verdicts of evaluating every placement exactly.

:func:`hastar_cli.verify.path.verify_path` takes the compiled kernel's clearances
(hastar_cli/native/_verify.c) as bounds and asks shapely only where a bound cannot
decide; its golden-section searches run in the kernel on its values, and the
minimum reported is the kernel's value where it is clear of contact.  ``reference_verify_path`` (tests/reference_impl.py)
is the slow form: every placement's distance by shapely, one search at a time.  On
random paths near random polygons -- grazing ones, touching ones, paths that cut a
corner between two rows, paths along the map edge -- every check's verdict and every
failure text must be identical, the minimum clearance the same to rounding (1e-8 m;
a clearance at a pose of the motion) and the placements the same but for
golden-section searches around another of tied closest placements.  Without the
kernel, everything reported is the reference's bit for bit.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, currently_in_test_context, event, given, settings
from hypothesis import strategies as st
from reference_impl import reference_verify_path

import hastar_cli.verify.path as verify_mod
import hastar_cli.verify.sweep as sweep_mod
from hastar_cli.geometry.vehicle import Vehicle, arc_poses, curvature
from hastar_cli.native import kernels
from hastar_cli.scenario.spec import VehicleSpec
from hastar_cli.verify.path import verify_path

VEHICLE = Vehicle.from_spec(VehicleSpec(), 0.75)
WB = VEHICLE.wheelbase
BOUNDS = (0.0, 0.0, 30.0, 20.0)
GAPS = [0.0, 1e-12, 1e-10, 1e-9, 1e-7, 1e-5, 1e-4, 1e-3, 2.4e-3, 2.5e-3, 5e-3, 0.02, 0.1]
SETTINGS = dict(derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(params=["compiled", "shapely"])
def backend(request, monkeypatch):
    """Both ways verification runs: the compiled bounds (when built), and shapely at every placement."""
    if request.param == "compiled" and kernels.VERIFY is None:
        pytest.skip("hastar_cli.native._verify not built")
    if request.param == "shapely":
        monkeypatch.setattr(kernels, "VERIFY", None)
    return request.param


def drive(start, segments, dt):
    """Rows t, x, y, psi, v, delta for constant-input segments [(v, delta, seconds)], exact arcs."""
    rows = [[0.0, *start, 0.0, 0.0]]
    pose = np.array(start, dtype=float)
    t = 0.0
    for v, delta, dur in segments:
        n = max(1, int(round(dur / dt)))
        rows[-1][4:6] = [v, delta]
        poses = arc_poses(pose, v * dt * np.arange(1, n + 1), float(curvature(delta, WB)))
        for p in poses:
            t += dt
            rows.append([t, *p, v, delta])
        pose = poses[-1]
    return np.array(rows)


def run_both(path, polygons, bounds=BOUNDS):
    args = (path, VEHICLE, polygons, bounds, path[0, 1:4], path[-1, 1:4], (0.3, 0.05), (-1, 1))
    return verify_path(*args), reference_verify_path(*args)


def observable(rep) -> tuple:
    """Everything verification reports, floats by their exact repr (NaN equal to NaN)."""
    return (
        [(c.name, c.passed, c.detail) for c in rep.checks],
        repr(rep.min_clearance),
        repr(rep.min_clearance_t),
        repr(tuple(rep.min_clearance_xy)),
        rep.min_clearance_to,
        rep.placements,
        rep.passed,
    )


def decisions(rep) -> tuple:
    """What verification decides: each check's verdict, each failure's text (and each passing one's but for
    the numbers of the minimum)."""
    return ([(c.name, c.passed, _masked(c) if c.passed else c.detail) for c in rep.checks], rep.passed)


def _masked(c) -> str:
    if c.name == "collision":
        return re.sub(r"min clearance \S+ m at t = \S+ s \(\d+ placements\)", "min clearance #", c.detail)
    if c.name == "bounds":
        return re.sub(r"inside the map, \S+ m", "inside the map, # m", c.detail)
    return c.detail


def same_placements(fast, ref) -> bool:
    """The same placements and bisections; the golden-section searches (32 placements each) may differ by
    one or two where the closest placement is a tie at a row (one interval to search there, not two)."""
    diff = abs(fast.placements - ref.placements)
    return diff % 32 == 0 and diff <= 64


def same_minimum(fast, ref) -> bool:
    """The minimum clearance is the reference's to rounding: the compiled bounds pick the closest placement
    to within 2e-9 m (of placements that tie, one), and its searches compare values a few ulps off
    shapely's, so they may end a few ulps elsewhere (or, where the clearance is flat, at another pose)."""
    a, b = fast.min_clearance, ref.min_clearance
    if not (math.isfinite(a) and math.isfinite(b)):
        return repr(a) == repr(b)
    return abs(a - b) <= 1e-8


def outcome(rep) -> str:
    """A label for hypothesis' statistics: which way the collision and bounds checks went."""

    def one(c):
        if c.passed:
            return "pass"
        for word in ("cannot be proven", "between placements", "touches", "leaves", "computed", "placements at"):
            if word in c.detail:
                return word
        return "fail"

    return f"collision {one(rep.check('collision'))}, bounds {one(rep.check('bounds'))}"


def assert_same(path, polygons, bounds=BOUNDS):
    fast, ref = run_both(path, polygons, bounds)
    if kernels.VERIFY is None:  # shapely everywhere: the reference's answer bit for bit
        assert observable(fast) == observable(ref)
    else:
        assert decisions(fast) == decisions(ref)
        assert same_minimum(fast, ref), (fast.min_clearance, ref.min_clearance)
        assert same_placements(fast, ref), (fast.placements, ref.placements)
    if not currently_in_test_context():
        return fast, ref
    event(outcome(fast))  # see pytest --hypothesis-show-statistics
    share = fast.distance_evaluations / max(1, fast.placements)
    event("exact distances " + ("< 25%" if share < 0.25 else "< 75%" if share < 0.75 else ">= 75%") + " of placements")
    return fast, ref


def snap(poly: np.ndarray, pose, gap: float) -> np.ndarray:
    """``poly`` moved straight towards the vehicle at ``pose`` until its distance is ``gap`` (0: touching)."""
    body = shapely.Polygon(verify_mod.rectangles(np.asarray(pose, dtype=float)[None, :], VEHICLE)[0])
    line = shapely.shortest_line(body, shapely.Polygon(poly))
    (ax, ay), (bx, by) = np.asarray(line.coords)
    d = math.hypot(bx - ax, by - ay)
    if d == 0.0:
        return poly
    u = np.array([bx - ax, by - ay]) / d
    return poly - (d - gap) * u


def snap_to_path(poly: np.ndarray, rows: np.ndarray, gap: float) -> np.ndarray:
    """``poly`` moved towards the nearest row, repeatedly, until the rows' minimum distance is about ``gap``.

    Each move is the nearest row's distance less ``gap``, so no row comes
    closer than ``gap`` (a row's distance changes by at most the move); the
    motion between rows may still cut into it.
    """
    for _ in range(6):
        d = shapely.distance(shapely.polygons(verify_mod.rectangles(rows, VEHICLE)), shapely.Polygon(poly))
        k = int(np.argmin(d))
        if d[k] == 0.0 or d[k] - gap <= 1e-15:
            break
        poly = snap(poly, rows[k], gap)
    return poly


@st.composite
def path_and_obstacles(draw):
    start = (draw(st.floats(6.0, 24.0)), draw(st.floats(5.0, 15.0)), draw(st.floats(-math.pi, math.pi)))
    dt = draw(st.sampled_from([0.05, 0.1, 0.25, 0.5, 1.0]))
    steer = st.one_of(st.sampled_from([0.0, 0.75, -0.75, 0.35]), st.floats(-0.75, 0.75))
    segs = draw(
        st.lists(st.tuples(st.sampled_from([1.0, -1.0, 0.5, -2.0]), steer, st.floats(0.5, 5.0)), min_size=1, max_size=3)
    )
    path = drive(start, segs, dt)
    if draw(st.integers(0, 3)) == 0:  # another planner's rows: no inputs, the arc through the rows
        path[:, 4:6] = 0.0
    rows = path[:, 1:4]
    polys = []
    for _ in range(draw(st.integers(1, 3))):
        r = rows[draw(st.integers(0, len(rows) - 1))]
        side = draw(st.sampled_from([1.0, -1.0])) * (VEHICLE.half_width + draw(st.floats(0.3, 5.0)))
        along = draw(st.floats(-3.0, 5.0))
        heading, normal = np.array([math.cos(r[2]), math.sin(r[2])]), np.array([-math.sin(r[2]), math.cos(r[2])])
        c = r[:2] + along * heading + side * normal
        w, h, a = draw(st.floats(0.05, 3.0)), draw(st.floats(0.05, 3.0)), draw(st.floats(0, math.pi))
        shape = draw(st.sampled_from(["box", "triangle", "spike"]))
        if shape == "box":
            pts = np.array([[-w, -h], [w, -h], [w, h], [-w, h]]) / 2
        elif shape == "triangle":
            pts = np.array([[-w, -h], [w, -h], [0.0, h]]) / 2
        else:  # a thin spike: its tip can reach into the bulge of a corner between rows
            pts = np.array([[0.0, 0.0], [w, 0.01], [w, -0.01]])
        rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        polys.append(pts @ rot.T + c)
    how = draw(st.sampled_from(["as drawn", "one row", "the path", "the path"]))
    gap = draw(st.one_of(st.sampled_from(GAPS), st.floats(0.0, 0.05)))
    if how == "one row":  # graze / touch one row; others may overlap
        polys[0] = snap(polys[0], rows[draw(st.integers(0, len(rows) - 1))], gap)
    elif how == "the path":  # no row closer than gap: a graze, or a cut between rows
        polys[0] = snap_to_path(polys[0], rows, gap)
    return path, polys


@pytest.mark.slow
@settings(max_examples=120, **SETTINGS)
@given(path_and_obstacles())
def test_fast_verification_matches_the_reference_on_random_paths_and_polygons(case):
    path, polys = case
    assert_same(path, polys)


@st.composite
def corner_cuts(draw):
    """Full-lock turns with rows 1 s apart and a spike at the outer front corner's arc between two rows."""
    k = math.tan(0.75) / WB
    sign = draw(st.sampled_from([1.0, -1.0]))
    v = draw(st.sampled_from([1.0, -1.0]))
    start = (10.0, 10.0, draw(st.floats(-math.pi, math.pi)))
    path = drive(start, [(v, sign * 0.75, 4.0)], dt=1.0)
    row = draw(st.integers(0, 3))
    p = path[row, 1:4]
    # Turn centre, and the outer front corner's circle around it.
    centre = p[:2] + sign * np.array([-math.sin(p[2]), math.cos(p[2])]) / k
    rects = verify_mod.rectangles(path[:, 1:4], VEHICLE)
    corner = int(np.argmax(np.hypot(*(rects[row] - centre).T)))
    radius = float(np.hypot(*(rects[row, corner] - centre)))
    a1 = math.atan2(*(rects[row, corner] - centre)[::-1])
    a2 = math.atan2(*(rects[row + 1, corner] - centre)[::-1])
    am = a1 + 0.5 * math.remainder(a2 - a1, 2 * math.pi)
    am += draw(st.floats(-0.1, 0.1))
    inward = draw(
        st.one_of(st.sampled_from([0.0, 1e-12, -1e-12, 1e-6, -1e-6, 1e-4, -1e-4, 0.01, -0.01]), st.floats(-0.05, 0.05))
    )
    u = np.array([math.cos(am), math.sin(am)])
    n = np.array([-u[1], u[0]])
    tip = centre + (radius - inward) * u
    base = tip + 1.0 * u
    return path, [np.array([tip, base + 0.005 * n, base - 0.005 * n])]


@pytest.mark.slow
@settings(max_examples=60, **SETTINGS)
@given(corner_cuts())
def test_fast_verification_matches_the_reference_on_corner_cuts(case):
    path, polys = case
    fast, ref = assert_same(path, polys)
    # Every row is clear of the spike unless it was pushed far in; a failure is the motion's, between rows.
    assert fast.check("collision").passed == ref.check("collision").passed


@pytest.mark.slow
@settings(max_examples=40, **SETTINGS)
@given(
    st.floats(0.2, 8.0),
    st.sampled_from(GAPS + [-1e-9, -1e-3]),
    st.sampled_from(["ymax", "ymin", "xmax"]),
    st.floats(-0.75, 0.75),
)
def test_fast_verification_matches_the_reference_along_the_map_edge(length, gap, side, delta):
    path = drive((8.0, 6.0, 0.0), [(1.0, delta, length)], dt=0.1)
    rects = verify_mod.rectangles(path[:, 1:4], VEHICLE)
    xmin, ymin, xmax, ymax = 0.0, 0.0, 30.0, 20.0
    if side == "ymax":
        ymax = float(rects[..., 1].max()) + gap
    elif side == "ymin":
        ymin = float(rects[..., 1].min()) - gap
    else:
        xmax = float(rects[..., 0].max()) + gap
    box = np.array([[20.0, 1.0], [21.0, 1.0], [21.0, 2.0], [20.0, 2.0]])
    assert_same(path, [box], (xmin, ymin, xmax, ymax))


def test_straight_drive_along_a_wall_ties_resolve_to_the_same_first_minimum(backend):
    # Clearance constant along the whole drive: the reported time is the first placement at the minimum.
    path = drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)], dt=0.1)
    top = 5.0 + VEHICLE.half_width + 0.05
    fast, _ = assert_same(path, [np.array([[0.0, top], [30.0, top], [30.0, top + 1], [0.0, top + 1]])])
    assert fast.passed and fast.min_clearance == pytest.approx(0.05, abs=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("gap, ok", [(1e-4, True), (1e-12, False), (0.0, False)])
def test_grazes_and_touches_match_the_reference_and_the_rules(gap, ok):
    path = drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)], dt=0.1)
    top = 5.0 + VEHICLE.half_width + gap
    fast, _ = assert_same(path, [np.array([[8.0, top], [12.0, top], [12.0, top + 1], [8.0, top + 1]])])
    assert fast.check("collision").passed is ok


@pytest.mark.skipif(kernels.VERIFY is None, reason="hastar_cli.native._verify not built")
def test_the_compiled_bounds_leave_almost_every_placement_to_the_bound(paper_result, paper_scenario):
    # The point of the exercise: on the paper path shapely is asked at a handful of placements (the minimum).
    rep = paper_result.verification
    assert rep.passed
    assert rep.distance_evaluations < rep.placements / 100


def test_paper_path_matches_the_reference(paper_result, paper_scenario, backend):
    sc = paper_scenario
    args = (
        paper_result.path,
        Vehicle.from_spec(sc.vehicle, sc.planner.max_steer),
        sc.map.polygons(),
        tuple(sc.map.bounds),
        sc.start.as_array(),
        sc.goal.as_array(),
        (sc.planner.goal_tolerance.position, sc.planner.goal_tolerance.heading),
        (-1,),
    )
    fast, ref = verify_path(*args), reference_verify_path(*args)
    assert decisions(fast) == decisions(ref) and same_minimum(fast, ref) and same_placements(fast, ref)
    if backend == "shapely":
        assert observable(fast) == observable(ref)


@pytest.mark.parametrize("chunk", [97, 5000])
def test_chunking_does_not_change_the_answer(monkeypatch, chunk, backend):
    # Several chunks of exact evaluations (each bounded on its own), or one.
    path = drive((8.0, 6.0, 0.3), [(1.0, 0.75, 3.0), (-1.0, -0.4, 3.0)], dt=0.25)
    post = snap(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]) + path[8, 1:3], path[8, 1:4], 2e-3)
    monkeypatch.setattr(sweep_mod, "CHUNK", chunk)
    assert_same(path, [post, post + [6.0, -3.0]])


@pytest.mark.slow
@settings(max_examples=30, **SETTINGS)
@given(path_and_obstacles())
def test_without_the_compiled_kernel_every_answer_is_the_reference_s(case):
    path, polys = case
    saved = kernels.VERIFY
    kernels.VERIFY = None
    try:
        assert_same(path, polys)
    finally:
        kernels.VERIFY = saved


def test_far_away_coordinates_fall_back_to_evaluating_every_placement(backend):
    # Rows 2e9 m from the map corner: the bound is not used, the answer is still the reference's.
    path = drive((2e9, 5.0, 0.0), [(1.0, 0.2, 3.0)], dt=0.1)
    fast, _ = assert_same(path, [np.array([[2e9 + 5, 7.0], [2e9 + 6, 7.0], [2e9 + 6, 8.0]])])
    assert not fast.check("bounds").passed  # off the map at once: no map-edge search or bisection counted
    assert fast.distance_evaluations >= fast.placements  # so every placement was evaluated exactly


@pytest.mark.slow
@pytest.mark.parametrize("count", [120, 400])
@pytest.mark.parametrize("gap", [0.0, 1e-4, 0.02])
def test_many_obstacles_use_windows_and_match_the_reference(count, gap):
    """More than FEW obstacles: the sweep looks up the near ones per window (one window for the path, or
    windows of WINDOW placements when that holds too many); the answer is the slow form's, bit for bit."""
    rng = np.random.default_rng(count)
    path = drive((3.0, 10.0, 0.0), [(1.0, 0.35, 3.0), (1.0, -0.35, 3.0), (1.0, 0.0, 2.0)], 0.1)
    xy = np.column_stack([rng.uniform(0.5, 29.5, count), rng.uniform(0.5, 19.5, count)])
    rects = verify_mod.rectangles(path[:, 1:4], VEHICLE).reshape(-1, 2)
    polys = []
    for x, y in xy:  # small squares, kept off the swept body by at least 0.3 m, one snapped to ``gap``
        sq = np.array([[x, y], [x + 0.2, y], [x + 0.2, y + 0.2], [x, y + 0.2]])
        if shapely.distance(shapely.MultiPoint(rects).convex_hull, shapely.Polygon(sq)) > 0.3:
            polys.append(sq)
    polys.append(snap(np.array([[0.0, 0.0], [0.4, 0.0], [0.4, 0.4], [0.0, 0.4]]), path[40, 1:4], gap))
    assert len(polys) > sweep_mod.FEW
    assert_same(path, polys)

"""Grid maps in the core: occupied cells are closed squares, measured exactly, and checked soundly.

* ``cell_clearance`` is the exact distance from cell centres to the nearest occupied square (brute force),
  and ``build_occupancy(cells=...)`` gives the same map as the same squares given as polygons;
* ``cell_rectangles`` covers exactly the occupied cells;
* random grids and poses: whenever the planner's check passes (footprint and centerline, single poses
  and whole motion primitives), no occupied square touches the body (shapely, at 5 mm steps);
* the paper lot as polygons and as its rasterized map_server map: both plan and verify, and the map's
  path verifies against the polygons too.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
import yaml
from conftest import PAPER, SCENARIOS, body_polygon
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from hastar_cli.geometry.cells import cell_clearance, cell_rectangles, rectangle_polygons
from hastar_cli.geometry.vehicle import Vehicle, arc_poses
from hastar_cli.planning.occupancy import GridSpec, build_occupancy
from hastar_cli.planning.planner import build_world, plan, pose_collides
from hastar_cli.planning.problem import GoalTolerance, PlannerSettings, Pose, Problem
from hastar_cli.scenario.loader import load_scenario
from hastar_cli.verify.path import verify_path

CASES = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def brute_clearance(occ: np.ndarray, res: float, cap: float) -> np.ndarray:
    ys, xs = np.nonzero(occ)
    ny, nx = occ.shape
    if len(xs) == 0:
        return np.full(occ.shape, cap)
    gy, gx = np.mgrid[0:ny, 0:nx]
    fx = np.maximum(0.0, np.abs(gx[..., None] - xs) - 0.5)
    fy = np.maximum(0.0, np.abs(gy[..., None] - ys) - 0.5)
    return np.minimum(res * np.sqrt(fx**2 + fy**2).min(axis=-1), cap)


grids = st.integers(1, 24).flatmap(
    lambda ny: st.integers(1, 24).flatmap(lambda nx: arrays(np.bool_, (ny, nx), elements=st.booleans()))
)


@CASES
@given(occ=grids, res=st.sampled_from([0.05, 0.1, 0.37, 1.0]), cap=st.floats(0.01, 4.0))
def test_cell_clearance_is_the_exact_distance_to_the_squares(occ, res, cap):
    got = cell_clearance(occ, res, cap)
    want = brute_clearance(occ, res, cap)
    assert np.allclose(got, want, rtol=1e-12, atol=1e-15)
    before = np.random.default_rng(occ.size).uniform(0.0, 2.0 * cap, occ.shape)
    into = before.copy()
    assert cell_clearance(occ, res, cap, into=into) is into  # lowered in place
    assert np.allclose(into, np.minimum(before, want), rtol=1e-12, atol=1e-15)


@CASES
@given(occ=grids)
def test_rectangles_cover_exactly_the_occupied_cells(occ):
    count = np.zeros(occ.shape, dtype=int)
    for x0, y0, x1, y1 in cell_rectangles(occ):
        assert x0 < x1 and y0 < y1
        count[y0:y1, x0:x1] += 1
    assert (count == occ).all()  # disjoint, and their union is the occupied cells


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), res=st.sampled_from([0.1, 0.25]))
def test_cells_build_the_same_map_as_their_squares_as_polygons(seed, res):
    rng = np.random.default_rng(seed)
    occ = rng.random((30, 40)) < rng.uniform(0.0, 0.1)
    grid = GridSpec(40 * res, 30 * res, res)
    polys = rectangle_polygons(cell_rectangles(occ), res)
    a = build_occupancy(grid, [], 0.9, cells=occ)
    b = build_occupancy(grid, polys, 0.9)
    assert (a.original == b.original).all() and (a.inflated == b.inflated).all()
    assert np.allclose(a.clearance, b.clearance, rtol=0, atol=1e-12)


# --------------------------------------------------------------------------- soundness on random grids

VEH = Vehicle(wheelbase=2.8, length=4.689, width=1.942, rear_overhang=0.929, max_steer=0.6)


def random_problem(seed: int, res: float, collision: str) -> Problem:
    rng = np.random.default_rng(seed)
    n = int(round(14.0 / res))
    occ = rng.random((n, n)) < rng.uniform(0.0005, 0.01)
    for _ in range(int(rng.integers(1, 5))):  # blobs and walls
        x0, y0 = rng.integers(0, n, 2)
        w, h = rng.integers(1, max(2, n // 4), 2)
        occ[y0 : y0 + h, x0 : x0 + w] = True
    bounds = (0.0, 0.0, n * res, n * res)
    settings_ = PlannerSettings(
        Q=((1.0, 0.0, 0.0), (0.0, 5.0, 0.0), (0.0, 0.0, 1.0)),
        K_A=0.1,
        speed=-1.0,
        duration=1.0,
        steering_angles=(-0.6, -0.3, 0.0, 0.3, 0.6),
        time_step=0.1,
        goal_tolerance=GoalTolerance(0.3, 0.05),
        max_expansions=10,
        time_limit=5.0,
        xy_cell=0.5,
        heading_cell=math.radians(5),
        collision=collision,
    )
    polys = tuple(rectangle_polygons(cell_rectangles(occ), res))
    return Problem(
        name="random",
        bounds=bounds,
        resolution=res,
        polygons=polys,
        vehicle=VEH,
        start=Pose(1.0, 1.0, 0.0),
        goal=Pose(2.0, 1.0, 0.0),
        planner=settings_,
        cells=occ,
        cells_from=0,
    )


def squares_touch(poses: np.ndarray, squares) -> bool:
    """Independent: does the body at any of these poses touch (or overlap) an occupied square or leave the map?"""
    bodies = [body_polygon(x, y, p, VEH) for x, y, p in poses]
    return bool(shapely.intersects(np.array(bodies, dtype=object)[:, None], squares[None, :]).any())


@pytest.mark.slow
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 2**31 - 1),
    res=st.sampled_from([0.1, 0.2, 1.0]),
    collision=st.sampled_from(["footprint", "centerline"]),
)
def test_whatever_passes_the_check_touches_no_occupied_square(seed, res, collision):
    problem = random_problem(seed, res, collision)
    world = build_world(problem)
    n = problem.cells.shape[0]
    squares = np.array(
        [shapely.Polygon(p) for p in problem.polygons]
        + [
            # the outside of the bounds, as four slabs
            shapely.box(-5, -5, 0, n * res + 5),
            shapely.box(n * res, -5, n * res + 5, n * res + 5),
            shapely.box(-5, -5, n * res + 5, 0),
            shapely.box(-5, n * res, n * res + 5, n * res + 5),
        ],
        dtype=object,
    )
    rng = np.random.default_rng(seed)
    poses = np.column_stack(
        [rng.uniform(0, n * res, 60), rng.uniform(0, n * res, 60), rng.uniform(-math.pi, math.pi, 60)]
    )
    prims = world.primitives
    for pose in poses:
        if pose_collides(world, pose):
            continue
        assert not squares_touch(pose[None, :], squares)
        # every primitive from here: the part the check lets through is clear all along (5 mm steps)
        prefix = world.checker.free_prefix(pose)
        for k, prim in enumerate(prims.primitives):
            m = int(prefix[k])
            if m == 0:
                continue
            s_end = prim.fine[m - 1]  # the last pose the check passed, vehicle frame
            length = abs(prim.speed) * problem.planner.duration * m / prims.n_fine
            kappa = prim.kappa
            dense = arc_poses(pose, np.sign(prim.speed) * np.linspace(0.0, length, int(length / 0.005) + 2), kappa)
            assert np.allclose(dense[-1, 2], pose[2] + s_end[2], atol=1e-9)
            assert not squares_touch(dense, squares), (k, m)


def test_the_property_above_is_not_vacuous():
    """Over a few seeds poses both pass and fail, and primitives are cut short: the check is exercised."""
    passed = failed = cut = 0
    for seed in range(6):
        for collision in ("footprint", "centerline"):
            world = build_world(random_problem(seed, 0.2, collision))
            rng = np.random.default_rng(seed)
            for _ in range(30):
                pose = np.array([rng.uniform(0, 14), rng.uniform(0, 14), rng.uniform(-3, 3)])
                if pose_collides(world, pose):
                    failed += 1
                    continue
                passed += 1
                cut += int((world.checker.free_prefix(pose) < world.primitives.n_fine).sum())
    assert passed > 10 and failed > 10 and cut > 10


# --------------------------------------------------------------------------- the paper lot both ways


def test_paper_lot_as_polygons_and_as_its_rasterized_map():
    polys_sc = load_scenario(PAPER)
    map_sc = load_scenario(SCENARIOS / "maps" / "paper_lot_map.yaml")
    assert map_sc.map.bounds == polys_sc.map.bounds and map_sc.map.resolution == polys_sc.map.resolution
    # the rasterized cells cover every polygon
    cover = shapely.union_all([shapely.Polygon(p) for p in map_sc.map.cell_polygons()])
    for p in polys_sc.map.polygons():
        assert cover.covers(shapely.Polygon(p))
    a, b = plan(polys_sc), plan(map_sc)
    assert a.status == b.status == "success"
    assert a.verification.passed and b.verification.passed
    # the map's path verifies against the map's squares (above) and against the polygons as drawn
    p = polys_sc.to_problem()
    rep = verify_path(
        b.path,
        p.vehicle,
        list(p.polygons),
        p.bounds,
        p.start.as_array(),
        p.goal.as_array(),
        (0.3, 0.05),
        (-1,),
    )
    assert rep.passed
    assert rep.min_clearance >= b.verification.min_clearance - 1e-9  # the squares cover the polygons


def test_padding_grows_the_checked_body_and_reports_both_clearances(tmp_path):
    text = (
        (SCENARIOS / "maps" / "paper_lot_map.yaml")
        .read_text()
        .replace(
            "vehicle: {wheelbase: 2.896, length: 4.878, width: 1.935}",
            "vehicle: {wheelbase: 2.896, length: 4.878, width: 1.935, padding: 0.05}",
        )
    )
    assert "padding: 0.05" in text
    from hastar_cli.scenario.loader import parse_scenario

    sc = parse_scenario(text, "padded", path=SCENARIOS / "maps" / "paper_lot_map.yaml")
    problem = sc.to_problem()
    assert problem.vehicle.width == 1.935 + 0.1 and problem.body.width == 1.935
    r = plan(sc)
    assert r.status == "success" and r.verification.passed
    assert r.extra["padding_m"] == 0.05
    assert r.extra["min_clearance_body_m"] >= r.verification.min_clearance + 0.05 - 1e-6


def test_a_rotated_map_plans_like_the_unrotated_one(tmp_path):
    """origin's yaw turns the map about its origin: the paper lot turned by 0.4 rad, start and goal turned
    with it, still plans and verifies (its cells then reach the planner as rotated rectangles)."""
    import shutil

    from hastar_cli.scenario.loader import load_scenario as load

    yaw = 0.4
    shutil.copy(SCENARIOS / "maps" / "paper_lot.pgm", tmp_path / "lot.pgm")
    ros = (SCENARIOS / "maps" / "paper_lot.yaml").read_text()
    (tmp_path / "lot.yaml").write_text(
        ros.replace("paper_lot.pgm", "lot.pgm").replace("origin: [0.0, -3.0, 0.0]", f"origin: [0.0, -3.0, {yaw}]")
    )

    def turn(x, y, psi):  # about the map's origin (0, -3)
        c, s = math.cos(yaw), math.sin(yaw)
        return c * x - s * (y + 3.0), s * x + c * (y + 3.0) - 3.0, psi + yaw

    sx, sy, sp = turn(22.0, 8.75, 0.0)
    gx, gy, gp = turn(13.65, 1.35, 1.5708)
    (tmp_path / "s.yaml").write_text(
        "map: {ros_map: lot.yaml}\n"
        f"start: {{x: {sx!r}, y: {sy!r}, psi: {sp!r}}}\ngoal: {{x: {gx!r}, y: {gy!r}, psi: {gp!r}}}\n"
    )
    sc = load(tmp_path / "s.yaml")
    assert sc.map.cell_mask() is None and len(sc.map.cell_polygons()) > 90  # rectangles + the outside parts
    r = plan(sc)
    assert r.status == "success" and r.verification.passed
    # and the path, turned back, verifies against the unrotated paper lot's polygons
    c, s = math.cos(-yaw), math.sin(-yaw)
    back = r.path.copy()
    back[:, 1] = c * r.path[:, 1] - s * (r.path[:, 2] + 3.0)
    back[:, 2] = s * r.path[:, 1] + c * (r.path[:, 2] + 3.0) - 3.0
    back[:, 3] = r.path[:, 3] - yaw
    back[0, 1:4] = (22.0, 8.75, 0.0)  # exactly the start (the turn rounds at 1e-15)
    p = load_scenario(PAPER).to_problem()
    rep = verify_path(
        back, p.vehicle, list(p.polygons), p.bounds, p.start.as_array(), p.goal.as_array(), (0.31, 0.051), (-1,)
    )
    assert rep.check("collision").passed, rep.check("collision").detail


def _coarse_wall_lot(tmp_path) -> Path:
    """A 1 m grid map (row 0 at the bottom): 60 x 20 m, a one-cell wall x in [20, 21], y in [0, 15]."""
    grid = np.zeros((20, 60), dtype=bool)
    grid[:15, 20] = True
    np.save(tmp_path / "wall.npy", grid)
    doc = {
        "name": "coarse_wall",
        "map": {"array": "wall.npy", "resolution": 1.0},
        "vehicle": {"wheelbase": 2.0, "length": 2.65, "width": 1.75, "rear_overhang": 0.325},
        "planner": {
            "speed": 1.0,
            "steering_angles": [-0.3217, 0.0, 0.3217],
            "collision": "footprint",
            "directions": "both",
            "heuristic": "max",
            "analytic_expansion": True,
            "max_expansions": 20000,
            "time_limit": 3600.0,  # the outcome, not the clock (the interpreted build is far slower)
        },
        "start": {"x": 5.0, "y": 5.0, "psi": 0.0},
        "goal": {"x": 40.0, "y": 5.0, "psi": 0.0},
    }
    path = tmp_path / "lot.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_a_one_cell_wall_of_a_coarse_map_is_in_the_heuristic(tmp_path):
    """On 1 m cells a cell's half-diagonal (0.71 m) exceeds the clearance a rear axle needs (0.325 m), so the
    map's own cells cannot tell a wall cell from a free one: the heuristic measures a finer copy of the map.
    Its value just before the wall counts the way round it (the straight line is 22 m, round the end 32.7 m);
    the plan finds the
    way round within a small budget and verifies."""
    from hastar_cli.planning.planner import search_setup

    sc = load_scenario(_coarse_wall_lot(tmp_path))
    world = build_world(sc.to_problem())
    h = search_setup(world, world.problem).heuristic
    inside = h.value(*world.to_local(np.array([20.5, 5.0, 0.0])))
    before = h.value(*world.to_local(np.array([18.0, 5.0, 0.0])))
    assert inside == math.inf and before > 2.0 * 28.0  # weight 2 x (round the wall's end ~32.7 m, less its offsets)
    r = plan(sc)
    assert r.status == "success" and r.verification.passed
    assert r.path[:, 2].max() > 15.0  # it went round the wall's end
    # plans sharing a world (a sweep's poses, retry stages) measure the finer map once
    (fine,) = [m for _, m in world.derived_maps.values()]
    again = plan(sc.to_problem(), world=world)
    (after,) = [m for _, m in world.derived_maps.values()]
    assert again.status == "success" and after is fine

"""Shared fixtures and an exact, independent path check used by several test files."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import settings

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
PAPER = SCENARIOS / "paper_reverse_parking.yaml"

# CI (CI=true, as .ci/run runs) replays a fixed seed so a run is deterministic; locally hypothesis
# explores new examples every run, so property tests keep finding things.  HYPOTHESIS_PROFILE overrides.
settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("dev", deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE") or ("ci" if os.environ.get("CI") else "dev"))
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def paper_scenario():
    from hastar_cli import load_scenario

    return load_scenario(PAPER)


@pytest.fixture(scope="session")
def paper_result(paper_scenario):
    from hastar_cli import plan

    return plan(paper_scenario)


def body_polygon(x: float, y: float, psi: float, vehicle) -> shapely.Polygon:
    """The vehicle rectangle at a rear-axle pose, built here independently of hastar's code."""
    rear = vehicle.rear_overhang if vehicle.rear_overhang is not None else (vehicle.length - vehicle.wheelbase) / 2
    front = vehicle.length - rear
    h = vehicle.width / 2
    c, s = math.cos(psi), math.sin(psi)
    pts = [(x + c * a - s * b, y + s * a + c * b) for a, b in ((-rear, -h), (front, -h), (front, h), (-rear, h))]
    return shapely.Polygon(pts)


def exact_path_check(path: np.ndarray, scenario, substeps: int = 20, obstacles: list | None = None) -> float:
    """Independent check: rectangles at every row and ``substeps`` exact-arc steps between rows.

    Returns the minimum clearance to the original polygons (or ``obstacles``, shapely geometries read by the
    caller, e.g. a grid map's cells from its image) and the map bounds; asserts the kinematic rules (curvature
    within the limit, no sideways motion, direction of travel allowed by the scenario's speed and
    ``directions``).  A polygon that encloses no area (a wall drawn as a line) is its edges.
    """
    v = scenario.vehicle
    L = v.wheelbase
    kmax = math.tan(max(abs(d) for d in scenario.planner.steering_angles)) / L
    if obstacles is None:
        obstacles = []
        for ob in scenario.map.obstacles:
            if isinstance(ob, list):
                ring = shapely.Polygon(ob) if len(ob) >= 3 else None
                obstacles.append(ring if ring is not None and ring.area > 0 else shapely.LineString(ob + ob[:1]))
            else:
                c, s = math.cos(ob.heading), math.sin(ob.heading)
                ln, wd = ob.size
                pts = [
                    (ob.center[0] + c * a - s * b, ob.center[1] + s * a + c * b)
                    for a, b in ((-ln / 2, -wd / 2), (ln / 2, -wd / 2), (ln / 2, wd / 2), (-ln / 2, wd / 2))
                ]
                obstacles.append(shapely.Polygon(pts))
    # One tree of them all, no union (a union drops zero-area geometries): touching = distance 0.
    tree = shapely.STRtree(obstacles) if obstacles else None
    xmin, ymin, xmax, ymax = scenario.map.bounds
    box = shapely.box(xmin, ymin, xmax, ymax)
    worst = math.inf
    for i in range(len(path)):
        t, x, y, psi, speed, delta = path[i]
        steps = [(x, y, psi)]
        if i + 1 < len(path):
            dt = path[i + 1, 0] - t
            k = math.tan(delta) / L
            assert abs(k) <= kmax + 1e-9
            for j in range(1, substeps):
                s_ = speed * dt * j / substeps
                if k == 0:
                    steps.append((x + s_ * math.cos(psi), y + s_ * math.sin(psi), psi))
                else:
                    steps.append(
                        (
                            x + (math.sin(psi + k * s_) - math.sin(psi)) / k,
                            y - (math.cos(psi + k * s_) - math.cos(psi)) / k,
                            psi + k * s_,
                        )
                    )
            # The arc from this row must reach the next row (kinematics held, no sideways motion).
            s_ = speed * dt
            if k == 0:
                nxt = (x + s_ * math.cos(psi), y + s_ * math.sin(psi), psi)
            else:
                nxt = (
                    x + (math.sin(psi + k * s_) - math.sin(psi)) / k,
                    y - (math.cos(psi + k * s_) - math.cos(psi)) / k,
                    psi + k * s_,
                )
            assert math.hypot(nxt[0] - path[i + 1, 1], nxt[1] - path[i + 1, 2]) < 1e-6
            assert abs(nxt[2] - path[i + 1, 3]) < 1e-6
            from hastar_cli.planning.planner import directions_of

            assert int(np.sign(speed)) in directions_of(scenario.planner)
        for px, py, pp in steps:
            body = body_polygon(px, py, pp, v)
            assert box.contains(body), f"vehicle leaves the map at row {i}"
            if tree is not None:
                d = float(tree.query_nearest(body, return_distance=True)[1].min())
                assert d > 0.0, f"vehicle touches an obstacle at row {i}"
                worst = min(worst, d)
            worst = min(worst, body.exterior.distance(box.exterior))
    return worst


def assert_same_text(got: str, want: str, name: str) -> None:
    """Fail with the first differing line (number, got, wanted), not only "not equal"."""
    if got == want:
        return
    g, w = got.splitlines(), want.splitlines()
    for i, (a, b) in enumerate(zip(g, w), start=1):
        if a != b:
            raise AssertionError(f"{name} differs first at line {i}:\n  got    {a!r}\n  wanted {b!r}")
    raise AssertionError(f"{name}: {len(g)} lines, wanted {len(w)} (the first {min(len(g), len(w))} agree)")

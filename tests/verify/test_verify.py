"""Exact verification against hand-made paths: each failure is named by its check.

The vehicle is the default (Table 3): wheelbase 2.896 m, length 4.878 m, width
1.935 m, rear overhang 0.991 m, so the body spans x in [-0.991, 3.887] and
y in [-0.9675, 0.9675] around the rear axle at heading 0.  Steering limit
0.75 rad: max curvature tan(0.75) / 2.896 = 0.3217 1/m.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.geometry.vehicle import Vehicle, arc_poses, curvature
from hastar_cli.io.folders import PATH_HEADER, csv_text
from hastar_cli.planning.planner import directions_of, plan
from hastar_cli.scenario.loader import parse_scenario
from hastar_cli.verify import path as verify_mod
from hastar_cli.verify.path import STEP, body_clearance, verify_path

HW = 1.935 / 2  # half width
REAR, FRONT = 0.991, 2.896 + 0.991  # rear overhang; rear axle to front bumper


def scenario(obstacles: str = "[]", speed: float = 1.0, start=(5.0, 5.0, 0.0), goal=(15.0, 5.0, 0.0)):
    return parse_scenario(
        f"""
map: {{bounds: [0, 0, 30, 12], resolution: 0.1, obstacles: {obstacles}}}
planner: {{speed: {speed}}}
start: {{x: {start[0]}, y: {start[1]}, psi: {start[2]}}}
goal: {{x: {goal[0]}, y: {goal[1]}, psi: {goal[2]}}}
""",
        "test.yaml",
    )


def drive(start, segments, dt=0.1):
    """Rows t, x, y, psi, v, delta for constant-input segments [(v, delta, seconds)], exact arcs."""
    rows = [[0.0, *start, 0.0, 0.0]]
    pose = np.array(start, dtype=float)
    t = 0.0
    wb = 2.896
    for v, delta, dur in segments:
        n = int(round(dur / dt))
        rows[-1][4:6] = [v, delta]
        poses = arc_poses(pose, v * dt * np.arange(1, n + 1), float(curvature(delta, wb)))
        for p in poses:
            t += dt
            rows.append([t, *p, v, delta])
        pose = poses[-1]
    return np.array(rows)


def check(sc, path):
    spec = sc.planner
    vehicle = Vehicle.from_spec(sc.vehicle, spec.max_steer)
    return verify_path(
        path,
        vehicle,
        sc.map.polygons(),
        tuple(sc.map.bounds),
        sc.start.as_array(),
        sc.goal.as_array(),
        (spec.goal_tolerance.position, spec.goal_tolerance.heading),
        directions_of(spec),
    )


def failed(rep) -> set[str]:
    return {c.name for c in rep.failures()}


def box(x0, y0, x1, y1) -> str:
    return f"[[{x0}, {y0}], [{x1}, {y0}], [{x1}, {y1}], [{x0}, {y1}]]"


# ---------------------------------------------------------------- passing paths


def test_straight_drive_passes_with_hand_computed_clearance():
    sc = scenario(start=(6.0, 5.0, 0.0), goal=(16.0, 5.0, 0.0))
    rep = check(sc, drive((6.0, 5.0, 0.0), [(1.0, 0.0, 10.0)]))
    assert rep.passed, rep.failures()
    assert [c.name for c in rep.checks] == list(verify_mod.CHECK_NAMES)
    # Nearest thing is the bottom map edge, 5 - half width (the rear bumper is 6 - 0.991 from x = 0).
    assert rep.min_clearance == pytest.approx(5.0 - HW, abs=1e-12)
    assert rep.min_clearance_to == "map edge"


@pytest.mark.slow
def test_graze_passes_and_reports_the_tiny_clearance():
    gap = 1e-4  # far below STEP: only the bisection can prove it
    top = 5.0 + HW + gap
    sc = scenario(f"[{box(8, top, 12, top + 1)}]")
    rep = check(sc, drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)]))
    assert rep.passed, rep.failures()
    assert rep.min_clearance == pytest.approx(gap, abs=1e-9)
    assert rep.min_clearance_to == "obstacle"
    assert gap < STEP / 2  # the old "min clearance > STEP/2" rule would have refused this path


@pytest.mark.slow
def test_graze_too_close_to_prove_fails_as_collision():
    top = 5.0 + HW + 1e-12  # positive at every placement, but no finite bisection can prove it
    sc = scenario(f"[{box(8, top, 12, top + 1)}]")
    rep = check(sc, drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)]))
    assert failed(rep) == {"collision"}
    assert "cannot be proven positive" in rep.check("collision").detail


def test_touch_fails_as_collision():
    top = 5.0 + HW  # the obstacle's lower edge lies exactly on the vehicle's left side
    sc = scenario(f"[{box(8, top, 12, top + 1)}]")
    rep = check(sc, drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)]))
    assert failed(rep) == {"collision"}
    assert rep.min_clearance == 0.0
    assert "touches an obstacle" in rep.check("collision").detail


def test_overlap_fails_as_collision_and_names_the_first_contact():
    sc = scenario(f"[{box(12, 4, 13, 6)}]")  # a post in the lane at x = 12: the front bumper hits it
    rep = check(sc, drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)]))
    assert failed(rep) == {"collision"}
    # The bumper (x + 3.887) reaches 12 when the rear axle is at 8.113: t = 3.113 s.
    detail = rep.check("collision").detail
    t = float(detail.split("t = ")[1].split(" s")[0])
    assert 3.113 - 0.01 <= t <= 3.113 + 0.01


def _corner_bulge_obstacle(inward: float):
    """A thin spike whose tip sits where the outer front corner bulges between two sparse rows.

    Full-lock left turn, rows 1 s apart (1 m of arc, 0.32 rad each): the outer
    (right) front corner moves on a circle of radius sqrt((R + w/2)^2 + a^2)
    around the turn centre; half way between two rows it is outside the chord
    joining its row positions by the sagitta (about 7 cm).
    """
    wb, k = 2.896, math.tan(0.75) / 2.896
    start = (5.0, 3.0, 0.0)
    path = drive(start, [(1.0, 0.75, 3.0)], dt=1.0)
    centre = np.array([start[0], start[1] + 1 / k])
    corner = np.array([FRONT, -HW])
    radius = float(np.hypot(1 / k + HW, FRONT))

    # Angle of the corner (about the centre) at row 1 and row 2 -> tip half way, slightly inside.
    def corner_at(p):
        c, s = math.cos(p[2]), math.sin(p[2])
        return np.array([p[0] + c * corner[0] - s * corner[1], p[1] + s * corner[0] + c * corner[1]])

    a1 = math.atan2(*(corner_at(path[1, 1:4]) - centre)[::-1])
    a2 = math.atan2(*(corner_at(path[2, 1:4]) - centre)[::-1])
    am = 0.5 * (a1 + a2)
    u = np.array([math.cos(am), math.sin(am)])
    tip = centre + (radius - inward) * u
    # Spike pointing at the turn centre, 1 cm wide, 1 m long outward.
    n = np.array([-u[1], u[0]])
    base = tip + 1.0 * u
    poly = np.array([tip, base + 0.005 * n, base - 0.005 * n])
    return path, poly, wb


def test_corner_cut_between_rows_is_caught():
    path, poly, _ = _corner_bulge_obstacle(inward=0.01)
    txt = "[" + str(poly.tolist()) + "]"
    sc = scenario(txt, start=tuple(path[0, 1:4]), goal=tuple(path[-1, 1:4]))
    vehicle = Vehicle.from_spec(sc.vehicle, 0.75)
    # Every row is clear of the spike ...
    rows_clear = body_clearance(path[:, 1:4], vehicle, [poly], (0, 0, 30, 12))
    assert (rows_clear > 0.02).all()
    # ... but the motion between rows 1 and 2 sweeps the outer front corner through it.
    rep = check(sc, path)
    assert failed(rep) == {"collision"}
    t = float(rep.check("collision").detail.split("t = ")[1].split(" s")[0])
    assert 1.0 < t < 2.0


def test_corner_just_outside_the_bulge_passes():
    # The same spike pulled 1 cm outside the corner's circle: clear, and the clearance is about 1 cm.
    path, poly, _ = _corner_bulge_obstacle(inward=-0.01)
    sc = scenario("[" + str(poly.tolist()) + "]", start=tuple(path[0, 1:4]), goal=tuple(path[-1, 1:4]))
    rep = check(sc, path)
    assert rep.passed, rep.failures()
    assert rep.min_clearance == pytest.approx(0.01, abs=1e-5)


# ---------------------------------------------------------------- kinematic failures, each named


def test_leaving_the_map_fails_bounds_only():
    sc = scenario(goal=(29.0, 5.0, 0.0))
    rep = check(sc, drive((5.0, 5.0, 0.0), [(1.0, 0.0, 24.0)]))  # the front bumper passes x = 30
    assert failed(rep) == {"bounds"}
    assert "leaves the map" in rep.check("bounds").detail
    assert rep.min_clearance < 0
    # The bumper reaches x = 30 when the rear axle is at 26.113: t = 21.113 s.
    t = float(rep.check("bounds").detail.split("t = ")[1].split(" s")[0])
    assert t == pytest.approx(21.113, abs=0.01)


def test_sideways_motion_fails_no_sideways():
    sc = scenario(goal=(5.0, 6.0, 0.0))
    path = np.array([[0.1 * i, 5.0, 5.0 + 0.1 * i, 0.0, 1.0, 0.0] for i in range(11)])  # crab walk
    rep = check(sc, path)
    assert "no_sideways" in failed(rep)
    assert failed(rep) <= {"no_sideways", "direction"}  # a pure sideways step has no forward component


def test_sideways_drift_on_forward_motion_fails_only_no_sideways():
    sc = scenario(goal=(15.0, 5.5, 0.0))
    path = np.array([[0.1 * i, 5.0 + 0.1 * i, 5.0 + 0.005 * i, 0.0, 1.0, 0.0] for i in range(101)])
    assert failed(check(sc, path)) == {"no_sideways"}


def test_too_sharp_a_turn_fails_curvature_only():
    path = drive((5.0, 3.0, 0.0), [(1.0, 0.9, 3.0)])  # 0.9 rad of steering > the 0.75 limit
    path[:, 5] = 0.75  # the column claims the limit; the geometry says otherwise
    sc = scenario(start=tuple(path[0, 1:4]), goal=tuple(path[-1, 1:4]))
    rep = check(sc, path)
    assert failed(rep) == {"curvature"}
    k = math.tan(0.9) / 2.896
    assert f"{0.3217:.4f}" in rep.check("curvature").detail
    assert k > 0.3217


def test_steering_column_above_the_limit_fails_steering():
    path = drive((5.0, 3.0, 0.0), [(1.0, 0.9, 3.0)])
    sc = scenario(start=tuple(path[0, 1:4]), goal=tuple(path[-1, 1:4]))
    assert failed(check(sc, path)) == {"steering", "curvature"}


def test_forward_motion_in_a_reverse_only_scenario_fails_direction():
    sc = scenario(speed=-1.0)
    rep = check(sc, drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)]))
    assert failed(rep) == {"direction"}
    assert "reverse only" in rep.check("direction").detail


def test_reverse_motion_in_a_reverse_only_scenario_passes():
    sc = scenario(speed=-1.0, start=(15.0, 5.0, 0.0), goal=(5.0, 5.0, 0.0))
    assert check(sc, drive((15.0, 5.0, 0.0), [(-1.0, 0.0, 10.0)])).passed


def test_wrong_start_fails_start_only():
    sc = scenario(start=(4.5, 5.0, 0.0), goal=(15.0, 5.0, 0.0))
    rep = check(sc, drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)]))
    assert failed(rep) == {"start"}
    assert "0.5 m" in rep.check("start").detail


def test_missing_the_goal_fails_goal_only():
    sc = scenario(goal=(16.0, 5.0, 0.0))  # the path ends at x = 15, 1 m short; tolerance 0.3 m
    rep = check(sc, drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)]))
    assert failed(rep) == {"goal"}
    assert "1.0000 m" in rep.check("goal").detail


def test_goal_heading_outside_tolerance_fails_goal():
    sc = scenario(goal=(15.0, 5.0, 0.1))  # heading tolerance 0.05 rad
    assert failed(check(sc, drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)]))) == {"goal"}


def test_time_not_increasing_fails_time():
    path = drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)])
    path[50, 0] = path[49, 0]
    assert "time" in failed(check(scenario(), path))


def test_nan_rows_fail_format():
    path = drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)])
    path[3, 2] = np.nan
    rep = check(scenario(), path)
    assert failed(rep) == {"format"} and not rep.passed


# ---------------------------------------------------------------- another planner's rows


def _s_curve_with_box():
    exact = drive((5.0, 3.0, 0.0), [(1.0, 0.5, 3.0), (1.0, -0.5, 3.0)], dt=0.01)
    vehicle = Vehicle.from_spec(scenario().vehicle, 0.75)
    top = float(verify_mod.rectangles(exact[:, 1:4], vehicle)[..., 1].max()) + 0.05  # 5 cm above the swept body
    sc = scenario(f"[{box(4, top, 20, top + 1)}]", start=tuple(exact[0, 1:4]), goal=tuple(exact[-1, 1:4]))
    return exact, sc


def test_foreign_rows_on_arcs_without_inputs_use_the_arc_through_the_rows():
    # An S-shaped drive sampled at irregular times (a row where the steering flips), v and delta left at 0.
    exact, sc = _s_curve_with_box()
    keep = sorted(set(np.r_[0, np.cumsum(np.resize([37, 11, 52, 23], 20))].tolist()) | {300, 600})
    keep = [k for k in keep if k <= 600]
    foreign = exact[keep].copy()
    foreign[:, 4:6] = 0.0
    ours, theirs = check(sc, exact), check(sc, foreign)
    assert ours.passed and theirs.passed, theirs.failures()
    assert ours.min_clearance == pytest.approx(0.05, abs=1e-6)
    # The arcs through the rows are the true motion: the same clearance as the dense exact path.
    assert theirs.min_clearance == pytest.approx(ours.min_clearance, abs=1e-6)
    assert "not one arc" not in theirs.check("collision").detail


def test_foreign_rows_straddling_a_steering_change_are_reconstructed_and_say_so():
    exact, sc = _s_curve_with_box()
    foreign = exact[::37].copy()  # row 296 then 333: the flip at 300 falls inside a step
    foreign = np.vstack([foreign, exact[-1:]])
    foreign[:, 4:6] = 0.0
    rep = check(sc, foreign)
    assert rep.passed, rep.failures()  # not "sideways": a car can make that step
    assert "1 step(s) are not one arc" in rep.check("collision").detail
    assert rep.min_clearance == pytest.approx(0.05, abs=0.01)


def test_foreign_clothoid_rows_pass_with_small_residuals():
    # Steering swept continuously from 0 to 0.6 rad: no step is exactly an arc.
    t = np.linspace(0.0, 5.0, 51)
    fine_t = np.linspace(0.0, 5.0, 50001)
    delta = 0.12 * fine_t
    psi = np.concatenate([[0.0], np.cumsum(np.tan(delta[:-1]) / 2.896 * np.diff(fine_t))])
    x = 5.0 + np.concatenate([[0.0], np.cumsum(np.cos(psi[:-1]) * np.diff(fine_t))])
    y = 3.0 + np.concatenate([[0.0], np.cumsum(np.sin(psi[:-1]) * np.diff(fine_t))])
    rows = np.column_stack([t, x[::1000], y[::1000], psi[::1000], np.ones(51), 0.12 * t])
    sc = scenario(start=tuple(rows[0, 1:4]), goal=tuple(rows[-1, 1:4]))
    rep = check(sc, rows)
    assert rep.passed, rep.failures()


def test_non_arc_steps_are_interpolated_linearly_and_still_collision_checked():
    # A crab walk (no car can do it) across a wall: no_sideways fails, and the
    # straight-line interpolation between the two rows still finds the wall.
    sc = scenario(f"[{box(4, 7.0, 12, 7.02)}]", goal=(5.0, 9.0, 0.0))
    path = np.array([[0.0, 5.0, 5.0, 0.0, 1.0, 0.0], [1.0, 5.0, 9.0, 0.0, 1.0, 0.0]])
    vehicle = Vehicle.from_spec(sc.vehicle, 0.75)
    assert (body_clearance(path[:, 1:4], vehicle, sc.map.polygons(), (0, 0, 30, 12)) > 0).all()
    rep = check(sc, path)
    assert {"no_sideways", "collision"} <= failed(rep)


# ---------------------------------------------------------------- hastar's own path


@pytest.fixture(scope="module")
def paper_plan():
    from hastar_cli.scenario.loader import load_scenario

    sc = load_scenario("scenarios/paper_reverse_parking.yaml")
    return sc, plan(sc)


@pytest.mark.slow
def test_planned_paper_path_is_verified_and_its_clearance_matches_a_dense_check(paper_plan):
    sc, res = paper_plan
    assert res.status == "success" and res.verification.passed
    # Brute force: the rectangle every 1 mm of rear-axle arc along the exact primitives.
    path = res.path
    vehicle = Vehicle.from_spec(sc.vehicle, sc.planner.max_steer)
    dense = []
    for i in range(len(path) - 1):
        s = path[i, 4] * (path[i + 1, 0] - path[i, 0])
        n = int(abs(s) / 0.001) + 1
        dense.append(arc_poses(path[i, 1:4], s * np.arange(n) / n, float(curvature(path[i, 5], 2.896))))
    dense = np.concatenate(dense)
    brute = body_clearance(dense, vehicle, sc.map.polygons(), tuple(sc.map.bounds)).min()
    assert res.verification.min_clearance <= brute + 1e-12
    assert res.verification.min_clearance == pytest.approx(brute, abs=0.002)


def test_plan_marks_a_path_that_fails_verification(paper_plan, monkeypatch):
    # If the planner ever returned a colliding path, status says so (exit 1), never success.
    import hastar_cli.planning.planner as planner_mod

    sc, _ = paper_plan
    real = planner_mod.verify_path

    def strict(*a, **k):
        rep = real(*a, **k)
        rep.checks.append(verify_mod.Check("collision", False, "forced"))
        return rep

    monkeypatch.setattr(planner_mod, "verify_path", strict)
    res = plan(sc)
    assert res.status == "verification_failed"
    assert "forced" in res.reason


def test_cli_plan_exits_1_on_a_failed_verification(paper_plan, monkeypatch, tmp_path):
    import json

    import hastar_cli.planning.planner as planner_mod

    real = planner_mod.verify_path

    def strict(*a, **k):
        rep = real(*a, **k)
        rep.checks[-1] = verify_mod.Check("collision", False, "forced failure")
        return rep

    monkeypatch.setattr(planner_mod, "verify_path", strict)
    out = tmp_path / "out"
    r = CliRunner().invoke(app, ["plan", "scenarios/paper_reverse_parking.yaml", "--out", str(out), "--no-render"])
    assert r.exit_code == 1
    assert r.stdout.startswith("verification_failed: ") and "collision: forced failure" in r.stdout
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "verification_failed" and summary["verified"] is False
    assert not (out / "path.csv").exists() and (out / "partial_path.csv").exists()


# ---------------------------------------------------------------- the CLI


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.fixture()
def verify_files(tmp_path):
    scen = _write(
        tmp_path,
        "s.yaml",
        f"""
map: {{bounds: [0, 0, 30, 12], resolution: 0.1, obstacles: [{box(12, 4, 13, 6)}]}}
planner: {{speed: 1.0}}
start: {{x: 5.0, y: 5.0, psi: 0.0}}
goal: {{x: 7.0, y: 5.0, psi: 0.0}}
""",
    )
    good = _write(tmp_path, "good.csv", csv_text(PATH_HEADER, drive((5.0, 5.0, 0.0), [(1.0, 0.0, 2.0)])))
    bad = drive((5.0, 5.0, 0.0), [(1.0, 0.0, 10.0)])
    bad_csv = _write(tmp_path, "bad.csv", csv_text(PATH_HEADER, bad))
    return scen, good, bad_csv


def test_cli_verify_exit_codes(verify_files, tmp_path):
    scen, good, bad = verify_files
    r = CliRunner().invoke(app, ["verify", str(scen), str(good)])
    assert r.exit_code == 0, r.output
    assert "PASS  collision" in r.output and r.output.strip().endswith("verified")
    assert "min clearance" in r.output
    r = CliRunner().invoke(app, ["verify", str(scen), str(bad)])
    assert r.exit_code == 1
    assert "FAIL  collision" in r.output and "FAIL  goal" in r.output
    assert "NOT verified: goal, collision" in r.output


@pytest.mark.slow
@pytest.mark.parametrize(
    "content, expect",
    [
        (None, "no such file"),
        ("", "the file is empty"),
        ("a,b,c\n1,2,3\n", "missing column(s) t, x, y, psi, v, delta"),
        ("t,x,y,psi,v,delta\n", "no data rows"),
        ("t,x,y,psi,v,delta\n0,1,2,3,4\n", "line 2: expected 6 values, found 5"),
        ("t,x,y,psi,v,delta\n0,1,2,3,4,abc\n", "line 2, column delta: not a number ('abc')"),
        ("t,x,y,psi,v,delta\n0,1,2,nan,4,0\n", "line 2, column psi: nan is not a finite number"),
        (b"t,x,y,psi,v,delta\n0,1,2,\xff,4,0\n", "not valid UTF-8"),
        ("dir", "is a directory"),
    ],
)
def test_cli_verify_bad_csv_exits_2_with_one_line(verify_files, tmp_path, content, expect):
    scen, _, _ = verify_files
    target = tmp_path / "p.csv"
    if content == "dir":
        target.mkdir()
    elif isinstance(content, bytes):
        target.write_bytes(content)
    elif content is not None:
        target.write_text(content)
    r = CliRunner().invoke(app, ["verify", str(scen), str(target)])
    assert r.exit_code == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(str(target)) and expect in lines[0], r.stderr
    assert "Traceback" not in r.stderr + r.stdout


def test_cli_verify_bad_scenario_exits_2(verify_files, tmp_path):
    _, good, _ = verify_files
    scen = _write(tmp_path, "bad.yaml", "map: {bounds: [0, 0, 1, 1], resolution: 0.1}\nstart: 3\n")
    r = CliRunner().invoke(app, ["verify", str(scen), str(good)])
    assert r.exit_code == 2 and r.stderr.count("\n") == 1 and str(scen) in r.stderr


def test_a_path_far_off_the_map_is_refused_quickly():
    sc = scenario()
    path = np.array([[0.0, 5.0, 5.0, 0.0, 1.0, 0.0], [1.0, 1e7, 5.0, 0.0, 1.0, 0.0]])
    rep = check(sc, path)
    assert "bounds" in failed(rep) and "collision" in failed(rep)
    assert "row 1 (rear axle x = 1e+07, y = 5.000) is outside it" in rep.check("bounds").detail
    assert "more than 2,000,000" in rep.check("collision").detail


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

finite = st.floats(allow_nan=False, allow_infinity=False)
near = st.floats(min_value=-40, max_value=40)


@pytest.mark.slow
@settings(max_examples=150, derandomize=True, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.one_of(near, finite),
            st.one_of(near, finite),
            st.one_of(near, finite),
            st.one_of(near, finite),
            st.one_of(near, finite),
            st.one_of(near, finite),
        ),
        min_size=1,
        max_size=8,
    )
)
def test_any_finite_rows_give_a_report_and_never_a_false_pass(rows):
    sc = scenario(f"[{box(8, 7, 12, 9)}]")
    path = np.array(rows, dtype=float)
    path[:, 0] = np.arange(len(path)) * 0.5  # keep time valid so the geometry checks are exercised
    rep = check(sc, path)
    assert [c.name for c in rep.checks] == list(verify_mod.CHECK_NAMES)
    if rep.check("collision").passed and rep.check("bounds").passed:
        assert math.isfinite(rep.min_clearance) and rep.min_clearance > 0
        # Spot check: every row really is clear, computed independently with plain shapely objects.
        import shapely

        vehicle = Vehicle.from_spec(sc.vehicle, 0.75)
        lot, wall = shapely.box(0, 0, 30, 12), shapely.box(8, 7, 12, 9)
        for rect in verify_mod.rectangles(path[:, 1:4], vehicle):
            body = shapely.Polygon(rect)
            assert lot.contains(body) and body.distance(wall) > 0


# ---------------------------------------------------------------- far from the origin


def far_scenario(off: float, start, goal):
    """The empty 30 x 12 m lot moved by (off, -off); start and goal given in the unmoved frame."""
    start, goal = [float(v) for v in start], [float(v) for v in goal]
    return parse_scenario(
        f"""
map: {{bounds: [{off!r}, {-off!r}, {off + 30!r}, {-off + 12!r}], resolution: 0.1, obstacles: []}}
planner: {{speed: 1.0}}
start: {{x: {start[0] + off!r}, y: {start[1] - off!r}, psi: {start[2]!r}}}
goal: {{x: {goal[0] + off!r}, y: {goal[1] - off!r}, psi: {goal[2]!r}}}
""",
        "far.yaml",
    )


@pytest.mark.parametrize("off", [4.48e9, 8.72e9, 9.9e11])
def test_rows_rounded_far_from_the_origin_pass_and_a_sharper_turn_still_fails(off):
    # A path computed in a local frame and written far away is rounded to the float64 grid there (1.9e-6 m
    # at 8.7e9 m, as in TPCAP cases 13-15; 1.2e-4 m at 1e12 m): a turn at exactly the steering limit must
    # pass, one 1.3 % sharper (0.76 rad for 0.75) must still fail, and so must sideways drift.
    for delta, expect in ((0.75, set()), (0.76, {"curvature", "steering"})):
        local = drive((5.0, 3.0, 0.0), [(1.0, delta, 3.0)])
        path = local.copy()
        path[:, 1] += off
        path[:, 2] -= off
        sc = far_scenario(off, tuple(local[0, 1:4]), tuple(local[-1, 1:4]))
        path[0, 1:4] = sc.start.as_array()  # the first row is the start as the file holds it
        rep = check(sc, path)
        assert failed(rep) == expect, (delta, [(c.name, c.detail) for c in rep.failures()])
    drift = np.array([[0.1 * i, 5.0 + 0.1 * i, 5.0 + 0.002 * i, 0.0, 1.0, 0.0] for i in range(101)])
    sc = far_scenario(off, tuple(drift[0, 1:4]), tuple(drift[-1, 1:4]))
    drift[:, 1] += off
    drift[:, 2] -= off
    drift[0, 1:4] = sc.start.as_array()
    assert "no_sideways" in failed(check(sc, drift))


# ---------------------------------------------------------------- travel: the rows' own v and t


def test_rows_that_stand_still_while_their_v_drives_fail_travel():
    """v = 2 m/s for 1 s, the pose unmoved, a wall 0.6 m ahead: the inputs would drive into it."""
    sc = scenario(f"[{box(5.0 + FRONT + 0.6, 3, 9.6 + FRONT, 7)}]", speed=2.0, goal=(5.0, 5.0, 0.0))
    rows = np.array([[0.0, 5.0, 5.0, 0.0, 2.0, 0.0], [1.0, 5.0, 5.0, 0.0, 2.0, 0.0]])
    rep = check(sc, rows)
    assert failed(rep) == {"travel"} and not rep.passed
    assert "|v| dt = 2 m, the rows move 0 m" in rep.check("travel").detail


def test_a_path_whose_times_disagree_with_its_speeds_fails_travel_and_the_true_one_passes():
    path = drive((5.0, 5.0, 0.0), [(1.0, 0.3, 4.0), (1.0, -0.2, 4.0)])
    sc = scenario(goal=tuple(path[-1, 1:4]))
    assert check(sc, path).passed and check(sc, path).check("travel").passed
    slow = path.copy()
    slow[5:, 0] += 0.5  # one step takes 0.6 s at 1 m/s but covers 0.1 m
    rep = check(sc, slow)
    assert failed(rep) == {"travel"} and "rows 4" in rep.check("travel").detail
    fast = path.copy()
    fast[:, 4] *= 3.0  # 3 m/s for 0.1 s steps of 0.1 m
    assert failed(check(sc, fast)) == {"travel"}
    placeholder = path.copy()
    placeholder[:, 4] = 0.0  # another planner's zeros: not judged
    assert check(sc, placeholder).check("travel").passed


def test_a_speed_profile_between_two_rows_passes_travel():
    """A trajectory's rows give the speed at each row: a step accelerating from 0 to 1 m/s in 0.2 s covers 0.1 m,
    between 0 and 0.2 m."""
    rows = np.array([[0.0, 5.0, 5.0, 0.0, 0.0, 0.0], [0.2, 5.1, 5.0, 0.0, 1.0, 0.0], [0.3, 5.2, 5.0, 0.0, 1.0, 0.0]])
    sc = scenario(goal=(5.2, 5.0, 0.0))
    rep = check(sc, rows)
    assert rep.check("travel").passed, rep.check("travel").detail

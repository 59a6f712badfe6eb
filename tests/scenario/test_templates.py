"""Writing scenarios: `hastar new` templates, `hastar validate`, `hastar schema`.

The perpendicular and angled templates must plan with the paper's method
(reverse only, centerline check) and pass exact verification; the parallel
template needs the planner extensions (directions, collision) and plans as
soon as they exist.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pytest
import shapely
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.errors import PoseInCollision, ScenarioError
from hastar_cli.geometry.vehicle import Vehicle
from hastar_cli.planning.planner import build_world, check_endpoints, plan
from hastar_cli.scenario import templates
from hastar_cli.scenario.json_schema import scenario_json_schema
from hastar_cli.scenario.loader import load_scenario, parse_scenario, scenario_from_data
from hastar_cli.scenario.spec import PlannerSpec
from hastar_cli.scenario.templates import AngledLot, ParallelLot, TemplateError
from hastar_cli.verify.path import body_clearance, rectangles

ROOT = Path(__file__).resolve().parents[2]
#: Every bundled scenario; the map_server map files beside the grid-map scenarios (scenarios/maps/*: a YAML
#: naming an image) are not scenarios.
SCENARIOS = sorted(p for p in (ROOT / "scenarios").rglob("*.yaml") if not p.read_text().count("\nimage:"))
PAPER = ROOT / "scenarios" / "paper_reverse_parking.yaml"
#: The planner extensions the parallel template relies on (issue 8).
HAS_DIRECTIONS = "directions" in PlannerSpec.model_fields
EXTENSION_KEYS = (
    "collision",
    "directions",
    "direction_switch_cost",
    "heuristic",
    "analytic_expansion",
    "analytic_interval",
    "partial_branches",
    "search_from",
)

ROW_LOTS = [
    ("perpendicular", {}),
    ("perpendicular", {"stall_width": 2.5, "aisle": 6.0, "stalls": 8, "empty": 3}),  # the README's example
    ("perpendicular", {"stall_width": 2.4, "aisle": 5.5}),
    ("perpendicular", {"stall_width": 3.0, "aisle": 8.0, "empty": 0}),
    ("perpendicular", {"start_offset": -8.35, "opposite": False}),
    ("angled", {}),
    ("angled", {"angle": 45, "stall_width": 2.4, "aisle": 5.5}),
    ("angled", {"angle": 75, "aisle": 5.0}),
]
RUNNER = CliRunner()
SCHEMA = scenario_json_schema()
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)
PARALLEL_LOTS = [{}, {"slot_length": 6.0, "curb": True}, {"slot_length": 9.0, "cars_before": 1, "cars_after": 3}]


def _world(text: str):
    world = build_world(parse_scenario(text, "template"))
    check_endpoints(world, "template")
    return world


def _without_extensions(text: str) -> dict:
    data = yaml.safe_load(text)
    for key in EXTENSION_KEYS:
        data["planner"].pop(key, None)
    return data


# ------------------------------------------------------------------------------------------ geometry


def test_perpendicular_defaults_are_the_paper_lot():
    """Same stalls, parked cars and start as scenarios/paper_reverse_parking.yaml; the goal sits deeper.

    The template's goal puts the rear bumper on the stall's back line: rear axle at
    y = rear_overhang = (4.878 - 2.896) / 2 = 0.991 (the paper file uses 1.35).
    """
    t = parse_scenario(templates.perpendicular())
    p = load_scenario(PAPER)
    rects = [o.model_dump() for o in t.map.obstacles]
    paper_rects = [o.model_dump() for o in p.map.obstacles if not isinstance(o, list)]
    assert rects == paper_rects
    assert t.start == p.start
    assert (t.goal.x, t.goal.psi) == (p.goal.x, p.goal.psi)
    assert t.goal.y == pytest.approx(0.991)
    assert t.vehicle.rear_overhang == pytest.approx(0.991)


@pytest.mark.parametrize("angle", [30.0, 45.0, 60.0, 75.0, 90.0, 120.0])
def test_angled_stall_geometry(angle):
    """Stalls repeat every width / sin(angle); the goal faces out along the stall axis with its
    rearmost corner on the back line y = 0; parked cars lie inside the row and clear of each other."""
    o = AngledLot(angle=angle, stall_width=2.6, stalls=6, empty=2)
    sc = parse_scenario(templates.angled(o))
    a = math.radians(angle)
    xs = [ob.center[0] for ob in sc.map.obstacles[:5]]  # stalls 0, 1, 3, 4, 5
    assert xs[1] - xs[0] == pytest.approx(2.6 / math.sin(a), abs=2e-4)
    assert xs[2] - xs[1] == pytest.approx(2 * 2.6 / math.sin(a), abs=2e-4)  # the free stall between
    assert sc.goal.psi == pytest.approx(a, abs=1e-4)
    vehicle = Vehicle.from_spec(sc.vehicle, 0.75)
    goal_body = rectangles(sc.goal.as_array()[None, :], vehicle)[0]
    assert goal_body[:, 1].min() == pytest.approx(0.0, abs=1e-3)
    cars = [shapely.Polygon(p) for p in sc.map.polygons()]
    row = [c for c in cars if c.centroid.y < o.stall_depth]
    assert len(row) == 5
    for c in row:
        ymin, ymax = c.bounds[1], c.bounds[3]
        assert 0.0 <= ymin and ymax <= o.stall_depth + 1e-9
    assert all(not c.intersects(d) for i, c in enumerate(cars) for d in cars[i + 1 :])
    # The goal body is clear of the neighbours, with the room a 2.6 m stall leaves a 1.935 m car.
    assert body_clearance(sc.goal.as_array()[None, :], vehicle, sc.map.polygons(), tuple(sc.map.bounds))[0] > 0.2


def test_parallel_geometry_and_planner_options():
    """The goal is centred in the slot 0.25 m off the curb line, the start beside the car ahead;
    both bodies are clear of every obstacle; the planner options match what the slot needs."""
    o = ParallelLot(slot_length=6.0, curb=True)
    data = yaml.safe_load(templates.parallel(o))
    assert data["planner"]["directions"] == "both"
    assert data["planner"]["collision"] == "footprint"
    sc = scenario_from_data(_without_extensions(templates.parallel(o)))
    vehicle = Vehicle.from_spec(sc.vehicle, 0.75)
    slot0 = 1.5 + 2 * (4.8 + 1.0)
    goal_body = rectangles(sc.goal.as_array()[None, :], vehicle)[0]
    assert goal_body[:, 0].min() - slot0 == pytest.approx((6.0 - 4.878) / 2, abs=1e-4)
    assert goal_body[:, 1].min() == pytest.approx(0.25, abs=1e-4)
    poses = np.stack([sc.start.as_array(), sc.goal.as_array()])
    clear = body_clearance(poses, vehicle, sc.map.polygons(), tuple(sc.map.bounds))
    assert clear[0] == pytest.approx(1.0, abs=1e-3)  # start_gap beside the parked cars
    assert clear[1] == pytest.approx(0.25, abs=1e-3)  # the curb (the cars are (6 - 4.878) / 2 = 0.56 m off)


@pytest.mark.parametrize(
    "options, fails",
    [({"slot_length": 6.0, "curb": True}, True), ({"slot_length": 6.9}, True), ({"slot_length": 9.0}, False)],
)
def test_why_parallel_uses_the_footprint_check(options, fails):
    """With the paper's centerline check (R = 0.9675 + 0.0526 = 1.020 m beyond both bumpers) the
    goal needs a slot longer than 4.878 + 2 R = 6.92 m and no curb 0.25 m from the car's side."""
    assert ParallelLot().inflation_radius() == pytest.approx(1.0202, abs=1e-3)
    assert yaml.safe_load(templates.parallel(**options))["planner"]["collision"] == "footprint"
    world = build_world(scenario_from_data(_without_extensions(templates.parallel(**options))))
    if fails:
        with pytest.raises(PoseInCollision) as info:
            check_endpoints(world)
        assert info.value.which == "goal"
    else:
        check_endpoints(world)


@pytest.mark.parametrize(
    "kind, options, message",
    [
        ("perpendicular", {"stalls": 5, "empty": 5}, "is not a stall"),
        ("perpendicular", {"stall_width": 1.8}, "do not fit"),
        ("angled", {"angle": 45, "stall_depth": 4.0}, "need a stall depth of 4.74 m"),
        ("parallel", {"slot_length": 4.5}, "not longer than the car"),
        ("parallel", {"street_width": 4.0}, "does not fit"),
        ("perpendicular", {"length": 2.5}, "must exceed wheelbase"),
        ("hexagonal", {}, "unknown lot type"),
    ],
)
def test_impossible_options_are_typed_errors(kind, options, message):
    with pytest.raises(TemplateError, match=message):
        templates.generate(kind, **options)


# ------------------------------------------------------------------------------------------ validity and planning


@pytest.mark.parametrize("kind, options", ROW_LOTS)
def test_row_templates_validate(kind, options):
    world = _world(templates.generate(kind, **options))
    assert world.problem.planner.speed < 0  # the paper's reverse-only method


@pytest.mark.parametrize("options", PARALLEL_LOTS)
def test_parallel_template_validates_apart_from_the_extensions(options):
    """On a build without the planner extensions everything but those keys must still validate."""
    text = templates.parallel(**options)
    sc = scenario_from_data(_without_extensions(text))
    vehicle = Vehicle.from_spec(sc.vehicle, sc.planner.max_steer)
    poses = np.stack([sc.start.as_array(), sc.goal.as_array()])
    assert (body_clearance(poses, vehicle, sc.map.polygons(), tuple(sc.map.bounds)) > 0.2).all()


@pytest.mark.parametrize(
    "kind, options",
    [ROW_LOTS[0], ROW_LOTS[1], ROW_LOTS[5], ROW_LOTS[6]],
    ids=["perpendicular", "perpendicular-readme", "angled", "angled-45"],
)
def test_row_templates_plan_with_the_paper_method(kind, options):
    result = plan(parse_scenario(templates.generate(kind, **options), "template"))
    assert result.status == "success", result.reason
    assert result.verification is not None and result.verification.passed
    assert result.verification.min_clearance > 0
    assert (result.path[:-1, 4] < 0).all()  # reverse only


@pytest.mark.skipif(not HAS_DIRECTIONS, reason="needs the planner option 'directions' (forward and reverse moves)")
@pytest.mark.parametrize("options", PARALLEL_LOTS[:2], ids=["default", "6m-curb"])
def test_parallel_template_plans(options):
    result = plan(parse_scenario(templates.parallel(**options), "template"))
    assert result.status == "success", result.reason
    assert result.verification is not None and result.verification.passed


@pytest.mark.slow
@settings(max_examples=15, deadline=None)
@given(
    angle=st.floats(30, 90),
    stall_width=st.floats(2.2, 3.2),
    aisle=st.floats(4.0, 9.0),
    stalls=st.integers(1, 12),
    data=st.data(),
)
def test_generated_text_loads_and_its_header_reproduces_it(angle, stall_width, aisle, stalls, data):
    """Any in-range options give a loadable scenario the schema accepts, and the
    `hastar new` line in its header regenerates exactly the same text."""
    empty = data.draw(st.integers(0, stalls - 1))
    text = templates.angled(angle=angle, stall_width=stall_width, aisle=aisle, stalls=stalls, empty=empty)
    parse_scenario(text)
    VALIDATOR.validate(yaml.safe_load(text))
    header = text.splitlines()[0]
    assert header.startswith("# generated by: hastar new angled")
    args = header.split("hastar new angled", 1)[1].split("(hastar")[0].split()
    result = RUNNER.invoke(app, ["new", "angled", *args])
    assert result.exit_code == 0, result.output
    assert result.stdout == text


# ------------------------------------------------------------------------------------------ CLI


def test_new_writes_stdout_or_a_file(tmp_path):
    args = ["new", "perpendicular", "--stall-width", "2.5", "--aisle", "6.0", "--stalls", "8", "--empty", "3"]
    res = RUNNER.invoke(app, args)
    assert res.exit_code == 0
    assert res.stdout == templates.perpendicular(stall_width=2.5, aisle=6.0, stalls=8, empty=3)
    assert res.stderr == ""
    out = tmp_path / "lot.yaml"
    res = RUNNER.invoke(app, [*args, "-o", str(out)])
    assert res.exit_code == 0 and res.stdout == ""
    assert out.read_text() == templates.perpendicular(stall_width=2.5, aisle=6.0, stalls=8, empty=3)
    assert [p.name for p in tmp_path.iterdir()] == ["lot.yaml"]  # no temporary file left behind


@pytest.mark.slow
def test_new_flags_and_errors(tmp_path):
    assert RUNNER.invoke(app, ["new", "parallel", "--slot-length", "6.0", "--curb"]).stdout == templates.parallel(
        slot_length=6.0, curb=True
    )
    assert RUNNER.invoke(app, ["new", "angled", "--angle", "60"]).stdout == templates.angled(angle=60.0)
    res = RUNNER.invoke(app, ["new", "perpendicular", "--stalls", "4", "--empty", "7"])
    assert res.exit_code == 2 and res.stdout == ""
    assert res.stderr.strip() == "--empty 7 is not a stall: the row has stalls 0 to 3"
    # -o FILE: a missing folder is created (as `plan --out` does); a folder in the way is one line, exit 2.
    res = RUNNER.invoke(app, ["new", "angled", "-o", str(tmp_path / "missing" / "a.yaml")])
    assert res.exit_code == 0 and (tmp_path / "missing" / "a.yaml").read_text() == templates.angled()
    res = RUNNER.invoke(app, ["new", "angled", "-o", str(tmp_path / "missing")])
    assert res.exit_code == 2 and res.stderr.strip().endswith(
        f"is a folder; give the file name to write (e.g. {tmp_path / 'missing' / 'scenario.yaml'})"
    )
    (tmp_path / "afile").write_text("x")
    res = RUNNER.invoke(app, ["new", "angled", "-o", str(tmp_path / "afile" / "a.yaml")])
    assert res.exit_code == 2 and len(res.stderr.strip().splitlines()) == 1 and "not a folder" in res.stderr
    assert (tmp_path / "afile").read_text() == "x"
    # A lot whose goal fails the centerline check is still written, with a warning naming the check.
    res = RUNNER.invoke(app, ["new", "perpendicular", "--behind", "0.5"])
    assert res.exit_code == 0 and res.stdout.startswith("# generated by")
    assert res.stderr.startswith("warning: the template does not validate: hastar new perpendicular: goal:")
    assert "collision" in res.stderr


def test_validate_describes_the_paper_lot():
    """Numbers checkable by hand: 30 x 23 m at 0.05 m = 600 x 460 cells; 19 cars + 1 wall;
    start-goal = hypot(22 - 13.65, 8.75 - 1.35) = 11.157 m; R = 0.9675 + 0.0526."""
    res = RUNNER.invoke(app, ["validate", str(PAPER)])
    assert res.exit_code == 0, res.output
    lines = res.stdout.splitlines()
    assert lines[0] == f"{PAPER}: valid"
    text = "\n".join(lines)
    assert "bounds      [0, -3, 30, 20]: 30 x 23 m" in text
    assert "grid        600 x 460 = 276000 cells of 0.05 m" in text
    assert "obstacles   20 (19 rectangles, 1 polygon)" in text
    assert "start-goal  11.16 m apart, heading change 1.571 rad" in text
    assert "inflation   1.020 m (half width 0.968 m + sampling margin 0.052 m)" in text
    # Free area: 690 m^2 less 19 cars (4.8 x 1.9) and the wall (30 x 0.2) = 510.72 m^2, less the
    # conservative rasterization: at most a cell's width along every obstacle edge and the map edge.
    free = float(next(ln for ln in lines if "free area" in ln).split()[2])
    edges = 19 * 2 * (4.8 + 1.9) + 2 * (30 + 0.2) + 2 * (30 + 23)
    assert 510.72 - 0.05 * edges <= free < 510.72


@pytest.mark.parametrize(
    "content, field",
    [
        ("map: {bounds: [0, 0, 10, 10], resolution: 0.1}\nstart: {x: 1, y: 1, psi: 0}\n", "goal"),
        (PAPER.read_text().replace("width: 1.935", "width: wide"), "vehicle.width"),
        (PAPER.read_text().replace("wheelbase:", "wheelbse:"), "vehicle.wheelbse"),
        # 0.75 m from the neighbour's side: the centerline check needs more than R = 1.02 m
        (PAPER.read_text().replace("x: 13.65, y: 1.35", "x: 12.65, y: 1.35"), "goal"),
    ],
)
def test_validate_rejects_with_one_line_and_exit_2(tmp_path, content, field):
    f = tmp_path / "bad.yaml"
    f.write_text(content)
    res = RUNNER.invoke(app, ["validate", str(f)])
    assert res.exit_code == 2
    assert res.stdout == ""
    err = res.stderr.strip()
    assert "\n" not in err and err.startswith(f"{f}: {field}")


def test_validate_missing_file():
    res = RUNNER.invoke(app, ["validate", "no/such/lot.yaml"])
    assert res.exit_code == 2 and res.stderr.strip() == "no/such/lot.yaml: no such file"


# ------------------------------------------------------------------------------------------ schema


def test_schema_command_prints_a_valid_draft_2020_12_schema():
    res = RUNNER.invoke(app, ["schema"])
    assert res.exit_code == 0
    printed = json.loads(res.stdout)
    assert printed == SCHEMA
    jsonschema.Draft202012Validator.check_schema(printed)
    assert printed["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert set(printed["required"]) == {"map", "start", "goal"}
    assert printed["additionalProperties"] is False


def test_every_schema_property_has_a_description():
    models = {"Scenario": SCHEMA, **SCHEMA["$defs"]}
    missing = [
        f"{m}.{p}" for m, d in models.items() for p, s in d.get("properties", {}).items() if not s.get("description")
    ]
    assert missing == []


@pytest.mark.slow
@pytest.mark.parametrize("path", SCENARIOS, ids=[p.name for p in SCENARIOS])
def test_schema_accepts_every_bundled_scenario(path):
    load_scenario(path)
    VALIDATOR.validate(yaml.safe_load(path.read_text()))


@pytest.mark.slow
@pytest.mark.parametrize("kind, options", ROW_LOTS + [("parallel", o) for o in PARALLEL_LOTS])
def test_schema_and_loader_agree_on_templates(kind, options):
    data = yaml.safe_load(templates.generate(kind, **options))
    if kind == "parallel" and not HAS_DIRECTIONS:
        assert not VALIDATOR.is_valid(data)  # the extension keys are unknown to this build's schema too
        data = _without_extensions(templates.generate(kind, **options))
    scenario_from_data(data)
    VALIDATOR.validate(data)


def _paper() -> dict:
    return yaml.safe_load(PAPER.read_text())


def _edit(path: str, value=None, delete: bool = False) -> dict:
    data = _paper()
    *parents, last = path.split(".")
    node = data
    for key in parents:
        node = node[int(key)] if isinstance(node, list) else node[key]
    if delete:
        del node[last]
    elif isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return data


def test_schema_accepts_the_loader_shortcuts():
    """Q as a 3-list diagonal, no name, no planner section, rear_overhang null, no obstacles."""
    for data in (
        _edit("planner.Q", [1, 5, 1]),
        _edit("name", delete=True),
        _edit("planner", delete=True),
        _edit("vehicle.rear_overhang", None),
        _edit("map.obstacles", []),
        _edit("map.obstacles", None),  # every item commented out
    ):
        scenario_from_data(data)
        VALIDATOR.validate(data)


BAD = {
    "unknown top-level key": _edit("extra", 1),
    "unknown vehicle key": _edit("vehicle.wheelbse", 2.9),
    "unknown rectangle key": _edit("map.obstacles.1.angle", 0.5),
    "missing map": _edit("map", delete=True),
    "missing goal": _edit("goal", delete=True),
    "missing pose field": _edit("start.psi", delete=True),
    "missing rectangle size": _edit("map.obstacles.1.size", delete=True),
    "string for a number": _edit("vehicle.width", "wide"),
    "boolean for a number": _edit("map.resolution", True),
    "list for a mapping": _edit("start", [22.0, 8.75, 0.0]),
    "three bounds": _edit("map.bounds", [0, 0, 30]),
    "polygon of one point": _edit("map.obstacles.0", [[0, 0]]),
    "point of three numbers": _edit("map.obstacles.0", [[0, 0, 0], [1, 0, 0], [1, 1, 0]]),
    "Q 2x2": _edit("planner.Q", [[1, 0], [0, 1]]),
    "Q 4-list": _edit("planner.Q", [1, 2, 3, 4]),
    "no steering angles": _edit("planner.steering_angles", []),
    "fractional max_expansions": _edit("planner.max_expansions", 1.5),
    "negative resolution": _edit("map.resolution", -0.05),
    "name with a space": _edit("name", "my lot"),
    "goal_tolerance as a number": _edit("planner.goal_tolerance", 0.3),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_schema_rejects_structural_mistakes_the_loader_rejects(case):
    data = BAD[case]
    assert not VALIDATOR.is_valid(data)
    with pytest.raises(ScenarioError):
        scenario_from_data(data, "bad.yaml")

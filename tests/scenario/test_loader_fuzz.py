"""Property: whatever document reaches the loader, the outcome is a valid Scenario or a one-line ScenarioError.

And a valid Scenario is safe to use: the map and primitives build, and a
short plan returns a result or a typed error.  Mutations of the paper
scenario (a field replaced by a random value, deleted, or an unknown key
added) are where real bugs hide.
"""

from __future__ import annotations

import copy
import math
import os

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hastar_cli.errors import HastarError, ScenarioError
from hastar_cli.planning.planner import build_world, plan
from hastar_cli.scenario.loader import parse_scenario, scenario_from_data
from hastar_cli.scenario.spec import Scenario

PAPER_TEXT = open(os.path.join(os.path.dirname(__file__), "..", "..", "scenarios", "paper_reverse_parking.yaml")).read()
PAPER = yaml.safe_load(PAPER_TEXT)
EXAMPLES = int(os.environ.get("HASTAR_FUZZ_EXAMPLES", "100"))  # raise it to hunt: HASTAR_FUZZ_EXAMPLES=5000
FUZZ = settings(
    max_examples=EXAMPLES,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)

special_numbers = st.sampled_from(
    [
        0,
        -0.0,
        1,
        -1,
        2,
        1e-300,
        -1e-300,
        5e-324,
        1e300,
        -1e300,
        1e8,
        1e9,
        2**53 + 1,
        2**63,
        -(2**63),
        10**400,
        math.pi / 2,
        math.pi / 2 - 1e-12,
        -math.pi / 2,
        math.pi,
        1e-9,
        0.1,
        0.05,
        0.3,
        1000.0,
        1000.1,
        float("nan"),
        float("inf"),
        float("-inf"),
        True,
        False,
    ]
)
numbers = st.one_of(
    special_numbers,
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-50, max_value=50),
    st.integers(min_value=-(10**30), max_value=10**30),
)
scalars = st.one_of(numbers, st.none(), st.text(max_size=12), st.sampled_from(["", "0.1", "1e3", "nan", "~", "-"]))
keys = st.one_of(
    st.sampled_from(
        [
            "name",
            "map",
            "bounds",
            "resolution",
            "obstacles",
            "vehicle",
            "planner",
            "start",
            "goal",
            "x",
            "y",
            "psi",
            "center",
            "size",
            "heading",
            "Q",
            "K_A",
            "speed",
            "wheelbse",
        ]
    ),
    st.text(max_size=8),
)
documents = st.recursive(
    scalars,
    lambda inner: st.one_of(st.lists(inner, max_size=6), st.dictionaries(keys, inner, max_size=6)),
    max_leaves=40,
)
odd_keys = st.dictionaries(
    st.one_of(st.integers(), st.floats(allow_nan=False), st.booleans(), st.none()), scalars, min_size=1, max_size=3
)
values = st.one_of(
    documents, numbers, st.lists(numbers, max_size=5), st.lists(st.lists(numbers, max_size=4), max_size=5), odd_keys
)


def outcome(fn, *args):
    """Run the loader; return the Scenario, or None after checking the error is clean."""
    try:
        sc = fn(*args)
    except ScenarioError as exc:
        text = str(exc)
        assert "\n" not in text and "\r" not in text, text
        assert text.startswith(("fuzz.yaml: ", "fuzz: ")), text
        return None
    assert isinstance(sc, Scenario)
    return sc


@pytest.mark.slow
@FUZZ
@given(documents)
def test_random_documents(doc):
    outcome(scenario_from_data, doc, "fuzz")


@pytest.mark.slow
@FUZZ
@given(documents)
def test_random_documents_as_yaml_text(doc):
    try:
        text = yaml.safe_dump(doc, allow_unicode=True)
    except (yaml.YAMLError, ValueError):
        return
    outcome(parse_scenario, text, "fuzz.yaml")


@pytest.mark.slow
@FUZZ
@given(st.text(max_size=300))
def test_random_text(text):
    outcome(parse_scenario, text, "fuzz.yaml")


@pytest.mark.slow
@FUZZ
@given(st.data())
def test_edited_paper_text(data):
    # Character-level damage: cut, duplicate or replace a slice of the paper file.
    text = PAPER_TEXT
    for _ in range(data.draw(st.integers(1, 3))):
        i = data.draw(st.integers(0, len(text)))
        j = data.draw(st.integers(i, min(len(text), i + 20)))
        repl = data.draw(
            st.one_of(
                st.just(""),
                st.just(text[i:j] * 2),
                st.text(max_size=8),
                st.sampled_from(
                    [
                        "&a",
                        "*a",
                        "!!python/object:os.system",
                        "{",
                        "]",
                        ": ",
                        "\t",
                        "- ",
                        "'",
                        "\\x00",
                        ".nan",
                        "1e999",
                        "-",
                    ]
                ),
            )
        )
        text = text[:i] + repl + text[j:]
    outcome(parse_scenario, text, "fuzz.yaml")


def paths(node, prefix=()):
    """Every (path to a value) in a parsed document."""
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from paths(v, prefix + (i,))


ALL_PATHS = [p for p in paths(PAPER) if p]
# Obstacles hold most of the paths; draw the other fields as often.
OBSTACLE_PATHS = [p for p in ALL_PATHS if p[:2] == ("map", "obstacles") and len(p) > 2]
OTHER_PATHS = [p for p in ALL_PATHS if p not in OBSTACLE_PATHS]
# Optional fields the paper file leaves at their defaults.
OPTIONAL = [
    ("vehicle", "rear_overhang"),
    ("planner", "time_step"),
    ("planner", "max_expansions"),
    ("planner", "time_limit"),
    ("planner", "xy_cell"),
    ("planner", "heading_cell"),
    ("planner", "goal_tolerance", "position"),
    ("planner", "goal_tolerance", "heading"),
]


def mutate(data, doc):
    doc = copy.deepcopy(doc)
    for _ in range(data.draw(st.integers(1, 3))):
        pool = data.draw(st.sampled_from(["obstacles", "other", "other", "optional"]))
        if pool == "optional":
            where = data.draw(st.sampled_from(OPTIONAL))
            try:
                node = doc
                for k in where[:-1]:
                    node = node.setdefault(k, {})
                node[where[-1]] = data.draw(numbers)
            except (AttributeError, TypeError):
                pass
            continue
        where = data.draw(st.sampled_from(OBSTACLE_PATHS if pool == "obstacles" else OTHER_PATHS))
        parent = doc
        try:
            for k in where[:-1]:
                parent = parent[k]
            last = where[-1]
            kind = data.draw(st.sampled_from(["replace", "replace", "replace", "delete", "unknown_key"]))
            if kind == "replace":
                parent[last] = data.draw(values)
            elif kind == "delete":
                del parent[last]
            elif isinstance(parent, dict):
                parent[data.draw(keys)] = data.draw(values)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation changed the shape: skip this one
    return doc


@pytest.mark.slow
@FUZZ
@given(st.data())
def test_mutated_paper_scenario_loads_or_fails_cleanly(data):
    outcome(scenario_from_data, mutate(data, PAPER), "fuzz")


# Fewer examples: each valid mutant builds the paper's map (about 0.1 s).
@pytest.mark.slow
@settings(
    max_examples=max(10, EXAMPLES // 5),
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(st.data())
def test_valid_mutants_of_the_paper_scenario_plan_without_crashing(data):
    doc = mutate(data, PAPER)
    sc = outcome(scenario_from_data, doc, "fuzz")
    if sc is None:
        return
    # A short search: the point is that a valid scenario never crashes the core.
    planner = sc.planner.model_copy(
        update={"max_expansions": min(sc.planner.max_expansions, 20), "time_limit": min(sc.planner.time_limit, 2.0)}
    )
    sc = sc.model_copy(update={"planner": planner})
    world = build_world(sc)
    try:
        res = plan(sc, world=world, source="fuzz")
    except HastarError as exc:
        assert "\n" not in str(exc)
        return
    assert res.status in ("success", "no_path", "verification_failed")
    assert res.status != "verification_failed", res.reason


# What these properties and their probes found; each was accepted before the fix, and the first six then
# crashed the planner with OverflowError/ValueError instead of a clean message.
@pytest.mark.parametrize(
    "where, value, field",
    [
        (("planner", "time_step"), 2.2250738585e-313, "planner"),  # duration / time_step = inf: round() overflowed
        (("planner", "goal_tolerance", "position"), 1e300, "planner.goal_tolerance.position"),  # tol**2 overflowed
        (("planner", "xy_cell"), 5e-324, "planner.xy_cell"),  # x / xy_cell = inf in the revisit lattice
        (("planner", "heading_cell"), 5e-324, "planner.heading_cell"),
        (("map", "resolution"), 1e-301, "map.resolution"),  # "Maximum allowed size exceeded" building the samples
        (("vehicle", "wheelbase"), 1e-300, "vehicle.wheelbase"),  # curvature 1e300: inflation radius inf
        (("planner", "Q"), [1e308, 1e308, 1], "planner.Q"),  # J = e^T Q e overflowed to inf: a blind search
        (("map", "obstacles", 1, "size"), [1e300, 1.9], "map.obstacles[1].size[0]"),  # overflow in the grid distances
        (("map", "obstacles", 1, "heading"), 1e300, "map.obstacles[1].heading"),  # as psi: |heading| <= 1000
        (("vehicle", "wheelbse"), 2.9, "vehicle.wheelbse"),
        (("name",), "../up", "name"),
    ],
)
def test_regressions(where, value, field):
    doc = copy.deepcopy(PAPER)
    node = doc
    for k in where[:-1]:
        node = node.setdefault(k, {}) if isinstance(k, str) else node[k]
    node[where[-1]] = value
    try:
        scenario_from_data(doc, "fuzz")
    except ScenarioError as exc:
        assert exc.field == field, str(exc)
    else:
        raise AssertionError("accepted")


def test_duplicate_keys_are_refused():
    text = PAPER_TEXT.replace("  speed: -1.0\n", "  speed: -1.0\n  speed: 1.0\n")
    try:
        parse_scenario(text, "fuzz.yaml")
    except ScenarioError as exc:
        assert "duplicate key 'speed'" in str(exc) and exc.field.startswith("line ")
    else:
        raise AssertionError("accepted")

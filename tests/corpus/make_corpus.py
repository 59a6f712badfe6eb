"""Writes tests/corpus/bad/* and expected.yaml: run from tests/corpus (the output is committed)."""

import pathlib
import textwrap

root = pathlib.Path("bad")
BASE = """\
name: corpus_base
map:
  bounds: [0, 0, 20, 10]
  resolution: 0.1
  obstacles:
    - [[8, 6], [12, 6], [12, 10], [8, 10]]
    - {center: [16, 2], size: [4.8, 1.9], heading: 0}
vehicle: {wheelbase: 2.896, length: 4.878, width: 1.935}
planner: {speed: 1.0, max_expansions: 2000}
start: {x: 3, y: 3, psi: 0}
goal: {x: 14, y: 4.5, psi: 0}
"""


def sub(old, new, base=BASE):
    assert old in base, old
    return base.replace(old, new, 1)


cases = {}  # name -> (content, field, substring)


def add(name, content, field, msg):
    cases[name] = (content, field, msg)


add("empty.yaml", "", "", "the file is empty")
add("only_comments.yaml", "# a scenario will go here\n", "", "the file is empty")
add("top_level_list.yaml", "- map\n- start\n", "(top level)", "expected a mapping of sections, got a list")
add("top_level_text.yaml", "just some words\n", "(top level)", "expected a mapping of sections, got text")
add("missing_map.yaml", "start: {x: 3, y: 3, psi: 0}\ngoal: {x: 14, y: 4.5, psi: 0}\n", "map", "Field required")
add("missing_start.yaml", sub("start: {x: 3, y: 3, psi: 0}\n", ""), "start", "Field required")
add("missing_goal.yaml", sub("goal: {x: 14, y: 4.5, psi: 0}\n", ""), "goal", "Field required")
add("missing_pose_field.yaml", sub("start: {x: 3, y: 3, psi: 0}", "start: {x: 3, y: 3}"), "start.psi", "Field required")
add("unknown_key_wheelbse.yaml", sub("wheelbase: 2.896", "wheelbse: 2.896"), "vehicle.wheelbse", "unknown key")
add("unknown_section_planer.yaml", sub("planner:", "planer:"), "planer", "unknown key")
add("wrong_type_resolution_text.yaml", sub("resolution: 0.1", "resolution: fine"), "map.resolution", "valid number")
add("wrong_type_bool_number.yaml", sub("resolution: 0.1", "resolution: true"), "map.resolution", "valid number")
add("wrong_type_quoted_number.yaml", sub("x: 3, y: 3", "x: '3', y: 3"), "start.x", "valid number")
add("wrong_type_bounds_scalar.yaml", sub("bounds: [0, 0, 20, 10]", "bounds: 20"), "map.bounds", "valid list")
add(
    "wrong_type_section_list.yaml",
    sub("vehicle: {wheelbase: 2.896, length: 4.878, width: 1.935}", "vehicle: [2.896, 4.878, 1.935]"),
    "vehicle",
    "valid dictionary",
)
add("wrong_type_date.yaml", sub("x: 3, y: 3", "x: 2001-12-14, y: 3"), "start.x", "valid number")
add(
    "wrong_type_max_expansions_float.yaml",
    sub("max_expansions: 2000", "max_expansions: 2000.5"),
    "planner.max_expansions",
    "valid integer",
)
add("bounds_three_numbers.yaml", sub("bounds: [0, 0, 20, 10]", "bounds: [0, 0, 20]"), "map.bounds", "at least 4 items")
add("bounds_inverted.yaml", sub("bounds: [0, 0, 20, 10]", "bounds: [20, 0, 0, 10]"), "map.bounds", "xmin < xmax")
add("nan_resolution.yaml", sub("resolution: 0.1", "resolution: .nan"), "map.resolution", "finite number")
add("inf_speed.yaml", sub("speed: 1.0", "speed: -.inf"), "planner.speed", "finite number")
add("huge_coordinate.yaml", sub("x: 3, y: 3", "x: 1.0e+300, y: 3"), "start.x", "beyond")
add("huge_integer.yaml", sub("width: 1.935", "width: " + "9" * 400), "vehicle.width", "number too large")
add(
    "bounds_billions_of_cells.yaml",
    sub("bounds: [0, 0, 20, 10]", "bounds: [0, 0, 100000, 100000]").replace("resolution: 0.1", "resolution: 0.01"),
    "map",
    "grid would need 1e+14 cells",
)
add(
    "primitives_too_fine.yaml",
    sub("resolution: 0.1", "resolution: 0.01").replace("speed: 1.0,", "speed: 1.0, duration: 10.0,"),
    "planner",
    "motion primitives would need 4.88e+06 collision points",
)
add("empty_polygon.yaml", sub("- [[8, 6], [12, 6], [12, 10], [8, 10]]", "- []"), "map.obstacles[0]", "at least 2 items")
add(
    "one_point_polygon.yaml",
    sub("- [[8, 6], [12, 6], [12, 10], [8, 10]]", "- [[8, 6]]"),
    "map.obstacles[0]",
    "at least 2 items",
)
add(
    "repeated_vertex_polygon.yaml",
    sub("- [[8, 6], [12, 6], [12, 10], [8, 10]]", "- [[8, 6], [8, 6], [8, 6]]"),
    "map.obstacles[0]",
    "at least 2 distinct vertices",
)
add(
    "polygon_point_three_numbers.yaml",
    sub("[12, 6], [12, 10]", "[12, 6, 1], [12, 10]"),
    "map.obstacles[0][1]",
    "at most 2 items",
)
add(
    "rectangle_missing_size.yaml",
    sub("{center: [16, 2], size: [4.8, 1.9], heading: 0}", "{center: [16, 2], heading: 0}"),
    "map.obstacles[1].size",
    "Field required",
)
add("rectangle_zero_size.yaml", sub("size: [4.8, 1.9]", "size: [4.8, 0]"), "map.obstacles[1].size[1]", "greater than 0")
add("start_outside_bounds.yaml", sub("x: 3, y: 3", "x: 30, y: 3"), "start", "start (30, 3) is outside the map bounds")
add(
    "goal_outside_bounds.yaml",
    sub("goal: {x: 14, y: 4.5", "goal: {x: 14, y: -4.5"),
    "goal",
    "goal (14, -4.5) is outside the map bounds",
)
add("start_in_collision.yaml", sub("x: 3, y: 3", "x: 9, y: 7"), "start", "start pose (9, 7, 0) is in collision")
add(
    "goal_in_collision.yaml",
    sub("goal: {x: 14, y: 4.5, psi: 0}", "goal: {x: 15, y: 2, psi: 0}"),
    "goal",
    "goal pose (15, 2, 0) is in collision",
)
add(
    "q_not_positive_definite.yaml",
    sub("speed: 1.0,", "Q: [[1, 2, 0], [2, 1, 0], [0, 0, 1]], speed: 1.0,"),
    "planner.Q",
    "positive definite",
)
add(
    "q_not_symmetric.yaml",
    sub("speed: 1.0,", "Q: [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]], speed: 1.0,"),
    "planner.Q",
    "symmetric",
)
add("q_huge_weight.yaml", sub("speed: 1.0,", "Q: [1.0e+300, 1, 1], speed: 1.0,"), "planner.Q", "at most 1e+09")
add(
    "steering_half_pi.yaml",
    sub("speed: 1.0,", "steering_angles: [-0.5, 0, 1.5707963267948966], speed: 1.0,"),
    "planner.steering_angles",
    "not within (-pi/2, pi/2)",
)
add(
    "steering_duplicates.yaml",
    sub("speed: 1.0,", "steering_angles: [0.5, 0.5], speed: 1.0,"),
    "planner.steering_angles",
    "distinct",
)
add(
    "steering_empty.yaml",
    sub("speed: 1.0,", "steering_angles: [], speed: 1.0,"),
    "planner.steering_angles",
    "at least 1 item",
)
add("speed_zero.yaml", sub("speed: 1.0", "speed: 0"), "planner.speed", "non-zero")
add(
    "negative_time_step.yaml", sub("speed: 1.0,", "time_step: -0.1, speed: 1.0,"), "planner.time_step", "greater than 0"
)
add(
    "time_step_not_a_divisor.yaml",
    sub("speed: 1.0,", "time_step: 0.3, speed: 1.0,"),
    "planner",
    "whole number of time_steps",
)
add(
    "goal_tolerance_zero.yaml",
    sub("speed: 1.0,", "goal_tolerance: {position: 0, heading: 0.05}, speed: 1.0,"),
    "planner.goal_tolerance.position",
    "greater than 0",
)
add("length_below_wheelbase.yaml", sub("length: 4.878", "length: 2.0"), "vehicle", "length must exceed wheelbase")
add("width_negative.yaml", sub("width: 1.935", "width: -1.935"), "vehicle.width", "greater than or equal to 0.1")
add(
    "name_with_path_separators.yaml",
    sub("name: corpus_base", "name: ../../etc/cron.d/evil"),
    "name",
    "may hold only letters",
)
add("name_dot_dot.yaml", sub("name: corpus_base", "name: '..'"), "name", "must not start with '.'")
add("name_not_text.yaml", sub("name: corpus_base", "name: 42"), "name", "valid string")
add("key_not_text.yaml", "1.5: one and a half\n" + BASE, "(top level)", "key 1.5 is not a name")
add("duplicate_key.yaml", sub("speed: 1.0", "speed: 1.0, speed: -1.0"), "line 9", "duplicate key 'speed'")
add(
    "yaml_syntax_unclosed.yaml",
    sub("bounds: [0, 0, 20, 10]", "bounds: [0, 0, 20, 10"),
    "line 4",
    "YAML syntax error: while parsing a flow sequence (from line 3): did not find expected ',' or ']'",
)
add("yaml_tab_indent.yaml", sub("  resolution: 0.1", "\tresolution: 0.1"), "line 4", "a tab character")
add(
    "yaml_two_documents.yaml",
    BASE + "---\n" + BASE,
    "line 12",
    "expected a single document in the stream (from line 1): but found another document",
)
add(
    "yaml_nul_byte.yaml",
    sub("name: corpus_base", "name: corpus\x00base"),
    "line 1",
    "character U+0000 is not allowed in YAML",
)
add(
    "python_object_tag.yaml",
    sub("name: corpus_base", "name: !!python/object/apply:os.system ['echo owned > /tmp/hastar_owned']"),
    "line 1",
    "could not determine a constructor",
)
add(
    "python_name_tag.yaml",
    sub("speed: 1.0", "speed: !!python/name:os.system"),
    "line 9",
    "could not determine a constructor",
)
add("binary_tag.yaml", sub("speed: 1.0", "speed: !!binary aGVsbG8="), "planner.speed", "valid number")
add(
    "billion_laughs.yaml",
    textwrap.dedent("""\
    a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]
    b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
    c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
    d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
    e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]
    f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]
    g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
    h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]
    i: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h, *h]
    map: {bounds: [0, 0, 20, 10], resolution: 0.1, obstacles: *i}
    start: {x: 3, y: 3, psi: 0}
    goal: {x: 14, y: 4.5, psi: 0}
    """),
    "line 6",
    "expands to more than 525,312 nodes",
)
add(
    "self_referencing_alias.yaml",
    sub("obstacles:\n", "obstacles: &loop\n    - *loop\n"),
    "map.obstacles[0]",
    "nested deeper than 64 levels (an alias that contains itself?)",
)
add("deeply_nested_100.yaml", "map: " + "[" * 100 + "]" * 100 + "\n", "line 1", "nesting deeper than 64 levels")
add(
    "deeply_nested_100000.yaml", "map: " + "[" * 100000 + "]" * 100000 + "\n", "line 1", "nesting deeper than 64 levels"
)
add(
    # a star of 240 spikes across a 400 m map at 0.1 m: every edge's own box spans ~1e6 cells, ~1e9 in all
    "obstacle_work_too_large.yaml",
    sub("bounds: [0, 0, 20, 10]", "bounds: [0, 0, 400, 400]")
    .replace("resolution: 0.1", "resolution: 0.1")
    .replace(
        "- [[8, 6], [12, 6], [12, 10], [8, 10]]",
        "- "
        + str(
            [
                [
                    round(
                        200 + (190 if i % 2 == 0 else 5) * __import__("math").cos(2 * __import__("math").pi * i / 240),
                        6,
                    ),
                    round(
                        200 + (190 if i % 2 == 0 else 5) * __import__("math").sin(2 * __import__("math").pi * i / 240),
                        6,
                    ),
                ]
                for i in range(240)
            ]
        ),
    ),
    "map.obstacles",
    "rasterizing the obstacles would take",
)

binary = {
    "non_utf8.yaml": (BASE.encode().replace(b"corpus_base", b"corpus_\xff\xfebase"), "", "not valid UTF-8 (byte 13)"),
    "utf16.yaml": ("\ufeff" + BASE).encode("utf-16-le"),
}
expected = {}
for name, (content, field, msg) in cases.items():
    (root / name).write_text(content, encoding="utf-8", newline="\n")
    expected[name] = {"field": field, "message": msg}
(root / "non_utf8.yaml").write_bytes(binary["non_utf8.yaml"][0])
expected["non_utf8.yaml"] = {"field": "", "message": "not valid UTF-8 (byte 13)"}
(root / "utf16.yaml").write_bytes(binary["utf16.yaml"])
expected["utf16.yaml"] = {"field": "", "message": "not valid UTF-8 (byte 0)"}
d = root / "a_directory.yaml"
d.mkdir(exist_ok=True)
(d / "README").write_text("A directory where a scenario file is expected (hastar must say so).\n")
expected["a_directory.yaml"] = {"field": "", "message": "is a directory, not a scenario file"}

import yaml  # noqa: E402

with open("expected.yaml", "w") as fh:
    fh.write("# file in bad/ -> the field hastar must name and a substring of its one-line message.\n")
    fh.write("# Every file must make `hastar plan FILE` exit 2 with exactly one line on stderr:\n")
    fh.write("#   FILE: FIELD: MESSAGE   (FIELD omitted when the problem is the file itself)\n")
    yaml.safe_dump(expected, fh, sort_keys=True, allow_unicode=False, width=200)
print(len(expected), "files")

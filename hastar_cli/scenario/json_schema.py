"""The scenario file's JSON Schema, for editors (``hastar schema``).

Generated from the pydantic models (:meth:`Scenario.model_json_schema`), so it
cannot drift from what the loader accepts in structure: keys, nesting, types,
list lengths, simple ranges.  What it cannot say (finite numbers, simple
polygons, Q positive definite, poses in collision, ...) ``hastar validate``
checks.  Descriptions with units are added here so editors show them on hover.
"""

from __future__ import annotations

from typing import Any

from hastar_cli.scenario.spec import Scenario

DIALECT = "https://json-schema.org/draft/2020-12/schema"

#: Hover text per (model, field); entries for fields a model does not have are skipped.
DESCRIPTIONS: dict[str, dict[str, str]] = {
    "Scenario": {
        "name": "Scenario name (letters, digits, _ . -); default: the file's stem. Outputs go to outputs/<name>/.",
        "map": "The lot: bounds, grid resolution, obstacles.",
        "vehicle": "The car to park (Table 3 by default).",
        "planner": "Search settings; every default is the paper's (Table 3) or documented in the README.",
        "start": "Start pose of the rear-axle centre.",
        "goal": "Goal pose of the rear-axle centre.",
    },
    "MapSpec": {
        "bounds": "[xmin, ymin, xmax, ymax] in metres; everything outside is occupied.",
        "resolution": "Occupancy grid cell size, metres.",
        "obstacles": "Each a polygon [[x, y], ...] (at least 2 distinct vertices; a ring that is not simple is repaired, one "
        "that encloses no area is a wall of no thickness) or a rectangle "
        "{center, size, heading}.",
        "ros_map": "A ROS map_server map file (YAML: image, resolution, origin, negate, thresholds, mode), relative "
        "to this file; bounds and resolution then default to the map's.",
        "image": "An 8-bit grayscale map image (PGM, PNG, BMP), relative to this file; first row = the map's top; "
        "give resolution (m per pixel).",
        "array": "A numpy .npy grid, relative to this file: bool (True occupied) or integers 0-100 (-1 unknown); "
        "row 0 = the bottom.",
        "origin": "image / array: [x, y, yaw] of the lower-left cell's outer corner (m, m, rad); yaw rotates the map.",
        "occupied_thresh": "image / array: occupancy p (1 - gray/255) at or above it is occupied (default 0.65).",
        "free_thresh": "image / array: occupancy p below it is free (default 0.196); in between is unknown.",
        "negate": "image: white is occupied (map_server's negate).",
        "mode": "image: map_server's mode: trinary, scale (in-between values are unknown) or raw (gray = percent).",
        "unknown": "Grid maps: unknown cells (between the thresholds, or outside the map file) are occupied or free.",
    },
    "Rectangle": {
        "center": "[x, y] of the rectangle's centre, metres.",
        "size": "[length along heading, width], metres.",
        "heading": "Direction of the length side, radians counter-clockwise from +x.",
    },
    "VehicleSpec": {
        "wheelbase": "Wheelbase L, metres (Table 3: 2.896).",
        "length": "Bumper to bumper, metres (Table 3: 4.878).",
        "width": "Metres (Table 3: 1.935).",
        "rear_overhang": "Rear axle to rear bumper, metres; default (length - wheelbase) / 2.",
        "padding": "Safety margin, metres: the body checked and verified is the rectangle grown by it on every side.",
    },
    "PlannerSpec": {
        "Q": "Eq. 10 weights on the (x, y, psi) goal error: a 3x3 symmetric positive definite matrix, "
        "or a 3-list meaning the diagonal.",
        "K_A": "Eq. 12: cost per action (motion primitive) taken.",
        "speed": "Rear-axle speed V_R, m/s; negative = reverse (the paper: -1).",
        "duration": "Seconds per motion primitive (the paper: 1).",
        "steering_angles": "Front-wheel steering angles, radians, |delta| < pi/2; one primitive each.",
        "time_step": "Seconds between path samples; duration must be a whole number of them.",
        "goal_tolerance": "How close a path sample must come to the goal.",
        "max_expansions": "The search stops with no_path after this many node expansions.",
        "time_limit": "The search stops with no_path after this many seconds.",
        "xy_cell": "Revisit pruning: (x, y) cell size, metres.",
        "heading_cell": "Revisit pruning: heading cell size, radians.",
        # Options beyond the paper (planner extensions); described when the model has them.
        "collision": "centerline: the paper's check on the inflated map; footprint: the vehicle rectangle "
        "on the original map.",
        "directions": "reverse (the paper), forward, or both (gear changes allowed).",
        "reverse_cost": "Multiplier on reverse motion when directions is both.",
        "direction_switch_cost": "Added to the cost at every gear change.",
        "heuristic": "quadratic (Eq. 10), reeds_shepp, holonomic, or max.",
        "heuristic_weight": "Scales the length heuristics (1 = plain A*; default 2; unused by the quadratic heuristic).",
        "analytic_expansion": "Try a Reeds-Shepp curve from expanded nodes straight to the goal.",
        "analytic_interval": "Try it at every N-th expansion.",
        "retry": "Beyond the paper's configuration: retry on a finer lattice with shorter primitives when "
        "no path is found (false: one search only).",
        "partial_branches": "Keep a colliding branch up to its last free path sample (multi-point turns in "
        "tight slots).",
        "search_from": "start (the paper) or goal: grow the tree from the goal and connect to the start with an "
        "analytic curve (needs directions: both and analytic_expansion: true); auto (the default beyond the "
        "paper): from the goal when it is the tight end (body clearance below a quarter of the car's width and "
        "below the start's), else from the start.",
    },
    "GoalTolerance": {
        "position": "Metres.",
        "heading": "Radians.",
    },
    "Pose": {
        "x": "Metres.",
        "y": "Metres.",
        "psi": "Heading, radians counter-clockwise from +x.",
    },
}


def scenario_json_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a scenario file, with descriptions."""
    schema = Scenario.model_json_schema()
    models = {"Scenario": schema, **schema.get("$defs", {})}
    for model, props in DESCRIPTIONS.items():
        target = models.get(model, {}).get("properties", {})
        for name, text in props.items():
            if name in target:
                target[name]["description"] = text
    # `obstacles:` with every item commented out is YAML null, which the loader reads as no obstacles
    obst = models["MapSpec"]["properties"]["obstacles"]
    if obst.get("type") == "array":
        obst["type"] = ["array", "null"]
    return {
        "$schema": DIALECT,
        "title": "hastar scenario",
        **{k: v for k, v in schema.items() if k != "title"},
    }

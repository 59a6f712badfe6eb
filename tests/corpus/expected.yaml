# file in bad/ -> the field hastar must name and a substring of its one-line message.
# Every file must make `hastar plan FILE` exit 2 with exactly one line on stderr:
#   FILE: FIELD: MESSAGE   (FIELD omitted when the problem is the file itself)
a_directory.yaml:
  field: ''
  message: is a directory, not a scenario file
billion_laughs.yaml:
  field: line 6
  message: expands to more than 525,312 nodes
binary_tag.yaml:
  field: planner.speed
  message: valid number
bounds_billions_of_cells.yaml:
  field: map
  message: grid would need 1e+14 cells
bounds_inverted.yaml:
  field: map.bounds
  message: xmin < xmax
bounds_three_numbers.yaml:
  field: map.bounds
  message: at least 4 items
deeply_nested_100.yaml:
  field: line 1
  message: nesting deeper than 64 levels
deeply_nested_100000.yaml:
  field: line 1
  message: nesting deeper than 64 levels
duplicate_key.yaml:
  field: line 9
  message: duplicate key 'speed'
empty.yaml:
  field: ''
  message: the file is empty
empty_polygon.yaml:
  field: map.obstacles[0]
  message: at least 2 items
goal_in_collision.yaml:
  field: goal
  message: goal pose (15, 2, 0) is in collision
goal_outside_bounds.yaml:
  field: goal
  message: goal (14, -4.5) is outside the map bounds
goal_tolerance_zero.yaml:
  field: planner.goal_tolerance.position
  message: greater than 0
huge_coordinate.yaml:
  field: start.x
  message: beyond
huge_integer.yaml:
  field: vehicle.width
  message: number too large
inf_speed.yaml:
  field: planner.speed
  message: finite number
key_not_text.yaml:
  field: (top level)
  message: key 1.5 is not a name
length_below_wheelbase.yaml:
  field: vehicle
  message: length must exceed wheelbase
missing_goal.yaml:
  field: goal
  message: Field required
missing_map.yaml:
  field: map
  message: Field required
missing_pose_field.yaml:
  field: start.psi
  message: Field required
missing_start.yaml:
  field: start
  message: Field required
name_dot_dot.yaml:
  field: name
  message: must not start with '.'
name_not_text.yaml:
  field: name
  message: valid string
name_with_path_separators.yaml:
  field: name
  message: may hold only letters
nan_resolution.yaml:
  field: map.resolution
  message: finite number
negative_time_step.yaml:
  field: planner.time_step
  message: greater than 0
non_utf8.yaml:
  field: ''
  message: not valid UTF-8 (byte 13)
obstacle_work_too_large.yaml:
  field: map.obstacles
  message: rasterizing the obstacles would take
one_point_polygon.yaml:
  field: map.obstacles[0]
  message: at least 2 items
only_comments.yaml:
  field: ''
  message: the file is empty
polygon_point_three_numbers.yaml:
  field: map.obstacles[0][1]
  message: at most 2 items
primitives_too_fine.yaml:
  field: planner
  message: motion primitives would need 4.88e+06 collision points
python_name_tag.yaml:
  field: line 9
  message: could not determine a constructor
python_object_tag.yaml:
  field: line 1
  message: could not determine a constructor
q_huge_weight.yaml:
  field: planner.Q
  message: at most 1e+09
q_not_positive_definite.yaml:
  field: planner.Q
  message: positive definite
q_not_symmetric.yaml:
  field: planner.Q
  message: symmetric
rectangle_missing_size.yaml:
  field: map.obstacles[1].size
  message: Field required
rectangle_zero_size.yaml:
  field: map.obstacles[1].size[1]
  message: greater than 0
repeated_vertex_polygon.yaml:
  field: map.obstacles[0]
  message: at least 2 distinct vertices
self_referencing_alias.yaml:
  field: map.obstacles[0]
  message: nested deeper than 64 levels (an alias that contains itself?)
speed_zero.yaml:
  field: planner.speed
  message: non-zero
start_in_collision.yaml:
  field: start
  message: start pose (9, 7, 0) is in collision
start_outside_bounds.yaml:
  field: start
  message: start (30, 3) is outside the map bounds
steering_duplicates.yaml:
  field: planner.steering_angles
  message: distinct
steering_empty.yaml:
  field: planner.steering_angles
  message: at least 1 item
steering_half_pi.yaml:
  field: planner.steering_angles
  message: not within (-pi/2, pi/2)
steering_near_half_pi.yaml:
  field: planner.steering_angles
  message: beyond any car's lock
time_step_not_a_divisor.yaml:
  field: planner
  message: whole number of time_steps
top_level_list.yaml:
  field: (top level)
  message: expected a mapping of sections, got a list
top_level_text.yaml:
  field: (top level)
  message: expected a mapping of sections, got text
unknown_key_wheelbse.yaml:
  field: vehicle.wheelbse
  message: unknown key
unknown_section_planer.yaml:
  field: planer
  message: unknown key
utf16.yaml:
  field: ''
  message: not valid UTF-8 (byte 0)
width_negative.yaml:
  field: vehicle.width
  message: greater than or equal to 0.1
wrong_type_bool_number.yaml:
  field: map.resolution
  message: valid number
wrong_type_bounds_scalar.yaml:
  field: map.bounds
  message: valid list
wrong_type_date.yaml:
  field: start.x
  message: valid number
wrong_type_max_expansions_float.yaml:
  field: planner.max_expansions
  message: valid integer
wrong_type_quoted_number.yaml:
  field: start.x
  message: valid number
wrong_type_resolution_text.yaml:
  field: map.resolution
  message: valid number
wrong_type_section_list.yaml:
  field: vehicle
  message: valid dictionary
yaml_nul_byte.yaml:
  field: line 1
  message: character U+0000 is not allowed in YAML
yaml_syntax_unclosed.yaml:
  field: line 4
  message: 'YAML syntax error: while parsing a flow sequence (from line 3): did not find expected '','' or '']'''
yaml_tab_indent.yaml:
  field: line 4
  message: a tab character
yaml_two_documents.yaml:
  field: line 12
  message: 'expected a single document in the stream (from line 1): but found another document'

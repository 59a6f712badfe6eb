# Imported from the TPCAP case Case1.csv by `hastar import-tpcap`.
# Vehicle: the benchmark's (wheelbase 2.8, overhangs 0.96 front / 0.929 rear, width 1.942,
# steering up to 0.75 rad); bounds: start, goal and obstacles plus a margin.
# trajectory: TPCAP's limits (|v| <= 2.5 m/s, |a| <= 1 m/s^2, steering rate <= 0.5 rad/s): hastar plan
# also writes trajectory.csv, the path smoothed and timed within them.
# The polygons needed no repair.
name: tpcap_case1
map:
  bounds: [-33.0, -29.0, 13.0, -1.0]
  resolution: 0.05
  obstacles:
  - - [-27.4772772205217, -20.1206970670547]
    - [-13.54449831631, -14.5639289410347]
    - [-12.8250820695946, -16.3677593831667]
    - [-26.7578609738064, -21.9245275091866]
  - - [-7.33140777695847, -12.0859808080382]
    - [6.60137112725331, -6.52921268201827]
    - [7.32078737396869, -8.33304312415022]
    - [-6.61199153024308, -13.8898112501702]
  - - [-26.6684777172482, -22.2659643815702]
    - [6.27303390041167, -9.05522345303718]
    - [7.63848515917477, -11.2058091855891]
    - [-25.9516158063976, -23.6314156403333]
vehicle: {wheelbase: 2.8, length: 4.689, width: 1.942, rear_overhang: 0.929}
planner:
  speed: -1.0
  duration: 1.0
  time_step: 0.1
  steering_angles: [-0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75]
  goal_tolerance: {position: 0.1, heading: 0.05}
  collision: footprint
  directions: both
  reverse_cost: 1.0
  direction_switch_cost: 2.0
  heuristic: max
  heuristic_weight: 2.0
  analytic_expansion: true
  analytic_interval: 5
  partial_branches: true
  search_from: goal
  xy_cell: 0.4
  max_expansions: 200000
  time_limit: 120.0
start: {x: -16.0199004975124, y: -13.5074626865672, psi: 0.200398553825878}
goal: {x: -11.3930348258706, y: -14.7512437810945, psi: 0.379494743668899}
trajectory: {max_speed: 2.5, max_acceleration: 1.0, max_steering_rate: 0.5}

# Imported from the TPCAP case Case9.csv by `hastar import-tpcap`.
# Vehicle: the benchmark's (wheelbase 2.8, overhangs 0.96 front / 0.929 rear, width 1.942,
# steering up to 0.75 rad); bounds: start, goal and obstacles plus a margin.
# trajectory: TPCAP's limits (|v| <= 2.5 m/s, |a| <= 1 m/s^2, steering rate <= 0.5 rad/s): hastar plan
# also writes trajectory.csv, the path smoothed and timed within them.
# The polygons needed no repair.
name: tpcap_case9
map:
  bounds: [-27.0, -11.0, 25.0, 8.0]
  resolution: 0.05
  obstacles:
  - - [-16.7558212010326, 2.59857735926188]
    - [-1.81742310401706, 1.24054116862411]
    - [-6.9560552432439, -3.0416522807316]
    - [-21.8944533402595, -1.68361609009382]
  - - [1.66820311861991, 0.923666057475291]
    - [16.6066012156355, -0.434370133162486]
    - [11.4679690764086, -4.71656358251819]
    - [-3.47042902060694, -3.35852739188041]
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
start: {x: 15.3731343283582, y: -3.70646766169154, psi: 0.495551673485828}
goal: {x: -3.73134328358208, y: -1.96517412935323, psi: 0.694738276196703}
trajectory: {max_speed: 2.5, max_acceleration: 1.0, max_steering_rate: 0.5}

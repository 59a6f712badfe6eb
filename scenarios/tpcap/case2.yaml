# Imported from the TPCAP case Case2.csv by `hastar import-tpcap`.
# Vehicle: the benchmark's (wheelbase 2.8, overhangs 0.96 front / 0.929 rear, width 1.942,
# steering up to 0.75 rad); bounds: start, goal and obstacles plus a margin.
# trajectory: TPCAP's limits (|v| <= 2.5 m/s, |a| <= 1 m/s^2, steering rate <= 0.5 rad/s): hastar plan
# also writes trajectory.csv, the path smoothed and timed within them.
# The polygons needed no repair.
name: tpcap_case2
map:
  bounds: [-27.0, -31.0, 14.0, 7.0]
  resolution: 0.05
  obstacles:
  - - [5.13995848718782, -25.2957187653668]
    - [-5.2096245228832, -14.4381807609364]
    - [-1.81555814269828, -11.2029011119882]
    - [8.53402486737274, -22.0604391164186]
  - - [-7.27954112489741, -12.2666731600503]
    - [-17.6291241349684, -1.40913515562]
    - [-14.2350577547835, 1.8261444933282]
    - [-3.88547474471248, -9.03139351110214]
  - - [-17.8563390102952, -1.912209695465]
    - [1.6158082962849, -22.1293782902968]
    - [-2.95591324525998, -25.2110572553382]
    - [-21.4121224314967, -5.50185772067802]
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
start: {x: -8.85572139303482, y: 0.621890547263682, psi: -0.98971402799757}
goal: {x: -5.57213930348259, y: -12.7114427860696, psi: 0.761450646475241}
trajectory: {max_speed: 2.5, max_acceleration: 1.0, max_steering_rate: 0.5}

# Imported from the TPCAP case Case8.csv by `hastar import-tpcap`.
# Vehicle: the benchmark's (wheelbase 2.8, overhangs 0.96 front / 0.929 rear, width 1.942,
# steering up to 0.75 rad); bounds: start, goal and obstacles plus a margin.
# trajectory: TPCAP's limits (|v| <= 2.5 m/s, |a| <= 1 m/s^2, steering rate <= 0.5 rad/s): hastar plan
# also writes trajectory.csv, the path smoothed and timed within them.
# The polygons needed no repair.
name: tpcap_case8
map:
  bounds: [-26.0, -8.0, 18.0, 17.0]
  resolution: 0.05
  obstacles:
  - - [-18.8249592014136, 10.4351969451167]
    - [-4.34785428486401, 6.50920239147612]
    - [-5.57512018233206, 1.98365939456272]
    - [-20.0522250988817, 5.9096539482033]
  - - [-2.03151749821608, 5.88104326289363]
    - [12.4455874183335, 1.95504870925305]
    - [11.2183215208655, -2.57049428766035]
    - [-3.25878339568412, 1.35550026598023]
  - - [-18.6592940640502, 11.0256013014539]
    - [-18.7549333895251, 10.6430439995541]
    - [11.65837211151, 2.32242268323313]
    - [11.7221316618266, 2.54558110934135]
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
start: {x: -13.3333333333333, y: 2.36318407960199, psi: -0.242208587109621}
goal: {x: -3.43283582089552, y: 5.29850746268657, psi: -1.83561365670069}
trajectory: {max_speed: 2.5, max_acceleration: 1.0, max_steering_rate: 0.5}

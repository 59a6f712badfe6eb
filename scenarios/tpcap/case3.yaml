# Imported from the TPCAP case Case3.csv by `hastar import-tpcap`.
# Vehicle: the benchmark's (wheelbase 2.8, overhangs 0.96 front / 0.929 rear, width 1.942,
# steering up to 0.75 rad); bounds: start, goal and obstacles plus a margin.
# trajectory: TPCAP's limits (|v| <= 2.5 m/s, |a| <= 1 m/s^2, steering rate <= 0.5 rad/s): hastar plan
# also writes trajectory.csv, the path smoothed and timed within them.
# The polygons needed no repair.
name: tpcap_case3
map:
  bounds: [-23.0, -28.0, 22.0, 5.0]
  resolution: 0.05
  obstacles:
  - - [-10.8293368883947, -0.984601061110563]
    - [1.21278392036841, -9.92816446878843]
    - [-5.40447415429951, -10.9052092851823]
    - [-17.4465949630626, -1.96164587750448]
  - - [4.42401613603857, -12.3131147108359]
    - [16.4661369448017, -21.2566781185137]
    - [9.84887887013376, -22.2337229349077]
    - [-2.19324193862935, -13.2901595272298]
  - - [-15.6936071539831, -3.61660423903895]
    - [-5.28079017512342, -11.4012661337775]
    - [-3.3179908085013, -11.101856060903]
    - [-2.95204516387684, -13.4306010721495]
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
start: {x: -3.88059701492537, y: -2.2636815920398, psi: -0.912370953011526}
goal: {x: -1.89054726368159, y: -11.8159203980099, psi: 0.146591855791659}
trajectory: {max_speed: 2.5, max_acceleration: 1.0, max_steering_rate: 0.5}

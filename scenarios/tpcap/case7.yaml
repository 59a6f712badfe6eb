# Imported from the TPCAP case Case7.csv by `hastar import-tpcap --tight`.
# Vehicle: the benchmark's (wheelbase 2.8, overhangs 0.96 front / 0.929 rear, width 1.942,
# steering up to 0.75 rad); bounds: start, goal and obstacles plus a margin.
# trajectory: TPCAP's limits (|v| <= 2.5 m/s, |a| <= 1 m/s^2, steering rate <= 0.5 rad/s): hastar plan
# also writes trajectory.csv, the path smoothed and timed within them.
# --tight: short primitives and a fine revisit lattice for a very narrow slot.
# The polygons needed no repair.
name: tpcap_case7
map:
  bounds: [-31.0, -22.0, -1.0, 20.0]
  resolution: 0.05
  obstacles:
  - - [-25.0356704334168, -15.8687106979634]
    - [-17.7168452147869, -2.77539952702015]
    - [-16.0216978618555, -3.7229434319921]
    - [-23.3405230804853, -16.8162546029354]
  - - [-15.1850196108223, 1.75401325071482]
    - [-7.86619439219243, 14.8473244216581]
    - [-6.17104703926097, 13.8997805166862]
    - [-13.4898722578908, 0.80646934574288]
  - - [-14.1068214192561, 3.95804631183211]
    - [-18.5964333705044, -3.83970076138868]
    - [-18.7539636144079, -3.76093563943696]
    - [-13.1616399558354, 5.80902667769764]
vehicle: {wheelbase: 2.8, length: 4.689, width: 1.942, rear_overhang: 0.929}
planner:
  speed: -1.0
  duration: 0.24
  time_step: 0.03
  steering_angles: [-0.75, -0.375, 0.0, 0.375, 0.75]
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
  xy_cell: 0.02
  max_expansions: 200000
  time_limit: 300.0
  heading_cell: 0.008726646259971648
start: {x: -11.2935323383085, y: 1.06965174129354, psi: 1.01580059945631}
goal: {x: -16.318407960199, y: -2.2636815920398, psi: 1.06108913266801}
trajectory: {max_speed: 2.5, max_acceleration: 1.0, max_steering_rate: 0.5}

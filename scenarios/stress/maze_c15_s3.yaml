# Stress lot (issue 13): maze(seed=3, cell=15.0).
# 4 x 4 cells of 15 m, 0 extra openings; route 7 cells (~105 m centre to centre).
# Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s).
# Written by benchmarks/make_stress.py; regenerate rather than edit.
name: stress_maze_c15_s3
map:
  bounds: [0.0, 0.0, 60.0, 60.0]
  resolution: 0.1
  obstacles:
  - {center: [30.0, 0.15], size: [60.0, 0.3], heading: 0.0}
  - {center: [30.0, 59.85], size: [60.0, 0.3], heading: 0.0}
  - {center: [0.15, 30.0], size: [59.4, 0.3], heading: 1.570796}
  - {center: [59.85, 30.0], size: [59.4, 0.3], heading: 1.570796}
  - {center: [15.0, 7.5], size: [15.3, 0.3], heading: 1.570796}
  - {center: [15.0, 37.5], size: [15.3, 0.3], heading: 1.570796}
  - {center: [30.0, 52.5], size: [15.3, 0.3], heading: 1.570796}
  - {center: [45.0, 37.5], size: [15.3, 0.3], heading: 1.570796}
  - {center: [7.5, 30.0], size: [15.3, 0.3], heading: 0.0}
  - {center: [22.5, 15.0], size: [15.3, 0.3], heading: 0.0}
  - {center: [22.5, 30.0], size: [15.3, 0.3], heading: 0.0}
  - {center: [37.5, 15.0], size: [15.3, 0.3], heading: 0.0}
  - {center: [37.5, 30.0], size: [15.3, 0.3], heading: 0.0}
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
  time_limit: 60.0
start: {x: 7.5, y: 6.0845, psi: 1.570796}
goal: {x: 23.9155, y: 7.5, psi: 3.141593}

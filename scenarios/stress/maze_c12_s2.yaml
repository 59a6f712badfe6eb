# Stress lot (issue 13): maze(seed=2, cell=12.0).
# 5 x 5 cells of 12 m, 0 extra openings; route 8 cells (~96 m centre to centre).
# Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s).
# Written by benchmarks/make_stress.py; regenerate rather than edit.
name: stress_maze_c12_s2
map:
  bounds: [0.0, 0.0, 60.0, 60.0]
  resolution: 0.1
  obstacles:
  - {center: [30.0, 0.15], size: [60.0, 0.3], heading: 0.0}
  - {center: [30.0, 59.85], size: [60.0, 0.3], heading: 0.0}
  - {center: [0.15, 30.0], size: [59.4, 0.3], heading: 1.570796}
  - {center: [59.85, 30.0], size: [59.4, 0.3], heading: 1.570796}
  - {center: [12.0, 6.0], size: [12.3, 0.3], heading: 1.570796}
  - {center: [12.0, 42.0], size: [12.3, 0.3], heading: 1.570796}
  - {center: [36.0, 30.0], size: [12.3, 0.3], heading: 1.570796}
  - {center: [48.0, 18.0], size: [12.3, 0.3], heading: 1.570796}
  - {center: [48.0, 30.0], size: [12.3, 0.3], heading: 1.570796}
  - {center: [48.0, 42.0], size: [12.3, 0.3], heading: 1.570796}
  - {center: [6.0, 24.0], size: [12.3, 0.3], heading: 0.0}
  - {center: [18.0, 12.0], size: [12.3, 0.3], heading: 0.0}
  - {center: [18.0, 24.0], size: [12.3, 0.3], heading: 0.0}
  - {center: [18.0, 36.0], size: [12.3, 0.3], heading: 0.0}
  - {center: [30.0, 12.0], size: [12.3, 0.3], heading: 0.0}
  - {center: [30.0, 24.0], size: [12.3, 0.3], heading: 0.0}
  - {center: [30.0, 36.0], size: [12.3, 0.3], heading: 0.0}
  - {center: [30.0, 48.0], size: [12.3, 0.3], heading: 0.0}
  - {center: [42.0, 12.0], size: [12.3, 0.3], heading: 0.0}
  - {center: [42.0, 48.0], size: [12.3, 0.3], heading: 0.0}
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
start: {x: 6.0, y: 4.5845, psi: 1.570796}
goal: {x: 19.4155, y: 42.0, psi: 3.141593}

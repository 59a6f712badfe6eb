# Stress lot (issue 13): maze(seed=6, cell=7.5, knock=6, turn_around=True).
# 8 x 8 cells of 7.5 m, 6 extra openings; route 13 cells (~98 m centre to centre).
# Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s).
# Written by benchmarks/make_stress.py; regenerate rather than edit.
name: stress_maze_c7p5_s6_turn
map:
  bounds: [0.0, 0.0, 60.0, 60.0]
  resolution: 0.1
  obstacles:
  - {center: [30.0, 0.15], size: [60.0, 0.3], heading: 0.0}
  - {center: [30.0, 59.85], size: [60.0, 0.3], heading: 0.0}
  - {center: [0.15, 30.0], size: [59.4, 0.3], heading: 1.570796}
  - {center: [59.85, 30.0], size: [59.4, 0.3], heading: 1.570796}
  - {center: [7.5, 33.75], size: [7.8, 0.3], heading: 1.570796}
  - {center: [7.5, 48.75], size: [7.8, 0.3], heading: 1.570796}
  - {center: [15.0, 18.75], size: [7.8, 0.3], heading: 1.570796}
  - {center: [15.0, 26.25], size: [7.8, 0.3], heading: 1.570796}
  - {center: [15.0, 41.25], size: [7.8, 0.3], heading: 1.570796}
  - {center: [15.0, 48.75], size: [7.8, 0.3], heading: 1.570796}
  - {center: [22.5, 33.75], size: [7.8, 0.3], heading: 1.570796}
  - {center: [22.5, 41.25], size: [7.8, 0.3], heading: 1.570796}
  - {center: [22.5, 56.25], size: [7.8, 0.3], heading: 1.570796}
  - {center: [30.0, 11.25], size: [7.8, 0.3], heading: 1.570796}
  - {center: [30.0, 41.25], size: [7.8, 0.3], heading: 1.570796}
  - {center: [30.0, 48.75], size: [7.8, 0.3], heading: 1.570796}
  - {center: [37.5, 3.75], size: [7.8, 0.3], heading: 1.570796}
  - {center: [37.5, 18.75], size: [7.8, 0.3], heading: 1.570796}
  - {center: [37.5, 26.25], size: [7.8, 0.3], heading: 1.570796}
  - {center: [37.5, 33.75], size: [7.8, 0.3], heading: 1.570796}
  - {center: [45.0, 33.75], size: [7.8, 0.3], heading: 1.570796}
  - {center: [45.0, 41.25], size: [7.8, 0.3], heading: 1.570796}
  - {center: [52.5, 26.25], size: [7.8, 0.3], heading: 1.570796}
  - {center: [52.5, 33.75], size: [7.8, 0.3], heading: 1.570796}
  - {center: [52.5, 41.25], size: [7.8, 0.3], heading: 1.570796}
  - {center: [3.75, 7.5], size: [7.8, 0.3], heading: 0.0}
  - {center: [3.75, 22.5], size: [7.8, 0.3], heading: 0.0}
  - {center: [3.75, 45.0], size: [7.8, 0.3], heading: 0.0}
  - {center: [11.25, 15.0], size: [7.8, 0.3], heading: 0.0}
  - {center: [11.25, 30.0], size: [7.8, 0.3], heading: 0.0}
  - {center: [11.25, 37.5], size: [7.8, 0.3], heading: 0.0}
  - {center: [18.75, 7.5], size: [7.8, 0.3], heading: 0.0}
  - {center: [18.75, 45.0], size: [7.8, 0.3], heading: 0.0}
  - {center: [26.25, 15.0], size: [7.8, 0.3], heading: 0.0}
  - {center: [26.25, 22.5], size: [7.8, 0.3], heading: 0.0}
  - {center: [26.25, 30.0], size: [7.8, 0.3], heading: 0.0}
  - {center: [26.25, 52.5], size: [7.8, 0.3], heading: 0.0}
  - {center: [33.75, 15.0], size: [7.8, 0.3], heading: 0.0}
  - {center: [33.75, 37.5], size: [7.8, 0.3], heading: 0.0}
  - {center: [41.25, 7.5], size: [7.8, 0.3], heading: 0.0}
  - {center: [41.25, 15.0], size: [7.8, 0.3], heading: 0.0}
  - {center: [41.25, 22.5], size: [7.8, 0.3], heading: 0.0}
  - {center: [41.25, 52.5], size: [7.8, 0.3], heading: 0.0}
  - {center: [48.75, 15.0], size: [7.8, 0.3], heading: 0.0}
  - {center: [48.75, 45.0], size: [7.8, 0.3], heading: 0.0}
  - {center: [48.75, 52.5], size: [7.8, 0.3], heading: 0.0}
  - {center: [56.25, 52.5], size: [7.8, 0.3], heading: 0.0}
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
start: {x: 5.1655, y: 3.75, psi: 3.141593}
goal: {x: 5.1655, y: 56.25, psi: 3.141593}

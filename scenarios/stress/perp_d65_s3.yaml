# Stress lot (issue 13): perpendicular(seed=3, driveway=6.5, slot_w=2.6, depth=5.4).
# 9 slots 2.6 x 5.4 m off a 6.5 m driveway, target slot 5.
# Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s).
# Written by benchmarks/make_stress.py; regenerate rather than edit.
name: stress_perp_d65_s3
map:
  bounds: [0.0, -5.7, 27.4, 6.8]
  resolution: 0.05
  obstacles:
  - {center: [3.390382, -2.675351], size: [4.6, 1.9], heading: 1.546444}
  - {center: [5.893715, -2.802078], size: [4.6, 1.9], heading: 1.584871}
  - {center: [11.105022, -2.720812], size: [4.6, 1.9], heading: 1.576004}
  - {center: [13.83688, -2.76474], size: [4.6, 1.9], heading: 1.579709}
  - {center: [18.837816, -2.849553], size: [4.6, 1.9], heading: 1.599204}
  - {center: [21.444196, -2.582487], size: [4.6, 1.9], heading: 1.575906}
  - {center: [24.181983, -2.840896], size: [4.6, 1.9], heading: 1.583214}
  - {center: [13.7, -5.55], size: [27.4, 0.3], heading: 0.0}
  - {center: [1.0, -2.7], size: [2.0, 5.4], heading: 0.0}
  - {center: [26.4, -2.7], size: [2.0, 5.4], heading: 0.0}
  - {center: [13.7, 6.65], size: [27.4, 0.3], heading: 0.0}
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
start: {x: 3.929, y: 3.174546, psi: 0.0}
goal: {x: 16.3, y: -4.171, psi: 1.570796}

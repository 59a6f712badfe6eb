# Stress lot (issue 13): perpendicular(seed=5, driveway=5.0, slot_w=2.6, depth=5.3).
# 9 slots 2.6 x 5.3 m off a 5 m driveway, target slot 5.
# Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s).
# Written by benchmarks/make_stress.py; regenerate rather than edit.
name: stress_perp_d50_s5
map:
  bounds: [0.0, -5.6, 27.4, 5.3]
  resolution: 0.05
  obstacles:
  - {center: [3.304598, -2.66426], size: [4.6, 1.9], heading: 1.544032}
  - {center: [5.872542, -2.736417], size: [4.6, 1.9], heading: 1.543722}
  - {center: [8.545711, -2.679647], size: [4.6, 1.9], heading: 1.566893}
  - {center: [11.219303, -2.496731], size: [4.6, 1.9], heading: 1.564341}
  - {center: [13.753007, -2.731759], size: [4.6, 1.9], heading: 1.574132}
  - {center: [19.013895, -2.730736], size: [4.6, 1.9], heading: 1.581547}
  - {center: [21.418196, -2.481366], size: [4.6, 1.9], heading: 1.593128}
  - {center: [13.7, -5.45], size: [27.4, 0.3], heading: 0.0}
  - {center: [1.0, -2.65], size: [2.0, 5.3], heading: 0.0}
  - {center: [26.4, -2.65], size: [2.0, 5.3], heading: 0.0}
  - {center: [13.7, 5.15], size: [27.4, 0.3], heading: 0.0}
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
start: {x: 3.929, y: 2.624497, psi: 0.0}
goal: {x: 16.3, y: -4.071, psi: 1.570796}

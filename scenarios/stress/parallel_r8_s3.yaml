# Stress lot (issue 13): parallel(seed=3, road=8.0, before=True).
# 6 m slot, road 8 m between the parked rows, start behind the slot in the far lane.
# Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s).
# Written by benchmarks/make_stress.py; regenerate rather than edit.
name: stress_parallel_r8_s3
map:
  bounds: [0.0, 0.0, 34.0, 12.7]
  resolution: 0.05
  obstacles:
  - {center: [3.3, 1.318826], size: [4.6, 1.9], heading: -0.002675}
  - {center: [8.75139, 1.39581], size: [4.6, 1.9], heading: -0.01361}
  - {center: [9.7, 1.4], size: [4.6, 1.9], heading: 0.009383}
  - {center: [20.3, 1.4], size: [4.6, 1.9], heading: -0.015453}
  - {center: [26.180765, 1.378246], size: [4.6, 1.9], heading: 0.00067}
  - {center: [3.445942, 11.3], size: [4.6, 1.9], heading: 0.0}
  - {center: [16.179, 11.3], size: [4.6, 1.9], heading: 0.0}
  - {center: [22.823324, 11.3], size: [4.6, 1.9], heading: 0.0}
  - {center: [17.0, 0.125], size: [34.0, 0.25], heading: 0.0}
  - {center: [17.0, 12.575], size: [34.0, 0.25], heading: 0.0}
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
start: {x: 4.0, y: 8.079, psi: 0.0}
goal: {x: 13.5845, y: 1.521, psi: 0.0}

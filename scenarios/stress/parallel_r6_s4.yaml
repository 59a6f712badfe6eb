# Stress lot (issue 13): parallel(seed=4, road=6.5, before=False).
# 6 m slot, road 6.5 m between the parked rows, start ahead of the slot in the far lane.
# Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s).
# Written by benchmarks/make_stress.py; regenerate rather than edit.
name: stress_parallel_r6_s4
map:
  bounds: [0.0, 0.0, 34.0, 11.2]
  resolution: 0.05
  obstacles:
  - {center: [3.3, 1.316167], size: [4.6, 1.9], heading: 0.004294}
  - {center: [9.7, 1.4], size: [4.6, 1.9], heading: -0.004941}
  - {center: [20.3, 1.4], size: [4.6, 1.9], heading: 0.012076}
  - {center: [26.006797, 1.334906], size: [4.6, 1.9], heading: 0.014865}
  - {center: [9.931642, 9.8], size: [4.6, 1.9], heading: 0.0}
  - {center: [29.863191, 9.8], size: [4.6, 1.9], heading: 0.0}
  - {center: [17.0, 0.125], size: [34.0, 0.25], heading: 0.0}
  - {center: [17.0, 11.075], size: [34.0, 0.25], heading: 0.0}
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
start: {x: 26.0, y: 6.579, psi: 3.141593}
goal: {x: 13.5845, y: 1.521, psi: 0.0}

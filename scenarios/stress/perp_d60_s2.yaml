# Stress lot (issue 13): perpendicular(seed=2, driveway=6.0, slot_w=2.7, depth=5.3).
# 9 slots 2.7 x 5.3 m off a 6 m driveway, target slot 5.
# Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s).
# Written by benchmarks/make_stress.py; regenerate rather than edit.
name: stress_perp_d60_s2
map:
  bounds: [0.0, -5.6, 28.3, 6.3]
  resolution: 0.05
  obstacles:
  - {center: [3.444268, -2.722425], size: [4.6, 1.9], heading: 1.576802}
  - {center: [5.95637, -2.733456], size: [4.6, 1.9], heading: 1.557294}
  - {center: [8.76868, -2.704981], size: [4.6, 1.9], heading: 1.566754}
  - {center: [11.426835, -2.560045], size: [4.6, 1.9], heading: 1.598842}
  - {center: [14.117487, -2.693824], size: [4.6, 1.9], heading: 1.561554}
  - {center: [19.667363, -2.517331], size: [4.6, 1.9], heading: 1.559885}
  - {center: [22.241273, -2.541872], size: [4.6, 1.9], heading: 1.547229}
  - {center: [14.15, -5.45], size: [28.3, 0.3], heading: 0.0}
  - {center: [1.0, -2.65], size: [2.0, 5.3], heading: 0.0}
  - {center: [27.3, -2.65], size: [2.0, 5.3], heading: 0.0}
  - {center: [14.15, 6.15], size: [28.3, 0.3], heading: 0.0}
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
start: {x: 3.929, y: 2.821144, psi: 0.0}
goal: {x: 16.85, y: -4.071, psi: 1.570796}

# Stress lot (issue 13): perpendicular(seed=4, driveway=6.0, slot_w=2.8, depth=5.5).
# 9 slots 2.8 x 5.5 m off a 6 m driveway, target slot 5.
# Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s).
# Written by benchmarks/make_stress.py; regenerate rather than edit.
name: stress_perp_d60_s4
map:
  bounds: [0.0, -5.8, 29.2, 6.3]
  resolution: 0.05
  obstacles:
  - {center: [3.542873, -2.925749], size: [4.6, 1.9], heading: 1.577238}
  - {center: [6.29057, -2.897642], size: [4.6, 1.9], heading: 1.593094}
  - {center: [9.120665, -2.806854], size: [4.6, 1.9], heading: 1.566626}
  - {center: [11.945246, -2.839082], size: [4.6, 1.9], heading: 1.598932}
  - {center: [14.503308, -2.767345], size: [4.6, 1.9], heading: 1.583088}
  - {center: [20.249697, -2.909981], size: [4.6, 1.9], heading: 1.570668}
  - {center: [23.000068, -2.662425], size: [4.6, 1.9], heading: 1.561793}
  - {center: [25.806626, -2.757649], size: [4.6, 1.9], heading: 1.597143}
  - {center: [14.6, -5.65], size: [29.2, 0.3], heading: 0.0}
  - {center: [1.0, -2.75], size: [2.0, 5.5], heading: 0.0}
  - {center: [28.2, -2.75], size: [2.0, 5.5], heading: 0.0}
  - {center: [14.6, 6.15], size: [29.2, 0.3], heading: 0.0}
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
start: {x: 3.929, y: 3.049209, psi: 0.0}
goal: {x: 17.4, y: -4.271, psi: 1.570796}

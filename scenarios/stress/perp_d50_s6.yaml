# Stress lot (issue 13): perpendicular(seed=6, driveway=5.0, slot_w=2.5, depth=5.5).
# 9 slots 2.5 x 5.5 m off a 5 m driveway, target slot 4.
# Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s).
# Written by benchmarks/make_stress.py; regenerate rather than edit.
name: stress_perp_d50_s6
map:
  bounds: [0.0, -5.8, 26.5, 5.3]
  resolution: 0.05
  obstacles:
  - {center: [3.21072, -2.837651], size: [4.6, 1.9], heading: 1.600043}
  - {center: [5.802297, -2.851011], size: [4.6, 1.9], heading: 1.581591}
  - {center: [15.602669, -2.65637], size: [4.6, 1.9], heading: 1.590417}
  - {center: [18.114425, -2.887768], size: [4.6, 1.9], heading: 1.591788}
  - {center: [20.78824, -2.913315], size: [4.6, 1.9], heading: 1.551977}
  - {center: [23.32784, -2.788043], size: [4.6, 1.9], heading: 1.547209}
  - {center: [13.25, -5.65], size: [26.5, 0.3], heading: 0.0}
  - {center: [1.0, -2.75], size: [2.0, 5.5], heading: 0.0}
  - {center: [25.5, -2.75], size: [2.0, 5.5], heading: 0.0}
  - {center: [13.25, 5.15], size: [26.5, 0.3], heading: 0.0}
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
start: {x: 3.929, y: 2.719712, psi: 0.0}
goal: {x: 13.25, y: -4.271, psi: 1.570796}

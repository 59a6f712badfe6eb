# Stress lot (issue 13): perpendicular(seed=1, driveway=5.5, slot_w=2.9, depth=5.5).
# 9 slots 2.9 x 5.5 m off a 5.5 m driveway, target slot 4.
# Vehicle: TPCAP's car; planner: what `hastar import-tpcap` writes (time limit 60 s).
# Written by benchmarks/make_stress.py; regenerate rather than edit.
name: stress_perp_d55_s1
map:
  bounds: [0.0, -5.8, 30.1, 5.8]
  resolution: 0.05
  obstacles:
  - {center: [3.343248, -2.665405], size: [4.6, 1.9], heading: 1.559506}
  - {center: [6.448311, -2.82724], size: [4.6, 1.9], heading: 1.573772}
  - {center: [12.161443, -2.85108], size: [4.6, 1.9], heading: 1.588102}
  - {center: [17.936049, -2.909787], size: [4.6, 1.9], heading: 1.564983}
  - {center: [20.778694, -2.724891], size: [4.6, 1.9], heading: 1.557621}
  - {center: [23.894221, -2.661503], size: [4.6, 1.9], heading: 1.584284}
  - {center: [26.583067, -2.901804], size: [4.6, 1.9], heading: 1.598992}
  - {center: [15.05, -5.65], size: [30.1, 0.3], heading: 0.0}
  - {center: [1.0, -2.75], size: [2.0, 5.5], heading: 0.0}
  - {center: [29.1, -2.75], size: [2.0, 5.5], heading: 0.0}
  - {center: [15.05, 5.65], size: [30.1, 0.3], heading: 0.0}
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
start: {x: 3.929, y: 2.759641, psi: 0.0}
goal: {x: 15.05, y: -4.271, psi: 1.570796}

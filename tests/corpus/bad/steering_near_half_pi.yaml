name: corpus_base
map:
  bounds: [0, 0, 20, 10]
  resolution: 0.1
  obstacles:
    - [[8, 6], [12, 6], [12, 10], [8, 10]]
    - {center: [16, 2], size: [4.8, 1.9], heading: 0}
vehicle: {wheelbase: 2.896, length: 4.878, width: 1.935}
planner: {steering_angles: [-1.5707, 0, 1.5707], speed: 1.0, max_expansions: 2000}
start: {x: 3, y: 3, psi: 0}
goal: {x: 14, y: 4.5, psi: 0}

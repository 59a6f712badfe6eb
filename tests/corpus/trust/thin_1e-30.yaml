name: trust
map:
  bounds: [0, 0, 40, 40]
  resolution: 0.1
  obstacles:
  - center: [20, 20]
    size: [1.0e-30, 40]
    heading: 0.0
  - center: [2, 38]
    size: [1, 1]
  - - [36, 36]
    - [38, 36]
    - [38, 38]
    - [36, 38]
vehicle: {wheelbase: 2.896, length: 4.878, width: 1.935}
planner: {speed: 1.0, directions: both}
start: {x: 5, y: 20, psi: 0}
goal: {x: 35, y: 20, psi: 0}

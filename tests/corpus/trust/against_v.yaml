name: trust
map:
  bounds: [0, 0, 40, 40]
  resolution: 0.1
  obstacles:
  - - [1, 1]
    - [2, 1]
    - [2, 2]
vehicle: {wheelbase: 2.896, length: 4.878, width: 1.935}
planner: {speed: 1.0, directions: both}
start: {x: 20.0, y: 20.0, psi: 0.0}
goal: {x: 10.0, y: 20.0, psi: 0.0}

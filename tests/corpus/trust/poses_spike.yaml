name: trust
map:
  bounds: [0, 0, 40, 40]
  resolution: 0.1
  obstacles:
  - - [19, 0.5]
    - [21, 0.5]
    - [21, 1.5]
    - [20, 1.5]
    - [20, 39]
    - [20.0000000000001, 39]
    - [19.9999999999999, 1.5]
    - [19, 1.5]
vehicle: {wheelbase: 2.896, length: 4.878, width: 1.935}
planner: {speed: 1.0, directions: both}
start: {x: 5, y: 30, psi: 0}
goal: {x: 35, y: 30, psi: 0}

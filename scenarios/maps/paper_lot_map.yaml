# The paper's lot (scenarios/paper_reverse_parking.yaml) as a ROS map_server map: paper_lot.pgm,
# rasterized at 0.05 m by make_maps.py (every cell that meets an obstacle is occupied).
# Same vehicle, planner, start and goal as the polygon scenario.
name: paper_lot_map
map:
  ros_map: paper_lot.yaml
vehicle: {wheelbase: 2.896, length: 4.878, width: 1.935}
planner:
  Q: [[1, 0, 0], [0, 5, 0], [0, 0, 1]]
  K_A: 0.1
  speed: -1.0
  duration: 1.0
  steering_angles: [-0.75, -0.35, 0.0, 0.35, 0.75]
  goal_tolerance: {position: 0.3, heading: 0.05}
start: {x: 22.0, y: 8.75, psi: 0.0}
goal:  {x: 13.65, y: 1.35, psi: 1.5708}

# 60 x 30 m map with parking bays 2 m wide for the 1.75 m car (0.125 m to spare on each side); the car comes
# from the open area above, turns down the 8 m strip beside the bays and reverses into one: the map is
# zm0612/Hybrid_A_Star's maps/map_parking.png (BSD 3-clause, notice in maps/zm0612_map_parking.yaml), 1 m
# cells. There start and goal are set by hand in RViz; these poses are hastar's. The car is the
# karlkurzer/path_planner one those maps were drawn for (2.65 x 1.75 m, 6 m turning radius: wheelbase 2 m,
# steering up to atan(2/6) = 0.3217 rad). The planner block states only what leaves the paper's
# configuration; every other key is hastar's default.
name: zm0612_map_parking
map:
  ros_map: maps/zm0612_map_parking.yaml
vehicle: {wheelbase: 2.0, length: 2.65, width: 1.75, rear_overhang: 0.325}
planner:
  speed: 1.0
  steering_angles: [-0.3217, -0.1608, 0.0, 0.1608, 0.3217]
  collision: footprint
  directions: both
  heuristic: max
  analytic_expansion: true
start: {x: 20, y: 25, psi: 3.141592653589793}
goal: {x: 10.5, y: 9, psi: 3.141592653589793}

# The demo scene of PythonRobotics' Hybrid A* (AtsushiSakai/PythonRobotics, MIT licence;
# PathPlanning/HybridAStar/hybrid_a_star.py, main(), and car.py): a 60 x 60 m square with two
# walls, x = 20 for y in [0, 39] and x = 40 for y in [21, 60] (there drawn as points 1 m apart,
# here as the lines they sample); start (10, 10) facing north, goal (50, 50) facing south.
# Its car: wheelbase 3.0 m, 2.0 m wide, front end 3.3 m and rear end 1.0 m from the rear axle,
# steering up to 0.6 rad. The planner block states only what leaves the paper's configuration;
# every other key is hastar's default.
name: pythonrobotics_hybrid_astar
map:
  bounds: [0, 0, 60, 60]
  resolution: 0.1
  obstacles:
    - [[20, 0], [20, 39]]
    - [[40, 21], [40, 60]]
vehicle: {wheelbase: 3.0, length: 4.3, width: 2.0, rear_overhang: 1.0}
planner:
  speed: 1.0
  steering_angles: [-0.6, -0.3, 0.0, 0.3, 0.6]
  collision: footprint
  directions: both
  heuristic: max
  analytic_expansion: true
start: {x: 10.0, y: 10.0, psi: 1.5707963}
goal: {x: 50.0, y: 50.0, psi: -1.5707963}

# The demo scene of zhm-real/MotionPlanning's Hybrid A* (HybridAstarPlanner/hybrid_astar.py,
# design_obstacles(51, 31) and main()): a 50 x 30 m box with four walls, y = 15 for x in [10, 20],
# x = 20 for y in [0, 14], x = 30 for y in [15, 29] and x = 40 for y in [0, 15] (there drawn as
# points 1 m apart, here as the lines they sample); start (10, 7) at 120 degrees, goal (45, 20) at
# 90 degrees. Its car: wheelbase 3.5 m, 3.0 m wide, front end 4.5 m and rear end 1.0 m from the
# rear axle, steering up to 0.6 rad. The planner block states only what leaves the paper's
# configuration; every other key is hastar's default.
name: zhm_real_hybrid_astar
map:
  bounds: [0, 0, 50, 30]
  resolution: 0.1
  obstacles:
    - [[10, 15], [20, 15]]
    - [[20, 0], [20, 14]]
    - [[30, 15], [30, 29]]
    - [[40, 0], [40, 15]]
vehicle: {wheelbase: 3.5, length: 5.5, width: 3.0, rear_overhang: 1.0}
planner:
  speed: 1.0
  steering_angles: [-0.6, -0.3, 0.0, 0.3, 0.6]
  collision: footprint
  directions: both
  heuristic: max
  analytic_expansion: true
start: {x: 10.0, y: 7.0, psi: 2.0943951}
goal: {x: 45.0, y: 20.0, psi: 1.5707963}

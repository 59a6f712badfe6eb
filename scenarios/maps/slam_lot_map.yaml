# An irregular, SLAM-like lot (slam_lot.png: noisy walls, ragged parked cars seen as outlines with
# unknown insides, posts, a pillar, sensor speckle), made by make_maps.py.  Unknown cells count as
# occupied (the default).  Reverse into the free stall of the bottom row.
name: slam_lot_map
map:
  ros_map: slam_lot.yaml
  unknown: occupied
start: {x: 29.5, y: 8.5, psi: 0.0}
goal:  {x: 19.15, y: 2.3, psi: 1.5708}
planner:
  collision: footprint   # the rectangle itself: the stall ends at a wall, too close for the paper's stadium

# The paper's lot (scenarios/paper_reverse_parking.yaml) with a curb behind the bottom row:
# a polygon y in [0, 0.2] across the whole width, and the map starting at y = 0.
# The goal pose leaves 0.159 m between the rear bumper and the curb.  The paper's centerline
# check cannot accept that pose (its stadium reaches half a width, 0.97 m, beyond the bumper), so
# this lot is planned with the footprint check (README "Planner options beyond the paper"):
#   hastar plan scenarios/paper_curb.yaml
# With collision: centerline the goal itself fails the check and hastar says so (exit 2).
name: paper_curb
map:
  bounds: [0.0, 0.0, 30.0, 20.0]
  resolution: 0.05
  obstacles:
    - [[0, 19.8], [30, 19.8], [30, 20], [0, 20]]   # wall
    - [[0, 0], [30, 0], [30, 0.2], [0, 0.2]]        # curb
    # bottom row, stall 4 empty
    - {center: [2.85, 2.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [5.55, 2.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [8.25, 2.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [10.95, 2.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [16.35, 2.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [19.05, 2.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [21.75, 2.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [24.45, 2.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [27.15, 2.75], size: [4.8, 1.9], heading: 1.5708}
    # across the driveway
    - {center: [2.85, 14.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [5.55, 14.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [8.25, 14.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [10.95, 14.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [13.65, 14.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [16.35, 14.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [19.05, 14.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [21.75, 14.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [24.45, 14.75], size: [4.8, 1.9], heading: 1.5708}
    - {center: [27.15, 14.75], size: [4.8, 1.9], heading: 1.5708}
vehicle:            # Table 3
  wheelbase: 2.896
  length: 4.878
  width: 1.935
planner:            # Table 3; the rest are the documented defaults
  Q: [[1, 0, 0], [0, 5, 0], [0, 0, 1]]
  K_A: 0.1
  speed: -1.0
  duration: 1.0
  steering_angles: [-0.75, -0.35, 0.0, 0.35, 0.75]
  goal_tolerance: {position: 0.3, heading: 0.05}
  collision: footprint
start: {x: 22.0, y: 8.75, psi: 0.0}
goal:  {x: 13.65, y: 1.35, psi: 1.5708}
# `hastar sweep` start poses over the driveway (README: Sweeps): a 14 x 6 x 3 grid;
# `--samples N --seed S` draws N random poses in the same ranges instead.
# (Quoted so that other YAML 1.1 readers do not take 14:27:14 for a base-60 number.)
sweep:
  x: "14:27:14"
  y: "6:11.5:6"
  psi: "-0.4:0.4:3"

# Imported from the TPCAP case Case10.csv by `hastar import-tpcap`.
# Vehicle: the benchmark's (wheelbase 2.8, overhangs 0.96 front / 0.929 rear, width 1.942,
# steering up to 0.75 rad); bounds: start, goal and obstacles plus a margin.
# trajectory: TPCAP's limits (|v| <= 2.5 m/s, |a| <= 1 m/s^2, steering rate <= 0.5 rad/s): hastar plan
# also writes trajectory.csv, the path smoothed and timed within them.
# The polygons needed no repair.
name: tpcap_case10
map:
  bounds: [-12.0, -25.0, 27.0, 22.0]
  resolution: 0.05
  obstacles:
  - - [-4.59614736394296, 5.42094171263219]
    - [-6.84382632286896, 5.10431666373038]
    - [-3.54726015127377, 1.4219470448307]
    - [2.29522221067715, 3.30544610993067]
  - - [3.42091091634999, -19.9901677095112]
    - [9.96695586281484, -15.1509340240197]
    - [3.03891822941768, -10.862920051449]
    - [-0.506933456835471, -19.5522876775228]
  - - [16.725858735407, 7.64089442605189]
    - [14.1728584900304, 8.57981970131908]
    - [13.739462184837, 5.74433200571997]
    - [14.8669948692069, 1.58314181534665]
    - [21.9891856453988, -0.0630589611317767]
  - - [16.5669119757118, 11.2647092423109]
    - [17.0421887213596, 11.508347793861]
    - [15.6648931863411, 13.3737924806774]
    - [9.4127816127649, 16.6940760383617]
    - [8.70342055300061, 7.63793922285705]
  - - [5.03381790713646, 3.38771108465798]
    - [13.5269665312974, -1.70519736306037]
    - [15.5261102455107, 1.24092741554029]
    - [12.1103154480553, 4.85475448799555]
    - [7.95378625046751, 4.56297267204698]
vehicle: {wheelbase: 2.8, length: 4.689, width: 1.942, rear_overhang: 0.929}
planner:
  speed: -1.0
  duration: 1.0
  time_step: 0.1
  steering_angles: [-0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75]
  goal_tolerance: {position: 0.1, heading: 0.05}
  collision: footprint
  directions: both
  reverse_cost: 1.0
  direction_switch_cost: 2.0
  heuristic: max
  heuristic_weight: 2.0
  analytic_expansion: true
  analytic_interval: 5
  partial_branches: true
  search_from: goal
  xy_cell: 0.4
  max_expansions: 200000
  time_limit: 120.0
start: {x: 1.17953879144713, y: 5.65298514028592, psi: -3.97310641762305}
goal: {x: 12.3304934269534, y: -16.4113936263354, psi: -6.11698657169903}
trajectory: {max_speed: 2.5, max_acceleration: 1.0, max_steering_rate: 0.5}

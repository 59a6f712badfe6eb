# A SLAM-like lot (noise, clutter, unknown regions) drawn by make_maps.py from a fixed seed
image: slam_lot.png
mode: trinary
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196

# The paper lot (scenarios/paper_reverse_parking.yaml) rasterized at 0.05 m by make_maps.py
image: paper_lot.pgm
mode: trinary
resolution: 0.05
origin: [0.0, -3.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.25

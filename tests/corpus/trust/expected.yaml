# case -> the check `hastar verify trust/CASE.yaml trust/CASE.csv` must FAIL (exit 1, NOT verified).
against_v:
  fails: direction
arc_200:
  fails: direction
arc_270:
  fails: direction
arc_359:
  fails: direction
longway_270:
  fails: collision
poses_direction_contradicts:
  fails: direction
poses_forward_in_reverse_lot:
  fails: direction
poses_spike:
  fails: collision
poses_thin:
  fails: collision
spike_0:
  fails: collision
spike_1e-11:
  fails: collision
spike_1e-13:
  fails: collision
thin_1e-16:
  fails: collision
thin_1e-30:
  fails: collision
thin_1e-300:
  fails: collision

# The hand closes on a sphere of 35 mm radius resting 5 mm above the palm.
description: the stable design closes on a sphere, holds 1.5 s, lets go
params: ../hand_stable.yaml
workpiece:
  type: sphere
  size: [0.035]             # m, radius
  pose: [0.0, 0.0, 0.04, 0.0, 0.0, 0.0]   # m, rad: centre 40 mm above the palm centre
force:
  f10: 2.0
  ramp: 0.3
  hold: 1.5
  release: 0.4

# The hand closes on a 50 mm cube turned by 0.3 rad about z_H, a harder force ramp.
description: the paper's design closes on a cube turned 0.3 rad about z, holds 1.5 s, lets go
params: ../hand.yaml
workpiece:
  type: box
  size: [0.05, 0.05, 0.05]                # m
  pose: [0.0, 0.0, 0.03, 0.0, 0.0, 0.3]   # m, rad: resting 5 mm above the palm, yawed 0.3 rad
force:
  f10: 3.0
  ramp: 0.5
  hold: 1.5
  release: 0.4

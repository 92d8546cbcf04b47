# The hand closes on the default lying cylinder (r 30 mm x 120 mm, axis along y_H), holds, releases.
description: the stable design closes on a lying cylinder, holds 2 s, lets go
params: ../hand_stable.yaml
workpiece:
  type: cylinder            # size and pose: the type's defaults (docs/sim.md)
force:
  f10: 4.0                  # N, every finger (at 2 N the intermediate phalanx stays short of the part)
  ramp: 0.3                 # s
  hold: 2.0                 # s: the grasp ends here
  release: 0.5              # s

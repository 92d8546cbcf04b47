# The stable design closes on a free sphere with 5 N, then lifts it palm down.
description: 5 N on a free 100 g sphere r 35 mm, lifted palm down (friction 0.8)
params: ../../hand_stable.yaml
workpiece:
  type: sphere
  size: [0.035]
  mass: 0.1                 # kg
  friction: 0.8
force:
  f10: 5.0
  ramp: 0.2
  hold: 0.3
  lift: 1.0                 # s
lift:
  gravity: [0.0, 0.0, 9.81]     # m/s^2, hand frame: palm down

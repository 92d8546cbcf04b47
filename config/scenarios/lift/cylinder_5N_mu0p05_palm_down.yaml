# As cylinder_5N_mu0p05 but palm down (gravity +z_H): the phalanges wrap the cylinder, so
# normal forces hold it without friction.
description: 5 N, friction 0.05, lifted palm down (the fingers wrap the cylinder)
params: ../../hand_stable.yaml
workpiece:
  type: cylinder
  mass: 0.1                 # kg
  friction: 0.05
force:
  f10: 5.0
  ramp: 0.2
  hold: 0.3
  lift: 1.0                 # s
lift:
  gravity: [0.0, 0.0, 9.81]     # m/s^2, hand frame: palm down

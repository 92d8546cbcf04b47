# As cylinder_5N with 0.2 N: the springs keep the fingers short of the cylinder; lifted axis
# vertical (gravity along -y_H), it drops.
description: 0.2 N on a free 100 g cylinder, lifted axis vertical (friction 0.8)
params: ../../hand_stable.yaml
workpiece:
  type: cylinder
  mass: 0.1                 # kg
  friction: 0.8
force:
  f10: 0.2
  ramp: 0.2
  hold: 0.3
  lift: 1.0                 # s
lift:
  gravity: [0.0, -9.81, 0.0]   # m/s^2, hand frame

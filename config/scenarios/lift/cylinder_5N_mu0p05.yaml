# As cylinder_5N with friction 0.05: lifted axis vertical (gravity along -y_H), only friction
# holds it, 0.05 x the normal forces is less than its weight.
description: 5 N on a free 100 g cylinder, lifted axis vertical (friction 0.05)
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
  gravity: [0.0, -9.81, 0.0]   # m/s^2, hand frame

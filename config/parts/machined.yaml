# A family of machined-part-like workpieces for design_study (hand_grasp/design/parts.py has the format).
#
# Each entry: name (unique), type (sphere | cylinder | box), size in m (sphere [radius], cylinder
# [radius, length], box [x, y, z]), optional pose [x, y, z, roll, pitch, yaw] (m, rad) in the hand
# frame (default: centred over the palm, 5 mm above it; a cylinder lies with its axis along y_H,
# between fingers 2 and 3), optional weight > 0 (default 1): the part's share of the score.
# The workpiece is fixed in the hand frame (held by a fixture), as in hand_sim.
parts:
  # shafts lying across the palm (axis along y_H)
  - {name: shaft_r20, type: cylinder, size: [0.020, 0.10], weight: 2}
  - {name: shaft_r25, type: cylinder, size: [0.025, 0.12], weight: 2}
  - {name: shaft_r30, type: cylinder, size: [0.030, 0.12], weight: 2}
  - {name: hub_r45, type: cylinder, size: [0.045, 0.08]}
  # the same shaft off the palm's centre, 8 mm towards fingers 2, 3
  - {name: shaft_r30_x+8, type: cylinder, size: [0.030, 0.12], pose: [0.008, 0.0, 0.035, 1.5708, 0.0, 0.0]}
  # a disc standing on its face (axis along z_H)
  - {name: disc_r40, type: cylinder, size: [0.040, 0.030], pose: [0.0, 0.0, 0.020, 0.0, 0.0, 0.0]}
  # balls
  - {name: ball_r25, type: sphere, size: [0.025]}
  - {name: ball_r35, type: sphere, size: [0.035]}
  - {name: ball_r30_y+7, type: sphere, size: [0.030], pose: [0.0, 0.007, 0.035, 0.0, 0.0, 0.0]}
  # blocks
  - {name: block_40, type: box, size: [0.040, 0.040, 0.040]}
  - {name: block_50, type: box, size: [0.050, 0.050, 0.050]}
  - {name: block_60x40, type: box, size: [0.060, 0.040, 0.040]}
  - {name: block_50_x+5_yaw, type: box, size: [0.050, 0.050, 0.050], pose: [0.005, 0.0, 0.030, 0.0, 0.0, 0.3]}

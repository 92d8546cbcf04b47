# Design parameters of one finger: the paper's Table "Design parameters" (Hamon, Chablat, Plestan,
# DETC2021), converted to SI units (m, rad, N). A ROS 2 parameter file: every hand_grasp node reads
# the `finger.*` parameters from it (`--ros-args --params-file config/hand.yaml`), and the model
# loads the same section (hand_grasp.model.load_params).
/**:
  ros__parameters:
    # the hand beyond the finger, read alike by hand_sim and stability_monitor (one description):
    # palm layout, return springs (stiffness N m/rad, free angle minus home rad, theta1, 2, 6, 7),
    # joint damping (N m s/rad) and link thickness (m)
    hand:
      palm_radius: 0.035
      finger_spacing: 0.075
      stiffness: [0.01, 0.01, 0.005, 0.0015]
      rest_offset: [-0.6, 0.0, -1.26, -3.67]
      damping: [0.002, 0.002, 0.001, 0.0004]
      link_thickness: 0.008
    finger:
      l1: 0.061        # m   (61 mm)  chord O2O3 = O4O5; the proximal phalanx P1O6 at home
      l2: 0.041        # m   (41 mm)  intermediate phalanx O6O7
      l3: 0.038        # m   (38 mm)  distal phalanx
      a0: 0.100        # m  (100 mm)  |P9 O1|: actuator anchor on the palm
      a1: 0.038        # m   (a123 = 38 mm)  Loop 3 lever P2P3
      a2: 0.038        # m   Loop 2 rocker P5P7
      b1: 0.058        # m   (b_i = 58 mm)  Loop 3 rod P3P4
      b2: 0.058        # m   Loop 2 rod P7P8
      c0: 0.028        # m   (28 mm)  |P11 O1|: actuator lever P2P11
      c1: 0.016        # m   (c123 = 16 mm)  Loop 3 rocker arm P5P4
      c2: 0.016        # m   Loop 2 crank O7P8
      k1: 0.0305       # m   k12 = l1/2
      k2: 0.0305       # m   k12 = l1/2
      k3: 0.0205       # m   l2/2
      k4: 0.019        # m   l3/2
      q1: 0.0          # m   q_i = 0
      q2: 0.0
      q3: 0.0
      q4: 0.0
      delta7: 1.5707963267948966   # rad (pi/2)
      alpha: 1.4835298641951802    # rad (85 deg)
      eta: 0.6981317007977318      # rad (40 deg)
      f10: 1.0         # N

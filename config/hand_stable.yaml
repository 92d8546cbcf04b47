# Found by: design_sweep --sweep delta7 0.5 1.5 6 --sweep c2 0.008 0.016 5 --sweep a2 0.038 0.056 4 --save-best config/hand_stable.yaml --quiet
# stable fraction 0.3745 of the window, best margin 0.09686 N (SI units)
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
      l1: 0.061
      l2: 0.041
      l3: 0.038
      a0: 0.1
      a1: 0.038
      a2: 0.056
      b1: 0.058
      b2: 0.058
      c0: 0.028
      c1: 0.016
      c2: 0.014
      k1: 0.0305
      k2: 0.0305
      k3: 0.0205
      k4: 0.019
      q1: 0.0
      q2: 0.0
      q3: 0.0
      q4: 0.0
      delta7: 1.1
      alpha: 1.4835298641951802
      eta: 0.6981317007977318
      f10: 1.0

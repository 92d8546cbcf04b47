# The monitor tests' design: config/hand_stable.yaml with a1 = 30 mm and b1 = 50 mm (Loop 3), whose
# actuator line passes through the flexion axis inside the joint range (theta1 = home + 1.015 rad, T
# singular), so that the tests have a singular configuration to report; it is stable on part of
# the range (test/monitor_cases.py).
/**:
  ros__parameters:
    finger:
      l1: 0.061
      l2: 0.041
      l3: 0.038
      a0: 0.1
      a1: 0.03
      a2: 0.056
      b1: 0.05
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

# A design study over the finger's transmission (design_study --spec config/study.yaml
# --parts config/parts/machined.yaml --out study.csv). Format: hand_grasp/design/spec.py.
#
# parameters: FingerParams fields (hand_grasp/model/params.py, SI) with their bounds; the others stay
# at the base design's values. n (optional): points of that axis for --method grid.
parameters:
  delta7: {min: 0.6, max: 1.6}       # rad, angle between the distal phalanx and its crank (Table: pi/2)
  c2: {min: 0.010, max: 0.020}       # m, Loop 2 crank on the distal phalanx (Table: 0.016)
  a2: {min: 0.030, max: 0.060}       # m, Loop 2 rocker (Table: 0.038)
  c1: {min: 0.012, max: 0.022}       # m, Loop 3 rocker arm (Table: 0.016)
# base: hand.yaml                    # finger parameter file of the other parameters (default: config/hand.yaml)
f10: 2.0                             # N, holding force of each actuator
closing:                             # how the hand reaches rest (hand_grasp/design/grasp.py, Closing)
  dt: 0.005                          # s
  ramp_time: 0.2                     # s, f10 from 0 to the holding force
  max_time: 4.0                      # s, bound when rest is not reached
  rest_speed: 0.001                  # rad/s
  hold_dt_max: 0.02                  # s, the longest step of the hold (= dt: fixed steps, as hand_sim)
  step_motion: 0.005                 # rad, hold steps grow while no joint moves more than this in one
# sim: and hand: (optional) set hand_sim's sim.* and hand.* for the study (default: hand_sim's
# defaults); they are then written into the --save-best file too.

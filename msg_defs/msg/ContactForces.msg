# Contact state of the whole hand, published every cycle by hand_sim.

# finger_status values, in the spirit of Robotiq's object detection.
uint8 STATUS_OPEN = 0         # open, at rest: no actuator force (or one the springs' preload holds), no contact
uint8 STATUS_MOVING = 1       # closing (or opening), no contact yet
uint8 STATUS_CONTACT = 2      # in contact with the workpiece while still closing
uint8 STATUS_STALLED = 3      # stalled on the workpiece: in contact and at rest
uint8 STATUS_CLOSED_EMPTY = 4 # closed on nothing: at rest, force commanded, no contact, away from the open posture
uint8 STATUS_FAULT = 5        # not to be trusted: the model flags the configuration singular or undefined, or the
                              # contact solver gave a force above its bound (published clipped to that bound);
                              # /diagnostics 'hand_sim model' names the finger and the reason

std_msgs/Header header        # stamp of the simulated state; frame_id of the hand frame
float64[] actuator_force      # N, one per finger (f10 of fingers 1..3); > 0 closes
uint8[] finger_status         # one per finger, STATUS_* above
FingerContact[] contacts      # all 12 contacts (finger 1 S1..S4, finger 2 S1..S4, finger 3 S1..S4), every message

# Stability of the whole grasp, published by stability_monitor for each joint state it processes.

string MODE_NEUTRAL = "neutral"
string MODE_CYLINDRICAL = "cylindrical"
string MODE_SPHERICAL = "spherical"
string MODE_UNKNOWN = "unknown"

std_msgs/Header header        # stamp of the joint state evaluated
FingerStability[] fingers     # one per finger, 1..3
bool stable                   # true when every finger is stable
string grasp_mode             # MODE_* above, from the fingers' theta2

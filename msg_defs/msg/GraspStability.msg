# Stability of the whole grasp, published by stability_monitor for each joint state it processes.

string MODE_NEUTRAL = "neutral"
string MODE_CYLINDRICAL = "cylindrical"
string MODE_SPHERICAL = "spherical"
string MODE_UNKNOWN = "unknown"

std_msgs/Header header        # stamp of the joint state evaluated
FingerStability[] fingers     # one per finger, 1..3
bool stable                   # true when every finger is stable
string grasp_mode             # MODE_* above, from the fingers' theta2

# The grasp as a whole (hand_grasp.grasp), from the considered contacts of every finger and their
# criterion forces f (a negative one counted as 0), hand frame; judged at rest with two fingers or
# more touching (judged false and zeros otherwise: while closing, open, or one finger touching)
bool grasp_judged                 # the fields below hold a judgement
geometry_msgs/Vector3 net_force   # N: the sum of the contact forces on the workpiece (what a fixture or the arm takes)
geometry_msgs/Vector3 net_moment  # N m: their moment about the considered contacts' centroid
bool balanced                     # friction within mu can cancel net_force and net_moment: the fingers alone hold the part still
bool force_closure                # with friction mu the contacts resist any wrench on the part (epsilon > 0)
float64 epsilon                   # N per N of summed normal force: Ferrari-Canny epsilon, moments over the grasp's radius
float64 grasp_sigma_min           # 1: smallest singular value of the grasp matrix (moments over the grasp's radius); 0 degenerate
float64 mu                        # 1: the friction coefficient judged with (stability_monitor's mu)

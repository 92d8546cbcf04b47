# The paper's stability criterion f = J^-T T^T t >= 0 for one finger.

# status values
uint8 OK = 0               # every considered contact force is >= the warning margin
uint8 EJECTION_RISK = 1    # some considered f_i is below the warning margin (f_i < 0: the link would leave the workpiece)
uint8 SINGULAR = 2         # J or T singular (or condition number above threshold): f undefined
uint8 UNDEFINED = 3        # configuration outside the mechanism's domain (a loop does not close)
uint8 NO_DATA = 4          # no (valid) joint state for this finger yet
uint8 CLOSING = 5          # still moving under a force with a contact open: judged on its closed contacts only, no warning unless one is low
uint8 NO_CONTACT = 6       # at rest with an actuator force commanded and no contact closed: nothing is grasped (WARN)

uint8 finger               # finger index, 1..3
float64[4] f               # N: contact forces f1..f4 of the model (0 where not computed)
bool[4] contact_considered # which of f1..f4 enter the criterion (closed contacts)
bool stable                # true when at rest (or all four closed) and every considered f_i >= 0
float64 margin             # N: min f_i over the considered contacts (0 when none is considered or f undefined)
uint8 status               # OK, EJECTION_RISK, SINGULAR, UNDEFINED, NO_DATA, CLOSING or NO_CONTACT
string message             # human-readable reason, names the failing contact(s)

"""The hand's links and nominal contacts in the hand frame, for drawing: they live in
hand_grasp.fingers (the simulator and the monitor use them too), re-exported here."""
from hand_grasp.fingers import CONTACT_LINKS, LINK_NAMES, link_segments, nominal_contacts, to_hand  # noqa: F401

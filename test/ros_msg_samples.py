"""One fully populated instance of each custom message (every field non-default)."""
from __future__ import annotations

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Vector3
from std_msgs.msg import Header

from hand_grasp_msgs.msg import ContactForces, FingerContact, FingerStability, GraspStability


def contact(finger: int, k: int) -> FingerContact:
    return FingerContact(finger=finger, contact=k, in_contact=(k % 2 == 0), normal_force=0.5 * k + finger,
                         position=Point(x=0.01 * k, y=-0.02 * finger, z=0.125),
                         normal=Vector3(x=0.6, y=0.0, z=0.8))


def finger_stability(i: int) -> FingerStability:
    return FingerStability(finger=i, f=[1.5, -0.25, 0.75, 2.0 + i], contact_considered=[True, False, True, True],
                           stable=False, margin=-0.25, status=FingerStability.EJECTION_RISK,
                           message=f'finger {i}: f2 = -0.25 N < 0')


HEADER = Header(stamp=Time(sec=17, nanosec=123456789), frame_id='hand')

SAMPLES = [
    contact(2, 3),
    ContactForces(header=HEADER, actuator_force=[1.0, 2.5, 3.25],
                  finger_status=[ContactForces.STATUS_MOVING, ContactForces.STATUS_CONTACT,
                                 ContactForces.STATUS_STALLED],
                  contacts=[contact(i, k) for i in (1, 2, 3) for k in (1, 2, 3, 4)]),
    finger_stability(3),
    GraspStability(header=HEADER, fingers=[finger_stability(i) for i in (1, 2, 3)], stable=False,
                   grasp_mode=GraspStability.MODE_CYLINDRICAL),
]

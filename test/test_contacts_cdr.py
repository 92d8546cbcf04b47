"""monitor.cdr reads serialized ContactForces as rclpy's deserialization and the node's on_contacts do."""
from __future__ import annotations

import numpy as np

from geometry_msgs.msg import Point, Vector3
from rclpy.serialization import serialize_message

from hand_grasp.monitor.cdr import contact_arrays
from hand_grasp_msgs.msg import ContactForces, FingerContact


def _message(rng) -> ContactForces:
    """Random ContactForces: frame_id, actuator_force, finger_status of varying lengths (every alignment),
    0 to 14 contacts in random order, some of fingers or indices out of range."""
    cf = ContactForces()
    cf.header.stamp.sec, cf.header.stamp.nanosec = int(rng.integers(0, 2**31)), int(rng.integers(0, 10**9))
    cf.header.frame_id = 'h' * int(rng.integers(0, 9))
    cf.actuator_force = rng.normal(0, 1, int(rng.integers(0, 4))).tolist()
    cf.finger_status = rng.integers(0, 4, int(rng.integers(0, 5))).astype(int).tolist()
    for _ in range(int(rng.integers(0, 15))):
        p, n = rng.normal(0, 0.1, 3), rng.normal(0, 1, 3)
        cf.contacts.append(FingerContact(finger=int(rng.integers(0, 5)), contact=int(rng.integers(0, 6)),
                                         in_contact=bool(rng.random() < 0.5), normal_force=float(rng.random()),
                                         position=Point(x=p[0], y=p[1], z=p[2]), normal=Vector3(x=n[0], y=n[1], z=n[2])))
    return cf


def _expected(cf: ContactForces) -> tuple[np.ndarray, np.ndarray]:
    """The arrays as StabilityMonitorNode.on_contacts builds them from the message."""
    closed, points = np.zeros((3, 4), bool), np.zeros((3, 4, 3))
    for c in cf.contacts:
        if 1 <= c.finger <= 3 and 1 <= c.contact <= 4:
            closed[c.finger - 1, c.contact - 1] = bool(c.in_contact)
            points[c.finger - 1, c.contact - 1] = (c.position.x, c.position.y, c.position.z)
    return closed, points


def test_serialized_contact_forces_read_as_the_deserialized_message():
    rng = np.random.default_rng(3)
    for _ in range(500):
        cf = _message(rng)
        got = contact_arrays(serialize_message(cf))
        assert got is not None
        want = _expected(cf)
        np.testing.assert_array_equal(got[0], want[0])
        assert got[1].tobytes() == want[1].tobytes()


def test_other_encodings_and_short_buffers_are_left_to_rclpy():
    data = serialize_message(_message(np.random.default_rng(1)))
    assert contact_arrays(b'\x01\x00' + data[2:]) is None              # big endian
    assert contact_arrays(data[:-9]) is None                          # cut
    assert contact_arrays(b'') is None

"""hand_grasp_msgs/ContactForces read from its serialized bytes (CDR), without building its 12 nested
Python messages: rclpy's deserialization of one took about 160 us, this about 15 (issue 22).

The layout is the message's (msg_defs/msg/ContactForces.msg, FingerContact.msg) in XCDR1 little endian,
as rmw_fastrtps writes it: a 4-byte encapsulation header, then each field aligned to its own size
relative to the end of that header. Anything else (another encoding, a short buffer) returns None,
and the caller deserializes with rclpy. Bytes after the last contact are ignored (rclpy's and the
middleware's buffers may carry some). No rclpy here.
"""
from __future__ import annotations

import struct

import numpy as np

_CDR_LE = b'\x00\x01'
_U32 = struct.Struct('<I')
_CONTACT_HEAD = struct.Struct('<BBB')        # finger, contact, in_contact
_CONTACT_BODY = struct.Struct('<7d')         # normal_force, position x y z, normal x y z


def _align(o: int, n: int) -> int:
    return (o + n - 1) // n * n


def _skip_sequence(mv: memoryview, o: int, size: int) -> int:
    """The offset after a sequence of ``size``-byte elements that starts (its uint32 count) at o."""
    o = _align(o, 4)
    (n,) = _U32.unpack_from(mv, o)
    o += 4
    if n and size > 1:
        o = _align(o, size)
    return o + n * size


def contact_arrays(data: bytes, n_fingers: int = 3) -> tuple[np.ndarray, np.ndarray] | None:
    """closed (n_fingers, 4) bool and points (n_fingers, 4, 3) m of a serialized ContactForces (contacts
    of other fingers or indices left out, as the node's on_contacts does); None when the bytes are not
    a little-endian XCDR1 ContactForces."""
    if len(data) < 12 or bytes(data[0:2]) != _CDR_LE:
        return None
    mv = memoryview(data)[4:]
    closed = np.zeros((n_fingers, 4), bool)
    points = np.zeros((n_fingers, 4, 3))
    try:
        o = _skip_sequence(mv, 8, 1)                     # stamp (8 bytes), frame_id (a string)
        o = _skip_sequence(mv, o, 8)                     # actuator_force
        o = _skip_sequence(mv, o, 1)                     # finger_status
        o = _align(o, 4)
        (n,) = _U32.unpack_from(mv, o)
        o += 4
        for _ in range(n):
            finger, contact, touching = _CONTACT_HEAD.unpack_from(mv, o)
            o = _align(o + 3, 8)
            body = _CONTACT_BODY.unpack_from(mv, o)
            o += _CONTACT_BODY.size
            if 1 <= finger <= n_fingers and 1 <= contact <= 4:
                closed[finger - 1, contact - 1] = bool(touching)
                points[finger - 1, contact - 1] = body[1:4]
    except struct.error:
        return None
    return closed, points

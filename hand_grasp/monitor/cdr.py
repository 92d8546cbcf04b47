"""The monitor's messages in their serialized form (CDR), without rclpy's Python messages (issue 22):
hand_grasp_msgs/ContactForces and sensor_msgs/JointState read from their bytes (rclpy's deserialization
of a ContactForces, 12 nested messages, took about 160 us, this about 15), and
hand_grasp_msgs/GraspStability written as bytes (building and serializing its Python message: about
150 us), for rclpy's publish of serialized messages.

The layouts are the messages' (msg_defs/msg/*.msg, sensor_msgs/JointState) in XCDR1 little endian,
as rmw_fastrtps writes it: a 4-byte encapsulation header, then each field aligned to its own size
relative to the end of that header. Anything else (another encoding, a short buffer) returns None,
and the caller deserializes with rclpy. Bytes after the last contact are ignored (rclpy's and the
middleware's buffers may carry some). No rclpy here.
"""
from __future__ import annotations

import struct
from typing import NamedTuple, Sequence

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
    closed = [False] * (4 * n_fingers)                 # flat lists, made arrays once (numpy's setitem per
    points = [0.0] * (12 * n_fingers)                  # contact was most of the time)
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
                j = 4 * (finger - 1) + contact - 1
                closed[j] = bool(touching)
                points[3 * j:3 * j + 3] = body[1:4]
    except struct.error:
        return None
    return np.array(closed, bool).reshape(n_fingers, 4), np.array(points, float).reshape(n_fingers, 4, 3)


# -- sensor_msgs/JointState in --------------------------------------------------------------------

_I32U32 = struct.Struct('<iI')


class JointStateArrays(NamedTuple):
    """A serialized sensor_msgs/JointState's fields: the stamp (s, ns), frame_id, the names and the
    arrays (float64 views of the buffer: position rad or m, velocity rad/s, effort N m or N)."""

    sec: int
    nanosec: int
    frame_id: str
    names: tuple[str, ...]
    position: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


def _doubles(mv: memoryview, o: int) -> tuple[np.ndarray, int]:
    """The float64 sequence at o (its uint32 count), a read-only view; the offset after it."""
    o = _align(o, 4)
    (n,) = _U32.unpack_from(mv, o)
    o = _align(o + 4, 8) if n else o + 4
    if o + 8 * n > len(mv):
        raise struct.error('float64 sequence past the end of the buffer')
    return np.frombuffer(mv, '<f8', n, o), o + 8 * n


def _string_end(mv: memoryview, o: int) -> tuple[int, int]:
    """(start, end) of the characters of the string whose uint32 length is at o (end excludes the NUL)."""
    o = _align(o, 4)
    (n,) = _U32.unpack_from(mv, o)
    if n == 0 or o + 4 + n > len(mv):
        raise struct.error('bad string length')
    return o + 4, o + 3 + n


class JointStateReader:
    """Reads serialized JointStates; the name list is decoded once per distinct bytes (a publisher sends
    the same names every time), so a message costs a few struct reads and three numpy views."""

    def __init__(self) -> None:
        self._names_bytes = b''
        self._names: tuple[str, ...] = ()

    def read(self, data: bytes) -> JointStateArrays | None:
        """The fields of ``data``, or None when it is not a little-endian XCDR1 JointState (the caller
        deserializes with rclpy then)."""
        if len(data) < 28 or bytes(data[0:2]) != _CDR_LE:
            return None
        mv = memoryview(data)[4:]
        try:
            sec, nanosec = _I32U32.unpack_from(mv, 0)
            a, b = _string_end(mv, 8)
            frame_id = bytes(mv[a:b]).decode()
            start = _align(b + 1, 4)
            names, o = self._names_at(mv, start)
            position, o = _doubles(mv, o)
            velocity, o = _doubles(mv, o)
            effort, o = _doubles(mv, o)
        except (struct.error, UnicodeDecodeError, ValueError):
            return None
        return JointStateArrays(sec, nanosec, frame_id, names, position, velocity, effort)

    def _names_at(self, mv: memoryview, start: int) -> tuple[tuple[str, ...], int]:
        """The name sequence whose uint32 count is at ``start`` and the offset after it: the bytes of
        the last list seen compared at once (they hold the count and every length), else decoded."""
        end = start + len(self._names_bytes)
        if self._names_bytes and mv[start:end] == self._names_bytes:
            return self._names, end
        (n,) = _U32.unpack_from(mv, start)
        o, names = start + 4, []
        for _ in range(n):
            a, b = _string_end(mv, o)
            names.append(bytes(mv[a:b]).decode())
            o = b + 1
        self._names_bytes, self._names = bytes(mv[start:o]), tuple(names)
        return self._names, o


# -- hand_grasp_msgs/GraspStability out ----------------------------------------------------------

_F64 = struct.Struct('<d')
_FINGER_FIXED = struct.Struct('<4d5?')     # f (8-aligned), contact_considered, stable
_QUALITY = struct.Struct('<3d3d')          # net_force, net_moment (8-aligned)
_QUALITY_END = struct.Struct('<3d')        # epsilon, grasp_sigma_min, mu (8-aligned)
_NOT_JUDGED = _QUALITY.pack(*[0.0] * 6)


def _pad(buf: bytearray, n: int) -> None:
    """Zeros up to the next multiple of n (alignment relative to the payload, after 4 header bytes)."""
    r = (len(buf) - 4) % n
    if r:
        buf += bytes(n - r)


def _string(buf: bytearray, text: str) -> None:
    raw = text.encode()
    _pad(buf, 4)
    buf += _U32.pack(len(raw) + 1)
    buf += raw
    buf.append(0)


def grasp_stability_cdr(sec: int, nanosec: int, frame_id: str, fingers: Sequence, stable: bool, grasp_mode: str,
                        quality=None, mu: float = 0.0) -> bytes:
    """A GraspStability serialized as rmw does (the node's grasp_stability_msg, then serialize_message;
    test_monitor_cdr compares them; padding bytes are zeros). ``fingers``: objects with finger,
    f (4,) N, considered (4,) bool, stable, margin N, status, message (monitor FingerResults);
    ``quality``: a grasp.wrench.GraspQuality or None (not judged: false and zeros)."""
    buf = bytearray(b'\x00\x01\x00\x00')
    buf += _I32U32.pack(sec, nanosec)
    _string(buf, frame_id)
    _pad(buf, 4)
    buf += _U32.pack(len(fingers))
    for r in fingers:
        buf.append(r.finger)
        _pad(buf, 8)
        buf += _FINGER_FIXED.pack(*np.asarray(r.f, float).tolist(), *np.asarray(r.considered, bool).tolist(),
                                  bool(r.stable))
        _pad(buf, 8)
        buf += _F64.pack(r.margin)
        buf.append(r.status)
        _string(buf, r.message)
    buf.append(bool(stable))
    _string(buf, grasp_mode)
    judged = quality is not None
    buf.append(judged)
    _pad(buf, 8)
    buf += _QUALITY.pack(*quality.net_force, *quality.net_moment) if judged else _NOT_JUDGED
    buf += bytes((bool(quality.balanced), bool(quality.force_closure))) if judged else bytes(2)
    _pad(buf, 8)
    buf += _QUALITY_END.pack(quality.epsilon if judged else 0.0, quality.sigma_min if judged else 0.0, mu)
    return bytes(buf)

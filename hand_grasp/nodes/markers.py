"""MarkerSpec lists (hand_grasp.viz) to visualization_msgs/MarkerArray, and back for tests and tools; or
straight to the MarkerArray's serialized bytes (:func:`marker_array_cdr`, for rclpy's publish of
serialized messages: building the Python message and serializing it took about 0.5 ms for
stability_monitor's 15 markers, in the joint-state callback)."""
from __future__ import annotations

import struct
from typing import Iterable, Sequence

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point
from rclpy.serialization import deserialize_message, serialize_message
from visualization_msgs.msg import Marker, MarkerArray

from hand_grasp.viz.markers import MarkerSpec

_TYPES = {'arrow': Marker.ARROW, 'cube': Marker.CUBE, 'sphere': Marker.SPHERE, 'cylinder': Marker.CYLINDER,
          'text': Marker.TEXT_VIEW_FACING}
_KINDS = {v: k for k, v in _TYPES.items()}


def marker_array(specs: Iterable[MarkerSpec], frame_id: str, stamp) -> MarkerArray:
    """One MarkerArray, every marker in ``frame_id`` at ``stamp`` (builtin_interfaces/Time), lifetime 0
    (until replaced or deleted)."""
    out = MarkerArray()
    for s in specs:
        m = Marker()
        m.header.frame_id = frame_id
        m.header.stamp = stamp
        m.ns = s.ns
        m.id = s.id
        if s.kind == 'deleteall':
            m.action = Marker.DELETEALL
        elif s.kind == 'delete':
            m.action = Marker.DELETE
        else:
            m.action = Marker.ADD
            m.type = _TYPES[s.kind]
            m.pose.position.x, m.pose.position.y, m.pose.position.z = s.position
            o = m.pose.orientation
            o.x, o.y, o.z, o.w = s.orientation
            m.scale.x, m.scale.y, m.scale.z = s.scale
            m.color.r, m.color.g, m.color.b, m.color.a = s.color
            m.points = [Point(x=p[0], y=p[1], z=p[2]) for p in s.points]
            m.text = s.text
        out.markers.append(m)
    return out


def marker_specs(msg: MarkerArray) -> list[MarkerSpec]:
    """The MarkerSpecs of a MarkerArray (inverse of :func:`marker_array` but for frame and stamp)."""
    out = []
    for m in msg.markers:
        if m.action == Marker.DELETEALL:
            out.append(MarkerSpec(m.ns, m.id, 'deleteall'))
        elif m.action == Marker.DELETE:
            out.append(MarkerSpec(m.ns, m.id, 'delete'))
        else:
            p, o = m.pose.position, m.pose.orientation
            out.append(MarkerSpec(m.ns, m.id, _KINDS[m.type], (p.x, p.y, p.z), (o.x, o.y, o.z, o.w),
                                  (m.scale.x, m.scale.y, m.scale.z), (m.color.r, m.color.g, m.color.b, m.color.a),
                                  tuple((q.x, q.y, q.z) for q in m.points), m.text))
    return out


# -- visualization_msgs/MarkerArray as bytes ---------------------------------------------------------
# XCDR1 little endian as rmw_fastrtps writes it (as monitor/cdr.py): a 4-byte encapsulation header,
# each field aligned to its size relative to the end of that header, strings as a uint32 length with
# the NUL, padding zeros. Marker (Jazzy): header, ns, id, type, action, pose, scale, color, lifetime,
# frame_locked, points, colors, texture_resource, texture (sensor_msgs/CompressedImage), uv_coordinates,
# text, mesh_resource, mesh_file (visualization_msgs/MeshFile), mesh_use_embedded_materials.

_U32 = struct.Struct('<I')
_I32U32 = struct.Struct('<iI')
_ID_TYPE_ACTION = struct.Struct('<3i')
_POSE_SCALE = struct.Struct('<10d')         # position, orientation, scale (8-aligned)
_COLOR_LIFETIME = struct.Struct('<4fiI?')   # color (float32), lifetime (0: forever), frame_locked (false)
_POINT = struct.Struct('<3d')
_DELETE_POSE = _POSE_SCALE.pack(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)   # the message's defaults
_DELETE_REST = _COLOR_LIFETIME.pack(0.0, 0.0, 0.0, 0.0, 0, 0, False)


def _pad(buf: bytearray, n: int) -> None:
    """Zeros up to the next multiple of n (alignment relative to the payload, after 4 header bytes)."""
    r = (len(buf) - 4) % n
    if r:
        buf += bytes(n - r)


def _string(buf: bytearray, raw: bytes) -> None:
    """A CDR string of the UTF-8 bytes ``raw``: uint32 length with the NUL, the bytes, the NUL."""
    _pad(buf, 4)
    buf += _U32.pack(len(raw) + 1)
    buf += raw
    buf.append(0)


def _block(write, residue: int) -> bytes:
    """The bytes ``write(buf)`` appends at a payload offset of ``residue`` modulo 8 (constant blocks)."""
    buf = bytearray(4 + residue)
    write(buf)
    return bytes(buf[4 + residue:])


def _middle(buf: bytearray) -> None:
    """colors, texture_resource, texture and uv_coordinates of a marker without them."""
    buf += bytes(4)                             # colors: none
    _string(buf, b'')                           # texture_resource
    _pad(buf, 4)
    buf += bytes(8)                             # texture.header.stamp
    _string(buf, b'')                           # texture.header.frame_id
    _string(buf, b'')                           # texture.format
    _pad(buf, 4)
    buf += bytes(8)                             # texture.data, uv_coordinates: none


def _tail(buf: bytearray) -> None:
    """mesh_resource, mesh_file and mesh_use_embedded_materials of a marker without a mesh."""
    _string(buf, b'')                           # mesh_resource
    _string(buf, b'')                           # mesh_file.filename
    _pad(buf, 4)
    buf += bytes(4)                             # mesh_file.data: none
    buf.append(0)                               # mesh_use_embedded_materials


# after the points the offset is 4-aligned and the middle holds nothing wider than 4 bytes: one block;
# the tail, after the text, by the offset modulo 4
_MIDDLE = _block(_middle, 0)
_TAILS = tuple(_block(_tail, r) for r in range(4))
_ZEROS = tuple(bytes(n) for n in range(8))


def _marker(buf: bytearray, s: MarkerSpec, header: bytes) -> None:
    """One Marker of ``s`` (as :func:`marker_array` fills it) after ``header`` (stamp, frame_id: 4-aligned).
    len(buf) is the payload offset plus 4: modulo 4 the same, modulo 8 off by 4."""
    buf += _ZEROS[-len(buf) % 4]
    buf += header
    ns = s.ns.encode()
    buf += _ZEROS[-len(buf) % 4]
    buf += _U32.pack(len(ns) + 1)
    buf += ns
    buf += _ZEROS[1 + -(len(buf) + 1) % 4]          # the NUL, then up to 4-aligned
    add = s.kind not in ('delete', 'deleteall')
    action = Marker.ADD if add else Marker.DELETE if s.kind == 'delete' else Marker.DELETEALL
    buf += _ID_TYPE_ACTION.pack(s.id, _TYPES[s.kind] if add else 0, action)
    buf += _ZEROS[(4 - len(buf)) % 8]
    if add:
        buf += _POSE_SCALE.pack(*s.position, *s.orientation, *s.scale)
        buf += _COLOR_LIFETIME.pack(*s.color, 0, 0, False)
    else:
        buf += _DELETE_POSE
        buf += _DELETE_REST
    points = s.points if add else ()
    buf += b'\x00\x00\x00'                        # after frame_locked: 4-aligned
    buf += _U32.pack(len(points))
    if points:
        buf += _ZEROS[(4 - len(buf)) % 8]
        for p in points:
            buf += _POINT.pack(*p)
    buf += _MIDDLE
    text = s.text.encode() if add else b''
    buf += _U32.pack(len(text) + 1)
    buf += text
    buf.append(0)
    buf += _TAILS[(len(buf) - 4) % 4]


def marker_array_cdr(specs: Sequence[MarkerSpec], frame_id: str, sec: int, nanosec: int) -> bytes:
    """The serialized :func:`marker_array` of ``specs`` stamped (sec, nanosec): the same bytes as
    rclpy's serialize_message of it (test_markers_cdr.py compares them)."""
    buf = bytearray(b'\x00\x01\x00\x00')
    buf += _U32.pack(len(specs))
    head = bytearray(b'\x00\x01\x00\x00')             # the markers' header, from a 4-aligned offset
    head += _I32U32.pack(sec, nanosec)
    _string(head, frame_id.encode())
    header = bytes(head[4:])
    for s in specs:
        _marker(buf, s, header)
    return bytes(buf)


def marker_bytes_ok() -> bool:
    """Whether :func:`marker_array_cdr` writes what this middleware's serialization does (the same
    length, read back as the same message, for markers of every kind): then a node publishes bytes."""
    specs = [MarkerSpec('left_stability_forces', 3, 'arrow', scale=(0.0025, 0.005, 0.004), color=(0.1, 0.75, 0.2, 1.0),
                        points=((0.01, -0.02, 0.03), (0.04, 0.05, -0.065))),
             MarkerSpec('stability_text', 0, 'text', (0.1, -0.2, 0.3), scale=(0.0, 0.0, 0.008), text='finger 1: é'),
             MarkerSpec('s', 2, 'sphere', (1.0, 2.0, 3.0), (0.0, 0.6, 0.0, 0.8), (0.006,) * 3, (0.5, 0.5, 0.5, 1.0)),
             MarkerSpec('stability_forces', 7, 'delete'), MarkerSpec('', 0, 'deleteall')]
    try:
        data = marker_array_cdr(specs, 'left_hand', 12, 345)
        want = serialize_message(marker_array(specs, 'left_hand', Time(sec=12, nanosec=345)))
        return len(data) == len(want) and deserialize_message(data, MarkerArray) == deserialize_message(want, MarkerArray)
    except Exception:           # any failure of the check means: publish messages  # noqa: BLE001
        return False

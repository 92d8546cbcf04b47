"""MarkerSpec lists (hand_grasp.viz) to visualization_msgs/MarkerArray, and back for tests and tools."""
from __future__ import annotations

from typing import Iterable

from geometry_msgs.msg import Point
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

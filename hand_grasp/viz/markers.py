"""What hand_sim shows on its ``markers`` topic, as plain data (numpy only, no ROS).

A :class:`MarkerSpec` is one visualization_msgs/Marker without the message: namespace and id (stable,
so a viewer updates it in place), kind, pose, size, colour, points, text, all SI in the hand frame.
The nodes turn a list of them into a MarkerArray (hand_grasp.nodes.markers).

hand_sim's markers (namespace: ids; each namespace after the node's joint_prefix, e.g. ``left_palm``):

* ``palm``: 0, a disc of 4 mm whose top face is the palm plane z_H = 0, reaching 10 mm beyond the
  fingers' flexion axes O1;
* ``finger_<i>``: 0..5, the links of LINK_NAMES as cylinders between their end points: the alpha links
  O2O3, O5O4 (carrying S1, S2), the intermediate phalanx O6O7 (S3) and the distal phalanx (S4) with the
  diameter ``hand.link_thickness`` (at least 1 mm), the coupler O3O4 and the ground link O2O5 half as
  thick;
* ``workpiece``: 0, the sphere, cylinder or box with its size and pose (deleted for ``none``);
* ``contact_forces``: 4 (i - 1) + (k - 1) for contact S_k of finger i, an arrow from the contact
  point along the force on the workpiece, ``force_scale`` m per N long, only while the contact is
  closed (deleted when it opens).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Sequence

import numpy as np

from hand_grasp.hand import N_FINGERS, HandLayout
from hand_grasp.model import FingerParams, geometry, home

from .links import LINK_NAMES, link_segments, to_hand

Vec = tuple[float, float, float]
RGBA = tuple[float, float, float, float]

#: m per N, default length of a force arrow per newton (parameter marker_force_scale): the contact
#: forces of a 2 N grasp are a few tenths of a newton, 0.1 m/N draws them some centimetres long
FORCE_SCALE = 0.1
#: Hz, default rate of the marker topics (parameter marker_rate)
MARKER_RATE = 20.0
#: m, arrow shaft and head diameters and head length (visualization_msgs/Marker ARROW scale)
ARROW_SCALE: Vec = (0.0025, 0.005, 0.004)
PALM_THICKNESS = 0.004          # m
PALM_MARGIN = 0.01              # m beyond the flexion axes
MIN_LINK_DIAMETER = 0.001       # m, so that a link of thickness 0 stays visible

FINGER_COLOURS: tuple[RGBA, ...] = ((0.35, 0.45, 0.80, 1.0), (0.80, 0.55, 0.30, 1.0), (0.60, 0.40, 0.75, 1.0))
PALM_COLOUR: RGBA = (0.30, 0.30, 0.30, 1.0)
WORKPIECE_COLOUR: RGBA = (0.65, 0.65, 0.60, 0.5)
CONTACT_COLOUR: RGBA = (1.0, 0.80, 0.0, 1.0)


@dataclass(frozen=True)
class MarkerSpec:
    """One marker (visualization_msgs/Marker without ROS). kind: 'cylinder', 'sphere', 'cube', 'arrow',
    'text' (added or replaced), 'delete' (this ns/id), 'deleteall' (every marker of the topic)."""

    ns: str
    id: int
    kind: str
    position: Vec = (0.0, 0.0, 0.0)                     # m, hand frame
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)   # quaternion x, y, z, w
    scale: Vec = (1.0, 1.0, 1.0)                        # m: diameters/length, box sides, arrow, text height
    color: RGBA = (1.0, 1.0, 1.0, 1.0)                  # r, g, b, a in [0, 1]
    points: tuple[Vec, ...] = ()                        # m, arrows: start, end
    text: str = ''


def _vec(v: np.ndarray) -> Vec:
    return (float(v[0]), float(v[1]), float(v[2]))


def quaternion_z_to(d: np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (x, y, z, w) of the shortest rotation taking z onto the direction d (any length > 0)."""
    x, y, z = (float(c) for c in d)
    n = math.sqrt(x * x + y * y + z * z)
    w = 1.0 + z / n
    if w < 1e-12:                                       # d = -z: half a turn about x
        return (1.0, 0.0, 0.0, 0.0)
    qx, qy = -y / n, x / n                              # z x d / |d|
    m = math.sqrt(qx * qx + qy * qy + w * w)
    return (qx / m, qy / m, 0.0, w / m)


def quaternion_rpy(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """Unit quaternion (x, y, z, w) of R = Rz(yaw) Ry(pitch) Rx(roll) (REP-103 fixed axes)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def cylinder_between(ns: str, id_: int, a: np.ndarray, b: np.ndarray, diameter: float, color: RGBA) -> MarkerSpec:
    """A cylinder of ``diameter`` (m) from point a to point b (m): centred between them, its z axis along b - a."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    length = math.dist(a, b)
    orientation = quaternion_z_to(b - a) if length > 0 else (0.0, 0.0, 0.0, 1.0)
    return MarkerSpec(ns, id_, 'cylinder', _vec((a + b) / 2), orientation, (diameter, diameter, length), color)


def arrow(ns: str, id_: int, start: Sequence[float], vector: Sequence[float], color: RGBA) -> MarkerSpec:
    """An arrow from ``start`` (m, 3 values) along ``vector`` (m): points (start, start + vector), added
    in Python floats (numpy's elementwise sum, without its cost on three values: the monitor's markers)."""
    a, v = _vec(start), _vec(vector)
    return MarkerSpec(ns, id_, 'arrow', scale=ARROW_SCALE, color=color,
                      points=(a, (a[0] + v[0], a[1] + v[1], a[2] + v[2])))


def contact_id(finger: int, contact: int) -> int:
    """Marker id of contact S_contact (1..4) of finger (1..3): 4 (finger - 1) + (contact - 1)."""
    return 4 * (finger - 1) + (contact - 1)


@lru_cache(maxsize=16)
def palm_radius(p: FingerParams, hand: HandLayout) -> float:
    """m, radius of the palm disc: PALM_MARGIN beyond the fingers' flexion axes O1 and points C."""
    G, R = hand.bases(p)
    O1 = to_hand(G, R, np.broadcast_to(geometry(p, home(p).q).O1.value(), (N_FINGERS, 3)).copy())
    return float(max(np.max(np.hypot(O1[:, 0], O1[:, 1])), np.max(np.hypot(G[:, 0], G[:, 1])))) + PALM_MARGIN


def workpiece_marker(type_: str, size: Sequence[float], pose: Sequence[float]) -> MarkerSpec:
    """The workpiece (sphere [r], cylinder [r, length] along its local z, box [x, y, z]; pose x y z roll
    pitch yaw in m, rad) as a marker; a 'delete' for 'none'."""
    if type_ == 'none':
        return MarkerSpec('workpiece', 0, 'delete')
    if type_ == 'sphere':
        kind, scale = 'sphere', (2 * size[0],) * 3
    elif type_ == 'cylinder':
        kind, scale = 'cylinder', (2 * size[0], 2 * size[0], size[1])
    elif type_ == 'box':
        kind, scale = 'cube', tuple(size[:3])
    else:
        raise ValueError(f'unknown workpiece type {type_!r}')
    return MarkerSpec('workpiece', 0, kind, tuple(float(x) for x in pose[:3]), quaternion_rpy(*pose[3:6]),
                      tuple(float(x) for x in scale), WORKPIECE_COLOUR)


def hand_markers(p: FingerParams, hand: HandLayout, q: np.ndarray, force: np.ndarray, in_contact: np.ndarray,
                 position: np.ndarray, normal: np.ndarray, workpiece: tuple[str, Sequence[float], Sequence[float]],
                 *, link_thickness: float, force_scale: float = FORCE_SCALE, prefix: str = '') -> list[MarkerSpec]:
    """hand_sim's markers of one state (module docstring): q (3, 4) rad; force (3, 4) N; in_contact
    (3, 4) bool; position (3, 4, 3) m and normal (3, 4, 3) unit (force on the workpiece), hand frame;
    workpiece (type, size m, pose m/rad); link_thickness m; force_scale m/N; ``prefix`` (the
    joint_prefix) before every namespace (:func:`with_prefix`)."""
    palm = 2 * palm_radius(p, hand)
    out = [MarkerSpec('palm', 0, 'cylinder', (0.0, 0.0, -PALM_THICKNESS / 2), scale=(palm, palm, PALM_THICKNESS),
                      color=PALM_COLOUR)]
    seg = link_segments(p, hand, q)
    d = max(float(link_thickness), MIN_LINK_DIAMETER)
    for i in range(N_FINGERS):
        for j, name in enumerate(LINK_NAMES):
            width = d / 2 if name in ('O3O4', 'O2O5') else d
            out.append(cylinder_between(f'finger_{i + 1}', j, seg[i, j, 0], seg[i, j, 1], width, FINGER_COLOURS[i]))
    out.append(workpiece_marker(*workpiece))
    for i in range(N_FINGERS):
        for k in range(4):
            cid = contact_id(i + 1, k + 1)
            if in_contact[i, k]:
                out.append(arrow('contact_forces', cid, position[i, k], force_scale * force[i, k] * normal[i, k],
                                 CONTACT_COLOUR))
            else:
                out.append(MarkerSpec('contact_forces', cid, 'delete'))
    return with_prefix(out, prefix)


def with_prefix(specs: list[MarkerSpec], prefix: str) -> list[MarkerSpec]:
    """``specs`` with ``prefix`` before each namespace (``left_`` gives ``left_finger_1``), so that two
    hands in one viewer (joint prefixes left_, right_) have no marker namespace in common; a DELETEALL
    (namespace '') is left as it is: it clears its topic's markers whatever their namespace."""
    if not prefix:
        return specs
    return [s if s.kind == 'deleteall' else replace(s, ns=prefix + s.ns) for s in specs]


def delete_all() -> list[MarkerSpec]:
    """One DELETEALL: a viewer drops every marker of the topic (hand_sim's ~/reset)."""
    return [MarkerSpec('', 0, 'deleteall')]

"""URDF of the hand from the design parameters and the hand layout (numpy only, no rclpy).

Root link ``<prefix>hand`` (the hand frame H of hand_grasp.hand, with the palm), then per finger the
tree of tree.py: links ``<prefix>finger_<i>_<link>``, joints ``<prefix>finger_<i>_<joint>`` with the
values hand_sim publishes on joint_states (tree.joint_names). Each link's frame is at its anchor (at
home with the hand frame's orientation; the theta joints' origins carry the rotation by -home, since
their values are the paper's angles). Shapes: the four contact links (O2O3, O5O4, O6O7, the distal
phalanx) are boxes ``link_thickness`` thick along their force direction n_i, so that their faces lie
where the simulator puts them; the other links are 2 mm cylinders between their joint points. The
model's points are fixed frames ``<prefix>finger_<i>_<point>`` on the link that carries them (O1..O7,
P1..P11, C, S1..S4; ``O4_b``, ``P4_b``, ``P8_b``, ``P11_b``: the same point on the other side of a
cut, so a closed loop shows as two coinciding frames; S_k with z along n_k), and the contact faces
``<prefix>finger_<i>_S<k>_face`` (x along the link, z along n_k, at k_k along the link and half the
link thickness along n_k: the simulator's nominal contact points). No inertia: the dynamics are
MuJoCo's (hand_grasp.physics.mjcf).
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

from hand_grasp.hand import LINK_THICKNESS, MAX_ACTUATOR_FORCE, N_FINGERS, HandLayout
from hand_grasp.model import FingerParams
from hand_grasp.model.limits import JOINT_NAMES, joint_limits

from .tree import ACTIVE, LINKS, PASSIVE, FingerHome, rotation, finger_home, tree_joint_values

#: link -> segments (from point, to point) drawn as 2 mm cylinders; the contact links' boxes: CONTACT
SEGMENTS = {
    'proximal_base': (('O2', 'O5'), ('P1', 'C')), 'coupler': (('O3', 'O4'),), 'distal': (('O7', 'P8'),),
    'lever': (('P2', 'P3'), ('P2', 'P11')), 'rocker': (('P5', 'P7'),), 'rod_p3p4': (('P3', 'P4'),),
    'rod_p7p8': (('P7', 'P8'),), 'actuator_cylinder': (('P9', 'cyl_end'),), 'actuator_piston': (('rod_start', 'P11'),),
}
#: contact link k (1..4) -> (link, base point, direction key): the link runs from base along dir
CONTACT = {1: ('alpha_a', 'O2', 'd1'), 2: ('alpha_b', 'O5', 'd2'), 3: ('intermediate', 'O6', 'd6'),
           4: ('distal', 'O7', 'd7')}
#: link -> the model's points it carries as frames (as hand_grasp.physics.mjcf's sites)
SITES = {
    'proximal_base': ('O1', 'P1', 'C'), 'alpha_a': ('O2', 'O3', 'S1'), 'coupler': ('O4', 'O6'),
    'alpha_b': ('O5', 'O4_b', 'S2'), 'intermediate': ('O7', 'S3'), 'distal': ('P8', 'S4'),
    'lever': ('P2', 'P3', 'P11'), 'cross_p6': ('P6',), 'rocker': ('P5', 'P4', 'P7'), 'rod_p3p4': ('P4_b',),
    'rod_p7p8': ('P8_b',), 'actuator_cylinder': ('P9',), 'actuator_piston': ('P11_b',),
}
VISUAL_RADIUS = 0.002      # m, of the cylinders
#: rad/s and m/s in the joints' <limit>: URDF requires a velocity; not a property of the model
VELOCITY_LIMIT = 10.0
_CLOSURE_TWINS = {'O4_b': 'O4', 'P4_b': 'P4', 'P8_b': 'P8', 'P11_b': 'P11'}


def _fmt(v) -> str:
    return ' '.join(repr(float(x)) for x in np.atleast_1d(v))


def rpy(R: np.ndarray) -> np.ndarray:
    """URDF roll, pitch, yaw (rad) of the rotation R (3, 3) = Rz(yaw) Ry(pitch) Rx(roll)."""
    cy = math.hypot(R[0, 0], R[1, 0])
    if cy > 1e-6:
        return np.array([math.atan2(R[2, 1], R[2, 2]), math.atan2(-R[2, 0], cy), math.atan2(R[1, 0], R[0, 0])])
    return np.array([math.atan2(-R[1, 2], R[1, 1]), math.atan2(-R[2, 0], cy), 0.0])


def _frame_z(z: np.ndarray, x: np.ndarray | None = None) -> np.ndarray:
    """(3, 3) rotation with third column z (unit) and first column x's part normal to z (else any)."""
    z = z / np.linalg.norm(z)
    if x is None:
        x = np.eye(3)[int(np.argmin(np.abs(z)))]
    x = x - np.dot(x, z) * z
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def _points(p: FingerParams, fh: FingerHome, half: float) -> dict[str, np.ndarray]:
    """The home points (hand frame, m) the links draw and carry, faces included."""
    P = dict(fh.points)
    P['tip'] = P['O7'] + p.l3 * P['d7']
    P['d1'] = (P['O3'] - P['O2']) / p.l1
    P['d2'] = (P['O4'] - P['O5']) / p.l1
    P['cyl_end'] = P['P9'] + 0.75 * (P['P11'] - P['P9'])     # cylinder and piston overlap over the stroke
    P['rod_start'] = P['P9'] + 0.35 * (P['P11'] - P['P9'])
    for twin, point in _CLOSURE_TWINS.items():
        P[twin] = P[point]
    k = (p.k1, p.k2, p.k3, p.k4)
    for c, (_, base, d) in CONTACT.items():
        P[f'S{c}_face'] = P[base] + k[c - 1] * P[d] + half * P[f'n{c}']
    return P


def _origin(el: ET.Element, xyz: np.ndarray, R: np.ndarray | None = None) -> None:
    attrs = {'xyz': _fmt(xyz)}
    if R is not None:
        attrs['rpy'] = _fmt(rpy(R))
    ET.SubElement(el, 'origin', attrs)


def _cylinder(link: ET.Element, a: np.ndarray, b: np.ndarray, radius: float) -> None:
    """A visual cylinder from a to b (m, in the link's frame)."""
    v = ET.SubElement(link, 'visual')
    _origin(v, (a + b) / 2, _frame_z(b - a))
    ET.SubElement(ET.SubElement(v, 'geometry'), 'cylinder',
                  {'radius': repr(radius), 'length': repr(float(np.linalg.norm(b - a)))})


def _contact_box(link: ET.Element, P: dict, c: int, at: np.ndarray, length: float, thickness: float) -> None:
    """Contact link c's box (visual and collision): ``length`` along it, ``thickness`` along n_c."""
    _, base, d = CONTACT[c]
    R = _frame_z(P[f'n{c}'], P[d])
    for tag in ('visual', 'collision'):
        v = ET.SubElement(link, tag)
        _origin(v, P[base] + length / 2 * P[d] - at, R)
        ET.SubElement(ET.SubElement(v, 'geometry'), 'box', {'size': _fmt((length, thickness, thickness))})


def _frame_link(robot: ET.Element, parent: str, name: str, xyz: np.ndarray, R: np.ndarray | None = None) -> None:
    """A link ``name`` fixed to ``parent`` at xyz (m) (rotated by R)."""
    ET.SubElement(robot, 'link', {'name': name})
    j = ET.SubElement(robot, 'joint', {'name': name + '_fixed', 'type': 'fixed'})
    _origin(j, xyz, R)
    ET.SubElement(j, 'parent', {'link': parent})
    ET.SubElement(j, 'child', {'link': name})


def d0_range(p: FingerParams, n: int = 7) -> tuple[float, float]:
    """m, (min, max) of the actuator length d0 over an n^4 grid of the joint limits, 1 mm wider."""
    from hand_grasp.model import geometry
    lim = joint_limits(p)
    grid = np.stack(np.meshgrid(*(np.linspace(a, b, n) for a, b in lim), indexing='ij'), -1).reshape(-1, 4)
    d0 = geometry(p, grid).d0.v
    return float(np.nanmin(d0)) - 1e-3, float(np.nanmax(d0)) + 1e-3


def _joint(robot: ET.Element, p: FingerParams, fh: FingerHome, pf: str, root: str, entry: tuple,
           frame: dict[str | None, np.ndarray]) -> None:
    """The joint that carries ``entry``'s link (a row of tree.LINKS)."""
    link, parent, _, joint, jtype, key = entry
    j = ET.SubElement(robot, 'joint', {'name': pf + joint, 'type': jtype})
    axis = fh.axes[key]
    if joint in JOINT_NAMES:                 # value = the paper's angle: at home the origin turns it back
        _origin(j, frame[link] - frame[parent], rotation(axis, -fh.theta_home[JOINT_NAMES.index(joint)]))
    elif jtype == 'prismatic':               # value = d0: the piston's frame at P9 + d0 (P9 -> P11)
        _origin(j, fh.points['P9'] - frame[parent])
    else:
        _origin(j, frame[link] - frame[parent])
    ET.SubElement(j, 'parent', {'link': root if parent is None else pf + parent})
    ET.SubElement(j, 'child', {'link': pf + link})
    ET.SubElement(j, 'axis', {'xyz': _fmt(axis)})
    if jtype == 'revolute':
        lo, hi = joint_limits(p)[JOINT_NAMES.index(joint)]
        ET.SubElement(j, 'limit', {'lower': repr(float(lo)), 'upper': repr(float(hi)), 'effort': '0',
                                   'velocity': repr(VELOCITY_LIMIT)})
    elif jtype == 'prismatic':
        lo, hi = d0_range(p)
        ET.SubElement(j, 'limit', {'lower': repr(lo), 'upper': repr(hi), 'effort': repr(MAX_ACTUATOR_FORCE),
                                   'velocity': repr(VELOCITY_LIMIT)})


def _finger(robot: ET.Element, p: FingerParams, hand: HandLayout, i: int, prefix: str, thickness: float) -> None:
    """Finger i's links, joints and frames under ``<prefix>hand``."""
    fh = finger_home(p, hand, i)
    pf = f'{prefix}finger_{i}_'
    P = _points(p, fh, thickness / 2)
    frame: dict[str | None, np.ndarray] = {None: np.zeros(3)}
    for link, _, at, _, _, _ in LINKS:
        frame[link] = P['P11'] if link == 'actuator_piston' else P[at]
    lengths = {1: p.l1, 2: p.l1, 3: p.l2, 4: p.l3}
    for entry in LINKS:
        link = entry[0]
        el = ET.SubElement(robot, 'link', {'name': pf + link})
        for c, (clink, _, _) in CONTACT.items():
            if clink == link:
                _contact_box(el, P, c, frame[link], lengths[c], thickness)
        for a, b in SEGMENTS.get(link, ()):
            _cylinder(el, P[a] - frame[link], P[b] - frame[link], VISUAL_RADIUS)
        _joint(robot, p, fh, pf, f'{prefix}hand', entry, frame)
        for s in SITES.get(link, ()):
            c = int(s[1]) if s[0] == 'S' else 0                # S_k: z along n_k, x along the link
            _frame_link(robot, pf + link, pf + s, P[s] - frame[link],
                        _frame_z(P[f'n{c}'], P[CONTACT[c][2]]) if c else None)
        for c, (clink, base, d) in CONTACT.items():
            if clink == link:
                _frame_link(robot, pf + link, f'{pf}S{c}_face', P[f'S{c}_face'] - frame[link],
                            _frame_z(P[f'n{c}'], P[d]))


def hand_urdf(p: FingerParams, hand: HandLayout | None = None, *, prefix: str = '',
              link_thickness: float = LINK_THICKNESS) -> str:
    """URDF (str) of the hand of design p on ``hand``: root ``<prefix>hand``, the palm, three fingers;
    ``link_thickness`` (m) of the contact links (hand.link_thickness)."""
    hand = hand or HandLayout()
    robot = ET.Element('robot', {'name': f'{prefix}hand_grasp_hand'})
    root = ET.SubElement(robot, 'link', {'name': f'{prefix}hand'})
    palm = ET.SubElement(root, 'visual')
    _origin(palm, np.array([0.0, 0.0, -0.004]))
    ET.SubElement(ET.SubElement(palm, 'geometry'), 'cylinder', {'radius': repr(hand.palm_radius + 0.015),
                                                                 'length': '0.008'})
    for i in range(1, N_FINGERS + 1):
        _finger(robot, p, hand, i, prefix, link_thickness)
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding='unicode') + '\n'


def joint_values(p: FingerParams, hand: HandLayout, q: np.ndarray, prefix: str = '') -> dict[str, np.ndarray]:
    """name -> value(s) of every movable joint of :func:`hand_urdf` at q (..., 3, 4) (tree.joint_names' names)."""
    v = tree_joint_values(p, hand, q)
    return {f'{prefix}finger_{i + 1}_{j}': v[..., i, k] for i in range(N_FINGERS)
            for k, j in enumerate((*ACTIVE, *PASSIVE))}


def urdf_from_file(params_file, prefix: str = '') -> str:
    """:func:`hand_urdf` of a ROS 2 parameter file (finger.*, hand.*: layout and link thickness);
    ParameterError or ScenarioError naming a bad parameter."""
    from hand_grasp.model import load_params
    from hand_grasp.scenario import hand_from_params
    hand, sim = hand_from_params(params_file)
    return hand_urdf(load_params(params_file), hand, prefix=prefix,
                     link_thickness=sim.get('link_thickness', LINK_THICKNESS))

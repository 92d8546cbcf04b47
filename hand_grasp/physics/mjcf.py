"""MJCF of the hand (or of one finger) generated from the design parameters.

Every body sits, at home, at a point the model computes (``hand_grasp.model.geometry`` at the home
configuration), with the world's orientation: a body's frame is the world frame translated to its
joint's anchor, so no second geometry enters. The tree of one finger (docs/physics.md):

* ``proximal_base`` (B1: O2O5, P1, C) on the palm, hinge ``theta1`` about the flexion axis (P1, y_F);
* the spherical parallelogram: ``alpha_a`` (O2O3, S1; hinge ``theta2`` about C O2), ``coupler``
  (O3O4, O6; hinge about C O3), ``alpha_b`` (O5O4, S2; hinge about C O5, on B1), closed by a
  ``connect`` at O4;
* the phalanges: ``intermediate`` (O6O7, S3; hinge ``theta6`` about y6 at O6) and ``distal`` (O7, the
  crank O7P8, S4; hinge ``theta7`` at O7);
* the transmission: ``cross_p1`` (hinge psi1 about P1 C) and ``lever`` (P2P3, P2P11; hinge psi2 about
  n_pi), ``cross_p6`` (hinge psi6 about O6 C) and ``rocker`` (P5P4P7; hinge psi5 about -n_pi), the rod
  ``rod_p3p4`` (hinge at P3, closed on the rocker by two ``connect`` at P4 and P4 + 10 mm n_pi: a
  revolute parallel to the lever's, so that the five-bar stays in Pi), the rod ``rod_p7p8`` (ball at
  P7, ``connect`` at P8 on the distal crank), the actuator ``actuator_cylinder`` (ball at P9 on the
  palm) and ``actuator_piston`` (slide ``actuator``, qpos = d0, ``connect`` at P11 on the lever).

Joint values: ``theta1..theta7`` are the paper's angles (hinge ``ref`` = home), the slide is d0 (m);
the other joints are 0 at home. Finger 3's base is a reflection: its axes are det(R) R a so that the
same angle turns the mirror image.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Sequence

import mujoco
import numpy as np

from hand_grasp.hand import N_FINGERS, HandLayout
from hand_grasp.model import FingerParams, geometry, home, layout
from hand_grasp.model.limits import joint_limits
from hand_grasp.sim.quasistatic import SimConfig
from hand_grasp.sim.workpiece import rpy_matrix

#: m, offset along n_pi of the second point that closes the rod P3P4 on the rocker as a revolute
ROD3_AXIS_OFFSET = 0.01
THETA_JOINTS = ('theta1', 'theta2', 'theta6', 'theta7')

#: (body, parent (None: the palm), anchor point, joint name, joint type, axis key)
BODIES: tuple[tuple[str, str | None, str, str, str, str | None], ...] = (
    ('proximal_base', None, 'P1', 'theta1', 'hinge', 'yF'),
    ('alpha_a', 'proximal_base', 'C', 'theta2', 'hinge', 'a_theta2'),
    ('coupler', 'alpha_a', 'C', 'coupler', 'hinge', 'u3'),
    ('alpha_b', 'proximal_base', 'C', 'alpha_b', 'hinge', 'u5'),
    ('intermediate', 'coupler', 'O6', 'theta6', 'hinge', 'y6'),
    ('distal', 'intermediate', 'O7', 'theta7', 'hinge', 'y6'),
    ('cross_p1', 'proximal_base', 'P1', 'psi1', 'hinge', 'P1C'),
    ('lever', 'cross_p1', 'P2', 'psi2', 'hinge', 'n_pi'),
    ('cross_p6', 'coupler', 'O6', 'psi6', 'hinge', 'O6C'),
    ('rocker', 'cross_p6', 'P5', 'psi5', 'hinge', 'minus_n_pi'),
    ('rod_p3p4', 'lever', 'P3', 'rod_p3', 'hinge', 'n_pi'),
    ('rod_p7p8', 'rocker', 'P7', 'rod_p7', 'ball', None),
    ('actuator_cylinder', None, 'P9', 'actuator_p9', 'ball', None),
    ('actuator_piston', 'actuator_cylinder', 'P9', 'actuator', 'slide', 'P9P11'),
)
#: body -> (geom class, from point, to point): the contact links carry class "contact"
GEOMS = {
    'proximal_base': (('visual', 'O2', 'O5'), ('visual', 'P1', 'C')),
    'alpha_a': (('contact', 'O2', 'O3'),),
    'coupler': (('visual', 'O3', 'O4'),),
    'alpha_b': (('contact', 'O5', 'O4'),),
    'intermediate': (('contact', 'O6', 'O7'),),
    'distal': (('contact', 'O7', 'tip'), ('visual', 'O7', 'P8')),
    'cross_p1': (('joint', 'P1', None),),
    'lever': (('visual', 'P2', 'P3'), ('visual', 'P2', 'P11')),
    'cross_p6': (('joint', 'O6', None),),
    'rocker': (('visual', 'P5', 'P7'),),
    'rod_p3p4': (('visual', 'P3', 'P4'),),
    'rod_p7p8': (('visual', 'P7', 'P8'),),
    'actuator_cylinder': (('visual', 'P9', 'cyl_end'),),
    'actuator_piston': (('visual', 'rod_start', 'P11'),),
}
#: body -> the model's points it carries as sites (``<prefix>finger_<i>_<point>``; ``*_b``: the same
#: point on the other side of a closure)
SITES = {
    'proximal_base': ('O1', 'P1', 'C'), 'alpha_a': ('O2', 'O3', 'S1'), 'coupler': ('O4', 'O6'),
    'alpha_b': ('O5', 'O4_b', 'S2'), 'intermediate': ('O7', 'S3'), 'distal': ('P8', 'S4'),
    'cross_p1': (), 'lever': ('P2', 'P3', 'P11'), 'cross_p6': ('P6',), 'rocker': ('P5', 'P4', 'P7'),
    'rod_p3p4': ('P4_b',), 'rod_p7p8': ('P8_b',), 'actuator_cylinder': ('P9',), 'actuator_piston': ('P11_b',),
}
#: (name, body1, body2, point): the loop closures, each a connect at a point of both bodies
CONNECTS = (
    ('spherical_O4', 'coupler', 'alpha_b', 'O4'),
    ('loop3_P4', 'rod_p3p4', 'rocker', 'P4'),
    ('loop3_P4_axis', 'rod_p3p4', 'rocker', 'P4n'),
    ('loop2_P8', 'rod_p7p8', 'distal', 'P8'),
    ('loop4_P11', 'actuator_piston', 'lever', 'P11'),
)


@dataclass(frozen=True)
class MjcfOptions:
    """What the generated model includes (SI units)."""

    sim: SimConfig = SimConfig()      # hand_sim's sim.*: springs (stiffness, rest_offset), damping, link_thickness
    springs: bool = True              # the return springs of sim (off: the paper's criterion)
    limits: bool = True               # the joint stops of model/limits.py
    passive_damping: float = 1e-4     # N m s/rad on the transmission's joints, N s/m on the slide
    gravity: bool = True
    timestep: float = 2e-4            # s
    max_force: float = 20.0           # N, the actuator's ctrlrange
    joint_prefix: str = ''
    density: float = 2700.0           # kg/m^3 (aluminium) of every link


def _points(p: FingerParams) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Home points (m) and joint axes (unit) of one finger, F frame."""
    h = home(p)
    g = geometry(p, h.q)
    pts = {k: np.asarray(getattr(g, k).value(), float) for k in
           ('O1', 'O2', 'O3', 'O4', 'O5', 'O6', 'O7', 'P1', 'P2', 'P3', 'P4', 'P5', 'P6', 'P7', 'P8', 'P9', 'P11')}
    for i, s in enumerate(g.S, 1):
        pts[f'S{i}'] = np.asarray(s.value(), float)
    n_pi, y6, d7 = (np.asarray(v.value(), float) for v in (g.n_pi, g.y6, g.d7))
    pts['C'] = np.zeros(3)
    pts['tip'] = pts['O7'] + p.l3 * d7
    pts['P4n'] = pts['P4'] + ROD3_AXIS_OFFSET * n_pi
    pts['cyl_end'] = pts['P9'] + 0.75 * (pts['P11'] - pts['P9'])     # the cylinder and the piston overlap
    pts['rod_start'] = pts['P9'] + 0.35 * (pts['P11'] - pts['P9'])   # over the actuator's stroke
    for k in ('O4', 'P4', 'P8', 'P11'):
        pts[k + '_b'] = pts[k]
    unit = lambda v: v / np.linalg.norm(v)  # noqa: E731
    axes = {'yF': np.array([0.0, 1.0, 0.0]), 'u3': unit(pts['O3']), 'u5': unit(pts['O5']), 'y6': y6,
            'P1C': unit(-pts['P1']), 'O6C': unit(-pts['O6']), 'n_pi': n_pi, 'minus_n_pi': -n_pi,
            'P9P11': unit(pts['P11'] - pts['P9']), 'a_theta2': _theta2_axis(p, pts)}
    return pts, axes


def _theta2_axis(p: FingerParams, pts: dict[str, np.ndarray]) -> np.ndarray:
    """Unit axis C O2 signed so that theta2 growing turns O3 positively about it."""
    u2 = pts['O2'] / np.linalg.norm(pts['O2'])
    q = home(p).q.copy()
    q[1] += 1e-4
    o3 = np.asarray(geometry(p, q).O3.value(), float)
    return u2 if np.dot(np.cross(pts['O3'], o3), u2) > 0 else -u2


def _fmt(v) -> str:
    return ' '.join(repr(float(x)) for x in np.atleast_1d(v))


def _defaults(root: ET.Element, opt: MjcfOptions) -> None:
    """Menagerie-style default classes: joints, visual links, contact links, joint spheres, pins."""
    d = ET.SubElement(root, 'default')
    top = ET.SubElement(d, 'default', {'class': 'hand'})
    ET.SubElement(top, 'joint', {'damping': repr(opt.passive_damping), 'armature': '1e-6'})
    ET.SubElement(top, 'site', {'size': '0.001', 'rgba': '1 0.2 0.2 1', 'group': '4'})
    ET.SubElement(top, 'geom', {'density': repr(opt.density), 'contype': '0', 'conaffinity': '0'})
    vis = ET.SubElement(top, 'default', {'class': 'visual'})
    ET.SubElement(vis, 'geom', {'type': 'capsule', 'size': '0.002', 'rgba': '0.6 0.6 0.65 1', 'group': '2'})
    con = ET.SubElement(top, 'default', {'class': 'contact'})
    ET.SubElement(con, 'geom', {'type': 'capsule', 'size': repr(opt.sim.link_thickness / 2), 'contype': '1',
                                'conaffinity': '1', 'condim': '3', 'rgba': '0.2 0.4 0.8 1', 'group': '3'})
    jnt = ET.SubElement(top, 'default', {'class': 'joint_body'})
    ET.SubElement(jnt, 'geom', {'type': 'sphere', 'size': '0.003', 'rgba': '0.3 0.3 0.3 1', 'group': '2'})
    pin = ET.SubElement(d, 'default', {'class': 'pin'})
    ET.SubElement(pin, 'geom', {'type': 'sphere', 'size': '0.002', 'contype': '0', 'conaffinity': '0',
                                'condim': '1', 'rgba': '0.9 0.6 0.1 1', 'solref': '-1e6 -2e3',
                                'solimp': '0.9999 0.9999 0.001'})


def _joint_attrs(p: FingerParams, name: str, jtype: str, axis: np.ndarray | None, opt: MjcfOptions) -> dict:
    """Attributes of a joint: the theta joints with ref = home, stops, springs and damping."""
    a = {'name': name, 'type': jtype}
    if axis is not None:
        a['axis'] = _fmt(axis)
    base = name.rsplit('_', 1)[-1]
    if jtype == 'slide':                                   # qpos = d0, the actuator's length
        a['ref'] = repr(float(geometry(p, home(p).q).d0.v))
    if base in THETA_JOINTS:
        j = THETA_JOINTS.index(base)
        h = home(p).q[j]
        a['ref'] = repr(float(h))
        a['damping'] = repr(float(opt.sim.damping[j]))
        if opt.limits:
            a['range'] = _fmt(joint_limits(p)[j])
            a['limited'] = 'true'
        if opt.springs:
            a['stiffness'] = repr(float(opt.sim.stiffness[j]))
            a['springref'] = repr(float(h + opt.sim.rest_offset[j]))
    return a


def _finger(parent: ET.Element, p: FingerParams, i: int, base: tuple[np.ndarray, np.ndarray],
            opt: MjcfOptions) -> list[tuple[str, str, str, np.ndarray]]:
    """Add finger i's bodies under ``parent``; return its connects (name, body1, body2, anchor in body1)."""
    G, R = base
    pts_f, axes_f = _points(p)
    det = float(np.sign(np.linalg.det(R)))
    W = {k: G + R @ v for k, v in pts_f.items()}
    # a hinge's axis is a pseudo-vector (det(R) R a turns the mirror image by the same angle); the
    # slide's is a vector
    A = {k: (1.0 if k == 'P9P11' else det) * (R @ v) for k, v in axes_f.items()}
    pf = f'{opt.joint_prefix}finger_{i}_'
    elems: dict[str | None, ET.Element] = {None: parent}
    anchor: dict[str | None, np.ndarray] = {None: np.zeros(3)}
    for body, par, at, jname, jtype, akey in BODIES:
        rel = W[at] - anchor[par]
        b = ET.SubElement(elems[par], 'body', {'name': pf + body, 'pos': _fmt(rel), 'childclass': 'hand'})
        elems[body], anchor[body] = b, W[at]
        ET.SubElement(b, 'joint', _joint_attrs(p, pf + jname, jtype, None if akey is None else A[akey], opt))
        for cls, a, c in GEOMS[body]:
            if c is None:
                ET.SubElement(b, 'geom', {'class': 'joint_body', 'name': f'{pf}{body}_{a}', 'pos': _fmt(W[a] - W[at])})
            else:
                name = f'{pf}{body}_{a}{c}' if cls == 'visual' else f'{pf}{body}_contact'
                ET.SubElement(b, 'geom', {'class': cls, 'name': name, 'fromto': _fmt(np.r_[W[a] - W[at], W[c] - W[at]])})
        for s in SITES[body]:
            ET.SubElement(b, 'site', {'name': pf + s, 'pos': _fmt(W[s] - W[at])})
    return [(pf + n, pf + b1, pf + b2, W[pt] - anchor[b1]) for n, b1, b2, pt in CONNECTS]


def _actuator(act: ET.Element, p: FingerParams, i: int, opt: MjcfOptions) -> None:
    """f10 on the slide: gear -s, so that ctrl = f10 > 0 closes (s = +1 pulls, -1 pushes)."""
    pf = f'{opt.joint_prefix}finger_{i}_'
    ET.SubElement(act, 'motor', {'name': pf + 'actuator', 'joint': pf + 'actuator',
                                 'gear': repr(-layout(p).actuator_sign), 'ctrllimited': 'true',
                                 'ctrlrange': f'0 {opt.max_force!r}'})


def _root(model_name: str, opt: MjcfOptions) -> tuple[ET.Element, ET.Element]:
    root = ET.Element('mujoco', {'model': model_name})
    ET.SubElement(root, 'compiler', {'angle': 'radian', 'autolimits': 'true'})
    ET.SubElement(root, 'option', {'timestep': repr(opt.timestep), 'integrator': 'implicitfast',
                                   'cone': 'elliptic', 'impratio': '10',
                                   'gravity': '0 0 -9.81' if opt.gravity else '0 0 0', 'jacobian': 'dense'})
    _defaults(root, opt)
    world = ET.SubElement(root, 'worldbody')
    return root, world


def _close(root: ET.Element, connects: list, p: FingerParams, fingers: Sequence[int], opt: MjcfOptions) -> None:
    eq = ET.SubElement(root, 'equality')
    for name, b1, b2, anc in connects:
        ET.SubElement(eq, 'connect', {'name': name, 'body1': b1, 'body2': b2, 'anchor': _fmt(anc),
                                      'solref': '0.0004 1', 'solimp': '0.999 0.9999 0.001'})
    act = ET.SubElement(root, 'actuator')
    for i in fingers:
        _actuator(act, p, i, opt)


def finger_mjcf(p: FingerParams, opt: MjcfOptions | None = None, pins: Sequence[tuple[np.ndarray, float]] = ()) -> str:
    """MJCF (str) of finger 1 alone in its frame F (world = F), optionally with fixed pins.

    pins: up to four (centre (3,) m, radius m) spheres, pin k touching contact link k only (a
    frictionless ``pair``), e.g. :func:`hand_grasp.physics.check.pin_centres`.
    """
    opt = opt or MjcfOptions()
    root, world = _root('hand_grasp_finger', opt)
    connects = _finger(world, p, 1, (np.zeros(3), np.eye(3)), opt)
    links = ('alpha_a', 'alpha_b', 'intermediate', 'distal')
    contact = ET.Element('contact')
    for k, (c, r) in enumerate(pins, 1):
        ET.SubElement(world, 'geom', {'class': 'pin', 'name': f'pin_S{k}', 'pos': _fmt(c), 'size': repr(float(r))})
        ET.SubElement(contact, 'pair', {'name': f'pin_S{k}', 'geom1': f'pin_S{k}', 'condim': '1',
                                        'geom2': f'{opt.joint_prefix}finger_1_{links[k - 1]}_contact',
                                        'solref': '-1e6 -2e3', 'solimp': '0.9999 0.9999 0.001'})
    if pins:
        root.append(contact)
    _close(root, connects, p, (1,), opt)
    ET.indent(root)
    return ET.tostring(root, encoding='unicode')


def hand_mjcf(p: FingerParams, hand: HandLayout | None = None, opt: MjcfOptions | None = None, *,
              workpiece=None, free: bool = False, mass: float = 0.1, friction: float = 0.8) -> str:
    """MJCF (str) of the hand: the palm (hand frame = world) and three fingers, and a workpiece
    (``hand_grasp.sim.workpiece.Workpiece``: sphere, cylinder, box) fixed or free (kg, Coulomb mu)."""
    opt = opt or MjcfOptions()
    hand = hand or HandLayout()
    root, world = _root('hand_grasp_hand', opt)
    ET.SubElement(world, 'light', {'name': 'top', 'pos': '0 0 0.5'})
    palm = ET.SubElement(world, 'body', {'name': opt.joint_prefix + 'palm'})
    ET.SubElement(palm, 'geom', {'name': opt.joint_prefix + 'palm', 'type': 'cylinder',
                                 'size': f'{hand.palm_radius + 0.015!r} 0.004', 'pos': '0 0 -0.004',
                                 'rgba': '0.4 0.4 0.4 1'})
    connects: list = []
    for i in range(1, N_FINGERS + 1):
        connects += _finger(palm, p, i, hand.base(i, p), opt)
    if workpiece is not None and workpiece.type != 'none':
        _workpiece(world, workpiece, free, mass, friction)
    contact = ET.SubElement(root, 'contact')              # the palm carries the fingers: no contact with them
    for i in range(1, N_FINGERS + 1):
        for body in ('alpha_a', 'alpha_b', 'intermediate', 'distal'):
            ET.SubElement(contact, 'exclude', {'body1': opt.joint_prefix + 'palm',
                                               'body2': f'{opt.joint_prefix}finger_{i}_{body}'})
    _close(root, connects, p, range(1, N_FINGERS + 1), opt)
    ET.indent(root)
    return ET.tostring(root, encoding='unicode')


def _workpiece(world: ET.Element, wp, free: bool, mass: float, friction: float) -> None:
    """The workpiece as a geom of the world (fixed) or of a free body with ``mass`` (kg)."""
    x, y, z, roll, pitch, yaw = wp.pose
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rpy_matrix(roll, pitch, yaw).ravel())
    if wp.type == 'sphere':
        size = wp.size[:1]
    elif wp.type == 'cylinder':
        size = (wp.size[0], wp.size[1] / 2)                # MuJoCo: radius, half-length
    else:
        size = tuple(s / 2 for s in wp.size)               # MuJoCo: half-sizes
    attrs = {'name': 'workpiece', 'type': wp.type, 'size': _fmt(size), 'friction': f'{friction!r} 0.005 0.0001',
             'rgba': '0.8 0.5 0.2 0.8', 'condim': '3',
             'priority': '1', 'solref': '0.002 1'}   # its friction and stiffness, not the max of both / MuJoCo's 20 ms
    if free:
        body = ET.SubElement(world, 'body', {'name': 'workpiece', 'pos': _fmt((x, y, z)), 'quat': _fmt(quat)})
        ET.SubElement(body, 'freejoint', {'name': 'workpiece'})
        ET.SubElement(body, 'geom', {**attrs, 'mass': repr(float(mass))})
    else:
        ET.SubElement(world, 'geom', {**attrs, 'pos': _fmt((x, y, z)), 'quat': _fmt(quat)})


def theta_joint_names(prefix: str = '') -> list[str]:
    """The joint names of joint_states: ``<prefix>finger_<i>_theta1..theta7`` and ``..._actuator``."""
    return [f'{prefix}finger_{i}_{j}' for i in range(1, N_FINGERS + 1) for j in (*THETA_JOINTS, 'actuator')]

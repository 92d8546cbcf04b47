"""The hand's mechanism as a tree of rigid links (the closed chains cut), its joint names and the
values of every tree joint at a configuration, from the model's own points (numpy only, no rclpy).

The tree is the one of the MuJoCo model (hand_grasp.physics.mjcf, docs/physics.md): same bodies,
parents, anchors and axes, cut at the same five closures (O4, P4, P8, P11; the spherical
parallelogram, Loop 3, Loop 2, Loop 4). A URDF has no ball joint, so the two ball joints that carry a
link (the rod P7P8 on the rocker at P7, the actuator's cylinder on the palm at P9) are universal
joints here: two revolutes through a ``cross_p7`` / ``cross_p9`` link (the rod's and the cylinder's
spin about their own axis is no degree of freedom of the mechanism).

Link frames: each link's frame sits at its anchor point (the joint that carries it: P1, C, O6, O7,
P2, P5, P3, P7, P9) and, at home, has the hand frame's orientation (as MuJoCo's bodies); the
actuator's piston sits at P11 (prismatic joint ``actuator`` along P9 -> P11, value d0). Joint values:
``theta1, theta2, theta6, theta7`` the paper's angles (rad, as on joint_states today), ``actuator``
d0 (m), every other joint the angle (rad) turned since home (0 at home), all from the model's points
at q (hand_grasp.model.geometry) through the links' rotations.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from hand_grasp.hand import N_FINGERS
from hand_grasp.model import geometry, home
from hand_grasp.model.kernel import Pt
from hand_grasp.model.limits import JOINT_NAMES

if TYPE_CHECKING:
    from hand_grasp.hand import HandLayout
    from hand_grasp.model import FingerParams

#: (link, parent link (None: the hand), anchor point, joint, joint type, axis key) in tree order
LINKS: tuple[tuple[str, str | None, str, str, str, str], ...] = (
    ('proximal_base', None, 'P1', 'theta1', 'revolute', 'yF'),
    ('alpha_a', 'proximal_base', 'C', 'theta2', 'revolute', 'a_theta2'),
    ('coupler', 'alpha_a', 'C', 'coupler', 'continuous', 'u3'),
    ('alpha_b', 'proximal_base', 'C', 'alpha_b', 'continuous', 'u5'),
    ('intermediate', 'coupler', 'O6', 'theta6', 'revolute', 'y6'),
    ('distal', 'intermediate', 'O7', 'theta7', 'revolute', 'y6'),
    ('cross_p1', 'proximal_base', 'P1', 'psi1', 'continuous', 'P1C'),
    ('lever', 'cross_p1', 'P2', 'psi2', 'continuous', 'n_pi'),
    ('cross_p6', 'coupler', 'O6', 'psi6', 'continuous', 'O6C'),
    ('rocker', 'cross_p6', 'P5', 'psi5', 'continuous', 'minus_n_pi'),
    ('rod_p3p4', 'lever', 'P3', 'rod_p3', 'continuous', 'n_pi'),
    ('cross_p7', 'rocker', 'P7', 'rod_p7a', 'continuous', 'u_p7a'),
    ('rod_p7p8', 'cross_p7', 'P7', 'rod_p7b', 'continuous', 'u_p7b'),
    ('cross_p9', None, 'P9', 'actuator_p9a', 'continuous', 'u_p9a'),
    ('actuator_cylinder', 'cross_p9', 'P9', 'actuator_p9b', 'continuous', 'u_p9b'),
    ('actuator_piston', 'actuator_cylinder', 'P9', 'actuator', 'prismatic', 'P9P11'),
)
#: the joints the model's q and d0 give: published first, as before issue 20
ACTIVE = (*JOINT_NAMES, 'actuator')
#: the other joints of the tree (passive: no actuator, no spring), in tree order
PASSIVE = tuple(j for _, _, _, j, _, _ in LINKS if j not in ACTIVE)
#: link -> the two material vectors (from the model's points) that give its rotation; as
#: hand_grasp.physics.pose (the universal joints' links are placed by their two angles instead)
FRAMES = {
    'proximal_base': ('yF', 'P1C'), 'alpha_a': ('CO2', 'CO3'), 'coupler': ('CO3', 'CO4'),
    'alpha_b': ('CO5', 'CO4'), 'intermediate': ('y6', 'd6'), 'distal': ('y6', 'd7'),
    'cross_p1': ('P1C', 'n_pi'), 'lever': ('n_pi', 'P2P3'), 'cross_p6': ('O6C', 'n_pi'),
    'rocker': ('n_pi', 'P5P7'), 'rod_p3p4': ('n_pi', 'P3P4'),
}
#: universal joint -> (parent link, the rod's direction vector, the first axis' reference vector)
UNIVERSALS = {'rod_p7': ('rocker', 'P7P8', 'n_pi'), 'actuator_p9': (None, 'P9P11', 'yF')}
_POINTS = ('O1', 'O2', 'O3', 'O4', 'O5', 'O6', 'O7', 'P1', 'P2', 'P3', 'P4', 'P5', 'P6', 'P7', 'P8', 'P9', 'P11',
           'S1', 'S2', 'S3', 'S4', 'n1', 'n2', 'n3', 'n4', 'n_pi', 'y6', 'd6', 'd7')


def finger_joint_names(finger: int, prefix: str = '') -> list[str]:
    """Finger ``finger``'s tree joints, e.g. ``left_finger_2_coupler``: the active ones, then the passive."""
    return [f'{prefix}finger_{finger}_{j}' for j in (*ACTIVE, *PASSIVE)]


def joint_names(prefix: str = '') -> list[str]:
    """Every joint of the tree as hand_sim publishes them on joint_states (48): fingers 1..3's
    theta1, theta2, theta6, theta7, actuator (the 15 names of before), then each finger's passive joints."""
    active = [f'{prefix}finger_{i}_{j}' for i in range(1, N_FINGERS + 1) for j in ACTIVE]
    return active + [f'{prefix}finger_{i}_{j}' for i in range(1, N_FINGERS + 1) for j in PASSIVE]


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum('...i,...i->...', a, b)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.sqrt(_dot(v, v))[..., None]


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b over the last axis (np.cross costs several times more on small arrays)."""
    a0, a1, a2, b0, b1, b2 = a[..., 0], a[..., 1], a[..., 2], b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], -1)


def finger_points(p: 'FingerParams', q: np.ndarray) -> dict[str, np.ndarray]:
    """The model's points (m) and unit directions of one finger at q (..., 4), F frame, (..., 3) each,
    with C (the sphere's centre, which turns with the proximal body about the flexion axis)."""
    g = geometry(p, np.asarray(q, float))
    P = {k: np.asarray(getattr(g, k).value(), float) for k in _POINTS if hasattr(g, k)}
    for i in range(4):
        P[f'S{i + 1}'] = np.asarray(g.S[i].value(), float)
        P[f'n{i + 1}'] = np.asarray(g.n[i].value(), float)
    phi = np.asarray(q, float)[..., 0] - home(p).theta1
    c, s = np.cos(phi)[..., None], np.sin(phi)[..., None]
    x, y, z = -P['P1'][..., 0:1], -P['P1'][..., 1:2], -P['P1'][..., 2:3]
    P['C'] = P['P1'] + np.concatenate([c * x + s * z, y, -s * x + c * z], -1)   # P1 + R_y(phi) (C0 - P1)
    P['yF'] = np.broadcast_to(np.array([0.0, 1.0, 0.0]), P['P1'].shape)
    return P


def _vectors(P: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The material vectors of :data:`FRAMES` and :data:`UNIVERSALS` from the points ``P``."""
    v = {'yF': P['yF'], 'P1C': P['C'] - P['P1'], 'O6C': P['C'] - P['O6'], 'n_pi': P['n_pi'], 'y6': P['y6'],
         'd6': P['d6'], 'd7': P['d7']}
    for k in ('O2', 'O3', 'O4', 'O5'):
        v['C' + k] = P[k] - P['C']
    for a, b in (('P2', 'P3'), ('P5', 'P7'), ('P3', 'P4'), ('P7', 'P8'), ('P9', 'P11')):
        v[a + b] = P[b] - P[a]
    return v


def _triad(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(..., 3, 3) right-handed frames, columns a/|a|, b's part normal to a, their cross product."""
    e1 = _unit(a)
    e2 = _unit(b - _dot(b, e1)[..., None] * e1)
    return np.stack([e1, e2, _cross(e1, e2)], -1)


def rotation(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotations by ``angle`` (...,) rad about the unit ``axis`` (3,) (Rodrigues)."""
    K = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    a = np.asarray(angle, float)[..., None, None]
    return np.eye(3) + np.sin(a) * K + (1.0 - np.cos(a)) * (K @ K)


def _hinge_angle(R_rel: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """rad (...,), the angle of the rotations R_rel (..., 3, 3) about the unit ``axis`` (..., 3)."""
    w = 0.5 * np.stack([R_rel[..., 2, 1] - R_rel[..., 1, 2], R_rel[..., 0, 2] - R_rel[..., 2, 0],
                        R_rel[..., 1, 0] - R_rel[..., 0, 1]], -1)
    return np.arctan2(_dot(w, axis), 0.5 * (np.trace(R_rel, axis1=-2, axis2=-1) - 1.0))


@dataclass(frozen=True)
class FingerHome:
    """What the tree of finger i fixes at home, in the hand frame: points (m), joint axes (unit; a
    hinge's axis is det(R) R a, so that the mirrored finger 3 turns by the same angle), link frames."""

    G: np.ndarray                      # (3,) m, the finger frame's origin (hand.base)
    R: np.ndarray                      # (3, 3) the finger frame's rotation (finger 3: a reflection)
    points: dict[str, np.ndarray]      # name -> (3,) m (points) or unit vector (n*, d*, y6, n_pi)
    axes: dict[str, np.ndarray]        # axis key of LINKS -> (3,) unit
    frames: dict[str, np.ndarray]      # link of FRAMES -> (3, 3) its triad at home
    theta_home: np.ndarray             # (4,) rad
    d0_home: float                     # m


def _theta2_axis(p: 'FingerParams', P0: dict[str, np.ndarray]) -> np.ndarray:
    """Unit axis C O2 (F frame) signed so that theta2 growing turns O3 positively about it (as mjcf)."""
    u2 = _unit(P0['O2'] - P0['C'])
    q = home(p).q.copy()
    q[1] += 1e-4
    o3 = finger_points(p, q)['O3']
    return u2 if np.dot(np.cross(P0['O3'], o3), u2) > 0 else -u2


@lru_cache(maxsize=64)
def finger_home(p: 'FingerParams', hand: 'HandLayout', finger: int) -> FingerHome:
    """:class:`FingerHome` of finger ``finger`` (1..3) of design p on ``hand``."""
    G, R = hand.base(finger, p)
    det = float(np.sign(np.linalg.det(R)))
    h = home(p)
    P0 = finger_points(p, h.q)
    vec_f = _vectors(P0)
    vec = {k: R @ v for k, v in vec_f.items()}
    pts = {k: (v if k.startswith(('n', 'd', 'y')) else G + v) for k, v in
           ((k, R @ v) for k, v in P0.items())}
    ax_f = {'yF': P0['yF'], 'a_theta2': _theta2_axis(p, P0), 'u3': _unit(P0['O3'] - P0['C']),
            'u5': _unit(P0['O5'] - P0['C']), 'y6': P0['y6'], 'P1C': _unit(vec_f['P1C']),
            'O6C': _unit(vec_f['O6C']), 'n_pi': P0['n_pi'], 'minus_n_pi': -P0['n_pi']}
    axes = {k: det * (R @ v) for k, v in ax_f.items()}
    for name, (_, d, ref) in UNIVERSALS.items():          # e1 (normal to the rod), e2 = e3 x e1
        e3 = _unit(vec[d])
        e1 = _unit(vec[ref] - np.dot(vec[ref], e3) * e3)
        key = 'p7' if name == 'rod_p7' else 'p9'
        axes[f'u_{key}a'], axes[f'u_{key}b'], axes[f'u_{key}c'] = e1, np.cross(e3, e1), e3
    axes['P9P11'] = axes['u_p9c']
    frames = {b: _triad(vec[a], vec[c]) for b, (a, c) in FRAMES.items()}
    return FingerHome(G, R, pts, axes, frames, h.q, float(np.linalg.norm(P0['P11'] - P0['P9'])))


_FRAME_LINKS = tuple(FRAMES)
#: the passive hinges: (joint, index of its link and of its parent in _FRAME_LINKS, axis key)
_HINGES = tuple((j, _FRAME_LINKS.index(lk), _FRAME_LINKS.index(par), key) for lk, par, _, j, _, key in LINKS
                if lk in FRAMES and j not in ACTIVE)


@dataclass(frozen=True)
class HandHome:
    """:class:`FingerHome` of the three fingers stacked (batched evaluation)."""

    R: np.ndarray                      # (3, 3, 3) the fingers' base rotations
    axes: dict[str, np.ndarray]        # key -> (3, 3) per finger
    hinge_axes: np.ndarray             # (len(_HINGES), 1, 3, 3) the passive hinges' axes per finger
    frames_T: np.ndarray               # (len(FRAMES), 1, 3, 3, 3) each link's home triad per finger, transposed


@lru_cache(maxsize=64)
def hand_home(p: 'FingerParams', hand: 'HandLayout') -> HandHome:
    fh = [finger_home(p, hand, i) for i in range(1, N_FINGERS + 1)]
    axes = {k: np.stack([f.axes[k] for f in fh]) for k in fh[0].axes}
    frames = np.stack([np.stack([np.swapaxes(f.frames[b], 0, 1) for f in fh]) for b in _FRAME_LINKS])
    return HandHome(np.stack([f.R for f in fh]), axes, np.stack([axes[h[3]] for h in _HINGES])[:, None],
                    frames[:, None])


def _universal(d: np.ndarray, e1: np.ndarray, e2: np.ndarray, e3: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Angles (a, b) (rad, (...,)) with R(e1, a) R(e2, b) e3 = d, d (..., 3) unit in the parent's frame."""
    b = np.arcsin(np.clip(_dot(d, e1), -1.0, 1.0))
    return np.arctan2(-_dot(d, e2), _dot(d, e3)), b


def _hand_values(hh: HandHome, q: np.ndarray, P: dict[str, np.ndarray]) -> np.ndarray:
    """(M, 3, 16) values of the fingers' tree joints (ACTIVE then PASSIVE) at q (M, 3, 4), from their
    points P (F frame, (M, 3, 3) each); every link at once (a few numpy calls, whatever M)."""
    vf = _vectors(P)
    keys = list(vf)
    V = np.einsum('fij,kmfj->kmfi', hh.R, np.stack([vf[k] for k in keys]))        # hand frame
    vec = dict(zip(keys, V))
    first = np.stack([vec[a] for a, _ in FRAMES.values()])
    second = np.stack([vec[c] for _, c in FRAMES.values()])
    rot = _triad(first, second) @ hh.frames_T                                     # (links, M, 3, 3, 3)
    lk = [h[1] for h in _HINGES]
    par = [h[2] for h in _HINGES]
    hinge = _hinge_angle(np.swapaxes(rot[par], -1, -2) @ rot[lk], hh.hinge_axes)
    val = {'actuator': np.sqrt(_dot(vec['P9P11'], vec['P9P11']))}
    for j, name in enumerate(JOINT_NAMES):
        val[name] = q[..., j]
    for (joint, *_), angle in zip(_HINGES, hinge):
        val[joint] = angle
    for name, (parent, d, _) in UNIVERSALS.items():
        k = 'p7' if name == 'rod_p7' else 'p9'
        u = _unit(vec[d])
        d_loc = u if parent is None else np.einsum('...ji,...j->...i', rot[_FRAME_LINKS.index(parent)], u)
        val[name + 'a'], val[name + 'b'] = _universal(d_loc, *(hh.axes[f'u_{k}{s}'] for s in 'abc'))
    return np.stack([val[j] for j in (*ACTIVE, *PASSIVE)], -1)


def tree_joint_values(p: 'FingerParams', hand: 'HandLayout', q: np.ndarray) -> np.ndarray:
    """Values of every tree joint, (..., 3, 16) for q (..., 3, 4) rad: per finger ACTIVE (theta1,
    theta2, theta6, theta7 rad, actuator d0 m) then PASSIVE (rad from home), one call of the model."""
    q = np.asarray(q, float)
    flat = q.reshape(-1, N_FINGERS, 4)
    P = {k: v.reshape(flat.shape[:2] + (3,)) for k, v in finger_points(p, flat.reshape(-1, 4)).items()}
    out = _hand_values(hand_home(p, hand), flat, P)
    return out.reshape(q.shape[:-1] + (out.shape[-1],))


def passive_joint_state(p: 'FingerParams', hand: 'HandLayout', q: np.ndarray,
                        qdot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions (rad) and velocities (rad/s) of the passive joints, (3, 11) each, at q (3, 4) rad
    moving at qdot (3, 4) rad/s; velocities by a central difference along qdot (one model call)."""
    q, qdot = np.asarray(q, float), np.asarray(qdot, float)
    speed = float(np.max(np.abs(qdot))) if qdot.size else 0.0
    h = 1e-6 / speed if speed > 0 else 0.0
    v = tree_joint_values(p, hand, np.stack([q, q + h * qdot, q - h * qdot]))[..., len(ACTIVE):]
    vel = (v[1] - v[2]) / (2 * h) if h > 0 else np.zeros_like(v[0])
    return v[0], vel

"""Put the MuJoCo model of a finger at a configuration (theta1, theta2, theta6, theta7) with every loop
closed: each body's rotation comes from the model's points at that configuration, each joint's
value from its body's rotation relative to its parent (hinges: the angle about the axis; balls: the
quaternion; the slide: d0). Then closing the loops with MuJoCo's own constraint Jacobian (for a
model whose MJCF disagrees with the geometry: the check that catches it).
"""
from __future__ import annotations

import mujoco
import numpy as np

from hand_grasp.hand import HandLayout
from hand_grasp.model import FingerParams, geometry, home

from .mjcf import BODIES, THETA_JOINTS

#: body -> the two material vectors (from the model's points at q) that give its rotation
_FRAMES = {
    'proximal_base': ('yF', 'P1C'), 'alpha_a': ('CO2', 'CO3'), 'coupler': ('CO3', 'CO4'),
    'alpha_b': ('CO5', 'CO4'), 'intermediate': ('y6', 'd6'), 'distal': ('y6', 'd7'),
    'cross_p1': ('P1C', 'n_pi'), 'lever': ('n_pi', 'P2P3'), 'cross_p6': ('O6C', 'n_pi'),
    'rocker': ('n_pi', 'P5P7'), 'rod_p3p4': ('n_pi', 'P3P4'), 'rod_p7p8': ('P7P8', 'n_pi'),
    'actuator_cylinder': ('P9P11', 'yF'), 'actuator_piston': ('P9P11', 'yF'),
}


def _vectors(p: FingerParams, q: np.ndarray) -> tuple[dict[str, np.ndarray], float]:
    """Material vectors of the bodies (F frame) at q (4,), and d0 (m)."""
    g = geometry(p, np.asarray(q, float))
    P = {k: np.asarray(getattr(g, k).value(), float) for k in
         ('O2', 'O3', 'O4', 'O5', 'O6', 'P1', 'P2', 'P3', 'P4', 'P5', 'P7', 'P8', 'P9', 'P11')}
    phi = float(q[0] - home(p).theta1)
    c, s = np.cos(phi), np.sin(phi)
    ry = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    C = P['P1'] + ry @ (-P['P1'])                        # the sphere's centre turns with B1 about O1
    v = {'yF': np.array([0.0, 1.0, 0.0]), 'P1C': C - P['P1'], 'O6C': C - P['O6'],
         'n_pi': g.n_pi.value(), 'y6': g.y6.value(), 'd6': g.d6.value(), 'd7': g.d7.value()}
    for k in ('O2', 'O3', 'O4', 'O5'):
        v['C' + k] = P[k] - C
    for a, b in (('P2', 'P3'), ('P5', 'P7'), ('P3', 'P4'), ('P7', 'P8'), ('P9', 'P11')):
        v[a + b] = P[b] - P[a]
    return {k: np.asarray(x, float) for k, x in v.items()}, float(np.linalg.norm(P['P11'] - P['P9']))


def _triad(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(3, 3) orthonormal frame, columns e1 = a/|a|, e2 = b's part normal to a, e3 = e1 x e2."""
    e1 = a / np.linalg.norm(a)
    e2 = b - np.dot(b, e1) * e1
    e2 /= np.linalg.norm(e2)
    return np.column_stack([e1, e2, np.cross(e1, e2)])


def body_rotations(p: FingerParams, q: np.ndarray, R: np.ndarray) -> tuple[dict[str, np.ndarray], float]:
    """World rotation of each body of a finger at q relative to home, its base rotation R (3, 3)
    (possibly a reflection); and d0 (m)."""
    v0, _ = _vectors(p, home(p).q)
    v, d0 = _vectors(p, q)
    rot = {}
    for body, (a, b) in _FRAMES.items():
        E0 = _triad(R @ v0[a], R @ v0[b])
        E = _triad(R @ v[a], R @ v[b])
        rot[body] = E @ E0.T
    return rot, d0


def _hinge_angle(R_rel: np.ndarray, axis: np.ndarray) -> float:
    """rad, the angle of the rotation R_rel about the unit ``axis``."""
    w = 0.5 * np.array([R_rel[2, 1] - R_rel[1, 2], R_rel[0, 2] - R_rel[2, 0], R_rel[1, 0] - R_rel[0, 1]])
    return float(np.arctan2(np.dot(w, axis), 0.5 * (np.trace(R_rel) - 1.0)))


def set_configuration(model: mujoco.MjModel, data: mujoco.MjData, p: FingerParams, q: np.ndarray, *,
                      finger: int = 1, hand: HandLayout | None = None, prefix: str = '') -> float:
    """Set every joint of finger ``finger`` for q = (theta1, theta2, theta6, theta7) (rad, paper's
    convention); ``hand`` None: the finger alone in its frame F (:func:`finger_mjcf`). Runs
    mj_forward and returns the largest equality-constraint violation (m) of the model."""
    q = np.asarray(q, float)
    R = np.eye(3) if hand is None else hand.base(finger, p)[1]
    rot, d0 = body_rotations(p, q, R)
    pf = f'{prefix}finger_{finger}_'
    for body, parent, _, jname, jtype, _ in BODIES:
        j = model.joint(pf + jname)
        adr = int(j.qposadr[0])
        R_rel = (np.eye(3) if parent is None else rot[parent]).T @ rot[body]
        if jtype == 'ball':
            quat = np.zeros(4)
            mujoco.mju_mat2Quat(quat, R_rel.ravel())
            data.qpos[adr:adr + 4] = quat
        elif jtype == 'slide':
            data.qpos[adr] = d0
        elif jname in THETA_JOINTS:                        # the paper's angle itself, not mod 2 pi
            data.qpos[adr] = q[THETA_JOINTS.index(jname)]
        else:
            data.qpos[adr] = model.qpos0[adr] + _hinge_angle(R_rel, np.asarray(model.jnt_axis[j.id], float))
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    return equality_violation(model, data)


def equality_rows(data: mujoco.MjData) -> np.ndarray:
    """Indices of the equality-constraint rows of data.efc_* (after mj_forward)."""
    return np.flatnonzero(np.asarray(data.efc_type)[:data.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY)


def equality_violation(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    """m, the largest |efc_pos| of the equality constraints (connects: point distances)."""
    rows = equality_rows(data)
    return float(np.max(np.abs(data.efc_pos[rows]))) if len(rows) else 0.0


def equality_jacobian(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """(n_eq_rows, nv): MuJoCo's Jacobian of the equality constraints (dense)."""
    rows = equality_rows(data)
    J = np.zeros((data.nefc, model.nv))
    if mujoco.mj_isSparse(model):
        mujoco.mju_sparse2dense(J, data.efc_J, data.efc_J_rownnz, data.efc_J_rowadr, data.efc_J_colind)
    else:
        J = np.asarray(data.efc_J[:data.nefc * model.nv]).reshape(data.nefc, model.nv)
    return J[rows]


def close_loops(model: mujoco.MjModel, data: mujoco.MjData, fixed_dofs: np.ndarray, tol: float = 1e-13,
                iters: int = 50) -> float:
    """Gauss-Newton on the equality constraints with the dofs ``fixed_dofs`` held (e.g. the theta
    joints): the least change of the other joints that closes every loop. Returns the violation (m)."""
    free = np.setdiff1d(np.arange(model.nv), fixed_dofs)
    for _ in range(iters):
        mujoco.mj_forward(model, data)
        rows = equality_rows(data)
        r = np.asarray(data.efc_pos[rows])
        if np.max(np.abs(r)) < tol:
            break
        Jf = equality_jacobian(model, data)[:, free]
        dv = np.zeros(model.nv)
        dv[free] = -np.linalg.lstsq(Jf, r, rcond=1e-10)[0]
        mujoco.mj_integratePos(model, data.qpos, dv, 1.0)
    mujoco.mj_forward(model, data)
    return equality_violation(model, data)

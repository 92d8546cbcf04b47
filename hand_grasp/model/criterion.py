"""J, T and the stability criterion f = J^-T T^T t >= 0 (the paper's Eq. f, settled by virtual power).

Conventions (docs/model.md, "Criterion"):

* J[i, j] = n_i . dS_i/dq_j (m): the torque on joint j per newton of contact force f_i (Eq. JJ);
  the joint torques of the contact forces are tau = J^T f.
* T (Eq. "Evaluation of matrix T") maps joint velocities to the actuator velocity and the
  three passive joints: T = [[g], [0,1,0,0], [0,0,1,0], [0,0,0,1]] with
  g = -s dd0/dq (unitless for theta1's m/rad: m per rad), s = +1 for a pulling actuator.
  f10 > 0 closes the finger: the sign s is chosen so that g_theta1 > 0 at home.
* Virtual power: t . (T qdot) = f . (J qdot) for every qdot, so T^T t = J^T f and
  **f = J^-T T^T t** with t = [f10, 0, 0, 0]. The printed f = J^-T T^-T t is the same only when
  T is defined as the inverse map (torque ratios); with this T it violates virtual power
  (test_model_invariants.py::test_virtual_power_rejects_printed_inverse).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .geometry import FingerGeometry, _geometry, layout
from .params import FingerParams
from .reasons import Reason

COND_MAX = 1e6       # cond_1(J) or cond_1(T) above this: reported SINGULAR_J / SINGULAR_T
CHUNK = 4096         # configurations per vectorized block: cache-sized (2x faster than 65536), bounds memory


@dataclass
class Criterion:
    """Contact forces and their validity, for configurations of shape S."""

    f: np.ndarray        # N, shape S + (4,): f1..f4 (NaN where not valid; see reason)
    J: np.ndarray        # m, shape S + (4, 4)
    T: np.ndarray        # shape S + (4, 4) (row 0 in m/rad)
    valid: np.ndarray    # bool, shape S
    reason: np.ndarray   # uint16 Reason bit mask, shape S
    cond_J: np.ndarray   # 1-norm condition number of J, shape S
    d0: np.ndarray       # m, actuator length, shape S

    @property
    def stable(self) -> np.ndarray:
        """bool, shape S: valid and every f_i >= 0."""
        with np.errstate(invalid='ignore'):
            return self.valid & np.all(self.f >= 0.0, axis=-1)

    @property
    def margin(self) -> np.ndarray:
        """N, shape S: min_i f_i (NaN where not valid)."""
        return np.min(self.f, axis=-1)


def jacobian_J(g: FingerGeometry) -> np.ndarray:
    """J[..., i, j] = n_i . dS_i/dq_j (m), shape (..., 4, 4)."""
    rows = [np.einsum('...k,...kj->...j', n.value(), S.jac()) for S, n in zip(g.S, g.n)]
    return np.stack(rows, axis=-2)


def transmission_T(g: FingerGeometry, actuator_sign: float) -> np.ndarray:
    """T (..., 4, 4): row 0 = -s dd0/dq, rows 1..3 select theta2, theta6, theta7."""
    grad = -actuator_sign * g.d0.d
    T = np.zeros(grad.shape[:-1] + (4, 4))
    T[..., 0, :] = grad
    T[..., 1, 1] = T[..., 2, 2] = T[..., 3, 3] = 1.0
    return T


def _inv_block(J: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inverse of J = [[A, 0], [B, D]] (A 2x2, D lower triangular) and its determinant, vectorized.

    J's zero block is structural: S1, S2 do not depend on theta6, theta7 and S3 not on theta7.
    """
    a, b, c, d = J[..., 0, 0], J[..., 0, 1], J[..., 1, 0], J[..., 1, 1]
    detA = a * d - b * c
    j33, j43, j44 = J[..., 2, 2], J[..., 3, 2], J[..., 3, 3]
    det = detA * j33 * j44
    with np.errstate(divide='ignore', invalid='ignore'):
        Ai = np.stack([np.stack([d, -b], -1), np.stack([-c, a], -1)], -2) / detA[..., None, None]
        Di = np.stack([np.stack([1 / j33, np.zeros_like(j33)], -1),
                       np.stack([-j43 / (j33 * j44), 1 / j44], -1)], -2)
        Bm = J[..., 2:, :2]
        lower = -Di @ Bm @ Ai
    inv = np.zeros_like(J)
    inv[..., :2, :2] = Ai
    inv[..., 2:, :2] = lower
    inv[..., 2:, 2:] = Di
    return inv, det


def _norm1(M: np.ndarray) -> np.ndarray:
    return np.max(np.sum(np.abs(M), axis=-2), axis=-1)


def _evaluate(p: FingerParams, q: np.ndarray, f10: np.ndarray) -> Criterion:
    lay = layout(p)
    finite = np.all(np.isfinite(q), axis=-1)
    q_safe = np.where(finite[..., None], q, 0.0)
    g = _geometry(p, lay, q_safe)
    J = jacobian_J(g)
    T = transmission_T(g, lay.actuator_sign)
    reason = g.reason.copy()
    reason |= np.where(~finite, Reason.NOT_FINITE, 0).astype(np.uint16)
    Jinv, det = _inv_block(J)
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
        cond_J = _norm1(J) * _norm1(Jinv)
        t00 = T[..., 0, 0]
        # T^-1 has entries -g_j / g_0: its 1-norm condition number in closed form.
        cond_T = _norm1(T) * np.maximum(1.0, (1.0 + np.sum(np.abs(T[..., 0, 1:]), -1)) / np.abs(t00))
    reason |= np.where(~(np.isfinite(cond_J) & (cond_J < COND_MAX)), Reason.SINGULAR_J, 0).astype(np.uint16)
    reason |= np.where(~(np.isfinite(cond_T) & (cond_T < COND_MAX)), Reason.SINGULAR_T, 0).astype(np.uint16)
    tau = T[..., 0, :] * f10[..., None]              # T^T t with t = [f10, 0, 0, 0]
    f = np.einsum('...ji,...j->...i', Jinv, tau)     # J^-T tau
    valid = reason == 0
    f = np.where(valid[..., None], f, np.nan)
    return Criterion(f=f, J=J, T=T, valid=valid, reason=reason, cond_J=cond_J,
                     d0=np.where(valid, g.d0.v, np.nan))


def evaluate(p: FingerParams, q: np.ndarray, f10: float | np.ndarray | None = None) -> Criterion:
    """The criterion at configurations ``q`` (..., 4) rad for actuator force ``f10`` (N, broadcastable).

    ``f10`` defaults to the parameters' nominal force. Large inputs are evaluated in blocks of
    :data:`CHUNK` configurations so that peak memory stays bounded.
    """
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] != (4,):
        raise ValueError(f'q must have shape (..., 4), got {q.shape}')
    f10a = np.asarray(p.f10 if f10 is None else f10, dtype=float)
    shape = np.broadcast_shapes(q.shape[:-1], f10a.shape)
    qf = np.broadcast_to(q, shape + (4,)).reshape(-1, 4)
    ff = np.broadcast_to(f10a, shape).reshape(-1)
    # range(0, max(n, 1)) gives one (empty) block for n == 0, so the shapes below stay defined
    parts = [_evaluate(p, qf[i:i + CHUNK], ff[i:i + CHUNK]) for i in range(0, max(len(qf), 1), CHUNK)]

    def cat(name: str, tail: tuple[int, ...]) -> np.ndarray:
        return np.concatenate([getattr(c, name) for c in parts]).reshape(shape + tail)

    return Criterion(f=cat('f', (4,)), J=cat('J', (4, 4)), T=cat('T', (4, 4)), valid=cat('valid', ()),
                     reason=cat('reason', ()), cond_J=cat('cond_J', ()), d0=cat('d0', ()))


def f_printed_inverse(J: np.ndarray, T: np.ndarray, f10: float) -> np.ndarray:
    """The paper's printed form f = J^-T T^-T t with this T, kept to show that it fails virtual power."""
    t = np.zeros(T.shape[:-1])
    t[..., 0] = f10
    TinvT = np.swapaxes(np.linalg.inv(T), -1, -2)
    JinvT = np.swapaxes(np.linalg.inv(J), -1, -2)
    return np.einsum('...ij,...jk,...k->...i', JinvT, TinvT, t)

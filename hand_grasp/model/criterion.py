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

from . import kernel
from .geometry import FingerGeometry, block, layout
from .kernel import Ang
from .links import jacobian_at, links_from_points
from .params import FingerParams
from .reasons import Reason

COND_MAX = 1e6       # cond_1(J) or cond_1(T) above this: reported SINGULAR_J / SINGULAR_T


@dataclass
class Criterion:
    """Contact forces and their validity, for configurations of shape S."""

    f: np.ndarray        # N, shape S + (4,): f1..f4 (NaN where not valid; see reason)
    J: np.ndarray        # m, shape S + (4, 4)
    g: np.ndarray        # m/rad, shape S + (4,): row 0 of T, -s dd0/dq (the actuator's joint torques per N)
    valid: np.ndarray    # bool, shape S
    reason: np.ndarray   # uint16 Reason bit mask, shape S
    cond_J: np.ndarray   # 1-norm condition number of J, shape S
    d0: np.ndarray       # m, actuator length, shape S

    @property
    def T(self) -> np.ndarray:
        """shape S + (4, 4): [[g], [0,1,0,0], [0,0,1,0], [0,0,0,1]] (built on demand)."""
        return transmission_from_row(self.g)

    @property
    def stable(self) -> np.ndarray:
        """bool, shape S: valid and every f_i >= 0."""
        with np.errstate(invalid='ignore'):
            return self.valid & np.all(self.f >= 0.0, axis=-1)

    @property
    def stable_fraction(self) -> float:
        """Fraction of the valid configurations where all f_i >= 0 (0 when none is valid)."""
        n_valid = int(self.valid.sum())
        return float(self.stable.sum()) / n_valid if n_valid else 0.0

    @property
    def margin(self) -> np.ndarray:
        """N, shape S: min_i f_i (NaN where not valid)."""
        return np.min(self.f, axis=-1)


def jacobian_J(g: FingerGeometry) -> np.ndarray:
    """J[..., i, j] = n_i . dS_i/dq_j (m), shape (..., 4, 4)."""
    rows = [np.einsum('...k,...kj->...j', n.value(), S.jac()) for S, n in zip(g.S, g.n)]
    return np.stack(rows, axis=-2)


def transmission_from_row(g: np.ndarray) -> np.ndarray:
    """T (..., 4, 4) from its actuator row g (..., 4) (Eq. "Evaluation of matrix T"): rows 1..3
    select theta2, theta6, theta7."""
    T = np.zeros(g.shape[:-1] + (4, 4))
    T[..., 0, :] = g
    T[..., 1, 1] = T[..., 2, 2] = T[..., 3, 3] = 1.0
    return T


def transmission_T(g: FingerGeometry, actuator_sign: float) -> np.ndarray:
    """T (..., 4, 4) of a FingerGeometry: row 0 = -s dd0/dq."""
    return transmission_from_row(-actuator_sign * g.d0.d)


def _evaluate(p: FingerParams, q: np.ndarray, f10: np.ndarray, k: np.ndarray | None = None) -> Criterion:
    """q (N, 4), f10 (N,); k (N, 4): contact locations along the links, None for the parameters' k_i."""
    lay = layout(p)
    finite = np.all(np.isfinite(q), axis=-1)
    if k is not None:
        finite &= np.all(np.isfinite(k), axis=-1)
    q_safe = np.where(finite[..., None], q, 0.0)
    with np.errstate(invalid='ignore'):
        bad_f10 = ~(np.isfinite(f10) & (f10 >= 0.0))
    pts, ang, jt, reason = kernel.run(block(p), q_safe, full=k is not None)
    reason |= np.where(~finite, Reason.NOT_FINITE, 0).astype(np.uint16)
    reason |= np.where(bad_f10, Reason.BAD_F10, 0).astype(np.uint16)
    if k is not None:
        jt[:, :, 1:] = jacobian_at(links_from_points(p, pts), np.where(finite[:, None], k, 0.0))
    f = np.zeros((len(q), 4))
    cond_J = np.zeros(len(q))
    kernel.criterion(jt, ang, np.ascontiguousarray(np.where(bad_f10, 0.0, f10), dtype=float), lay.actuator_sign,
                     COND_MAX, f, cond_J, reason)
    valid = reason == 0
    return Criterion(f=f, J=jt[:, :, 1:], g=-lay.actuator_sign * ang[:, Ang.d0, 1:], valid=valid, reason=reason,
                     cond_J=cond_J, d0=np.where(valid, ang[:, Ang.d0, 0], np.nan))


def evaluate(p: FingerParams, q: np.ndarray, f10: float | np.ndarray | None = None) -> Criterion:
    """The criterion at configurations ``q`` (..., 4) rad for actuator force ``f10`` (N, broadcastable).

    ``f10`` defaults to the parameters' nominal force. One compiled pass (kernel.forces) computes
    each configuration's J, T and f with nothing stored between, so the memory is that of the
    results (about 210 bytes per configuration).
    """
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] != (4,):
        raise ValueError(f'q must have shape (..., 4), got {q.shape}')
    f10a = np.asarray(p.f10 if f10 is None else f10, dtype=float)
    shape = np.broadcast_shapes(q.shape[:-1], f10a.shape)
    qf = _writable(np.broadcast_to(q, shape + (4,)).reshape(-1, 4))
    ff = _writable(np.broadcast_to(f10a, shape).reshape(-1))
    f, J, g, d0, cond_J, reason = kernel.run_forces(block(p), qf, ff, layout(p).actuator_sign, COND_MAX)
    return Criterion(f=f.reshape(shape + (4,)), J=J.reshape(shape + (4, 4)), g=g.reshape(shape + (4,)),
                     valid=(reason == 0).reshape(shape), reason=reason.reshape(shape), cond_J=cond_J.reshape(shape),
                     d0=d0.reshape(shape))


def evaluate_at(p: FingerParams, q: np.ndarray, k: np.ndarray, f10: float | np.ndarray | None = None) -> Criterion:
    """The criterion with the contacts at k (N, 4) m along their links (e.g. measured), q (N, 4) rad.

    With k = (k1, k2, k3, k4) of the parameters it equals :func:`evaluate`.
    """
    q = np.atleast_2d(np.asarray(q, dtype=float))
    k = np.broadcast_to(np.asarray(k, dtype=float), q.shape)
    f10a = np.broadcast_to(np.asarray(p.f10 if f10 is None else f10, dtype=float), q.shape[:1])
    return _evaluate(p, q, f10a, k)


#: the joints each contact prefers to hold, in order (J is lower block-triangular, Eq. JJ). S3 and S4
#: push in the closing plane: about theta2 they have a lever arm only while the plane is turned (none
#: at neutral), so they never hold theta2; its spring or stop does when S1, S2 are open
_PREFERRED = ((0, 1), (0, 1), (2, 0), (3, 2, 0))
_PREFERRED_TABLE = np.array([list(p) + [-1] * (3 - len(p)) for p in _PREFERRED], dtype=np.int64)   # kernel's


def _writable(a: np.ndarray) -> np.ndarray:
    """``a`` C-contiguous and writeable (a read-only view, e.g. np.broadcast_to's, copied): numba
    compiles a function once per array type, and read-only is a type of its own (a fresh clone's
    suite compiled closed_contacts, _hold and forces_blocks twice over for it)."""
    return np.require(a, requirements=('C', 'W'))


def held_joints(closed: np.ndarray, free: np.ndarray | None = None) -> np.ndarray:
    """int (..., 4): for each contact, the joint it balances (-1: open, or no free joint left for it).

    Contacts in the order S1..S4 take the first joint of their preference that is free (not on a stop)
    and not taken yet: S1 theta1 then theta2, S2 the same, S3 theta6 then theta1, S4 theta7 then
    theta6, theta1 (never theta2: see _PREFERRED). So S1 and S2 together hold theta1 and theta2;
    alone, one holds theta1; S3 and S4 hold their own joints; a joint on its stop is held by the stop.
    """
    closed = np.asarray(closed, bool)
    free = np.ones(closed.shape, bool) if free is None else np.broadcast_to(np.asarray(free, bool), closed.shape)
    out = np.empty(closed.shape, dtype=np.int64)
    kernel.held_joints(_writable(closed.reshape(-1, 4)), _writable(free.reshape(-1, 4)), _PREFERRED_TABLE,
                       out.reshape(-1, 4))
    return out


def evaluate_closed(p: FingerParams, q: np.ndarray, closed: np.ndarray, f10: float | np.ndarray | None = None,
                    k: np.ndarray | None = None, tau: np.ndarray | None = None,
                    free: np.ndarray | None = None) -> Criterion:
    """The criterion on the closed contacts only: J_c^T f_c = f10 g + tau on the joints they hold.

    q (N, 4) rad; closed (N, 4) bool; k (N, 4) m contact locations (None: the parameters' k_i); tau
    (N, 4) N m: other joint torques to balance (the return springs, -K (q - q_free)), None for none
    (the paper neglects the springs); free (N, 4) bool: the joints not on a stop (None: all). A finger
    resting on fewer than four contacts holds its other joints by springs or stops: each closed contact
    balances the joint :func:`held_joints` gives it (kernel.closed_contacts, LU with partial pivoting per
    configuration). f of an open contact is 0. With all four closed,
    every joint free and tau None this is :func:`evaluate`; with no contact closed, f = 0 (valid). A
    closed contact left without a free joint (its load taken by stops) sets STOP_LOADED.
    """
    q = np.atleast_2d(np.asarray(q, dtype=float))
    closed = np.broadcast_to(np.asarray(closed, bool), q.shape)
    f10a = np.broadcast_to(np.asarray(p.f10 if f10 is None else f10, dtype=float), q.shape[:1])
    kk = np.broadcast_to(np.array([p.k1, p.k2, p.k3, p.k4]) if k is None else np.asarray(k, float), q.shape)
    c = _evaluate(p, q, f10a, np.ascontiguousarray(kk))
    rhs = f10a[:, None] * c.g + (0.0 if tau is None else np.broadcast_to(np.asarray(tau, float), q.shape))
    free_a = np.ones(q.shape, bool) if free is None else np.broadcast_to(np.asarray(free, bool), q.shape)
    f = np.zeros(q.shape)
    cond = np.ones(len(q))
    held = np.empty(q.shape, dtype=np.int64)
    reason = c.reason & ~np.uint16(Reason.SINGULAR_J)           # J_c, not J, must be regular
    kernel.closed_contacts(np.ascontiguousarray(c.J), np.ascontiguousarray(rhs, dtype=float),
                           _writable(closed), _writable(free_a), _PREFERRED_TABLE, COND_MAX, f,
                           cond, held, reason)
    valid = reason == 0
    f[~valid] = np.nan
    return Criterion(f=f, J=c.J, g=c.g, valid=valid, reason=reason, cond_J=cond, d0=c.d0)


def f_printed_inverse(J: np.ndarray, T: np.ndarray, f10: float) -> np.ndarray:
    """The paper's printed form f = J^-T T^-T t with this T, kept to show that it fails virtual power."""
    t = np.zeros(T.shape[:-1])
    t[..., 0] = f10
    TinvT = np.swapaxes(np.linalg.inv(T), -1, -2)
    JinvT = np.swapaxes(np.linalg.inv(J), -1, -2)
    return np.einsum('...ij,...jk,...k->...i', JinvT, TinvT, t)

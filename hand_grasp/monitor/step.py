"""The monitor's per-joint-state work as one compiled call (issue 22): q, f10, the closed contacts and
their measured positions in; f, the reason bits, the status case, margin and low forces of the three
fingers out.

It calls the model's own compiled functions (kernel.forces, kernel.finger, kernel.criterion,
kernel.closed_contacts) and does in numba, in the same order of operations, what
criterion.evaluate_closed, links.locate / jacobian_at and Monitor's verdict did in numpy and Python,
so that every number is the same to the bit (test_monitor_fast.py compares the two paths).
No rclpy, no Python objects: the strings are built by monitor/core.py from what this returns.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from hand_grasp.model import kernel as K
from hand_grasp.model.dualmath import CACHE, njit
from hand_grasp.model.kernel import Block, Pt

# the branch of the verdict a finger took (monitor/core.py turns it into status, level and message)
C_NO_DATA, C_OUT_OF_RANGE, C_STOP_LOADED, C_INVALID = 0, 1, 2, 3
C_RELEASED, C_CLOSING_FREE, C_NO_CONTACT, C_CLOSING_ON, C_LOW, C_STABLE = 4, 5, 6, 7, 8, 9
# contact knowledge of a call: none (the paper's criterion on all four), closed at nominal k, at measured k
M_NONE, M_NOMINAL, M_MEASURED = 0, 1, 2
# grasp mode codes
G_UNKNOWN, G_NEUTRAL, G_CYLINDRICAL, G_SPHERICAL = 0, 1, 2, 3

_BASE = (int(Pt.O2), int(Pt.O5), int(Pt.O6), int(Pt.O7))
_N = (int(Pt.n1), int(Pt.n2), int(Pt.n3), int(Pt.n4))
_O3, _O4, _D6, _D7 = int(Pt.O3), int(Pt.O4), int(Pt.d6), int(Pt.d7)
_D0 = int(K.Ang.d0)
_N_PT, _N_ANG = len(Pt), len(K.Ang)


class Setup(NamedTuple):
    """What a Monitor fixes once (SI): the kernel's block and the hand, limits, springs."""

    b: Block
    G: np.ndarray           # m, (3, 3): the fingers' base points in the hand frame
    R: np.ndarray           # (3, 3, 3): the fingers' frames (columns) in the hand frame
    k_nominal: np.ndarray   # m, (4,): k1..k4
    length: np.ndarray      # m, (4,): the contact links' lengths (links.lengths)
    limits: np.ndarray      # rad, (4, 2): joint_limits
    free_lo: np.ndarray     # rad, (4,): limits[:, 0] + stop_tolerance
    free_hi: np.ndarray     # rad, (4,): limits[:, 1] - stop_tolerance
    springs: bool           # the return springs in the criterion
    neg_k: np.ndarray       # N m/rad, (4,): -K
    q_free: np.ndarray      # rad, (4,): home + spring_rest_offset
    actuator_sign: float
    cond_max: float
    preferred: np.ndarray   # int64 (4, 3): criterion._PREFERRED_TABLE
    theta2_home: float      # rad
    theta2_signs: np.ndarray  # (3,): hand.THETA2_SIGNS


class StepIO(NamedTuple):
    """One call's buffers, (3, ...) per finger, allocated once by the Monitor and filled in place."""

    q: np.ndarray           # in, rad (3, 4) (home where unusable)
    f10: np.ndarray         # in, N (3,)
    usable: np.ndarray      # in, bool (3,)
    qdot: np.ndarray        # in, rad/s (3, 4)
    has_qdot: np.ndarray    # in, bool (3,)
    closed: np.ndarray      # in, bool (3, 4): the closed contacts (all True without contact_forces)
    positions: np.ndarray   # in, m (3, 4, 3): measured contact points, hand frame
    was_warn: np.ndarray    # in, bool (3,): the finger's reported level is WARN
    judge: np.ndarray       # in, (4,): warn_margin N, hysteresis N, rest_speed rad/s, mode_threshold rad
    f: np.ndarray           # out, N (3, 4) (NaN where a reason is set)
    reason: np.ndarray      # out, uint16 (3,)
    oor: np.ndarray         # out, bool (3, 4): angle outside its limits
    free: np.ndarray        # out, bool (3, 4): joints off their stops (all True without contacts)
    case: np.ndarray        # out, int64 (3,): C_*
    margin: np.ndarray      # out, N (3,)
    stable: np.ndarray      # out, bool (3,)
    low: np.ndarray         # out, bool (3, 4): the considered f_i below threshold
    threshold: np.ndarray   # out, N (3,)
    mode: np.ndarray        # out, int64 (1,): G_*


def new_io(n: int = 3) -> StepIO:
    """Zeroed buffers for n fingers."""
    return StepIO(np.zeros((n, 4)), np.zeros(n), np.zeros(n, bool), np.zeros((n, 4)), np.zeros(n, bool),
                  np.ones((n, 4), bool), np.zeros((n, 4, 3)), np.zeros(n, bool), np.zeros(4), np.zeros((n, 4)),
                  np.zeros(n, np.uint16), np.zeros((n, 4), bool), np.ones((n, 4), bool), np.zeros(n, np.int64),
                  np.zeros(n), np.zeros(n, bool), np.zeros((n, 4), bool), np.zeros(n), np.zeros(1, np.int64))


@njit(cache=CACHE)
def _paper(s, io):
    """Without contacts: kernel.forces at q, f10 (criterion.evaluate)."""
    n = io.q.shape[0]
    J, g = np.empty((n, 4, 4)), np.empty((n, 4))
    d0, cond_j = np.empty(n), np.empty(n)
    K.forces(s.b, io.q, io.f10, s.actuator_sign, s.cond_max, io.f, J, g, d0, cond_j, io.reason)


@njit(cache=CACHE)
def _locations(s, io, pts, mode, k):
    """k (n, 4) m: the measured points projected on their links at q (links.locate), nominal where open
    or with mode M_NOMINAL."""
    for i in range(io.q.shape[0]):
        for c in range(4):
            k[i, c] = s.k_nominal[c]
            if mode != M_MEASURED or not io.closed[i, c]:
                continue
            pb = _BASE[c]
            acc = 0.0
            for a in range(3):
                loc = 0.0                                   # R^T (p - G), then minus the link's base
                for j in range(3):
                    loc += s.R[i, j, a] * (io.positions[i, c, j] - s.G[i, j])
                if c == 0:
                    d = (pts[i, _O3, a, 0] - pts[i, pb, a, 0]) / s.length[0]
                elif c == 1:
                    d = (pts[i, _O4, a, 0] - pts[i, pb, a, 0]) / s.length[1]
                else:
                    d = pts[i, _D6 if c == 2 else _D7, a, 0]
                acc += (loc - pts[i, pb, a, 0]) * d
            k[i, c] = min(max(acc, 0.0), s.length[c])


@njit(cache=CACHE)
def _jacobian(s, pts, k, jt):
    """jt[:, :, 1:] = J with the contacts at k (links.jacobian_at)."""
    for i in range(k.shape[0]):
        for c in range(4):
            pb, pn = _BASE[c], _N[c]
            for j in range(1, 5):
                acc = 0.0
                for a in range(3):
                    if c == 0:
                        d = (pts[i, _O3, a, j] - pts[i, pb, a, j]) / s.length[0]
                    elif c == 1:
                        d = (pts[i, _O4, a, j] - pts[i, pb, a, j]) / s.length[1]
                    else:
                        d = pts[i, _D6 if c == 2 else _D7, a, j]
                    acc += pts[i, pn, a, 0] * (pts[i, pb, a, j] + k[i, c] * d)
                jt[i, c, j] = acc


@njit(cache=CACHE)
def _closed(s, io, mode):
    """With contacts: criterion.evaluate_closed at the located k, with the springs when configured."""
    n = io.q.shape[0]
    pts, ang = np.zeros((n, _N_PT, 3, 5)), np.zeros((n, _N_ANG, 5))
    jt, reason = np.zeros((n, 4, 5)), np.zeros(n, np.uint16)
    K.finger(s.b, io.q, K.OUT_LINKS, pts, ang, jt, reason)
    k = np.empty((n, 4))
    _locations(s, io, pts, mode, k)
    _jacobian(s, pts, k, jt)
    f10 = np.empty(n)
    for i in range(n):
        bad = not (math.isfinite(io.f10[i]) and io.f10[i] >= 0.0)
        f10[i] = 0.0 if bad else io.f10[i]
        if bad:
            reason[i] |= K.BAD_F10
    fc, cond = np.zeros((n, 4)), np.zeros(n)
    K.criterion(jt, ang, f10, s.actuator_sign, s.cond_max, fc, cond, reason)
    J, rhs = np.empty((n, 4, 4)), np.empty((n, 4))
    for i in range(n):
        reason[i] &= ~np.uint16(K.SINGULAR_J)
        for j in range(4):
            g = -s.actuator_sign * ang[i, _D0, 1 + j]
            tau = s.neg_k[j] * (io.q[i, j] - s.q_free[j]) if s.springs else 0.0
            rhs[i, j] = io.f10[i] * g + tau
            io.free[i, j] = (io.q[i, j] > s.free_lo[j]) & (io.q[i, j] < s.free_hi[j])
            for c in range(4):
                J[i, c, j] = jt[i, c, 1 + j]
    held = np.empty((n, 4), np.int64)
    K.closed_contacts(J, rhs, io.closed, io.free, s.preferred, s.cond_max, io.f, cond, held, reason)
    for i in range(n):
        io.reason[i] = reason[i]
        if reason[i] != 0:
            for c in range(4):
                io.f[i, c] = math.nan


@njit(cache=CACHE)
def _judge(io, i, known):
    """Finger i's branch of the verdict (Monitor's), its margin, stability and low forces."""
    io.margin[i], io.stable[i] = 0.0, False
    io.threshold[i] = io.judge[0] + (io.judge[1] if io.was_warn[i] else 0.0)
    for c in range(4):
        io.low[i, c] = False
    moving = False
    if io.has_qdot[i]:
        top = 0.0
        for j in range(4):
            top = max(top, abs(io.qdot[i, j]))
        moving = top > io.judge[2]
    n_closed = 0
    for c in range(4):
        n_closed += io.closed[i, c]
    if n_closed == 0:
        if io.f10[i] <= 0.0:
            io.stable[i] = True
            return C_RELEASED
        return C_CLOSING_FREE if moving else C_NO_CONTACT
    margin, stable, any_low = math.inf, True, False
    for c in range(4):
        if io.closed[i, c]:
            v = io.f[i, c]
            margin = margin if margin < v else v     # numpy's minimum: the later of equal values (-0, 0)
            stable = stable and v >= 0.0
            io.low[i, c] = v < io.threshold[i]
            any_low = any_low or io.low[i, c]
    io.margin[i], io.stable[i] = margin, stable
    if known and moving and n_closed < 4:
        return C_CLOSING_ON
    return C_LOW if any_low else C_STABLE


@njit(cache=CACHE)
def _grasp_mode(s, io):
    """G_* from theta2 of fingers 2 and 3 (Monitor.grasp_mode)."""
    if not (io.usable[1] and io.usable[2]):
        return G_UNKNOWN
    thr = io.judge[3]
    d1 = (io.q[1, 1] - s.theta2_home) * s.theta2_signs[1]
    d2 = (io.q[2, 1] - s.theta2_home) * s.theta2_signs[2]
    if abs(d1) < thr and abs(d2) < thr:
        return G_NEUTRAL
    if d1 >= thr and d2 >= thr:
        return G_CYLINDRICAL
    if d1 <= -thr and d2 <= -thr:
        return G_SPHERICAL
    return G_UNKNOWN


@njit(cache=CACHE)
def step(s, io, mode):
    """The whole evaluation of one joint state: io's outputs from its inputs (see :class:`StepIO`).

    mode: M_NONE (io.closed must be all True), M_NOMINAL or M_MEASURED (io.positions used).
    """
    if mode == M_NONE:
        _paper(s, io)
        for i in range(io.q.shape[0]):
            for j in range(4):
                io.free[i, j] = True
    else:
        _closed(s, io, mode)
    for i in range(io.q.shape[0]):
        out = False
        for j in range(4):
            io.oor[i, j] = (io.q[i, j] < s.limits[j, 0]) | (io.q[i, j] > s.limits[j, 1])
            out = out or io.oor[i, j]
        code = io.reason[i]
        if not io.usable[i]:
            io.case[i] = C_NO_DATA
        elif out:
            io.case[i] = C_OUT_OF_RANGE
        elif code == K.STOP_LOADED:
            io.case[i] = C_STOP_LOADED
        elif code != 0:
            io.case[i] = C_INVALID
        else:
            io.case[i] = _judge(io, i, mode != M_NONE)
    io.mode[0] = _grasp_mode(s, io)

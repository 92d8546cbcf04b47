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

from hand_grasp.hand import CLOSED_TOL
from hand_grasp.model import kernel as K
from hand_grasp.model.dualmath import CACHE, njit
from hand_grasp.model.kernel import Block, Pt

# the branch of the verdict a finger took (monitor/core.py turns it into status, level and message)
C_NO_DATA, C_OUT_OF_RANGE, C_STOP_LOADED, C_INVALID = 0, 1, 2, 3
C_RELEASED, C_CLOSING_FREE, C_NO_CONTACT, C_CLOSING_ON, C_LOW, C_STABLE, C_OPEN_HELD = 4, 5, 6, 7, 8, 9, 10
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
    """What a Monitor fixes once (SI): the kernel's block and the hand, limits, springs (views of
    :func:`pack_setup`'s arrays)."""

    b: Block
    G: np.ndarray           # m, (3, 3): the fingers' base points in the hand frame
    R: np.ndarray           # (3, 3, 3): the fingers' frames (columns) in the hand frame
    k_nominal: np.ndarray   # m, (4,): k1..k4
    length: np.ndarray      # m, (4,): the contact links' lengths (links.lengths)
    lim_lo: np.ndarray      # rad, (4,): joint_limits[:, 0]
    lim_hi: np.ndarray      # rad, (4,): joint_limits[:, 1]
    free_lo: np.ndarray     # rad, (4,): lim_lo + stop_tolerance
    free_hi: np.ndarray     # rad, (4,): lim_hi - stop_tolerance
    neg_k: np.ndarray       # N m/rad, (4,): -K of the return springs
    q_free: np.ndarray      # rad, (4,): home + spring_rest_offset
    judge: np.ndarray       # (4,), set per call: warn_margin N, hysteresis N, rest_speed rad/s, mode_threshold rad
    springs: float          # 1.0: the return springs in the criterion
    actuator_sign: float
    cond_max: float
    theta2_home: float      # rad
    theta2_signs: np.ndarray  # (3,): hand.THETA2_SIGNS
    preferred: np.ndarray   # int64 (4, 3): criterion._PREFERRED_TABLE


class StepIO(NamedTuple):
    """One call's buffers, (3, ...) per finger: views of :func:`new_buffers`' arrays, filled in place."""

    q: np.ndarray           # in, rad (3, 4) (home where unusable)
    qdot: np.ndarray        # in, rad/s (3, 4)
    f10: np.ndarray         # in, N (3,)
    positions: np.ndarray   # in, m (3, 4, 3): measured contact points, hand frame
    closed: np.ndarray      # in, bool (3, 4): the closed contacts (all True without contact_forces)
    usable: np.ndarray      # in, bool (3,)
    has_qdot: np.ndarray    # in, bool (3,)
    was_warn: np.ndarray    # in, bool (3,): the finger's reported level is WARN
    f: np.ndarray           # out, N (3, 4) (NaN where a reason is set)
    margin: np.ndarray      # out, N (3,)
    threshold: np.ndarray   # out, N (3,)
    oor: np.ndarray         # out, bool (3, 4): angle outside its limits
    free: np.ndarray        # out, bool (3, 4): joints off their stops (all True without contacts)
    low: np.ndarray         # out, bool (3, 4): the considered f_i below threshold
    stable: np.ndarray      # out, bool (3,)
    moving: np.ndarray      # out, bool (3,): velocities given and some |qdot| above rest_speed
    case: np.ndarray        # out, int64 (3,): C_*
    reason: np.ndarray      # out, int64 (3,): Reason bits
    mode: np.ndarray        # out, int64 (1,): G_*
    closed_bits: np.ndarray  # out, int64 (3,): sum of 2^c over the closed contacts c
    low_bits: np.ndarray    # out, int64 (3,): sum of 2^c over the low ones


# Few arrays cross into numba (each costs about 0.2 us of dispatch, a named tuple of them 13 us): the
# fields above are views of these, taken the same way in Python and in the compiled step.
def _setup_views(b, consts, geo, preferred):
    return Setup(b, geo[:, :, 3], geo[:, :, 0:3], consts[0], consts[1], consts[2], consts[3], consts[4], consts[5],
                 consts[6], consts[7], consts[8], consts[9, 0], consts[9, 1], consts[9, 2], consts[9, 3],
                 consts[10, 0:3], preferred)


def _io_views(fin, positions, bin_, fout, bout, iout):
    return StepIO(fin[:, 0:4], fin[:, 4:8], fin[:, 8], positions, bin_[:, 0:4], bin_[:, 4], bin_[:, 5], bin_[:, 6],
                  fout[:, 0:4], fout[:, 4], fout[:, 5], bout[:, 0:4], bout[:, 4:8], bout[:, 8:12], bout[:, 12],
                  bout[:, 13], iout[:, 0], iout[:, 1], iout[0:1, 2], iout[:, 3], iout[:, 4])


_setup_views_nb = njit(cache=CACHE)(_setup_views)
_io_views_nb = njit(cache=CACHE)(_io_views)


def pack_setup(b: Block, *, G: np.ndarray, R: np.ndarray, joint_rows: np.ndarray, scalars: tuple,
               theta2_signs: np.ndarray, preferred: np.ndarray) -> tuple:
    """The arrays :func:`step` takes: (b as floats, consts (11, 4), geo (3, 3, 4) = [R | G], preferred).

    joint_rows (8, 4): k_nominal, length, lim_lo, lim_hi, free_lo, free_hi, neg_k, q_free; scalars:
    (springs, actuator_sign, cond_max, theta2_home). The judge row (8) is set per call (:func:`views`)."""
    consts = np.zeros((11, 4))
    consts[0:8] = joint_rows
    consts[9] = scalars
    consts[10, 0:3] = theta2_signs
    geo = np.zeros((3, 3, 4))
    geo[:, :, 0:3], geo[:, :, 3] = R, G
    return (np.array(b, float), consts, geo, np.ascontiguousarray(preferred, np.int64))


def new_buffers(n: int = 3) -> tuple:
    """Zeroed buffers for n fingers: (fin, positions, bin, fout, bout, iout)."""
    return (np.zeros((n, 9)), np.zeros((n, 4, 3)), np.zeros((n, 7), bool), np.zeros((n, 6)),
            np.zeros((n, 14), bool), np.zeros((n, 5), np.int64))


def setup_views(setup: tuple) -> Setup:
    """The named views of :func:`pack_setup`'s arrays (as the step sees them)."""
    return _setup_views(Block(*setup[0]), *setup[1:])


def io_views(buffers: tuple) -> StepIO:
    """The named views of :func:`new_buffers`' arrays (as the step sees them)."""
    return _io_views(*buffers)


@njit(cache=CACHE)
def _block(v):
    """The kernel's Block from its floats."""
    return Block(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11], v[12], v[13], v[14],
                 v[15], v[16], v[17], v[18], v[19], v[20], v[21], v[22], v[23], v[24], v[25], v[26], v[27], v[28],
                 v[29], v[30], v[31], v[32], v[33])


@njit(cache=CACHE)
def _paper(s, io):
    """Without contacts: kernel.forces at q, f10 (criterion.evaluate)."""
    n = io.q.shape[0]
    J, g, f = np.empty((n, 4, 4)), np.empty((n, 4)), np.empty((n, 4))
    d0, cond_j, reason = np.empty(n), np.empty(n), np.empty(n, np.uint16)
    # contiguous copies: the kernel's signatures as criterion.evaluate calls it
    K.forces(s.b, io.q.copy(), io.f10.copy(), s.actuator_sign, s.cond_max, f, J, g, d0, cond_j, reason)
    io.f[:] = f
    io.reason[:] = reason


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
    K.finger(s.b, io.q.copy(), K.OUT_LINKS, pts, ang, jt, reason)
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
            tau = s.neg_k[j] * (io.q[i, j] - s.q_free[j]) if s.springs != 0.0 else 0.0
            rhs[i, j] = io.f10[i] * g + tau
            io.free[i, j] = (io.q[i, j] > s.free_lo[j]) & (io.q[i, j] < s.free_hi[j])
            for c in range(4):
                J[i, c, j] = jt[i, c, 1 + j]
    held, f = np.empty((n, 4), np.int64), np.empty((n, 4))
    K.closed_contacts(J, rhs, io.closed.copy(), io.free.copy(), s.preferred, s.cond_max, f, cond, held, reason)
    for i in range(n):
        io.reason[i] = reason[i]
        for c in range(4):
            io.f[i, c] = f[i, c] if reason[i] == 0 else math.nan


@njit(cache=CACHE)
def _at_open_posture(s, io, i):
    """Finger i within CLOSED_TOL of its open posture (the springs' free angles clipped to the stops)."""
    for j in range(4):
        if abs(io.q[i, j] - min(max(s.q_free[j], s.lim_lo[j]), s.lim_hi[j])) > CLOSED_TOL:
            return False
    return True


@njit(cache=CACHE)
def _judge(s, io, i, known):
    """Finger i's branch of the verdict (Monitor's), its margin, stability and low forces."""
    io.margin[i], io.stable[i] = 0.0, False
    io.threshold[i] = s.judge[0] + (s.judge[1] if io.was_warn[i] else 0.0)
    io.low_bits[i] = 0
    for c in range(4):
        io.low[i, c] = False
    moving = io.moving[i]
    n_closed = 0
    for c in range(4):
        n_closed += io.closed[i, c]
    if n_closed == 0:
        if io.f10[i] <= 0.0:
            io.stable[i] = True
            return C_RELEASED
        if moving:
            return C_CLOSING_FREE
        if _at_open_posture(s, io, i):
            io.stable[i] = True
            return C_OPEN_HELD
        return C_NO_CONTACT
    margin, stable, any_low = math.inf, True, False
    for c in range(4):
        if io.closed[i, c]:
            v = io.f[i, c]
            margin = margin if margin < v else v     # numpy's minimum: the later of equal values (-0, 0)
            stable = stable and v >= 0.0
            io.low[i, c] = v < io.threshold[i]
            any_low = any_low or io.low[i, c]
            io.low_bits[i] += io.low[i, c] << c
    io.margin[i], io.stable[i] = margin, stable
    if known and moving and n_closed < 4:
        return C_CLOSING_ON
    return C_LOW if any_low else C_STABLE


@njit(cache=CACHE)
def _moving(s, io, i):
    """Finger i moving: velocities given and some |qdot| above rest_speed (the reference path's test)."""
    if not io.has_qdot[i]:
        return False
    top = 0.0
    for j in range(4):
        v = abs(io.qdot[i, j])
        if v != v:                  # NaN: numpy's max is NaN, never above rest_speed
            return False
        top = max(top, v)
    return top > s.judge[2]


@njit(cache=CACHE)
def _grasp_mode(s, io):
    """G_* from theta2 of fingers 2 and 3 (Monitor.grasp_mode)."""
    if not (io.usable[1] and io.usable[2]):
        return G_UNKNOWN
    thr = s.judge[3]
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
def step(setup, io, mode):
    """The whole evaluation of one joint state: io's outputs from its inputs.

    setup: :func:`pack_setup`'s arrays; io: :func:`new_buffers`' arrays; mode: M_NONE (io.closed must be
    all True), M_NOMINAL or M_MEASURED (io.positions used).
    """
    b, consts, geo, preferred = setup
    fin, positions, bin_, fout, bout, iout = io
    _step(_setup_views_nb(_block(b), consts, geo, preferred), _io_views_nb(fin, positions, bin_, fout, bout, iout),
          mode)


@njit(cache=CACHE)
def _step(s, io, mode):
    """:func:`step` on the named tuples."""
    if mode == M_NONE:
        _paper(s, io)
        for i in range(io.q.shape[0]):
            for j in range(4):
                io.free[i, j] = True
    else:
        _closed(s, io, mode)
    for i in range(io.q.shape[0]):
        out = False
        io.moving[i] = _moving(s, io, i)
        io.closed_bits[i] = 0
        io.low_bits[i] = 0
        for j in range(4):
            io.closed_bits[i] += io.closed[i, j] << j
            io.oor[i, j] = (io.q[i, j] < s.lim_lo[j]) | (io.q[i, j] > s.lim_hi[j])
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
            io.case[i] = _judge(s, io, i, mode != M_NONE)
    io.mode[0] = _grasp_mode(s, io)

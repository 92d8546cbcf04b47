"""The simulator's step as compiled code (numba): the links' faces and gaps, the complementarity
problem of the contacts, the joint update; and whole grasps stepped in one call.

HandSim (quasistatic.py) steps the hand with :func:`hand_links` and :func:`hand_step`; :func:`grasp_to_rest`
runs a whole grasp (ramp, hold until at rest) with the same two functions and no Python in the loop,
for the design studies (hand_grasp.design). docs/sim.md has the law.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from hand_grasp.model.dualmath import CACHE, njit
from hand_grasp.model.criterion import COND_MAX
from hand_grasp.model.kernel import OUT_LINKS, Ang, Block, Pt, finger, forces_one, lu_factor, lu_solve
from hand_grasp.model.reasons import UNDEFINED_MASK

from .workpiece import SdfArrays, sdf_points

N_FINGERS = 3
N_SAMPLES = 33                # points per link face where the gap is sampled (refined by a parabola)
SCREEN_STRIDE = 8             # a grasp's steps first sample every 8th point of a face (_screened_gaps)
ACTIVE_GAP = 0.004            # m: contacts closer than this enter the complementarity problem
LCP_PIVOT_MIN = 1e-18         # a subset of contacts whose elimination meets a pivot this small is skipped
PENETRATION_TOL = 2e-5        # m: the deepest penetration the force bound allows for (force_bound)
BOUND_RTOL, BOUND_ATOL = 1e-9, 1e-9   # the bound's rounding allowance (relative, N)
LEVER_MIN = 4e-3              # m: active contacts whose rows of J (their independent parts) are shorter have no lever


# The kernels' parameter blocks, by name (numba takes these named tuples as arguments; a field read
# by name cannot be swapped with its neighbour as a positional argument could).
class Hand(NamedTuple):
    """The three fingers' constants for :func:`hand_links`."""

    block: Block               # the model's parameter block (model.geometry.block)
    G: np.ndarray              # m, (3, 3): the finger bases' origins, hand frame
    R: np.ndarray              # (3, 3, 3): the finger bases' rotations
    L: np.ndarray              # m, (4,): the links' lengths
    half: float                # m: half the link thickness (the faces' offset along the force directions)
    k_nominal: np.ndarray      # m, (4,): the nominal contact locations k1..k4
    actuator_sign: float       # model.geometry.layout(p).actuator_sign


class Joints(NamedTuple):
    """The joints' constants for :func:`hand_step` (docs/sim.md), per joint theta1, 2, 6, 7."""

    K: np.ndarray              # N m/rad, (4,): spring stiffness
    q_free: np.ndarray         # rad, (4,): the springs' free angles
    Cinv: np.ndarray           # rad/(N m s), (4,): 1 / damping
    lim: np.ndarray            # rad, (4, 2): joint stops


class Links(NamedTuple):
    """What :func:`hand_links` writes, per finger (3 first): the links at q, hand frame, SI."""

    gap: np.ndarray            # m, (3, 4): each link face's distance to the workpiece
    k: np.ndarray              # m, (3, 4): contact locations along the links
    point: np.ndarray          # m, (3, 4, 3): contact points
    nominal: np.ndarray        # m, (3, 4, 3): the links' nominal points
    normal: np.ndarray         # (3, 4, 3): force directions (unit)
    J: np.ndarray              # m, (3, 4, 4): J at the contact locations
    g: np.ndarray              # m/rad, (3, 4): the actuator row
    d0: np.ndarray             # m, (3,): actuator lengths
    dd0: np.ndarray            # m/rad, (3, 4): dd0/dq
    reason: np.ndarray         # uint16 (3,): the model's reason bits


class Closing(NamedTuple):
    """How :func:`grasp_to_rest` closes the hand (s, N, rad/s, rad)."""

    dt: float                  # s: the ramp's step, the hold's shortest
    hold: float                # N: f10 held
    ramp: float                # s: f10 ramped from 0 to hold
    max_hold: float            # s: the hold's bound
    rest_speed: float          # rad/s: every joint slower: at rest
    dt_max: float              # s: the hold's longest step (dt: fixed steps)
    step_motion: float         # rad: a joint's travel per hold step at the last rates
    screen: bool               # the far faces sampled coarsely during the steps


class Rest(NamedTuple):
    """What :func:`grasp_to_rest` writes: the rest state (3 fingers first), SI, hand frame."""

    first: np.ndarray          # s, (3, 4): each contact's first closing (nan: never)
    q: np.ndarray              # rad, (3, 4)
    force: np.ndarray          # N, (3, 4)
    k: np.ndarray              # m, (3, 4)
    gap: np.ndarray            # m, (3, 4)
    position: np.ndarray       # m, (3, 4, 3): contact point where closed, nominal point where open


def new_links(n_fingers: int = N_FINGERS) -> Links:
    """Empty :class:`Links` for n fingers."""
    return Links(np.empty((n_fingers, 4)), np.empty((n_fingers, 4)), np.empty((n_fingers, 4, 3)),
                 np.empty((n_fingers, 4, 3)), np.empty((n_fingers, 4, 3)), np.empty((n_fingers, 4, 4)),
                 np.empty((n_fingers, 4)), np.empty(n_fingers), np.empty((n_fingers, 4)),
                 np.empty(n_fingers, np.uint16))


def new_rest(n_fingers: int = N_FINGERS) -> Rest:
    """Empty :class:`Rest` for n fingers."""
    return Rest(*(np.empty((n_fingers, 4)) for _ in range(5)), np.empty((n_fingers, 4, 3)))


@njit(cache=CACHE)
def _violation(A, b, active, x):
    """How far x (4,) is from w = A x + b >= 0, x >= 0 over the active entries (w's part weighted 1e3)."""
    viol = 0.0
    for i in range(4):
        if not active[i]:
            continue
        if x[i] < 0.0:
            viol += -x[i]
        w = b[i]
        for k in range(4):
            w += A[i, k] * x[k]
        if w < 0.0:
            viol += -w * 1e3
    return viol


@njit(cache=CACHE)
def solve_lcp(A, b, active, f):
    """min-free LCP w = A f + b >= 0, f >= 0, f.w = 0 over the active entries, by enumeration.

    A (4, 4) symmetric positive semi-definite, b (4,); f (4,) output (0 off the active set).
    Returns False when no subset gives a solution (degenerate A), f then holds the best found.
    Each subset's equations by the model's dense solver (model.kernel.lu_factor / lu_solve).
    """
    idx = np.zeros(4, np.int64)
    n = 0
    for i in range(4):
        f[i] = 0.0
        if active[i]:
            idx[n] = i
            n += 1
    best = 1e300
    fbest = np.zeros(4)
    sel = np.zeros(4, np.int64)          # scratch, allocated once: this runs 3 times a step
    M = np.zeros((4, 4))
    piv = np.zeros(4, np.int64)
    y = np.zeros(4)
    x = np.zeros(4)
    for mask in range(1 << n):
        m = 0
        for j in range(n):
            if mask >> j & 1:
                sel[m] = idx[j]
                m += 1
        for r in range(m):               # A[sel, sel] y = -b[sel]
            for c in range(m):
                M[r, c] = A[sel[r], sel[c]]
            y[r] = -b[sel[r]]
        if not lu_factor(M, m, piv, LCP_PIVOT_MIN):
            continue
        lu_solve(M, m, piv, y)
        x[:] = 0.0
        for r in range(m):
            x[sel[r]] = y[r]
        viol = _violation(A, b, active, x)
        if viol < best:
            best = viol
            fbest[:] = x
            if viol <= 1e-12:
                break
    f[:] = fbest
    return best <= 1e-9


@njit(cache=CACHE)
def _face_point(base, d, n, L, half, G, R, f, k, s, out):
    """Sample s of finger f's link k face centre line in the hand frame into out[f, k, s] (3,)."""
    S = out.shape[2]
    t = L[k] * s / (S - 1)
    for a in range(3):
        acc = G[f, a]
        for b in range(3):
            pb = base[f, k, b, 0] + t * d[f, k, b, 0] + half * n[f, k, b]
            acc += R[f, a, b] * pb
        out[f, k, s, a] = acc


@njit(cache=CACHE)
def _face_samples(base, d, n, L, half, G, R, out):
    """Points of each link face's centre line in the hand frame: out (3, 4, S, 3)."""
    for f in range(out.shape[0]):
        for k in range(4):
            for s in range(out.shape[2]):
                _face_point(base, d, n, L, half, G, R, f, k, s, out)


@njit(cache=CACHE)
def _screened_gaps(base, d, n, L, half, G, R, wk, wc, wr, ws, wpts, samples, sdf):
    """The gaps of :func:`_face_samples` + sdf_points, a link far from the workpiece sampled coarsely.

    Every SCREEN_STRIDE-th sample first; the signed distance is 1-Lipschitz and every point of the face
    is within SCREEN_STRIDE / 2 sample spacings of one of them, so when their minimum less that bound
    is at least ACTIVE_GAP the link is out of the complementarity problem whatever its exact gap, and
    its other samples are left at +inf. The others get every sample, the same numbers as
    :func:`_face_samples` and sdf_points. Only the steps of a grasp use it; their last state is exact.
    """
    S = samples.shape[2]
    for f in range(samples.shape[0]):
        for k in range(4):
            lo = math.inf
            for s in range(0, S, SCREEN_STRIDE):
                _face_point(base, d, n, L, half, G, R, f, k, s, samples)
            sdf_points(wk, wc, wr, ws, wpts, samples[f, k, ::SCREEN_STRIDE], sdf[f, k, ::SCREEN_STRIDE])
            for s in range(0, S, SCREEN_STRIDE):
                lo = min(lo, sdf[f, k, s])
            if lo - 0.5 * SCREEN_STRIDE * L[k] / (S - 1) >= ACTIVE_GAP:
                for s in range(S):
                    if s % SCREEN_STRIDE:
                        sdf[f, k, s] = math.inf
                continue
            for s in range(S):
                _face_point(base, d, n, L, half, G, R, f, k, s, samples)
            sdf_points(wk, wc, wr, ws, wpts, samples[f, k], sdf[f, k])


@njit(cache=CACHE)
def _closest(base, d, n, L, half, G, R, sdf, k_nominal, k_out, point, nominal, normal, J):
    """Contact location k (parabola through the sampled minimum), points, normals and J rows there."""
    S = sdf.shape[2]
    for f in range(sdf.shape[0]):
        for k in range(4):
            j = 0
            for s in range(1, S):
                if sdf[f, k, s] < sdf[f, k, j]:
                    j = s
            frac = j / (S - 1)
            if 0 < j < S - 1:
                y0, y1, y2 = sdf[f, k, j - 1], sdf[f, k, j], sdf[f, k, j + 1]
                den = y0 - 2.0 * y1 + y2
                off = 0.5 * (y0 - y2) / den if den > 0.0 and math.isfinite(den) else 0.0
                off = min(1.0, max(-1.0, off))
                frac = min(1.0, max(0.0, (j + off) / (S - 1)))
            kk = frac * L[k]
            k_out[f, k] = kk
            for a in range(3):
                acc_p = G[f, a]
                acc_n = G[f, a]
                acc_v = 0.0
                for b in range(3):
                    fb = base[f, k, b, 0] + kk * d[f, k, b, 0] + half * n[f, k, b]
                    nb = base[f, k, b, 0] + k_nominal[k] * d[f, k, b, 0] + half * n[f, k, b]
                    acc_p += R[f, a, b] * fb
                    acc_n += R[f, a, b] * nb
                    acc_v += R[f, a, b] * n[f, k, b]
                point[f, k, a] = acc_p
                nominal[f, k, a] = acc_n
                normal[f, k, a] = acc_v
            for c in range(4):          # J[k, c] = n . d(base + kk dir)/dq_c
                acc = 0.0
                for b in range(3):
                    acc += n[f, k, b] * (base[f, k, b, 1 + c] + kk * d[f, k, b, 1 + c])
                J[f, k, c] = acc


@njit(cache=CACHE)
def _link_lines(pts, L, base, d, n):
    """From the kernel's points (3, len(Pt), 3, 5): the four links' base, unit direction (value and
    d/dq) and force direction (value), as model.links.links_from_points."""
    for f in range(pts.shape[0]):
        for a in range(3):
            for j in range(5):
                base[f, 0, a, j] = pts[f, Pt.O2, a, j]
                base[f, 1, a, j] = pts[f, Pt.O5, a, j]
                base[f, 2, a, j] = pts[f, Pt.O6, a, j]
                base[f, 3, a, j] = pts[f, Pt.O7, a, j]
                d[f, 0, a, j] = (pts[f, Pt.O3, a, j] - pts[f, Pt.O2, a, j]) / L[0]
                d[f, 1, a, j] = (pts[f, Pt.O4, a, j] - pts[f, Pt.O5, a, j]) / L[1]
                d[f, 2, a, j] = pts[f, Pt.d6, a, j]
                d[f, 3, a, j] = pts[f, Pt.d7, a, j]
            n[f, 0, a] = pts[f, Pt.n1, a, 0]
            n[f, 1, a] = pts[f, Pt.n2, a, 0]
            n[f, 2, a] = pts[f, Pt.n3, a, 0]
            n[f, 3, a] = pts[f, Pt.n4, a, 0]


@njit(cache=CACHE)
def hand_links(hand, wp, q, buf, out, screen=False):
    """The links of the three fingers at q (3, 4) into ``out`` (:class:`Links`): their gaps to the
    workpiece, the contact locations k, points, nominal points and normals (hand frame), J (3, 4, 4)
    there, the actuator row g (3, 4), d0 (3,), dd0 (3, 4) and the model's reason (3,). hand:
    :class:`Hand`; wp: the workpiece (workpiece.SdfArrays); buf: scratch (:func:`buffers`). screen: the
    links far from the workpiece sampled coarsely (:func:`_screened_gaps`): their gap, k, point and J
    rows are then approximate, but they are out of the next step's contact problem."""
    G, R, L, half = hand.G, hand.R, hand.L, hand.half
    kind, centre, rot, size, balls = wp.kind, wp.centre, wp.rot, wp.size, wp.balls
    pts, ang, jt, base, d, n, samples, sdf = buf
    finger(hand.block, q, OUT_LINKS, pts, ang, jt, out.reason)
    _link_lines(pts, L, base, d, n)
    if screen:
        _screened_gaps(base, d, n, L, half, G, R, kind, centre, rot, size, balls, samples, sdf)
    else:
        _face_samples(base, d, n, L, half, G, R, samples)
        sdf_points(kind, centre, rot, size, balls, samples.reshape(-1, 3), sdf.reshape(-1))
    _closest(base, d, n, L, half, G, R, sdf, hand.k_nominal, out.k, out.point, out.nominal, out.normal, out.J)
    at = np.empty(1)
    for f in range(q.shape[0]):
        for c in range(4):
            sdf_points(kind, centre, rot, size, balls, out.point[f, c].reshape(1, 3), at)
            m = at[0]
            for s in range(samples.shape[2]):
                m = min(m, sdf[f, c, s])
            out.gap[f, c] = m
        out.d0[f] = ang[f, Ang.d0, 0]
        for j in range(4):
            out.dd0[f, j] = ang[f, Ang.d0, 1 + j]
            out.g[f, j] = -hand.actuator_sign * ang[f, Ang.d0, 1 + j]
    _singular_bits(jt, out.g, out.reason)


@njit(cache=CACHE)
def _singular_bits(jt, g, reason):
    """The model's SINGULAR_J / SINGULAR_T bits (cond_1 above criterion.COND_MAX, kernel.forces_one) of J
    at the nominal contacts (the kernel's jt (3, 4, 5)) and T (its actuator row g (3, 4)), or'ed into
    reason (3,): what model.evaluate flags at these q."""
    for f in range(g.shape[0]):
        J = ((jt[f, 0, 1], jt[f, 0, 2], jt[f, 0, 3], jt[f, 0, 4]), (jt[f, 1, 1], jt[f, 1, 2], jt[f, 1, 3], jt[f, 1, 4]),
             (jt[f, 2, 1], jt[f, 2, 2], jt[f, 2, 3], jt[f, 2, 4]), (jt[f, 3, 1], jt[f, 3, 2], jt[f, 3, 3], jt[f, 3, 4]))
        _, _, bits = forces_one(J, (g[f, 0], g[f, 1], g[f, 2], g[f, 3]), 0.0, COND_MAX)
        reason[f] = reason[f] | bits


def buffers(n_fingers: int = N_FINGERS) -> tuple:
    """Scratch arrays of :func:`hand_links` for n fingers."""
    from hand_grasp.model.kernel import Ang as _A, Pt as _P
    return (np.zeros((n_fingers, len(_P), 3, 5)), np.zeros((n_fingers, len(_A), 5)), np.zeros((n_fingers, 4, 5)),
            np.zeros((n_fingers, 4, 3, 5)), np.zeros((n_fingers, 4, 3, 5)), np.zeros((n_fingers, 4, 3)),
            np.zeros((n_fingers, 4, N_SAMPLES, 3)), np.zeros((n_fingers, 4, N_SAMPLES)))


@njit(cache=CACHE)
def _contact_problem(J, gap, tau, Cinv, dt, JC, A, bb):
    """One finger's LCP of :func:`hand_step`: A = dt J C^-1 J^T, bb = gap - dt J C^-1 tau."""
    for c in range(4):
        for j in range(4):
            JC[c, j] = J[c, j] * Cinv[j]
    for r in range(4):
        acc = 0.0
        for j in range(4):
            acc += JC[r, j] * tau[j]
        bb[r] = gap[r] - dt * acc
        for c in range(4):
            acc = 0.0
            for j in range(4):
                acc += JC[r, j] * J[c, j]
            A[r, c] = dt * acc


@njit(cache=CACHE)
def force_bound(J, tau, Cinv, gap, f, dt, out):
    """The largest force each contact of one finger can carry in a step (N, into out (4,)), given the
    contacts f (4,) N of the step's problem loads (its support P): 0 off P, and on all of P when its rows of
    J have no lever (a row, or its part independent of the others, shorter than LEVER_MIN). docs/sim.md,
    "The contact forces' bound".

    J (4, 4) m at the contact locations, tau (4,) N m the actuator's and the springs' torques, Cinv (4,)
    1/damping, gap (4,) m. Complementarity gives f.A f = -f.b, hence ||J^T f||_W <= ||tau||_W + p m / dt
    (W = C^-1; p the deepest penetration on P, at most PENETRATION_TOL; m = sum_i ||L_i||_C); f_P = L J^T f
    with the left inverse L = (J_P W J_P^T)^-1 J_P W, hence (Cauchy-Schwarz)
    f_i <= ||L_i||_C (||tau||_W + p m / dt), ||L_i||_C = sqrt(sum_j L_ij^2 C_j)."""
    idx = np.zeros(4, np.int64)
    n = 0
    for c in range(4):
        out[c] = 0.0
        if f[c] > 0.0:
            idx[n] = c
            n += 1
    S, piv, x = np.zeros((4, 4)), np.zeros(4, np.int64), np.empty(4)
    min_cinv = min(Cinv[0], Cinv[1], Cinv[2], Cinv[3])
    for r in range(n):                               # S = J_P W J_P^T
        for c in range(n):
            for j in range(4):
                S[r, c] += J[idx[r], j] * Cinv[j] * J[idx[c], j]
    if n == 0 or not lu_factor(S, n, piv, LEVER_MIN * LEVER_MIN * min_cinv):
        return                                       # no lever: the mechanism cannot load them (bound 0)
    row = np.zeros(4)                                # ||L_i||_C = sqrt(sum_j L_ij^2 C_j)
    for j in range(4):
        for r in range(n):
            x[r] = J[idx[r], j] * Cinv[j]            # column j of J_P W
        lu_solve(S, n, piv, x)
        for r in range(n):
            row[r] += x[r] * x[r] / Cinv[j]
    for r in range(n):
        row[r] = math.sqrt(row[r])
    norm, pen, m = 0.0, 0.0, 0.0
    for j in range(4):
        norm += tau[j] * tau[j] * Cinv[j]
    for r in range(n):
        m += row[r]
        pen = max(pen, min(PENETRATION_TOL, -gap[idx[r]]))
    reach = math.sqrt(norm) + pen * m / dt
    for r in range(n):
        out[idx[r]] = row[r] * reach * (1.0 + BOUND_RTOL) + BOUND_ATOL


@njit(cache=CACHE)
def _finger_step(joints, links, q, f10, dt, i, scratch, q_new, qdot, force, bound, solved, clip):
    """Finger i's step of :func:`hand_step`; True when a force of its contact problem was above its bound
    (:func:`force_bound`) and clipped to it, or its configuration is undefined (links.reason: the finger
    then stays at q, at rest, without contact forces)."""
    K, q_free, Cinv, lim = joints.K, joints.q_free, joints.Cinv, joints.lim
    g, J, gap = links.g, links.J, links.gap
    A, bb, tau, JC, fi, active = scratch
    any_active = False
    for j in range(4):
        tau[j] = f10[i] * g[i, j] - K[j] * (q[i, j] - q_free[j])
    for c in range(4):
        active[c] = gap[i, c] < ACTIVE_GAP
        any_active = any_active or active[c]
        fi[c] = 0.0
        bound[i, c] = 0.0
        solved[i, c] = 0.0
        force[i, c] = 0.0
    if links.reason[i] & UNDEFINED_MASK:
        for j in range(4):
            q_new[i, j] = q[i, j]
            qdot[i, j] = 0.0
        return True
    clipped = False
    if any_active:
        _contact_problem(J[i], gap[i], tau, Cinv, dt, JC, A, bb)
        solve_lcp(A, bb, active, fi)
        force_bound(J[i], tau, Cinv, gap[i], fi, dt, bound[i])
        for c in range(4):
            solved[i, c] = fi[c]
            if not fi[c] <= bound[i, c]:
                fi[c] = bound[i, c] if clip else fi[c]
                clipped = True
    for j in range(4):
        acc = 0.0
        for c in range(4):
            acc += J[i, c, j] * fi[c]
        v = Cinv[j] * (tau[j] - acc)
        x = min(lim[j, 1], max(lim[j, 0], q[i, j] + dt * v))
        qdot[i, j] = (x - q[i, j]) / dt
        q_new[i, j] = x
    for c in range(4):
        force[i, c] = fi[c]
    return clipped


@njit(cache=CACHE)
def hand_step(joints, links, q, f10, dt, q_new, qdot, force, bound, solved, fault, clip):
    """One quasi-static step of dt s (docs/sim.md): C qdot = f10 g - K (q - q_free) - J^T f with the
    contact forces f of the linear complementarity problem of the links within ACTIVE_GAP, each at most
    its bound (:func:`force_bound`), then the joint stops. joints: :class:`Joints`; links: :class:`Links`
    at q (3, 4). Writes q_new, qdot (the rate after the stops), force (3, 4) N, bound (3, 4) N (0 where
    the problem gives no force), solved (3, 4) N (the problem's forces before the bound) and fault (3,)
    bool: a force above its bound (then clipped to it; clip False: flagged only, as grasp_to_rest does; no
    default: numba folds an omitted argument in Python, 0.3 ms a call), or
    a configuration the model flags undefined (the finger then stays, at rest, without forces)."""
    scratch = (np.empty((4, 4)), np.empty(4), np.empty(4), np.empty((4, 4)), np.zeros(4), np.zeros(4, np.bool_))
    for i in range(q.shape[0]):
        fault[i] = _finger_step(joints, links, q, f10, dt, i, scratch, q_new, qdot, force, bound, solved, clip)


@njit(cache=CACHE)
def _hold_step(qdot, plan, t, t_end):
    """The hold's next step (s): as long as a joint moves by plan.step_motion rad at the rates qdot,
    between plan.dt and plan.dt_max, and not past t_end."""
    speed = 0.0
    for i in range(qdot.shape[0]):
        for j in range(4):
            speed = max(speed, abs(qdot[i, j]))
    h = plan.dt_max if speed * plan.dt_max <= plan.step_motion else max(plan.dt, plan.step_motion / speed)
    return min(h, t_end - t)


@njit(cache=CACHE)
def _note_contacts(force, qdot, t, rest_speed, first):
    """first[i, c] := t for each contact closing for the first time; True when every joint is slower
    than rest_speed."""
    rest = True
    for i in range(force.shape[0]):
        for c in range(4):
            if force[i, c] > 0.0 and math.isnan(first[i, c]):
                first[i, c] = t
        for j in range(4):
            if abs(qdot[i, j]) >= rest_speed:
                rest = False
    return rest


@njit(cache=CACHE)
def _write_rest(q, force, links, out):
    """The rest state into ``out`` (:class:`Rest`; its ``first`` already written)."""
    out.q[:] = q
    out.force[:] = force
    out.k[:] = links.k
    out.gap[:] = links.gap
    for i in range(q.shape[0]):
        for c in range(4):
            src = links.point if force[i, c] > 0.0 else links.nominal
            for a in range(3):
                out.position[i, c, a] = src[i, c, a]


@njit(cache=CACHE)
def grasp_to_rest(hand, wp, joints, plan, q0, buf, links, out):
    """f10 ramped from 0 to ``plan.hold`` N in ``plan.ramp`` s, then held until every finger is at
    rest (all joint rates below plan.rest_speed) or for ``plan.max_hold`` s, from q0 (3, 4) at rest.
    Returns the time (s); writes ``out`` (:class:`Rest`): each contact's first closing (s, nan: never),
    and the final q, force, k, gap and position. hand, wp, buf: as :func:`hand_links`; joints: as
    :func:`hand_step`; plan: :class:`Closing`; links: scratch :class:`Links`.

    Steps of dt s during the ramp; during the hold each step is as long as a joint may move by
    ``step_motion`` rad at the last step's rates, between dt and ``dt_max`` s (dt_max = dt: fixed steps,
    HandSim.step's). The springs relax with time constants C/K of 0.2 s or more, far longer than
    dt_max, and the contacts are the complementarity problem's at every step, so the rest state is the
    fixed step's (test_design_core); step_motion keeps a link's travel per step well below ACTIVE_GAP.
    screen: the steps sample the faces far from the workpiece coarsely (hand_links), the same numbers."""
    nf = q0.shape[0]
    dt, hold, ramp = plan.dt, plan.hold, plan.ramp
    q = q0.copy()
    q_new = np.empty_like(q)
    qdot = np.zeros_like(q)
    force = np.zeros((nf, 4))
    bound, solved = np.empty((nf, 4)), np.empty((nf, 4))
    fault = np.zeros(nf, np.bool_)
    f10 = np.empty(nf)
    out.first[:] = math.nan
    hand_links(hand, wp, q, buf, links)
    n_ramp = int(round(ramp / dt))
    t_end = (n_ramp + int(round(plan.max_hold / dt))) * dt
    t = 0.0
    s = 0
    while t < t_end - 0.5 * dt:
        if s < n_ramp:
            f = hold * min(1.0, (s + 0.5) * dt / ramp) if ramp > 0 else hold
            h = dt
        else:
            f = hold
            h = _hold_step(qdot, plan, t, t_end)
        f10[:] = f
        hand_step(joints, links, q, f10, h, q_new, qdot, force, bound, solved, fault, False)
        q[:] = q_new
        t = (s + 1) * dt if s < n_ramp else t + h
        hand_links(hand, wp, q, buf, links, plan.screen)
        if _note_contacts(force, qdot, t, plan.rest_speed, out.first) and s >= n_ramp:
            break
        s += 1
    if plan.screen:      # the rest state's links exactly (the force of the last step is the same either way)
        hand_links(hand, wp, q, buf, links, False)
    _write_rest(q, force, links, out)
    return t

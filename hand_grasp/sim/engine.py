"""The simulator's step as compiled code (numba): the links' faces and gaps, the complementarity
problem of the contacts, the joint update; and whole grasps stepped in one call.

HandSim (quasistatic.py) steps the hand with :func:`hand_links` and :func:`hand_step`; :func:`grasp_to_rest`
runs a whole grasp (ramp, hold until at rest) with the same two functions and no Python in the loop,
for the design studies (hand_grasp.design). docs/sim.md has the law.
"""
from __future__ import annotations

import math

import numpy as np

from hand_grasp.model.dualmath import CACHE, njit
from hand_grasp.model.kernel import OUT_LINKS, Ang, Pt, finger

from .workpiece import sdf_points

N_FINGERS = 3
N_SAMPLES = 33                # points per link face where the gap is sampled (refined by a parabola)
SCREEN_STRIDE = 8             # a grasp's steps first sample every 8th point of a face (_screened_gaps)
ACTIVE_GAP = 0.004            # m: contacts closer than this enter the complementarity problem


@njit(cache=CACHE)
def solve_lcp(A, b, active, f):
    """min-free LCP w = A f + b >= 0, f >= 0, f.w = 0 over the active entries, by enumeration.

    A (4, 4) symmetric positive semi-definite, b (4,); f (4,) output (0 off the active set).
    Returns False when no subset gives a solution (degenerate A), f then holds the best found.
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
    M = np.zeros((4, 5))
    x = np.zeros(4)
    for mask in range(1 << n):
        m = 0
        for j in range(n):
            if mask >> j & 1:
                sel[m] = idx[j]
                m += 1
        # solve A[sel, sel] x = -b[sel] by Gaussian elimination with partial pivoting
        for r in range(m):
            for c in range(m):
                M[r, c] = A[sel[r], sel[c]]
            M[r, m] = -b[sel[r]]
        ok = True
        for c in range(m):
            piv = c
            for r in range(c + 1, m):
                if abs(M[r, c]) > abs(M[piv, c]):
                    piv = r
            if abs(M[piv, c]) < 1e-18:
                ok = False
                break
            if piv != c:
                for k in range(m + 1):
                    M[c, k], M[piv, k] = M[piv, k], M[c, k]
            for r in range(m):
                if r != c:
                    fac = M[r, c] / M[c, c]
                    for k in range(c, m + 1):
                        M[r, k] -= fac * M[c, k]
        if not ok:
            continue
        x[:] = 0.0
        for r in range(m):
            x[sel[r]] = M[r, m] / M[r, r]
        # violation of the complementarity conditions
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
def hand_links(b, q, G, R, L, half, k_nominal, actuator_sign, wk, wc, wr, ws, wpts, buf, gap, k, point, nominal,
               normal, J, g, d0, dd0, reason, screen=False):
    """The links of the three fingers at q (3, 4): their gaps to the workpiece, the contact locations k,
    points, nominal points and normals (hand frame), J (3, 4, 4) there, the actuator row g (3, 4), d0 (3,),
    dd0 (3, 4) and the model's reason (3,). b: the model's Block; G (3, 3), R (3, 3, 3) the finger bases;
    wk, wc, wr, ws, wpts: the workpiece (workpiece.Workpiece.arrays); buf: scratch (:func:`buffers`).
    screen: the links far from the workpiece sampled coarsely (:func:`_screened_gaps`): their gap, k,
    point and J rows are then approximate, but they are out of the next step's contact problem."""
    pts, ang, jt, base, d, n, samples, sdf = buf
    finger(b, q, OUT_LINKS, pts, ang, jt, reason)
    _link_lines(pts, L, base, d, n)
    if screen:
        _screened_gaps(base, d, n, L, half, G, R, wk, wc, wr, ws, wpts, samples, sdf)
    else:
        _face_samples(base, d, n, L, half, G, R, samples)
        sdf_points(wk, wc, wr, ws, wpts, samples.reshape(-1, 3), sdf.reshape(-1))
    _closest(base, d, n, L, half, G, R, sdf, k_nominal, k, point, nominal, normal, J)
    at = np.empty(1)
    for f in range(q.shape[0]):
        for c in range(4):
            sdf_points(wk, wc, wr, ws, wpts, point[f, c].reshape(1, 3), at)
            m = at[0]
            for s in range(samples.shape[2]):
                m = min(m, sdf[f, c, s])
            gap[f, c] = m
        d0[f] = ang[f, Ang.d0, 0]
        for j in range(4):
            dd0[f, j] = ang[f, Ang.d0, 1 + j]
            g[f, j] = -actuator_sign * ang[f, Ang.d0, 1 + j]


def buffers(n_fingers: int = N_FINGERS) -> tuple:
    """Scratch arrays of :func:`hand_links` for n fingers."""
    from hand_grasp.model.kernel import Ang as _A, Pt as _P
    return (np.zeros((n_fingers, len(_P), 3, 5)), np.zeros((n_fingers, len(_A), 5)), np.zeros((n_fingers, 4, 5)),
            np.zeros((n_fingers, 4, 3, 5)), np.zeros((n_fingers, 4, 3, 5)), np.zeros((n_fingers, 4, 3)),
            np.zeros((n_fingers, 4, N_SAMPLES, 3)), np.zeros((n_fingers, 4, N_SAMPLES)))


@njit(cache=CACHE)
def hand_step(q, f10, K, q_free, Cinv, lim, dt, g, J, gap, q_new, qdot, force):
    """One quasi-static step of dt s (docs/sim.md): C qdot = f10 g - K (q - q_free) - J^T f with the
    contact forces f of the linear complementarity problem of the links within ACTIVE_GAP, then the
    joint stops lim (4, 2). Writes q_new, qdot (the rate after the stops) and force (3, 4)."""
    A = np.empty((4, 4))
    bb = np.empty(4)
    tau = np.empty(4)
    JC = np.empty((4, 4))
    fi = np.zeros(4)
    active = np.zeros(4, np.bool_)
    for i in range(q.shape[0]):
        any_active = False
        for j in range(4):
            tau[j] = f10[i] * g[i, j] - K[j] * (q[i, j] - q_free[j])
        for c in range(4):
            active[c] = gap[i, c] < ACTIVE_GAP
            any_active = any_active or active[c]
            fi[c] = 0.0
        if any_active:
            for c in range(4):
                for j in range(4):
                    JC[c, j] = J[i, c, j] * Cinv[j]
            for r in range(4):
                acc = 0.0
                for j in range(4):
                    acc += JC[r, j] * tau[j]
                bb[r] = gap[i, r] - dt * acc
                for c in range(4):
                    acc = 0.0
                    for j in range(4):
                        acc += JC[r, j] * J[i, c, j]
                    A[r, c] = dt * acc
            solve_lcp(A, bb, active, fi)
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


@njit(cache=CACHE)
def grasp_to_rest(b, q0, G, R, L, half, k_nominal, actuator_sign, wk, wc, wr, ws, wpts, K, q_free, Cinv, lim,
                  dt, hold, ramp, max_hold, rest_speed, buf, first, q_out, force_out, k_out, gap_out, position_out,
                  dt_max, step_motion, screen):
    """f10 ramped from 0 to ``hold`` N in ``ramp`` s, then held until every finger is at rest (all joint
    rates below rest_speed) or for ``max_hold`` s, from q0 (3, 4) at rest. Returns the time (s);
    writes first (3, 4): each contact's first closing (s, nan: never), and the final q, force, k, gap and
    position (3, 4, 3) m, hand frame: the contact point where closed, the link's nominal point where open.

    Steps of dt s during the ramp; during the hold each step is as long as a joint may move by
    ``step_motion`` rad at the last step's rates, between dt and ``dt_max`` s (dt_max = dt: fixed steps,
    HandSim.step's). The springs relax with time constants C/K of 0.2 s or more, far longer than
    dt_max, and the contacts are the complementarity problem's at every step, so the rest state is the
    fixed step's (test_design_core); step_motion keeps a link's travel per step well below ACTIVE_GAP.
    screen: the steps sample the faces far from the workpiece coarsely (hand_links), the same numbers."""
    nf = q0.shape[0]
    q = q0.copy()
    q_new = np.empty_like(q)
    qdot = np.zeros_like(q)
    force = np.zeros((nf, 4))
    gap = np.empty((nf, 4))
    k = np.empty((nf, 4))
    point = np.empty((nf, 4, 3))
    nominal = np.empty((nf, 4, 3))
    normal = np.empty((nf, 4, 3))
    J = np.empty((nf, 4, 4))
    g = np.empty((nf, 4))
    d0 = np.empty(nf)
    dd0 = np.empty((nf, 4))
    reason = np.empty(nf, np.uint16)
    f10 = np.empty(nf)
    for f in range(nf):
        for c in range(4):
            first[f, c] = math.nan
    hand_links(b, q, G, R, L, half, k_nominal, actuator_sign, wk, wc, wr, ws, wpts, buf, gap, k, point, nominal,
               normal, J, g, d0, dd0, reason)
    n_ramp = int(round(ramp / dt))
    t_end = (n_ramp + int(round(max_hold / dt))) * dt
    t = 0.0
    s = 0
    h = dt
    while t < t_end - 0.5 * dt:
        if s < n_ramp:
            f = hold * min(1.0, (s + 0.5) * dt / ramp) if ramp > 0 else hold
            h = dt
        else:
            f = hold
            speed = 0.0
            for i in range(nf):
                for j in range(4):
                    speed = max(speed, abs(qdot[i, j]))
            h = dt_max if speed * dt_max <= step_motion else max(dt, step_motion / speed)
            h = min(h, t_end - t)
        for i in range(nf):
            f10[i] = f
        hand_step(q, f10, K, q_free, Cinv, lim, h, g, J, gap, q_new, qdot, force)
        q[:] = q_new
        t = (s + 1) * dt if s < n_ramp else t + h
        hand_links(b, q, G, R, L, half, k_nominal, actuator_sign, wk, wc, wr, ws, wpts, buf, gap, k, point,
                   nominal, normal, J, g, d0, dd0, reason, screen)
        rest = True
        for i in range(nf):
            for c in range(4):
                if force[i, c] > 0.0 and math.isnan(first[i, c]):
                    first[i, c] = t
            for j in range(4):
                if abs(qdot[i, j]) >= rest_speed:
                    rest = False
        if rest and s >= n_ramp:
            break
        s += 1
    if screen:      # the rest state's links exactly (the force of the last step is the same either way)
        hand_links(b, q, G, R, L, half, k_nominal, actuator_sign, wk, wc, wr, ws, wpts, buf, gap, k, point,
                   nominal, normal, J, g, d0, dd0, reason, False)
    q_out[:] = q
    force_out[:] = force
    k_out[:] = k
    gap_out[:] = gap
    for i in range(nf):
        for c in range(4):
            src = point if force[i, c] > 0.0 else nominal
            for a in range(3):
                position_out[i, c, a] = src[i, c, a]
    return t

"""The finger's geometry as one compiled loop over configurations, with exact derivatives.

This is where every joint point of the finger is computed (see geometry.py for the construction
and docs/model.md for its conventions). A scalar is a dual number, the tuple
(value, d/dtheta1, d/dtheta2, d/dtheta6, d/dtheta7); a vector is a tuple of three of them. Every
operation applies the chain rule, so J and T are exact to rounding. numba compiles the loop
(about 1 us per configuration); without numba the same code runs as plain Python (slow, but the
same numbers).

Outputs per configuration: the points and directions of :data:`POINTS` (value and derivatives),
the angles of :data:`ANGLES`, and the reason bit mask (reasons.py).
"""
from __future__ import annotations

import math
import os

import numpy as np

try:  # numba is the fast path; NUMBA_DISABLE_JIT=1 or its absence gives the same code in Python
    from numba import njit
except ImportError:  # pragma: no cover - exercised only where numba is missing
    def njit(*args, **kwargs):
        if args and callable(args[0]):
            return args[0]
        return lambda f: f

_CACHE = os.environ.get('HAND_GRASP_NUMBA_CACHE', '1') != '0'

POINTS = ('O1', 'O2', 'O3', 'O4', 'O5', 'O6', 'O7', 'P1', 'P2', 'P3', 'P4', 'P5', 'P6', 'P7', 'P8', 'P9',
          'P11', 'S1', 'S2', 'S3', 'S4', 'n1', 'n2', 'n3', 'n4', 'n_pi', 'd7')
ANGLES = ('nu1', 'psi1', 'psi6', 'psi5', 'psi2', 'theta3', 'theta5', 'd0')

# reason bits (must equal reasons.Reason)
CLOSURE_SPHERICAL, ASSEMBLY_MODE, CLOSURE_LOOP2, CLOSURE_LOOP3 = 1, 2, 4, 8
ASSEMBLY_TOL = 1e-6

# parameter vector layout (see pack_params)
PRM = ('r', 'z1', 'alpha', 'eta', 'l2', 'c2', 'k1', 'k2', 'k3', 'k4', 'q1', 'q2', 'q3', 'q4', 'a1', 'a2', 'b1',
       'b2', 'c0', 'c1', 'delta7', 'h1', 'theta1_home', 'm1', 'm2', 'kappa5', 'u2x', 'u2y', 'u2z', 'u5x', 'u5y',
       'u5z', 'sigma4', 'gamma5', 'sigma3', 'gamma2', 'p9x', 'p9y', 'p9z')


# --- dual numbers ---------------------------------------------------------------------------------
@njit(cache=_CACHE)
def c_(x):
    return (x, 0.0, 0.0, 0.0, 0.0)


@njit(cache=_CACHE)
def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4])


@njit(cache=_CACHE)
def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3], a[4] - b[4])


@njit(cache=_CACHE)
def neg(a):
    return (-a[0], -a[1], -a[2], -a[3], -a[4])


@njit(cache=_CACHE)
def addf(a, s):
    return (a[0] + s, a[1], a[2], a[3], a[4])


@njit(cache=_CACHE)
def mul(a, b):
    return (a[0] * b[0], a[1] * b[0] + a[0] * b[1], a[2] * b[0] + a[0] * b[2], a[3] * b[0] + a[0] * b[3],
            a[4] * b[0] + a[0] * b[4])


@njit(cache=_CACHE)
def mulf(a, s):
    return (a[0] * s, a[1] * s, a[2] * s, a[3] * s, a[4] * s)


@njit(cache=_CACHE)
def div(a, b):
    q = a[0] / b[0]
    inv = 1.0 / b[0]
    return (q, (a[1] - q * b[1]) * inv, (a[2] - q * b[2]) * inv, (a[3] - q * b[3]) * inv, (a[4] - q * b[4]) * inv)


@njit(cache=_CACHE)
def chain(a, v, g):
    """f(a) with f(a0) = v and f'(a0) = g."""
    return (v, a[1] * g, a[2] * g, a[3] * g, a[4] * g)


@njit(cache=_CACHE)
def sqrt_(a):
    s = math.sqrt(max(a[0], 0.0))
    return chain(a, s, 0.5 / s if s > 0.0 else 0.0)


@njit(cache=_CACHE)
def sin_(a):
    return chain(a, math.sin(a[0]), math.cos(a[0]))


@njit(cache=_CACHE)
def cos_(a):
    return chain(a, math.cos(a[0]), -math.sin(a[0]))


@njit(cache=_CACHE)
def acos_(a):
    """acos; the caller records a reason when |a| > 1 (the value is taken at the clip)."""
    c = min(1.0, max(-1.0, a[0]))
    return chain(a, math.acos(c), -1.0 / math.sqrt(max(1.0 - c * c, 1e-300)))


@njit(cache=_CACHE)
def atan2_(y, x):
    r2 = x[0] * x[0] + y[0] * y[0]
    if r2 == 0.0:
        r2 = 1.0
    a, b = x[0] / r2, y[0] / r2
    return (math.atan2(y[0], x[0]), y[1] * a - x[1] * b, y[2] * a - x[2] * b, y[3] * a - x[3] * b,
            y[4] * a - x[4] * b)


# --- vectors of duals -------------------------------------------------------------------------------
@njit(cache=_CACHE)
def vc(x, y, z):
    return (c_(x), c_(y), c_(z))


@njit(cache=_CACHE)
def vadd(a, b):
    return (add(a[0], b[0]), add(a[1], b[1]), add(a[2], b[2]))


@njit(cache=_CACHE)
def vsub(a, b):
    return (sub(a[0], b[0]), sub(a[1], b[1]), sub(a[2], b[2]))


@njit(cache=_CACHE)
def vneg(a):
    return (neg(a[0]), neg(a[1]), neg(a[2]))


@njit(cache=_CACHE)
def vscale(a, s):
    return (mul(a[0], s), mul(a[1], s), mul(a[2], s))


@njit(cache=_CACHE)
def vscalef(a, s):
    return (mulf(a[0], s), mulf(a[1], s), mulf(a[2], s))


@njit(cache=_CACHE)
def vdot(a, b):
    return add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2]))


@njit(cache=_CACHE)
def vcross(a, b):
    return (sub(mul(a[1], b[2]), mul(a[2], b[1])), sub(mul(a[2], b[0]), mul(a[0], b[2])),
            sub(mul(a[0], b[1]), mul(a[1], b[0])))


@njit(cache=_CACHE)
def vnorm(a):
    return sqrt_(vdot(a, a))


@njit(cache=_CACHE)
def vunit(a):
    n = vnorm(a)
    return (div(a[0], n), div(a[1], n), div(a[2], n))


@njit(cache=_CACHE)
def vcomb(a, ca, b, cb):
    """a * ca + b * cb (ca, cb duals)."""
    return vadd(vscale(a, ca), vscale(b, cb))


@njit(cache=_CACHE)
def signed_angle(a, b, axis):
    return atan2_(vdot(vcross(a, b), axis), vdot(a, b))


@njit(cache=_CACHE)
def rot_y(v, c, s, ox, oz):
    """Turn the point v about the axis through (ox, *, oz) parallel to y_F (z_F towards x_F)."""
    x = addf(v[0], -ox)
    z = addf(v[2], -oz)
    return (addf(add(mul(c, x), mul(s, z)), ox), v[1], addf(sub(mul(c, z), mul(s, x)), oz))


@njit(cache=_CACHE)
def rot_y_dir(v, c, s):
    return (add(mul(c, v[0]), mul(s, v[2])), v[1], sub(mul(c, v[2]), mul(s, v[0])))


@njit(cache=_CACHE)
def _store_vec(out, i, k, v):
    for a in range(3):
        for j in range(5):
            out[i, k, a, j] = v[a][j]


@njit(cache=_CACHE)
def _store(out, i, k, s):
    for j in range(5):
        out[i, k, j] = s[j]


# --- the finger ---------------------------------------------------------------------------------------
@njit(cache=_CACHE)
def finger(prm, q, full, pts, ang, jt, reason):
    """Loop over configurations q (N, 4); prm from geometry.pack (order PRM).

    Always: jt[i, k, 1:] = J[k, :] = n_k . dS_k/dq (m), ang[i, 7] = d0 with its gradient, reason[i].
    With ``full``: pts[i, k] = point or direction POINTS[k] (value, then d/dq), ang[i, :7] likewise.
    """
    r, z1, alpha, eta = prm[0], prm[1], prm[2], prm[3]
    l2, c2, k1, k2, k3, k4 = prm[4], prm[5], prm[6], prm[7], prm[8], prm[9]
    q1, q2, q3, q4 = prm[10], prm[11], prm[12], prm[13]
    a1, a2, b1, b2, c0, c1 = prm[14], prm[15], prm[16], prm[17], prm[18], prm[19]
    delta7, h1, th1h, m1, m2, kappa5 = prm[20], prm[21], prm[22], prm[23], prm[24], prm[25]
    u2 = vc(prm[26], prm[27], prm[28])
    u5 = vc(prm[29], prm[30], prm[31])
    sigma4, gamma5, sigma3, gamma2 = prm[32], prm[33], prm[34], prm[35]
    p9 = vc(prm[36], prm[37], prm[38])
    ca, sa, ce, se = math.cos(alpha), math.sin(alpha), math.cos(eta), math.sin(eta)
    ck, sk = math.cos(kappa5), math.sin(kappa5)
    cm1, sm1, cm2, sm2 = math.cos(m1), math.sin(m1), math.cos(m2), math.sin(m2)
    cg2, sg2 = math.cos(gamma2), math.sin(gamma2)
    one = c_(1.0)
    for i in range(q.shape[0]):
        th1 = (q[i, 0], 1.0, 0.0, 0.0, 0.0)
        th2 = (q[i, 1], 0.0, 1.0, 0.0, 0.0)
        th6 = (q[i, 2], 0.0, 0.0, 1.0, 0.0)
        th7 = (q[i, 3], 0.0, 0.0, 0.0, 1.0)
        code = 0
        # --- spherical four-bar: O3 from theta2 (tangent at O2 towards O5, turned about O2 -> C)
        t25 = vscalef(vsub(u5, vscalef(u2, ce)), 1.0 / se)
        w = vneg(u2)
        t23 = vcomb(t25, cos_(th2), vcross(w, t25), sin_(th2))
        u3 = vadd(vscalef(u2, ca), vscalef(t23, sa))
        # O4: arc eta from O3, arc alpha from O5, parallelogram mode (sign sigma4)
        g = vdot(u3, u5)
        one_g2 = sub(one, mul(g, g))
        bad_g = one_g2[0] < ASSEMBLY_TOL * ASSEMBLY_TOL
        if bad_g:
            one_g2 = one
        xa = div(sub(c_(ce), mulf(g, ca)), one_g2)
        ya = div(sub(c_(ca), mulf(g, ce)), one_g2)
        z2 = div(sub(sub(sub(one, mul(xa, xa)), mul(ya, ya)), mulf(mul(mul(xa, ya), g), 2.0)), one_g2)
        if z2[0] < 0.0:
            code |= CLOSURE_SPHERICAL
        if bad_g or abs(z2[0]) < ASSEMBLY_TOL * ASSEMBLY_TOL:
            code |= ASSEMBLY_MODE
        za = mulf(sqrt_(z2), sigma4)
        u4 = vadd(vadd(vscale(u3, xa), vscale(u5, ya)), vscale(vcross(u3, u5), za))
        O2, O3, O4, O5 = vscalef(u2, r), vscalef(u3, r), vscalef(u4, r), vscalef(u5, r)
        # --- coupler, intermediate and distal phalanges
        O6 = vscalef(vadd(O3, O4), 0.5)
        yc = vunit(vsub(u4, u3))
        zc = vneg(vunit(vadd(u3, u4)))
        xc = vcross(yc, zc)
        d6 = vcomb(zc, cos_(th6), xc, sin_(th6))
        a7 = addf(add(th6, th7), delta7 - math.pi)
        d7 = vcomb(zc, cos_(a7), xc, sin_(a7))
        a8 = addf(a7, -delta7)
        e8 = vcomb(zc, cos_(a8), xc, sin_(a8))
        O7 = vadd(O6, vscalef(d6, l2))
        P8 = vadd(O7, vscalef(e8, c2))
        n3 = vcross(yc, d6)
        n4 = vcross(yc, d7)
        S3 = vadd(vadd(O6, vscalef(d6, k3)), vscalef(n3, q3))
        S4 = vadd(vadd(O7, vscalef(d7, k4)), vscalef(n4, q4))
        # --- contacts on the spherical links (Eq. m directions)
        p1 = vunit(vadd(u2, u3))
        p6 = vunit(vadd(u5, u4))
        bb1 = vunit(vcross(u3, u2))
        bb2 = vunit(vcross(u4, u5))
        n1 = vadd(vscalef(p1, cm1), vscalef(bb1, sm1))
        n2 = vadd(vscalef(p6, cm2), vscalef(bb2, sm2))
        S1 = vadd(vadd(O2, vscalef(vunit(vsub(O3, O2)), k1)), vscalef(n1, q1))
        S2 = vadd(vadd(O5, vscalef(vunit(vsub(O4, O5)), k2)), vscalef(n2, q2))
        # --- Loop 1: virtual mechanism (P1, V1, P6)
        P1 = vscalef(vadd(O2, O3), 0.5)
        P6 = vscalef(vadd(O4, O5), 0.5)
        n_pi = vunit(vcross(p1, p6))
        P2 = vscalef(p1, -z1)
        P5 = vscalef(p6, z1)
        # --- Loop 2: RSSR P5 (axis n_pi) - P7 - P8 - O7; P7 stands off plane Pi by a2 sin(kappa5)
        e_r = vneg(p6)
        e_t = vcross(n_pi, e_r)
        D = vsub(P8, P5)
        dd = vdot(D, e_r)
        ee = vdot(D, e_t)
        ff = mulf(sub(mulf(addf(vdot(D, D), a2 * a2 - b2 * b2), 0.5 / a2), mulf(vdot(D, n_pi), sk)), 1.0 / ck)
        ratio = div(ff, sqrt_(add(mul(dd, dd), mul(ee, ee))))
        if abs(ratio[0]) > 1.0:
            code |= CLOSURE_LOOP2
        psi5 = sub(atan2_(ee, dd), acos_(ratio))          # Eq. psi5 branch: atan2(e, d) - acos
        P7 = vadd(P5, vscalef(vadd(vadd(vscale(e_r, mulf(cos_(psi5), ck)), vscale(e_t, mulf(sin_(psi5), ck))),
                                   vscalef(n_pi, sk)), a2))
        # --- Loop 3: 4R in plane Pi: P5 - P4 - P3 - P2
        b5 = addf(psi5, gamma5)
        P4 = vadd(P5, vscalef(vcomb(e_r, cos_(b5), e_t, sin_(b5)), c1))
        D3 = vsub(P4, P2)
        L = vnorm(D3)
        e3 = vscale(D3, div(one, L))
        e3p = vcross(n_pi, e3)
        cb = div(addf(mul(L, L), a1 * a1 - b1 * b1), mulf(L, 2.0 * a1))
        if abs(cb[0]) > 1.0:
            code |= CLOSURE_LOOP3
        beta = acos_(cb)
        lever3 = vcomb(e3, cos_(beta), e3p, mulf(sin_(beta), sigma3))
        P3 = vadd(P2, vscalef(lever3, a1))
        # --- Loop 4: lever P2P11 and the prismatic actuator between P11 and the palm point P9
        lever11 = vadd(vscalef(lever3, cg2), vscalef(vcross(n_pi, lever3), sg2))
        P11 = vadd(P2, vscalef(lever11, c0))
        # --- flexion theta1 about O1 = (0, 0, -h1): everything above is in B1, turn it into F
        phi1 = addf(th1, -th1h)
        c1_, s1_ = cos_(phi1), sin_(phi1)
        oz = -h1
        S1f = rot_y(S1, c1_, s1_, 0.0, oz)
        S2f = rot_y(S2, c1_, s1_, 0.0, oz)
        S3f = rot_y(S3, c1_, s1_, 0.0, oz)
        S4f = rot_y(S4, c1_, s1_, 0.0, oz)
        n1f, n2f = rot_y_dir(n1, c1_, s1_), rot_y_dir(n2, c1_, s1_)
        n3f, n4f = rot_y_dir(n3, c1_, s1_), rot_y_dir(n4, c1_, s1_)
        P11f = rot_y(P11, c1_, s1_, 0.0, oz)
        d0 = vnorm(vsub(P11f, p9))
        _store(ang, i, 7, d0)
        reason[i] = code
        # J[k, j] = n_k . dS_k/dq_j
        Ss = (S1f, S2f, S3f, S4f)
        ns = (n1f, n2f, n3f, n4f)
        for k in range(4):
            for j in range(1, 5):
                jt[i, k, j] = ns[k][0][0] * Ss[k][0][j] + ns[k][1][0] * Ss[k][1][j] + ns[k][2][0] * Ss[k][2][j]
        if full:
            vals = (vc(0.0, 0.0, oz), rot_y(O2, c1_, s1_, 0.0, oz), rot_y(O3, c1_, s1_, 0.0, oz),
                    rot_y(O4, c1_, s1_, 0.0, oz), rot_y(O5, c1_, s1_, 0.0, oz), rot_y(O6, c1_, s1_, 0.0, oz),
                    rot_y(O7, c1_, s1_, 0.0, oz), rot_y(P1, c1_, s1_, 0.0, oz), rot_y(P2, c1_, s1_, 0.0, oz),
                    rot_y(P3, c1_, s1_, 0.0, oz), rot_y(P4, c1_, s1_, 0.0, oz), rot_y(P5, c1_, s1_, 0.0, oz),
                    rot_y(P6, c1_, s1_, 0.0, oz), rot_y(P7, c1_, s1_, 0.0, oz), rot_y(P8, c1_, s1_, 0.0, oz),
                    p9, P11f, S1f, S2f, S3f, S4f, n1f, n2f, n3f, n4f, rot_y_dir(n_pi, c1_, s1_),
                    rot_y_dir(d7, c1_, s1_))
            for k in range(27):
                _store_vec(pts, i, k, vals[k])
            t32 = vunit(vsub(u2, vscalef(u3, ca)))
            t34 = vunit(vsub(u4, vscalef(u3, ce)))
            t52 = vunit(vsub(u2, vscalef(u5, ce)))
            t54 = vunit(vsub(u4, vscalef(u5, ca)))
            _store(ang, i, 0, acos_(vdot(p1, p6)))
            _store(ang, i, 1, signed_angle(bb1, n_pi, p1))
            _store(ang, i, 2, signed_angle(bb2, n_pi, p6))
            _store(ang, i, 3, psi5)
            _store(ang, i, 4, signed_angle(p1, lever3, n_pi))
            _store(ang, i, 5, signed_angle(t32, t34, vneg(u3)))
            _store(ang, i, 6, signed_angle(t52, t54, vneg(u5)))


def run(prm: np.ndarray, q: np.ndarray, full: bool):
    """(pts, ang, jt, reason) for q (N, 4); pts and the first 7 angles only when ``full``."""
    n = q.shape[0]
    pts = np.zeros((n if full else 0, len(POINTS), 3, 5))
    ang = np.zeros((n, len(ANGLES), 5))
    jt = np.zeros((n, 4, 5))
    reason = np.zeros(n, dtype=np.uint16)
    finger(prm, np.ascontiguousarray(q, dtype=float), full, pts, ang, jt, reason)
    return pts, ang, jt, reason


SINGULAR_J, SINGULAR_T = 32, 64


@njit(cache=_CACHE)
def criterion(jt, ang, f10, actuator_sign, cond_max, f, cond_j, reason):
    """f = J^-T T^T t per configuration, J = [[A, 0], [B, D]] inverted by blocks (D lower triangular).

    Writes f (N, 4) (NaN where a reason is set), cond_j (N,) = cond_1(J), and the SINGULAR_* bits.
    """
    for i in range(jt.shape[0]):
        a, b, c, d = jt[i, 0, 1], jt[i, 0, 2], jt[i, 1, 1], jt[i, 1, 2]
        j31, j32, j33 = jt[i, 2, 1], jt[i, 2, 2], jt[i, 2, 3]
        j41, j42, j43, j44 = jt[i, 3, 1], jt[i, 3, 2], jt[i, 3, 3], jt[i, 3, 4]
        g0 = -actuator_sign * ang[i, 7, 1]
        g1 = -actuator_sign * ang[i, 7, 2]
        g2 = -actuator_sign * ang[i, 7, 3]
        g3 = -actuator_sign * ang[i, 7, 4]
        det_a = a * d - b * c
        ok = det_a != 0.0 and j33 != 0.0 and j44 != 0.0
        cj = math.inf
        if ok:
            # J^-1 by blocks: [[A^-1, 0], [-D^-1 B A^-1, D^-1]]
            ia, ib, ic, id_ = d / det_a, -b / det_a, -c / det_a, a / det_a
            d11, d21, d22 = 1.0 / j33, -j43 / (j33 * j44), 1.0 / j44
            # B A^-1 (2x2), rows 3, 4 of J times A^-1
            m11, m12 = j31 * ia + j32 * ic, j31 * ib + j32 * id_
            m21, m22 = j41 * ia + j42 * ic, j41 * ib + j42 * id_
            l11, l12 = -(d11 * m11), -(d11 * m12)
            l21, l22 = -(d21 * m11 + d22 * m21), -(d21 * m12 + d22 * m22)
            # 1-norms (max column sums) of J and J^-1
            nj = max(abs(a) + abs(c) + abs(j31) + abs(j41), abs(b) + abs(d) + abs(j32) + abs(j42),
                     abs(j33) + abs(j43), abs(j44))
            ni = max(abs(ia) + abs(ic) + abs(l11) + abs(l21), abs(ib) + abs(id_) + abs(l12) + abs(l22),
                     abs(d11) + abs(d21), abs(d22))
            cj = nj * ni
            # f = J^-T tau, tau = f10 * g: f_k = sum_j Jinv[j, k] tau_j
            t0, t1, t2, t3 = f10[i] * g0, f10[i] * g1, f10[i] * g2, f10[i] * g3
            f[i, 0] = ia * t0 + ic * t1 + l11 * t2 + l21 * t3
            f[i, 1] = ib * t0 + id_ * t1 + l12 * t2 + l22 * t3
            f[i, 2] = d11 * t2 + d21 * t3
            f[i, 3] = d22 * t3
        if not (cj < cond_max):
            reason[i] |= SINGULAR_J
        # T = [[g], e2, e3, e4]: cond_1(T) in closed form (T^-1 has entries -g_j / g_0)
        n_t = max(abs(g0), abs(g1) + 1.0, abs(g2) + 1.0, abs(g3) + 1.0)
        ct = math.inf if g0 == 0.0 else n_t * max(1.0, (1.0 + abs(g1) + abs(g2) + abs(g3)) / abs(g0))
        if not (ct < cond_max):
            reason[i] |= SINGULAR_T
        cond_j[i] = cj
        if reason[i] != 0:
            for k in range(4):
                f[i, k] = math.nan

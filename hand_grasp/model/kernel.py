"""The finger's geometry as one compiled loop over configurations, with exact derivatives.

Every joint point of the finger is computed here, one function per closed chain of the paper
(spherical parallelogram, Loop 1 to Loop 4), with dual numbers (dualmath.py) so that J and T are
exact to rounding. geometry.py builds the parameter block and wraps the results; docs/model.md §1
gives the construction and the sentence of the paper that places each point.

Frames. The proximal body B1 (the ground link O2O5 of the spherical mechanism) carries every point
computed by the loop functions, in the finger frame F as it is at home: origin at the centre C,
x_F the closing direction, y_F the flexion axis, z_F along the straight finger. ``flex`` then turns
B1 by theta1 - theta1_home about the flexion axis O1 (through P1, along y_F) into F.

Outputs per configuration: the points and directions of :class:`Pt` (value and d/dq), the angles
and lengths of :class:`Ang`, J's rows n_k . dS_k/dq and the reason bit mask (reasons.py).

Two passes share :func:`pose`: :func:`finger` stores what the geometry asks for, :func:`forces`
(evaluate's) goes on to f without storing anything between. The stage functions are inlined
(``inline="always"``) so that each pass is one body in which the derivatives that are zero by
construction fold away (docs/model.md §2, Implementation).
"""
from __future__ import annotations

import enum
import math
import threading
from typing import NamedTuple

import numpy as np

from .dualmath import (CACHE, acos_, add, addf, atan2_, const, cos_, cs_acos, cs_add, cs_sub, div, mul, mulf, neg,
                       njit, prange, signed_angle, sin_, sqrt_, sub, turn, turn_y, vadd, vcomb, vconst, vcross, vdot, vneg,
                       vnorm, vscale, vscalef, vsub, vunit)


class Pt(enum.IntEnum):
    """Points (m) and unit directions of the output, F frame."""

    O1 = 0      # the point of the flexion axis closest to C (= P1 = P2)
    O2 = enum.auto()
    O3 = enum.auto()
    O4 = enum.auto()
    O5 = enum.auto()
    O6 = enum.auto()     # intermediate joint, midpoint of O3O4 (= P5 = P6)
    O7 = enum.auto()     # distal joint
    P1 = enum.auto()     # midpoint of O2O5: revolute about C P1 (Loop 1)
    P2 = enum.auto()     # revolute normal to Pi (with P1: a universal joint)
    P3 = enum.auto()     # lever P2P3 / rod P3P4 (Loop 3)
    P4 = enum.auto()     # rod P3P4 / rocker P5P7 (Loop 3), at c1 on the rocker
    P5 = enum.auto()     # rocker revolute, normal to Pi (Loop 2, 3)
    P6 = enum.auto()     # revolute about C O6 (Loop 1; with P5: a universal joint)
    P7 = enum.auto()     # rocker P5P7 / rod P7P8 (Loop 2, ball joint)
    P8 = enum.auto()     # rod P7P8 / distal crank O7P8 (Loop 2, ball joint)
    P9 = enum.auto()     # actuator anchor on the palm (Loop 4, ball joint)
    P11 = enum.auto()    # actuator / lever P2P11 (Loop 4, ball joint)
    S1 = enum.auto()     # contact points
    S2 = enum.auto()
    S3 = enum.auto()
    S4 = enum.auto()
    n1 = enum.auto()     # unit directions of the contact forces f1..f4 (finger on workpiece)
    n2 = enum.auto()
    n3 = enum.auto()
    n4 = enum.auto()
    n_pi = enum.auto()   # unit normal of plane Pi = (P1, C, P6): the axis of V1 and of P2
    y6 = enum.auto()     # unit axis of the joints O6, O7 (O4 -> O3), positive closing
    d6 = enum.auto()     # unit direction of the intermediate phalanx O6 -> O7
    d7 = enum.auto()     # unit direction of the distal phalanx


class Ang(enum.IntEnum):
    """Angles (rad) and lengths (m) of the output, each with d/dq."""

    nu1 = 0              # Eq. nu1: pi - angle P1-C-P6 (the angle between C P6 and P1 C)
    psi1 = enum.auto()   # Eq. psi1: turn of the P1 revolute about R1z from R1y to n_pi, in [0, 2 pi)
    psi6 = enum.auto()   # Eq. psi6: turn of the P6 revolute about O6 -> C from y6 to -n_pi, in (-2 pi, 0]
    psi5 = enum.auto()   # Eq. psi5: rocker angle about -n_pi from P5 -> C to P5 -> P7
    psi5p = enum.auto()  # Eq. moneq6: psi'5, angle about -n_pi from P5P7 to P5P2
    l1p = enum.auto()    # Eq. moneq5: l'1 = |P2 P5|
    psi2p = enum.auto()  # Eq. moneq9: psi'2, angle about n_pi from P2P5 to the lever P2P3
    psi2 = enum.auto()   # psi2 = psi'2 - nu1/2: angle about n_pi from P2 -> C to the lever
    theta3 = enum.auto()  # interior angle of the spherical quadrilateral at O3
    theta5 = enum.auto()  # interior angle at O5
    d0 = enum.auto()     # Loop 4: actuator length |P9 P11|


class Block(NamedTuple):
    """Parameters of the kernel, SI: the design (params.py) and what is derived from it once (geometry.py)."""

    r: float             # m, radius of the sphere through O2..O5
    z1: float            # m, Eq. moneq4: |C P1| = |C O6|
    alpha: float         # rad
    eta: float           # rad
    l2: float            # m
    a1: float            # m
    a2: float            # m
    b1: float            # m
    b2: float            # m
    c0: float            # m
    c1: float            # m
    c2: float            # m
    k1: float            # m
    k2: float            # m
    k3: float            # m
    k4: float            # m
    q1: float            # m
    q2: float            # m
    q3: float            # m
    q4: float            # m
    delta7: float        # rad
    m1: float            # rad, Eq. m
    m2: float            # rad, Eq. m
    theta1_home: float   # rad, Eq. theta1
    u2x: float           # unit C -> O2 on B1 (F at home)
    u2y: float
    u2z: float
    u5x: float           # unit C -> O5 on B1
    u5y: float
    u5z: float
    sigma4: float        # +-1, the parallelogram assembly mode of the spherical four-bar
    p9x: float           # m, the palm anchor P9 (F)
    p9y: float
    p9z: float


# what finger() stores besides J and d0: nothing, the points of the four contact links, everything
OUT_JT, OUT_LINKS, OUT_ALL = 0, 1, 2

# reason bits (equal to reasons.Reason)
CLOSURE_SPHERICAL, ASSEMBLY_MODE, CLOSURE_LOOP2, CLOSURE_LOOP3 = 1, 2, 4, 8
SINGULAR_J, SINGULAR_T, NOT_FINITE, BAD_F10, STOP_LOADED = 32, 64, 128, 256, 512
ASSEMBLY_TOL = 1e-6   # 1 - (u3.u5)^2 or the out-of-plane term below its square: assembly-mode change
TWO_PI = 2.0 * math.pi


# --- the spherical parallelogram ------------------------------------------------------------------
@njit(cache=CACHE, inline="always")
def ground_link(b):
    """B1's constants of the spherical mechanism: u2, u5 (unit C -> O2, O5), and t25, w25: the unit
    tangent at O2 towards O5 and its turn by pi/2 about O2 -> C (the R2 frame's y and -x axes)."""
    u2 = vconst(b.u2x, b.u2y, b.u2z)
    u5 = vconst(b.u5x, b.u5y, b.u5z)
    t25 = vscalef(vsub(u5, vscalef(u2, math.cos(b.eta))), 1.0 / math.sin(b.eta))
    return u2, u5, t25, vcross(vneg(u2), t25)


@njit(cache=CACHE, inline="always")
def spherical(b, u2, u5, t25, w25, th2):
    """Unit directions C -> O3, O4 on B1 for theta2, and the reason bits.

    The ground link O2O5 (arc eta) is B1; theta2 turns the input link O2O3 (arc alpha) about O2 -> C
    from the plane (C, O2, O5) (the R2 frame's Rot_z(theta2) Rot_x(alpha)); O4 closes the
    parallelogram (arcs eta from O3, alpha from O5) in the assembly mode of sign sigma4.
    """
    ca, sa, ce = math.cos(b.alpha), math.sin(b.alpha), math.cos(b.eta)
    u3 = vadd(vscalef(u2, ca), vscalef(vcomb(t25, cos_(th2), w25, sin_(th2)), sa))
    g = vdot(u3, u5)
    one = const(1.0)
    one_g2 = sub(one, mul(g, g))
    code = 0
    degenerate = one_g2[0] < ASSEMBLY_TOL * ASSEMBLY_TOL
    if degenerate:
        one_g2 = one
    xa = div(sub(const(ce), mulf(g, ca)), one_g2)
    ya = div(sub(const(ca), mulf(g, ce)), one_g2)
    z2 = div(sub(sub(sub(one, mul(xa, xa)), mul(ya, ya)), mulf(mul(mul(xa, ya), g), 2.0)), one_g2)
    if z2[0] < 0.0:
        code |= CLOSURE_SPHERICAL
    if degenerate or abs(z2[0]) < ASSEMBLY_TOL * ASSEMBLY_TOL:
        code |= ASSEMBLY_MODE
    u4 = vadd(vadd(vscale(u3, xa), vscale(u5, ya)), vscale(vcross(u3, u5), mulf(sqrt_(z2), b.sigma4)))
    return u3, u4, code


# --- intermediate and distal phalanges ------------------------------------------------------------
@njit(cache=CACHE, inline="always")
def phalanges(b, u3, u4, th6, th7):
    """O6, its axis y6 (O4 -> O3), x6 = O6 -> C; the phalanges d6, d7 with their normals n3, n4; O7, P8.

    theta6 is the angle about y6 from O6 -> C to O6 -> O7 (Eq. theta6, the S3 chain's
    Trans_z(-z1) Rot_y), theta7 the angle about y6 from O7 -> O6 to the crank O7 -> P8 (Eq. theta7);
    the distal phalanx is at theta7 + delta7 from O7 -> O6 (straight when theta7 = pi - delta7).
    n3 = y6 x d6 and n4 = y6 x d7 are the directions in which S3, S4 move when the finger closes.
    """
    O6 = vscalef(vadd(u3, u4), 0.5 * b.r)
    y6 = vscalef(vsub(u3, u4), 0.5 / math.sin(0.5 * b.eta))            # |u3 - u4| = 2 sin(eta/2)
    x6 = vscalef(vadd(u3, u4), -0.5 / math.cos(0.5 * b.eta))           # |u3 + u4| = 2 cos(eta/2)
    d6 = vcomb(x6, cos_(th6), vcross(y6, x6), sin_(th6))
    n3 = vcross(y6, d6)
    O7 = vadd(O6, vscalef(d6, b.l2))
    # the crank and the distal phalanx, turned from O7 -> O6 = -d6 about y6 (y6 x n3 = -d6)
    t7 = (cos_(th7), sin_(th7))
    P8 = vsub(O7, vscalef(vcomb(d6, t7[0], n3, t7[1]), b.c2))
    c7, s7 = cs_add(t7, (const(math.cos(b.delta7)), const(math.sin(b.delta7))))   # theta7 + delta7
    d7 = vneg(vcomb(d6, c7, n3, s7))
    n4 = vsub(vscale(d6, s7), vscale(n3, c7))
    return O6, y6, x6, d6, n3, O7, P8, d7, n4


# --- Loop 1: the virtual mechanism (P1, V1, P6) ------------------------------------------------------
@njit(cache=CACHE, inline="always")
def loop1(p1, x6):
    """n_pi, cos nu1 (Eq. nu1) and the cosine and sine of nu1 / 2, from p1 = unit C -> P1 and
    x6 = unit P6 -> C.

    n_pi = unit(p1 x C P6) is the axis of V1 and of the revolute P2; the P5 revolute is turned the
    other way (-n_pi), as M_O75 with psi6 = -pi at home has it. nu1 = acos(p1 . x6) (pi - angle
    P1-C-P6) is in [0, pi], so its half angle has cos = sqrt((1 + cos nu1) / 2), sin = sqrt((1 - cos nu1) / 2);
    the loops below use these (the angle itself, :func:`loop_angles`, only for the output).
    """
    n_pi = vunit(vcross(x6, p1))
    cos_nu1 = vdot(p1, x6)
    half = (sqrt_(mulf(addf(cos_nu1, 1.0), 0.5)), sqrt_(mulf(addf(neg(cos_nu1), 1.0), 0.5)))
    return n_pi, cos_nu1, half


@njit(cache=CACHE, inline="always")
def loop1_turns(u2, u5, p1, n_pi, x6, y6):
    """psi1, psi6 (Eqs. psi1, psi6): the turns of the revolutes P1 (about R1z = P1 -> C, from R1y) and
    P6 (about O6 -> C, from y6) that bring their cross axes onto n_pi and -n_pi."""
    r1y = vunit(vsub(u5, u2))
    psi1 = signed_angle(r1y, n_pi, vneg(p1))
    if psi1[0] < 0.0:
        psi1 = addf(psi1, TWO_PI)
    psi6 = signed_angle(y6, vneg(n_pi), x6)
    if psi6[0] > 0.0:
        psi6 = addf(psi6, -TWO_PI)
    return psi1, psi6


# --- Loop 2: RSSR (O7, P8, P7, P5) ---------------------------------------------------------------------
@njit(cache=CACHE, inline="always")
def loop2(b, O6, x6, n_pi, P8):
    """Eq. psi5: the printed d, e, f, the cosine and sine of psi5, and the rocker direction
    e5 = unit P5 -> P7; the reason bits.

    In the rocker frame of M_O75 (s1 = P5 -> C, s3 = -n_pi, s2 = s3 x s1, origin P5 = O6) the ball P8
    is D = P8 - P5, and |P8 - P7| = b2 reads d cos psi5 + e sin psi5 = f with the printed
    d = -2 a2 D.s1, e = -2 a2 D.s2, f = b2^2 - a2^2 - |D|^2, so psi5 = atan2(e, d) - acos(f / rho),
    rho = sqrt(d^2 + e^2): cos and sine of that difference, from cos atan2 = d / rho, sin atan2 = e / rho,
    cos acos = f / rho, sin acos = sqrt(1 - (f / rho)^2) (no inverse trigonometric function).
    """
    s1 = x6
    s3 = vneg(n_pi)
    s2 = vcross(s3, s1)
    D = vsub(P8, O6)
    d = mulf(vdot(D, s1), -2.0 * b.a2)
    e = mulf(vdot(D, s2), -2.0 * b.a2)
    f = sub(const(b.b2 * b.b2 - b.a2 * b.a2), vdot(D, D))
    rho = sqrt_(add(mul(d, d), mul(e, e)))
    ratio = div(f, rho)
    code = CLOSURE_LOOP2 if abs(ratio[0]) > 1.0 else 0
    psi5 = cs_sub((div(d, rho), div(e, rho)), cs_acos(ratio))
    e5 = vcomb(s1, psi5[0], s2, psi5[1])
    return (d, e, ratio), psi5, e5, code


# --- Loop 3: the planar five-bar (P2, P3, P4, P5, V1) ----------------------------------------------------
@njit(cache=CACHE, inline="always")
def loop3(b, p1, n_pi, half, psi5):
    """Eqs. moneq5, moneq6, moneq9, psi2: l'1, the printed A, B and C / sqrt(A^2 + B^2), and the lever
    direction; the reason. half, psi5: (cos, sin) of nu1 / 2 and of psi5.

    The 4R (P5, P4, P3, P2): ground P5P2 = l'1, crank P5P4 = c1 on the rocker at psi'5 from P5P2,
    rod b1, lever P2P3 = a1. Eq. moneq9 is printed with l1 for the ground; the loop's ground is l'1
    (equal at home). atan(B/A) is taken as atan2(-B, -A), which equals it for A < 0 (l'1 > c1). As in
    :func:`loop2`, the angles psi'5 = -nu1/2 - psi5, psi'2 = atan2(-B, -A) - acos(C / sqrt(A^2 + B^2)) and
    psi2 = psi'2 - nu1/2 are carried by their cosine and sine.
    """
    l1p = mulf(half[0], 2.0 * b.z1)                           # Eq. moneq5
    c5, s5 = cs_add(half, psi5)                               # Eq. moneq6: psi'5 = -(nu1/2 + psi5)
    s5 = neg(s5)
    A = sub(mulf(c5, 2.0 * b.a1 * b.c1), mulf(l1p, 2.0 * b.a1))
    B = mulf(s5, 2.0 * b.a1 * b.c1)
    C = add(sub(const(b.a1 * b.a1 - b.b1 * b.b1 + b.c1 * b.c1), mulf(mul(l1p, c5), 2.0 * b.c1)), mul(l1p, l1p))
    rho = sqrt_(add(mul(A, A), mul(B, B)))
    ratio = div(C, rho)
    code = CLOSURE_LOOP3 if abs(ratio[0]) > 1.0 else 0
    psi2p = cs_sub((div(neg(A), rho), div(neg(B), rho)), cs_acos(ratio))   # Eq. moneq9
    psi2 = cs_sub(psi2p, half)
    lever = turn(vneg(p1), n_pi, psi2)                        # P2 -> P3, from P2 -> C by psi2 about n_pi
    return l1p, (A, B, ratio), lever, code


@njit(cache=CACHE, inline="always")
def loop_angles(cos_nu1, des, abr):
    """The loops' angles for the output: nu1 (Eq. nu1), psi5 (Eq. psi5), psi'5 (Eq. moneq6), psi'2
    (Eq. moneq9) and psi2, from what :func:`loop1`, :func:`loop2` and :func:`loop3` return."""
    d, e, ratio2 = des
    A, B, ratio3 = abr
    nu1 = acos_(cos_nu1)
    half = mulf(nu1, 0.5)
    psi5 = sub(atan2_(e, d), acos_(ratio2))
    psi2p = sub(atan2_(neg(B), neg(A)), acos_(ratio3))
    return nu1, psi5, sub(neg(half), psi5), psi2p, sub(psi2p, half)


# --- contacts -------------------------------------------------------------------------------------------
@njit(cache=CACHE, inline="always")
def contact_on_arc(b, ua, ub, k, q, m):
    """Contact at k along the chord from r ua to r ub (an alpha link), force direction tilted by m
    (Eq. m) out of the plane (C, a, b) from the inward radial: cos m (-unit(ua + ub)) + sin m unit(ua x ub).
    (|ua + ub| = 2 cos(alpha/2), |ua x ub| = sin(alpha), |ub - ua| = 2 sin(alpha/2).)"""
    ha = 0.5 * b.alpha
    n = vadd(vscalef(vadd(ua, ub), -0.5 * math.cos(m) / math.cos(ha)),
             vscalef(vcross(ua, ub), math.sin(m) / math.sin(b.alpha)))
    S = vadd(vadd(vscalef(ua, b.r), vscalef(vsub(ub, ua), 0.5 * k / math.sin(ha))), vscalef(n, q))
    return S, n


# --- the finger -----------------------------------------------------------------------------------------
@njit(cache=CACHE, inline="always")
def _store_vec(out, i, k, v):
    for a in range(3):
        for j in range(5):
            out[i, k, a, j] = v[a][j]


@njit(cache=CACHE, inline="always")
def _store(out, i, k, s):
    for j in range(5):
        out[i, k, j] = s[j]


@njit(cache=CACHE, inline="always")
def flex(v, P1, c, s):
    """Point v of B1 in F: turned by the flexion about O1 (through P1, along y_F)."""
    return vadd(P1, turn_y(vsub(v, P1), c, s))


@njit(cache=CACHE, inline="always")
def fixed_points(b):
    """What B1 carries for every configuration: the ground link (see :func:`ground_link`), p1 = unit C -> P1
    (the midpoint of O2O5, |u2 + u5| = 2 cos(eta/2)), P1 and the palm anchor P9."""
    u2, u5, t25, w25 = ground_link(b)
    p1 = vscalef(vadd(u2, u5), 0.5 / math.cos(0.5 * b.eta))
    return u2, u5, t25, w25, p1, vscalef(p1, b.z1), vconst(b.p9x, b.p9y, b.p9z)


@njit(cache=CACHE, inline="always")
def pose(b, fixed, q0, q1, q2, q3):
    """One configuration (theta1, theta2, theta6, theta7) = (q0, q1, q2, q3), every point with d/dq.

    Returns (code, d0, S, n, c, s, inner): the reason bits, the actuator length d0 (Loop 4), the
    contact points S1..S4 and force directions n1..n4 in F, the cosine and sine of the flexion, and
    the points and angles of B1 that only the full output needs (compiled away where unused).
    """
    u2, u5, t25, w25, p1, P1, P9 = fixed
    th1 = (q0, 1.0, 0.0, 0.0, 0.0)
    th2 = (q1, 0.0, 1.0, 0.0, 0.0)
    th6 = (q2, 0.0, 0.0, 1.0, 0.0)
    th7 = (q3, 0.0, 0.0, 0.0, 1.0)
    u3, u4, code = spherical(b, u2, u5, t25, w25, th2)
    O6, y6, x6, d6, n3, O7, P8, d7, n4 = phalanges(b, u3, u4, th6, th7)
    n_pi, cos_nu1, half = loop1(p1, x6)
    des, psi5, e5, code2 = loop2(b, O6, x6, n_pi, P8)
    l1p, abr, lever, code3 = loop3(b, p1, n_pi, half, psi5)
    code |= code2 | code3
    P11 = vadd(P1, vscalef(lever, b.c0))                      # Loop 4: the lever P2P11 along P2P3
    S1, n1 = contact_on_arc(b, u2, u3, b.k1, b.q1, b.m1)
    S2, n2 = contact_on_arc(b, u5, u4, b.k2, b.q2, b.m2)
    S3 = vadd(vadd(O6, vscalef(d6, b.k3)), vscalef(n3, b.q3))
    S4 = vadd(vadd(O7, vscalef(d7, b.k4)), vscalef(n4, b.q4))
    # flexion theta1 about O1, the line through P1 along y_F
    phi1 = addf(th1, -b.theta1_home)
    c, s = cos_(phi1), sin_(phi1)
    S = (flex(S1, P1, c, s), flex(S2, P1, c, s), flex(S3, P1, c, s), flex(S4, P1, c, s))
    n = (turn_y(n1, c, s), turn_y(n2, c, s), turn_y(n3, c, s), turn_y(n4, c, s))
    P11f = flex(P11, P1, c, s)
    d0 = vnorm(vsub(P11f, P9))                                # Loop 4: d0 = |P9 P11|
    inner = (u3, u4, O6, y6, x6, d6, O7, P8, d7, n_pi, cos_nu1, des, e5, l1p, abr, lever, P11f)
    return code, d0, S, n, c, s, inner


@njit(cache=CACHE, inline="always")
def j_row(S, n):
    """J[k, :] = n_k . dS_k/dq (Eq. JJ), m: the four derivatives of one contact."""
    return ((n[0][0] * S[0][1] + n[1][0] * S[1][1] + n[2][0] * S[2][1]),
            (n[0][0] * S[0][2] + n[1][0] * S[1][2] + n[2][0] * S[2][2]),
            (n[0][0] * S[0][3] + n[1][0] * S[1][3] + n[2][0] * S[2][3]),
            (n[0][0] * S[0][4] + n[1][0] * S[1][4] + n[2][0] * S[2][4]))


@njit(cache=CACHE)
def finger(b, q, out, pts, ang, jt, reason):
    """Loop over configurations q (N, 4) = (theta1, theta2, theta6, theta7), b a :class:`Block`.

    Always: jt[i, k, 1:] = J[k, :] = n_k . dS_k/dq (m), ang[i, Ang.d0] with its gradient, reason[i].
    out >= OUT_LINKS: pts[i, Pt.X] (value, then d/dq) for the points and directions of the contact links
    (O2..O7, S1..S4, n1..n4, d6, d7); out == OUT_ALL: every point of :class:`Pt` and angle of :class:`Ang`.
    """
    fixed = fixed_points(b)
    u2, u5, _, _, p1, P1, P9 = fixed
    for i in range(q.shape[0]):
        code, d0, S, n, c, s, inner = pose(b, fixed, q[i, 0], q[i, 1], q[i, 2], q[i, 3])
        u3, u4, O6, y6, x6, d6, O7, P8, d7, n_pi, cos_nu1, des, e5, l1p, abr, lever, P11f = inner
        _store(ang, i, Ang.d0, d0)
        reason[i] = code
        for k in range(4):
            row = j_row(S[k], n[k])
            for j in range(4):
                jt[i, k, j + 1] = row[j]
        if out >= OUT_LINKS:
            O2, O3, O4, O5 = vscalef(u2, b.r), vscalef(u3, b.r), vscalef(u4, b.r), vscalef(u5, b.r)
            O6f = flex(O6, P1, c, s)
            for k, v in ((Pt.O2, flex(O2, P1, c, s)), (Pt.O3, flex(O3, P1, c, s)), (Pt.O4, flex(O4, P1, c, s)),
                         (Pt.O5, flex(O5, P1, c, s)), (Pt.O6, O6f), (Pt.O7, flex(O7, P1, c, s)), (Pt.S1, S[0]),
                         (Pt.S2, S[1]), (Pt.S3, S[2]), (Pt.S4, S[3]), (Pt.n1, n[0]), (Pt.n2, n[1]), (Pt.n3, n[2]),
                         (Pt.n4, n[3]), (Pt.d6, turn_y(d6, c, s)), (Pt.d7, turn_y(d7, c, s))):
                _store_vec(pts, i, k, v)
        if out == OUT_ALL:
            P1f = flex(P1, P1, c, s)
            for k, v in ((Pt.O1, P1f), (Pt.P1, P1f), (Pt.P2, P1f),
                         (Pt.P3, flex(vadd(P1, vscalef(lever, b.a1)), P1, c, s)),
                         (Pt.P4, flex(vadd(O6, vscalef(e5, b.c1)), P1, c, s)), (Pt.P5, O6f), (Pt.P6, O6f),
                         (Pt.P7, flex(vadd(O6, vscalef(e5, b.a2)), P1, c, s)), (Pt.P8, flex(P8, P1, c, s)),
                         (Pt.P9, P9), (Pt.P11, P11f), (Pt.n_pi, turn_y(n_pi, c, s)), (Pt.y6, turn_y(y6, c, s))):
                _store_vec(pts, i, k, v)
            psi1, psi6 = loop1_turns(u2, u5, p1, n_pi, x6, y6)
            nu1, psi5, psi5p, psi2p, psi2 = loop_angles(cos_nu1, des, abr)
            ca, ce = math.cos(b.alpha), math.cos(b.eta)
            t32 = vunit(vsub(u2, vscalef(u3, ca)))
            t34 = vunit(vsub(u4, vscalef(u3, ce)))
            t52 = vunit(vsub(u2, vscalef(u5, ce)))
            t54 = vunit(vsub(u4, vscalef(u5, ca)))
            for k, a in ((Ang.nu1, nu1), (Ang.psi1, psi1), (Ang.psi6, psi6), (Ang.psi5, psi5),
                         (Ang.psi5p, psi5p), (Ang.l1p, l1p), (Ang.psi2p, psi2p), (Ang.psi2, psi2),
                         (Ang.theta3, signed_angle(t32, t34, vneg(u3))),
                         (Ang.theta5, signed_angle(t52, t54, vneg(u5)))):
                _store(ang, i, k, a)


#: configurations from which run() splits the loop over numba's threads (a sweep; a few fingers of a
#: joint state stay on the calling thread)
PARALLEL_MIN = 16384
# numba's default 'workqueue' threading layer must not be entered by two Python threads at once
_PARALLEL_LOCK = threading.Lock()


def _threads() -> int:
    try:
        import numba
        return int(numba.get_num_threads())
    except Exception:  # pragma: no cover - without numba
        return 1


def _dispatch(serial, blocks, n: int, args: tuple) -> None:
    """serial(*args); or, for n >= PARALLEL_MIN configurations, blocks(*args, n_blocks) (its prange
    twin) on all of numba's threads, four slices per thread."""
    threads = _threads() if n >= PARALLEL_MIN else 1
    if threads > 1:
        with _PARALLEL_LOCK:
            blocks(*args, 4 * threads)
    else:
        serial(*args)


@njit(cache=CACHE, parallel=True)
def finger_blocks(b, q, out, pts, ang, jt, reason, n_blocks):
    """:func:`finger` on n_blocks contiguous slices of q in parallel (numba prange): the same numbers."""
    n = q.shape[0]
    for j in prange(n_blocks):
        lo, hi = j * n // n_blocks, (j + 1) * n // n_blocks
        finger(b, q[lo:hi], out, pts[lo:hi], ang[lo:hi], jt[lo:hi], reason[lo:hi])


def run(b: Block, q: np.ndarray, full: bool | int):
    """(pts, ang, jt, reason) for q (N, 4); pts and the angles other than d0 only when ``full`` (True:
    everything, OUT_ALL; or OUT_LINKS: the contact links' points). N >= PARALLEL_MIN runs on all of
    numba's threads."""
    n = q.shape[0]
    out = OUT_ALL if full is True else int(full)
    pts = np.zeros((n if out else 0, len(Pt), 3, 5))
    ang = np.zeros((n, len(Ang), 5))
    jt = np.zeros((n, 4, 5))
    reason = np.zeros(n, dtype=np.uint16)
    _dispatch(finger, finger_blocks, n, (b, np.ascontiguousarray(q, dtype=float), out, pts, ang, jt, reason))
    return pts, ang, jt, reason


@njit(cache=CACHE, inline="always")
def forces_one(J, g, f10, cond_max):
    """f = J^-T T^T t at one configuration, J = [[A, 0], [B, D]] (Eq. JJ) inverted by blocks (D lower
    triangular); T's actuator row g = -actuator_sign dd0/dq, t = (f10, 0, 0, 0).

    J: its four rows (m), as :func:`j_row` gives them; returns (f1, f2, f3, f4) (N; 0 where J is
    singular), cond_1(J) and the SINGULAR_* bits.
    """
    (a, b, _, _), (c, d, _, _), (j31, j32, j33, _), (j41, j42, j43, j44) = J
    g0, g1, g2, g3 = g
    det_a = a * d - b * c
    ok = det_a != 0.0 and j33 != 0.0 and j44 != 0.0
    cj = math.inf
    f = (0.0, 0.0, 0.0, 0.0)
    if ok:
        # J^-1 by blocks: [[A^-1, 0], [-D^-1 B A^-1, D^-1]]
        ia, ib, ic, id_ = d / det_a, -b / det_a, -c / det_a, a / det_a
        d11, d21, d22 = 1.0 / j33, -j43 / (j33 * j44), 1.0 / j44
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
        # f = J^-T tau, tau = f10 g: f_k = sum_j Jinv[j, k] tau_j
        t0, t1, t2, t3 = f10 * g0, f10 * g1, f10 * g2, f10 * g3
        f = (ia * t0 + ic * t1 + l11 * t2 + l21 * t3, ib * t0 + id_ * t1 + l12 * t2 + l22 * t3,
             d11 * t2 + d21 * t3, d22 * t3)
    bits = 0
    if not (cj < cond_max):
        bits |= SINGULAR_J
    # T = [[g], e2, e3, e4]: cond_1(T) in closed form (T^-1 has entries -g_j / g_0)
    n_t = max(abs(g0), abs(g1) + 1.0, abs(g2) + 1.0, abs(g3) + 1.0)
    ct = math.inf if g0 == 0.0 else n_t * max(1.0, (1.0 + abs(g1) + abs(g2) + abs(g3)) / abs(g0))
    if not (ct < cond_max):
        bits |= SINGULAR_T
    return f, cj, bits


@njit(cache=CACHE)
def criterion(jt, ang, f10, actuator_sign, cond_max, f, cond_j, reason):
    """:func:`forces_one` per configuration of the kernel's outputs jt (N, 4, 5), ang (N, len(Ang), 5).

    Writes f (N, 4) (NaN where a reason is set), cond_j (N,) = cond_1(J), and the SINGULAR_* bits.
    """
    for i in range(jt.shape[0]):
        J = ((jt[i, 0, 1], jt[i, 0, 2], jt[i, 0, 3], jt[i, 0, 4]), (jt[i, 1, 1], jt[i, 1, 2], jt[i, 1, 3], jt[i, 1, 4]),
             (jt[i, 2, 1], jt[i, 2, 2], jt[i, 2, 3], jt[i, 2, 4]), (jt[i, 3, 1], jt[i, 3, 2], jt[i, 3, 3], jt[i, 3, 4]))
        g = (-actuator_sign * ang[i, Ang.d0, 1], -actuator_sign * ang[i, Ang.d0, 2],
             -actuator_sign * ang[i, Ang.d0, 3], -actuator_sign * ang[i, Ang.d0, 4])
        fi, cj, bits = forces_one(J, g, f10[i], cond_max)
        reason[i] |= bits
        cond_j[i] = cj
        for k in range(4):
            f[i, k] = fi[k] if reason[i] == 0 else math.nan


@njit(cache=CACHE)
def forces(b, q, f10, actuator_sign, cond_max, f, J, g, d0, cond_j, reason):
    """evaluate()'s pass: :func:`pose` and :func:`forces_one` per configuration, nothing stored between.

    q (N, 4) rad, f10 (N,) N. Writes f (N, 4) N (NaN where a reason is set), J (N, 4, 4) m, g (N, 4) =
    -actuator_sign dd0/dq, d0 (N,) m (NaN where a reason is set), cond_j (N,) and reason (N,). A
    configuration with a non-finite angle is NOT_FINITE (its J, g are those of q = 0); an f10 that is not
    a finite number >= 0 is BAD_F10.
    """
    fixed = fixed_points(b)
    for i in range(q.shape[0]):
        q0, q1, q2, q3 = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
        code = 0
        if not (math.isfinite(q0) and math.isfinite(q1) and math.isfinite(q2) and math.isfinite(q3)):
            code = NOT_FINITE
            q0 = q1 = q2 = q3 = 0.0
        fa = f10[i]
        if not (math.isfinite(fa) and fa >= 0.0):
            code |= BAD_F10
            fa = 0.0
        code_p, d0i, S, n, _, _, _ = pose(b, fixed, q0, q1, q2, q3)
        Ji = (j_row(S[0], n[0]), j_row(S[1], n[1]), j_row(S[2], n[2]), j_row(S[3], n[3]))
        gi = (-actuator_sign * d0i[1], -actuator_sign * d0i[2], -actuator_sign * d0i[3], -actuator_sign * d0i[4])
        fi, cj, bits = forces_one(Ji, gi, fa, cond_max)
        code |= code_p | bits
        reason[i] = code
        cond_j[i] = cj
        d0[i] = d0i[0] if code == 0 else math.nan
        for k in range(4):
            f[i, k] = fi[k] if code == 0 else math.nan
            g[i, k] = gi[k]
            for j in range(4):
                J[i, k, j] = Ji[k][j]


@njit(cache=CACHE, parallel=True)
def forces_blocks(b, q, f10, actuator_sign, cond_max, f, J, g, d0, cond_j, reason, n_blocks):
    """:func:`forces` on n_blocks contiguous slices in parallel (numba prange): the same numbers."""
    n = q.shape[0]
    for j in prange(n_blocks):
        lo, hi = j * n // n_blocks, (j + 1) * n // n_blocks
        forces(b, q[lo:hi], f10[lo:hi], actuator_sign, cond_max, f[lo:hi], J[lo:hi], g[lo:hi], d0[lo:hi],
               cond_j[lo:hi], reason[lo:hi])


def run_forces(b: Block, q: np.ndarray, f10: np.ndarray, actuator_sign: float, cond_max: float):
    """(f, J, g, d0, cond_j, reason) of :func:`forces` for q (N, 4), f10 (N,); N >= PARALLEL_MIN runs on all
    of numba's threads."""
    n = q.shape[0]
    f, J, g = np.empty((n, 4)), np.empty((n, 4, 4)), np.empty((n, 4))
    d0, cond_j, reason = np.empty(n), np.empty(n), np.empty(n, dtype=np.uint16)
    _dispatch(forces, forces_blocks, n, (b, np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(f10, dtype=float),
                                         float(actuator_sign), float(cond_max), f, J, g, d0, cond_j, reason))
    return f, J, g, d0, cond_j, reason


@njit(cache=CACHE)
def lu_factor(A, m, piv, tiny=0.0):
    """LU factorisation with partial pivoting of A[:m, :m] in place (piv: the row swaps); False when a
    pivot's magnitude is ``tiny`` or less (0: singular). The one small dense solver of the core, with
    :func:`lu_solve` (here: the closed contacts' forces; sim.engine: the contacts' LCP)."""
    for c in range(m):
        p = c
        for r in range(c + 1, m):
            if abs(A[r, c]) > abs(A[p, c]):
                p = r
        piv[c] = p
        if abs(A[p, c]) <= tiny:
            return False
        if p != c:
            for k in range(m):
                A[c, k], A[p, k] = A[p, k], A[c, k]
        for r in range(c + 1, m):
            A[r, c] /= A[c, c]
            for k in range(c + 1, m):
                A[r, k] -= A[r, c] * A[c, k]
    return True


@njit(cache=CACHE)
def lu_solve(LU, m, piv, x):
    """x[:m] := A^-1 x[:m] with the factors of :func:`lu_factor`."""
    for c in range(m):
        p = piv[c]
        if p != c:
            x[c], x[p] = x[p], x[c]
    for r in range(1, m):
        for k in range(r):
            x[r] -= LU[r, k] * x[k]
    for r in range(m - 1, -1, -1):
        for k in range(r + 1, m):
            x[r] -= LU[r, k] * x[k]
        x[r] /= LU[r, r]


@njit(cache=CACHE)
def _cond1(A, LU, m, piv, x):
    """cond_1(A[:m, :m]) = |A|_1 |A^-1|_1 with the factors LU of :func:`lu_factor` (x: scratch (>= m,))."""
    n_a = 0.0
    n_inv = 0.0
    for b in range(m):
        col = 0.0
        for a in range(m):
            col += abs(A[a, b])
        n_a = max(n_a, col)
        for a in range(m):             # column b of A^-1
            x[a] = 1.0 if a == b else 0.0
        lu_solve(LU, m, piv, x)
        col = 0.0
        for a in range(m):
            col += abs(x[a])
        n_inv = max(n_inv, col)
    return n_a * n_inv


@njit(cache=CACHE)
def _hold(closed, free, preferred, held, taken):
    """One configuration: held[c] = the joint closed contact c balances, the first of preferred[c] (-1
    ends a row) that is free and not taken by an earlier contact; -1 when open or none is left."""
    for j in range(4):
        taken[j] = not free[j]
    for c in range(4):
        held[c] = -1
        if not closed[c]:
            continue
        for p in range(preferred.shape[1]):
            j = preferred[c, p]
            if j < 0:
                break
            if not taken[j]:
                held[c] = j
                taken[j] = True
                break


@njit(cache=CACHE)
def held_joints(closed, free, preferred, held):
    """:func:`_hold` for every configuration of closed, free (N, 4) bool into held (N, 4)."""
    taken = np.empty(4, np.bool_)
    for i in range(closed.shape[0]):
        _hold(closed[i], free[i], preferred, held[i], taken)


@njit(cache=CACHE)
def closed_contacts(J, rhs, closed, free, preferred, cond_max, f, cond, held, reason):
    """The closed contacts' forces (criterion.evaluate_closed), per configuration i of J (N, 4, 4).

    held[i] from :func:`_hold` (a closed contact with no joint left: STOP_LOADED). Then
    J_c^T f_c = rhs[i, held] over the closed contacts, A = J_c^T (joints x contacts) solved by LU with
    partial pivoting; cond[i] = cond_1(A) (1 with no contact closed); above cond_max (or singular)
    SINGULAR_J. Writes f (N, 4) (0 where open), cond, held and the reason bits.
    """
    A = np.empty((4, 4))
    LU = np.empty((4, 4))
    piv = np.empty(4, np.int64)
    x = np.empty(4)
    ci = np.empty(4, np.int64)
    taken = np.empty(4, np.bool_)
    for i in range(J.shape[0]):
        _hold(closed[i], free[i], preferred, held[i], taken)
        m = 0
        loaded_stop = False
        for c in range(4):
            f[i, c] = 0.0
            if not closed[i, c]:
                continue
            if held[i, c] < 0:
                loaded_stop = True
            ci[m] = c
            m += 1
        cond[i] = 1.0
        if m == 0:
            continue
        if loaded_stop:
            reason[i] |= STOP_LOADED
            continue
        for a in range(m):
            for b in range(m):
                A[a, b] = J[i, ci[b], held[i, ci[a]]]
                LU[a, b] = A[a, b]
        c1 = _cond1(A, LU, m, piv, x) if lu_factor(LU, m, piv) else math.inf
        cond[i] = c1
        for a in range(m):
            x[a] = rhs[i, held[i, ci[a]]]
        if not (c1 < cond_max):
            reason[i] |= SINGULAR_J
        else:
            lu_solve(LU, m, piv, x)
        for b in range(m):
            f[i, ci[b]] = x[b]

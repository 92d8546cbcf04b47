"""The paper's closed forms, exactly as printed, one function per symbol.

Each function is named after the paper's symbol and cites its equation label (or, where the paper
gives none, the subsection). They are *not* used by the model: the model is built from the
geometry (geometry.py). test/test_paper_forms.py checks each of them against the geometry or
against its own invariant, and docs/model.md records the verdict: agrees, or fails and why.
All angles in rad, lengths in the unit of the parameters (m here), vectorized over arrays.
"""
from __future__ import annotations

import numpy as np

from .params import FingerParams

# --- Section "Architecture of the new fingers" ----------------------------------------------------


def theta1_home(p: FingerParams) -> float:
    """Eq. theta1: 1/2 acos((-sin^2(eta/2) + cos(alpha)) / cos^2(eta/2))."""
    return 0.5 * np.arccos((-np.sin(p.eta / 2) ** 2 + np.cos(p.alpha)) / np.cos(p.eta / 2) ** 2)


def theta2_home(p: FingerParams) -> float:
    """Eq. theta2: -2 atan(sqrt((-tan(a/2) tan(e/2) - 1) / (tan(a/2) tan(e/2) - 1)))."""
    t = np.tan(p.alpha / 2) * np.tan(p.eta / 2)
    return -2.0 * np.arctan(np.sqrt((-t - 1.0) / (t - 1.0)))


def theta6_home(p: FingerParams) -> float:
    """Eq. theta6: -1/2 acos((2 cos(alpha) + cos(eta) - 1) / (cos(eta) + 1)) - pi/2."""
    return -0.5 * np.arccos((2 * np.cos(p.alpha) + np.cos(p.eta) - 1.0) / (np.cos(p.eta) + 1.0)) - np.pi / 2


def theta7_home(p: FingerParams) -> float:
    """Eq. theta7: pi - delta7."""
    return np.pi - p.delta7


# --- Section "Matrix of the torques J" --------------------------------------------------------------


def m1(p: FingerParams) -> float:
    """Eq. m: m1 = 1/2 acos((cos(eta) - sin^2(alpha/2)) / cos^2(alpha/2))."""
    return 0.5 * np.arccos((np.cos(p.eta) - np.sin(p.alpha / 2) ** 2) / np.cos(p.alpha / 2) ** 2)


def m2(p: FingerParams) -> float:
    """Eq. m: m2 = -m1."""
    return -m1(p)


def theta3_ABC(p: FingerParams, theta2):
    """A, B, C of the theta3 (and theta5) solution, as printed."""
    sa, ca, se, ce = np.sin(p.alpha), np.cos(p.alpha), np.sin(p.eta), np.cos(p.eta)
    A = sa ** 2 * ce * np.cos(theta2) - sa * se * ca
    B = sa ** 2 * np.sin(theta2)
    C = (sa * ce - se * ca * np.cos(theta2)) * sa
    return A, B, C


def theta3(p: FingerParams, theta2):
    """theta3(theta2) as printed: -atan2(B, A) +- acos(C / sqrt(A^2 + B^2)), + for 0 < theta2 < pi."""
    A, B, C = theta3_ABC(p, theta2)
    ac = np.arccos(np.clip(C / np.sqrt(A ** 2 + B ** 2), -1, 1))
    return np.where((theta2 > 0) & (theta2 < np.pi), -np.arctan2(B, A) + ac, -np.arctan2(B, A) - ac)


def theta5(p: FingerParams, theta2):
    """theta5(theta2) as printed: the other sign of the acos (- for theta2 > 0)."""
    A, B, C = theta3_ABC(p, theta2)
    ac = np.arccos(np.clip(C / np.sqrt(A ** 2 + B ** 2), -1, 1))
    return np.where(theta2 > 0, -np.arctan2(B, A) - ac, -np.arctan2(B, A) + ac)


def theta3_domain_ok(p: FingerParams, theta2):
    """True where the printed acos argument C / sqrt(A^2 + B^2) is in [-1, 1]."""
    A, B, C = theta3_ABC(p, theta2)
    return np.abs(C / np.sqrt(A ** 2 + B ** 2)) <= 1.0


def Theta7_f4(p: FingerParams):
    """Theta7/f4 = k4."""
    return p.k4


def Theta6_f4(p: FingerParams, theta7):
    """Theta6/f4 = k4 - l2 cos(delta7 + theta7)."""
    return p.k4 - p.l2 * np.cos(p.delta7 + theta7)


def Theta6_f3(p: FingerParams):
    """Theta6/f3 = k3."""
    return p.k3


def Theta2_f1(p: FingerParams):
    """Theta2/f1 = k1 sin(m1) cos(alpha/2)."""
    return p.k1 * np.sin(m1(p)) * np.cos(p.alpha / 2)


def Theta2_f2(p: FingerParams, Theta2_Theta5):
    """Theta2/f2 = (Theta2/Theta5) k2 sin(m2) cos(alpha/2)."""
    return Theta2_Theta5 * p.k2 * np.sin(m2(p)) * np.cos(p.alpha / 2)


def Theta2_Theta5(p: FingerParams, rho):
    """Theta2/Theta5 = sin(rho) / sin(rho - eta)."""
    return np.sin(rho) / np.sin(rho - p.eta)


def Theta2_Theta3(p: FingerParams, rho_p):
    """Theta2/Theta3 = theta3_dot/theta2_dot = sin(rho') / sin(rho' - alpha)."""
    return np.sin(rho_p) / np.sin(rho_p - p.alpha)


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack([np.stack([c, -s, z, z], -1), np.stack([s, c, z, z], -1),
                     np.stack([z, z, o, z], -1), np.stack([z, z, z, o], -1)], -2)


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack([np.stack([o, z, z, z], -1), np.stack([z, c, -s, z], -1),
                     np.stack([z, s, c, z], -1), np.stack([z, z, z, o], -1)], -2)


def _ry(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack([np.stack([c, z, s, z], -1), np.stack([z, o, z, z], -1),
                     np.stack([-s, z, c, z], -1), np.stack([z, z, z, o], -1)], -2)


def _tr(x=0.0, y=0.0, z=0.0, like=None):
    like = np.zeros(()) if like is None else np.zeros_like(like)
    M = np.broadcast_to(np.eye(4), like.shape + (4, 4)).copy()
    M[..., 0, 3], M[..., 1, 3], M[..., 2, 3] = x, y, z
    return M


def S3_chain(p: FingerParams, theta2, theta3_, theta6):
    """[S3; 1] = Rz(th2) Rx(alpha) Rz(th3) Rx(eta/2) Tz(-z1) Ry(th6) Tz(k3) Ty(q3) [0 0 0 1]^T (R2 frame)."""
    t = np.asarray(theta2, dtype=float)
    M = (_rz(t) @ _rx(p.alpha + 0 * t) @ _rz(theta3_) @ _rx(p.eta / 2 + 0 * t) @ _tr(z=-p.z1, like=t)
         @ _ry(theta6) @ _tr(z=p.k3, like=t) @ _tr(y=p.q3, like=t))
    return M[..., :3, 3]


def S4_chain(p: FingerParams, theta2, theta3_, theta6, theta7):
    """[S4; 1] = ... Ry(th6) Tz(l2) Ry(th7) Tz(k4) Ty(q4) [0 0 0 1]^T, as printed."""
    t = np.asarray(theta2, dtype=float)
    M = (_rz(t) @ _rx(p.alpha + 0 * t) @ _rz(theta3_) @ _rx(p.eta / 2 + 0 * t) @ _tr(z=-p.z1, like=t)
         @ _ry(theta6) @ _tr(z=p.l2, like=t) @ _ry(theta7) @ _tr(z=p.k4, like=t) @ _tr(y=p.q4, like=t))
    return M[..., :3, 3]


def f3_direction(p: FingerParams, theta2, theta3_, theta6):
    """f3 = Rz(th2) Rx(alpha) Rz(th3) Rx(eta/2) Ry(th6) [1 0 0]^T, as printed."""
    t = np.asarray(theta2, dtype=float)
    M = _rz(t) @ _rx(p.alpha + 0 * t) @ _rz(theta3_) @ _rx(p.eta / 2 + 0 * t) @ _ry(theta6)
    return M[..., :3, 0]


def S1_printed(p: FingerParams, theta2):
    """S1x, S1z (R1 frame) as printed."""
    sa2, ca2, se2, ce2 = np.sin(p.alpha / 2), np.cos(p.alpha / 2), np.sin(p.eta / 2), np.cos(p.eta / 2)
    S1x = -p.k1 * sa2 * np.sin(theta2)
    S1z = p.k1 * (-sa2 * se2 * np.cos(theta2) + ca2 * ce2)
    return S1x, S1z


def f1_printed(p: FingerParams, theta2):
    """f1x, f1z (R1 frame) as printed."""
    sa2, ca2, se2, ce2 = np.sin(p.alpha / 2), np.cos(p.alpha / 2), np.sin(p.eta / 2), np.cos(p.eta / 2)
    mm = m1(p)
    f1x = np.sin(mm) * np.cos(theta2) + np.sin(theta2) * ca2 * np.cos(mm)
    f1z = (sa2 * ce2 + se2 * ca2 * np.cos(theta2)) * np.cos(mm) - se2 * np.sin(mm) * np.sin(theta2)
    return f1x, f1z


# --- Section "Matrix of torques ratios T", Loop 1 -----------------------------------------------------


def P6_printed(p: FingerParams, theta2, theta3_):
    """P6 = [P6x, P6y, P6z] as printed (a unit-sphere expression)."""
    sa, ca, se, ce = np.sin(p.alpha), np.cos(p.alpha), np.sin(p.eta), np.cos(p.eta)
    s2, c2, s3, c3 = np.sin(theta2), np.cos(theta2), np.sin(theta3_), np.cos(theta3_)
    P6x = -(ce + 1) * ca / 2 + sa * se * c3 / 2
    P6y = ((ce ** 2 + 1) * sa + se * ca * c3) * c2 / 2 - se * s2 * s3 / 2
    P6z = -((ce + 1) * sa + se * ca * c3) * s2 / 2 - se * s3 * c2 / 2
    return np.stack([P6x, P6y, P6z], -1)


def P6dot_printed(p: FingerParams, theta2, theta3_, theta3dot):
    """dP6/dtheta2 as printed (theta3dot = dtheta3/dtheta2)."""
    sa, ca = np.sin(p.alpha), np.cos(p.alpha)
    se2, ce2 = np.sin(p.eta / 2), np.cos(p.eta / 2)
    s2, c2, s3, c3 = np.sin(theta2), np.cos(theta2), np.sin(theta3_), np.cos(theta3_)
    d = theta3dot
    x = -p.z1 * ((-d * s2 * s3 * ca + d * c2 * c3 - s2 * s3 + ca * c2 * c3) * se2 + sa * ce2 * c2)
    y = -p.z1 * ((d * s2 * c3 + d * s3 * ca * c2 + s2 * ca * c3 + s3 * c2) * se2 + sa * s2 * ce2)
    z = -p.z1 * d * sa * se2 * s3
    return np.stack([x, y, z], -1)


def nu1_printed(p: FingerParams, P6):
    """Eq. nu1: acos((-P6y sin(eta/2) + P6x cos(eta/2)) / cos(eta/2)); NaN outside the acos domain."""
    se2, ce2 = np.sin(p.eta / 2), np.cos(p.eta / 2)
    arg = (-P6[..., 1] * se2 + P6[..., 0] * ce2) / ce2
    with np.errstate(invalid='ignore'):
        return np.arccos(arg)


def psi1_printed(p: FingerParams, P6, nu1):
    """Eq. psi1: -+acos(-P6z / (sin(nu1) cos(eta/2))), sign by P6y."""
    arg = -P6[..., 2] / (np.sin(nu1) * np.cos(p.eta / 2))
    with np.errstate(invalid='ignore'):
        a = np.arccos(arg)
    return np.where(P6[..., 1] > 0, -a, a)


def N1_Theta2_printed(p: FingerParams, P6dot):
    """Eq. N1: N1/Theta2 = -asin((P6x' cos(eta/2) - P6y' sin(eta/2)) / cos(eta/2)); NaN outside [-1, 1].

    P6dot is in m/rad (it carries the factor z1), so the argument of the asin is a length: the
    expression is not dimensionless and, for the table, |argument| > 1 ... or a tiny angle:
    see test_paper_forms.py::test_N1_asin_of_a_velocity.
    """
    se2, ce2 = np.sin(p.eta / 2), np.cos(p.eta / 2)
    arg = (P6dot[..., 0] * ce2 - P6dot[..., 1] * se2) / ce2
    with np.errstate(invalid='ignore'):
        return -np.arcsin(arg)


def N1_Theta2_argument(p: FingerParams, P6dot):
    """The argument of the asin of Eq. N1 (same units as P6dot)."""
    se2, ce2 = np.sin(p.eta / 2), np.cos(p.eta / 2)
    return (P6dot[..., 0] * ce2 - P6dot[..., 1] * se2) / ce2


def psi6_printed(psi1):
    """Eq. psi6: psi1 = -psi6."""
    return -psi1


# --- Loop 2 ---------------------------------------------------------------------------------------


def l2_prime(p: FingerParams, theta7):
    """Eq. l'2: sqrt(c2^2 - 2 c2 l2 cos(theta7) + l2^2) (= |O6 P8| by the law of cosines)."""
    return np.sqrt(p.c2 ** 2 - 2 * p.c2 * p.l2 * np.cos(theta7) + p.l2 ** 2)


def theta6_prime(p: FingerParams, theta7):
    """theta'6: +-acos((l2^2 + l'2^2 - c2^2) / (2 l2 l'2)), + for pi < theta7 < 2 pi."""
    lp = l2_prime(p, theta7)
    a = np.arccos(np.clip((p.l2 ** 2 + lp ** 2 - p.c2 ** 2) / (2 * p.l2 * lp), -1, 1))
    return np.where((theta7 > np.pi) & (theta7 < 2 * np.pi), a, -a)


def l2_second(p: FingerParams, theta6, theta7):
    """Eq. l''2: c2 sin(theta6 + theta7) - l2 sin(theta6), as printed."""
    return p.c2 * np.sin(theta6 + theta7) - p.l2 * np.sin(theta6)


def Z_P6P8(p: FingerParams, theta6, theta7):
    """Eq. l''2 (second line): Z_P6P8 = c2 sin(theta6 + theta7) - l2 sin(theta6): printed identical to l''2."""
    return p.c2 * np.sin(theta6 + theta7) - p.l2 * np.sin(theta6)


def psi5_printed(d, e, f):
    """Eq. psi5: atan2(e, d) - acos(f / sqrt(d^2 + e^2))."""
    with np.errstate(invalid='ignore'):
        return np.arctan2(e, d) - np.arccos(f / np.sqrt(d ** 2 + e ** 2))


# --- Loop 3 ---------------------------------------------------------------------------------------


def z1(p: FingerParams):
    """Eq. moneq4: z1 = l1 cos(eta/2) / (2 sin(alpha/2))."""
    return p.l1 * np.cos(p.eta / 2) / (2 * np.sin(p.alpha / 2))


def l1_prime(p: FingerParams, nu1):
    """Eq. moneq5: l'1 = 2 z1 cos(nu1/2)."""
    return 2 * z1(p) * np.cos(nu1 / 2)


def psi5_prime(nu1, psi5):
    """Eq. moneq6: psi'5 = -nu1/2 - psi5."""
    return -nu1 / 2 - psi5


def psi4(p: FingerParams, psi5p, l1p):
    """Eq. moneq7: psi4 = atan2(B, A) - acos(C / sqrt(A^2 + B^2))."""
    A = 2 * p.b1 * p.c1 - 2 * p.b1 * l1p * np.cos(psi5p)
    B = 2 * p.b1 * l1p * np.sin(psi5p)
    C = p.a1 ** 2 - p.b1 ** 2 - p.c1 ** 2 + 2 * p.c1 * l1p * np.cos(psi5p) - l1p ** 2
    with np.errstate(invalid='ignore'):
        return np.arctan2(B, A) - np.arccos(C / np.sqrt(A ** 2 + B ** 2))


def h2(p: FingerParams, psi4_, psi5p):
    """h2 = -c1 sin(psi4) / sin(psi4 + psi'5)."""
    return -p.c1 * np.sin(psi4_) / np.sin(psi4_ + psi5p)


def Gamma2_Gamma5(h2_, l1p):
    """Gamma2/Gamma5 = h2 / (h2 + l'1)."""
    return h2_ / (h2_ + l1p)


def c1_prime(p: FingerParams, psi6):
    """Eq. c'1: sqrt(c1^2 - 2 c1 z1 cos(psi6) + z1^2), as printed (|V1 P4| needs psi5 there: docs/model.md)."""
    return np.sqrt(p.c1 ** 2 - 2 * p.c1 * z1(p) * np.cos(psi6) + z1(p) ** 2)


def nu1_prime(p: FingerParams, nu1, c1p):
    """Eq. nu'1: -nu1 - acos((-c1^2 + c'1^2 + z1^2) / (2 c'1 z1)) + pi."""
    zz = z1(p)
    return -nu1 - np.arccos(np.clip((-p.c1 ** 2 + c1p ** 2 + zz ** 2) / (2 * c1p * zz), -1, 1)) + np.pi


def psi4_prime(p: FingerParams, nu1p, c1p):
    """Eq. psi'4: atan2(B, A) - acos(C / sqrt(A^2 + B^2))."""
    zz = z1(p)
    A = 2 * p.b1 * c1p - 2 * p.b1 * zz * np.cos(nu1p)
    B = 2 * p.b1 * zz * np.sin(nu1p)
    C = p.a1 ** 2 - p.b1 ** 2 - c1p ** 2 + 2 * c1p * zz * np.cos(nu1p) - zz ** 2
    with np.errstate(invalid='ignore'):
        return np.arctan2(B, A) - np.arccos(C / np.sqrt(A ** 2 + B ** 2))


def h1(c1p, psi4p, nu1p):
    """Eq. 8bis: h1 = -c'1 sin(psi'4) / sin(nu'1 + psi'4)."""
    return -c1p * np.sin(psi4p) / np.sin(nu1p + psi4p)


def Gamma2_N1(p: FingerParams, h1_):
    """Eq. moneq8ter: Gamma2/N1 = -h1 / (h1 + z1)."""
    return -h1_ / (h1_ + z1(p))


def psi2_prime(p: FingerParams, psi5p):
    """Eq. moneq9: psi'2 = atan(B/A) - acos(C / sqrt(A^2 + B^2)) (uses l1, not l'1, as printed)."""
    A = 2 * p.a1 * p.c1 * np.cos(psi5p) - 2 * p.a1 * p.l1
    B = 2 * p.a1 * p.c1 * np.sin(psi5p)
    C = p.a1 ** 2 - p.b1 ** 2 + p.c1 ** 2 - 2 * p.c1 * p.l1 * np.cos(psi5p) + p.l1 ** 2
    with np.errstate(invalid='ignore'):
        return np.arctan(B / A) - np.arccos(C / np.sqrt(A ** 2 + B ** 2))


def psi2(nu1, psi2p):
    """psi2 = psi'2 - nu1/2."""
    return psi2p - nu1 / 2


# --- Loop 4 ---------------------------------------------------------------------------------------


def d0(p: FingerParams, theta1, psi1, psi2_):
    """d0 = sqrt(a0^2 + 2 a0 c0 (sin psi2 sin theta1 cos psi1 + cos psi2 cos theta1) + c0^2)."""
    return np.sqrt(p.a0 ** 2 + 2 * p.a0 * p.c0 * (np.sin(psi2_) * np.sin(theta1) * np.cos(psi1)
                                                  + np.cos(psi2_) * np.cos(theta1)) + p.c0 ** 2)


def F10_ratios(p: FingerParams, theta1, psi1, psi2_):
    """(F10/Gamma2, F10/Gamma1, F10/Theta1) as printed."""
    dd = d0(p, theta1, psi1, psi2_)
    k = p.a0 * p.c0 / dd
    s1, c1, sp1, cp1, sp2, cp2 = (np.sin(theta1), np.cos(theta1), np.sin(psi1), np.cos(psi1),
                                  np.sin(psi2_), np.cos(psi2_))
    F10_Gamma2 = k * (sp2 * c1 - s1 * cp1 * cp2)
    F10_Gamma1 = -k * sp1 * sp2 * s1
    F10_Theta1 = k * (sp2 * cp1 * c1 - s1 * cp2)
    return F10_Gamma2, F10_Gamma1, F10_Theta1


def d0_gradient(p: FingerParams, theta1, psi1, psi2_):
    """Exact partial derivatives of the printed d0 with respect to (psi2, psi1, theta1)."""
    dd = d0(p, theta1, psi1, psi2_)
    k = p.a0 * p.c0 / dd
    s1, c1, sp1, cp1, sp2, cp2 = (np.sin(theta1), np.cos(theta1), np.sin(psi1), np.cos(psi1),
                                  np.sin(psi2_), np.cos(psi2_))
    return (k * (cp2 * s1 * cp1 - sp2 * c1), -k * sp2 * s1 * sp1, k * (sp2 * c1 * cp1 - cp2 * s1))


# --- Loop 2 torque ratios (RSSR, Mazzotti et al. 2017), as printed ---------------------------------


def M_O75(theta6, psi6, l2):
    """Eq. MO75: transfer matrix between the links O7 and P5, as printed."""
    c6, s6, cp, sp = np.cos(theta6), np.sin(theta6), np.cos(psi6), np.sin(psi6)
    z, o = np.zeros_like(c6), np.ones_like(c6)
    return np.stack([np.stack([-c6, -s6 * cp, sp * s6, l2 * o], -1),
                     np.stack([s6, -cp * c6, sp * c6, z], -1),
                     np.stack([z, sp, cp, z], -1),
                     np.stack([z, z, z, o], -1)], -2)


def rssr_O75_def(p: FingerParams, theta6, psi6, theta7):
    """d, e, f of Eq. psi5 for the RSSR (O7, P8, P9, P5) and their printed theta7-derivatives d', e', f'."""
    M = M_O75(theta6, psi6, p.l2)
    s11, s12, s21, s22, X01 = M[..., 0, 0], M[..., 0, 1], M[..., 1, 0], M[..., 1, 1], M[..., 0, 3]
    a2, b2, c2 = p.a2, p.b2, p.c2
    s7, c7 = np.sin(theta7), np.cos(theta7)
    d = -2 * a2 * c2 * s21 * s7 + 2 * a2 * s11 * (X01 - c2 * c7)
    e = -2 * a2 * c2 * s22 * s7 + 2 * a2 * s12 * (X01 - c2 * c7)
    f = -X01 ** 2 + 2 * X01 * c2 * c7 - a2 ** 2 + b2 ** 2 - c2 ** 2
    dp = 2 * a2 * c2 * s11 * s7 - 2 * a2 * c2 * s21 * c7
    ep = 2 * a2 * c2 * s12 * s7 - 2 * a2 * c2 * s22 * c7
    fp = -2 * X01 * c2 * s7
    return d, e, f, dp, ep, fp


def Gamma5_Theta7(p: FingerParams, theta6, psi6, theta7):
    """Eq. moneq: Gamma5/Theta7 = (d' cos psi5 + e' sin psi5 - f') / (d sin psi5 - e cos psi5)."""
    d, e, f, dp, ep, fp = rssr_O75_def(p, theta6, psi6, theta7)
    ps5 = psi5_printed(d, e, f)
    return (dp * np.cos(ps5) + ep * np.sin(ps5) - fp) / (d * np.sin(ps5) - e * np.cos(ps5))


def psi5_O75(p: FingerParams, theta6, psi6, theta7):
    """Eq. psi5 with the d, e, f of the RSSR (O7, P8, P9, P5)."""
    d, e, f, *_ = rssr_O75_def(p, theta6, psi6, theta7)
    return psi5_printed(d, e, f)


def rssr_P65_def(p: FingerParams, theta6, theta7, psi6):
    """d, e, f (and d', e') of the RSSR (P6, P8, P9, P5), Eqs. MP65 and Gamma65, as printed."""
    lpp = l2_second(p, theta6, theta7)
    Z = Z_P6P8(p, theta6, theta7)
    d = 2 * Z * p.a2 * np.ones_like(psi6)
    e = 2 * p.a2 * lpp * np.cos(psi6)
    f = (-Z ** 2 - p.a2 ** 2 + p.b2 ** 2 - lpp ** 2) * np.ones_like(psi6)
    dp = 2 * p.a2 * lpp * np.cos(psi6)
    ep = -2 * p.a2 * lpp * np.sin(psi6)
    return d, e, f, dp, ep


def Gamma5_Gamma6(p: FingerParams, theta6, theta7, psi6):
    """Eq. Gamma65: d e'/(d^2+e^2) - d' e' f / ((d^2+e^2) sqrt(d^2+e^2-f^2))."""
    d, e, f, dp, ep = rssr_P65_def(p, theta6, theta7, psi6)
    r2 = d ** 2 + e ** 2
    with np.errstate(invalid='ignore'):
        return d * ep / r2 - dp * ep * f / (r2 * np.sqrt(r2 - f ** 2))


def psi5_P65(p: FingerParams, theta6, theta7, psi6):
    d, e, f, *_ = rssr_P65_def(p, theta6, theta7, psi6)
    return psi5_printed(d, e, f)

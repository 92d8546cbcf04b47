"""The paper's closed forms, exactly as printed, one function per symbol.

Each function is named after the paper's symbol and cites its equation label (or, where the paper
gives none, the subsection). test/test_paper_forms.py checks each of them against the geometric
model (geometry.py, kernel.py) or against its own invariant, and docs/model.md §3 records the
verdict: agrees, agrees once a named typo is read as meant, or fails and why. Where a verdict names
the reading that holds, it is here too, as ``<symbol>_meant`` (or a keyword), next to the printed form.
The loop closures that agree are used by the kernel itself (Eqs. psi5, moneq5, moneq6, moneq9).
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


def f4_direction(p: FingerParams, theta2, theta3_, theta6, theta7):
    """f4 = Rz(th2) Rx(alpha) Rz(th3) Rx(eta/2) Ry(th6) Ry(th7) [1 0 0]^T, as printed."""
    t = np.asarray(theta2, dtype=float)
    M = _rz(t) @ _rx(p.alpha + 0 * t) @ _rz(theta3_) @ _rx(p.eta / 2 + 0 * t) @ _ry(theta6) @ _ry(theta7)
    return M[..., :3, 0]


def _half_alpha(p: FingerParams, exchanged: bool):
    sa2, ca2 = np.sin(p.alpha / 2), np.cos(p.alpha / 2)
    return (ca2, sa2) if exchanged else (sa2, ca2)


def S1_printed(p: FingerParams, theta2, exchanged: bool = False):
    """S1x, S1z (R1 frame) as printed; ``exchanged``: sin(alpha/2) and cos(alpha/2) exchanged (the
    reading that holds, docs/model.md)."""
    sa2, ca2 = _half_alpha(p, exchanged)
    se2, ce2 = np.sin(p.eta / 2), np.cos(p.eta / 2)
    S1x = -p.k1 * sa2 * np.sin(theta2)
    S1z = p.k1 * (-sa2 * se2 * np.cos(theta2) + ca2 * ce2)
    return S1x, S1z


def f1_printed(p: FingerParams, theta2, exchanged: bool = False):
    """f1x, f1z (R1 frame) as printed, with m1 of Eq. m; ``exchanged`` as in :func:`S1_printed`."""
    sa2, ca2 = _half_alpha(p, exchanged)
    se2, ce2 = np.sin(p.eta / 2), np.cos(p.eta / 2)
    mm = m1(p)
    f1x = np.sin(mm) * np.cos(theta2) + np.sin(theta2) * ca2 * np.cos(mm)
    f1z = (sa2 * ce2 + se2 * ca2 * np.cos(theta2)) * np.cos(mm) - se2 * np.sin(mm) * np.sin(theta2)
    return f1x, f1z


def S2_printed(p: FingerParams, theta5_, exchanged: bool = False):
    """S2x, S2z (R1 frame) as printed, functions of theta5; ``exchanged`` as in :func:`S1_printed`."""
    sa2, ca2 = _half_alpha(p, exchanged)
    se2, ce2 = np.sin(p.eta / 2), np.cos(p.eta / 2)
    S2x = -p.k2 * sa2 * np.sin(theta5_)
    S2z = p.k2 * (sa2 * se2 * np.cos(theta5_) + ca2 * ce2)
    return S2x, S2z


def f2_printed(p: FingerParams, theta5_, exchanged: bool = False):
    """f2x, f2z (R1 frame) as printed, with m2 of Eq. m; ``exchanged`` as in :func:`S1_printed`."""
    sa2, ca2 = _half_alpha(p, exchanged)
    se2, ce2 = np.sin(p.eta / 2), np.cos(p.eta / 2)
    mm = m2(p)
    f2x = np.sin(mm) * np.cos(theta5_) + np.sin(theta5_) * ca2 * np.cos(mm)
    f2z = (sa2 * ce2 - se2 * ca2 * np.cos(theta5_)) * np.cos(mm) + se2 * np.sin(mm) * np.sin(theta5_)
    return f2x, f2z


# --- Section "Matrix of torques ratios T", Loop 1 -----------------------------------------------------


def P6_printed(p: FingerParams, theta2, theta3_):
    """P6 = [P6x, P6y, P6z] as printed (a unit-sphere expression)."""
    sa, ca, se, ce = np.sin(p.alpha), np.cos(p.alpha), np.sin(p.eta), np.cos(p.eta)
    s2, c2, s3, c3 = np.sin(theta2), np.cos(theta2), np.sin(theta3_), np.cos(theta3_)
    P6x = -(ce + 1) * ca / 2 + sa * se * c3 / 2
    P6y = ((ce ** 2 + 1) * sa + se * ca * c3) * c2 / 2 - se * s2 * s3 / 2
    P6z = -((ce + 1) * sa + se * ca * c3) * s2 / 2 - se * s3 * c2 / 2
    return np.stack([P6x, P6y, P6z], -1)


def P6_meant(p: FingerParams, theta2, theta3_):
    """P6 with the factor (cos^2(eta) + 1) of P6y read as (cos(eta) + 1), as in P6z: the midpoint of
    O3O4 on the unit sphere (|P6| = cos(eta/2)), its components being (z, y, x) of the frame R2."""
    sa, ca, se, ce = np.sin(p.alpha), np.cos(p.alpha), np.sin(p.eta), np.cos(p.eta)
    s2, c2, s3, c3 = np.sin(theta2), np.cos(theta2), np.sin(theta3_), np.cos(theta3_)
    P6 = P6_printed(p, theta2, theta3_)
    P6[..., 1] = ((ce + 1) * sa + se * ca * c3) * c2 / 2 - se * s2 * s3 / 2
    return P6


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


def P6dot_meant(p: FingerParams, P6dot):
    """The printed dP6/dtheta2 is dO6/dtheta2 of the point O6 = r P6 (m/rad) in R2's order (x, y, z):
    divided by r and put in P6's order (z, y, x), it is the derivative of :func:`P6_meant`."""
    return P6dot[..., ::-1] / p.r


def nu1_printed(p: FingerParams, P6):
    """Eq. nu1: acos((-P6y sin(eta/2) + P6x cos(eta/2)) / cos(eta/2)); NaN outside the acos domain."""
    se2, ce2 = np.sin(p.eta / 2), np.cos(p.eta / 2)
    arg = (-P6[..., 1] * se2 + P6[..., 0] * ce2) / ce2
    with np.errstate(invalid='ignore'):
        return np.arccos(arg)


def psi1_printed(p: FingerParams, P6, nu1, branch=None):
    """Eq. psi1: -+acos(-P6z / (sin(nu1) cos(eta/2))), - where P6y > 0.

    ``branch``: the quantity whose sign chooses the branch instead of P6y (see :func:`psi1_branch_meant`).
    """
    arg = -P6[..., 2] / (np.sin(nu1) * np.cos(p.eta / 2))
    with np.errstate(invalid='ignore'):
        a = np.arccos(np.clip(arg, -1.0, 1.0))
    return np.where((P6[..., 1] if branch is None else branch) > 0, -a, a)


def psi1_branch_meant(p: FingerParams, P6):
    """The component of P6 along R1y = P1O5, cos(eta/2) P6y + sin(eta/2) P6x: psi1 changes branch
    (passes pi) where it changes sign, not where P6y (its component along R2's y) does."""
    return np.cos(p.eta / 2) * P6[..., 1] + np.sin(p.eta / 2) * P6[..., 0]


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


def N1_Theta2_meant(p: FingerParams, P6dot, nu1):
    """dnu1/dtheta2 of Eq. nu1: -(P6x' cos(eta/2) - P6y' sin(eta/2)) / (cos(eta/2) sin(nu1)), P6dot the
    derivative of :func:`P6_meant` (:func:`P6dot_meant`); Eq. N1 prints -asin of the numerator."""
    return -N1_Theta2_argument(p, P6dot) / np.sin(nu1)


def Gamma1_Theta2_printed(p: FingerParams, P6, P6dot, nu1, N1, branch=None):
    """Eq. Gamma1: Gamma1/Theta2 = Gamma6/Theta2 = -+(N1 P6z cos(nu1) - P6z' sin(nu1)) /
    (sin^2(nu1) cos(eta/2) sqrt(1 - P6z^2 / (sin^2(nu1) cos^2(eta/2)))), - where P6y > 0.

    N1 is the printed N1/Theta2 (nu1's derivative); ``branch`` as in :func:`psi1_printed`.
    """
    s, ce2 = np.sin(nu1), np.cos(p.eta / 2)
    with np.errstate(invalid='ignore', divide='ignore'):
        val = (N1 * P6[..., 2] * np.cos(nu1) - P6dot[..., 2] * s) / (
            s ** 2 * ce2 * np.sqrt(1.0 - P6[..., 2] ** 2 / (s ** 2 * ce2 ** 2)))
    return np.where((P6[..., 1] if branch is None else branch) > 0, -val, val)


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


def Z_P6P8_meant(p: FingerParams, theta6, theta7):
    """Z_P6P8 as the RSSR (P6, P8, P7, P5) needs it, the component of P8P6 along the P6 axis O6 -> C:
    c2 cos(theta6 + theta7) - l2 cos(theta6) (printed with sin, identical to l''2)."""
    return p.c2 * np.cos(theta6 + theta7) - p.l2 * np.cos(theta6)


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





def nu1_prime(p: FingerParams, nu1, c1p, side=1.0):
    """Eq. nu'1: -nu1 - acos((-c1^2 + c'1^2 + z1^2) / (2 c'1 z1)) + pi (``side`` multiplies the acos
    term: printed +1; -1 is the reading where P4 has crossed the line C P5)."""
    zz = z1(p)
    return -nu1 - side * np.arccos(np.clip((-p.c1 ** 2 + c1p ** 2 + zz ** 2) / (2 * c1p * zz), -1, 1)) + np.pi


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


def psi2_prime(p: FingerParams, psi5p, ground=None):
    """Eq. moneq9: psi'2 = atan(B/A) - acos(C / sqrt(A^2 + B^2)) with the printed ground l1 (``ground``:
    another ground length)."""
    L = p.l1 if ground is None else ground
    A = 2 * p.a1 * p.c1 * np.cos(psi5p) - 2 * p.a1 * L
    B = 2 * p.a1 * p.c1 * np.sin(psi5p)
    C = p.a1 ** 2 - p.b1 ** 2 + p.c1 ** 2 - 2 * p.c1 * L * np.cos(psi5p) + L ** 2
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


def rssr_P65_def(p: FingerParams, theta6, theta7, psi6, Z=None):
    """d, e, f (and d', e') of the RSSR (P6, P8, P9, P5), Eqs. MP65 and Gamma65, as printed
    (``Z``: a Z_P6P8 other than the printed one, e.g. :func:`Z_P6P8_meant`)."""
    lpp = l2_second(p, theta6, theta7)
    Z = Z_P6P8(p, theta6, theta7) if Z is None else Z
    d = 2 * Z * p.a2 * np.ones_like(psi6)
    e = 2 * p.a2 * lpp * np.cos(psi6)
    f = (-Z ** 2 - p.a2 ** 2 + p.b2 ** 2 - lpp ** 2) * np.ones_like(psi6)
    dp = 2 * p.a2 * lpp * np.cos(psi6)
    ep = -2 * p.a2 * lpp * np.sin(psi6)
    return d, e, f, dp, ep


def Gamma5_Gamma6(p: FingerParams, theta6, theta7, psi6, Z=None):
    """Eq. Gamma65: d e'/(d^2+e^2) - d' e' f / ((d^2+e^2) sqrt(d^2+e^2-f^2))."""
    d, e, f, dp, ep = rssr_P65_def(p, theta6, theta7, psi6, Z)
    r2 = d ** 2 + e ** 2
    with np.errstate(invalid='ignore'):
        return d * ep / r2 - dp * ep * f / (r2 * np.sqrt(r2 - f ** 2))


def psi5_P65(p: FingerParams, theta6, theta7, psi6, Z=None):
    """Eq. psi5 with the d, e, f of M_P65."""
    d, e, f, *_ = rssr_P65_def(p, theta6, theta7, psi6, Z)
    return psi5_printed(d, e, f)


def rssr_O65_def(p: FingerParams, theta6, psi6, theta7):
    """d, e, f, d', e' of the RSSR (O6, P8, P7, P5) of Eq. Gamma5Theta6: the crank O6P8 = l'2 at
    theta6 + theta'6 from O6 -> C, M_O65 = Rot_x(psi6). d, e, d', e' as printed; f is not printed and is
    derived as the paper derives the f of M_O75 (with X01 = 0 and the crank l'2): b2^2 - a2^2 - l'2^2."""
    lp = l2_prime(p, theta7)
    a = theta6 + theta6_prime(p, theta7)
    d = -2 * p.a2 * lp * np.cos(a)
    e = -2 * p.a2 * lp * np.cos(psi6) * np.sin(a)
    f = (p.b2 ** 2 - p.a2 ** 2 - lp ** 2) * np.ones_like(a)
    dp = 2 * p.a2 * lp * np.sin(a)
    ep = -2 * p.a2 * lp * np.cos(psi6) * np.cos(a)
    return d, e, f, dp, ep


def psi5_O65(p: FingerParams, theta6, psi6, theta7):
    """Eq. psi5 with the d, e, f of the RSSR (O6, P8, P7, P5)."""
    d, e, f, *_ = rssr_O65_def(p, theta6, psi6, theta7)
    return psi5_printed(d, e, f)


def Gamma5_Theta6(p: FingerParams, theta6, psi6, theta7):
    """Eq. Gamma5Theta6: (-d' cos(psi5) - e' sin(psi5)) / (d sin(psi5) - e cos(psi5)), psi5 of its own RSSR."""
    d, e, f, dp, ep = rssr_O65_def(p, theta6, psi6, theta7)
    ps5 = psi5_printed(d, e, f)
    return (-dp * np.cos(ps5) - ep * np.sin(ps5)) / (d * np.sin(ps5) - e * np.cos(ps5))


# --- Section "Evaluation of matrix T": the first row of T as printed --------------------------------

#: The readings that make the printed first row of T equal the model's -dd0/dq (docs/model.md §3),
#: each a verdict of its own: drop one and the row no longer holds.
T_ROW_FIXES = (
    'P6_cos_eta',            # P6y: (cos^2(eta) + 1) read (cos(eta) + 1)                  (P6_meant)
    'P6dot_frame',           # dP6/dtheta2 is dO6/dtheta2 in R2's order: / r, (z, y, x)  (P6dot_meant)
    'N1_asin',               # Eq. N1: -asin(x) read -x / sin(nu1)                       (N1_Theta2_meant)
    'psi1_branch',           # Eq. psi1 / Gamma1: branch by P6's R1y component, not P6y  (psi1_branch_meant)
    'Gamma1_Theta2_sign',    # Eq. Gamma1 is -dpsi1/dtheta2
    'Z_P6P8_cos',            # Z_P6P8 with cos, not sin                                  (Z_P6P8_meant)
    'c1_prime_psi5',         # Eq. c'1: psi5 where psi6 is printed
    'nu1_prime_side',        # Eq. nu'1: the acos term signed by the side of P4 from C P5
    'F10_Gamma2_sign',       # F10/Gamma2 is -dd0/dpsi2
    'Gamma2_Gamma5_sign',    # Gamma2/Gamma5 = h2/(h2 + l'1) is dpsi'2/dpsi'5 = -dpsi2/dpsi5
    'Gamma2_Theta6_is_Gamma5_Theta6',  # T[0, 2] is printed with Gamma2/Theta6 for Gamma5/Theta6
    'Gamma5_Theta6_sign',    # Eq. Gamma5Theta6 is -dpsi5/dtheta6
)


def T_first_row(p: FingerParams, q, psi1, psi2_, psi5, psi6, nu1, p4_side, fixes=T_ROW_FIXES):
    """[-F10/Theta1, -F10/Theta2, -Gamma2/Theta6 Gamma2/Gamma5 F10/Gamma2, -Gamma5/Theta7 Gamma2/Gamma5 F10/Gamma2]
    (Eq. "Evaluation of matrix T"), every ratio from its own printed form, on the angles given.

    q (..., 4) = (theta1, theta2, theta6, theta7); psi1, psi2, psi5, psi6, nu1 the model's angles (the
    loop closures they are printed with agree); p4_side = +1 where P4 is on the side of C P5 towards
    P2, -1 beyond (used by 'nu1_prime_side'). ``fixes``: the readings of :data:`T_ROW_FIXES` applied.
    F10/Theta2 = Gamma1/Theta2 F10/Gamma1 + N1/Theta2 Gamma2/N1 F10/Gamma2
    + Gamma6/Theta2 Gamma5/Gamma6 Gamma2/Gamma5 F10/Gamma2, with Gamma6/Theta2 = Gamma1/Theta2 (Eq. Gamma1).
    """
    unknown = set(fixes) - set(T_ROW_FIXES)
    if unknown:
        raise ValueError(f'unknown fixes: {sorted(unknown)}')
    fx = set(fixes)
    th1, th2, th6, th7 = (np.asarray(q, float)[..., j] for j in range(4))
    sign = lambda name: -1.0 if name in fx else 1.0  # noqa: E731
    # Loop 4
    F10_Gamma2, F10_Gamma1, F10_Theta1 = F10_ratios(p, th1, psi1, psi2_)
    F10_Gamma2 = sign('F10_Gamma2_sign') * F10_Gamma2
    # Loop 1
    th3 = theta3(p, th2)
    P6 = P6_meant(p, th2, th3) if 'P6_cos_eta' in fx else P6_printed(p, th2, th3)
    h = 1e-6
    dth3 = (theta3(p, th2 + h) - theta3(p, th2 - h)) / (2 * h)
    P6dot = P6dot_printed(p, th2, th3, dth3)
    if 'P6dot_frame' in fx:
        P6dot = P6dot_meant(p, P6dot)
    N1_Theta2 = N1_Theta2_meant(p, P6dot, nu1) if 'N1_asin' in fx else N1_Theta2_printed(p, P6dot)
    branch = psi1_branch_meant(p, P6) if 'psi1_branch' in fx else None
    Gamma1_Theta2 = sign('Gamma1_Theta2_sign') * Gamma1_Theta2_printed(p, P6, P6dot, nu1, N1_Theta2, branch)
    # Loop 2
    Gamma5_Gamma6_ = Gamma5_Gamma6(p, th6, th7, psi6, Z_P6P8_meant(p, th6, th7) if 'Z_P6P8_cos' in fx else None)
    Gamma5_Theta7_ = Gamma5_Theta7(p, th6, psi6, th7)
    # Loop 3
    l1p = l1_prime(p, nu1)
    psi5p = psi5_prime(nu1, psi5)
    Gamma2_Gamma5_ = sign('Gamma2_Gamma5_sign') * Gamma2_Gamma5(h2(p, psi4(p, psi5p, l1p), psi5p), l1p)
    c1p = c1_prime(p, psi5 if 'c1_prime_psi5' in fx else psi6)
    nu1p = nu1_prime(p, nu1, c1p, p4_side if 'nu1_prime_side' in fx else 1.0)
    Gamma2_N1_ = Gamma2_N1(p, h1(c1p, psi4_prime(p, nu1p, c1p), nu1p))
    if 'Gamma2_Theta6_is_Gamma5_Theta6' in fx:
        first6 = sign('Gamma5_Theta6_sign') * Gamma5_Theta6(p, th6, psi6, th7)
    else:
        first6 = Gamma2_Gamma5_      # Gamma2/Theta6 is no ratio of the paper; the nearest printed one
    with np.errstate(invalid='ignore'):
        F10_Theta2 = (Gamma1_Theta2 * F10_Gamma1 + N1_Theta2 * Gamma2_N1_ * F10_Gamma2
                      + Gamma1_Theta2 * Gamma5_Gamma6_ * Gamma2_Gamma5_ * F10_Gamma2)
    return np.stack([-F10_Theta1, -F10_Theta2, -first6 * Gamma2_Gamma5_ * F10_Gamma2,
                     -Gamma5_Theta7_ * Gamma2_Gamma5_ * F10_Gamma2], -1)

"""Geometry of one finger: every joint point as a function of q = (theta1, theta2, theta6, theta7).

Frame of the finger (F), origin at the centre C of the spherical mechanism (the paper's G_i):
x_F is the closing direction (towards the workpiece), y_F the flexion axis, z_F along the extended
finger. The construction, its conventions and where each deviates from the printed paper are in
docs/model.md; in short:

* O1: flexion axis, parallel to y_F through (0, 0, -h1); theta1 turns the proximal body B1 about it.
  theta1 = theta1_home (Eq. theta1) is the straight finger.
* Spherical parallelogram on B1, centre C, radius r (chord O2O3 = O4O5 = l1): ground link O2O5
  (arc eta) fixed to B1, input link O2O3 (arc alpha) turned by theta2, coupler O3O4 (arc eta),
  output link O5O4 (arc alpha). theta2 is the signed angle at O2, about the axis O2->C, from plane
  (C,O2,O5) to plane (C,O2,O3) (the paper's R2 frame has z = O2C). At theta2_home (Eq. theta2) the
  quadrilateral is the spherical rectangle. Assembly mode: parallelogram mode, kept by sign.
* O6 = midpoint of chord O3O4 (so |C O6| = z1, Eq. moneq4); the intermediate joint axis is the
  chord direction O3->O4; theta6 is the angle, about that axis, from O6->C to O6->O7.
* O7 = O6 + l2 d6; the distal phalanx is turned by phi7 = theta7 + delta7 - pi from the intermediate
  (theta7 is the paper's angle between O7O6 and O7P8; straight finger at theta7 = pi - delta7).
* Contacts: S1 on O2O3 at k1 from O2, S2 on O5O4 at k2 from O5, force directions tilted by m1, m2
  (Eq. m) from the radial direction, out of the link planes; S3, S4 on the phalanges at k3, k4.
* Transmission (Loops 1-4): P1, P6 = chord midpoints of O2O3, O4O5 (revolutes about CP1, CP6);
  the virtual link V1 at C is normal to plane Pi = (P1, C, P6); nu1 = angle P1-C-P6.
  P2 = -z1 p1 and P5 = +z1 p6 (unit vectors p1, p6 along CP1, CP6) are revolutes normal to Pi.
  Loop 2 (RSSR): rocker P5P7 (a2, angle psi5 from P5->C about n_Pi, standing off Pi by the angle
  KAPPA5), rod P7P8 (b2), crank O7P8
  (c2) on the distal phalanx. Loop 3 (4R in Pi): rocker arm P5P4 (c1, rigid with P5P7 at angle
  gamma5), rod P4P3 (b1), lever P2P3 (a1, angle psi2). Loop 4: lever P2P11 (c0, rigid with P2P3,
  along P2P3) and the prismatic actuator P10 between P11 and the palm point P9; its length
  is d0 (a0 at home).

All functions are vectorized over leading axes and carry exact derivatives (forward-mode AD).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from . import dual as ad
from .dual import Dual, Vec3
from .reasons import Reason

if TYPE_CHECKING:
    from .params import FingerParams

# Tolerances of the validity mask (documented in docs/model.md).
ASSEMBLY_TOL = 1e-6   # |sin| of the spherical four-bar's transmission below this: assembly-mode change
# The ball joint P7 of the Loop 2 rocker stands off plane Pi by a2 sin(KAPPA5), towards the
# phalanges: with P7 in Pi the RSSR cannot close (P8 is 71 mm off Pi at home, b2 = 58 mm).
KAPPA5 = math.pi / 4


# ------------------------------------------------------------------------------------------------
# Home configuration (paper's closed forms, Eqs. theta1, theta2, theta6, theta7 and m).
# ------------------------------------------------------------------------------------------------
def arc_between_eta_midpoints(alpha: float, eta: float) -> float:
    """rad, arc between the midpoints of the two eta sides of the spherical rectangle (= 2 theta1_home)."""
    return math.acos((math.cos(alpha) - math.sin(eta / 2) ** 2) / math.cos(eta / 2) ** 2)


def arc_between_alpha_midpoints(alpha: float, eta: float) -> float:
    """rad, arc between the midpoints of the two alpha sides of the spherical rectangle (= 2 m1)."""
    return math.acos((math.cos(eta) - math.sin(alpha / 2) ** 2) / math.cos(alpha / 2) ** 2)


@dataclass(frozen=True)
class Home:
    """Home (straight, neutral) configuration, rad."""

    theta1: float
    theta2: float
    theta6: float
    theta7: float
    m1: float
    m2: float

    @property
    def q(self) -> np.ndarray:
        return np.array([self.theta1, self.theta2, self.theta6, self.theta7])


def home(p: 'FingerParams') -> Home:
    x = arc_between_eta_midpoints(p.alpha, p.eta)
    y = arc_between_alpha_midpoints(p.alpha, p.eta)
    t = math.tan(p.alpha / 2) * math.tan(p.eta / 2)
    return Home(
        theta1=x / 2,                       # Eq. theta1 (as printed)
        theta2=-math.acos(-t),              # Eq. theta2 (as printed, = -2 atan(sqrt((-t-1)/(t-1))))
        theta6=x / 2 + math.pi / 2,         # Eq. theta6 with its sign corrected (docs/model.md)
        theta7=math.pi - p.delta7,          # Eq. theta7 (as printed)
        m1=y / 2,                           # Eq. m (as printed)
        m2=-y / 2,
    )


# ------------------------------------------------------------------------------------------------
# Layout constants: everything that is fixed on a body, derived once per parameter set.
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Layout:
    """Body-fixed vectors of the spherical mechanism (B1 frame at home) and design constants."""

    u2: np.ndarray        # unit, C->O2 (fixed on B1)
    u5: np.ndarray        # unit, C->O5 (fixed on B1)
    sigma4: float         # assembly-mode sign of the spherical four-bar (parallelogram mode)
    gamma5: float         # rad, angle between the rocker arms P5P7 and P5P4
    sigma3: float         # branch sign of Loop 3 (position of P3)
    gamma2: float         # rad, angle between the levers P2P3 and P2P11
    p9: np.ndarray        # m, palm-fixed actuator anchor P9 (F frame)
    actuator_sign: float  # +1: f10 > 0 pulls (d0 shortens when closing), -1: pushes


@lru_cache(maxsize=64)
def layout(p: 'FingerParams') -> Layout:
    """Construct the body-fixed layout from the parameters (rules in docs/model.md)."""
    h = home(p)
    x = 2 * h.theta1
    X, Y, Z = np.eye(3)
    m25 = math.cos(x / 2) * X - math.sin(x / 2) * Z
    ce, se = math.cos(p.eta / 2), math.sin(p.eta / 2)
    u2 = ce * m25 - se * Y
    u5 = ce * m25 + se * Y
    # The parallelogram mode puts O4 on the side of (u3 x u5) that the rectangle has at home.
    m34 = math.cos(x / 2) * X + math.sin(x / 2) * Z
    u3h, u4h = ce * m34 - se * Y, ce * m34 + se * Y
    sigma4 = float(np.sign(np.dot(u4h, np.cross(u3h, u5))))
    lay = Layout(u2=u2, u5=u5, sigma4=sigma4, gamma5=0.0, sigma3=1.0, gamma2=0.0,
                 p9=np.zeros(3), actuator_sign=1.0)
    psi5h = float(_geometry(p, lay, h.q, stop='loop2').psi5.v)
    # Rocker arm P5P4 perpendicular to the ground line P5->C at home (best transmission angle).
    lay = replace(lay, gamma5=math.pi / 2 - psi5h)
    g = _geometry(p, lay, h.q, stop='loop3')
    lever = g.P11.value() - g.P2.value()
    lever /= np.linalg.norm(lever)
    # Actuator perpendicular to the lever P2P11 in plane Pi at home, anchored a0 away on the palm.
    lay = replace(lay, p9=g.P11.value() + p.a0 * np.cross(g.n_pi.value(), lever))
    # f10 > 0 must close the finger: pull when closing theta1 shortens d0, push otherwise.
    dd0 = float(_geometry(p, lay, h.q).d0.d[..., 0])
    return replace(lay, actuator_sign=1.0 if dd0 <= 0.0 else -1.0)


# ------------------------------------------------------------------------------------------------
# The geometry itself.
# ------------------------------------------------------------------------------------------------
@dataclass
class FingerGeometry:
    """Joint points (m, F frame), directions, loop variables and the validity reason per configuration."""

    O1: Vec3
    O2: Vec3
    O3: Vec3
    O4: Vec3
    O5: Vec3
    O6: Vec3
    O7: Vec3
    P1: Vec3
    P2: Vec3
    P3: Vec3 | None
    P4: Vec3 | None
    P5: Vec3
    P6: Vec3
    P7: Vec3
    P8: Vec3
    P9: Vec3 | None
    P11: Vec3 | None
    S: tuple[Vec3, Vec3, Vec3, Vec3]   # contact points S1..S4
    n: tuple[Vec3, Vec3, Vec3, Vec3]   # unit force directions of the finger on the workpiece
    n_pi: Vec3                         # unit normal of plane Pi = (P1, C, P6) (axis of V1)
    nu1: Dual                          # rad, angle P1-C-P6
    psi1: Dual                         # rad, turn of the P1 revolute (from the link-plane normal to n_Pi)
    psi6: Dual                         # rad, same for P6
    psi5: Dual                         # rad, Loop 2 rocker angle
    psi2: Dual | None                  # rad, Loop 3 lever angle
    theta3: Dual                       # rad, angle of the spherical quadrilateral at O3
    theta5: Dual                       # rad, angle at O5
    d0: Dual | None                    # m, actuator length |P9 P11|
    reason: np.ndarray                 # Reason bit mask per configuration (0 = valid)


def _rot_y(v: Vec3, c: Dual, s: Dual, origin: np.ndarray) -> Vec3:
    """Rotate the point v about the axis through ``origin`` parallel to y_F (z_F turns towards x_F)."""
    ox, oy, oz = origin
    x, z = v.x - ox, v.z - oz
    return Vec3(c * x + s * z + ox, v.y, c * z - s * x + oz)


def _rot_y_dir(v: Vec3, c: Dual, s: Dual) -> Vec3:
    return Vec3(c * v.x + s * v.z, v.y, c * v.z - s * v.x)


def _signed_angle(a: Vec3, b: Vec3, axis: Vec3) -> Dual:
    """Signed angle from a to b about the unit ``axis`` (a, b orthogonal to it or not)."""
    return ad.arctan2(a.cross(b).dot(axis), a.dot(b))


def _geometry(p: 'FingerParams', lay: Layout, q: np.ndarray, stop: str | None = None) -> FingerGeometry:
    """The geometry; ``stop`` = 'loop2' or 'loop3' ends after that loop (used by :func:`layout`)."""
    q = np.asarray(q, dtype=float)
    if q.shape[-1] != 4:
        raise ValueError(f'q must have shape (..., 4), got {q.shape}')
    th1, th2, th6, th7 = Dual.seed(q)
    n = 4
    shape = q.shape[:-1]
    reason = np.zeros(shape, dtype=np.uint16)
    hm = home(p)
    r = p.r
    ca, sa = math.cos(p.alpha), math.sin(p.alpha)
    ce = math.cos(p.eta)

    def const(v: np.ndarray) -> Vec3:
        return Vec3.const(np.broadcast_to(v, shape + (3,)), n)

    u2, u5 = const(lay.u2), const(lay.u5)

    # --- spherical four-bar: O3 from theta2 ----------------------------------------------------
    t25 = (u5 - u2.scale(ce)).scale(1.0 / math.sin(p.eta))       # tangent at O2 towards O5
    w = -u2                                                      # axis O2 -> C
    t23 = t25.scale(ad.cos(th2)) + w.cross(t25).scale(ad.sin(th2))
    u3 = u2.scale(ca) + t23.scale(sa)
    # O4: arc eta from O3 and arc alpha from O5, parallelogram assembly mode (sign sigma4).
    g = u3.dot(u5)
    one_g2 = 1.0 - g * g
    bad_g = one_g2.v < ASSEMBLY_TOL ** 2
    one_g2 = ad.where(bad_g, Dual.const(np.ones(shape), n), one_g2)
    xa = (ce - g * ca) / one_g2
    ya = (ca - g * ce) / one_g2
    z2 = (1.0 - xa * xa - ya * ya - 2.0 * xa * ya * g) / one_g2
    reason |= np.where(z2.v < 0, Reason.CLOSURE_SPHERICAL, 0).astype(np.uint16)
    reason |= np.where(bad_g | (np.abs(z2.v) < ASSEMBLY_TOL ** 2), Reason.ASSEMBLY_MODE, 0).astype(np.uint16)
    za = ad.sqrt(z2) * lay.sigma4
    u4 = u3.scale(xa) + u5.scale(ya) + u3.cross(u5).scale(za)

    O2, O3, O4, O5 = u2.scale(r), u3.scale(r), u4.scale(r), u5.scale(r)
    # angles of the quadrilateral at O3 and O5 (for the paper's theta3, theta5)
    t32 = (u2 - u3.scale(ca)).unit()
    t34 = (u4 - u3.scale(ce)).unit()
    theta3 = _signed_angle(t32, t34, -u3)
    t52 = (u2 - u5.scale(ce)).unit()
    t54 = (u4 - u5.scale(ca)).unit()
    theta5 = _signed_angle(t52, t54, -u5)

    # --- coupler, intermediate and distal phalanges ---------------------------------------------
    O6 = (O3 + O4).scale(0.5)
    yc = (u4 - u3).unit()
    zc = -(u3 + u4).unit()
    xc = yc.cross(zc)
    d6 = zc.scale(ad.cos(th6)) + xc.scale(ad.sin(th6))
    a7 = th6 + th7 + (p.delta7 - math.pi)
    d7 = zc.scale(ad.cos(a7)) + xc.scale(ad.sin(a7))
    a8 = a7 - p.delta7
    e8 = zc.scale(ad.cos(a8)) + xc.scale(ad.sin(a8))
    O7 = O6 + d6.scale(p.l2)
    P8 = O7 + e8.scale(p.c2)
    n3 = yc.cross(d6)
    n4 = yc.cross(d7)
    S3 = O6 + d6.scale(p.k3) + n3.scale(p.q3)
    S4 = O7 + d7.scale(p.k4) + n4.scale(p.q4)

    # --- contacts on the spherical links ------------------------------------------------------
    p1 = (u2 + u3).unit()
    p6 = (u5 + u4).unit()
    b1 = u3.cross(u2).unit()
    b2 = u4.cross(u5).unit()
    n1 = p1.scale(math.cos(hm.m1)) + b1.scale(math.sin(hm.m1))
    n2 = p6.scale(math.cos(hm.m2)) + b2.scale(math.sin(hm.m2))
    S1 = O2 + (O3 - O2).unit().scale(p.k1) + n1.scale(p.q1)
    S2 = O5 + (O4 - O5).unit().scale(p.k2) + n2.scale(p.q2)

    # --- Loop 1: virtual mechanism (P1, V1, P6) -----------------------------------------------
    P1 = (O2 + O3).scale(0.5)
    P6 = (O4 + O5).scale(0.5)
    n_pi = p1.cross(p6).unit()
    cos_nu = p1.dot(p6)
    nu1 = ad.arccos(cos_nu)
    psi1 = _signed_angle(b1, n_pi, p1)
    psi6 = _signed_angle(b2, n_pi, p6)
    P2 = p1.scale(-p.z1)
    P5 = p6.scale(p.z1)

    # --- Loop 2: RSSR P5 (revolute, axis n_Pi) - P7 - P8 - O7 -----------------------------------
    P3 = P4 = P9 = P11 = None
    psi2 = d0 = None
    e_r = -p6                          # P5 -> C
    e_t = n_pi.cross(e_r)
    D = P8 - P5
    dd = D.dot(e_r)
    ee = D.dot(e_t)
    ck, sk = math.cos(KAPPA5), math.sin(KAPPA5)
    ff = ((D.dot(D) + p.a2 ** 2 - p.b2 ** 2) * (0.5 / p.a2) - D.dot(n_pi) * sk) * (1.0 / ck)
    rho = ad.sqrt(dd * dd + ee * ee)
    ratio = ff / rho
    reason |= np.where(np.abs(ratio.v) > 1.0, Reason.CLOSURE_LOOP2, 0).astype(np.uint16)
    psi5 = ad.arctan2(ee, dd) - ad.arccos(ratio)       # Eq. psi5 branch ("atan2(e,d) - acos")
    P7 = P5 + (e_r.scale(ad.cos(psi5) * ck) + e_t.scale(ad.sin(psi5) * ck) + n_pi.scale(sk)).scale(p.a2)
    if stop != 'loop2':
        # --- Loop 3: 4R in plane Pi: P5 - P4 - P3 - P2 ---------------------------------------
        b5 = psi5 + lay.gamma5
        P4 = P5 + (e_r.scale(ad.cos(b5)) + e_t.scale(ad.sin(b5))).scale(p.c1)
        D3 = P4 - P2
        L = D3.norm()
        e3 = D3.scale(1.0 / L)
        e3p = n_pi.cross(e3)
        cb = (p.a1 ** 2 + L * L - p.b1 ** 2) / (L * (2.0 * p.a1))
        reason |= np.where(np.abs(cb.v) > 1.0, Reason.CLOSURE_LOOP3, 0).astype(np.uint16)
        beta = ad.arccos(cb)
        lever3 = e3.scale(ad.cos(beta)) + e3p.scale(ad.sin(beta) * lay.sigma3)
        P3 = P2 + lever3.scale(p.a1)
        psi2 = _signed_angle(p1, lever3, n_pi)
        # --- Loop 4: actuator lever P2P11 and prismatic P10 ----------------------------------
        cg, sg = math.cos(lay.gamma2), math.sin(lay.gamma2)
        lever11 = lever3.scale(cg) + n_pi.cross(lever3).scale(sg)
        P11 = P2 + lever11.scale(p.c0)

    # --- flexion theta1 about O1: everything above is in B1, turn it into F ---------------------
    O1 = np.array([0.0, 0.0, -p.h1])
    phi1 = th1 - hm.theta1
    c1, s1 = ad.cos(phi1), ad.sin(phi1)

    def P(v: Vec3 | None) -> Vec3 | None:
        return None if v is None else _rot_y(v, c1, s1, O1)

    def Dn(v: Vec3) -> Vec3:
        return _rot_y_dir(v, c1, s1)

    P11f = P(P11)
    P9v = None
    if P11f is not None:
        P9v = const(lay.p9)
        diff = P11f - P9v
        d0 = diff.norm()
    return FingerGeometry(
        O1=const(O1), O2=P(O2), O3=P(O3), O4=P(O4), O5=P(O5), O6=P(O6), O7=P(O7),
        P1=P(P1), P2=P(P2), P3=P(P3), P4=P(P4), P5=P(P5), P6=P(P6), P7=P(P7), P8=P(P8),
        P9=P9v, P11=P11f,
        S=(P(S1), P(S2), P(S3), P(S4)), n=(Dn(n1), Dn(n2), Dn(n3), Dn(n4)),
        n_pi=Dn(n_pi), nu1=nu1, psi1=psi1, psi6=psi6, psi5=psi5, psi2=psi2,
        theta3=theta3, theta5=theta5, d0=d0, reason=reason,
    )


def geometry(p: 'FingerParams', q: np.ndarray) -> FingerGeometry:
    """Finger geometry at configurations ``q`` of shape (..., 4): (theta1, theta2, theta6, theta7), rad."""
    return _geometry(p, layout(p), q)


def check_home_closures(p: 'FingerParams') -> None:
    """Raise ParameterError when a loop does not close at the home configuration."""
    from .params import ParameterError
    try:
        lay = layout(p)
    except (ValueError, FloatingPointError, ZeroDivisionError) as exc:  # pragma: no cover - defensive
        raise ParameterError('alpha', f'the spherical mechanism has no home configuration: {exc}') from None
    g = _geometry(p, lay, home(p).q)
    code = int(g.reason)
    if code & Reason.CLOSURE_SPHERICAL:
        raise ParameterError('eta', 'the spherical four-bar (alpha, eta) does not close at home')
    if code & Reason.CLOSURE_LOOP2:
        raise ParameterError('b2', 'Loop 2 (RSSR a2, b2, c2) does not close at home: '
                                   '|P8 - P5| must lie in [|b2 - a2|, b2 + a2]')
    if code & Reason.CLOSURE_LOOP3:
        raise ParameterError('b1', 'Loop 3 (4R a1, b1, c1) does not close at home: '
                                   '|P4 - P2| must lie in [|b1 - a1|, b1 + a1]')
    if not np.isfinite(float(g.d0.v)) or float(g.d0.v) <= 0:
        raise ParameterError('a0', 'the actuator length d0 is undefined at home')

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

All functions are vectorized over leading axes and carry exact derivatives: the computation itself is
the compiled loop of kernel.py (dual numbers); this module builds the layout and wraps the results.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from . import kernel
from .dual import Dual, Vec3
from .reasons import Reason

if TYPE_CHECKING:
    from .params import FingerParams

ASSEMBLY_TOL = kernel.ASSEMBLY_TOL   # 1 - (u3.u5)^2 or z^2 below its square: assembly-mode change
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
    psi5h = float(_geometry(p, lay, h.q).psi5.v)     # psi5 does not depend on gamma5, gamma2, P9
    # Rocker arm P5P4 perpendicular to the ground line P5->C at home (best transmission angle).
    lay = replace(lay, gamma5=math.pi / 2 - psi5h)
    g = _geometry(p, lay, h.q)                       # P11 does not depend on P9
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
    P3: Vec3
    P4: Vec3
    P5: Vec3
    P6: Vec3
    P7: Vec3
    P8: Vec3
    P9: Vec3
    P11: Vec3
    S: tuple[Vec3, Vec3, Vec3, Vec3]   # contact points S1..S4
    n: tuple[Vec3, Vec3, Vec3, Vec3]   # unit force directions of the finger on the workpiece
    n_pi: Vec3                         # unit normal of plane Pi = (P1, C, P6) (axis of V1)
    d7: Vec3                           # unit direction of the distal phalanx
    nu1: Dual                          # rad, angle P1-C-P6
    psi1: Dual                         # rad, turn of the P1 revolute (from the link-plane normal to n_Pi)
    psi6: Dual                         # rad, same for P6
    psi5: Dual                         # rad, Loop 2 rocker angle
    psi2: Dual                         # rad, Loop 3 lever angle
    theta3: Dual                       # rad, angle of the spherical quadrilateral at O3
    theta5: Dual                       # rad, angle at O5
    d0: Dual                           # m, actuator length |P9 P11|
    reason: np.ndarray                 # Reason bit mask per configuration (0 = valid)


def pack(p: 'FingerParams', lay: Layout) -> np.ndarray:
    """The parameter vector of the kernel (order kernel.PRM)."""
    h = home(p)
    vals = dict(r=p.r, z1=p.z1, alpha=p.alpha, eta=p.eta, l2=p.l2, c2=p.c2, k1=p.k1, k2=p.k2, k3=p.k3, k4=p.k4,
                q1=p.q1, q2=p.q2, q3=p.q3, q4=p.q4, a1=p.a1, a2=p.a2, b1=p.b1, b2=p.b2, c0=p.c0, c1=p.c1,
                delta7=p.delta7, h1=p.h1, theta1_home=h.theta1, m1=h.m1, m2=h.m2, kappa5=KAPPA5,
                u2x=lay.u2[0], u2y=lay.u2[1], u2z=lay.u2[2], u5x=lay.u5[0], u5y=lay.u5[1], u5z=lay.u5[2],
                sigma4=lay.sigma4, gamma5=lay.gamma5, sigma3=lay.sigma3, gamma2=lay.gamma2,
                p9x=lay.p9[0], p9y=lay.p9[1], p9z=lay.p9[2])
    return np.array([vals[k] for k in kernel.PRM], dtype=float)


def _geometry(p: 'FingerParams', lay: Layout, q: np.ndarray) -> FingerGeometry:
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] != (4,):
        raise ValueError(f'q must have shape (..., 4), got {q.shape}')
    shape = q.shape[:-1]
    pts, ang, _, reason = kernel.run(pack(p, lay), q.reshape(-1, 4), full=True)

    def vec(k: int) -> Vec3:
        a = pts[:, k].reshape(shape + (3, 5))
        return Vec3(a[..., 0], a[..., 1:])

    def sca(k: int) -> Dual:
        a = ang[:, k].reshape(shape + (5,))
        return Dual(a[..., 0], a[..., 1:])

    v = {name: vec(k) for k, name in enumerate(kernel.POINTS)}
    a = {name: sca(k) for k, name in enumerate(kernel.ANGLES)}
    return FingerGeometry(
        **{k: v[k] for k in ('O1', 'O2', 'O3', 'O4', 'O5', 'O6', 'O7', 'P1', 'P2', 'P3', 'P4', 'P5', 'P6', 'P7',
                             'P8', 'P9', 'P11', 'n_pi', 'd7')},
        S=(v['S1'], v['S2'], v['S3'], v['S4']), n=(v['n1'], v['n2'], v['n3'], v['n4']),
        **a, reason=reason.reshape(shape))


def geometry(p: 'FingerParams', q: np.ndarray, lay: Layout | None = None) -> FingerGeometry:
    """Finger geometry at configurations ``q`` of shape (..., 4): (theta1, theta2, theta6, theta7), rad.

    ``lay``: a body-fixed layout other than the model's ``layout(p)``, e.g. the paper's own placement
    of a link, to check a printed form that assumes it.
    """
    return _geometry(p, layout(p) if lay is None else lay, q)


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

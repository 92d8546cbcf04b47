"""Geometry of one finger: every joint point as a function of q = (theta1, theta2, theta6, theta7).

Finger frame F (palm-fixed): origin at the centre C of the spherical mechanism at home (the paper's
G_i), x_F the closing direction, y_F the flexion axis, z_F along the straight finger. theta1, theta6
and theta7 turn about +y_F when the finger closes. Every point is placed by a sentence, a frame
definition or a printed loop formula of the paper (docs/model.md §1); no length or angle outside the
Table "Design parameters" enters:

* Spherical parallelogram (Eqs. theta1, theta2, m): radius r with chord O2O3 = O4O5 = l1; ground link
  O2O5 (arc eta) on the proximal body B1, input O2O3 (arc alpha) turned by theta2 about O2 -> C.
* P1 = midpoint of O2O5 (frame R1: R1y = P1O5, R1z = P1C), |C P1| = z1 (Eq. moneq4). The flexion axis
  O1 is the line through P1 along R1y; P2 = P1 (the universal joint (P1, P2)).
* O6 = P5 = P6 = midpoint of O3O4 (|C O6| = z1; Eq. psi1's P6 and M_O65 without translation); the
  proximal phalanx P1 -> O6 is l1 long at home (Eq. theta1).
* Loop 2: rocker P5P7 (a2) about -n_pi, rod P7P8 (b2), crank O7P8 (c2) at theta7 from O7O6 (Eq. psi5).
  Loop 3: P4 on the rocker at c1, rod P4P3 (b1), lever P2P3 (a1) about n_pi (Eqs. moneq5-9).
  Loop 4: lever P2P11 (c0) along P2P3; the prismatic actuator between P11 and the palm point P9,
  |P9 O1| = a0 along the line that makes theta1 the angle between P9 -> O1 and P2 -> C.

All functions are vectorized over leading axes and carry exact derivatives: the computation itself is
the compiled loop of kernel.py (dual numbers); this module builds its parameter block and wraps the
results.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from . import kernel
from .dual import Dual, Vec3
from .kernel import Ang, Block, Pt
from .reasons import Reason

if TYPE_CHECKING:
    from .params import FingerParams


# ------------------------------------------------------------------------------------------------
# Home configuration (the paper's closed forms, Eqs. theta1, theta2, theta6, theta7 and m).
# ------------------------------------------------------------------------------------------------
def arc_between_eta_midpoints(alpha: float, eta: float) -> float:
    """rad, arc x between the midpoints of the two eta sides of the spherical rectangle (= 2 theta1_home)."""
    return math.acos((math.cos(alpha) - math.sin(eta / 2) ** 2) / math.cos(eta / 2) ** 2)


def arc_between_alpha_midpoints(alpha: float, eta: float) -> float:
    """rad, arc y between the midpoints of the two alpha sides of the spherical rectangle (= 2 m1)."""
    return math.acos((math.cos(eta) - math.sin(alpha / 2) ** 2) / math.cos(alpha / 2) ** 2)


@dataclass(frozen=True)
class Home:
    """Home (straight, neutral) configuration, rad, in the paper's printed convention."""

    theta1: float
    theta2: float
    theta6: float
    theta7: float
    m1: float
    m2: float

    @property
    def q(self) -> np.ndarray:
        """(theta1, theta2, theta6, theta7), rad, shape (4,)."""
        return np.array([self.theta1, self.theta2, self.theta6, self.theta7])


def home(p: 'FingerParams') -> Home:
    """The straight finger with the spherical rectangle, every angle as printed."""
    x = arc_between_eta_midpoints(p.alpha, p.eta)
    y = arc_between_alpha_midpoints(p.alpha, p.eta)
    t = math.tan(p.alpha / 2) * math.tan(p.eta / 2)
    return Home(
        theta1=x / 2,                       # Eq. theta1
        theta2=-math.acos(-t),              # Eq. theta2 (= -2 atan(sqrt((-t - 1) / (t - 1))))
        theta6=-x / 2 - math.pi / 2,        # Eq. theta6
        theta7=math.pi - p.delta7,          # Eq. theta7
        m1=y / 2,                           # Eq. m
        m2=-y / 2,
    )


# ------------------------------------------------------------------------------------------------
# Layout: what is fixed on the proximal body B1 and on the palm, derived once per parameter set.
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Layout:
    """Body-fixed vectors (F frame, as at home) and the actuator's sense."""

    u2: np.ndarray        # unit, C -> O2 (B1)
    u5: np.ndarray        # unit, C -> O5 (B1)
    sigma4: float         # assembly-mode sign of the spherical four-bar (parallelogram mode)
    P1: np.ndarray        # m, midpoint of O2O5, on the flexion axis O1 (B1; fixed in F too)
    P9: np.ndarray        # m, the actuator's anchor on the palm
    actuator_sign: float  # +1: f10 > 0 pulls (d0 shortens when closing), -1: pushes


def home_directions(p: 'FingerParams') -> dict[str, np.ndarray]:
    """Unit directions C -> O2, O3, O4, O5, P1, O6 at home (F frame): the spherical rectangle, with
    the eta-side midpoints P1, O6 in the plane y_F = 0 at -+x/2 from -x_F (so P1 -> O6 is along z_F)."""
    x = arc_between_eta_midpoints(p.alpha, p.eta)
    c, s = math.cos(x / 2), math.sin(x / 2)
    ce, se = math.cos(p.eta / 2), math.sin(p.eta / 2)
    Y = np.array([0.0, 1.0, 0.0])
    p1 = np.array([-c, 0.0, -s])
    o6 = np.array([-c, 0.0, s])
    return dict(P1=p1, O6=o6, O2=ce * p1 + se * Y, O5=ce * p1 - se * Y, O3=ce * o6 + se * Y, O4=ce * o6 - se * Y)


@lru_cache(maxsize=64)
def layout(p: 'FingerParams') -> Layout:
    """The body-fixed layout of a design (rules in docs/model.md §1)."""
    u = home_directions(p)
    sigma4 = float(np.sign(np.dot(u['O4'], np.cross(u['O3'], u['O5']))))
    x = arc_between_eta_midpoints(p.alpha, p.eta)
    P1 = p.z1 * u['P1']
    # theta1 is the angle about y_F from P9 -> O1 to P2 -> C; at home it is x/2 (Eq. theta1), and
    # P2 -> C is at pi/2 - x/2 from z_F, so P9 -> O1 is at pi/2 - x from z_F.
    P9 = P1 - p.a0 * np.array([math.cos(x), 0.0, math.sin(x)])
    lay = Layout(u2=u['O2'], u5=u['O5'], sigma4=sigma4, P1=P1, P9=P9, actuator_sign=1.0)
    dd0 = float(_run(p, lay, home(p).q[None, :], full=False)[1][0, Ang.d0, 1])
    # f10 > 0 must close the finger: pull when closing theta1 shortens d0, push otherwise.
    return Layout(u2=lay.u2, u5=lay.u5, sigma4=sigma4, P1=P1, P9=P9, actuator_sign=1.0 if dd0 <= 0.0 else -1.0)


@lru_cache(maxsize=64)
def block(p: 'FingerParams') -> Block:
    """The kernel's parameter block of a design."""
    return _block(p, layout(p))


def _block(p: 'FingerParams', lay: Layout) -> Block:
    h = home(p)
    return Block(r=p.r, z1=p.z1, alpha=p.alpha, eta=p.eta, l2=p.l2, a1=p.a1, a2=p.a2, b1=p.b1, b2=p.b2, c0=p.c0,
                 c1=p.c1, c2=p.c2, k1=p.k1, k2=p.k2, k3=p.k3, k4=p.k4, q1=p.q1, q2=p.q2, q3=p.q3, q4=p.q4,
                 delta7=p.delta7, m1=h.m1, m2=h.m2, theta1_home=h.theta1,
                 u2x=float(lay.u2[0]), u2y=float(lay.u2[1]), u2z=float(lay.u2[2]),
                 u5x=float(lay.u5[0]), u5y=float(lay.u5[1]), u5z=float(lay.u5[2]), sigma4=lay.sigma4,
                 p9x=float(lay.P9[0]), p9y=float(lay.P9[1]), p9z=float(lay.P9[2]))


def _run(p: 'FingerParams', lay: Layout, q: np.ndarray, full: bool):
    return kernel.run(_block(p, lay), q, full)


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
    n_pi: Vec3                         # unit normal of plane Pi = (P1, C, P6): the axes of V1 and P2
    y6: Vec3                           # unit axis of the joints O6, O7 (positive closing)
    d6: Vec3                           # unit direction of the intermediate phalanx
    d7: Vec3                           # unit direction of the distal phalanx
    nu1: Dual                          # rad, Eq. nu1: pi - angle P1-C-P6
    psi1: Dual                         # rad, Eq. psi1: turn of the P1 revolute, in [0, 2 pi)
    psi6: Dual                         # rad, Eq. psi6: turn of the P6 revolute, in (-2 pi, 0]
    psi5: Dual                         # rad, Eq. psi5: Loop 2 rocker angle
    psi5p: Dual                        # rad, Eq. moneq6: psi'5
    l1p: Dual                          # m, Eq. moneq5: l'1 = |P2 P5|
    psi2p: Dual                        # rad, Eq. moneq9: psi'2
    psi2: Dual                         # rad, the lever angle from P2 -> C
    theta3: Dual                       # rad, interior angle of the spherical quadrilateral at O3
    theta5: Dual                       # rad, interior angle at O5
    d0: Dual                           # m, actuator length |P9 P11|
    reason: np.ndarray                 # Reason bit mask per configuration (0 = valid)


def _geometry(p: 'FingerParams', lay: Layout, q: np.ndarray) -> FingerGeometry:
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] != (4,):
        raise ValueError(f'q must have shape (..., 4), got {q.shape}')
    shape = q.shape[:-1]
    pts, ang, _, reason = _run(p, lay, q.reshape(-1, 4), full=True)

    def vec(k: Pt) -> Vec3:
        a = pts[:, k].reshape(shape + (3, 5))
        return Vec3(a[..., 0], a[..., 1:])

    def sca(k: Ang) -> Dual:
        a = ang[:, k].reshape(shape + (5,))
        return Dual(a[..., 0], a[..., 1:])

    points = {k.name: vec(k) for k in Pt if not k.name.startswith(('S', 'n'))}
    points['n_pi'] = vec(Pt.n_pi)
    return FingerGeometry(**points, S=tuple(vec(Pt[f'S{i}']) for i in range(1, 5)),
                          n=tuple(vec(Pt[f'n{i}']) for i in range(1, 5)),
                          **{k.name: sca(k) for k in Ang}, reason=reason.reshape(shape))


def geometry(p: 'FingerParams', q: np.ndarray, lay: Layout | None = None) -> FingerGeometry:
    """Finger geometry at configurations ``q`` of shape (..., 4): (theta1, theta2, theta6, theta7), rad.

    ``lay``: a layout other than the model's ``layout(p)`` (e.g. to check a printed form that
    assumes another placement).
    """
    return _geometry(p, layout(p) if lay is None else lay, q)


def check_home_closures(p: 'FingerParams') -> None:
    """Raise ParameterError when a loop does not close at the home configuration."""
    from .params import ParameterError
    g = _geometry(p, layout(p), home(p).q)
    code = int(g.reason)
    if code & (Reason.CLOSURE_SPHERICAL | Reason.ASSEMBLY_MODE):
        raise ParameterError('eta', 'the spherical four-bar (alpha, eta) does not close at home')
    if code & Reason.CLOSURE_LOOP2:
        raise ParameterError('b2', 'Loop 2 (RSSR a2, b2, c2) does not close at home: '
                                   '|P8 - P5| must lie in [|b2 - a2|, b2 + a2]')
    if code & Reason.CLOSURE_LOOP3:
        raise ParameterError('b1', 'Loop 3 (4R a1, b1, c1) does not close at home: '
                                   '|P4 - P2| must lie in [|b1 - a1|, b1 + a1]')
    if not np.isfinite(float(g.d0.v)) or float(g.d0.v) <= 0:
        raise ParameterError('a0', 'the actuator length d0 is undefined at home')

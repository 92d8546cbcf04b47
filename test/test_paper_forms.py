"""Each printed closed form of the paper against the geometric model or its own invariant.

A test named ``..._agrees`` shows a printed form that holds; ``..._agrees_with_<typo>`` one that holds
once the named typo is read as meant (and asserts that as printed it does not); ``..._fails`` one that
breaks an invariant, asserting the failure (so that a change making it hold is noticed).
docs/model.md §3 records each verdict.
"""
from __future__ import annotations

import numpy as np
import pytest

from hand_grasp.model import FingerParams, evaluate, geometry, home, layout
from hand_grasp.model import paper

P = FingerParams()
H = home(P)
T2 = np.linspace(H.theta2 - 0.5, H.theta2 + 0.5, 40)     # theta2 sweep (home itself excluded), others at home
QS = np.stack([np.full_like(T2, H.theta1), T2, np.full_like(T2, H.theta6), np.full_like(T2, H.theta7)], -1)
G = geometry(P, QS)
assert np.all(G.reason == 0)
# configurations over the closing range: theta1 -0.3..+0.6, theta2 +-0.4, theta6 and theta7 closing by up to 1.2
QR = H.q + np.random.default_rng(5).uniform([-0.3, -0.4, 0.0, 0.0], [0.6, 0.4, 1.2, 1.2], size=(300, 4))
GR = geometry(P, QR)
assert np.all(GR.reason == 0)


def _wrap(x):
    return np.angle(np.exp(1j * x))


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _signed(a, b, axis):
    return np.arctan2(np.sum(np.cross(a, b) * axis, -1), np.sum(a * b, -1))


def centre(g, q):
    """C at q: it turns with theta1 about the flexion axis (P1, y_F)."""
    P1 = layout(P).P1
    phi = q[..., 0] - H.theta1
    c, s = np.cos(phi), np.sin(phi)
    return np.stack([P1[0] - c * P1[0] - s * P1[2], np.zeros_like(phi), P1[2] + s * P1[0] - c * P1[2]], -1)


def frames(g, q):
    """R1 (origin P1: y = P1O5, z = P1C) and R2 (origin C: z = O2C, x = R1x) as axis triples."""
    C = centre(g, q)
    y = _unit(g.O5.value() - g.O2.value())
    z = _unit(C - g.P1.value())
    x = np.cross(y, z)
    z2 = _unit(C - g.O2.value())
    return (x, y, z), (x, np.cross(z2, x), z2), C


def coords(v, R, origin=0.0):
    return np.stack([np.sum((v - origin) * a, -1) for a in R], -1)


R1, R2, C_S = frames(G, QS)


# --- the placements (docs/model.md §1, rules 1-5) --------------------------------------------------------


def test_rule1_P1_is_the_midpoint_of_O2O5_and_R1_is_orthonormal_there():
    """R1y = P1O5 and R1z = P1C are orthogonal only when P1 is the midpoint of O2O5 (the eta side)."""
    x, y, z = R1
    np.testing.assert_allclose(np.sum(y * z, -1), 0.0, atol=1e-12)
    np.testing.assert_allclose(G.P1.value(), (G.O2.value() + G.O5.value()) / 2, atol=1e-15)
    # "the middle of O2 and O3" (as printed) would not do: the same two directions are not orthogonal there
    m23 = (G.O2.value() + G.O3.value()) / 2
    assert np.min(np.abs(np.sum(_unit(G.O5.value() - m23) * _unit(C_S - m23), -1))) > 0.1


def test_rule2_rule3_distances_to_C_are_z1():
    """Eq. moneq4: |C P1| = |C P5| = z1, and O6 = P5 = P6 is the midpoint of O3O4."""
    C = centre(GR, QR)
    for k in ('P1', 'P2', 'P5', 'P6', 'O6'):
        np.testing.assert_allclose(np.linalg.norm(getattr(GR, k).value() - C, axis=-1), paper.z1(P), rtol=1e-12)
    np.testing.assert_allclose(GR.O6.value(), (GR.O3.value() + GR.O4.value()) / 2, atol=1e-15)


def test_rule2_printed_P6_agrees_with_cos_eta_for_cos2_eta():
    """P6 with (cos^2(eta) + 1) read (cos(eta) + 1) is the O3O4 midpoint on the unit sphere,
    |P6| = cos(eta/2), its components being (z, y, x) of R2; as printed it is on no sphere."""
    o6 = coords(G.O6.value(), R2, C_S) / P.r
    np.testing.assert_allclose(paper.P6_meant(P, T2, paper.theta3(P, T2)), o6[:, ::-1], atol=1e-12)
    printed = paper.P6_printed(P, T2, paper.theta3(P, T2))
    assert np.ptp(np.linalg.norm(printed, axis=-1)) > 0.01


def test_rule3_rocker_P5_is_at_O6_l2_from_O7():
    """M_O75 has X01 = l2 = |O7 P5| and M_O65 no translation: the Loop 2 rocker turns about P5 at O6."""
    np.testing.assert_allclose(np.linalg.norm(GR.O7.value() - GR.P5.value(), axis=-1), P.l2, rtol=1e-12)
    np.testing.assert_allclose(GR.P5.value(), GR.O6.value(), atol=0)


def test_rule4_flexion_axis_through_P1_Theta1_ratios_agree():
    """Theta1/f_i = S_ix f_iz - S_iz f_ix "in R1" (moments about R1y through P1) for the four contacts:
    the flexion axis O1 is the line through P1 along R1y, and P2 lies on it."""
    c = evaluate(P, QR)
    x, y, z = frames(GR, QR)[0]
    for i in range(4):
        S = coords(GR.S[i].value(), (x, y, z), GR.P1.value())
        f = coords(GR.n[i].value(), (x, y, z))
        np.testing.assert_allclose(S[:, 0] * f[:, 2] - S[:, 2] * f[:, 0], c.J[:, i, 0], atol=1e-15)
    np.testing.assert_allclose(GR.P2.value(), GR.P1.value(), atol=0)
    np.testing.assert_allclose(np.abs(np.sum(y * [0.0, 1.0, 0.0], -1)), 1.0, atol=1e-12)   # R1y is the flexion axis


def test_rule5_d0_agrees_as_the_law_of_cosines_about_O1():
    """|P9 O1| = a0, |P11 O1| = c0, and the printed d0 (three revolutes O1, P1, P2 concurrent at O1) equals
    the model's |P9 P11| on its angles theta1, psi1, psi2; d0 at home is not a0."""
    O1 = GR.O1.value()
    np.testing.assert_allclose(np.linalg.norm(GR.P9.value() - O1, axis=-1), P.a0, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(GR.P11.value() - O1, axis=-1), P.c0, rtol=1e-12)
    np.testing.assert_allclose(paper.d0(P, QR[:, 0], GR.psi1.v, GR.psi2.v), GR.d0.v, rtol=1e-12)
    assert abs(float(geometry(P, H.q).d0.v) - P.a0) > 1e-3


def test_d0_printed_is_a_distance():
    th1, ps1, ps2 = np.meshgrid(*[np.linspace(-np.pi, np.pi, 15)] * 3)
    d = paper.d0(P, th1, ps1, ps2)
    assert np.all(d >= abs(P.a0 - P.c0) - 1e-12) and np.all(d <= P.a0 + P.c0 + 1e-12)


# --- home values and the joint angles ---------------------------------------------------------------------


def test_theta1_home_agrees_and_theta1_is_the_angle_from_P9O1_to_P2C():
    """Eq. theta1 is half the arc between the eta-side midpoints; theta1 itself is the angle about the
    flexion axis from the actuator's anchor line P9 -> O1 to P2 -> C, growing when the finger closes.
    "The angle between P2C and P2P11" (as printed) is not theta1: P11 turns with psi1, psi2."""
    g = geometry(P, H.q)
    x = np.arccos(np.dot(_unit(g.P1.value()), _unit(g.O6.value())))
    np.testing.assert_allclose(paper.theta1_home(P), x / 2, atol=1e-12)
    C = centre(GR, QR)
    P2 = GR.P2.value()
    theta1 = _signed(_unit(P2 - GR.P9.value()), _unit(C - P2), np.array([0.0, 1.0, 0.0]))
    np.testing.assert_allclose(theta1, QR[:, 0], atol=1e-12)
    printed = np.arccos(np.sum(_unit(C - P2) * _unit(GR.P11.value() - P2), -1))
    assert np.min(np.abs(printed - QR[:, 0])) > 0.3


def test_theta2_home_agrees_rectangle():
    g = geometry(P, np.array([H.theta1, paper.theta2_home(P), H.theta6, H.theta7]))
    # all four angles of the quadrilateral equal: a spherical rectangle
    np.testing.assert_allclose(abs(float(g.theta3.v)), abs(paper.theta2_home(P)), atol=1e-12)
    np.testing.assert_allclose(abs(float(g.theta5.v)), abs(paper.theta2_home(P)), atol=1e-12)
    # and theta2 is the angle at O2, about O2 -> C, from the plane (C, O2, O5) to (C, O2, O3)
    C = C_S
    a = np.cross(C - G.O2.value(), G.O5.value() - G.O2.value())
    b = np.cross(C - G.O2.value(), G.O3.value() - G.O2.value())
    np.testing.assert_allclose(_signed(_unit(a), _unit(b), _unit(C - G.O2.value())), T2, atol=1e-12)


def test_theta6_home_agrees_straight_and_closing():
    """Eq. theta6 (< 0) is the straight finger, theta6 taken about O4 -> O3 from O6 -> C to O6 -> O7; a
    larger theta6 turns the phalanx towards the workpiece (+x_F). The text's "O5C" is O6C: the unsigned
    angle at O6 from O6 -> C is |theta6|, from O5 -> C it is not."""
    def g_at(th6):
        return geometry(P, np.array([H.theta1, H.theta2, th6, H.theta7]))
    g = g_at(paper.theta6_home(P))
    np.testing.assert_allclose(g.d6.value(), [0, 0, 1], atol=1e-12)
    assert g_at(paper.theta6_home(P) + 0.1).d6.value()[0] > 0
    d6 = g.d6.value()
    to_C = _unit(-g.O6.value())
    np.testing.assert_allclose(np.arccos(d6 @ to_C), -paper.theta6_home(P), atol=1e-12)
    assert abs(np.arccos(d6 @ _unit(-g.O5.value())) + paper.theta6_home(P)) > 0.1


def test_theta7_home_agrees():
    c = evaluate(P, np.array([H.theta1, H.theta2, H.theta6, paper.theta7_home(P)]))
    np.testing.assert_allclose(c.J[3, 2], P.k4 + P.l2, atol=1e-12)  # straight distal
    g = geometry(P, QR)
    a = _signed(_unit(g.O6.value() - g.O7.value()), _unit(g.P8.value() - g.O7.value()), g.y6.value())
    np.testing.assert_allclose(a, QR[:, 3], atol=1e-12)               # theta7: from O7O6 to O7P8


def test_m_agrees_forces_parallel_at_home():
    g = geometry(P, H.q)
    for n in g.n:
        np.testing.assert_allclose(n.value(), g.n[2].value(), atol=1e-12)
    np.testing.assert_allclose(paper.m1(P), H.m1)
    np.testing.assert_allclose(paper.m2(P), -H.m1)


# --- the spherical four-bar and the contacts on it -----------------------------------------------------------


def _unit_vectors(g, C):
    return [(getattr(g, k).value() - C) / P.r for k in ('O2', 'O3', 'O4', 'O5')]


def test_theta3_agrees_as_exterior_angle():
    """Printed theta3 is the turn of Rz in the chain: pi plus the interior signed angle at O3."""
    np.testing.assert_allclose(paper.theta3(P, T2), np.pi + G.theta3.v, atol=1e-10)
    assert np.all(paper.theta3_domain_ok(P, T2))


def test_theta5_other_assembly_mode_fails():
    """Printed theta5 is the other root of the theta3 equation: the anti-parallelogram mode."""
    A, B, Cc = paper.theta3_ABC(P, T2)
    other = -np.arctan2(B, A) + np.arccos(Cc / np.sqrt(A ** 2 + B ** 2))
    np.testing.assert_allclose(paper.theta5(P, T2), other, atol=1e-12)           # the other root
    assert np.all(np.abs(paper.theta5(P, T2) - (np.pi - G.theta5.v)) > 0.3)     # not the geometry's


def test_Theta2_Theta5_agrees_with_rho_to_far_ray():
    u2, u3, u4, u5 = _unit_vectors(G, C_S)
    L = _unit(np.cross(np.cross(u2, u5), np.cross(u3, u4)))
    rho = np.arccos(np.clip(np.sum(L * u2, -1), -1, 1))
    # torque ratio Theta2/Theta5 equals the velocity ratio dtheta5/dtheta2 (virtual power)
    np.testing.assert_allclose(paper.Theta2_Theta5(P, np.pi - rho), G.theta5.d[:, 1], rtol=1e-9)
    assert np.max(np.abs(paper.Theta2_Theta5(P, rho) - G.theta5.d[:, 1])) > 0.5


def test_Theta2_Theta3_sign_fails():
    u2, u3, u4, u5 = _unit_vectors(G, C_S)
    L = _unit(np.cross(np.cross(u2, u3), np.cross(u4, u5)))
    rho_p = np.pi - np.arccos(np.clip(np.sum(L * u2, -1), -1, 1))
    h = 1e-6
    dth3 = (paper.theta3(P, T2 + h) - paper.theta3(P, T2 - h)) / (2 * h)   # derivative of printed theta3
    ratio = paper.Theta2_Theta3(P, rho_p)
    np.testing.assert_allclose(np.abs(ratio), np.abs(G.theta3.d[:, 1]), rtol=1e-9)
    np.testing.assert_allclose(ratio, -dth3, rtol=1e-6)           # magnitude right, sign lost


def test_Theta2_f1_Theta2_f2_sign_fails():
    """The magnitudes of Theta2/f1 = k1 sin(m1) cos(alpha/2) and Theta2/f2 = (Theta2/Theta5) k2 sin(m2) cos(alpha/2)
    agree; with theta2 turning about O2 -> C (Rot_z(theta2) in R2, as the S3 chain and Eq. theta2 have it)
    both have the other sign."""
    c = evaluate(P, QS)
    np.testing.assert_allclose(c.J[:, 0, 1], -paper.Theta2_f1(P), rtol=1e-12)
    np.testing.assert_allclose(c.J[:, 1, 1], -paper.Theta2_f2(P, G.theta5.d[:, 1]), rtol=1e-12)


def test_Theta6_Theta7_ratios_agree():
    c = evaluate(P, QR)
    np.testing.assert_allclose(c.J[:, 3, 3], paper.Theta7_f4(P))
    np.testing.assert_allclose(c.J[:, 2, 2], paper.Theta6_f3(P))
    np.testing.assert_allclose(c.J[:, 3, 2], paper.Theta6_f4(P, QR[:, 3]), atol=1e-12)


def test_S1_f1_printed_agree_with_sin_and_cos_of_alpha_half_exchanged():
    """S1x, S1z, f1x, f1z (R1, origin P1) are exact with sin(alpha/2) and cos(alpha/2) exchanged (alpha read
    as pi - alpha); as printed, |(S1x, S1z)| even changes with theta2 though S1 is fixed on its link."""
    S1 = coords(G.S[0].value(), R1, G.P1.value())
    f1 = coords(G.n[0].value(), R1)
    sx, sz = paper.S1_printed(P, T2, exchanged=True)
    fx, fz = paper.f1_printed(P, T2, exchanged=True)
    np.testing.assert_allclose(np.stack([sx, sz], -1), S1[:, [0, 2]], atol=1e-15)
    np.testing.assert_allclose(np.stack([fx, fz], -1), f1[:, [0, 2]], atol=1e-12)
    sx, sz = paper.S1_printed(P, T2)
    assert np.ptp(np.hypot(sx, sz)) > 1e-3 * P.k1 and np.max(np.abs(sx - S1[:, 0])) > 1e-3


def test_S2_f2_printed_agree_with_sin_and_cos_of_alpha_half_exchanged():
    """S2x, S2z, f2x, f2z: exact in R1 with the same exchange, S2 at k2 along O5O4, when theta5 is the
    exterior angle at O5 (pi plus the interior one, as theta3 is printed), not the printed theta5."""
    S2 = coords(G.S[1].value(), R1, G.P1.value())
    f2 = coords(G.n[1].value(), R1)
    th5 = np.pi + G.theta5.v
    sx, sz = paper.S2_printed(P, th5, exchanged=True)
    fx, fz = paper.f2_printed(P, th5, exchanged=True)
    np.testing.assert_allclose(np.stack([sx, sz], -1), S2[:, [0, 2]], atol=1e-15)
    np.testing.assert_allclose(np.stack([fx, fz], -1), f2[:, [0, 2]], atol=1e-12)
    sx, sz = paper.S2_printed(P, paper.theta5(P, T2), exchanged=True)
    assert np.max(np.abs(sx - S2[:, 0])) > 1e-3


def test_S3_S4_chains_agree_with_theta6_theta7_turning_the_other_way():
    """The chains Rz(theta2) Rx(alpha) Rz(theta3) Rx(eta/2) Tz(-z1) Ry(.) ... (R2) are exact with Ry(-theta6)
    and, for S4, Ry(-(theta7 + delta7 - pi)): the joints turn about O4 -> O3 (-y of the chain's frame), and
    the chain takes the distal turn from straight. As printed, S3 and S4 are off; the f3, f4 chains give
    -n3, -n4 (the workpiece's force on the finger)."""
    for d6, d7 in ((0.0, 0.0), (0.4, 0.9)):
        q = QS + np.array([0.0, 0.0, d6, d7])
        g = geometry(P, q)
        R = frames(g, q)[1]
        C = centre(g, q)
        th3 = paper.theta3(P, q[:, 1])
        S3 = coords(g.S[2].value(), R, C)
        S4 = coords(g.S[3].value(), R, C)
        np.testing.assert_allclose(paper.S3_chain(P, q[:, 1], th3, -q[:, 2]), S3, atol=1e-15)
        np.testing.assert_allclose(paper.S4_chain(P, q[:, 1], th3, -q[:, 2], -(q[:, 3] + P.delta7 - np.pi)), S4,
                                   atol=1e-15)
        np.testing.assert_allclose(paper.f3_direction(P, q[:, 1], th3, -q[:, 2]), -coords(g.n[2].value(), R),
                                   atol=1e-12)
        np.testing.assert_allclose(paper.f4_direction(P, q[:, 1], th3, -q[:, 2], -(q[:, 3] + P.delta7 - np.pi)),
                                   -coords(g.n[3].value(), R), atol=1e-12)
        assert np.min(np.linalg.norm(paper.S3_chain(P, q[:, 1], th3, q[:, 2]) - S3, axis=-1)) > 1e-3
        assert np.min(np.linalg.norm(paper.S4_chain(P, q[:, 1], th3, q[:, 2], q[:, 3]) - S4, axis=-1)) > 1e-3


# --- Loop 1 -----------------------------------------------------------------------------------------------------


def test_nu1_agrees_on_the_meant_P6():
    """Eq. nu1 on P6 (read as meant) is pi - angle P1-C-P6: the angle between C P6 and P1 C."""
    nu = paper.nu1_printed(P, paper.P6_meant(P, T2, paper.theta3(P, T2)))
    np.testing.assert_allclose(nu, G.nu1.v, atol=1e-12)
    angle = np.arccos(np.sum(_unit(G.P6.value() - C_S) * _unit(C_S - G.P1.value()), -1))
    np.testing.assert_allclose(nu, angle, atol=1e-12)


def test_P6dot_agrees_as_the_velocity_of_O6_in_R2():
    """The printed dP6/dtheta2 is dO6/dtheta2 of the point O6 = r P6 (m/rad), components (x, y, z) of R2
    (P6 itself is printed unit-sphere, (z, y, x)): P6dot_meant is the derivative of P6_meant."""
    h = 1e-6
    th3 = lambda t: paper.theta3(P, t)  # noqa: E731
    d3 = (th3(T2 + h) - th3(T2 - h)) / (2 * h)
    printed = paper.P6dot_printed(P, T2, th3(T2), d3)
    vel = coords(G.O6.jac()[..., 1], R2)                   # dO6/dtheta2 in R2 (m/rad)
    np.testing.assert_allclose(printed, vel, atol=1e-9)
    fd = (paper.P6_meant(P, T2 + h, th3(T2 + h)) - paper.P6_meant(P, T2 - h, th3(T2 - h))) / (2 * h)
    np.testing.assert_allclose(paper.P6dot_meant(P, printed), fd, atol=1e-8)


def test_psi1_agrees_but_its_sign_rule_is_taken_on_the_wrong_axis():
    """Eq. psi1 on the meant P6 is the turn of the P1 revolute (about R1z from R1y to n_pi), pi at home.
    Its branch must change where P6 crosses the plane (C, P1, R1x), the sign of P6's R1y component; the
    printed rule tests P6y (R2's y), so between the two, a sliver next to home, the printed psi1 is -psi1."""
    th2 = np.linspace(H.theta2 - 0.3, H.theta2 + 0.3, 601)
    q = np.stack([np.full_like(th2, H.theta1), th2, np.full_like(th2, H.theta6), np.full_like(th2, H.theta7)], -1)
    g = geometry(P, q)
    P6 = paper.P6_meant(P, th2, paper.theta3(P, th2))
    nu = paper.nu1_printed(P, P6)
    meant = paper.psi1_printed(P, P6, nu, branch=paper.psi1_branch_meant(P, P6))
    np.testing.assert_allclose(_wrap(meant - g.psi1.v), 0.0, atol=1e-6)   # acos at its end next to home
    far = np.abs(th2 - H.theta2) > 0.05
    np.testing.assert_allclose(_wrap(paper.psi1_printed(P, P6, nu) - g.psi1.v)[far], 0.0, atol=1e-9)
    sliver = np.abs(_wrap(paper.psi1_printed(P, P6, nu) - g.psi1.v)) > 1e-7
    assert sliver.any() and np.all(np.abs(th2[sliver] - H.theta2) < 0.05)
    np.testing.assert_allclose(g.psi1.v[np.argmin(np.abs(th2 - H.theta2))], np.pi, atol=1e-3)


def test_psi1_minus_psi6_fails_the_parallelogram_symmetry_gives_psi1_equal_psi6():
    """The half-turn that maps the spherical parallelogram onto itself (O2 <-> O4, O3 <-> O5) swaps the
    revolutes P1 and P6 and keeps their angles: psi1 = psi6 (mod 2 pi) with psi1 of Eq. psi1 and psi6 of
    M_O75; psi1 = -psi6 (Eq. psi6) holds only at home, where both are pi."""
    np.testing.assert_allclose(GR.psi1.v - GR.psi6.v, 2 * np.pi, atol=1e-12)
    assert np.max(np.abs(_wrap(paper.psi6_printed(GR.psi1.v) - GR.psi6.v))) > 0.3
    g = geometry(P, H.q)
    np.testing.assert_allclose(_wrap(paper.psi6_printed(g.psi1.v) - g.psi6.v), 0.0, atol=1e-12)


def test_N1_Theta2_fails_asin_of_the_velocity_meant_a_division():
    """Eq. N1 takes -asin of a velocity (m/rad, as P6dot is printed): not an angle rate. With P6dot as
    meant, dnu1/dtheta2 is that numerator divided by -sin(nu1), not its -asin."""
    h = 1e-6
    th3 = lambda t: paper.theta3(P, t)  # noqa: E731
    d3 = (th3(T2 + h) - th3(T2 - h)) / (2 * h)
    P6dot = paper.P6dot_printed(P, T2, th3(T2), d3)
    np.testing.assert_allclose(paper.N1_Theta2_meant(P, paper.P6dot_meant(P, P6dot), G.nu1.v), G.nu1.d[:, 1],
                               rtol=1e-7, atol=1e-9)
    assert np.max(np.abs(paper.N1_Theta2_printed(P, P6dot) - G.nu1.d[:, 1])) > 0.01
    asin_meant = paper.N1_Theta2_printed(P, paper.P6dot_meant(P, P6dot))
    assert np.max(np.abs(asin_meant - G.nu1.d[:, 1])) > 1e-5


def test_Gamma1_Theta2_sign_fails_and_equals_Gamma6_Theta2():
    """Eq. Gamma1 (on the meant P6, P6dot, its branch on R1y) is -dpsi1/dtheta2; Gamma1/Theta2 = Gamma6/Theta2
    holds, as psi1 = psi6."""
    h = 1e-6
    th3 = lambda t: paper.theta3(P, t)  # noqa: E731
    d3 = (th3(T2 + h) - th3(T2 - h)) / (2 * h)
    P6 = paper.P6_meant(P, T2, th3(T2))
    P6dot = paper.P6dot_meant(P, paper.P6dot_printed(P, T2, th3(T2), d3))
    N1 = paper.N1_Theta2_meant(P, P6dot, G.nu1.v)
    ratio = paper.Gamma1_Theta2_printed(P, P6, P6dot, G.nu1.v, N1, branch=paper.psi1_branch_meant(P, P6))
    np.testing.assert_allclose(ratio, -G.psi1.d[:, 1], rtol=1e-6)
    np.testing.assert_allclose(G.psi6.d[:, 1], G.psi1.d[:, 1], atol=1e-12)


# --- Loop 2 ------------------------------------------------------------------------------------------------------


def test_z1_agrees():
    np.testing.assert_allclose(paper.z1(P), np.linalg.norm(G.O6.value() - C_S, axis=-1), rtol=1e-12)
    np.testing.assert_allclose(paper.z1(P), P.z1)


def test_psi5_agrees_with_M_O75():
    """Eq. psi5 with the d, e, f of M_O75 on the model's theta6, psi6, theta7 is the model's psi5, the angle
    about -n_pi from P5 -> C to P5 -> P7 (the kernel solves Loop 2 with it)."""
    np.testing.assert_allclose(_wrap(paper.psi5_O75(P, QR[:, 2], GR.psi6.v, QR[:, 3]) - GR.psi5.v), 0.0, atol=1e-12)
    C = centre(GR, QR)
    angle = _signed(_unit(C - GR.P5.value()), _unit(GR.P7.value() - GR.P5.value()), -GR.n_pi.value())
    np.testing.assert_allclose(_wrap(angle - GR.psi5.v), 0.0, atol=1e-12)


def test_M_O75_agrees_as_the_rocker_frame_in_the_distal_joint_frame():
    """M_O75 = Rz(pi - theta6) Rx(psi6), X01 = l2: the rocker frame (x = P5 -> C, z = -n_pi) in the frame of O7
    (x = O7 -> O6, z = the joint axis y6)."""
    M = paper.M_O75(QR[:, 2], GR.psi6.v, P.l2)
    O7, y6 = GR.O7.value(), GR.y6.value()
    x7 = _unit(GR.O6.value() - O7)
    F7 = (x7, np.cross(y6, x7), y6)
    C = centre(GR, QR)
    s1 = _unit(C - GR.P5.value())
    s3 = -GR.n_pi.value()
    for col, v in ((0, s1), (1, np.cross(s3, s1)), (2, s3)):
        np.testing.assert_allclose(M[:, :3, col], coords(v, F7), atol=1e-12)
    np.testing.assert_allclose(M[:, :3, 3], coords(GR.P5.value(), F7, O7), atol=1e-15)


def test_Gamma5_Theta7_agrees_as_the_velocity_ratio_dpsi5_dtheta7():
    """Eq. moneq: d', e', f' are the theta7-derivatives of d, e, f, so the expression is dpsi5/dtheta7 of
    Eq. psi5 (the model's), a velocity ratio; by virtual power the torque ratio would be its inverse."""
    ratio = paper.Gamma5_Theta7(P, QR[:, 2], GR.psi6.v, QR[:, 3])
    np.testing.assert_allclose(ratio, GR.psi5.d[:, 3], rtol=1e-9)
    assert np.max(np.abs(ratio * GR.psi5.d[:, 3] - 1.0)) > 0.1


def test_l2_prime_agrees_as_O6P8():
    # law of cosines with the angle between O7O6 and O7P8, which is the paper's theta7
    np.testing.assert_allclose(paper.l2_prime(P, QR[:, 3]), np.linalg.norm(GR.P8.value() - GR.O6.value(), axis=-1),
                               rtol=1e-12)


def test_theta6_prime_agrees_as_the_angle_at_O6():
    """theta'6: the signed angle at O6 from O6O7 to O6P8 about the joint axis O4 -> O3, with its
    sign rule (+ for pi < theta7 < 2 pi)."""
    t7 = np.linspace(0.3, 2 * np.pi - 0.3, 40)
    q = np.stack([np.full_like(t7, H.theta1), np.full_like(t7, H.theta2), np.full_like(t7, H.theta6), t7], -1)
    g = geometry(P, q)
    angle = _signed(g.O7.value() - g.O6.value(), g.P8.value() - g.O6.value(), g.y6.value())
    np.testing.assert_allclose(paper.theta6_prime(P, t7), angle, atol=1e-12)


def test_psi5_of_the_O65_RSSR_agrees_and_Gamma5_Theta6_sign_fails():
    """The RSSR (O6, P8, P7, P5) of Eq. Gamma5Theta6 with the printed d, e and the f derived as for M_O75
    (b2^2 - a2^2 - l'2^2) gives the model's psi5; the printed ratio is -dpsi5/dtheta6."""
    np.testing.assert_allclose(_wrap(paper.psi5_O65(P, QR[:, 2], GR.psi6.v, QR[:, 3]) - GR.psi5.v), 0.0, atol=1e-12)
    np.testing.assert_allclose(paper.Gamma5_Theta6(P, QR[:, 2], GR.psi6.v, QR[:, 3]), -GR.psi5.d[:, 2], rtol=1e-9)


def test_Z_P6P8_fails_printed_equal_to_l2_second_cos_meant():
    """l''2 = c2 sin(theta6 + theta7) - l2 sin(theta6) is the offset of P8 from the P6 axis (O6 -> C) in the
    phalanx plane; Z_P6P8, printed with the same expression, is its component along that axis and needs
    cos: with it Eq. psi5 of M_P65 is the model's psi5 and Eq. Gamma65 is dpsi5/dpsi6; as printed not."""
    t6, t7, ps6 = QR[:, 2], QR[:, 3], GR.psi6.v
    np.testing.assert_array_equal(paper.l2_second(P, t6, t7), paper.Z_P6P8(P, t6, t7))
    D = GR.P8.value() - GR.O6.value()
    x6 = _unit(centre(GR, QR) - GR.O6.value())
    np.testing.assert_allclose(paper.Z_P6P8_meant(P, t6, t7), -np.sum(D * x6, -1), atol=1e-15)
    w6 = np.cross(GR.y6.value(), x6)
    np.testing.assert_allclose(paper.l2_second(P, t6, t7), -np.sum(D * w6, -1), atol=1e-15)
    Z = paper.Z_P6P8_meant(P, t6, t7)
    np.testing.assert_allclose(_wrap(paper.psi5_P65(P, t6, t7, ps6, Z) - GR.psi5.v), 0.0, atol=1e-12)
    np.testing.assert_allclose(paper.Gamma5_Gamma6(P, t6, t7, ps6, Z), GR.psi5.d[:, 1] / GR.psi6.d[:, 1], rtol=1e-7)
    assert np.nanmax(np.abs(_wrap(paper.psi5_P65(P, t6, t7, ps6) - GR.psi5.v))) > 0.1


# --- Loop 3 -------------------------------------------------------------------------------------------------------


def _loop3(g, q):
    """Points of the five-bar, C, and n_pi."""
    return g.P2.value(), g.P3.value(), g.P4.value(), g.P5.value(), g.P7.value(), centre(g, q), g.n_pi.value()


def _p4_side(g, q):
    """+1 where P4 is on the side of the line C P5 towards P2, -1 beyond."""
    P2, _, P4, P5, _, C, n = _loop3(g, q)
    return np.where(np.sign(_signed(P5 - C, P4 - C, n)) == np.sign(_signed(P5 - C, P2 - C, n)), 1.0, -1.0)


def test_l1_prime_agrees():
    np.testing.assert_allclose(paper.l1_prime(P, GR.nu1.v), np.linalg.norm(GR.P2.value() - GR.P5.value(), axis=-1),
                               rtol=1e-12)
    np.testing.assert_allclose(paper.l1_prime(P, geometry(P, H.q).nu1.v), P.l1, rtol=1e-12)   # l1 at home


def test_psi5_prime_agrees_as_the_angle_from_P5P7_to_P5P2():
    P2, _, _, P5, P7, _, n = _loop3(GR, QR)
    np.testing.assert_allclose(_wrap(paper.psi5_prime(GR.nu1.v, GR.psi5.v) - _signed(P7 - P5, P2 - P5, -n)), 0.0,
                               atol=1e-12)


def test_psi4_agrees_as_the_coupler_angle_at_P4():
    """Eq. moneq7 (ground l'1, crank c1 on the rocker at psi'5, coupler b1, rocker a1): the coupler's angle
    about n_pi from the crank P5 -> P4 to P4 -> P3."""
    _, P3, P4, P5, _, _, n = _loop3(GR, QR)
    psi4 = paper.psi4(P, paper.psi5_prime(GR.nu1.v, GR.psi5.v), paper.l1_prime(P, GR.nu1.v))
    np.testing.assert_allclose(_wrap(psi4 - _signed(P4 - P5, P3 - P4, n)), 0.0, atol=1e-12)


def test_c1_prime_fails_psi6_for_psi5():
    """Eq. c'1 = |V1 P4| by the law of cosines in (C, P5, P4), whose angle at P5 is psi5 (P4 on P5P7):
    with psi5 it is exact; with the printed psi6 (a turn about C P6, not an angle in Pi) it is not."""
    cp4 = np.linalg.norm(GR.P4.value() - centre(GR, QR), axis=-1)
    np.testing.assert_allclose(paper.c1_prime(P, GR.psi5.v), cp4, rtol=1e-12)
    assert np.max(np.abs(paper.c1_prime(P, GR.psi6.v) - cp4)) > 0.005


def test_nu1_prime_agrees_while_P4_is_on_the_side_of_P2():
    """Eq. nu'1: the angle at V1 = C about -n_pi from V1P4 to V1P2, while P4 is on the side of C P5 towards P2;
    beyond it the unsigned acos needs the other sign."""
    P2, _, P4, _, _, C, n = _loop3(GR, QR)
    side = _p4_side(GR, QR)
    assert (side > 0).sum() > 50 and (side < 0).sum() > 50
    angle = _signed(P4 - C, P2 - C, -n)
    cp4 = np.linalg.norm(P4 - C, axis=-1)
    printed = paper.nu1_prime(P, GR.nu1.v, cp4)
    np.testing.assert_allclose(printed[side > 0], angle[side > 0], atol=1e-12)
    assert np.min(np.abs(printed - angle)[side < 0]) > 1e-4
    np.testing.assert_allclose(paper.nu1_prime(P, GR.nu1.v, cp4, side), angle, atol=1e-12)


def test_psi4_prime_agrees_as_the_coupler_angle_at_P4_from_V1():
    """Eq. psi'4 (ground z1, crank c'1 at nu'1): the coupler's angle about n_pi from the crank V1 -> P4 to P4 -> P3."""
    P2, P3, P4, _, _, C, n = _loop3(GR, QR)
    cp4 = np.linalg.norm(P4 - C, axis=-1)
    nu1p = paper.nu1_prime(P, GR.nu1.v, cp4, _p4_side(GR, QR))
    np.testing.assert_allclose(_wrap(paper.psi4_prime(P, nu1p, cp4) - _signed(P4 - C, P3 - P4, n)), 0.0, atol=1e-12)


def _psi2_of(nu1, psi5):
    """psi2 by Eqs. moneq5, moneq6, moneq9 (with the loop's ground l'1) and psi2 = psi'2 - nu1/2."""
    return paper.psi2(nu1, paper.psi2_prime(P, paper.psi5_prime(nu1, psi5), paper.l1_prime(P, nu1)))


def test_psi2_prime_and_psi2_agree_with_the_ground_l1_prime():
    """Eq. moneq9 with ground l'1 = |P2 P5| for the printed l1, and psi2 = psi'2 - nu1/2: the lever's angle
    about n_pi from P2 -> P5 and from P2 -> C (the kernel uses them). With l1 it holds at home only."""
    P2, P3, _, P5, _, C, n = _loop3(GR, QR)
    psi2p = paper.psi2_prime(P, paper.psi5_prime(GR.nu1.v, GR.psi5.v), paper.l1_prime(P, GR.nu1.v))
    np.testing.assert_allclose(_wrap(psi2p - _signed(P5 - P2, P3 - P2, n)), 0.0, atol=1e-12)
    np.testing.assert_allclose(_wrap(_psi2_of(GR.nu1.v, GR.psi5.v) - _signed(C - P2, P3 - P2, n)), 0.0, atol=1e-12)
    np.testing.assert_allclose(_wrap(_psi2_of(GR.nu1.v, GR.psi5.v) - GR.psi2.v), 0.0, atol=1e-12)
    with_l1 = paper.psi2_prime(P, paper.psi5_prime(GR.nu1.v, GR.psi5.v))
    assert np.max(np.abs(with_l1 - psi2p)) > 1e-3
    g = geometry(P, H.q)
    np.testing.assert_allclose(paper.psi2_prime(P, paper.psi5_prime(g.nu1.v, g.psi5.v)), g.psi2p.v, atol=1e-12)


def _partials_psi2():
    """dpsi2/dpsi5 (nu1 fixed) and dpsi2/dnu1 (psi5 fixed) of the printed Loop 3, by central differences."""
    h = 1e-6
    nu1, psi5 = GR.nu1.v, GR.psi5.v
    return ((_psi2_of(nu1, psi5 + h) - _psi2_of(nu1, psi5 - h)) / (2 * h),
            (_psi2_of(nu1 + h, psi5) - _psi2_of(nu1 - h, psi5)) / (2 * h))


def test_Gamma2_Gamma5_sign_fails_it_is_dpsi2p_dpsi5p():
    """h2 / (h2 + l'1) is dpsi'2/dpsi'5 of the 4R, a velocity ratio; as psi'5 = -nu1/2 - psi5 turns against
    psi5 it is -dpsi2/dpsi5."""
    d_psi5, _ = _partials_psi2()
    nu1, psi5 = GR.nu1.v, GR.psi5.v
    psi5p, l1p = paper.psi5_prime(nu1, psi5), paper.l1_prime(P, nu1)
    ratio = paper.Gamma2_Gamma5(paper.h2(P, paper.psi4(P, psi5p, l1p), psi5p), l1p)
    np.testing.assert_allclose(ratio, -d_psi5, rtol=1e-6)


def test_Gamma2_N1_agrees_as_dpsi2_dnu1():
    """-h1 / (h1 + z1) of the 4R (V1, P4, P3, P2) is dpsi2/dnu1 at fixed psi5 (with c'1 of psi5 and nu'1 on
    its side)."""
    _, d_nu1 = _partials_psi2()
    cp4 = paper.c1_prime(P, GR.psi5.v)
    nu1p = paper.nu1_prime(P, GR.nu1.v, cp4, _p4_side(GR, QR))
    ratio = paper.Gamma2_N1(P, paper.h1(cp4, paper.psi4_prime(P, nu1p, cp4), nu1p))
    np.testing.assert_allclose(ratio, d_nu1, rtol=1e-6)


# --- Loop 4 and the first row of T -----------------------------------------------------------------------------------


def test_F10_ratios_vs_derivative_of_printed_d0():
    rng = np.random.default_rng(4)
    th1, ps1, ps2 = rng.uniform(-1.5, 1.5, size=(3, 200))
    g2, g1, t1 = paper.F10_ratios(P, th1, ps1, ps2)
    e2, e1, et = paper.d0_gradient(P, th1, ps1, ps2)
    h = 1e-7
    fd2 = (paper.d0(P, th1, ps1, ps2 + h) - paper.d0(P, th1, ps1, ps2 - h)) / (2 * h)
    np.testing.assert_allclose(e2, fd2, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(g1, e1, rtol=1e-12)   # F10/Gamma1 agrees
    np.testing.assert_allclose(t1, et, rtol=1e-12)   # F10/Theta1 agrees
    np.testing.assert_allclose(g2, -e2, rtol=1e-12)  # F10/Gamma2: sign lost
    # on the model: F10/Theta1 is dd0/dtheta1
    _, _, t1 = paper.F10_ratios(P, QR[:, 0], GR.psi1.v, GR.psi2.v)
    np.testing.assert_allclose(t1, GR.d0.d[:, 0], rtol=1e-10, atol=1e-15)


def _T_row(g, q, fixes=paper.T_ROW_FIXES):
    return paper.T_first_row(P, q, g.psi1.v, g.psi2.v, g.psi5.v, g.psi6.v, g.nu1.v, _p4_side(g, q), fixes)


def test_T_first_row_agrees_with_the_model_once_each_verdict_is_read_as_meant():
    """The printed first row of T, every ratio from its own printed form on the model's angles, equals the
    model's -dd0/dq (the actuator pulling: T's minus signs) at every configuration once the readings of
    T_ROW_FIXES are applied; each of them is needed. As printed, T[0, 0] and T[0, 3] hold (in T[0, 3] the
    sign errors of Gamma2/Gamma5 and F10/Gamma2 cancel), T[0, 1] and T[0, 2] do not."""
    want = -GR.d0.d
    scale = np.max(np.abs(want), axis=0)
    np.testing.assert_allclose(_T_row(GR, QR) / scale, want / scale, atol=1e-8)
    for fix in paper.T_ROW_FIXES:
        row = _T_row(GR, QR, tuple(f for f in paper.T_ROW_FIXES if f != fix))
        assert np.nanmax(np.abs(row - want) / scale) > 1e-4, fix
    printed = _T_row(GR, QR, ())
    np.testing.assert_allclose(printed[:, [0, 3]] / scale[[0, 3]], want[:, [0, 3]] / scale[[0, 3]], atol=1e-12)
    assert np.all(np.nanmax(np.abs(printed - want)[:, 1:3] / scale[1:3], axis=0) > 0.1)


def test_T_first_row_unknown_fix_is_refused():
    with pytest.raises(ValueError, match='unknown fixes'):
        _T_row(GR, QR, ('typo',))


def test_model_T_row_is_the_pulling_row_times_the_actuator_sense():
    """The model's T row is -s dd0/dq with s = +1 (pull) or -1 (push) chosen so that f10 > 0 closes: the
    Table's finger closes when P10 extends, so its row is the printed one with the other sign."""
    c = evaluate(P, QR)
    s = layout(P).actuator_sign
    assert s == -1.0
    np.testing.assert_allclose(c.T[:, 0, :], -s * GR.d0.d, rtol=1e-12)


def test_every_printed_form_is_evaluated():
    """Each public function of model/paper.py is called here, or by one that is (docs/model.md §3)."""
    import ast
    import inspect
    tree = ast.parse(inspect.getsource(paper))
    funcs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef) and not n.name.startswith('_')}
    here = open(__file__).read()
    tested = {f for f in funcs if f'paper.{f}(' in here}
    calls = {f: {c.func.id for c in ast.walk(n) if isinstance(c, ast.Call) and isinstance(c.func, ast.Name)}
             for f, n in funcs.items()}
    reached, todo = set(tested), list(tested)
    while todo:
        for g in calls[todo.pop()] & funcs.keys() - reached:
            reached.add(g)
            todo.append(g)
    assert not funcs.keys() - reached, sorted(funcs.keys() - reached)

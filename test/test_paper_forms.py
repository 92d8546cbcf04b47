"""Each printed closed form of the paper against the geometric model or its own invariant.

A test named ``..._agrees`` shows a printed form that holds; ``..._fails`` shows a printed form that
breaks an invariant, and asserts the failure (so that a change making it hold is noticed).
docs/model.md records each verdict.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from hand_grasp.model import FingerParams, evaluate, geometry, home, layout
from hand_grasp.model import paper

P = FingerParams()
H = home(P)
T2 = np.linspace(H.theta2 - 0.5, H.theta2 + 0.5, 41)     # theta2 sweep, other joints at home
QS = np.stack([np.full_like(T2, H.theta1), T2, np.full_like(T2, H.theta6), np.full_like(T2, H.theta7)], -1)
G = geometry(P, QS)
assert np.all(G.reason == 0)


def _unit_vectors(g):
    cen = np.zeros(3)  # theta1 at home: C at the origin
    return [(getattr(g, k).value() - cen) / P.r for k in ('O2', 'O3', 'O4', 'O5')]


# --- home values -------------------------------------------------------------------------------------


def test_theta1_home_agrees():
    g = geometry(P, H.q)
    m25 = (g.O2.value() + g.O5.value()) / 2
    m34 = (g.O3.value() + g.O4.value()) / 2
    x = np.arccos(np.dot(m25, m34) / np.linalg.norm(m25) / np.linalg.norm(m34))
    np.testing.assert_allclose(paper.theta1_home(P), x / 2, atol=1e-12)


def test_theta2_home_agrees_rectangle():
    g = geometry(P, np.array([H.theta1, paper.theta2_home(P), H.theta6, H.theta7]))
    # all four angles of the quadrilateral equal: a spherical rectangle
    np.testing.assert_allclose(abs(float(g.theta3.v)), abs(paper.theta2_home(P)), atol=1e-12)
    np.testing.assert_allclose(abs(float(g.theta5.v)), abs(paper.theta2_home(P)), atol=1e-12)


def test_theta6_home_sign_fails():
    """Printed theta6_home < 0 puts the intermediate phalanx off the straight finger; -printed holds."""
    def d6(th6):
        g = geometry(P, np.array([H.theta1, H.theta2, th6, H.theta7]))
        return (g.O7.value() - g.O6.value()) / P.l2
    np.testing.assert_allclose(d6(-paper.theta6_home(P)), [0, 0, 1], atol=1e-12)
    assert np.linalg.norm(d6(paper.theta6_home(P)) - [0, 0, 1]) > 1.0


def test_theta7_home_agrees():
    c = evaluate(P, np.array([H.theta1, H.theta2, H.theta6, paper.theta7_home(P)]))
    np.testing.assert_allclose(c.J[3, 2], P.k4 + P.l2, atol=1e-12)  # straight distal


def test_m_agrees_forces_parallel_at_home():
    g = geometry(P, H.q)
    for n in g.n:
        np.testing.assert_allclose(n.value(), g.n[2].value(), atol=1e-12)
    np.testing.assert_allclose(paper.m1(P), H.m1)
    np.testing.assert_allclose(paper.m2(P), -H.m1)


# --- spherical four-bar --------------------------------------------------------------------------------


def test_theta3_agrees_as_exterior_angle():
    """Printed theta3 is the turn of Rz in the chain: pi minus the interior angle at O3."""
    np.testing.assert_allclose(paper.theta3(P, T2), np.pi + G.theta3.v, atol=1e-10)
    assert np.all(paper.theta3_domain_ok(P, T2))


def test_theta5_other_assembly_mode_fails():
    """Printed theta5 is the other root of the theta3 equation: the anti-parallelogram mode."""
    A, B, Cc = paper.theta3_ABC(P, T2)
    other = -np.arctan2(B, A) + np.arccos(Cc / np.sqrt(A ** 2 + B ** 2))
    np.testing.assert_allclose(paper.theta5(P, T2), other, atol=1e-12)           # the other root
    assert np.all(np.abs(paper.theta5(P, T2) - (np.pi - G.theta5.v)) > 0.3)     # not the geometry's


def test_Theta2_Theta5_agrees_with_rho_to_far_ray():
    u2, u3, u4, u5 = _unit_vectors(G)
    L = np.cross(np.cross(u2, u5), np.cross(u3, u4))
    L /= np.linalg.norm(L, axis=-1, keepdims=True)
    rho = np.arccos(np.clip(np.sum(L * u2, -1), -1, 1))
    # torque ratio Theta2/Theta5 equals the velocity ratio dtheta5/dtheta2 (virtual power)
    np.testing.assert_allclose(paper.Theta2_Theta5(P, np.pi - rho), G.theta5.d[:, 1], rtol=1e-9)
    assert np.max(np.abs(paper.Theta2_Theta5(P, rho) - G.theta5.d[:, 1])) > 0.5


def test_Theta2_Theta3_sign_fails():
    u2, u3, u4, u5 = _unit_vectors(G)
    L = np.cross(np.cross(u2, u3), np.cross(u4, u5))
    L /= np.linalg.norm(L, axis=-1, keepdims=True)
    rho_p = np.pi - np.arccos(np.clip(np.sum(L * u2, -1), -1, 1))
    h = 1e-6
    dth3 = (paper.theta3(P, T2 + h) - paper.theta3(P, T2 - h)) / (2 * h)   # derivative of printed theta3
    ratio = paper.Theta2_Theta3(P, rho_p)
    np.testing.assert_allclose(np.abs(ratio), np.abs(G.theta3.d[:, 1]), rtol=1e-9)
    np.testing.assert_allclose(ratio, -dth3, rtol=1e-6)           # magnitude right, sign lost


def test_Theta2_f1_agrees():
    c = evaluate(P, QS)
    np.testing.assert_allclose(c.J[:, 0, 1], paper.Theta2_f1(P), rtol=1e-12)


def test_Theta2_f2_agrees():
    c = evaluate(P, QS)
    np.testing.assert_allclose(c.J[:, 1, 1], paper.Theta2_f2(P, G.theta5.d[:, 1]), rtol=1e-12)


def test_Theta6_Theta7_ratios_agree():
    rng = np.random.default_rng(2)
    q = H.q + rng.uniform(-0.3, 0.6, size=(200, 4))
    c = evaluate(P, q)
    ok = c.valid
    np.testing.assert_allclose(c.J[ok, 3, 3], paper.Theta7_f4(P))
    np.testing.assert_allclose(c.J[ok, 2, 2], paper.Theta6_f3(P))
    np.testing.assert_allclose(c.J[ok, 3, 2], paper.Theta6_f4(P, q[ok, 3]), atol=1e-12)


def test_S3_chain_with_printed_angles_agrees_on_distance_only():
    """The chain with printed theta3 reproduces |C S3| but not the direction of f3 at home."""
    s3 = paper.S3_chain(P, T2, paper.theta3(P, T2), np.full_like(T2, H.theta6))
    np.testing.assert_allclose(np.linalg.norm(s3, axis=-1), np.linalg.norm(G.S[2].value(), axis=-1), rtol=1e-12)
    # Printed theta6_home in the printed chain: f3 should equal f1's direction at home (Eq. m)
    f3 = paper.f3_direction(P, H.theta2, paper.theta3(P, H.theta2), paper.theta6_home(P))
    f1_dir = paper.f3_direction(P, H.theta2, paper.theta3(P, H.theta2), 0.0)
    assert np.isclose(np.linalg.norm(f3), 1.0)
    assert abs(np.dot(f3, f1_dir)) < 1.0 - 1e-3   # f3 turns with theta6: not fixed by the chain alone


def test_S4_chain_agrees_on_distance_only_with_theta7_plus_delta7_minus_pi():
    """The printed chain turns the distal phalanx by Ry(theta7), although theta7 = pi - delta7 is the
    straight finger: as printed |C S4| is wrong; with Ry(theta7 + delta7 - pi) it equals the geometry's."""
    th3, th6 = paper.theta3(P, T2), np.full_like(T2, H.theta6)
    for closed in (0.0, 0.4):
        q = QS.copy()
        q[:, 3] += closed
        d_geom = np.linalg.norm(geometry(P, q).S[3].value(), axis=-1)
        t7 = q[:, 3]
        printed = np.linalg.norm(paper.S4_chain(P, T2, th3, th6, t7), axis=-1)
        meant = np.linalg.norm(paper.S4_chain(P, T2, th3, th6, t7 + P.delta7 - np.pi), axis=-1)
        assert np.min(np.abs(printed - d_geom)) > 1e-3
        np.testing.assert_allclose(meant, d_geom, rtol=1e-12)


def test_S1_printed_not_at_distance_k1_fails():
    s1x, s1z = paper.S1_printed(P, T2)
    # the printed S1 has no y component given; even so |(S1x, S1z)| varies with theta2 although S1
    # is fixed on the link O2O3 at k1 from O2, so its distance to C is constant in the geometry
    d_geom = np.linalg.norm(G.S[0].value(), axis=-1)
    np.testing.assert_allclose(d_geom, d_geom[0], rtol=1e-12)
    assert np.ptp(np.hypot(s1x, s1z)) > 1e-3 * P.k1


def test_f1_printed_turns_on_the_wrong_cone_fails():
    """f1 is fixed on the link O2O3, which turns by theta2 about C O2: f1 stays on a cone about that
    axis, f1(theta2) . f1(home) = 1 - sin^2(b) (1 - cos(theta2 - theta2_home)), whatever the frame,
    with cos b = cos(m1) cos(alpha/2) by Eq. m (the direction that Theta2/f1, which agrees, uses).
    The printed f1 (y component not printed, nearly 0 at home) turns on a cone some 4 deg wider."""
    d = np.concatenate([np.linspace(-1.2, -0.6, 7), np.linspace(0.6, 1.2, 7)])
    fx, fz = paper.f1_printed(P, H.theta2 + d)
    hx, hz = paper.f1_printed(P, np.array(H.theta2))
    hy = np.sqrt(1 - hx ** 2 - hz ** 2)
    assert hy < 2e-3 and np.all(fx ** 2 + fz ** 2 <= 1)
    sin2b = 1 - (np.cos(H.m1) * np.cos(P.alpha / 2)) ** 2
    q = np.stack([np.full_like(d, H.theta1), H.theta2 + d, np.full_like(d, H.theta6), np.full_like(d, H.theta7)], -1)
    model = geometry(P, q).n[0].value() @ geometry(P, H.q).n[0].value()
    np.testing.assert_allclose(model, 1 - sin2b * (1 - np.cos(d)), atol=1e-12)     # the geometry: on that cone
    printed = (1 - (fx * hx + fz * hz)) / (1 - np.cos(d))      # sin^2 of the printed cone, less the unprinted f1y term
    unknown = hy * np.sqrt(1 - fx ** 2 - fz ** 2) / (1 - np.cos(d))
    assert np.all(np.abs(printed - sin2b) > 10 * unknown) and np.all(printed - sin2b > 0.03)
    widening = np.degrees(np.arcsin(np.sqrt(printed)) - np.arcsin(np.sqrt(sin2b)))
    assert np.all((widening > 2) & (widening < 6)), widening


# --- Loop 1 ----------------------------------------------------------------------------------------------


def test_P6_printed_not_on_sphere_fails():
    p6 = paper.P6_printed(P, T2, paper.theta3(P, T2))
    norms = np.linalg.norm(p6, axis=-1)
    assert np.ptp(norms) > 0.01          # a point of the spherical mechanism must keep |CP6|
    g_norm = np.linalg.norm(G.P6.value(), axis=-1)
    np.testing.assert_allclose(g_norm, P.r * np.cos(P.alpha / 2), rtol=1e-12)


def test_P6dot_printed_is_not_derivative_of_P6_fails():
    h = 1e-6
    th3 = lambda t: paper.theta3(P, t)  # noqa: E731
    fd = (paper.P6_printed(P, T2 + h, th3(T2 + h)) - paper.P6_printed(P, T2 - h, th3(T2 - h))) / (2 * h)
    d3 = (th3(T2 + h) - th3(T2 - h)) / (2 * h)
    printed = paper.P6dot_printed(P, T2, th3(T2), d3)
    for scale in (1.0, -P.z1, P.z1):    # neither as printed nor up to the factor z1
        assert np.max(np.abs(printed / scale - fd)) > 0.1


def test_N1_asin_of_a_velocity_fails():
    """Eq. N1 takes the asin of a velocity (m/rad): not dimensionless; in the table's mm, mostly undefined."""
    th3 = paper.theta3(P, T2)
    d3 = np.gradient(th3, T2)
    arg_m = paper.N1_Theta2_argument(P, paper.P6dot_printed(P, T2, th3, d3))
    Pmm = FingerParams(**{k: (v * 1000 if k in ('l1', 'l2', 'l3', 'a0', 'a1', 'a2', 'b1', 'b2', 'c0', 'c1',
                                                   'c2', 'k1', 'k2', 'k3', 'k4', 'h1') else v)
                          for k, v in P.as_dict().items()})
    arg_mm = paper.N1_Theta2_argument(Pmm, paper.P6dot_printed(Pmm, T2, th3, d3))
    np.testing.assert_allclose(arg_mm, 1000 * arg_m, rtol=1e-9)   # changes with the unit of length
    assert np.mean(np.abs(arg_mm) > 1.0) > 0.8                      # undefined over most of the sweep
    assert np.all(np.isnan(paper.N1_Theta2_printed(Pmm, paper.P6dot_printed(Pmm, T2, th3, d3))[np.abs(arg_mm) > 1]))


def test_psi1_printed_on_its_printed_inputs_fails():
    """Eq. psi1 takes the printed P6 and nu1, which both fail; on them it is far from the geometric
    psi1 (the turn of the P1 revolute), so it cannot be checked on its own."""
    P6 = paper.P6_printed(P, T2, paper.theta3(P, T2))
    psi1 = paper.psi1_printed(P, P6, paper.nu1_printed(P, P6))
    assert np.all(np.isfinite(psi1))
    err = np.abs(np.angle(np.exp(1j * (psi1 - G.psi1.v))))
    assert np.min(err) > 1.0


def test_psi1_minus_psi6_symmetry_agrees_up_to_orientation():
    np.testing.assert_allclose(G.psi1.v, G.psi6.v, atol=1e-12)   # psi1 = -psi6 with psi6 measured mirrored
    np.testing.assert_allclose(paper.psi6_printed(G.psi1.v), -G.psi6.v, atol=1e-12)


def test_nu1_printed_fails():
    nu = paper.nu1_printed(P, paper.P6_printed(P, T2, paper.theta3(P, T2)))
    assert np.min(np.abs(nu - G.nu1.v)) > 0.3


# --- Loops 2, 3, 4 ---------------------------------------------------------------------------------------


def test_z1_agrees():
    np.testing.assert_allclose(paper.z1(P), np.linalg.norm(G.O6.value(), axis=-1), rtol=1e-12)


def test_l1_prime_agrees():
    np.testing.assert_allclose(paper.l1_prime(P, G.nu1.v),
                               np.linalg.norm(G.P2.value() - G.P5.value(), axis=-1), rtol=1e-12)


def test_l2_prime_agrees_as_O6P8():
    rng = np.random.default_rng(3)
    q = H.q + rng.uniform(-0.3, 0.6, size=(100, 4))
    g = geometry(P, q)
    # law of cosines with the angle between O7O6 and O7P8, which is the paper's theta7
    np.testing.assert_allclose(paper.l2_prime(P, q[:, 3]), np.linalg.norm(g.P8.value() - g.O6.value(), axis=-1),
                               rtol=1e-12)


def test_theta6_prime_agrees_as_the_angle_at_O6():
    """theta'6: the signed angle at O6 from O6O7 to O6P8 about the intermediate axis O3 -> O4, with its
    sign rule (+ for pi < theta7 < 2 pi)."""
    t7 = np.linspace(0.3, 2 * np.pi - 0.3, 40)
    q = np.stack([np.full_like(t7, H.theta1), np.full_like(t7, H.theta2), np.full_like(t7, H.theta6), t7], -1)
    g = geometry(P, q)
    O3, O4, O6, O7, P8 = (getattr(g, k).value() for k in ('O3', 'O4', 'O6', 'O7', 'P8'))
    axis = (O4 - O3) / np.linalg.norm(O4 - O3, axis=-1, keepdims=True)
    a, b = O7 - O6, P8 - O6
    angle = np.arctan2(np.einsum('ij,ij->i', np.cross(a, b), axis), np.einsum('ij,ij->i', a, b))
    np.testing.assert_allclose(paper.theta6_prime(P, t7), angle, atol=1e-12)


def test_l2_second_and_Z_P6P8_printed_identical_fails():
    t6, t7 = np.meshgrid(np.linspace(1.5, 3.0, 9), np.linspace(1.0, 2.5, 9))
    np.testing.assert_array_equal(paper.l2_second(P, t6, t7), paper.Z_P6P8(P, t6, t7))
    # two different lengths (an in-plane and an axial component of P6P8) cannot be equal everywhere;
    # with the printed theta6 (<0 at home) even the sign flips relative to the geometry
    assert np.ptp(paper.l2_second(P, t6, t7)) > 0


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


def test_d0_printed_is_a_distance():
    th1, ps1, ps2 = np.meshgrid(*[np.linspace(-np.pi, np.pi, 15)] * 3)
    d = paper.d0(P, th1, ps1, ps2)
    assert np.all(d >= abs(P.a0 - P.c0) - 1e-12) and np.all(d <= P.a0 + P.c0 + 1e-12)


# --- Loop 2 torque ratios ---------------------------------------------------------------------------------

T7 = np.linspace(1.2, 2.6, 29)


def _printed_ratio_vs_derivative(psi5_of, ratio: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ratio, dpsi5/dx by central difference of the printed psi5) where both are defined (> 10 points)."""
    h = 1e-6
    dpsi = (psi5_of(x + h) - psi5_of(x - h)) / (2 * h)
    ok = np.isfinite(ratio) & np.isfinite(dpsi)
    assert ok.sum() > 10
    return ratio[ok], dpsi[ok]


def test_Gamma5_Theta7_is_the_velocity_ratio_of_printed_psi5():
    """Printed d', e', f' are the theta7-derivatives of d, e, f: the ratio is dpsi5/dtheta7 exactly.

    By virtual power a torque ratio Gamma5/Theta7 is theta7_dot/psi5_dot, the inverse of what is
    printed: the expression is a velocity ratio named as a torque ratio.
    """
    th6, ps6 = 2.6, 0.3
    ratio, dpsi = _printed_ratio_vs_derivative(lambda t7: paper.psi5_O75(P, th6, ps6, t7),
                                               paper.Gamma5_Theta7(P, th6, ps6, T7), T7)
    np.testing.assert_allclose(ratio, dpsi, rtol=1e-5)
    assert np.max(np.abs(ratio * dpsi - 1.0)) > 0.1        # not the inverse (the torque ratio)


def test_Gamma5_Gamma6_is_the_velocity_ratio_of_printed_psi5():
    """Eq. Gamma65 is dpsi5/dpsi6 of Eq. psi5 with the d, e, f of M_P65 (its d' equals its e)."""
    ps6 = np.linspace(-0.6, 0.6, 25)
    th6, th7 = 2.3, 1.9
    ratio, dpsi = _printed_ratio_vs_derivative(lambda x: paper.psi5_P65(P, th6, th7, x),
                                               paper.Gamma5_Gamma6(P, th6, th7, ps6), ps6)
    np.testing.assert_allclose(ratio, dpsi, rtol=1e-5, atol=1e-9)


# --- Loop 3: the planar 4R solutions, checked as loop closures and by their velocity ratios ----------

PSI5P = np.linspace(-2.6, -0.4, 23)     # crank angles psi'5 for which the printed 4R closes


def _rot(v, a):
    c, s = np.cos(a), np.sin(a)
    return np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], -1)


def _fourbar(ground, crank, coupler, rocker, crank_angle, coupler_angle):
    """Planar 4R P5 (0, 0) - P4 (crank) - P3 (coupler) - P2 (ground, 0): residual |P3 - P2| - rocker.

    The coupler angle is measured from the crank's direction (the frame the printed A, B, C use).
    """
    p4 = crank * np.stack([np.cos(crank_angle), np.sin(crank_angle)], -1)
    u = _rot(np.stack([np.cos(coupler_angle), np.sin(coupler_angle)], -1), crank_angle)
    p3 = p4 + coupler * u
    return np.linalg.norm(p3 - np.stack([ground, np.zeros_like(ground)], -1), axis=-1) - rocker, p3


# The paper's Loop 3 puts the crank P5P4 on the rocker P5P7 (Eq. moneq7 turns c1 by psi'5, the angle
# of P5P7): the model turns it by gamma5 at home (docs/model.md). The forms below that need P4 are
# checked on the model's geometry with the paper's placement, gamma5 = 0.
PAPER_LOOP3 = replace(layout(P), gamma5=0.0)
Q3 = H.q + np.random.default_rng(5).uniform(-0.3, 0.3, size=(200, 4))


def _signed(a, b, axis):
    return np.arctan2(np.einsum('ij,ij->i', np.cross(a, b), axis), np.einsum('ij,ij->i', a, b))


def _centre(g):
    """C, on P2P1 at z1 from P2 (P2 = -z1 p1)."""
    P1, P2 = g.P1.value(), g.P2.value()
    return P2 + paper.z1(P) * (P1 - P2) / np.linalg.norm(P1 - P2, axis=-1, keepdims=True)


def _wrap(x):
    return np.angle(np.exp(1j * x))


def test_psi5_prime_agrees_as_the_angle_from_P5P7_to_P5P2():
    g = geometry(P, Q3)
    assert np.all(g.reason == 0)
    n = g.n_pi.value()
    P2, P5, P7 = g.P2.value(), g.P5.value(), g.P7.value()
    d7 = P7 - P5
    d7 -= np.einsum('ij,ij->i', d7, n)[:, None] * n               # P7 stands off Pi: its projection
    angle = _signed(d7, P2 - P5, n)
    np.testing.assert_allclose(_wrap(paper.psi5_prime(g.nu1.v, g.psi5.v) - angle), 0.0, atol=1e-12)


def test_c1_prime_uses_psi6_where_the_angle_at_P5_is_meant_fails():
    """Eq. c'1 = |V1 P4| by the law of cosines in (C, P5, P4), whose angle at P5 is psi5 (P4 on P5P7):
    with psi5 it is exact; with the printed psi6 (a turn about C P6, not an angle in Pi) it is not."""
    g = geometry(P, Q3, PAPER_LOOP3)
    assert np.all(g.reason == 0)
    cp4 = np.linalg.norm(g.P4.value() - _centre(g), axis=-1)
    np.testing.assert_allclose(paper.c1_prime(P, g.psi5.v), cp4, rtol=1e-12)
    assert np.max(np.abs(paper.c1_prime(P, g.psi6.v) - cp4)) > 0.005


def test_nu1_prime_agrees_as_the_angle_P4_C_P2():
    """Eq. nu'1: the angle at V1 (= C) between V1P4 and V1P2, given c'1 = |V1 P4|."""
    g = geometry(P, Q3, PAPER_LOOP3)
    C = _centre(g)
    a, b = g.P4.value() - C, g.P2.value() - C
    cp4 = np.linalg.norm(a, axis=-1)
    angle = np.arccos(np.einsum('ij,ij->i', a, b) / cp4 / np.linalg.norm(b, axis=-1))
    np.testing.assert_allclose(paper.nu1_prime(P, g.nu1.v, cp4), angle, atol=1e-12)


def test_psi2_relation_agrees_up_to_orientation():
    """psi2 = psi'2 - nu1/2 holds with psi2 (from P2C) and psi'2 (from P2P5, to the lever P2P3) both
    measured about -n_Pi; the model measures psi2 about +n_Pi."""
    g = geometry(P, Q3)
    n = g.n_pi.value()
    P2, P3, P5 = g.P2.value(), g.P3.value(), g.P5.value()
    psi2p = _signed(P5 - P2, P3 - P2, -n)
    np.testing.assert_allclose(_wrap(paper.psi2(g.nu1.v, psi2p) + g.psi2.v), 0.0, atol=1e-12)


def test_psi4_agrees_as_fourbar_closure():
    """Eq. moneq7 solves the 4R (ground l'1, crank c1 at psi'5, coupler b1, rocker a1), coupler angle from the crank."""
    l1p = paper.l1_prime(P, G.nu1.v[20])
    psi4 = paper.psi4(P, PSI5P, l1p)
    ok = np.isfinite(psi4)
    assert ok.sum() > 10
    res, _ = _fourbar(np.full_like(PSI5P, l1p), P.c1, P.b1, P.a1, PSI5P, psi4)
    np.testing.assert_allclose(res[ok], 0.0, atol=1e-12)


def test_psi4_prime_agrees_as_fourbar_closure():
    """Eq. psi'4: the same 4R with ground z1 and crank c'1 at nu'1."""
    c1p = paper.c1_prime(P, 0.9)
    nu1p = np.linspace(0.3, 2.8, 26)
    psi4p = paper.psi4_prime(P, nu1p, c1p)
    ok = np.isfinite(psi4p)
    assert ok.sum() > 10
    res, _ = _fourbar(np.full_like(nu1p, paper.z1(P)), c1p, P.b1, P.a1, nu1p, psi4p)
    np.testing.assert_allclose(res[ok], 0.0, atol=1e-12)


def _rocker_angle(ground, crank_angle, coupler_angle):
    _, p3 = _fourbar(ground, P.c1, P.b1, P.a1, crank_angle, coupler_angle)
    return np.arctan2(p3[..., 1], p3[..., 0] - ground)


def test_Gamma2_Gamma5_agrees_as_inverse_velocity_ratio():
    """h2 / (h2 + l'1) equals dpsi'5/dphi2, the torque ratio Gamma2/Gamma5 of the 4R by virtual power."""
    l1p = paper.l1_prime(P, G.nu1.v[20])
    g = np.full_like(PSI5P, l1p)
    h = 1e-6
    phi = lambda a: _rocker_angle(g, a, paper.psi4(P, a, l1p))  # noqa: E731
    dphi = (phi(PSI5P + h) - phi(PSI5P - h)) / (2 * h)
    ratio = paper.Gamma2_Gamma5(paper.h2(P, paper.psi4(P, PSI5P, l1p), PSI5P), l1p)
    ok = np.isfinite(ratio) & np.isfinite(dphi)
    assert ok.sum() > 10
    np.testing.assert_allclose(ratio[ok], dphi[ok], rtol=1e-5)


def test_psi2_prime_uses_l1_where_the_ground_l1_prime_is_meant_fails():
    """Eq. moneq9 closes the 4R of ground l1 (61 mm); the loop's ground is l'1 = |P5 P2| (75 mm here)."""
    l1p = paper.l1_prime(P, G.nu1.v[20])
    psi2p = paper.psi2_prime(P, PSI5P)
    ok = np.isfinite(psi2p)
    assert ok.sum() > 5
    # psi'2 as printed is the angle of the lever a1 at P2 of the 4R with ground l1 (from the line P2 -> P5)
    def closure(ground, angle):
        p3 = np.stack([ground + P.a1 * np.cos(np.pi - angle), P.a1 * np.sin(np.pi - angle)], -1)
        p4 = P.c1 * np.stack([np.cos(PSI5P), np.sin(PSI5P)], -1)
        return np.abs(np.linalg.norm(p3 - p4, axis=-1) - P.b1)
    own = np.minimum(closure(P.l1, psi2p), closure(P.l1, -psi2p))
    np.testing.assert_allclose(own[ok], 0.0, atol=1e-9)          # consistent with its own ground l1
    meant = np.minimum(closure(l1p, psi2p), closure(l1p, -psi2p))
    assert np.median(meant[ok]) > 1e-3                            # but not with the loop's ground l'1
    assert abs(l1p - P.l1) > 0.01



def test_Gamma2_N1_agrees_with_its_sign_convention():
    """-h1 / (h1 + z1) equals -dphi2/dnu'1 of the 4R (V1, P4, P3, P2): Eq. moneq8ter's minus is the
    opposite sense of nu'1 (Eq. nu'1 has -nu1)."""
    c1p = paper.c1_prime(P, 0.9)
    z = paper.z1(P)
    nu1p = np.linspace(0.3, 2.8, 26)
    h = 1e-6

    def phi(a):
        _, p3 = _fourbar(np.full_like(a, z), c1p, P.b1, P.a1, a, paper.psi4_prime(P, a, c1p))
        return np.arctan2(p3[..., 1], p3[..., 0] - z)
    dphi = (phi(nu1p + h) - phi(nu1p - h)) / (2 * h)
    ratio = paper.Gamma2_N1(P, paper.h1(c1p, paper.psi4_prime(P, nu1p, c1p), nu1p))
    ok = np.isfinite(ratio) & np.isfinite(dphi)
    assert ok.sum() > 10
    np.testing.assert_allclose(ratio[ok], -dphi[ok], rtol=1e-5)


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

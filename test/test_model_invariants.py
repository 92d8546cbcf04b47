"""Invariants of the geometric finger model, over grids covering the valid range."""
from __future__ import annotations

import numpy as np
import pytest

from hand_grasp.model import FingerParams, Reason, evaluate, geometry, home
from hand_grasp.model.criterion import f_printed_inverse

P = FingerParams()
H = home(P)


def grid(n: int = 7, span=(0.3, 0.5, 0.8, 0.8)) -> np.ndarray:
    """Configurations around home, shape (n, n, n, n, 4); the closing side gets the larger span."""
    axes = [np.linspace(h - s / 2, h + s, n) for h, s in zip(H.q, span)]
    return np.stack(np.meshgrid(*axes, indexing='ij'), -1)


Q = grid()
G = geometry(P, Q)
OK = G.reason == 0


def centre(q: np.ndarray) -> np.ndarray:
    """m, position of C (it turns with theta1 about O1 = (0, 0, -h1)), shape q.shape[:-1] + (3,)."""
    phi = q[..., 0] - H.theta1
    return np.stack([np.sin(phi) * P.h1, np.zeros_like(phi), (np.cos(phi) - 1.0) * P.h1], -1)


def test_grid_is_mostly_valid():
    assert OK.mean() > 0.8


def test_spherical_fourbar_keeps_arcs_and_sphere():
    cen = centre(Q)
    u = [(getattr(G, k).value() - cen) / P.r for k in ('O2', 'O3', 'O4', 'O5')]
    for v in u:
        np.testing.assert_allclose(np.linalg.norm(v, axis=-1)[OK], 1.0, atol=1e-12)
    dot = lambda a, b: np.sum(a * b, -1)[OK]  # noqa: E731
    np.testing.assert_allclose(dot(u[0], u[1]), np.cos(P.alpha), atol=1e-12)   # O2O3 = alpha
    np.testing.assert_allclose(dot(u[1], u[2]), np.cos(P.eta), atol=1e-12)     # O3O4 = eta
    np.testing.assert_allclose(dot(u[2], u[3]), np.cos(P.alpha), atol=1e-12)   # O4O5 = alpha
    np.testing.assert_allclose(dot(u[3], u[0]), np.cos(P.eta), atol=1e-12)     # O5O2 = eta


def test_points_of_spherical_mechanism_on_their_spheres():
    cen = centre(Q)
    rad = lambda k: np.linalg.norm(getattr(G, k).value() - cen, axis=-1)[OK]  # noqa: E731
    np.testing.assert_allclose(rad('O6'), P.z1, atol=1e-12)                     # Eq. moneq4
    np.testing.assert_allclose(rad('P1'), P.r * np.cos(P.alpha / 2), atol=1e-12)
    np.testing.assert_allclose(rad('P6'), P.r * np.cos(P.alpha / 2), atol=1e-12)
    np.testing.assert_allclose(rad('P2'), P.z1, atol=1e-12)
    np.testing.assert_allclose(rad('P5'), P.z1, atol=1e-12)


def test_every_loop_closes():
    d = lambda a, b: np.linalg.norm(getattr(G, a).value() - getattr(G, b).value(), axis=-1)[OK]  # noqa: E731
    np.testing.assert_allclose(d('O6', 'O7'), P.l2, atol=1e-12)
    np.testing.assert_allclose(d('O7', 'P8'), P.c2, atol=1e-12)    # Loop 2 crank
    np.testing.assert_allclose(d('P7', 'P8'), P.b2, atol=1e-12)    # Loop 2 rod
    np.testing.assert_allclose(d('P5', 'P7'), P.a2, atol=1e-12)    # Loop 2 rocker
    np.testing.assert_allclose(d('P5', 'P4'), P.c1, atol=1e-12)    # Loop 3 rocker arm
    np.testing.assert_allclose(d('P4', 'P3'), P.b1, atol=1e-12)    # Loop 3 rod
    np.testing.assert_allclose(d('P3', 'P2'), P.a1, atol=1e-12)    # Loop 3 lever
    np.testing.assert_allclose(d('P2', 'P11'), P.c0, atol=1e-12)   # Loop 4 lever
    np.testing.assert_allclose(d('P9', 'P11'), G.d0.v[OK], atol=1e-12)
    # the planar loop 3 stays in plane Pi, whose normal is the axis of V1
    n = G.n_pi.value()[OK]
    for k in ('P2', 'P3', 'P4', 'P5'):
        pt = getattr(G, k).value()[OK] - getattr(G, 'P2').value()[OK]
        np.testing.assert_allclose(np.sum(pt * n, -1), 0.0, atol=1e-12)


def _fd(fun, q, h=1e-6):
    cols = []
    for j in range(4):
        e = np.zeros(4)
        e[j] = h
        cols.append((fun(q + e) - fun(q - e)) / (2 * h))
    return np.stack(cols, -1)


@pytest.mark.parametrize('name', ['O6', 'O7', 'P8', 'P7', 'P4', 'P3', 'P11', 'S1', 'S2', 'S3', 'S4'])
def test_analytic_derivatives_equal_central_differences(name):
    q = grid(4).reshape(-1, 4)

    def pos(qq):
        g = geometry(P, qq)
        return (g.S[int(name[1]) - 1] if name.startswith('S') else getattr(g, name)).value()

    g = geometry(P, q)
    v = g.S[int(name[1]) - 1] if name.startswith('S') else getattr(g, name)
    ok = g.reason == 0
    np.testing.assert_allclose(v.jac()[ok], _fd(pos, q)[ok], atol=1e-8)


def test_d0_gradient_equals_central_difference():
    q = grid(4).reshape(-1, 4)
    g = geometry(P, q)
    ok = g.reason == 0
    fd = _fd(lambda qq: geometry(P, qq).d0.v, q)
    np.testing.assert_allclose(g.d0.d[ok], fd[ok], atol=1e-9)


def test_home_is_the_straight_finger_of_the_closed_forms():
    g = geometry(P, H.q)
    X = np.array([1.0, 0.0, 0.0])
    for n in g.n:  # Eq. m: f1, f2 parallel to f3, f4 at home
        np.testing.assert_allclose(n.value(), X, atol=1e-12)
    d6 = (g.O7.value() - g.O6.value()) / P.l2
    np.testing.assert_allclose(d6, [0, 0, 1], atol=1e-12)
    # at theta2_home (Eq. theta2) the quadrilateral is the spherical rectangle: equal angles
    np.testing.assert_allclose(abs(float(g.theta3.v)), abs(H.theta2), atol=1e-12)
    np.testing.assert_allclose(abs(float(g.theta5.v)), abs(H.theta2), atol=1e-12)
    assert int(g.reason) == 0


def test_J_at_home_reduces_to_planar_three_phalanx_finger():
    """Birglen & Gosselin 2004: contacts 3, 4 on a planar finger with proximal length l1p at angle th2p."""
    c = evaluate(P, H.q)
    J = c.J
    phi7 = H.theta7 + P.delta7 - np.pi                 # relative distal flexion, 0 at home
    # planar equivalent: proximal link C->O6 seen from O1 (length and angle to the intermediate)
    O6 = geometry(P, H.q).O6.value() - np.array([0, 0, -P.h1])
    l1p = np.hypot(O6[0], O6[2])
    th2p = np.arctan2(O6[0], O6[2])                    # angle between proximal link and intermediate
    J_planar = np.array([
        [P.k3 + l1p * np.cos(th2p), P.k3, 0.0],
        [P.k4 + l1p * np.cos(th2p) + P.l2 * np.cos(phi7), P.k4 + P.l2 * np.cos(phi7), P.k4],
    ])
    # Birglen's J in (theta1, theta6, theta7) for rows 3 and 4; the O1 offset is part of l1p
    np.testing.assert_allclose(J[2:, [0, 2, 3]], J_planar, atol=1e-12)
    # J is lower block-triangular (Eq. JJ): f1, f2 do not load theta6, theta7; f3 does not load theta7
    assert J[0, 2] == J[0, 3] == J[1, 2] == J[1, 3] == J[2, 3] == 0.0


def test_virtual_power_balances():
    """t . (T qdot) == f . (J qdot) for random admissible qdot, at every valid configuration."""
    q = grid(5).reshape(-1, 4)
    c = evaluate(P, q, f10=2.5)
    rng = np.random.default_rng(0)
    qdot = rng.normal(size=q.shape)
    ok = c.valid
    p_act = 2.5 * np.einsum('...j,...j->...', c.T[..., 0, :], qdot)
    p_contact = np.einsum('...i,...ij,...j->...', c.f, c.J, qdot)
    np.testing.assert_allclose(p_act[ok], p_contact[ok], rtol=1e-9, atol=1e-12)


def test_virtual_power_rejects_printed_inverse():
    """The printed f = J^-T T^-T t breaks the power balance with this T (it needs T's inverse map)."""
    q = grid(3).reshape(-1, 4)
    c = evaluate(P, q)
    ok = c.valid
    f_bad = f_printed_inverse(c.J[ok], c.T[ok], P.f10)
    qdot = np.random.default_rng(1).normal(size=(ok.sum(), 4))
    p_act = P.f10 * np.einsum('...j,...j->...', c.T[ok][..., 0, :], qdot)
    p_bad = np.einsum('...i,...ij,...j->...', f_bad, c.J[ok], qdot)
    assert np.median(np.abs(p_act - p_bad) / np.abs(p_act)) > 0.1


def test_f_is_linear_in_f10():
    q = grid(3).reshape(-1, 4)
    a, b = evaluate(P, q, f10=1.0), evaluate(P, q, f10=7.0)
    ok = a.valid
    np.testing.assert_allclose(b.f[ok], 7.0 * a.f[ok], rtol=1e-12)
    np.testing.assert_allclose(evaluate(P, q, f10=0.0).f[ok], 0.0)


def test_positive_f10_closes_the_finger():
    c = evaluate(P, H.q)
    assert c.T[0, 0] > 0  # actuator torque on theta1 at home
    assert c.T[0, 2] > 0 and c.T[0, 3] > 0  # and on the intermediate and distal joints


def test_invalid_configurations_are_reported_never_silent_nan():
    q = np.array([[H.theta1, H.theta2, H.theta6, H.theta7],
                  [np.nan, H.theta2, H.theta6, H.theta7],
                  [H.theta1, H.theta2 + 1.5, H.theta6, H.theta7],          # Loop 2 cannot reach
                  [H.theta1, 0.0, H.theta6, H.theta7]])                   # theta2 = 0: four-bar folds
    c = evaluate(P, q)
    assert c.valid[0] and np.all(np.isfinite(c.f[0]))
    assert c.reason[1] & Reason.NOT_FINITE
    assert c.reason[2] & Reason.CLOSURE_LOOP2
    assert c.reason[3] & Reason.CLOSURE_SPHERICAL
    nan_rows = np.any(np.isnan(c.f), axis=-1)
    assert np.array_equal(nan_rows, ~c.valid)      # NaN exactly where a reason is given


def test_broadcasting_shapes():
    q = grid(3)
    c = evaluate(P, q[:, :, :, :1], f10=np.array([1.0, 2.0])[None, None, None, :])
    assert c.f.shape == (3, 3, 3, 2, 4) and c.J.shape == (3, 3, 3, 2, 4, 4)
    assert c.valid.shape == c.reason.shape == (3, 3, 3, 2)


def test_pure_python_fallback_gives_the_same_numbers():
    """Without numba (NUMBA_DISABLE_JIT=1) the kernel runs as plain Python with the same results."""
    import json
    import os
    import subprocess
    import sys
    code = ('import json; from hand_grasp.model import FingerParams, evaluate, home; p = FingerParams(); '
            'print(json.dumps(evaluate(p, home(p).q + 0.1).f.tolist()))')
    out = subprocess.run([sys.executable, '-c', code], env=dict(os.environ, NUMBA_DISABLE_JIT='1'),
                         capture_output=True, text=True, timeout=120, check=True).stdout
    np.testing.assert_allclose(json.loads(out), evaluate(P, H.q + 0.1).f, rtol=1e-12)


def test_evaluate_at_nominal_locations_equals_evaluate_and_locations_matter():
    from hand_grasp.model import evaluate_at
    q = grid(3).reshape(-1, 4)
    k_nom = np.array([P.k1, P.k2, P.k3, P.k4])
    a, b = evaluate(P, q), evaluate_at(P, q, k_nom)
    np.testing.assert_array_equal(a.valid, b.valid)
    np.testing.assert_allclose(b.f[b.valid], a.f[a.valid], rtol=1e-12, atol=1e-15)
    c = evaluate_at(P, q, k_nom * np.array([1.0, 1.0, 1.5, 0.5]))
    assert np.max(np.abs(c.f[c.valid] - a.f[a.valid])) > 1e-3
    # and it equals the model with those k as parameters
    p2 = P.with_(k3=P.k3 * 1.5, k4=P.k4 * 0.5)
    np.testing.assert_allclose(c.f[c.valid], evaluate(p2, q).f[c.valid], rtol=1e-10, atol=1e-13)


def test_J_and_T_of_a_geometry_equal_the_criterion_s():
    # jacobian_J / transmission_T (Eqs. JJ and "Evaluation of matrix T" on a FingerGeometry) are the
    # readable forms of what the compiled kernel computes
    from hand_grasp.model import jacobian_J, layout, transmission_T
    q = Q[OK][:200]
    c = evaluate(P, q)
    g = geometry(P, q)
    assert np.allclose(jacobian_J(g), c.J, rtol=1e-10, atol=1e-12)
    T = transmission_T(g, layout(P).actuator_sign)
    assert np.allclose(T, c.T, rtol=1e-10, atol=1e-12)
    assert np.all(T[:, 1:, 1:] == np.eye(3)) and np.all(T[:, 1:, 0] == 0.0)

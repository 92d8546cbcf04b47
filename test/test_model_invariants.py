"""Invariants of the geometric finger model, checked against independent oracles.

Nothing here compares the model with itself: distances and angles come from the points, derivatives
from central differences of the points, the power balance from finite differences of S_i and d0
(not from J and T), the home Jacobian from the planar finger's closed forms.
"""
from __future__ import annotations

import numpy as np
import pytest

from hand_grasp.model import FingerParams, Reason, evaluate, geometry, home, layout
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


def centre(p: FingerParams, q: np.ndarray) -> np.ndarray:
    """m, C at q (..., 4): C0 = 0 turned by theta1 - theta1_home about the flexion axis (P1, y_F)."""
    P1 = layout(p).P1
    phi = q[..., 0] - home(p).theta1
    c, s = np.cos(phi), np.sin(phi)
    v = -P1                                              # C0 - P1
    return np.stack([P1[0] + c * v[0] + s * v[2], np.zeros_like(phi), P1[2] - s * v[0] + c * v[2]], -1)


def dist(g, a: str, b: str, ok=OK) -> np.ndarray:
    return np.linalg.norm(getattr(g, a).value() - getattr(g, b).value(), axis=-1)[ok]


def test_grid_is_valid():
    assert OK.all()


def test_spherical_fourbar_keeps_arcs_and_sphere():
    cen = centre(P, Q)
    u = [(getattr(G, k).value() - cen) / P.r for k in ('O2', 'O3', 'O4', 'O5')]
    for v in u:
        np.testing.assert_allclose(np.linalg.norm(v, axis=-1)[OK], 1.0, atol=1e-12)
    dot = lambda a, b: np.sum(a * b, -1)[OK]  # noqa: E731
    np.testing.assert_allclose(dot(u[0], u[1]), np.cos(P.alpha), atol=1e-12)   # O2O3 = alpha
    np.testing.assert_allclose(dot(u[1], u[2]), np.cos(P.eta), atol=1e-12)     # O3O4 = eta
    np.testing.assert_allclose(dot(u[2], u[3]), np.cos(P.alpha), atol=1e-12)   # O4O5 = alpha
    np.testing.assert_allclose(dot(u[3], u[0]), np.cos(P.eta), atol=1e-12)     # O5O2 = eta


def test_every_loop_closes():
    np.testing.assert_allclose(dist(G, 'P1', 'O6'), 2 * P.z1 * np.cos(G.nu1.v[OK] / 2), atol=1e-12)  # l'1
    np.testing.assert_allclose(dist(G, 'O6', 'O7'), P.l2, atol=1e-12)
    np.testing.assert_allclose(dist(G, 'O7', 'P8'), P.c2, atol=1e-12)    # Loop 2 crank
    np.testing.assert_allclose(dist(G, 'P7', 'P8'), P.b2, atol=1e-12)    # Loop 2 rod
    np.testing.assert_allclose(dist(G, 'P5', 'P7'), P.a2, atol=1e-12)    # Loop 2 rocker
    np.testing.assert_allclose(dist(G, 'P5', 'P4'), P.c1, atol=1e-12)    # Loop 3 crank, on the rocker
    np.testing.assert_allclose(dist(G, 'P4', 'P7'), P.a2 - P.c1, atol=1e-12)
    np.testing.assert_allclose(dist(G, 'P4', 'P3'), P.b1, atol=1e-12)    # Loop 3 rod
    np.testing.assert_allclose(dist(G, 'P3', 'P2'), P.a1, atol=1e-12)    # Loop 3 lever
    np.testing.assert_allclose(dist(G, 'P11', 'P2'), P.c0, atol=1e-12)   # Loop 4 lever
    np.testing.assert_allclose(dist(G, 'P11', 'P3'), P.a1 - P.c0, atol=1e-12)
    np.testing.assert_allclose(dist(G, 'P9', 'P11'), G.d0.v[OK], atol=1e-12)
    # the planar five-bar (P2, P3, P4, P5, V1 = C) and the rocker P5P7 lie in plane Pi
    n = G.n_pi.value()[OK]
    C = centre(P, Q)[OK]
    for k in ('P1', 'P3', 'P4', 'P5', 'P7', 'P11'):
        np.testing.assert_allclose(np.sum((getattr(G, k).value()[OK] - C) * n, -1), 0.0, atol=1e-12)


def test_phalanges_turn_about_the_joint_axis_and_stay_in_its_plane():
    y6 = G.y6.value()[OK]
    for a, b in (('O6', 'O7'), ('O7', 'P8'), ('O6', 'P8')):
        v = getattr(G, b).value()[OK] - getattr(G, a).value()[OK]
        np.testing.assert_allclose(np.sum(v * y6, -1), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.sum(G.d7.value()[OK] * y6, -1), 0.0, atol=1e-12)
    # the joint axis is the coupler's chord O4 -> O3
    u = (G.O3.value() - G.O4.value())[OK]
    np.testing.assert_allclose(np.cross(u, y6), 0.0, atol=1e-12)
    assert np.all(np.sum(u * y6, -1) > 0)


def _fd(fun, q, h=1e-6):
    cols = []
    for j in range(4):
        e = np.zeros(4)
        e[j] = h
        cols.append((fun(q + e) - fun(q - e)) / (2 * h))
    return np.stack(cols, -1)


@pytest.mark.parametrize('name', ['O6', 'O7', 'P8', 'P7', 'P4', 'P3', 'P11', 'S1', 'S2', 'S3', 'S4', 'n1', 'n2',
                                  'n3', 'n4', 'n_pi'])
def test_analytic_derivatives_equal_central_differences(name):
    q = grid(4).reshape(-1, 4)

    def item(g):
        if name[0] in 'Sn' and name[1:].isdigit():
            return (g.S if name[0] == 'S' else g.n)[int(name[1]) - 1]
        return getattr(g, name)

    g = geometry(P, q)
    ok = g.reason == 0
    np.testing.assert_allclose(item(g).jac()[ok], _fd(lambda qq: item(geometry(P, qq)).value(), q)[ok], atol=1e-8)


@pytest.mark.parametrize('name', ['d0', 'psi5', 'psi2', 'nu1', 'psi1', 'psi6'])
def test_angle_derivatives_equal_central_differences(name):
    q = grid(4).reshape(-1, 4)
    g = geometry(P, q)
    ok = g.reason == 0
    fd = _fd(lambda qq: getattr(geometry(P, qq), name).v, q)
    np.testing.assert_allclose(getattr(g, name).d[ok], fd[ok], atol=1e-8)


def test_home_is_the_straight_finger_of_the_closed_forms():
    g = geometry(P, H.q)
    X = np.array([1.0, 0.0, 0.0])
    for n in g.n:  # Eq. m: f1, f2 parallel to f3, f4 at home, all along the closing direction
        np.testing.assert_allclose(n.value(), X, atol=1e-12)
    for d in (g.d6, g.d7):
        np.testing.assert_allclose(d.value(), [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose((g.O6.value() - g.P1.value()) / P.l1, [0, 0, 1], atol=1e-12)
    # at theta2_home (Eq. theta2) the quadrilateral is the spherical rectangle: equal angles
    np.testing.assert_allclose(abs(float(g.theta3.v)), abs(H.theta2), atol=1e-12)
    np.testing.assert_allclose(abs(float(g.theta5.v)), abs(H.theta2), atol=1e-12)
    assert int(g.reason) == 0


def planar_J(p: FingerParams) -> np.ndarray:
    """Birglen & Gosselin (2004): J of the straight planar three-phalanx finger of phalanx lengths l1, l2
    in (theta1, theta6, theta7), contacts at k_i on each; rows 1, 2: S1, S2 at k1, k2 on the proximal one."""
    return np.array([[p.k1, 0.0, 0.0], [p.k2, 0.0, 0.0], [p.l1 + p.k3, p.k3, 0.0],
                     [p.l1 + p.l2 + p.k4, p.l2 + p.k4, p.k4]])


DESIGNS = [FingerParams(), FingerParams().with_(alpha=np.radians(70)), FingerParams().with_(eta=np.radians(30)),
           FingerParams().with_(l1=0.07, k1=0.035, k2=0.035), FingerParams().with_(alpha=np.radians(95),
                                                                                  eta=np.radians(35))]


@pytest.mark.parametrize('p', DESIGNS, ids=lambda p: f'alpha{np.degrees(p.alpha):.0f}-eta{np.degrees(p.eta):.0f}'
                                                      f'-l1{p.l1 * 1000:.0f}')
def test_J_at_home_is_the_planar_three_phalanx_finger_with_the_table_s_lengths(p):
    """Rule 6: with O1 through P1 and O6 at the O3O4 midpoint the proximal phalanx P1O6 is l1 long, and J
    at home is the planar finger of phalanx lengths l1, l2 (J11 = k1, J31 = l1 + k3, J41 = l1 + l2 + k4)."""
    c = evaluate(p, home(p).q)
    np.testing.assert_allclose(c.J[:, [0, 2, 3]], planar_J(p), atol=1e-9)
    np.testing.assert_allclose(c.J[2:, 1], 0.0, atol=1e-12)        # theta2 does not load S3, S4 at home
    # J is lower block-triangular (Eq. JJ): f1, f2 do not load theta6, theta7; f3 does not load theta7
    assert c.J[0, 2] == c.J[0, 3] == c.J[1, 2] == c.J[1, 3] == c.J[2, 3] == 0.0


def test_J_of_the_distal_flexed_finger_is_planar():
    """The distal phalanx flexed by phi7 (theta1, theta2, theta6 at home), force normal to it: the planar
    finger's J41 = k4 + (l1 + l2) cos(phi7), J43 = k4 + l2 cos(phi7) (= Theta6/f4), J44 = k4."""
    for phi7 in (0.3, 0.9, 1.4):
        c = evaluate(P, H.q + np.array([0, 0, 0, phi7]))
        np.testing.assert_allclose(c.J[3, [0, 2, 3]], [P.k4 + (P.l1 + P.l2) * np.cos(phi7),
                                                       P.k4 + P.l2 * np.cos(phi7), P.k4], atol=1e-12)


def test_virtual_power_balances_with_finite_differences_of_the_points():
    """f10 * (-s) dd0 = sum_i f_i n_i . dS_i for small admissible motions, d0 and S_i differenced
    directly (no J, no T): the criterion's f is the contact force that balances the actuator."""
    q = grid(4).reshape(-1, 4)
    f10 = 2.5
    c = evaluate(P, q, f10=f10)
    s = layout(P).actuator_sign
    rng = np.random.default_rng(0)
    qdot = rng.normal(size=q.shape)
    h = 1e-6
    gp, gm, g0 = geometry(P, q + h * qdot), geometry(P, q - h * qdot), geometry(P, q)
    p_act = f10 * -s * (gp.d0.v - gm.d0.v) / (2 * h)
    p_contact = sum(c.f[:, i] * np.sum(g0.n[i].value() * (gp.S[i].value() - gm.S[i].value()) / (2 * h), -1)
                    for i in range(4))
    ok = c.valid
    np.testing.assert_allclose(p_contact[ok], p_act[ok], rtol=1e-6, atol=1e-9)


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


def test_neutral_configuration_is_mirror_symmetric():
    """The spherical rectangle with k1 = k2, m2 = -m1 is mirror-symmetric: f1 = f2 and dd0/dtheta2 = 0."""
    for q in (H.q, H.q + np.array([0.3, 0.0, 0.5, 0.9])):
        c = evaluate(P, q)
        np.testing.assert_allclose(c.f[0], c.f[1], rtol=1e-6)
        np.testing.assert_allclose(geometry(P, q).d0.d[1], 0.0, atol=1e-12)


def test_mirror_image_configurations_swap_f1_and_f2():
    """The mirror of the finger about its closing plane takes theta2_home + e to theta2_home - e' and
    swaps S1, S2: the d0 of both is the same and f1, f2 trade places (e' from the spherical four-bar)."""
    g = geometry(P, H.q + np.array([0.0, 0.25, 0.0, 0.0]))
    # the mirror configuration has its theta2 where the angle at O5 was
    e_mirror = abs(float(g.theta5.v)) - abs(H.theta2)
    q2 = H.q + np.array([0.0, -e_mirror, 0.0, 0.0])
    a, b = evaluate(P, H.q + np.array([0.0, 0.25, 0.0, 0.0])), evaluate(P, q2)
    np.testing.assert_allclose(geometry(P, q2).d0.v, g.d0.v, rtol=1e-12)
    np.testing.assert_allclose(b.f[[1, 0, 2, 3]], a.f, rtol=1e-9)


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


def test_the_closing_range_of_a_grasp_is_defined():
    """theta6, theta7 each from straight to 1.2 rad (and more) of flexion, theta2 within +-0.4 rad of
    neutral, theta1 over its range: every loop closes."""
    axes = [np.linspace(H.theta1 - 0.5, H.theta1 + 1.6, 6), np.linspace(H.theta2 - 0.4, H.theta2 + 0.4, 9),
            np.linspace(H.theta6, H.theta6 + 1.5, 11), np.linspace(H.theta7, H.theta7 + 1.5, 11)]
    c = evaluate(P, np.stack(np.meshgrid(*axes, indexing='ij'), -1))
    assert c.valid.all(), np.unique(c.reason)


def test_invalid_configurations_are_reported_never_silent_nan():
    q = np.array([[H.theta1, H.theta2, H.theta6, H.theta7],
                  [np.nan, H.theta2, H.theta6, H.theta7],
                  [H.theta1, H.theta2 - 1.52, H.theta6 - 2.15, H.theta7 + 1.02],  # the rod P7P8 cannot reach
                  [H.theta1, 0.0, H.theta6, H.theta7]])                         # theta2 = 0: four-bar folds
    c = evaluate(P, q)
    assert c.valid[0] and np.all(np.isfinite(c.f[0]))
    assert c.reason[1] & Reason.NOT_FINITE
    assert c.reason[2] & Reason.CLOSURE_LOOP2
    assert c.reason[3] & (Reason.CLOSURE_SPHERICAL | Reason.ASSEMBLY_MODE)
    nan_rows = np.any(np.isnan(c.f), axis=-1)
    assert np.array_equal(nan_rows, ~c.valid)      # NaN exactly where a reason is given


def test_bad_actuator_force_is_a_reason():
    q = np.tile(H.q, (4, 1))
    c = evaluate(P, q, f10=np.array([1.0, np.nan, -1.0, np.inf]))
    assert c.valid[0]
    assert np.all(c.reason[1:] & Reason.BAD_F10) and not np.any(c.valid[1:])
    assert np.all(np.isnan(c.f[1:]))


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
                         capture_output=True, text=True, timeout=300, check=True).stdout
    np.testing.assert_allclose(json.loads(out), evaluate(P, H.q + 0.1).f, rtol=1e-12)


def test_one_numba_cache_whichever_path_imports_hand_grasp(tmp_path):
    """The nodes import hand_grasp through colcon's build/ symlink, a process in the repository imports
    the sources: compiled through one path, a kernel loads from the cache through the other."""
    import os
    import subprocess
    import sys
    from pathlib import Path
    pytest.importorskip('numba')
    from hand_grasp.model import dualmath
    if not dualmath.CACHE:
        pytest.skip('HAND_GRASP_NUMBA_CACHE=0')
    pkg = Path(dualmath.__file__).resolve().parents[1]
    site = tmp_path / 'site'
    site.mkdir()
    (site / 'hand_grasp').symlink_to(pkg, target_is_directory=True)
    code = ('import sys; sys.path.insert(0, sys.argv[1]); from hand_grasp.model import dualmath as d; '
            'd.vcross(((1.0,) * 5,) * 3, ((2.0,) * 5,) * 3); s = d.vcross.stats; '
            'print(d.__file__, sum(s.cache_hits.values()), sum(s.cache_misses.values()))')
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / 'numba'))
    runs = [subprocess.run([sys.executable, '-c', code, str(where)], env=env, cwd=tmp_path, capture_output=True,
                           text=True, timeout=300, check=True).stdout.split() for where in (site, pkg.parent)]
    (linked, hits1, misses1), (real, hits2, misses2) = runs
    assert linked.startswith(str(site)) and real.startswith(str(pkg))      # imported by the two paths
    assert (hits1, misses1) == ('0', '1') and (hits2, misses2) == ('1', '0'), runs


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


def test_J_and_T_of_a_geometry_are_the_points_derivatives():
    # jacobian_J / transmission_T (Eqs. JJ and "Evaluation of matrix T" on a FingerGeometry): from the
    # points' derivatives, equal to what the compiled criterion uses
    from hand_grasp.model import jacobian_J, transmission_T
    q = Q[OK][:200]
    c = evaluate(P, q)
    g = geometry(P, q)
    assert np.allclose(jacobian_J(g), c.J, rtol=1e-10, atol=1e-12)
    T = transmission_T(g, layout(P).actuator_sign)
    assert np.allclose(T, c.T, rtol=1e-10, atol=1e-12)
    assert np.all(T[:, 1:, 1:] == np.eye(3)) and np.all(T[:, 1:, 0] == 0.0)


def test_the_parallel_sweep_gives_the_serial_numbers_bitwise():
    """kernel.run splits a sweep over numba's threads: every output equals the one-thread loop's."""
    from hand_grasp.model import kernel
    from hand_grasp.model.geometry import block
    p = FingerParams()
    rng = np.random.default_rng(7)
    q = home(p).q + rng.uniform([-0.2, -0.4, 0.0, 0.0], [0.6, 0.4, 1.5, 1.5], size=(kernel.PARALLEL_MIN + 123, 4))
    for full in (False, kernel.OUT_LINKS, True):
        par = kernel.run(block(p), q, full)
        out = kernel.OUT_ALL if full is True else int(full)
        ser = (np.zeros_like(par[0]), np.zeros_like(par[1]), np.zeros_like(par[2]), np.zeros_like(par[3]))
        kernel.finger(block(p), q, out, *ser)
        for a, b in zip(par, ser):
            np.testing.assert_array_equal(a, b)


def test_the_fused_pass_equals_the_kernel_then_the_criterion_bitwise():
    """evaluate()'s one pass (kernel.forces, serial and on numba's threads) gives the numbers of the two
    passes that evaluate_at and the monitor use (kernel.run, then kernel.criterion), bitwise, invalid
    configurations, non-finite angles and bad forces included."""
    from hand_grasp.model import kernel
    from hand_grasp.model.criterion import COND_MAX
    from hand_grasp.model.geometry import block, layout
    p = FingerParams()
    rng = np.random.default_rng(11)
    n = kernel.PARALLEL_MIN + 77
    q = home(p).q + rng.uniform([-1.5, -2.0, -1.0, -1.0], [1.5, 2.0, 3.0, 3.0], size=(n, 4))
    q[3, 1], q[4, 3] = np.nan, -np.inf
    f10 = rng.uniform(0.0, 5.0, n)
    f10[5], f10[6] = -1.0, np.nan
    sign = layout(p).actuator_sign
    finite = np.all(np.isfinite(q), axis=1)
    _, ang, jt, reason = kernel.run(block(p), np.where(finite[:, None], q, 0.0), False)   # as evaluate_at
    reason |= np.where(~finite, kernel.NOT_FINITE, 0).astype(np.uint16)
    reason |= np.where(~(f10 >= 0.0), kernel.BAD_F10, 0).astype(np.uint16)
    f, cond = np.zeros((n, 4)), np.zeros(n)
    kernel.criterion(jt, ang, np.where(f10 >= 0.0, f10, 0.0), sign, COND_MAX, f, cond, reason)
    assert 0 < np.count_nonzero(reason) < n // 4
    for m in (n, 1000):                                 # parallel, serial
        got = kernel.run_forces(block(p), q[:m], f10[:m], sign, COND_MAX)
        for a, b in zip(got, (f[:m], jt[:m, :, 1:], -sign * ang[:m, kernel.Ang.d0, 1:],
                              np.where(reason[:m] == 0, ang[:m, kernel.Ang.d0, 0], np.nan), cond[:m], reason[:m])):
            np.testing.assert_array_equal(a, b)

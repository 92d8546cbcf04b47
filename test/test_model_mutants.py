"""Model tests that kill mutants the other model tests let live (./run.sh mutate model): each checks
a behaviour against an independent oracle (numpy's condition numbers, the documented joint ranges)."""
from __future__ import annotations

import numpy as np
import pytest

from hand_grasp.model import COND_MAX, FingerParams, Reason, evaluate, home
from hand_grasp.model.limits import joint_limits, out_of_range

from monitor_cases import cases

P, Q_OK, Q_BAD, Q_SING = cases()


def _near_singular_theta1(p, n=41):
    """Configurations whose theta1 approaches the singular one (T's row g0 -> 0) from both sides."""
    t = Q_SING[0] + np.concatenate([-np.logspace(-1, -9, n // 2), [0.0], np.logspace(-9, -1, n // 2)])
    q = np.tile(Q_SING, (len(t), 1))
    q[:, 0] = t
    return q


def test_singular_t_flag_is_numpys_condition_number_of_t_above_cond_max():
    """SINGULAR_T is set exactly where cond_1(T) (numpy, from the T the criterion reports) reaches COND_MAX."""
    q = np.concatenate([_near_singular_theta1(P), np.stack([Q_OK, Q_BAD])])
    c = evaluate(P, q)
    cond_t = np.linalg.cond(c.T, 1)
    flagged = (c.reason & Reason.SINGULAR_T) != 0
    clear = np.abs(np.log(cond_t / COND_MAX)) > 1e-6          # away from the threshold itself
    assert flagged[clear].tolist() == (cond_t >= COND_MAX)[clear].tolist()
    assert flagged.any() and not flagged.all()
    assert np.all(np.isnan(c.f[flagged])) and not np.any(c.valid[flagged])


def test_cond_j_is_numpys_one_norm_condition_number_of_j():
    q = np.stack([Q_OK, Q_BAD, home(P).q])
    c = evaluate(P, q)
    np.testing.assert_allclose(c.cond_J, np.linalg.cond(c.J, 1), rtol=1e-9)


@pytest.mark.parametrize('params', [P, FingerParams()], ids=['monitor_cases', 'table'])
def test_out_of_range_is_exactly_the_documented_ranges(params):
    """limits.py's doc: offsets from home theta1 [-0.4, 1.2], theta2 [-0.6, 0.6], theta6/7 [0, 1.6] rad;
    out_of_range is a bool mask, True just outside either end, False on and inside the range."""
    h = home(params).q
    doc = np.array([[-0.4, 1.2], [-0.6, 0.6], [0.0, 1.6], [0.0, 1.6]])
    np.testing.assert_allclose(joint_limits(params), h[:, None] + doc, rtol=0, atol=1e-15)
    for j in range(4):
        for off, want in ((doc[j, 0] - 1e-9, True), (doc[j, 0], False), (doc[j].mean(), False),
                          (doc[j, 1], False), (doc[j, 1] + 1e-9, True)):
            q = h.copy()
            q[j] = h[j] + off
            got = out_of_range(params, q)
            assert got.dtype == bool and got.tolist() == [want if n == j else False for n in range(4)], (j, off)
    both = np.stack([h + doc[:, 0] - 0.1, h + doc[:, 1] + 0.1])
    assert out_of_range(params, both).all()


def test_parameter_error_names_the_value_only_when_given():
    from hand_grasp.model import ParameterError
    e = ParameterError('l1', 'must be > 0', -0.5)
    assert str(e) == "parameter 'l1': must be > 0 (got -0.5)" and (e.name, e.constraint, e.value) == ('l1', 'must be > 0', -0.5)
    assert str(ParameterError('finger', 'must be a mapping')) == "parameter 'finger': must be a mapping"
    assert isinstance(e, ValueError)


def test_default_params_path_is_the_installed_share_file_when_installed():
    from pathlib import Path
    from hand_grasp.model import default_params_path
    ament = pytest.importorskip('ament_index_python.packages')
    try:
        share = Path(ament.get_package_share_directory('hand_grasp'))
    except Exception:  # noqa: BLE001 - not installed here
        pytest.skip('hand_grasp not in the ament index')
    if not (share / 'config' / 'hand.yaml').exists():
        pytest.skip('installed without config/hand.yaml')
    assert default_params_path() == share / 'config' / 'hand.yaml'


def test_sweep_designs_reports_each_designs_window_as_evaluated_point_by_point():
    """sweep_designs' fractions and best margin over the default window, against evaluating each
    configuration of the window on its own; an invalid design is reported, not raised."""
    from hand_grasp.model.maps import default_window, sweep_designs
    base = FingerParams()
    res = sweep_designs(base, {'k3': [0.015, 0.025], 'l2': [-0.01]}, window_n=5)
    assert len(res) == 2 and res[0].values == {'k3': 0.015, 'l2': -0.01} and res[0].error and res[1].error
    res = sweep_designs(base, {'k3': [0.015, 0.025]}, window_n=5)
    for r in res:
        p = base.with_(k3=r.values['k3'])
        qs = default_window(p, 5).reshape(-1, 4)
        cs = [evaluate(p, q) for q in qs]
        valid = [bool(np.ravel(c.valid)[0]) for c in cs]
        mins = [float(np.min(c.f)) for c, v in zip(cs, valid) if v]
        assert r.error == '' and r.valid_fraction == sum(valid) / len(qs)
        assert r.stable_fraction == pytest.approx(sum(m >= 0 for m in mins) / len(mins))
        assert r.best_margin == pytest.approx(max(mins), rel=1e-12)


def test_singular_j_flag_is_numpys_condition_number_of_j_above_cond_max():
    """S3 moved onto the joint that carries it (k3 -> 0) makes J singular: SINGULAR_J is set exactly
    where numpy's cond_1(J) reaches COND_MAX, by evaluate_at and by evaluate_closed (J_c = J with all
    four closed and every joint free)."""
    from hand_grasp.model import evaluate_at, evaluate_closed
    k3 = np.array([0.0, 1e-13, 1e-10, 1e-7, 1e-4, P.k3])
    k = np.tile([P.k1, P.k2, 0.0, P.k4], (len(k3), 1))
    k[:, 2] = k3
    q = np.tile(Q_OK, (len(k3), 1))
    c = evaluate_at(P, q, k)
    cond = np.linalg.cond(c.J, 1)
    flagged = (c.reason & Reason.SINGULAR_J) != 0
    clear = np.abs(np.log(cond / COND_MAX)) > 1e-3
    assert flagged[clear].tolist() == (cond >= COND_MAX)[clear].tolist()
    assert flagged[0] and not flagged[-1] and not c.valid[0] and np.isnan(c.f[0]).all()
    cc = evaluate_closed(P, q, np.ones((len(k3), 4), bool), None, k)
    assert ((cc.reason & Reason.SINGULAR_J) != 0)[clear].tolist() == (cond >= COND_MAX)[clear].tolist()
    assert cc.reason[0] & Reason.SINGULAR_J and not cc.valid[0] and cc.valid[-1]


def test_stable_is_valid_with_every_force_nonnegative_point_by_point():
    c = evaluate(P, np.stack([Q_OK, Q_BAD, Q_SING, home(P).q]))
    want = [bool(v) and all(x >= 0 for x in f) for v, f in zip(c.valid, c.f)]
    assert c.stable.dtype == bool and c.stable.tolist() == want and want[:3] == [True, False, False]


@pytest.mark.parametrize('name,value', [('b2', 0.2), ('b1', 0.01), ('b1', 0.2)])
def test_a_loop_that_does_not_close_at_home_names_its_own_parameter(name, value):
    from hand_grasp.model import ParameterError
    with pytest.raises(ParameterError) as e:
        FingerParams().with_(**{name: value})
    assert e.value.name == name and 'does not close at home' in str(e.value)


def test_f_printed_inverse_is_j_inverse_transpose_t_inverse_transpose_times_f10_e1():
    from hand_grasp.model.criterion import f_printed_inverse
    rng = np.random.default_rng(14)
    J = rng.normal(size=(5, 4, 4)) + 4 * np.eye(4)
    T = rng.normal(size=(5, 4, 4)) + 4 * np.eye(4)
    for i in range(5):
        t = np.array([2.5, 0.0, 0.0, 0.0])
        want = np.linalg.solve(J[i].T, np.linalg.solve(T[i].T, t))
        np.testing.assert_allclose(f_printed_inverse(J[i], T[i], 2.5), want, rtol=1e-10)
    np.testing.assert_allclose(f_printed_inverse(J, T, 2.5)[3], np.linalg.solve(J[3].T, np.linalg.solve(T[3].T, t)))


def test_best_margin_of_a_window_without_a_stable_configuration_is_negative():
    """Invalid configurations never count towards best_margin: a window of one unstable and one
    singular configuration has the unstable one's (negative) margin."""
    from hand_grasp.model.maps import sweep_designs
    res = sweep_designs(P, {'f10': [1.0]}, window=lambda p, n: np.stack([Q_BAD, Q_SING]))
    want = float(np.min(evaluate(P, Q_BAD).f))
    assert want < 0 and res[0].best_margin == pytest.approx(want, rel=1e-12)
    assert res[0].valid_fraction == 0.5 and res[0].stable_fraction == 0.0


def test_held_joints_s3_s4_never_hold_theta2():
    """Each closed contact balances one joint: S1, S2 theta1 then theta2; S3 theta6 then theta1; S4
    theta7, theta6, theta1. S3 and S4 push in the closing plane (no lever about theta2 at neutral)."""
    from hand_grasp.model.criterion import held_joints
    T, F = True, False
    assert held_joints([T, T, T, T]).tolist() == [0, 1, 2, 3]
    assert held_joints([T, F, F, F]).tolist() == [0, -1, -1, -1]
    assert held_joints([F, F, T, T], [T, T, F, F]).tolist() == [-1, -1, 0, -1]      # S4: only stops left
    assert held_joints([F, F, F, T], [T, T, F, F]).tolist() == [-1, -1, -1, 0]
    assert held_joints([T, F, T, T], [T, T, F, F]).tolist() == [0, -1, -1, -1]      # theta1 taken by S1


def test_open_hand_touched_on_its_outer_phalanges_is_stop_loaded_not_singular():
    """At home (theta6, theta7 on their stops) with S3 and S4 closed, S4 has no joint left to hold: the
    stops take its load (STOP_LOADED), not a singular J_c (theta2 was given to S4 and J_c was singular
    at neutral)."""
    from hand_grasp.model import evaluate_closed
    q = home(P).q[None]
    c = evaluate_closed(P, q, [[False, False, True, True]], 1.0, free=[[True, True, False, False]])
    assert int(c.reason[0]) & Reason.STOP_LOADED and not int(c.reason[0]) & Reason.SINGULAR_J


def test_lu_factor_and_solve_match_numpy_on_random_systems():
    """The core's one dense solver (kernel.lu_factor / lu_solve) on its own: random systems of every size
    it serves (the leading m x m block of a 4 x 4 buffer), and a singular one refused."""
    import numpy as np
    from hand_grasp.model import kernel
    rng = np.random.default_rng(7)
    for m in range(1, 5):
        for _ in range(50):
            a = rng.normal(size=(4, 4))
            b = rng.normal(size=4)
            lu, piv, x = a.copy(), np.zeros(4, np.int64), b.copy()
            assert kernel.lu_factor(lu, m, piv)
            kernel.lu_solve(lu, m, piv, x)
            np.testing.assert_allclose(x[:m], np.linalg.solve(a[:m, :m], b[:m]), rtol=1e-9, atol=1e-12)
    assert not kernel.lu_factor(np.array([[1.0, 2.0], [2.0, 4.0]]), 2, np.zeros(2, np.int64))

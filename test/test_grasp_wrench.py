"""hand_grasp.grasp.wrench against hand-computed cases (each able to fail)."""
import numpy as np
import pytest

from hand_grasp.grasp import wrench as W


def _ring(k: int, r: float = 0.03, z: float = 0.0, phase: float = 0.0):
    """k contacts evenly on a circle of radius r about the z axis, normals pointing to the axis."""
    a = phase + 2 * np.pi * np.arange(k) / k
    p = np.column_stack([r * np.cos(a), r * np.sin(a), np.full(k, z)])
    n = -p.copy()
    n[:, 2] = 0.0
    return p, n / np.linalg.norm(n, axis=1, keepdims=True)


def test_net_wrench_by_hand():
    p = np.array([[0.02, 0.0, 0.0], [0.0, 0.03, 0.0]])
    n = np.array([[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]])
    f, m = W.net_wrench(p, n, np.array([2.0, 0.5]), np.zeros(3))
    np.testing.assert_allclose(f, [0.0, 1.5, 0.0])
    # (0.02 x) x (2 y) = +0.04 z; the second force passes through the origin
    np.testing.assert_allclose(m, [0.0, 0.0, 0.04], atol=1e-15)


def test_grasp_matrix_maps_contact_forces_to_the_net_wrench():
    rng = np.random.default_rng(1)
    p, n = rng.normal(size=(4, 3)) * 0.02, rng.normal(size=(4, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    fn = rng.uniform(0, 3, 4)
    c, rho = W.moment_frame(p)
    g = W.grasp_matrix(p, c, rho)
    f, m = W.net_wrench(p, n, fn, c)
    np.testing.assert_allclose(g @ (fn[:, None] * n).ravel(), np.concatenate([f, m / rho]), atol=1e-12)


def test_cone_edges_have_unit_normal_part_and_the_friction_angle():
    _, n = _ring(3)
    e = W.cone_edges(n, 0.4, 8)
    np.testing.assert_allclose(np.einsum('kmi,ki->km', e, n), 1.0, atol=1e-12)
    tang = e - n[:, None, :]
    np.testing.assert_allclose(np.linalg.norm(tang, axis=-1), 0.4, atol=1e-12)


def test_epsilon_of_the_cross_polytope():
    """The hull of +-e_j in R^6: its facets are at 1/sqrt(6) from the origin."""
    w = np.vstack([np.eye(6), -np.eye(6)])
    assert W.epsilon(w) == pytest.approx(1 / np.sqrt(6), abs=1e-12)
    assert W.epsilon(w[:7]) == 0.0                       # origin on the boundary: not inside


def test_epsilon_is_the_support_function_minimum():
    """ε = min over unit u of max_i u.w_i: no direction does better than the hull's answer."""
    p, n = _ring(3)
    p[:, 2] = [0.0, 0.01, -0.01]
    w = W.primitive_wrenches(p, n, 0.5)
    eps = W.epsilon(w)
    assert eps > 0
    u = np.random.default_rng(2).normal(size=(20000, 6))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    assert (u @ w.T).max(axis=1).min() >= eps - 1e-12


@pytest.mark.parametrize('half_angle, mu, closed', [(0.0, 0.3, True), (0.25, 0.3, True), (0.35, 0.3, False),
                                                     (0.25, 0.2, False)])
def test_two_planar_contacts_close_iff_the_line_between_them_is_in_both_cones(half_angle, mu, closed):
    """Two contacts on a circle, normals to its centre, the chord between them at the angle b from each
    normal (Nguyen's two-finger test): force closure iff b < atan(mu)."""
    b = half_angle
    p = np.array([[0.03 * np.sin(b), 0.03 * np.cos(b)], [0.03 * np.sin(b), -0.03 * np.cos(b)]])
    n = -p / 0.03
    eps = W.epsilon(W.planar_wrenches(p, n, mu))
    assert eps >= 0.0 and (eps > 0) == closed == (b < np.arctan(mu))


def test_two_point_contacts_are_never_force_closure_in_space():
    p = np.array([[0.03, 0, 0], [-0.03, 0, 0.0]])
    q = W.grasp_quality(p, -p / 0.03, np.array([1.0, 1.0]), mu=1.0)
    assert not q.force_closure and q.epsilon == 0.0 and q.sigma_min == pytest.approx(0.0, abs=1e-12)
    assert q.balanced


def test_three_symmetric_contacts_with_friction():
    p, n = _ring(3)
    q = W.grasp_quality(p, n, np.ones(3), mu=0.5)
    assert q.force_closure and q.epsilon > 0 and q.balanced and q.n_contacts == 3
    np.testing.assert_allclose(q.net_force, 0, atol=1e-12)
    np.testing.assert_allclose(q.net_moment, 0, atol=1e-15)
    # G G^T = diag(3 I, sum (I - u u^T)) = diag(3, 3, 3, 1.5, 1.5, 3) for unit radial u at 120 degrees
    assert q.sigma_min == pytest.approx(np.sqrt(1.5), rel=1e-12)
    assert W.grasp_quality(p, n, np.ones(3), mu=0.0).force_closure is False   # frictionless: 3 < 7 contacts
    assert W.grasp_quality(p, n, np.ones(3), mu=1.0).epsilon > q.epsilon       # more friction, more margin


def test_unequal_pushes_are_not_balanced_and_the_net_force_says_by_how_much():
    """[1, 5, 5] N on three symmetric contacts: 4 N net towards finger 1, beyond what mu = 0.3 balances."""
    p, n = _ring(3)
    q = W.grasp_quality(p, n, np.array([1.0, 5.0, 5.0]), mu=0.3)
    np.testing.assert_allclose(np.linalg.norm(q.net_force), 4.0, rtol=1e-12)
    assert not q.balanced and q.force_closure
    assert W.grasp_quality(p, n, np.array([1.0, 1.0, 1.0]), mu=0.3).balanced


def test_no_contact():
    q = W.grasp_quality(np.empty((0, 3)), np.empty((0, 3)), np.empty(0), mu=0.5)
    assert not q.force_closure and not q.balanced and q.n_contacts == 0 and q.epsilon == 0.0


def test_hand_grasp_quality_on_the_simulated_cylinder_equals_the_contacts_own():
    """The simulator's contact points and directions (hand frame) are the model's: the quality from
    q alone equals the one from the simulator's contact list."""
    from hand_grasp.hand import HandLayout
    from hand_grasp.model import load_params
    from hand_grasp.sim.quasistatic import HandSim
    from hand_grasp.sim.workpiece import Workpiece
    p = load_params('config/hand.yaml')
    sim = HandSim(p, workpiece=Workpiece.make('cylinder', [0.03, 0.12], []))
    for _ in range(1500):
        sim.step(np.full(3, 4.0), 1e-3)
    st = sim.state
    m = st.in_contact
    assert m.sum() >= 4
    direct = W.grasp_quality(st.position[m], st.normal[m], st.force[m], 0.5)
    via_q = W.hand_grasp_quality(p, HandLayout(), st.q, m, st.force, 0.5, positions=st.position)
    np.testing.assert_allclose(via_q.net_force, direct.net_force, atol=1e-9)
    np.testing.assert_allclose(via_q.net_moment, direct.net_moment, atol=1e-9)
    assert via_q.epsilon == pytest.approx(direct.epsilon, abs=1e-9)


def _held_cylinder():
    """(params, HandSim state, per-finger q/considered/f) of the Table's hand held on the default
    cylinder at 4 N (1.5 s of steps)."""
    from types import SimpleNamespace
    from hand_grasp.model import load_params
    from hand_grasp.sim.quasistatic import HandSim
    from hand_grasp.sim.workpiece import Workpiece
    p = load_params('config/hand.yaml')
    sim = HandSim(p, workpiece=Workpiece.make('cylinder', [0.03, 0.12], []))
    for _ in range(1500):
        sim.step(np.full(3, 4.0), 1e-3)
    st = sim.state
    return p, st, [SimpleNamespace(q=st.q[i], considered=st.in_contact[i], f=st.force[i]) for i in range(3)]


def test_grasp_judge_judges_a_held_grasp_once_and_nothing_while_closing():
    from types import SimpleNamespace
    from hand_grasp.grasp.judge import GraspJudge
    from hand_grasp.hand import HandLayout
    p, st, fingers = _held_cylinder()
    judge = GraspJudge(p, HandLayout(), 0.5)
    q1 = judge.judge(fingers, st.position, closing=False)
    assert q1 is not None and judge.judge(fingers, st.position, closing=False) is q1 and judge.computed == 1
    direct = W.grasp_quality(st.position[st.in_contact], st.normal[st.in_contact], st.force[st.in_contact], 0.5)
    np.testing.assert_allclose(q1.net_force, direct.net_force, atol=1e-9)
    assert judge.judge(fingers, st.position, closing=True) is None
    one = [SimpleNamespace(q=st.q[i], considered=st.in_contact[i] & (i == 0), f=st.force[i]) for i in range(3)]
    assert judge.judge(one, st.position, closing=False) is None             # one finger touching: no grasp
    pulled = [SimpleNamespace(q=r.q, considered=r.considered, f=np.where(r.considered, -1.0, 0.0)) for r in fingers]
    assert np.allclose(judge.judge(pulled, st.position, closing=False, stamp=1.0).net_force, 0)   # pulling: 0
    judge.set_mu(0.0)
    assert judge.judge(fingers, st.position, closing=False, stamp=2.0).force_closure is False    # frictionless


def test_grasp_judge_keeps_its_judgement_for_a_period_of_the_states_own_time():
    from types import SimpleNamespace
    from hand_grasp.grasp.judge import GraspJudge
    from hand_grasp.hand import HandLayout
    from hand_grasp.model import home, load_params
    p = load_params('config/hand.yaml')
    q = np.tile(home(p).q, (3, 1))
    closed = np.zeros((3, 4), bool)
    closed[:, 3] = True

    def fingers(f):
        return [SimpleNamespace(q=q[i], considered=closed[i], f=np.full(4, f)) for i in range(3)]
    judge = GraspJudge(p, HandLayout(), 0.5, period=0.2)
    a = judge.judge(fingers(1.0), None, False, stamp=10.0)
    assert judge.judge(fingers(2.0), None, False, stamp=10.1) is a          # within the period: kept
    b = judge.judge(fingers(2.0), None, False, stamp=10.25)                 # then the new state
    assert b is not a and judge.computed == 2
    assert np.linalg.norm(b.net_force) == pytest.approx(2 * np.linalg.norm(a.net_force))
    closed[0, 3] = False                                                    # other contacts: at once
    assert judge.judge(fingers(2.0), None, False, stamp=10.26) is not b and judge.computed == 3
    judge.forget()                                                          # the monitor's settings changed
    assert judge.judge(fingers(3.0), None, False, stamp=10.27) is not None and judge.computed == 4


def test_grasp_judge_judges_anew_when_only_the_contact_points_moved():
    """The cache's fast path (the same state's bytes again) covers the points too: the same q, contacts
    and forces at other measured points are a new state once the period is over."""
    from hand_grasp.grasp.judge import GraspJudge
    from hand_grasp.hand import HandLayout
    p, st, fingers = _held_cylinder()
    judge = GraspJudge(p, HandLayout(), 0.5, period=0.2)
    a = judge.judge(fingers, st.position, False, stamp=1.0)
    assert judge.judge(fingers, st.position.copy(), False, stamp=5.0) is a and judge.computed == 1   # same bytes
    moved = st.position.copy()
    moved[0] += np.array([0.0, 0.0, 0.01])                                   # finger 1's points 1 cm up
    b = judge.judge(fingers, moved, False, stamp=5.0)
    assert b is not a and judge.computed == 2
    assert np.linalg.norm(b.net_moment - a.net_moment) > 1e-6

"""The quasi-static hand (no ROS): free closing, shape adaptation, equality with the model, release."""
from __future__ import annotations

import numpy as np
import pytest

from hand_grasp.model import FingerParams, evaluate
from hand_grasp.hand import THETA2_SIGNS
from hand_grasp.sim.quasistatic import ACTIVE_GAP, HandSim, SimConfig
from hand_grasp.sim.workpiece import Spheres, Workpiece, WorkpieceError

from monitor_cases import cases

P = FingerParams()
DT = 1e-3
PENETRATION_TOL = 2e-4     # m, documented in docs/sim.md


def close(sim: HandSim, f10, steps=3000):
    first = {}
    min_gap = np.inf
    for n in range(steps):
        st = sim.step(f10, DT)
        min_gap = min(min_gap, float(np.min(st.gap)))
        for i, k in zip(*np.nonzero(st.in_contact)):
            first.setdefault((int(i), int(k)), n)
        assert np.all(st.force >= 0.0)
    return st, first, min_gap


def test_published_rates_are_the_derivatives_of_the_published_positions():
    # hand_sim publishes qdot and d0dot as joint_states velocities: they must be d/dt of q and d0
    sim = HandSim(P)
    for _ in range(30):
        prev = sim.step(2.0, DT)
    st = sim.step(2.0, DT)
    assert np.allclose(st.qdot, (st.q - prev.q) / DT)
    assert np.all(np.abs(st.d0dot) > 1e-4)                  # the fingers are closing
    assert np.allclose(st.d0dot, (st.d0 - prev.d0) / DT, rtol=0.02)


def test_free_closing_turns_the_proximal_phalanx_first():
    """No workpiece, f10 held: at a small force only theta1 closes (the finger turns as a whole, theta6
    and theta7 stay on their straight stops); a joint leaves its stop only when the actuator's torque on
    it exceeds its spring's preload, and at rest each free joint balances its spring."""
    finals = []
    for f10 in (0.5, 2.0, 5.0, 10.0):
        sim = HandSim(P)
        st, first, _ = close(sim, f10, 4000)
        assert not first and np.all(st.force == 0.0)
        assert np.max(np.abs(st.qdot)) < 1e-3                      # at rest
        spring = sim.K * (st.q[0] - sim.q_free)                     # N m, the springs' torques on the joints
        drive = f10 * sim._lk['g'][0]                                # N m, the actuator's
        inside = (st.q[0] > sim.limits[:, 0]) & (st.q[0] < sim.limits[:, 1])
        np.testing.assert_allclose(spring[inside], drive[inside], rtol=1e-3, atol=1e-7)   # free: balanced
        on_open_stop = st.q[0] == sim.limits[:, 0]
        assert np.all(drive[on_open_stop] <= spring[on_open_stop] + 1e-12)        # held by the preload
        finals.append(st.q[0] - sim.home.q)
    d = np.array(finals)
    assert d[0, 0] > 0.4 and np.all(d[0, 2:] == 0.0)                # 0.5 N: theta1 only
    assert d[-1, 2] > 0.0                                           # 10 N: the intermediate phalanx closed too
    assert np.all(np.diff(d[:, 0]) >= 0) and np.all(np.diff(d[:, 2]) >= 0) and np.all(np.diff(d[:, 3]) >= 0)
    assert np.all(sim.q_free[[0, 2, 3]] < sim.limits[[0, 2, 3], 0])  # wound past the stops: preloaded


def test_grasps_keep_every_force_nonnegative_and_penetration_small():
    """Cylinder, sphere, box, at the default holding force and at the largest accepted one: no negative
    contact force, no link inside the workpiece by more than 0.2 mm, and the workpiece stops the
    fingers (every finger ends in contact; none rests on its closing stops with no contact)."""
    from hand_grasp.hand import MAX_ACTUATOR_FORCE
    for wp in ('cylinder', 'sphere', 'box'):
        for f10 in (5.0, MAX_ACTUATOR_FORCE):
            sim = HandSim(P, workpiece=Workpiece.make(wp))
            first, min_gap = {}, np.inf
            for n in range(3000):
                st = sim.step(min(f10, f10 * n / 1500), DT)
                min_gap = min(min_gap, float(np.min(st.gap)))
                assert np.all(st.force >= 0.0)
            assert min_gap > -PENETRATION_TOL, (wp, f10, min_gap)
            assert np.all(st.in_contact.any(-1)), (wp, f10, st.in_contact)


def _bumped(q, params):
    sim = HandSim(params, SimConfig(stiffness=(0.0, 0.0, 0.0, 0.0)))
    sim.set_configuration(q)
    st = sim.state                      # no contact: positions are the nominal contact points
    sim.set_workpiece(Spheres((st.position + 0.004 * st.normal).reshape(-1, 3), 0.004))   # tangent bumps
    return sim


def test_zero_springs_four_contacts_equal_model_f_and_scale_with_f10():
    params, q_ok, _, _ = cases()
    sim = _bumped(q_ok, params)
    for f10 in (3.0, 6.0):
        for _ in range(300):
            st = sim.step(f10, DT)
        assert np.all(st.in_contact)
        assert np.max(np.abs(st.qdot)) < 1e-6
        np.testing.assert_allclose(st.q, np.tile(q_ok, (3, 1)), atol=1e-4)
        model = evaluate(params, st.q, f10).f
        np.testing.assert_allclose(st.force, model, rtol=0.01)
    # linear in f10 (the last two steady states)
    f3 = evaluate(params, st.q, 3.0).f
    np.testing.assert_allclose(st.force, 2.0 * f3, rtol=0.01)


def test_contact_with_negative_model_force_releases():
    params, _, q_bad, _ = cases()
    f_model = evaluate(params, q_bad, 3.0).f
    assert np.any(f_model < 0)
    sim = _bumped(q_bad, params)
    for _ in range(300):
        st = sim.step(3.0, DT)
    neg = f_model < 0
    assert np.all(st.force >= 0)
    assert np.all(st.force[:, neg] == 0.0) and np.all(~st.in_contact[:, neg])
    assert np.all(st.gap[:, neg] > 0.0)            # the link left the workpiece


def test_reset_and_workpiece_validation():
    sim = HandSim(P, workpiece=Workpiece.make('box'))
    close(sim, 2.0, 500)
    sim.reset()
    np.testing.assert_array_equal(sim.q, np.tile(sim.q_rest, (3, 1)))
    assert np.all(sim.state.force == 0)
    with pytest.raises(WorkpieceError, match="'workpiece.size'"):
        Workpiece.make('sphere', [0.01, 0.02])
    with pytest.raises(WorkpieceError, match="'workpiece.type'"):
        Workpiece.make('torus')
    with pytest.raises(WorkpieceError, match="'workpiece.pose'"):
        Workpiece.make('box', None, [0, 0, 0])
    with pytest.raises(ValueError, match="'hand.damping'"):
        HandSim(P, SimConfig(damping=(0.0, 1.0, 1.0, 1.0)))
    assert ACTIVE_GAP > 0


def test_workpiece_sdf():
    s = Workpiece.make('sphere', [0.02], [0.1, 0, 0, 0, 0, 0])
    np.testing.assert_allclose(s.sdf(np.array([[0.1, 0, 0.05], [0.1, 0, 0]])), [0.03, -0.02])
    c = Workpiece.make('cylinder', [0.01, 0.1], [0, 0, 0, np.pi / 2, 0, 0])   # axis along y
    np.testing.assert_allclose(c.sdf(np.array([[0.03, 0.0, 0.0], [0.0, 0.08, 0.0]])), [0.02, 0.03], atol=1e-12)
    b = Workpiece.make('box', [0.02, 0.04, 0.06], [0.0] * 6)
    np.testing.assert_allclose(b.sdf(np.array([[0.0, 0.0, 0.05], [0.0, 0.0, 0.0]])), [0.02, -0.01], atol=1e-12)


def test_the_hold_step_grows_as_the_joints_slow_down():
    """engine._hold_step: the step a joint travels step_motion rad in at its rate, between dt and dt_max,
    never past the hold's end."""
    from hand_grasp.sim import engine
    plan = engine.Closing(1e-3, 2.0, 0.2, 2.0, 1e-3, 0.02, 1e-3, True)     # dt 1 ms, dt_max 20 ms, 1 mrad a step
    step = [engine._hold_step(np.full((3, 4), v), plan, 0.0, 10.0) for v in (0.1, 10.0, 0.0)]
    assert step == pytest.approx([0.01, 0.001, 0.02])
    assert engine._hold_step(np.zeros((3, 4)), plan, 9.995, 10.0) == pytest.approx(0.005)   # the end of the hold


# -- the contact forces' bound, the model's validity, finger_status (issue 19) ----------------------------

def _ramp(sim: HandSim, peak: float, steps: int, ramp_steps: int = 2000) -> list:
    return [sim.step(peak * min(1.0, n / ramp_steps), DT) for n in range(steps)]


def test_force_bound_by_hand_for_one_contact_and_above_every_force_of_a_grasp():
    """engine.force_bound for one loaded contact is ||L||_C ||tau||_W with L = (j W j^T)^-1 j W (docs/sim.md);
    along a grasp of the default cylinder no step is refused and every force is below its bound."""
    from hand_grasp.sim.engine import force_bound
    J = np.array([[0.03, -0.01, 0.0, 0.0], [0.03, 0.01, 0.0, 0.0], [0.06, 0.0, 0.0, 0.0], [0.1, 0.0, 0.04, 0.02]])
    tau, cinv = np.array([0.02, 0.001, 0.004, 0.003]), np.array([500.0, 500.0, 1000.0, 2500.0])
    out = np.empty(4)
    force_bound(J, tau, cinv, np.zeros(4), np.array([0.0, 0.0, 0.0, 1.0]), DT, out)
    j = J[3]
    L = j * cinv / (j @ (cinv * j))
    expect = np.sqrt(np.sum(L ** 2 / cinv)) * np.sqrt(np.sum(tau ** 2 * cinv))
    assert out[:3].tolist() == [0.0] * 3 and out[3] == pytest.approx(expect, rel=1e-6)
    J[2] = [1e-4, 0.0, 0.0, 0.0]                    # a contact 0.1 mm from the axes: no lever, bound 0
    force_bound(J, tau, cinv, np.zeros(4), np.array([0.0, 0.0, 1.0, 0.0]), DT, out)
    assert out.tolist() == [0.0] * 4
    sim = HandSim(P, workpiece=Workpiece.make('cylinder'))
    states = _ramp(sim, 5.0, 3000)
    assert not any(st.refused.any() for st in states)
    loaded = [(st.force[st.force > 0] / st.bound[st.force > 0]).max() for st in states if (st.force > 0).any()]
    assert loaded and max(loaded) < 1.0


def test_a_workpiece_through_the_palm_gives_bounded_forces_and_no_status_flapping():
    """The issue's chattering case (sphere 35 mm at z = 0, through the palm; hand_sim refuses it at start-up,
    the core is handed it here): before the bound, S1 reached 450 N from a 5 N actuator and finger 1's
    finger_status toggled ~280 times in the last second. Now a force above its bound is clipped to it and
    flagged (FAULT, fault_text names the contact, the solver's force and the bound), no published force
    exceeds 25 N (the bound is conservative: ~19 N here, on a contact 2 mm from the theta2 axis), nothing is
    NaN, and finger_status changes at most once in the last second."""
    from hand_grasp.sim.quasistatic import FAULT, fault_text
    sim = HandSim(P, workpiece=Workpiece.make('sphere', [0.035], [0, 0, 0, 0, 0, 0]))
    states = _ramp(sim, 5.0, 3500)
    assert max(float(st.force.max()) for st in states) < 25.0
    assert max(float(st.solved.max()) for st in states) > 100.0        # what the solver gave: not published
    assert all(np.isfinite(st.force).all() and np.isfinite(st.q).all() for st in states)
    assert all((st.force <= st.bound).all() for st in states)
    clipped = [st for st in states if st.refused.any()]
    assert clipped and all((st.status[st.refused] == FAULT).all() for st in clipped)
    text = fault_text(clipped[0])
    assert text and 'above its bound' in text[0] and 'published and stepped at the bound' in text[0], text
    tail = [tuple(st.status) for st in states[2500:]]
    assert sum(a != b for a, b in zip(tail, tail[1:])) <= 1


def test_a_force_above_its_bound_is_clipped_to_it_and_flagged():
    """engine.hand_step: a finger whose problem gives a force above its bound steps with the force at the
    bound and is flagged; the others are untouched. Planted: finger 1's S1 5 mm in the workpiece."""
    from hand_grasp.sim.engine import hand_step
    sim = HandSim(P, workpiece=Workpiece.make('cylinder'))
    _ramp(sim, 3.0, 1500)
    lk = sim._lk['links']
    out = [np.empty((3, 4)) for _ in range(5)] + [np.zeros(3, bool)]
    hand_step(sim.engine_joints, lk, sim.q, np.full(3, 3.0), DT, *out, True)
    ref = [x.copy() for x in out]
    gap = lk.gap.copy()
    lk.gap[0, 0] = -0.005
    hand_step(sim.engine_joints, lk, sim.q, np.full(3, 3.0), DT, *out, True)
    lk.gap[:] = gap
    q_new, qdot, force, bound, solved, fault = out
    assert fault.tolist() == [True, False, False] and not ref[5].any()
    assert solved[0, 0] > bound[0, 0] > 0 and force[0, 0] == bound[0, 0]
    for a, b in zip(out[:5], ref[:5]):
        np.testing.assert_array_equal(a[1:], b[1:])


def test_the_model_flagging_a_configuration_singular_is_a_fault_naming_it():
    """HandSim reads the model's validity: at a configuration where T is singular (the actuator's line
    through the flexion axis, monitor_cases' design) finger_status is FAULT and fault_text names the reason;
    at home it is not."""
    from hand_grasp.sim.quasistatic import FAULT, OPEN, fault_text
    p, _, _, q_sing = cases()
    sim = HandSim(p)
    assert sim.state.status.tolist() == [OPEN] * 3 and fault_text(sim.state) == []
    sim.set_configuration(np.stack([sim.q_rest, q_sing, sim.q_rest]))
    st = sim.state
    assert st.status.tolist() == [OPEN, FAULT, OPEN], st.status
    assert fault_text(st) == ["finger 2: singular configuration (singular_t): the model's f is not defined here"]
    assert np.isfinite(st.J).all() and np.isfinite(st.position).all()


def test_finger_status_in_contact_moving_and_at_rest():
    """finger_status: in contact CONTACT (moving) / STALLED (at rest); no contact MOVING / CLOSED_EMPTY (at
    rest away from the open posture, force on) / OPEN (at the open posture, or no force)."""
    from hand_grasp.sim.quasistatic import CLOSED_EMPTY, CONTACT, MOVING, OPEN, STALLED, finger_status
    q_rest = np.zeros(4)
    closed = np.tile([0.5, 0.0, 0.0, 0.0], (3, 1))
    touch = np.array([[True, False, False, False], [False] * 4, [False] * 4])
    moving = np.full((3, 4), 0.1)
    assert finger_status(touch, moving, np.ones(3), closed, q_rest, 1e-3).tolist() == [CONTACT, MOVING, MOVING]
    still = np.zeros((3, 4))
    assert finger_status(touch, still, np.ones(3), closed, q_rest, 1e-3).tolist() == [STALLED, CLOSED_EMPTY,
                                                                                       CLOSED_EMPTY]
    assert finger_status(touch, still, np.zeros(3), np.zeros((3, 4)), q_rest, 1e-3).tolist() == [STALLED, OPEN,
                                                                                                  OPEN]


def test_a_rest_offset_of_five_values_is_refused_by_validate():
    with pytest.raises(ValueError, match="'hand.rest_offset'"):
        SimConfig(rest_offset=(0.0,) * 5).validate()

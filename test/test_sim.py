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

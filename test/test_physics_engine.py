"""The MuJoCo engine (hand_grasp.physics.engine, docs/physics.md): hand_sim's step interface, and a
free cylinder held, or dropped, when the hand lifts it (gravity along the cylinder's axis: only
friction holds it)."""
from __future__ import annotations

from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest

from hand_grasp.model import load_params
from hand_grasp.physics.engine import MujocoHandSim, PhysicsConfig
from hand_grasp.sim.quasistatic import HandSim, HandState
from hand_grasp.sim.workpiece import Workpiece

ROOT = Path(__file__).resolve().parents[1]
P = load_params(ROOT / 'config' / 'hand_stable.yaml')
CYL = Workpiece.make('cylinder')            # r 30 mm, 120 mm, axis along y_H, 5 mm above the palm
#: m/s^2 in the hand frame during the lift: the hand holds the cylinder's axis vertical
LIFT = (0.0, -9.81, 0.0)


def close_and_lift(f10: float, friction: float = 0.8, close: float = 0.4, lift: float = 0.5):
    """Close on the free cylinder (no gravity: it rests on a table), then lift (gravity along -y_H).
    Returns (the engine, the state closed, the cylinder's displacement during the lift (m))."""
    sim = MujocoHandSim(P, workpiece=CYL, physics=PhysicsConfig(free=True, friction=friction, gravity=(0, 0, 0)))
    closed = sim.steps(f10, 1e-3, int(close / 1e-3))
    x0 = sim.workpiece_position()
    sim.set_gravity(LIFT)
    sim.steps(f10, 1e-3, int(lift / 1e-3))
    return sim, closed, float(np.linalg.norm(sim.workpiece_position() - x0))


def test_the_engine_offers_the_step_interface_and_the_state_fields_of_handsim():
    sim = MujocoHandSim(P, workpiece=CYL)
    ref = HandSim(P, workpiece=CYL)
    for name in ('step', 'steps', 'reset', 'set_workpiece', 'state', 't', 'params', 'hand', 'config', 'workpiece'):
        assert hasattr(sim, name) and hasattr(ref, name), name
    st, st_ref = sim.step(2.0, 1e-3), ref.step(2.0, 1e-3)
    assert isinstance(st, HandState)
    for f in fields(HandState):
        a, b = np.asarray(getattr(st, f.name)), np.asarray(getattr(st_ref, f.name))
        assert a.shape == b.shape and a.dtype.kind == b.dtype.kind, f.name
    assert st.torque.shape == (3, 4) and st.d0dot.shape == (3,)
    assert sim.t == pytest.approx(1e-3) and np.array_equal(st.f10, [2.0] * 3)
    # the open hand: the quasi-static engine's rest posture, the actuator at its length
    sim.reset()
    assert np.allclose(sim.state.q, ref.q_rest, atol=1e-9) and sim.t == 0.0
    assert np.allclose(sim.state.d0, HandSim(P).state.d0, atol=1e-9)


def test_closing_gives_contacts_on_the_links_and_torques_j_transpose_f():
    sim = MujocoHandSim(P, workpiece=CYL, physics=PhysicsConfig(free=False))
    st = sim.steps(5.0, 1e-3, 400)
    assert st.in_contact.sum() >= 4 and np.all(st.force >= 0) and np.all(st.force[st.in_contact] > 0)
    assert np.all(st.in_contact.any(-1))                 # every finger touches the cylinder
    # a contact point lies on the workpiece's surface (r 30 mm about the axis along y_H)
    r = np.linalg.norm(st.position[st.in_contact][:, [0, 2]] - np.array(CYL.pose)[[0, 2]], axis=-1)
    assert np.all(np.abs(r - 0.03) < 1e-3)
    # d0dot = dd0/dtheta . thetadot is the slide's own speed: the map through the closed loops
    assert np.allclose(st.d0dot, sim.data.qvel[sim.ix.slide_v], atol=1e-5 + 1e-3 * np.abs(st.d0dot).max())
    assert np.allclose(st.torque, np.einsum('fkj,fk->fj', st.J, st.force))


def test_a_free_cylinder_closed_on_with_5_n_is_held_when_the_hand_lifts_it():
    sim, closed, moved = close_and_lift(5.0)
    assert closed.in_contact.sum() >= 6
    assert moved < 3e-3 and sim.state.in_contact.sum() >= 6


@pytest.mark.parametrize('f10, friction', [(0.2, 0.8), (5.0, 0.05)])
def test_with_0_2_n_or_friction_0_05_the_lifted_cylinder_drops(f10, friction):
    sim, _, moved = close_and_lift(f10, friction)
    assert moved > 0.05 and not sim.state.in_contact.any()


def test_bad_physics_values_name_their_parameter():
    for cfg, name in ((PhysicsConfig(mass=0.0), 'workpiece.mass'), (PhysicsConfig(friction=-1.0), 'workpiece.friction'),
                      (PhysicsConfig(gravity=(0.0, 0.0)), 'hand.gravity'),
                      (PhysicsConfig(gravity=(0.0, 0.0, float('nan'))), 'hand.gravity')):
        with pytest.raises(ValueError, match=name):
            cfg.validate()


def test_the_lift_of_a_scenario_holds_or_drops_and_the_verdict_thresholds():
    from hand_grasp.physics.lift import HELD, lift, verdict
    from hand_grasp.scenario import load_scenario
    lift_dir = ROOT / 'config' / 'scenarios' / 'lift'
    held = lift(load_scenario(lift_dir / 'cylinder_5N.yaml'), lift_time=0.4)
    assert held.verdict == 'held' and held.closed >= 4 and held.left >= 4 and held.moved < HELD, held
    dropped = lift(load_scenario(lift_dir / 'cylinder_0p2N.yaml'), lift_time=0.4)
    assert dropped.verdict == 'dropped' and dropped.closed == 0 and dropped.moved > 0.5, dropped
    assert verdict(0.0015, 3) == 'held' and verdict(0.0025, 3) == 'slipped' and verdict(0.0, 0) == 'dropped'
    assert held.label() == 'held' and dropped.label() == 'dropped'

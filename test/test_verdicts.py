"""The README's verdict table (issue 19), row by row: what GraspStability.stable, the grasp's level
and message say of an open hand, an empty closed hand, a closing, a held grasp, an ejection risk, stale
and invalid input. States from the simulator (quasi-static core), judged by the monitor's core as the
node configures it (criterion 'hand': the simulated hand's springs)."""
from __future__ import annotations

import numpy as np
import pytest

from hand_grasp.model import load_params
from hand_grasp.model.params import default_params_path
from hand_grasp.monitor.core import (ERROR, OK, STALE, WARN, S_CLOSING, S_EJECTION_RISK, S_NO_CONTACT, S_NO_DATA,
                                     S_OK, FingerInput, Monitor, MonitorConfig, ParsedState)
from hand_grasp.sim.quasistatic import HandSim, SimConfig
from hand_grasp.sim.workpiece import Workpiece

CFG = SimConfig()
TABLE = load_params(default_params_path())
STABLE = load_params(default_params_path().parent / 'hand_stable.yaml')


def judge(p, st, springs: bool = True, error: str = ''):
    mcfg = MonitorConfig(spring_stiffness=CFG.stiffness if springs else None, spring_rest_offset=CFG.rest_offset)
    parsed = ParsedState([FingerInput(st.q[i].copy(), float(st.f10[i]), 'effort', qdot=st.qdot[i].copy())
                          for i in range(3)], error)
    return Monitor(p, mcfg).evaluate(parsed, st.in_contact, st.position)


def rest(p, wp: str, f10, seconds: float = 3.0):
    sim = HandSim(p, CFG, workpiece=Workpiece.make(wp))
    return sim, sim.steps(np.broadcast_to(np.asarray(f10, float), (3,)).copy(), 1e-3, int(seconds * 1000))


@pytest.fixture(scope='module')
def held():
    return rest(STABLE, 'cylinder', 4.0)[1]


def test_open_hand_is_ok_but_not_stable():
    _, st = rest(STABLE, 'cylinder', 0.0, 0.2)
    r = judge(STABLE, st)
    assert not st.in_contact.any()
    assert r.level == OK and not r.stable and 'stable' not in r.message and 'nothing held' in r.message


def test_open_hand_without_contact_forces_is_not_stable_either():
    """Before any contact_forces (the monitor then considers all four contacts at their nominal
    locations), an open hand with no actuator force holds nothing: not 'all fingers stable'."""
    _, st = rest(STABLE, 'cylinder', 0.0, 0.2)
    parsed = ParsedState([FingerInput(st.q[i].copy(), 0.0, 'effort', qdot=st.qdot[i].copy()) for i in range(3)])
    r = Monitor(STABLE, MonitorConfig(spring_stiffness=CFG.stiffness, spring_rest_offset=CFG.rest_offset)).evaluate(parsed)
    assert all(f.considered.all() for f in r.fingers)
    assert r.level == OK and not r.stable and 'nothing held' in r.message, r.message


def test_empty_closed_hand_warns_no_contact_and_is_not_stable():
    _, st = rest(STABLE, 'none', 4.0)
    r = judge(STABLE, st)
    assert np.abs(st.qdot).max() < 1e-3
    assert all(f.status == S_NO_CONTACT for f in r.fingers)
    assert r.level == WARN and not r.stable


@pytest.mark.parametrize('f10', [6e-6, 0.05])
def test_open_hand_with_a_force_the_preload_holds_is_open_not_no_contact(f10):
    """A ramp's start and a release's end (the issue: "at rest with f10 = 6.0e-06 N and no contact closed"
    warned NO_CONTACT): the simulated hand at rest at its open posture, the springs' preload holding the
    force (theta1 lifts at 0.08 N): every finger OK, "held by the springs' preload", the grasp OK, not
    stable, nothing held; the simulator says OPEN."""
    from hand_grasp.sim.quasistatic import OPEN
    sim, st = rest(STABLE, 'cylinder', f10, 0.5)
    assert np.abs(st.qdot).max() < 1e-3 and st.status.tolist() == [OPEN] * 3
    r = judge(STABLE, st)
    assert all(f.status == S_OK and f.level == OK for f in r.fingers), [f.message for f in r.fingers]
    assert "held by the springs' preload" in r.fingers[0].message
    assert r.level == OK and not r.stable and 'nothing held' in r.message


def test_closing_is_ok_not_stable_and_says_closing():
    sim = HandSim(STABLE, CFG, workpiece=Workpiece.make('cylinder'))
    for _ in range(400):
        st = sim.step(np.full(3, 4.0), 1e-3)
        r = judge(STABLE, st)
        if any(f.status == S_CLOSING for f in r.fingers) and st.in_contact.any():
            break
    else:
        pytest.fail('never closing with a contact')
    assert not r.stable and 'all fingers stable' not in r.message
    if r.level == OK:
        assert r.message == 'closing: judged once at rest'


def test_held_and_stable(held):
    r = judge(STABLE, held)
    assert held.in_contact[0].any() and held.in_contact[1:].any()
    assert r.stable and r.level == OK and r.message == 'all fingers stable'
    assert all(f.status == S_OK for f in r.fingers)


def test_held_with_an_ejection_risk_is_warn_and_not_stable():
    """The issue's case: the Table's design on the default cylinder at 5 N judged without the springs
    (criterion 'paper'): f3 of finger 1 < 0."""
    _, st = rest(TABLE, 'cylinder', 5.0)
    r = judge(TABLE, st, springs=False)
    assert any(f.status == S_EJECTION_RISK and not f.stable for f in r.fingers), r.message
    assert r.level == WARN and not r.stable and 'ejection risk' in r.message
    assert judge(TABLE, st).stable          # with the hand's springs it holds (no two fingers meet)


def test_one_finger_touching_is_not_held(held):
    """Finger 1 stable on the part, fingers 2 and 3 released (OK, no contact): nothing opposes it."""
    st = held
    alone = type(st)(**{**st.__dict__, 'in_contact': np.vstack([st.in_contact[0], np.zeros((2, 4), bool)]),
                        'f10': np.array([st.f10[0], 0.0, 0.0])})
    r = judge(STABLE, alone)
    assert r.fingers[0].stable and all(f.status == S_OK for f in r.fingers)
    assert r.level == OK and not r.stable and 'opposing' in r.message


def test_stale_is_not_stable():
    r = Monitor(STABLE, MonitorConfig()).stale(2.0)
    assert r.level == STALE and not r.stable and all(f.status == S_NO_DATA for f in r.fingers)


def test_invalid_input_is_error_and_not_stable(held):
    r = judge(STABLE, held, error='position has 3 values for 15 names')
    assert r.level == ERROR and not r.stable and r.message.startswith('invalid joint state')


def test_a_finger_still_closing_keeps_the_grasp_unstable(held):
    """Fingers 1, 2 stable on the part, finger 3 still closing towards it (no contact yet): not at rest."""
    st = held
    qdot = st.qdot.copy()
    qdot[2] = 0.5
    closing = type(st)(**{**st.__dict__, 'in_contact': np.vstack([st.in_contact[:2], np.zeros((1, 4), bool)]),
                          'qdot': qdot})
    r = judge(STABLE, closing)
    assert r.fingers[2].status == S_CLOSING and r.fingers[0].stable and r.fingers[1].stable
    assert r.level == OK and not r.stable and r.message == 'closing: judged once at rest'


def test_finger_status_settles_closed_empty_at_rest_with_no_contact():
    """hand_sim's finger_status of an empty hand: MOVING while closing, then CLOSED_EMPTY at rest (not
    MOVING for ever); the open hand at rest is OPEN, also under a force its springs' preload holds."""
    from hand_grasp.sim.quasistatic import CLOSED_EMPTY, MOVING, OPEN
    sim, st = rest(STABLE, 'none', 4.0, 0.02)
    assert list(st.status) == [MOVING] * 3
    st = sim.steps(np.full(3, 4.0), 1e-3, 3000)
    assert np.abs(st.qdot).max() < CFG.rest_speed and list(st.status) == [CLOSED_EMPTY] * 3
    sim.reset()
    assert list(sim.steps(np.zeros(3), 1e-3, 10).status) == [OPEN] * 3
    sim.reset()
    assert list(sim.steps(np.full(3, 1e-5), 1e-3, 10).status) == [OPEN] * 3


def test_held_with_two_fingers_interpenetrating_is_warn_and_not_stable():
    """The README's row: the sphere at 3 N, every finger stable on its contacts, but the distal
    phalanges of fingers 2 and 3 pass through each other above it (docs/sim.md, "Fingers meeting")."""
    st = rest(STABLE, 'sphere', 3.0)[1]
    r = judge(STABLE, st)
    assert all(f.status == S_OK and f.level == OK and f.stable for f in r.fingers)
    assert not r.stable and r.level == WARN
    assert r.message.startswith('fingers interpenetrate: finger 2 distal x finger 3 distal by 8.0 mm')

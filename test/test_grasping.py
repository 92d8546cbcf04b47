"""The hand closes like an under-actuated hand (issue 11): wrapping, sequential contacts, the grasp mode
set by the workpiece, the monitor agreeing with the simulator, and the scenario table of docs/sim.md.

Every scenario of the table is run once (module fixture), with hand_sim's stepping (1 ms), as
scenario_table runs them.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hand_grasp.cli import scenario_table
from hand_grasp.hand import SPRING_REST_OFFSET, SPRING_STIFFNESS, THETA2_SIGNS
from hand_grasp.model import home
from hand_grasp.monitor.core import (S_CLOSING, S_EJECTION_RISK, S_OK, FingerInput, Monitor, MonitorConfig,
                                     ParsedState)
from hand_grasp.sim.quasistatic import HandSim

DOCS = Path(__file__).resolve().parents[1] / 'docs' / 'sim.md'
LOADED = 0.05        # N: a contact the simulator holds with at least this force is loaded


@pytest.fixture(scope='module')
def records():
    """design label -> scenario name -> GraspRecord, for every scenario of the table."""
    return {label: {sc.name: scenario_table.run(p, sc) for sc in scenario_table.scenarios()}
            for label, p in scenario_table.designs()}


TABLE, STABLE = (label for label, _ in scenario_table.designs())
PARAMS = dict(scenario_table.designs())


def phalanx(contact: int) -> int:
    """0 proximal (S1, S2), 1 intermediate (S3), 2 distal (S4)."""
    return max(contact - 2, 0)


@pytest.mark.parametrize('name', ['cylinder 30 mm', 'sphere 35 mm'])
def test_the_table_s_fingers_wrap_proximal_first(records, name):
    """Centred cylinder (r 30 mm) and sphere (r 35 mm): every finger ends with at least two phalanges in
    contact, its first contact is proximal, and no later contact is more proximal than an earlier one."""
    rec = records[TABLE][name]
    for i in range(1, 4):
        order = rec.order(i)
        closed = np.nonzero(rec.held.in_contact[i - 1])[0] + 1
        assert len({phalanx(c) for c in closed}) >= 2, (i, order, closed)
        assert order and phalanx(order[0]) == 0, (i, order)
        ph = [phalanx(c) for c in order]
        assert ph == sorted(ph), (i, order)


@pytest.mark.parametrize('name,mode,side', [('cylinder 30 mm', 'cylindrical', 1.0), ('sphere 35 mm', 'spherical', -1.0),
                                            ('cylinder 40 mm', 'cylindrical', 1.0), ('sphere 45 mm', 'spherical', -1.0)])
def test_the_grasp_mode_follows_the_workpiece(records, name, mode, side):
    """theta2 of fingers 2 and 3 ends on the cylindrical side of neutral (THETA2_SIGNS (theta2 - home) > 0)
    on a cylinder and on the spherical side on a sphere, beyond the monitor's mode_threshold, and the
    monitor reports that mode; finger 1, facing both, does not turn."""
    p = PARAMS[TABLE]
    rec = records[TABLE][name]
    d2 = (rec.held.q[:, 1] - home(p).theta2) * np.asarray(THETA2_SIGNS)
    assert np.all(side * d2[1:] > 0.05), d2
    assert abs(d2[0]) < 1e-9
    assert scenario_table.monitor_verdicts(p, rec, springs=True).grasp_mode == mode
    assert scenario_table.monitor_verdicts(p, rec, springs=False).grasp_mode == mode


def _judge(monitor: Monitor, st) -> list:
    parsed = ParsedState([FingerInput(st.q[i].copy(), float(st.f10[i]), 'effort', qdot=st.qdot[i].copy())
                          for i in range(3)])
    return monitor.evaluate(parsed, st.in_contact, st.position).fingers


@pytest.mark.parametrize('design', [TABLE, STABLE])
def test_the_monitor_agrees_with_the_simulator_in_every_scenario(records, design):
    """The monitor (core) configured with the simulator's springs and a 0.01 N warning margin, on every
    state hand_sim would publish (100 Hz) of every scenario: no ejection risk on a contact the simulator
    holds loaded and closed; and each contact the simulator opens while the actuator pushes was flagged
    before it opened - in the last state in which it was closed the monitor did not call the finger
    stable (ejection risk, closing, or pressed onto a stop)."""
    p = PARAMS[design]
    cfg = MonitorConfig(warn_margin=0.01, spring_stiffness=SPRING_STIFFNESS, spring_rest_offset=SPRING_REST_OFFSET)
    opened = 0
    for name, rec in records[design].items():
        mon = Monitor(p, cfg)
        verdicts = [_judge(mon, st) for st in rec.states]
        for st, fingers in zip(rec.states, verdicts):
            for i, r in enumerate(fingers):
                if r.status == S_EJECTION_RISK:
                    low = r.considered & (r.f < cfg.warn_margin + cfg.hysteresis)
                    assert not np.any(low & (st.force[i] >= LOADED)), (name, st.t, i + 1, r.message, st.force[i])
        for e in rec.opened_under_load():
            before = [j for j, st in enumerate(rec.states) if rec.t[j] < e.t
                      and st.in_contact[e.finger - 1, e.contact - 1]]
            if not before:                     # closed and opened again between two publications
                continue
            r = verdicts[before[-1]][e.finger - 1]
            assert not (r.status == S_OK and r.stable), (name, e, r.message)
            opened += 1
    assert design == STABLE or opened > 0      # the Table's scenarios do unload contacts


def test_closing_fingers_are_reported_closing_not_at_risk(records):
    """While a finger moves with a contact open, the monitor reports it CLOSING (level OK, not stable): the
    criterion is a static balance, judged once at rest - never an ejection risk from a contact it has not."""
    p = PARAMS[TABLE]
    mon = Monitor(p, MonitorConfig())
    seen = opening = 0
    for st in records[TABLE]['sphere 35 mm'].states:
        for i, r in enumerate(_judge(mon, st)):
            moving = np.max(np.abs(st.qdot[i])) > mon.config.rest_speed
            if moving and not st.in_contact[i].all() and st.f10[i] > 0:    # f10 = 0: nothing closes it
                assert r.status == S_CLOSING and r.level == 0 and not r.stable, r.message
                seen += 1
            if moving and not st.in_contact[i].any() and st.f10[i] == 0:     # released: the springs open it
                assert r.status == S_OK and r.stable and 'opening, no force' in r.message, r.message
                opening += 1
            if r.status == S_EJECTION_RISK:
                assert np.any(r.considered & (r.f < 0)) and not np.any(~st.in_contact[i] & r.considered)
    assert seen > 50 and opening > 10, (seen, opening)


def test_released_fingers_return_to_neutral(records):
    """Released after the grasp (3 s at 0 N), every finger that the workpiece does not hold is back at its
    open posture within 1 mrad, theta2 at neutral within 1 mrad."""
    for design, recs in records.items():
        p = PARAMS[design]
        rest = HandSim(p).q_rest
        for name, rec in recs.items():
            free = ~rec.released.in_contact.any(-1)
            # off-centre, and on the 40 mm cylinder (the 75 mm layout's open fingers 2 and 3 touch it by
            # 0.55 mm: docs/sim.md, "Hand layout"), the workpiece holds fingers in the open hand
            assert free.sum() >= (3 if '+10 mm' not in name and name != 'cylinder 40 mm' else 1), (design, name)
            err = np.abs(rec.released.q - rest)[free]
            assert np.max(err, initial=0.0) < 1e-3, (design, name, err)


def test_the_scenario_table_in_docs_is_what_the_command_writes(records):
    """docs/sim.md's table equals scenario_table's output (regenerate: ./run.sh exec
    install/hand_grasp/lib/hand_grasp/scenario_table --write docs/sim.md)."""
    text = DOCS.read_text()
    assert scenario_table.replace_section(text, scenario_table.document(records)) == text


def _levels(monitor: Monitor, st) -> tuple[list, list]:
    """The monitor's (levels, statuses) of the three fingers at a simulated state."""
    fingers = _judge(monitor, st)
    return [r.level for r in fingers], [r.status for r in fingers]


@pytest.mark.parametrize('design', [TABLE, STABLE])
def test_a_reset_during_a_grasp_and_an_open_hand_on_a_part_are_not_faults(design):
    """Issue 14 item 3: ~/reset in the middle of a grasp (the hand jumps open, contacts open) and the
    open hand resting on a part with a single light contact are never an ERROR (singular_j was)."""
    from hand_grasp.monitor.core import ERROR
    from hand_grasp.sim.workpiece import Workpiece
    p = PARAMS[design]
    sim = HandSim(p, workpiece=Workpiece.make('cylinder'))
    mon = Monitor(p, MonitorConfig())
    for n in range(1500):
        st = sim.step(2.0 * min(1.0, n / 500), 1e-3)
        if n % 10 == 0:
            assert ERROR not in _levels(mon, st)[0], (n, [r.message for r in _judge(mon, st)])
    assert st.in_contact.any()
    sim.reset()
    for n in range(300):
        st = sim.step(0.0, 1e-3)
        levels, statuses = _levels(mon, st)
        assert ERROR not in levels, (n, [r.message for r in _judge(mon, st)])
    # spheres (at their default pose, 5 mm above the palm) just large enough that the open hand rests
    # on them, two light contacts on finger 1: its stops take the load (UNDEFINED, a warning)
    for r in (0.0535, 0.056):
        sim = HandSim(p, workpiece=Workpiece.make('sphere', [r]))
        mon = Monitor(p, MonitorConfig())
        for n in range(1000):
            st = sim.step(0.0, 1e-3)
        levels, statuses = _levels(mon, st)
        assert st.in_contact.any() and st.force.max() < 1.0, (r, st.force)
        assert ERROR not in levels, (r, st.in_contact, [x.message for x in _judge(mon, st)])


@pytest.mark.parametrize('wp', ['cylinder', 'sphere', 'box'])
def test_a_force_with_no_contact_closed_is_never_ok(wp):
    """Issue 14 item 1, the monitor's side: a finger at rest with f10 > 0 and none of its contacts
    closed (here: the part moved away, the fingers closed onto their stops) is NO_CONTACT, a warning,
    never OK and never stable; with f10 = 0 the open hand is OK."""
    from hand_grasp.monitor.core import S_NO_CONTACT, WARN
    from hand_grasp.sim.workpiece import Workpiece
    p = PARAMS[TABLE]
    part = Workpiece.make(wp)
    far = list(part.pose)
    far[2] += 1.0                                  # 1 m above the palm: nothing to grasp
    sim = HandSim(p, workpiece=Workpiece.make(wp, None, far))
    mon = Monitor(p, MonitorConfig())
    for n in range(3000):
        st = sim.step(3.0 * min(1.0, n / 500), 1e-3)
        fingers = _judge(mon, st)
        for i, r in enumerate(fingers):
            if st.f10[i] > 0 and not st.in_contact[i].any():
                assert not (r.status == S_OK or r.stable), (n, r.message)
    assert not st.in_contact.any() and np.max(np.abs(st.qdot)) < 1e-3
    assert all(r.status == S_NO_CONTACT and r.level == WARN and not r.stable for r in fingers), \
        [r.message for r in fingers]
    sim.reset()
    st = sim.step(0.0, 1e-3)
    assert all(r.status == S_OK and r.stable for r in _judge(Monitor(p, MonitorConfig()), st))

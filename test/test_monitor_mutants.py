"""Monitor tests that kill mutants test_monitor_core.py lets live (./run.sh mutate monitor)."""
from __future__ import annotations

import numpy as np

from hand_grasp.monitor.core import OK, S_CLOSING, S_EJECTION_RISK, S_OK, Monitor, MonitorConfig, parse_joint_state

from monitor_cases import cases, joint_state_arrays

P, Q_OK, Q_BAD, Q_SING = cases()


def _state(qs, speed=0.0, f10=1.0):
    names, pos, vel, eff = joint_state_arrays(qs, f10)
    vel = [speed if not n.endswith('actuator') else 0.0 for n in names]
    return parse_joint_state(names, pos, vel, eff, actuator_force=None, nominal_f10=P.f10)


def test_closing_only_while_moving_with_a_contact_open():
    """A finger with a contact still open is CLOSING (no verdict) only while it moves: at rest, or
    with all four closed, it is judged (OK or ejection risk), never CLOSING."""
    some = np.tile([True, True, False, True], (3, 1))
    rest = Monitor(P, MonitorConfig()).evaluate(_state([Q_OK] * 3), some)
    assert [f.status for f in rest.fingers] != [S_CLOSING] * 3
    assert all(f.status in (S_OK, S_EJECTION_RISK) for f in rest.fingers)
    moving = Monitor(P, MonitorConfig()).evaluate(_state([Q_OK] * 3, speed=0.5), some)
    assert all(f.status == S_CLOSING and f.level == OK and not f.stable for f in moving.fingers)
    assert 'closing on S1, S2, S4' in moving.fingers[0].message
    all4 = Monitor(P, MonitorConfig()).evaluate(_state([Q_OK] * 3, speed=0.5), np.ones((3, 4), bool))
    assert all(f.status == S_OK for f in all4.fingers)
    slow = Monitor(P, MonitorConfig(rest_speed=1.0)).evaluate(_state([Q_OK] * 3, speed=0.5), some)
    assert all(f.status != S_CLOSING for f in slow.fingers)           # below rest_speed: at rest

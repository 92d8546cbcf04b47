"""stability_monitor's parameters set at run time over DDS (rcl_interfaces SetParameters, as `ros2 param
set`): each one applied at once, validated (a bad value is refused naming the parameter and changes
nothing), integers accepted for decimals."""
from __future__ import annotations

import statistics

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from hand_grasp.model import evaluate, home
from hand_grasp.testing.ros import WAIT_TIMEOUT, Collector, NodeProcess, suite_domain
from hand_grasp_msgs.msg import ContactForces, FingerContact, GraspStability

from monitor_cases import STABLE_PARAMS, cases, joint_state_arrays

P, Q_OK, Q_BAD, Q_UNDEF = cases()
OK, WARN, ERROR, STALE = (DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR, DiagnosticStatus.STALE)
MARGIN = float(np.min(evaluate(P, Q_OK).f))          # N, of the stable configuration at f10 = 1 N
_TAG = iter(range(1_000_000))


def value(x) -> ParameterValue:
    if isinstance(x, bool):
        return ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=x)
    if isinstance(x, int):
        return ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=x)
    if isinstance(x, float):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=x)
    return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=x)


@pytest.fixture(scope='module')
def mon():
    domain = suite_domain(3)
    with NodeProcess('stability_monitor', domain_id=domain, params_file=str(STABLE_PARAMS),
                     params={'diagnostics_period': 0.2}) as proc, \
            Collector({'grasp_stability': GraspStability, '/diagnostics': DiagnosticArray}, domain_id=domain) as c:
        c.proc = proc
        c.js = c.publisher(JointState, 'joint_states')
        c.cf = c.publisher(ContactForces, 'contact_forces')
        assert c.wait_for_subscribers(c.js) and c.wait_for_subscribers(c.cf), proc.output()
        assert c.wait_for_publishers('grasp_stability') and c.wait_for_publishers('/diagnostics'), proc.output()
        yield c
        assert proc.alive(), proc.output()
    assert proc.proc.returncode == 0


def set_params(c, **values):
    """One SetParameters call; names with '__' for '.'; the results."""
    req = SetParameters.Request(parameters=[ParameterMsg(name=k.replace('__', '.'), value=value(v))
                                            for k, v in values.items()])
    return c.call(SetParameters, '/stability_monitor/set_parameters', req).results


def get(c, name):
    v = c.call(GetParameters, '/stability_monitor/get_parameters', GetParameters.Request(names=[name])).values[0]
    return {ParameterType.PARAMETER_BOOL: v.bool_value, ParameterType.PARAMETER_INTEGER: v.integer_value,
            ParameterType.PARAMETER_DOUBLE: v.double_value, ParameterType.PARAMETER_STRING: v.string_value}[v.type], \
        v.type


def ok(c, **values):
    res = set_params(c, **values)
    assert all(r.successful for r in res), [r.reason for r in res]


def send(c, qs, names=None, f10=1.0) -> GraspStability:
    """Publish one joint state and return the reply to it (the node is matched; reliable QoS)."""
    n, pos, vel, eff = joint_state_arrays(qs, f10)
    m = JointState(name=names or n, position=pos, velocity=vel, effort=eff)
    m.header.frame_id = f'p-{next(_TAG)}'
    start = c.count('grasp_stability')

    def reply():
        return [g for g in c.messages['grasp_stability'][start:] if g.header.frame_id == m.header.frame_id]
    c.js.publish(m)
    assert c.wait(lambda: bool(reply()), 30), c.proc.output()
    return reply()[0]


def diag_after(c, pred, timeout=WAIT_TIMEOUT) -> dict[str, DiagnosticStatus]:
    """The first /diagnostics from now on whose statuses (by name) satisfy pred."""
    start = c.count('/diagnostics')
    found = []

    def check():
        for a in c.messages['/diagnostics'][start:]:
            s = {x.name: x for x in a.status}
            if pred(s):
                found.append(s)
                return True
        return False
    assert c.wait(check, timeout), (c.proc.output()[-2000:], [[(x.name, x.level, x.message) for x in a.status]
                                                              for a in c.messages['/diagnostics'][-2:]])
    return found[0]


def grasp(s):
    return s['hand_grasp: grasp stability']


def finger(s, i):
    return s[f'hand_grasp: finger {i} stability']


def test_warn_margin_and_hysteresis_apply_at_once(mon):
    assert send(mon, [Q_OK] * 3).stable
    diag_after(mon, lambda s: grasp(s).level == OK)
    ok(mon, warn_margin=MARGIN * 1.01, hysteresis=MARGIN * 0.5)
    send(mon, [Q_OK] * 3)
    s = diag_after(mon, lambda s: finger(s, 1).level == WARN)
    assert 'margin below' in finger(s, 1).message
    ok(mon, warn_margin=MARGIN * 0.99)                  # above it, within the hysteresis band: still WARN
    send(mon, [Q_OK] * 3)
    diag_after(mon, lambda s: finger(s, 1).level == WARN)
    ok(mon, hysteresis=0)                               # an integer for a decimal, as typed
    assert get(mon, 'hysteresis') == (0.0, ParameterType.PARAMETER_DOUBLE)
    send(mon, [Q_OK] * 3)
    diag_after(mon, lambda s: finger(s, 1).level == OK)
    ok(mon, warn_margin=0, hysteresis=0.01)


def test_debounce_applies(mon):
    send(mon, [Q_OK] * 3)
    diag_after(mon, lambda s: grasp(s).level == OK)
    ok(mon, debounce=1000)
    for _ in range(5):
        assert not send(mon, [Q_OK, Q_BAD, Q_OK]).fingers[1].stable
    s = diag_after(mon, lambda s: True)                 # a periodic one after the 5 replies
    assert finger(s, 2).level == OK                     # not yet reported
    ok(mon, debounce=1)
    send(mon, [Q_OK, Q_BAD, Q_OK])
    diag_after(mon, lambda s: finger(s, 2).level == WARN)
    send(mon, [Q_OK] * 3)
    diag_after(mon, lambda s: grasp(s).level == OK)


def test_level_changes_are_logged_once_at_their_level(mon):
    send(mon, [Q_OK] * 3)
    diag_after(mon, lambda s: grasp(s).level == OK)
    before = mon.proc.output().count('OK -> WARN: finger 2: ejection risk')
    for _ in range(3):
        send(mon, [Q_OK, Q_BAD, Q_OK])
    diag_after(mon, lambda s: finger(s, 2).level == WARN)
    assert mon.wait(lambda: mon.proc.output().count('OK -> WARN: finger 2: ejection risk') == before + 1, 30), \
        mon.proc.output()
    line = [x for x in mon.proc.output().splitlines() if 'OK -> WARN: finger 2: ejection risk' in x][-1]
    assert line.startswith('[WARN]') and ' N' in line
    send(mon, [Q_OK] * 3)
    assert mon.wait(lambda: 'WARN -> OK: finger 2: stable' in mon.proc.output(), 30), mon.proc.output()
    assert mon.proc.output().count('OK -> WARN: finger 2: ejection risk') == before + 1


def test_max_rate_applies(mon):
    ok(mon, max_rate=2)
    n, pos, vel, eff = joint_state_arrays([Q_OK] * 3)
    start = mon.count('grasp_stability')
    for i in range(100):                                # at about 50 Hz for 2 s
        m = JointState(name=n, position=pos, velocity=vel, effort=eff)
        m.header.frame_id = f'rate-{i}'
        mon.js.publish(m)
        mon.spin(0.02)
    mon.spin(0.5)
    got = [g for g in mon.messages['grasp_stability'][start:] if g.header.frame_id.startswith('rate-')]
    assert 1 <= len(got) <= 2 * 2.6 + 2, len(got)       # at most 2 Hz (was one per joint state)
    ok(mon, max_rate=0.0)
    assert send(mon, [Q_OK] * 3).stable


def test_contact_timeout_applies(mon):
    open_hand = ContactForces(actuator_force=[1.0] * 3, finger_status=[0] * 3,
                              contacts=[FingerContact(finger=i, contact=k, in_contact=False)
                                        for i in (1, 2, 3) for k in (1, 2, 3, 4)])
    ok(mon, contact_timeout=0)                          # no contact_forces counts: all four contacts considered
    mon.cf.publish(open_hand)
    mon.spin(0.2)
    g = send(mon, [Q_OK] * 3)
    assert all(all(f.contact_considered) for f in g.fingers) and 'no contact_forces' in g.fingers[0].message
    ok(mon, contact_timeout=3600)                       # now it counts: no contact closed
    mon.cf.publish(open_hand)
    assert mon.wait(lambda: not any(send(mon, [Q_OK] * 3).fingers[0].contact_considered), 30)
    assert 'no contact closed' in send(mon, [Q_OK] * 3).fingers[0].message
    ok(mon, contact_timeout=0.0)


def test_hardware_id_ignore_unknown_joints_and_mode_threshold_apply(mon):
    ok(mon, hardware_id='cell_7_hand')
    s = diag_after(mon, lambda s: grasp(s).hardware_id == 'cell_7_hand')
    assert all(x.hardware_id == 'cell_7_hand' for x in s.values())
    n, *_ = joint_state_arrays([Q_OK] * 3)
    extra = n + ['wrist_joint']

    def send_extra():
        names, pos, vel, eff = joint_state_arrays([Q_OK] * 3)
        m = JointState(name=extra, position=pos + [0.0], velocity=vel + [0.0], effort=eff + [0.0])
        m.header.frame_id = f'x-{next(_TAG)}'
        start = mon.count('grasp_stability')
        mon.js.publish(m)
        assert mon.wait(lambda: any(g.header.frame_id == m.header.frame_id
                                    for g in mon.messages['grasp_stability'][start:]), 15)
        return [g for g in mon.messages['grasp_stability'][start:] if g.header.frame_id == m.header.frame_id][0]
    assert not send_extra().stable                      # unknown joint names: an error
    ok(mon, ignore_unknown_joints=True)
    assert send_extra().stable
    ok(mon, ignore_unknown_joints=False)
    # fingers 2 and 3 turned 0.1 rad from home: 'neutral' only while mode_threshold is above that
    q = np.stack([Q_OK] * 3)
    q[1:, 1] = home(P).theta2 - 0.1
    ok(mon, mode_threshold=0.2)
    assert send(mon, q).grasp_mode == 'neutral'
    ok(mon, mode_threshold=0.05)
    assert send(mon, q).grasp_mode == 'cylindrical'
    ok(mon, hardware_id='hand_grasp')


def test_diagnostics_period_and_stale_timeout_apply(mon):
    ok(mon, diagnostics_period=1)

    def periods() -> float:
        start = mon.count('/diagnostics')
        mon.wait(lambda: mon.count('/diagnostics') >= start + 4, 20)
        t = [a.header.stamp.sec + a.header.stamp.nanosec * 1e-9 for a in mon.messages['/diagnostics'][start:]]
        return statistics.median(np.diff(t))
    ok(mon, stale_timeout=3600)                         # silence: no STALE
    assert periods() > 0.5
    ok(mon, diagnostics_period=0.05)
    assert periods() < 0.5
    assert all(grasp({x.name: x for x in a.status}).level != STALE for a in mon.messages['/diagnostics'][-5:])
    ok(mon, stale_timeout=0.05)                         # now STALE after a moment of silence
    s = diag_after(mon, lambda s: grasp(s).level == STALE)
    assert grasp(s).message.startswith('no joint state for ')
    ok(mon, diagnostics_period=0.2, stale_timeout=1)


@pytest.mark.parametrize('values,words', [
    ({'warn_margin': 1e6}, 'warn_margin'), ({'warn_margin': 'high'}, "'warn_margin': expected a number"),
    ({'debounce': 0}, 'debounce'), ({'debounce': 2.5}, "'debounce': expected an integer"),
    ({'hardware_id': ''}, "'hardware_id': must not be empty"), ({'hardware_id': 3}, "'hardware_id': expected a string"),
    ({'ignore_unknown_joints': 'yes'}, "'ignore_unknown_joints': expected true or false"),
    ({'max_rate': -1.0}, 'max_rate'), ({'contact_timeout': -0.1}, 'contact_timeout'),
    ({'mode_threshold': 4.0}, 'mode_threshold'), ({'hysteresis': -1}, 'hysteresis'),
    ({'stale_timeout': 0.0}, 'stale_timeout'), ({'diagnostics_period': 100}, 'diagnostics_period'),
    ({'max_actuator_force': 1e5}, 'max_actuator_force'),
    ({'finger__l1': 0.07}, 'finger.l1'), ({'joint_prefix': 'left_'}, 'joint_prefix'),
])
def test_bad_values_are_refused_naming_the_parameter(mon, values, words):
    name = next(iter(values)).replace('__', '.')
    before = get(mon, name)
    r = set_params(mon, **values)[0]
    assert not r.successful and words in r.reason, r.reason
    assert get(mon, name) == before
    assert mon.proc.alive()


def test_actuator_force_above_max_is_ignored_with_warning_and_diagnostic(mon):
    cmd = mon.publisher(Float64MultiArray, 'actuator_force')
    assert mon.wait_for_subscribers(cmd)
    cmd.publish(Float64MultiArray(data=[1e9]))
    s = diag_after(mon, lambda s: 'hand_grasp: stability_monitor command' in s and
                   s['hand_grasp: stability_monitor command'].level == WARN)
    st = s['hand_grasp: stability_monitor command']
    assert 'max_actuator_force' in st.message and st.hardware_id == 'hand_grasp'
    assert mon.wait(lambda: 'actuator_force ignored' in mon.proc.output() and
                    'max_actuator_force' in mon.proc.output(), 5)
    # the command is not used as f10 (joint states without effort: the nominal f10)
    n, pos, vel, _ = joint_state_arrays([Q_OK] * 3)
    m = JointState(name=n, position=pos, velocity=vel)
    m.header.frame_id = 'no-effort'
    mon.js.publish(m)
    diag_after(mon, lambda s: {kv.key: kv.value for kv in finger(s, 1).values}.get('f10') == f'{P.f10:.6g}' and
               'nominal' in finger(s, 1).message)
    ok(mon, max_actuator_force=2000 / 2)                # raised: accepted now
    cmd.publish(Float64MultiArray(data=[900.0]))
    diag_after(mon, lambda s: s['hand_grasp: stability_monitor command'].level == OK)
    assert mon.proc.alive()

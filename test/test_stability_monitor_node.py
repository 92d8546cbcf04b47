"""stability_monitor end to end over DDS: synthetic joint states in, grasp_stability and /diagnostics out."""
from __future__ import annotations


import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState

from hand_grasp.testing.ros import WAIT_TIMEOUT, Collector, NodeProcess, suite_domain
from hand_grasp_msgs.msg import FingerStability, GraspStability

from monitor_cases import STABLE_PARAMS, cases, joint_state_arrays

P, Q_OK, Q_BAD, Q_SING = cases()
OK, WARN, ERROR, STALE = (DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR, DiagnosticStatus.STALE)


_TAG = iter(range(1_000_000))


def js(qs, mangle=None) -> JointState:
    """A joint state whose frame_id is unique, so that replies to it can be told from older ones."""
    names, pos, vel, eff = joint_state_arrays(qs)
    if mangle:
        names, pos, vel, eff = mangle(names, pos, vel, eff)
    m = JointState(name=names, position=pos, velocity=vel, effort=eff)
    m.header.frame_id = f'hand-{next(_TAG)}'
    return m


def statuses(c: Collector, since: int) -> list[dict[str, DiagnosticStatus]]:
    return [{s.name: s for s in a.status} for a in c.messages['/diagnostics'][since:]]


@pytest.fixture(scope='module')
def monitor():
    domain = suite_domain(0)
    with NodeProcess('stability_monitor', domain_id=domain, params_file=str(STABLE_PARAMS),
                     params={'stale_timeout': 1.0, 'diagnostics_period': 0.2, 'hardware_id': 'test_hand'}) as proc, \
            Collector({'grasp_stability': GraspStability, '/diagnostics': DiagnosticArray}, domain_id=domain) as c:
        pub = c.publisher(JointState, 'joint_states')
        assert c.wait_for_subscribers(pub), proc.output()
        assert c.wait_for_publishers('grasp_stability') and c.wait_for_publishers('/diagnostics'), proc.output()
        yield proc, c, pub
        assert proc.alive(), proc.output()
    assert proc.proc.returncode == 0, proc.output()


def send_until(c, pub, msg, pred, timeout=WAIT_TIMEOUT):
    """Publish msg until pred(reply, diagnostics) holds for a grasp_stability replying to it."""
    start_g = c.count('grasp_stability')
    start_d = [None]

    def ok():
        pub.publish(msg)
        g = [x for x in c.messages['grasp_stability'][start_g:] if x.header.frame_id == msg.header.frame_id]
        if not g:
            return False
        if start_d[0] is None:          # diagnostics that follow the first reply
            start_d[0] = max(c.count('/diagnostics') - 1, 0)
        d = statuses(c, start_d[0])
        return bool(d and pred(g[-1], d[-1]))
    held = c.wait(ok, timeout)
    c.last_reply = [x for x in c.messages['grasp_stability'] if x.header.frame_id == msg.header.frame_id][-1:]
    return held


def test_stable_grasp_is_ok(monitor):
    proc, c, pub = monitor
    assert send_until(c, pub, js([Q_OK] * 3),
                      lambda g, d: g.stable and d['hand_grasp: grasp stability'].level == OK), proc.output()
    g = c.last_reply[0]
    assert g.header.frame_id.startswith('hand-') and len(g.fingers) == 3
    assert all(f.status == FingerStability.OK and f.margin > 0 for f in g.fingers)
    d = statuses(c, c.count('/diagnostics') - 1)[0]
    st = d['hand_grasp: finger 1 stability']
    assert st.hardware_id == 'test_hand'
    keys = {kv.key for kv in st.values}
    assert {'f1', 'f2', 'f3', 'f4', 'margin', 'theta1', 'theta2', 'theta6', 'theta7', 'f10'} <= keys


def test_unstable_finger_warns_naming_it(monitor):
    proc, c, pub = monitor
    assert send_until(c, pub, js([Q_OK, Q_BAD, Q_OK]),
                      lambda g, d: d['hand_grasp: finger 2 stability'].level == WARN), proc.output()
    g = c.last_reply[0]
    assert not g.stable and g.fingers[1].status == FingerStability.EJECTION_RISK
    d = statuses(c, c.count('/diagnostics') - 1)[0]
    msg = d['hand_grasp: finger 2 stability'].message
    assert 'finger 2' in msg and ' N' in msg and 'f' in msg
    assert d['hand_grasp: finger 1 stability'].level == OK


def test_singular_configuration_is_error(monitor):
    proc, c, pub = monitor
    assert send_until(c, pub, js([Q_SING, Q_OK, Q_OK]),
                      lambda g, d: d['hand_grasp: finger 1 stability'].level == ERROR), proc.output()
    g = c.last_reply[0]
    assert g.fingers[0].status == FingerStability.SINGULAR and list(g.fingers[0].f) == [0.0] * 4


def _drop_velocity(n, p, v, e):
    return n, p, v[:2], e


def _nan(n, p, v, e):
    p = list(p)
    p[0] = float('inf')
    return n, p, v, e


def _unknown(n, p, v, e):
    return n + ['finger_9_theta1'], p + [0.0], v + [0.0], e + [0.0]


def _missing(n, p, v, e):
    return n[1:], p[1:], v[1:], e[1:]


def _twice(n, p, v, e):
    return n + ['finger_1_theta1'], p + [0.0], v + [0.0], e + [0.0]


@pytest.mark.parametrize('mangle,where,words', [
    (_drop_velocity, 'hand_grasp: grasp stability', 'velocity has 2 values'),
    (_nan, 'hand_grasp: finger 1 stability', 'non-finite position of finger_1_theta1'),
    (_unknown, 'hand_grasp: grasp stability', 'unknown joint names: finger_9_theta1'),
    (_missing, 'hand_grasp: finger 1 stability', 'missing joint(s) finger_1_theta1'),
    (_twice, 'hand_grasp: grasp stability', 'duplicate joint names: finger_1_theta1'),
    (_twice, 'hand_grasp: finger 3 stability', 'duplicate joint names: finger_1_theta1'),
])
def test_malformed_joint_states_are_errors_and_node_survives(monitor, mangle, where, words):
    proc, c, pub = monitor
    send_until(c, pub, js([Q_OK] * 3), lambda g, d: g.stable)      # from a known state
    assert send_until(c, pub, js([Q_OK] * 3, mangle),
                      lambda g, d: d[where].level == ERROR), proc.output()
    d = statuses(c, c.count('/diagnostics') - 1)[0]
    assert words in d[where].message
    assert proc.alive()


def test_silence_goes_stale_then_recovers(monitor):
    proc, c, pub = monitor
    assert send_until(c, pub, js([Q_OK] * 3), lambda g, d: g.stable)
    start = c.count('/diagnostics')
    assert c.wait(lambda: any(s['hand_grasp: grasp stability'].level == STALE
                              for s in statuses(c, start)), timeout=5.0), proc.output()
    s = [x for x in statuses(c, start) if x['hand_grasp: grasp stability'].level == STALE][0]
    assert all(s[f'hand_grasp: finger {i} stability'].level == STALE for i in (1, 2, 3))
    assert send_until(c, pub, js([Q_OK] * 3),
                      lambda g, d: d['hand_grasp: grasp stability'].level == OK)

"""The monitor's logic without ROS: levels, reasons, hysteresis, and no second implementation of f."""
from __future__ import annotations

import numpy as np
import pytest

from hand_grasp.model import evaluate
from hand_grasp.monitor.core import (ERROR, OK, STALE, WARN, S_EJECTION_RISK, S_NO_DATA, S_OK, S_SINGULAR, Monitor,
                                     MonitorConfig, parse_joint_state)

from monitor_cases import cases, joint_state_arrays

P, Q_OK, Q_BAD, Q_SING = cases()


def run(qs, cfg=MonitorConfig(), mon=None, f10=1.0, **kw):
    mon = mon or Monitor(P, cfg)
    names, pos, vel, eff = joint_state_arrays(qs, f10)
    for k, v in kw.items():
        names, pos, vel, eff = v(names, pos, vel, eff)
    st = parse_joint_state(names, pos, vel, eff, actuator_force=None, nominal_f10=P.f10)
    return mon, mon.evaluate(st)


def test_stable_grasp_is_ok_and_f_equals_model():
    _, r = run([Q_OK] * 3, f10=2.0)
    assert r.level == OK and r.stable
    c = evaluate(P, np.stack([Q_OK] * 3), 2.0)
    for i, fr in enumerate(r.fingers):
        assert fr.status == S_OK and fr.level == OK
        np.testing.assert_array_equal(fr.f, c.f[i])         # the same function, not a re-implementation
        assert fr.margin == float(np.min(c.f[i]))


def test_unstable_finger_warns_and_names_finger_and_force():
    _, r = run([Q_OK, Q_BAD, Q_OK])
    assert r.level == WARN and not r.stable
    assert [f.level for f in r.fingers] == [OK, WARN, OK]
    f = evaluate(P, Q_BAD).f
    neg = [f'f{n + 1}' for n in range(4) if f[n] < 0]
    assert r.fingers[1].status == S_EJECTION_RISK
    assert 'finger 2' in r.fingers[1].message and all(n in r.fingers[1].message for n in neg)


def test_singular_configuration_is_error():
    _, r = run([Q_SING, Q_OK, Q_OK])
    assert r.fingers[0].level == ERROR and r.fingers[0].status == S_SINGULAR
    assert 'singular configuration (singular_t)' in r.fingers[0].message and r.level == ERROR
    assert np.all(np.isfinite(r.fingers[0].f))               # never published as NaN


def test_out_of_range_angle_is_error():
    q = Q_OK.copy()
    q[2] += 5.0
    _, r = run([Q_OK, q, Q_OK])
    assert r.fingers[1].level == ERROR and 'finger_2_theta6' in r.fingers[1].message


@pytest.mark.parametrize('mangle,expect', [
    (lambda n, p, v, e: (n, p[:-1], v, e), 'position has'),
    (lambda n, p, v, e: (n, p, v[:3], e), 'velocity has'),
    (lambda n, p, v, e: (n, p, v, e[:2]), 'effort has'),
    (lambda n, p, v, e: (n + ['wrist_joint'], p + [0.0], v + [0.0], e + [0.0]), 'unknown joint names: wrist_joint'),
])
def test_malformed_message_is_grasp_error(mangle, expect):
    _, r = run([Q_OK] * 3, mangle=mangle)
    assert r.level == ERROR and expect in r.message and not r.stable


def test_nan_and_missing_joints_are_finger_errors():
    def nan(n, p, v, e):
        p = list(p)
        p[n.index('finger_3_theta7')] = float('nan')
        return n, p, v, e

    def drop(n, p, v, e):
        i = n.index('finger_1_theta2')
        return n[:i] + n[i + 1:], p[:i] + p[i + 1:], v[:i] + v[i + 1:], e[:i] + e[i + 1:]

    _, r = run([Q_OK] * 3, a=nan)
    assert r.fingers[2].level == ERROR and 'finger_3_theta7' in r.fingers[2].message
    assert r.fingers[2].status == S_NO_DATA
    _, r = run([Q_OK] * 3, a=drop)
    assert r.fingers[0].level == ERROR and 'missing joint(s) finger_1_theta2' in r.fingers[0].message
    assert r.fingers[1].level == OK


def test_hysteresis_keeps_warn_until_margin_clears():
    c = evaluate(P, Q_OK)
    m = float(np.min(c.f))
    mon = Monitor(P, MonitorConfig(warn_margin=m * 1.01, hysteresis=m * 0.5))
    _, r = run([Q_OK] * 3, mon=mon)
    assert r.fingers[0].level == WARN                       # margin just below warn_margin
    mon.config.warn_margin = m * 0.99                        # now above it, but within the hysteresis band
    _, r = run([Q_OK] * 3, mon=mon)
    assert r.fingers[0].level == WARN
    mon.config.warn_margin = m * 0.4                         # clears warn_margin + hysteresis
    _, r = run([Q_OK] * 3, mon=mon)
    assert r.fingers[0].level == OK


def test_debounce_delays_ok_warn_changes_not_errors():
    mon = Monitor(P, MonitorConfig(debounce=3))
    _, r = run([Q_OK] * 3, mon=mon)
    assert r.fingers[1].level == OK
    levels = [run([Q_OK, Q_BAD, Q_OK], mon=mon)[1].fingers[1].level for _ in range(3)]
    assert levels == [OK, OK, WARN]
    _, r = run([Q_OK, Q_SING, Q_OK], mon=mon)
    assert r.fingers[1].level == ERROR                       # at once


def test_stale_and_change_flag():
    mon, r = run([Q_OK] * 3)
    assert r.changed
    _, r2 = run([Q_OK] * 3, mon=mon)
    assert not r2.changed
    s = mon.stale()
    assert s.level == STALE and s.changed and all(f.level == STALE for f in s.fingers)
    assert not mon.stale().changed


def test_stale_message_says_how_long():
    mon, _ = run([Q_OK] * 3)
    s = mon.stale(2.345)
    assert s.message == 'no joint state for 2.35 s' and s.fingers[1].message == 'finger 2: no joint state for 2.35 s'
    assert mon.stale(7.0).message == 'no joint state for 7.00 s'
    assert 'yet' in Monitor(P, MonitorConfig()).stale().message      # none received at all


def test_contacts_considered_and_f10_sources():
    """With the closed contacts known the finger is judged on them (model.evaluate_closed); with all
    four closed and no joint on a stop that is the paper's criterion, with the f10 of each source."""
    from hand_grasp.model import evaluate_closed
    mon = Monitor(P, MonitorConfig())
    names, pos, vel, eff = joint_state_arrays([Q_OK] * 3)
    st = parse_joint_state(names, pos, vel, [], actuator_force=[2.0, 3.0, 4.0], nominal_f10=1.0)
    r = mon.evaluate(st, np.ones((3, 4), bool))
    assert r.level == OK and [x.f10 for x in r.fingers] == [2.0, 3.0, 4.0]
    for i, f10 in enumerate([2.0, 3.0, 4.0]):
        np.testing.assert_allclose(r.fingers[i].f, np.reshape(evaluate(P, Q_OK, f10).f, 4), rtol=1e-12)
    assert 'actuator_force' in r.fingers[0].message
    cons = np.tile([False, True, True, True], (3, 1))          # S1 open: the others balance the joints they hold
    r = mon.evaluate(st, cons)
    q = np.tile(Q_OK, (3, 1))
    want = evaluate_closed(P, q, cons, np.array([2.0, 3.0, 4.0]), free=mon.free_joints(q)).f
    np.testing.assert_allclose([x.f for x in r.fingers], want, rtol=1e-12)
    assert all(x.f[0] == 0.0 for x in r.fingers) and all(np.array_equal(x.considered, cons[0]) for x in r.fingers)
    st = parse_joint_state(names, pos, vel, [], actuator_force=None, nominal_f10=1.5)
    assert 'nominal' in mon.evaluate(st).fingers[0].message


def test_grasp_mode_from_theta2():
    mon = Monitor(P, MonitorConfig(), mode_threshold=0.05)
    h = mon._home.q
    q = np.tile(h, (3, 1))
    assert mon.grasp_mode(q, [True] * 3) == 'neutral'
    q[1:, 1] -= 0.2                 # theta2 below home turns fingers 2, 3 towards the cylindrical arrangement
    assert mon.grasp_mode(q, [True] * 3) == 'cylindrical'
    q[1:, 1] += 0.4
    assert mon.grasp_mode(q, [True] * 3) == 'spherical'
    q[1, 1] -= 0.4                  # finger 2 cylindrical, finger 3 spherical
    assert mon.grasp_mode(q, [True] * 3) == 'unknown'
    assert mon.grasp_mode(q, [True, False, True]) == 'unknown'


def test_measured_contact_locations_enter_J():
    """With contact positions (hand_sim's), J uses the measured locations: the monitor finds the
    simulator's own k along each link, and f = evaluate_closed(q, closed, k)."""
    from hand_grasp.model import evaluate_closed
    from hand_grasp.sim.quasistatic import HandSim
    from hand_grasp.sim.workpiece import Workpiece
    sim = HandSim(P, workpiece=Workpiece.make('cylinder'))
    for _ in range(1500):
        st = sim.step(2.0, 1e-3)
    assert st.in_contact.any()
    mon = Monitor(P, MonitorConfig())
    k = mon.contact_locations(st.q, st.position, st.in_contact)
    np.testing.assert_allclose(k[st.in_contact], st.k[st.in_contact], atol=1e-9)
    names, pos, vel, eff = joint_state_arrays(st.q, 2.0)
    parsed = parse_joint_state(names, pos, vel, eff, actuator_force=None, nominal_f10=1.0)
    r = mon.evaluate(parsed, st.in_contact, st.position)
    want = evaluate_closed(P, st.q, st.in_contact, 2.0, k, None, mon.free_joints(st.q)).f
    np.testing.assert_allclose([f.f for f in r.fingers], want, rtol=1e-12, atol=1e-15)
    assert 'contact locations from contact_forces' in r.fingers[0].message
    nominal = mon.evaluate(parsed, st.in_contact)
    assert np.max(np.abs(np.array([f.f for f in r.fingers]) - np.array([f.f for f in nominal.fingers]))) > 1e-4


@pytest.mark.parametrize('bad', [float('nan'), float('inf'), -1.0])
def test_invalid_actuator_force_is_a_finger_error(bad):
    """f10 from the actuator joint's effort (or actuator_force) must be finite and >= 0: with a NaN
    the criterion gives NaN forces, which no comparison flags, and the finger would be reported OK."""
    def f10_of_finger_2(n, p, v, e):
        e = list(e)
        e[n.index('finger_2_actuator')] = bad
        return n, p, v, e
    _, r = run([Q_OK] * 3, a=f10_of_finger_2)
    assert r.fingers[1].level == ERROR and r.fingers[1].status == S_NO_DATA and not r.fingers[1].stable
    assert 'invalid actuator force' in r.fingers[1].message and '(effort)' in r.fingers[1].message
    assert r.fingers[0].level == OK and r.level == ERROR and not r.stable
    assert np.all(np.isfinite(r.fingers[1].f))
    names, pos, vel, _ = joint_state_arrays([Q_OK] * 3)
    st = parse_joint_state(names, pos, vel, [], actuator_force=[1.0, bad, 1.0], nominal_f10=1.0)
    r = Monitor(P, MonitorConfig()).evaluate(st)
    assert r.fingers[1].level == ERROR and 'invalid actuator force' in r.fingers[1].message


def test_singular_j_is_reported_singular():
    """A contact at the joint that carries it (S3 at O6, k3 = 0) leaves J rank-deficient: the
    model flags singular_j and the monitor reports that finger SINGULAR (ERROR), naming it."""
    from hand_grasp.model import evaluate_at, kernel, reason_name
    from hand_grasp.model.links import links_from_points
    from hand_grasp.model.reasons import Reason
    k = np.array([[P.k1, P.k2, 0.0, P.k4]])
    c = evaluate_at(P, Q_OK[None], k)
    assert not c.valid[0] and int(c.reason[0]) & Reason.SINGULAR_J and reason_name(int(c.reason[0])) == 'singular_j'
    mon = Monitor(P, MonitorConfig())
    q = np.stack([Q_OK] * 3)
    links = links_from_points(P, kernel.run(mon._block, q, full=True)[0])
    kk = np.tile([P.k1, P.k2, P.k3, P.k4], (3, 1))
    kk[0, 2] = 0.0                                              # finger 1's S3 at O6
    local = links.base[..., 0] + kk[..., None] * links.dir[..., 0]          # finger frames
    positions = np.einsum('fij,fkj->fki', mon.R, local) + mon.G[:, None]  # hand frame, as contact_forces
    names, pos, vel, eff = joint_state_arrays(q)
    r = mon.evaluate(parse_joint_state(names, pos, vel, eff, actuator_force=None, nominal_f10=1.0),
                     np.ones((3, 4), bool), positions)
    assert r.fingers[0].status == S_SINGULAR and r.fingers[0].level == ERROR
    assert 'singular configuration (singular_j)' in r.fingers[0].message
    assert [f.status for f in r.fingers[1:]] == [S_OK, S_OK]


def test_criterion_stable_means_valid_and_every_f_nonnegative():
    """Criterion.stable on the monitor's cases: stable, ejection risk, singular (and their mix)."""
    c = evaluate(P, np.stack([Q_OK, Q_BAD, Q_SING]))
    assert c.valid.tolist() == [True, True, False]
    assert np.all(c.f[0] >= 0) and np.any(c.f[1] < 0)
    assert c.stable.tolist() == [True, False, False]
    assert c.stable_fraction == 0.5


def test_joint_prefix():
    names, pos, vel, eff = joint_state_arrays([Q_OK] * 3)
    left = ['left_' + n for n in names]
    mon = Monitor(P, MonitorConfig())
    r = mon.evaluate(parse_joint_state(left, pos, vel, eff, actuator_force=None, nominal_f10=1.0, prefix='left_'))
    assert r.level == OK and r.stable
    r = mon.evaluate(parse_joint_state(names, pos, vel, eff, actuator_force=None, nominal_f10=1.0, prefix='left_'))
    assert r.level == ERROR and 'unknown joint names: finger_1_theta1' in r.message
    assert 'missing joint(s) left_finger_1_theta1' in r.fingers[0].message


def test_config_defaults_are_the_nodes():
    """MonitorConfig's defaults are stability_monitor's declared ones (the README's table)."""
    from hand_grasp.nodes.stability_monitor import SPECS
    declared = {s.name: s.default for s in SPECS}
    cfg = MonitorConfig()
    assert (cfg.warn_margin, cfg.hysteresis, cfg.debounce, cfg.stale_timeout) == \
        (declared['warn_margin'], declared['hysteresis'], declared['debounce'], declared['stale_timeout']) == \
        (0.0, 0.01, 1, 1.0)


@pytest.mark.parametrize('extra,ignore', [(['finger_2_theta6'], False), (['wrist_joint'] * 2, True),
                                          (['left_finger_1_actuator'] * 2, False)])
def test_a_joint_named_twice_refuses_the_whole_state_naming_it(extra, ignore):
    """Which of the two values would count? Neither: every finger is refused (ERROR, no verdict), the
    message names the joint, even an ignored one; the same state without the repeat is judged OK."""
    names, pos, vel, eff = joint_state_arrays([Q_OK] * 3)
    once = sorted(set(extra) - set(names))
    ok = parse_joint_state(names + once, pos + [0.0] * len(once), vel + [0.0] * len(once), eff + [0.0] * len(once),
                           actuator_force=None, nominal_f10=1.0, ignore_unknown=True)
    assert Monitor(P, MonitorConfig()).evaluate(ok).level == OK
    z = [0.0] * len(extra)
    st = parse_joint_state(names + extra, pos + z, vel + z, eff + z, actuator_force=None, nominal_f10=1.0,
                           ignore_unknown=ignore)
    assert all(fi.q is None and extra[0] in fi.error for fi in st.fingers)
    r = Monitor(P, MonitorConfig()).evaluate(st)
    assert r.level == ERROR and not r.stable and f'duplicate joint names: {extra[0]}' in r.message
    assert all(f.status == S_NO_DATA and f.level == ERROR and not f.stable for f in r.fingers)


def test_parse_joint_name_is_joint_names_inverse_and_refuses_other_names():
    from hand_grasp.monitor.core import JointName, joint_name, parse_joint_name
    for prefix in ('', 'left_', 'finger_1_'):
        for k in (1, 2, 3):
            for j in ('theta1', 'theta2', 'theta6', 'theta7', 'actuator'):
                assert parse_joint_name(joint_name(k, j, prefix), prefix) == JointName(prefix, k, j)
                assert parse_joint_name(joint_name(k, j, prefix), None) == JointName(prefix, k, j)
    for name, prefix in (('finger_4_theta1', ''), ('finger_0_theta1', ''), ('finger_1_theta3', ''),
                         ('left_finger_1_theta1', ''), ('finger_1_theta1', 'left_'), ('finger_1_theta1x', None),
                         ('xfinger_1_theta1', 'left_'), ('finger_1_', None), ('', None)):
        assert parse_joint_name(name, prefix) is None, name


def test_a_grasp_whose_fingers_interpenetrate_at_rest_is_not_stable_and_names_the_links():
    """Issue 19: the same stable fingers on a layout where fingers 2 and 3 stand 2 mm apart (their links
    pass through each other): not stable, WARN, the links named; the overlaps computed at rest only,
    once per distinct q."""
    from hand_grasp.hand import HandLayout
    _, apart = run([Q_OK] * 3, f10=2.0)
    assert apart.stable and apart.overlaps == []
    mon = Monitor(P, MonitorConfig(), hand=HandLayout(finger_spacing=0.002))
    _, r = run([Q_OK] * 3, mon=mon, f10=2.0)
    assert not r.stable and r.level == WARN and all(f.level == OK and f.stable for f in r.fingers)
    assert r.overlaps and r.overlaps[0].finger_a == 2 and r.overlaps[0].finger_b == 3
    assert r.message.startswith('fingers interpenetrate: finger 2 ') and 'x finger 3' in r.message
    assert mon._overlaps.computed == 1
    run([Q_OK] * 3, mon=mon, f10=2.0)
    assert mon._overlaps.computed == 1                                   # the same q: cached
    thick = Monitor(P, MonitorConfig(link_thickness=0.2))                 # 200 mm bars meet on any layout
    assert not run([Q_OK] * 3, mon=thick, f10=2.0)[1].stable
    moving = Monitor(P, MonitorConfig(), hand=HandLayout(finger_spacing=0.002))
    fast = (lambda n, p, v, e: (n, p, [0.05 if 'theta' in x else 0.0 for x in n], e))
    _, m = run([Q_OK] * 3, mon=moving, f10=2.0, velocity=fast)
    assert moving._overlaps.computed == 0 and m.overlaps == []          # judged once at rest

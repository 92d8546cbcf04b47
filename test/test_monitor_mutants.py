"""Monitor tests that kill mutants test_monitor_core.py lets live (./run.sh mutate monitor)."""
from __future__ import annotations

import numpy as np

from hand_grasp.monitor.core import ERROR, OK, WARN, S_CLOSING, S_EJECTION_RISK, S_OK, Monitor, MonitorConfig, parse_joint_state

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


def test_a_long_joint_state_with_other_joints_is_parsed():
    """A robot's joint_states with 300 joints, the hand's 15 among them (other joints ignored):
    lengths that agree are no error, whatever their size."""
    names, pos, vel, eff = joint_state_arrays([Q_OK] * 3, 1.0)
    extra = [f'arm_joint_{n}' for n in range(285)]
    st = parse_joint_state(extra + names, [0.0] * 285 + pos, [0.0] * 285 + vel, [0.0] * 285 + eff,
                           actuator_force=None, nominal_f10=P.f10, ignore_unknown=True)
    assert st.error == '' and all(fi.error == '' and fi.q is not None for fi in st.fingers)
    np.testing.assert_array_equal(st.fingers[2].q, Q_OK)
    bad = parse_joint_state(extra + names, [0.0] * 284 + pos, [], [], actuator_force=None, nominal_f10=P.f10,
                            ignore_unknown=True)
    assert bad.error == 'position has 299 values for 300 names'


def test_monitor_options_are_keyword_only():
    import pytest
    cfg = MonitorConfig()
    assert Monitor(params=P, config=cfg, mode_threshold=0.1).mode_threshold == 0.1
    with pytest.raises(TypeError):
        Monitor(P, cfg, 0.1)


def test_debounce_lowered_at_run_time_applies_to_a_change_already_waiting():
    """stability_monitor changes debounce at run time: a WARN already seen 3 times is reported at
    the next evaluation once debounce drops to 2 (it has persisted long enough)."""
    mon = Monitor(P, MonitorConfig(debounce=5))
    ok = _state([Q_OK, Q_OK, Q_OK])
    warn = _state([Q_OK, Q_BAD, Q_OK])
    assert mon.evaluate(ok).fingers[1].level == OK
    assert [mon.evaluate(warn).fingers[1].level for _ in range(3)] == [OK, OK, OK]
    mon.config.debounce = 2
    assert mon.evaluate(warn).fingers[1].level == WARN


def test_spring_torque_is_minus_k_times_the_angle_from_the_springs_free_angle():
    from hand_grasp.model import home
    h = home(P).q
    K = (0.01, 0.02, 0.03, 0.04)
    assert Monitor(P, MonitorConfig()).spring_torque(np.tile(h, (3, 1))) is None         # not configured
    mon = Monitor(P, MonitorConfig(spring_stiffness=K))
    np.testing.assert_array_equal(mon.spring_torque(np.tile(h, (3, 1))), np.zeros((3, 4)))   # free at home
    q = np.tile(h + np.array([0.1, -0.2, 0.3, 0.4]), (3, 1))
    np.testing.assert_allclose(mon.spring_torque(q), np.tile([-0.001, 0.004, -0.009, -0.016], (3, 1)), rtol=1e-9)
    off = Monitor(P, MonitorConfig(spring_stiffness=K, spring_rest_offset=(0.1, -0.2, 0.3, 0.4)))
    np.testing.assert_allclose(off.spring_torque(q), np.zeros((3, 4)), atol=1e-15)


def test_free_joints_are_those_away_from_both_stops():
    from hand_grasp.model.limits import joint_limits
    lim = joint_limits(P)
    mon = Monitor(P, MonitorConfig(stop_tolerance=1e-4))
    q = np.stack([lim[:, 0], lim[:, 1], lim.mean(axis=1)])                   # on the lower stops, the upper, between
    free = mon.free_joints(q)
    assert free.dtype == bool and free.tolist() == [[False] * 4, [False] * 4, [True] * 4]
    near = np.stack([lim[:, 0] + 5e-5, lim[:, 1] - 5e-5, lim[:, 1] - 2e-4])   # within the tolerance, outside it
    assert mon.free_joints(near).tolist() == [[False] * 4, [False] * 4, [True] * 4]


def test_hysteresis_only_after_a_warn_not_after_stale_or_error():
    """The hysteresis band holds a WARN; a finger coming from STALE (no data yet) or ERROR with a
    margin above warn_margin, inside the band, is OK at once."""
    from hand_grasp.model import evaluate
    m = float(np.min(evaluate(P, Q_OK).f))
    cfg = MonitorConfig(warn_margin=m * 0.9, hysteresis=m * 0.5)
    fresh = Monitor(P, cfg)                                            # every finger STALE
    assert [f.level for f in fresh.evaluate(_state([Q_OK] * 3)).fingers] == [OK] * 3
    mon = Monitor(P, cfg)
    mon.evaluate(_state([Q_SING, Q_OK, Q_OK]))                         # finger 1 ERROR
    assert mon.evaluate(_state([Q_OK] * 3)).fingers[0].level == OK
    held = Monitor(P, MonitorConfig(warn_margin=m * 1.1, hysteresis=m * 0.5))
    assert held.evaluate(_state([Q_OK] * 3)).fingers[0].level == WARN
    held.config.warn_margin = m * 0.9
    assert held.evaluate(_state([Q_OK] * 3)).fingers[0].level == WARN   # held in the band


def test_a_zero_contact_force_is_stable():
    """The criterion is f_i >= 0 (the paper): a considered contact with f_i = 0 exactly is stable."""
    mon = Monitor(P, MonitorConfig())
    r = mon._judge(0, np.array([0.0, 0.5, 0.5, 0.5]), np.ones(4, bool), Q_OK, 1.0, 'note')
    assert r.stable and r.level == OK and r.margin == 0.0
    r = mon._judge(0, np.array([-1e-12, 0.5, 0.5, 0.5]), np.ones(4, bool), Q_OK, 1.0, 'note')
    assert not r.stable and r.level == WARN


def test_status_and_level_codes_are_the_messages():
    """S_* are FingerStability's constants (msg_defs/msg/FingerStability.msg, parsed here), the levels
    diagnostic_msgs/DiagnosticStatus's OK, WARN, ERROR, STALE (0..3) and the modes GraspStability's."""
    import re
    from pathlib import Path
    from hand_grasp.monitor import core
    msg = Path(__file__).resolve().parents[1] / 'msg_defs' / 'msg'
    consts = dict(re.findall(r'^uint8 (\w+) = (\d+)', (msg / 'FingerStability.msg').read_text(), re.M))
    assert {n: int(v) for n, v in consts.items()} == {n[2:]: getattr(core, n) for n in dir(core) if n.startswith('S_')}
    assert (core.OK, core.WARN, core.ERROR, core.STALE) == (0, 1, 2, 3)
    modes = set(re.findall(r'^string MODE_\w+ = "(\w+)"', (msg / 'GraspStability.msg').read_text(), re.M))
    assert modes == {'neutral', 'cylindrical', 'spherical', 'unknown'}


def test_parse_joint_state_takes_its_arrays_by_name_and_its_options_by_keyword_only():
    import pytest
    names, pos, vel, eff = joint_state_arrays([Q_OK] * 3)
    st = parse_joint_state(names=names, position=pos, velocity=vel, effort=eff, actuator_force=None, nominal_f10=1.0)
    assert st.error == ''
    with pytest.raises(TypeError):
        parse_joint_state(names, pos, vel, eff, None, 1.0)


def test_duplicate_joint_names_are_named_once_each():
    names, pos, vel, eff = joint_state_arrays([Q_OK] * 3)
    names = names + ['finger_2_theta6', 'finger_1_theta1', 'finger_2_theta6']
    st = parse_joint_state(names, pos + [0.0] * 3, vel + [0.0] * 3, eff + [0.0] * 3, actuator_force=None,
                           nominal_f10=1.0)
    assert st.error == 'duplicate joint names: finger_1_theta1, finger_2_theta6'


def test_default_mode_threshold_is_the_nodes():
    """Monitor's default mode_threshold is stability_monitor's declared one (the README's 0.05 rad)."""
    from hand_grasp.nodes.stability_monitor import SPECS
    declared = {s.name: s.default for s in SPECS}
    assert Monitor(P, MonitorConfig()).mode_threshold == declared['mode_threshold'] == 0.05


def test_debounce_of_two_delays_a_change_by_one_evaluation():
    mon = Monitor(P, MonitorConfig(debounce=2))
    ok, warn = _state([Q_OK] * 3), _state([Q_OK, Q_BAD, Q_OK])
    assert mon.evaluate(ok).fingers[1].level == OK
    assert [mon.evaluate(warn).fingers[1].level for _ in range(2)] == [OK, WARN]
    assert [mon.evaluate(ok).fingers[1].level for _ in range(2)] == [WARN, OK]


def test_error_results_publish_four_zero_forces():
    """Whatever the error (invalid input, out of range, singular, stop loaded), a finger's f is four zeros."""
    from hand_grasp.model import home
    q_oor = Q_OK.copy()
    q_oor[2] += 5.0
    names, pos, vel, eff = joint_state_arrays([Q_SING, q_oor, Q_OK])
    pos[names.index('finger_3_theta1')] = float('nan')
    r = Monitor(P, MonitorConfig()).evaluate(parse_joint_state(names, pos, vel, eff, actuator_force=None,
                                                                 nominal_f10=1.0))
    assert [f.level for f in r.fingers] == [ERROR, ERROR, ERROR]
    for f in r.fingers:
        assert f.f.shape == (4,) and np.all(f.f == 0.0)
    h = home(P).q
    stop = Monitor(P, MonitorConfig()).evaluate(_state([h] * 3), np.ones((3, 4), bool))
    for f in stop.fingers:
        assert f.f.shape == (4,) and np.all(f.f == 0.0)


def test_a_closed_contact_held_by_a_stop_is_a_warning_not_an_error():
    """At home theta6 and theta7 rest on their stops: all four contacts closed there leave two of them
    without a free joint to hold them, so the stops take loads the criterion cannot tell: WARN
    (S_UNDEFINED), naming the joints on their stops."""
    from hand_grasp.model import home
    from hand_grasp.monitor.core import S_UNDEFINED
    r = Monitor(P, MonitorConfig()).evaluate(_state([home(P).q] * 3), np.ones((3, 4), bool))
    for f in r.fingers:
        assert f.status == S_UNDEFINED and f.level == WARN, f.message
        assert 'presses it onto its stop' in f.message and 'theta6' in f.message and 'theta7' in f.message


def test_the_grasp_message_names_only_the_fingers_not_ok():
    r = Monitor(P, MonitorConfig()).evaluate(_state([Q_OK, Q_BAD, Q_OK]))
    assert r.level == WARN and r.message.startswith('finger 2: ') and 'finger 1' not in r.message \
        and 'finger 3' not in r.message
    assert Monitor(P, MonitorConfig()).evaluate(_state([Q_OK] * 3)).message == 'all fingers stable'


def test_a_finger_at_rest_without_contact():
    """No contact closed, at rest: with an actuator force commanded nothing is grasped (NO_CONTACT,
    WARN); with none the finger is simply open (OK, stable, margin 0)."""
    from hand_grasp.monitor.core import S_NO_CONTACT
    none = np.zeros((3, 4), bool)
    pushed = Monitor(P, MonitorConfig()).evaluate(_state([Q_OK] * 3, f10=1.0), none)
    assert all(f.status == S_NO_CONTACT and f.level == WARN and not f.stable for f in pushed.fingers)
    idle = Monitor(P, MonitorConfig()).evaluate(_state([Q_OK] * 3, f10=0.0), none)
    assert all(f.status == S_OK and f.level == OK and f.stable and f.margin == 0.0 for f in idle.fingers)
    moving = Monitor(P, MonitorConfig()).evaluate(_state([Q_OK] * 3, speed=0.5, f10=1.0), none)
    assert all(f.status == S_CLOSING and f.level == OK for f in moving.fingers)
    # released (f10 = 0) and still moving: the springs open it; open, not closing
    opening = Monitor(P, MonitorConfig()).evaluate(_state([Q_OK] * 3, speed=0.5, f10=0.0), none)
    assert all(f.status == S_OK and f.stable and 'opening' in f.message for f in opening.fingers)


def test_grasp_mode_needs_fingers_2_and_3_only():
    mon = Monitor(P, MonitorConfig(), mode_threshold=0.05)
    q = np.tile(mon._home.q, (3, 1))
    q[1:, 1] -= 0.2                                                   # fingers 2, 3 cylindrical
    assert mon.grasp_mode(q, [False, True, True]) == 'cylindrical'     # finger 1 does not matter
    assert mon.grasp_mode(q, [True, False, True]) == 'unknown'
    assert mon.grasp_mode(q, [True, True, False]) == 'unknown'


def test_grasp_mode_unknown_when_one_finger_turned_less_than_the_threshold():
    mon = Monitor(P, MonitorConfig(), mode_threshold=0.05)
    for sign in (+1, -1):                                             # spherical, cylindrical side
        q = np.tile(mon._home.q, (3, 1))
        q[1, 1] += sign * 0.2
        q[2, 1] += sign * 0.03                                       # below the threshold: not turned
        assert mon.grasp_mode(q, [True] * 3) == 'unknown'
        q[2, 1] += sign * 0.17
        assert mon.grasp_mode(q, [True] * 3) == ('spherical' if sign > 0 else 'cylindrical')


def test_stale_results_are_every_finger_without_data():
    from hand_grasp.monitor.core import STALE, S_NO_DATA
    s = Monitor(P, MonitorConfig()).stale(1.5)
    assert [f.finger for f in s.fingers] == [1, 2, 3] and s.grasp_mode == 'unknown' and not s.stable
    for f in s.fingers:
        assert (f.status, f.level, f.q, f.f10, f.stable, f.margin) == (S_NO_DATA, STALE, None, 0.0, False, 0.0)
        assert f.f.tolist() == [0.0] * 4 and f.considered.tolist() == [False] * 4


def test_one_joint_moving_is_enough_to_be_closing():
    """The rest test is the fastest joint's speed (max |qdot|), not the slowest's: one joint of each finger
    at 0.5 rad/s, the others still, with a contact open: CLOSING."""
    names, pos, _, eff = joint_state_arrays([Q_OK] * 3, 1.0)
    vel = [0.5 if n.endswith('theta6') else 0.0 for n in names]
    st = parse_joint_state(names, pos, vel, eff, actuator_force=None, nominal_f10=P.f10)
    r = Monitor(P, MonitorConfig()).evaluate(st, np.tile([True, True, False, True], (3, 1)))
    assert all(f.status == S_CLOSING for f in r.fingers), [f.message for f in r.fingers]


def test_a_one_value_actuator_force_without_effort_is_every_finger_s_f10():
    names, pos, vel, _ = joint_state_arrays([Q_OK] * 3, 1.0)
    st = parse_joint_state(names, pos, vel, [], actuator_force=[2.5], nominal_f10=P.f10)
    assert [(f.f10, f.f10_source) for f in st.fingers] == [(2.5, 'actuator_force')] * 3


def test_a_rest_offset_of_five_values_is_refused():
    import pytest
    from hand_grasp.sim.quasistatic import SimConfig
    with pytest.raises(ValueError, match="'hand.rest_offset'"):
        SimConfig(rest_offset=(0.0,) * 5).validate()


def test_a_force_alone_is_not_touching_a_contact_must_be_considered_and_the_finger_judged():
    """grasp_verdict: fingers pushing (f10 > 0) with no contact considered, or with every contact
    considered but no data, touch nothing: 'nothing held', not a grasp."""
    from hand_grasp.monitor.core import S_NO_CONTACT, S_NO_DATA, FingerResult, grasp_verdict

    def finger(k: int, considered: bool, status: int) -> FingerResult:
        return FingerResult(k, np.zeros(4), np.full(4, considered), False, 0.0, status, OK, '', None, 2.0)
    for considered, status in ((False, S_NO_CONTACT), (True, S_NO_DATA)):
        results = [finger(k, considered, status) for k in (1, 2, 3)]
        assert grasp_verdict(results) == (False, OK, 'nothing held: no contact closed'), (considered, status)


def test_no_no_contact_warning_at_the_open_posture_while_the_force_ramps_or_releases():
    """At a ramp's start and a release's end the fingers rest at their open posture with a force the springs'
    preload holds (f10 = 6e-6 N: the issue's "at rest with f10 = 6.0e-06 N and no contact closed"): open, OK
    and stable, not NO_CONTACT; the same finger closed by 0.1 rad at rest is NO_CONTACT (WARN). Both paths
    (the compiled step and the reference) agree."""
    from hand_grasp.hand import SPRING_REST_OFFSET, SPRING_STIFFNESS
    from hand_grasp.model.limits import joint_limits
    from hand_grasp.monitor.core import S_NO_CONTACT
    from hand_grasp.monitor.reference import ReferenceMonitor
    cfg = MonitorConfig(spring_stiffness=SPRING_STIFFNESS, spring_rest_offset=SPRING_REST_OFFSET)
    mon = Monitor(P, cfg)
    lim = joint_limits(P)
    q_open = np.clip(mon._home.q + np.asarray(SPRING_REST_OFFSET), lim[:, 0], lim[:, 1])
    none = np.zeros((3, 4), bool)
    closed = q_open + np.array([0.1, 0.0, 0.0, 0.0])
    for f10 in (6e-6, 0.05):
        for m in (Monitor(P, cfg), ReferenceMonitor(P, cfg)):
            r = m.evaluate(_state([q_open] * 3, f10=f10), none)
            assert all(f.status == S_OK and f.level == OK and f.stable for f in r.fingers), [f.message for f in r.fingers]
            assert "held by the springs' preload" in r.fingers[0].message and not r.stable   # nothing held
            shut = m.evaluate(_state([closed] * 3, f10=f10), none)
            assert all(f.status == S_NO_CONTACT and f.level == WARN for f in shut.fingers)
    a = Monitor(P, cfg).evaluate(_state([q_open, closed, q_open], f10=6e-6), none)
    b = ReferenceMonitor(P, cfg).evaluate(_state([q_open, closed, q_open], f10=6e-6), none)
    assert [(f.status, f.level, f.message, f.stable) for f in a.fingers] == \
        [(f.status, f.level, f.message, f.stable) for f in b.fingers]


def test_j_and_t_singular_together_is_singular_not_undefined():
    """Finger 1 where T is singular (the actuator's line through the flexion axis, monitor_cases' Q_SING) with
    its S3 at O6 (k3 = 0: J singular too): both SINGULAR bits, no other: SINGULAR (ERROR), not UNDEFINED."""
    from hand_grasp.model import kernel
    from hand_grasp.model.links import links_from_points
    from hand_grasp.monitor.core import S_SINGULAR
    from hand_grasp.model import evaluate
    from hand_grasp.model.limits import joint_limits
    mon = Monitor(P, MonitorConfig())
    q_sing = Q_SING + np.array([0.0, 0.0, 0.3, 0.3])          # theta6, theta7 off their stops
    lo, hi = mon._home.theta1, joint_limits(P)[0, 1]       # theta1 where g0 = dd0/dtheta1 = 0 there (bisection)
    g0 = lambda t1: evaluate(P, np.r_[t1, q_sing[1:]]).g[0]  # noqa: E731
    assert g0(lo) * g0(hi) < 0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if g0(mid) * g0(lo) > 0 else (lo, mid)
    q_sing[0] = lo
    q = np.stack([q_sing, Q_OK, Q_OK])
    links = links_from_points(P, kernel.run(mon._block, q, full=True)[0])
    kk = np.tile([P.k1, P.k2, P.k3, P.k4], (3, 1))
    kk[0, 2] = 0.0
    local = links.base[..., 0] + kk[..., None] * links.dir[..., 0]
    positions = np.einsum('fij,fkj->fki', mon.R, local) + mon.G[:, None]
    names, pos, vel, eff = joint_state_arrays(q, 1.0)
    r = mon.evaluate(parse_joint_state(names, pos, vel, eff, actuator_force=None, nominal_f10=1.0),
                     np.ones((3, 4), bool), positions)
    assert int(mon._io.reason[0]) == 32 | 64, int(mon._io.reason[0])            # SINGULAR_J | SINGULAR_T
    assert r.fingers[0].status == S_SINGULAR and r.fingers[0].level == ERROR, r.fingers[0].message
    assert 'singular configuration' in r.fingers[0].message


def test_grasp_mode_at_exactly_the_threshold_is_turned_in_both_paths():
    """|theta2 - home| of fingers 2 and 3 exactly mode_threshold is turned (>=, <=: spherical on one side,
    cylindrical on the other), in Monitor.evaluate's compiled step as in grasp_mode (the mutation
    sample's survivor: step._grasp_mode's d <= -thr as d < -thr)."""
    from hand_grasp.hand import THETA2_SIGNS
    mon = Monitor(P, MonitorConfig())
    h = mon._home.theta2
    for turn, want in ((0.2, 'spherical'), (-0.2, 'cylindrical')):
        q = np.tile(Q_OK, (3, 1))
        q[1:, 1] = h + turn
        thr = abs((q[1, 1] - h) * THETA2_SIGNS[1])               # the monitors' own d, so that d == +-thr exactly
        assert abs((q[2, 1] - h) * THETA2_SIGNS[2]) == thr
        m = Monitor(P, MonitorConfig(), mode_threshold=thr)
        assert m.grasp_mode(q, [True] * 3) == want
        assert m.evaluate(_state(q)).grasp_mode == want
        assert Monitor(P, MonitorConfig(), mode_threshold=np.nextafter(thr, 1.0)).evaluate(_state(q)).grasp_mode == 'neutral'


def test_each_run_time_setting_reaches_the_step_even_as_another_settings_float():
    """Monitor._fill rewrites the step's judge row when any of warn_margin, hysteresis, rest_speed,
    mode_threshold is another object than last written: mode_threshold set to the very float rest_speed
    holds (the mutation sample's survivor: `m is not last[2]` for `last[3]`) still turns the grasp mode."""
    from hand_grasp.hand import THETA2_SIGNS
    mon = Monitor(P, MonitorConfig(rest_speed=0.03), mode_threshold=0.05)
    h = mon._home.theta2
    q = np.tile(Q_OK, (3, 1))
    q[1:, 1] = h + 0.04 * np.sign(THETA2_SIGNS[1])         # |d| = 0.04 rad: below 0.05, above 0.03
    assert mon.evaluate(_state(q)).grasp_mode == 'neutral'
    mon.mode_threshold = mon.config.rest_speed               # 0.03, the same float object
    assert mon.evaluate(_state(q)).grasp_mode == mon.grasp_mode(q, [True] * 3) == 'cylindrical'
    mon.mode_threshold = 0.05
    for name, value in (('warn_margin', 0.5), ('hysteresis', 0.2), ('rest_speed', 0.02)):
        setattr(mon.config, name, value)
        assert mon._judge_row[['warn_margin', 'hysteresis', 'rest_speed'].index(name)] != value
        mon.evaluate(_state(q))
        assert mon._judge_row[['warn_margin', 'hysteresis', 'rest_speed'].index(name)] == value

"""The monitor's compiled path (monitor.step, issue 22) against the reference path it replaced
(monitor/reference.py): the same results, bit for bit, on random joint states, contacts and positions."""
from __future__ import annotations

import struct

import numpy as np
import pytest

from hand_grasp.model import kernel
from hand_grasp.model.geometry import block
from hand_grasp.model.kernel import Pt
from hand_grasp.model.limits import JOINT_NAMES, joint_limits
from hand_grasp.monitor import step
from hand_grasp.monitor.core import (S_CLOSING, S_EJECTION_RISK, S_NO_CONTACT, S_NO_DATA, S_OK, S_SINGULAR,
                                     S_UNDEFINED, Monitor, MonitorConfig, ParsedState, joint_name, parse_joint_state)
from hand_grasp.monitor.reference import ReferenceMonitor, parse_joint_state_reference

from monitor_cases import cases

P, Q_OK, Q_BAD, Q_SING = cases()
N_STATES = 10_500
ALL_STATUSES = {S_OK, S_EJECTION_RISK, S_SINGULAR, S_UNDEFINED, S_NO_DATA, S_CLOSING, S_NO_CONTACT}
CONFIGS = [MonitorConfig(),
           MonitorConfig(warn_margin=0.05, hysteresis=0.02, debounce=3, rest_speed=0.2),
           MonitorConfig(spring_stiffness=(0.01, 0.02, 0.005, 0.004), spring_rest_offset=(0.1, -0.05, 0.2, 0.3)),
           MonitorConfig(warn_margin=-0.02, hysteresis=0.1, stop_tolerance=0.02)]


def _bits(x) -> bytes:
    """The exact bytes of a float or an array (None as b'None')."""
    if x is None:
        return b'None'
    if isinstance(x, float):
        return struct.pack('<d', x)
    return np.ascontiguousarray(x).tobytes() + str(np.asarray(x).dtype).encode()


def _same(a, b) -> None:
    """Two GraspResults equal in every field, floats to the bit."""
    assert (a.stable, a.grasp_mode, a.level, a.message, a.changed) == (b.stable, b.grasp_mode, b.level, b.message,
                                                                       b.changed)
    for x, y in zip(a.fingers, b.fingers, strict=True):
        assert (x.finger, x.stable, x.status, x.level, x.message) == (y.finger, y.stable, y.status, y.level, y.message)
        assert _bits(x.margin) == _bits(y.margin) and _bits(x.f10) == _bits(y.f10)
        assert _bits(x.f) == _bits(y.f) and _bits(x.considered) == _bits(y.considered) and _bits(x.q) == _bits(y.q)


def _random_q(rng, n: int) -> np.ndarray:
    """q (n, 3, 4) rad: inside and a little outside the limits, some joints on a stop, some singular."""
    lim = joint_limits(P)
    span = lim[:, 1] - lim[:, 0]
    q = lim[:, 0] + rng.uniform(-0.05, 1.05, (n, 3, 4)) * span
    on_stop = rng.random((n, 3, 4)) < 0.15
    q = np.where(on_stop, np.where(rng.random((n, 3, 4)) < 0.7, lim[:, 0], lim[:, 1]), q)
    q = np.where((rng.random((n, 3)) < 0.05)[..., None], Q_SING, q)
    q = np.where((rng.random((n, 3)) < 0.15)[..., None], Q_OK + rng.normal(0, 0.01, (n, 3, 4)), q)
    return np.where((rng.random((n, 3)) < 0.1)[..., None], Q_BAD, q)


def _positions(mon: Monitor, q: np.ndarray, rng) -> np.ndarray:
    """(3, 4, 3) m, hand frame: the model's contact points at q, moved by a few mm (some off their links)."""
    pts = kernel.run(block(P), q, full=True)[0]
    local = pts[:, [Pt.S1, Pt.S2, Pt.S3, Pt.S4]][..., 0] + rng.normal(0, 0.004, (3, 4, 3))
    return np.einsum('fij,fkj->fki', mon.R, local) + mon.G[:, None]


def _joint_state(rng, q: np.ndarray):
    """A parsed state of the three fingers at q (3, 4): f10 from effort, command or nominal; some invalid."""
    names = [joint_name(i + 1, j) for i in range(3) for j in JOINT_NAMES + ('actuator',)]
    pos = np.concatenate([q, np.full((3, 1), 0.1)], axis=1).ravel()
    eff = np.concatenate([np.zeros((3, 4)), rng.choice([0.0, 0.5, 1.0, 2.0], (3, 1))], axis=1).ravel()
    vel = rng.choice([0.0, 0.005, 0.05, 0.5], pos.shape) * rng.choice([-1, 1], pos.shape)
    u = rng.random()
    if u < 0.03:
        pos[rng.integers(len(pos))] = np.nan
    elif u < 0.06:
        eff[4] = np.nan
    elif u < 0.09:
        names, pos, vel, eff = names[5:], pos[5:], vel[5:], eff[5:]          # finger 1 missing
    if rng.random() < 0.3:
        vel = np.array([])
    command = [None, [1.5], [0.0, 1.0, 3.0]][rng.integers(3)]
    if rng.random() < 0.3:
        eff = np.array([])
    return parse_joint_state(names, pos.tolist(), vel.tolist(), eff.tolist(), actuator_force=command, nominal_f10=P.f10)


@pytest.mark.parametrize('config', range(len(CONFIGS)))
def test_fast_path_equals_reference_on_random_states(config):
    """≥ 10,000 random joint states in all (four configurations, each a sequence so that hysteresis and
    debounce carry over): every field of the results equal to the bit, every status reached."""
    rng = np.random.default_rng(22 + config)
    cfg = CONFIGS[config]
    fast, ref = Monitor(P, cfg), ReferenceMonitor(P, MonitorConfig(**vars(cfg)))
    n = N_STATES // len(CONFIGS)
    qs = _random_q(rng, n)
    statuses, cases_seen = set(), set()
    for i in range(n):
        state = _joint_state(rng, qs[i])
        contacts = positions = None
        u = rng.random()
        if u > 0.25:
            contacts = rng.random((3, 4)) < rng.choice([0.0, 0.5, 0.8, 1.0])
        if u > 0.55:
            positions = _positions(fast, qs[i], rng)
        a, b = fast.evaluate(state, contacts, positions), ref.evaluate(state, contacts, positions)
        _same(a, b)
        statuses |= {r.status for r in a.fingers}
        cases_seen |= set(fast._io.case.tolist())
    if config == 0:
        assert statuses == ALL_STATUSES
        assert cases_seen == set(range(10))


def test_parse_equals_reference_and_resolves_each_name_list_once(monkeypatch):
    """The cached layout gives the reference's ParsedState for shuffled, incomplete, duplicated, unknown
    and prefixed names; a name list seen before is not parsed by regex again."""
    from hand_grasp.monitor import core
    rng = np.random.default_rng(5)
    base = [joint_name(i + 1, j, p) for p in ('', 'left_') for i in range(3) for j in JOINT_NAMES + ('actuator',)]
    for trial in range(400):
        names = list(rng.permutation(base[:15] if trial % 2 else base[15:]))
        if trial % 5 == 0:
            names = names[: rng.integers(10, 15)]
        if trial % 7 == 0:
            names.append(names[0])
        if trial % 3 == 0:
            names.append('wrist_joint')
        pos = rng.normal(0, 1, len(names))
        if trial % 11 == 0:
            pos[0] = np.inf
        vel = rng.normal(0, 1, len(names)) if trial % 4 else np.array([])
        eff = np.abs(rng.normal(0, 1, len(names))) if trial % 6 else np.array([])
        kw = dict(actuator_force=[None, [2.0], [1.0, 2.0, 3.0]][trial % 3], nominal_f10=0.7,
                  ignore_unknown=bool(trial % 2), prefix='' if trial % 2 else 'left_')
        a = parse_joint_state(names, pos, vel, eff, **kw)
        b = parse_joint_state_reference(names, pos.tolist(), vel.tolist(), eff.tolist(), **kw)
        _same_parsed(a, b)
    names = base[:15]
    parse_joint_state(names, [0.0] * 15, [], [], actuator_force=None, nominal_f10=1.0)
    monkeypatch.setattr(core, '_resolve', lambda *a: pytest.fail('the layout was resolved again'))
    parse_joint_state(list(names), [0.0] * 15, [], [], actuator_force=None, nominal_f10=1.0)


def _same_parsed(a: ParsedState, b: ParsedState) -> None:
    assert a.error == b.error
    for x, y in zip(a.fingers, b.fingers, strict=True):
        assert (x.f10_source, x.error) == (y.f10_source, y.error)
        assert _bits(float(x.f10)) == _bits(float(y.f10))
        assert _bits(x.q) == _bits(y.q) and _bits(x.qdot) == _bits(y.qdot)


def test_non_finite_contact_positions_are_refused_with_a_clear_error():
    state = parse_joint_state([joint_name(i + 1, j) for i in range(3) for j in JOINT_NAMES],
                              np.tile(Q_OK, 3).tolist(), [], [], actuator_force=None, nominal_f10=1.0)
    bad = np.zeros((3, 4, 3))
    bad[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match='finite'):
        Monitor(P, MonitorConfig()).evaluate(state, np.ones((3, 4), bool), bad)


def test_step_cases_name_the_status_branches():
    """Every step.C_* case is a distinct code 0..9 (monitor.core maps each to one status)."""
    codes = [step.C_NO_DATA, step.C_OUT_OF_RANGE, step.C_STOP_LOADED, step.C_INVALID, step.C_RELEASED,
             step.C_CLOSING_FREE, step.C_NO_CONTACT, step.C_CLOSING_ON, step.C_LOW, step.C_STABLE]
    assert sorted(codes) == list(range(10))

"""Regression by replay: the golden bags' inputs through stability_monitor give the recorded outputs."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.serialization import deserialize_message

from hand_grasp.bag.format import open_bag
from hand_grasp.testing.replay import replay
from hand_grasp.testing.ros import suite_domain
from hand_grasp_msgs.msg import GraspStability

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / 'test' / 'data'
GOLDEN = sorted(p for p in DATA.iterdir() if p.is_dir() and p.name.startswith('golden_'))
OUT = {'/grasp_stability': GraspStability, '/diagnostics': DiagnosticArray}


def levels(diag_msgs: list[DiagnosticArray]) -> list[tuple[str, bytes]]:
    """The sequence of (status name, level) changes, from each status's first level other than STALE.

    A STALE before any joint state is the monitor waiting for its input: in the replay its 1 Hz
    diagnostics can fire between the first replayed actuator_force or contact_forces and the first
    joint state (on a loaded machine), which the recording, made with the inputs already flowing, has not.
    """
    last: dict[str, bytes] = {}
    out = []
    for a in diag_msgs:
        for s in a.status:
            if s.name not in last and s.level == DiagnosticStatus.STALE:
                continue
            if last.get(s.name) != s.level:
                last[s.name] = s.level
                out.append((s.name, s.level))
    return out


def run(golden: Path, k: int, env: dict | None = None):
    """Replay on the session's k-th domain."""
    sc = yaml.safe_load((golden.parent / f'{golden.name}.yaml').read_text())
    # contact_timeout and stale_timeout count wall-clock time at reception: on a loaded machine the
    # lock-step replay can leave more than 0.5 s between a contact_forces and the next joint state,
    # and the monitor then ignores it (not so when the bag was recorded at full speed)
    timeless = {'contact_timeout': 3600.0, 'stale_timeout': 3600.0}
    res = replay(golden, nodes=[('stability_monitor', {'params_file': str(ROOT / sc['params_file']),
                                                       'params': timeless, 'env': env})],
                 inputs=sc['inputs'], outputs=OUT, step_topic='/joint_states', reply_topic='/grasp_stability',
                 domain_id=suite_domain(k), startup_timeout=600.0,
                 reply_timeout=60.0)         # bounds the wait only: every joint state is answered
    assert res.timeouts == 0
    gs = [deserialize_message(d, GraspStability) for d in res.messages['/grasp_stability']]
    dg = [deserialize_message(d, DiagnosticArray) for d in res.messages['/diagnostics']]
    return gs, dg


def recorded(golden: Path):
    bag = open_bag(golden)
    gs = [deserialize_message(m.data, GraspStability) for m in bag.messages(['/grasp_stability'])]
    dg = [deserialize_message(m.data, DiagnosticArray) for m in bag.messages(['/diagnostics'])]
    return gs, dg


def test_golden_bags_exist_and_are_small():
    assert len(GOLDEN) >= 2
    for g in GOLDEN:
        size = sum(f.stat().st_size for f in g.iterdir())
        assert size < 400_000, (g, size)



@pytest.mark.parametrize('golden', GOLDEN, ids=lambda p: p.name)
def test_golden_actuator_velocity_is_the_rate_of_its_length(golden):
    """The golden inputs are the simulator's current output: finger_<i>_actuator's velocity has the
    sign of d(d0)/dt (bags made before the sign fix of HandState.d0dot carried the opposite one)."""
    from sensor_msgs.msg import JointState
    js = [deserialize_message(m.data, JointState) for m in open_bag(golden).messages(['/joint_states'])]
    t = np.array([m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in js])
    checked = 0
    for i in (1, 2, 3):
        k = js[0].name.index(f'finger_{i}_actuator')
        x, v = np.array([m.position[k] for m in js]), np.array([m.velocity[k] for m in js])
        rate = np.diff(x) / np.diff(t)
        moving = np.abs(rate) > 1e-3                     # m/s
        # the velocity at either end of the interval (quasi-static steps) has the sign of the rate
        agree = (np.sign(v[1:]) == np.sign(rate)) | (np.sign(v[:-1]) == np.sign(rate))
        assert np.all(agree[moving]), (i, rate[moving], v[1:][moving])
        checked += moving.sum()
    assert checked >= 6

#: the grasp-level quality (grasp.wrench): numpy's SVD and trigonometry, whose last bits differ between CPUs
#: (AVX-512 or not), unlike the compiled kernels behind every finger's f, which are bitwise the same
QUALITY_FLOATS = ('epsilon', 'grasp_sigma_min')
QUALITY_VECTORS = ('net_force', 'net_moment')


def same_outputs(a: GraspStability, b: GraspStability, rtol: float = 1e-9, atol: float = 1e-12) -> bool:
    """Every field of a and b equal, the fingers' floats bitwise; the grasp-level quality to rtol/atol."""
    vec = lambda m, k: np.array([getattr(m, k).x, getattr(m, k).y, getattr(m, k).z])   # noqa: E731
    close = all(np.isclose(getattr(a, k), getattr(b, k), rtol=rtol, atol=atol) for k in QUALITY_FLOATS) and \
        all(np.allclose(vec(a, k), vec(b, k), rtol=rtol, atol=atol) for k in QUALITY_VECTORS)
    strip = [GraspStability(**{k: getattr(m, k) for k in m.get_fields_and_field_types() if k not in QUALITY_FLOATS
                               and k not in QUALITY_VECTORS}) for m in (a, b)]
    return close and strip[0] == strip[1]


def test_output_comparison_is_bitwise_but_for_the_grasp_quality():
    from geometry_msgs.msg import Vector3
    from hand_grasp_msgs.msg import FingerStability
    a = GraspStability(stable=True, grasp_sigma_min=1.2968573442610358, net_force=Vector3(x=1e-16),
                       fingers=[FingerStability(finger=1, f=[1.0, 2.0, 3.0, 4.0], margin=1.0)])
    b = GraspStability(stable=True, grasp_sigma_min=1.296857344261036, net_force=Vector3(x=3e-16),
                       fingers=[FingerStability(finger=1, f=[1.0, 2.0, 3.0, 4.0], margin=1.0)])
    assert same_outputs(a, b)
    b.fingers[0].f = [1.0, 2.0, 3.0, np.nextafter(4.0, 5.0)]
    assert not same_outputs(a, b)
    b.fingers[0].f, b.grasp_sigma_min = [1.0, 2.0, 3.0, 4.0], 1.2969
    assert not same_outputs(a, b)
    b.grasp_sigma_min, b.stable = a.grasp_sigma_min, False
    assert not same_outputs(a, b)


@pytest.mark.parametrize('golden', GOLDEN, ids=lambda p: p.name)
def test_replay_reproduces_recorded_outputs_exactly_and_twice(golden):
    want_gs, want_dg = recorded(golden)
    assert len(want_gs) > 50
    # the two replays side by side, each with its own node on its own domain (lock-step: the load of
    # the other does not change what a node sees)
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(2) as pool:
        first, second = pool.map(lambda k: run(golden, k), (1, 2))
    for got_gs, got_dg in (first, second):
        assert len(got_gs) == len(want_gs)
        for a, b in zip(got_gs, want_gs):
            assert same_outputs(a, b)
        assert levels(got_dg) == levels(want_dg)
    assert first[0] == second[0]
    verdicts = {f.stable for g in want_gs for f in g.fingers if any(f.contact_considered)}
    assert verdicts, 'no contact considered in the golden bag'
    # the monitor's f equals the model at the recorded joint state, on the contacts (closed, and where)
    # of the contact_forces replayed just before it (model.evaluate_closed)
    from hand_grasp.model import evaluate_closed, load_params
    from hand_grasp.monitor.core import Monitor, MonitorConfig
    from hand_grasp_msgs.msg import ContactForces
    from sensor_msgs.msg import JointState
    sc = yaml.safe_load((golden.parent / f'{golden.name}.yaml').read_text())
    p = load_params(ROOT / sc['params_file'])
    inputs = open_bag(golden).messages(['/joint_states', '/contact_forces'])
    last_js = max(i for i, m in enumerate(inputs) if m.topic == '/joint_states')
    cf_msg = [m for m in inputs[:last_js] if m.topic == '/contact_forces'][-1]
    j = deserialize_message(inputs[last_js].data, JointState)
    cf = deserialize_message(cf_msg.data, ContactForces)
    q = np.array(j.position[:15]).reshape(3, 5)[:, :4]
    f10 = np.array(j.effort[:15]).reshape(3, 5)[:, 4]
    closed = np.array([x.in_contact for x in cf.contacts]).reshape(3, 4)
    pts = np.array([(x.position.x, x.position.y, x.position.z) for x in cf.contacts]).reshape(3, 4, 3)
    from hand_grasp.hand import SPRING_REST_OFFSET, SPRING_STIFFNESS
    # the node's default criterion, 'hand': the springs of config/hand*.yaml (the defaults)
    mon = Monitor(p, MonitorConfig(spring_stiffness=SPRING_STIFFNESS, spring_rest_offset=SPRING_REST_OFFSET))
    k = mon.contact_locations(q, pts, closed)
    want = evaluate_closed(p, q, closed, f10, k, mon.spring_torque(q), mon.free_joints(q)).f
    np.testing.assert_allclose([f.f for f in want_gs[-1].fingers], want, rtol=1e-12, atol=1e-15)
    assert [list(f.contact_considered) for f in want_gs[-1].fingers] == closed.tolist()

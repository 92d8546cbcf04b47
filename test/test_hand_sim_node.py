"""hand_sim end to end over DDS."""
from __future__ import annotations

import math
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
import yaml
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, ListParameters, SetParameters
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from hand_grasp.description import joint_names, tree_joint_values
from hand_grasp.hand import MAX_ACTUATOR_FORCE
from hand_grasp.model import FingerParams, geometry
from hand_grasp.sim.quasistatic import HandSim
from hand_grasp.testing.ros import WAIT_TIMEOUT, Collector, NodeProcess, suite_domain
from hand_grasp_msgs.msg import ContactForces

TOPICS = {'joint_states': JointState, 'contact_forces': ContactForces, '/diagnostics': DiagnosticArray}


# s between two publications of the same command while waiting for it to act. Not every turn of the wait
# (70 a second, each bad one answered on /diagnostics): hand_sim's actuator_force subscription keeps the
# last 100 (KEEP_LAST, depth 100), so a flood of bad commands while the node did not take its messages for
# 1.4 s dropped the valid command queued before them, and the node kept the one before that (the 1 N of
# the 580d87b run; reproduced by stopping the node, 150 bad commands after a 2 N: it keeps 1 N)
REPUBLISH = 1.0


def command(c, pub, values, pred, timeout=WAIT_TIMEOUT):
    """Publish ``values`` on actuator_force and wait until ``pred()``; published again at most every
    REPUBLISH s meanwhile, never a flood."""
    last = [None]

    def ok():
        if last[0] is None or time.monotonic() - last[0] >= REPUBLISH:
            pub.publish(Float64MultiArray(data=values))
            last[0] = time.monotonic()
        return pred()
    return c.wait(ok, timeout)


def acting(c, force: float) -> bool:
    """The last contact_forces shows ``force`` N on every finger."""
    return c.count('contact_forces') > 0 and list(c.messages['contact_forces'][-1].actuator_force) == [force] * 3


@pytest.fixture(scope='module')
def sim():
    domain = suite_domain(0)
    with NodeProcess('hand_sim', domain_id=domain, params={'workpiece.type': 'cylinder', 'publish_rate': 50.0}) as proc, \
            Collector(TOPICS, domain_id=domain) as c:
        pub = c.publisher(Float64MultiArray, 'actuator_force')
        assert c.wait_for_subscribers(pub), proc.output()
        assert all(c.wait_for_publishers(t) for t in TOPICS), proc.output()
        yield proc, c, pub
        assert proc.alive(), proc.output()
    assert proc.proc.returncode == 0, proc.output()


def test_closing_on_cylinder_publishes_joint_states_and_contacts(sim):
    proc, c, pub = sim
    pub.publish(Float64MultiArray(data=[2.0]))
    assert c.wait(lambda: c.count('contact_forces') > 0 and any(x.in_contact for x in
                                                                 c.messages['contact_forces'][-1].contacts), 20), \
        proc.output()
    js = c.messages['joint_states'][-1]
    assert js.name == joint_names() and len(js.position) == len(js.velocity) == len(js.effort) == 48
    assert js.name[:5] == ['finger_1_theta1', 'finger_1_theta2', 'finger_1_theta6', 'finger_1_theta7',
                           'finger_1_actuator']
    assert js.effort[4] == 2.0 and 0.05 < js.position[4] < 0.2          # f10 (N), d0 (m)
    assert all(math.isfinite(x) for x in js.position + js.velocity + js.effort)
    cf = c.messages['contact_forces'][-1]
    assert list(cf.actuator_force) == [2.0] * 3 and len(cf.finger_status) == 3 and len(cf.contacts) == 12
    assert all(x.normal_force >= 0 for x in cf.contacts)
    assert all(x.normal_force > 0 for x in cf.contacts if x.in_contact)
    assert cf.header.frame_id == 'hand'
    assert [(x.finger, x.contact) for x in cf.contacts] == [(i, k) for i in (1, 2, 3) for k in (1, 2, 3, 4)]
    assert any(s in (ContactForces.STATUS_CONTACT, ContactForces.STATUS_STALLED) for s in cf.finger_status)


def test_the_fingers_diagnostic_says_whether_two_fingers_meet_as_hand_grasp_fingers_finds_it(sim):
    """Closed on the cylinder (2 N above) on the default 75 mm layout, no two fingers meet (on the old
    50 mm one fingers 2 and 3's spherical mechanisms crossed): 'hand_grasp: hand_sim fingers' OK, 'no two
    fingers meet', as hand_grasp.fingers finds it in the published joint state (the WARN naming the links:
    test_fingers, test_monitor_core, the same hand_grasp.fingers.interpenetration_message)."""
    from hand_grasp.fingers import finger_overlaps, link_segments
    from hand_grasp.hand import HandLayout, LINK_THICKNESS
    from hand_grasp.model import load_params
    proc, c, pub = sim

    def status():
        found = [s for a in c.messages['/diagnostics'] for s in a.status if s.name == 'hand_grasp: hand_sim fingers']
        return found[-1] if found else None
    assert c.wait(lambda: status() is not None and c.count('joint_states') > 0, 30), proc.output()[-500:]
    st = status()
    q = np.array(c.messages['joint_states'][-1].position[:15]).reshape(3, 5)[:, :4]
    assert finger_overlaps(link_segments(load_params('config/hand.yaml'), HandLayout(), q), LINK_THICKNESS) == []
    assert st.level == DiagnosticStatus.OK and st.message == 'no two fingers meet'
    assert {v.key: v.value for v in st.values} == {'overlapping_link_pairs': '0', 'deepest_overlap': '0'}


def test_the_model_status_is_on_diagnostics_ok_while_no_finger_faults(sim):
    """'hand_grasp: hand_sim model' (sim.quasistatic.fault_text) is published with the other statuses: OK on
    the cylinder at 2 N (every configuration valid, every force within its bound)."""
    proc, c, pub = sim

    def status():
        found = [s for a in c.messages['/diagnostics'] for s in a.status if s.name == 'hand_grasp: hand_sim model']
        return found[-1] if found else None
    assert c.wait(lambda: status() is not None, 30), proc.output()[-500:]
    st = status()
    assert st.level == DiagnosticStatus.OK and st.message == 'every finger valid, contact forces within their bounds'
    assert [(v.key, v.value) for v in st.values] == [('fault_fingers', '')]
    assert all(s != ContactForces.STATUS_FAULT for m in c.messages['contact_forces'] for s in m.finger_status)


def test_a_faulted_finger_is_an_error_naming_it_and_its_reason_on_diagnostics():
    """HandSimNode.model_status / note_faults on a state with finger 2 singular (the core's HandSim; over DDS
    no workpiece hand_sim accepts reaches one): ERROR naming the finger and the reason, fault_fingers '2';
    an error log line when it starts, an info line when it clears, /diagnostics at once each time."""
    from types import SimpleNamespace
    from hand_grasp.nodes.hand_sim import HandSimNode
    from monitor_cases import cases
    p, _, _, q_sing = cases()
    core = HandSim(p)
    core.set_configuration(np.stack([core.q_rest, q_sing, core.q_rest]))
    lines, sent = [], []
    node = SimpleNamespace(faults=[], model_diag_name='hand_grasp: hand_sim model', v={'hardware_id': 'hand_sim'},
                           get_logger=lambda: SimpleNamespace(error=lambda m: lines.append(('error', m)),
                                                              info=lambda m: lines.append(('info', m))),
                           publish_diagnostics=lambda: sent.append(1))
    HandSimNode.note_faults(node, core.state)
    st = HandSimNode.model_status(node)
    assert st.level == DiagnosticStatus.ERROR and st.message.startswith('finger 2: singular configuration (singular_t)')
    assert [(v.key, v.value) for v in st.values] == [('fault_fingers', '2')]
    assert lines == [('error', 'hand_sim: ' + st.message)] and sent == [1]
    HandSimNode.note_faults(node, core.state)                   # the same fault again: no new line
    assert len(lines) == 1 and sent == [1]
    core.set_configuration(np.tile(core.q_rest, (3, 1)))
    HandSimNode.note_faults(node, core.state)
    assert lines[-1][0] == 'info' and 'cleared' in lines[-1][1] and sent == [1, 1]
    assert HandSimNode.model_status(node).level == DiagnosticStatus.OK


def test_joint_states_carry_every_joint_of_the_robot_description(sim):
    """The passive joints after the 15 (hand_grasp.description), at the values of the published q, and
    the URDF's forward kinematics (yourdfpy) with the published values puts O3, O4 (the spherical
    loop's cut), O7 and P8 (Loop 2's cut) where the model puts them for that q -- over DDS, once."""
    import io

    import yourdfpy

    from hand_grasp.description.urdf import hand_urdf
    from hand_grasp.hand import HandLayout
    proc, c, pub = sim
    p, hand = FingerParams(), HandLayout()
    n = c.count('joint_states')
    pub.publish(Float64MultiArray(data=[1.0]))
    assert c.wait(lambda: c.count('joint_states') > n + 2, 20), proc.output()
    js = c.messages['joint_states'][-1]
    assert js.name == joint_names() and all(e == 0.0 for e in js.effort[15:])
    q = np.array(js.position[:15]).reshape(3, 5)[:, :4]
    np.testing.assert_allclose(np.array(js.position[15:]).reshape(3, -1), tree_joint_values(p, hand, q)[:, 5:],
                               rtol=0, atol=1e-12)
    robot = yourdfpy.URDF.load(io.StringIO(hand_urdf(p, hand)), load_meshes=False)
    robot.update_cfg(dict(zip(js.name, js.position)))
    g = geometry(p, q)
    for i in range(3):
        G, R = hand.base(i + 1, p)
        for k, point in enumerate(('O3', 'O4', 'O7', 'P8')):
            frame = robot.get_transform(f'finger_{i + 1}_{point}', 'hand')
            np.testing.assert_allclose(frame[:3, 3], G + R @ getattr(g, point).value()[i], rtol=0, atol=1e-9)


def test_each_contact_position_is_on_its_own_link(sim):
    """contact_forces' contact k of finger i lies on link k (O2O3, O5O4, intermediate, distal) of
    finger i at the joint_states of the same stamp: along the link within [0, L_k] and on its face,
    half of sim.link_thickness (4 mm) in front of the link line (docs/sim.md), for the open and
    closed contacts alike. Catches positions published under another contact's number."""
    from hand_grasp.model import kernel
    from hand_grasp.model.links import links_from_points
    from hand_grasp.monitor.core import Monitor, MonitorConfig
    proc, c, pub = sim
    pub.publish(Float64MultiArray(data=[2.0]))
    # until its 2 N acts (the test before commanded 1 N; the next one expects 2 N kept)
    assert c.wait(lambda: c.count('contact_forces') > 0 and list(c.messages['contact_forces'][-1].actuator_force)
                  == [2.0] * 3 and any(x.in_contact for x in c.messages['contact_forces'][-1].contacts), 20), \
        proc.output()
    stamp = lambda m: (m.header.stamp.sec, m.header.stamp.nanosec)      # noqa: E731
    for cf in reversed(c.messages['contact_forces']):
        js = [m for m in c.messages['joint_states'] if stamp(m) == stamp(cf)]
        if js:
            break
    assert js, 'no joint_states with the stamp of a contact_forces message'
    js = js[-1]
    q = np.array(js.position[:15]).reshape(3, 5)[:, :4]
    p = FingerParams()
    mon = Monitor(p, MonitorConfig())
    links = links_from_points(p, kernel.run(mon._block, q, full=True)[0])
    pos = np.array([[x.position.x, x.position.y, x.position.z] for x in cf.contacts]).reshape(3, 4, 3)
    local = np.einsum('fji,fkj->fki', mon.R, pos - mon.G[:, None])          # finger frames
    rel = local - links.base[..., 0]
    along = np.einsum('fki,fki->fk', rel, links.dir[..., 0])
    off = np.linalg.norm(rel - along[..., None] * links.dir[..., 0], axis=-1)
    assert np.all(along >= -1e-9) and np.all(along <= links.length + 1e-9), along
    np.testing.assert_allclose(off, 0.004, atol=1e-6)

@pytest.mark.parametrize('bad,words', [([float('nan')], 'non-finite'), ([-1.0], '>= 0 N'), ([1.0, 2.0], '1 or 3 values'),
                                       ([float('inf'), 1.0, 1.0], 'non-finite'), ([1e9], 'max_actuator_force'),
                                       ([1.0, MAX_ACTUATOR_FORCE + 0.5, 1.0], 'max_actuator_force')])
def test_bad_commands_rejected_last_valid_kept(sim, bad, words):
    proc, c, pub = sim
    # the last valid command: 2 N, acting before the bad one is sent (whatever the test before left)
    assert command(c, pub, [2.0], lambda: acting(c, 2.0)), proc.output()[-2000:]
    start = c.count('/diagnostics')

    def warned():
        return any(s.name == 'hand_grasp: hand_sim command' and s.level == DiagnosticStatus.WARN and words in s.message
                   for a in c.messages['/diagnostics'][start:] for s in a.status)
    assert command(c, pub, bad, warned), proc.output()
    n = c.count('contact_forces')
    assert c.wait(lambda: c.count('contact_forces') > n + 2), proc.output()[-2000:]
    assert acting(c, 2.0), ([list(m.actuator_force) for m in c.messages['contact_forces'][n - 3:]],
                            proc.output()[-2000:])
    assert proc.alive(), proc.output()[-2000:]
    assert 'keeping' in proc.output(), proc.output()[-2000:]


def test_invalid_parameter_refused_valid_one_applied(sim):
    proc, c, pub = sim

    def set_param(name, value):
        v = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value)
        return c.call(SetParameters, '/hand_sim/set_parameters',
                      SetParameters.Request(parameters=[ParameterMsg(name=name, value=v)])).results[0]
    r = set_param('workpiece.type', 'cone')
    assert not r.successful and 'workpiece.type' in r.reason
    r = set_param('workpiece.type', 'sphere')
    assert r.successful
    assert 'workpiece now sphere' in (c.wait(lambda: 'workpiece now sphere' in proc.output(), 30) and proc.output())
    # a sphere through the palm (the chattering case): refused, the reason names the parameter
    pose = ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=[0.0] * 6)
    r = c.call(SetParameters, '/hand_sim/set_parameters',
               SetParameters.Request(parameters=[ParameterMsg(name='workpiece.pose', value=pose)])).results[0]
    assert not r.successful and "'workpiece.pose'" in r.reason and 'intersects the palm' in r.reason, r.reason


def _value(v: ParameterValue):
    """A ParameterValue as the Python value `ros2 param dump` writes."""
    return {ParameterType.PARAMETER_BOOL: lambda: v.bool_value, ParameterType.PARAMETER_INTEGER: lambda: v.integer_value,
            ParameterType.PARAMETER_DOUBLE: lambda: v.double_value, ParameterType.PARAMETER_STRING: lambda: v.string_value,
            ParameterType.PARAMETER_DOUBLE_ARRAY: lambda: list(v.double_array_value)}[v.type]()


def _set(c, **values):
    """One atomic-per-parameter SetParameters call (as `ros2 param set`); the results."""
    def msg(name, x):
        if isinstance(x, str):
            return ParameterMsg(name=name, value=ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=x))
        return ParameterMsg(name=name, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY,
                                                            double_array_value=x))
    req = SetParameters.Request(parameters=[msg(k.replace('__', '.'), v) for k, v in values.items()])
    return c.call(SetParameters, '/hand_sim/set_parameters', req).results


def _dump(c) -> dict:
    """What `ros2 param dump /hand_sim` writes: every parameter, nested by its dots."""
    names = c.call(ListParameters, '/hand_sim/list_parameters', ListParameters.Request()).result.names
    values = c.call(GetParameters, '/hand_sim/get_parameters', GetParameters.Request(names=names)).values
    out: dict = {}
    for name, v in zip(names, values):
        *path, last = name.split('.')
        d = out
        for part in path:
            d = d.setdefault(part, {})
        d[last] = _value(v)
    return {'/hand_sim': {'ros__parameters': out}}


def test_new_workpiece_type_resets_its_size_and_a_dump_loads_back(sim, tmp_path):
    proc, c, pub = sim
    assert all(r.successful for r in _set(c, workpiece__type='sphere'))
    assert all(r.successful for r in _set(c, workpiece__size=[0.02]))
    assert all(r.successful for r in _set(c, workpiece__type='box'))      # size now the box's default
    dump = _dump(c)
    wp = dump['/hand_sim']['ros__parameters']['workpiece']
    assert wp['type'] == 'box' and wp['size'] == [0.0] and wp['pose'] == [0.0], wp
    f = tmp_path / 'dump.yaml'
    f.write_text(yaml.safe_dump(dump))
    domain = suite_domain(3)
    with NodeProcess('hand_sim', domain_id=domain, params_file=str(f)) as again:
        end = time.monotonic() + 60
        while 'hand_sim: workpiece' not in again.output() and again.alive() and time.monotonic() < end:
            c.spin(0.1)         # not sleep: the fixture's collector must keep taking the sim's messages
        assert again.alive() and 'hand_sim: workpiece box [0.05, 0.05, 0.05]' in again.output(), again.output()
    # a size given with the type in the same call is kept; a size for 'none' is refused, saying why
    assert all(r.successful for r in _set(c, workpiece__type='sphere', workpiece__size=[0.025]))
    wp = _dump(c)['/hand_sim']['ros__parameters']['workpiece']
    assert wp['type'] == 'sphere' and wp['size'] == [0.025]
    assert all(r.successful for r in _set(c, workpiece__type='none'))
    r = _set(c, workpiece__size=[0.03])[0]
    assert not r.successful and "workpiece.type is 'none'" in r.reason, r.reason
    assert all(r.successful for r in _set(c, workpiece__type='cylinder'))


def test_reset_opens_the_hand(sim):
    proc, c, pub = sim
    res = c.call(Trigger, '/hand_sim/reset', Trigger.Request())
    assert res.success
    rest = HandSim(FingerParams()).q_rest                            # the node runs the Table
    n = c.count('joint_states')
    # the reply and the joint states travel on different writers: a few published before the reset can
    # still arrive after the reply, so the open hand must come within the next few, and stay
    assert c.wait(lambda: c.count('joint_states') > n + 8)
    after = c.messages['joint_states'][n:n + 8]
    is_open = [bool(np.all(np.abs(np.array(js.position[0:4]) - rest) <= 0.05)) for js in after]
    assert any(is_open), [list(js.position[0:4]) for js in after]
    first = is_open.index(True)
    assert all(is_open[first:]), is_open
    assert all(js.effort[4] == 0.0 for js in after[first:])


def test_simulated_time_follows_the_clock():
    """70 Hz simulation, 50 Hz timer: 1.4 steps per tick, a fraction that must be carried, not dropped.

    On simulated time (use_sim_time, /clock from the test, 20 ms a step, each step taken only once
    the node has published the joint state of its tick) the node's clock is the test's, whatever the
    load: over 3 s of clock, sim_time + skipped_time follows it within two ticks and two steps.
    """
    from rosgraph_msgs.msg import Clock
    domain = suite_domain(2)    # not the module's hand_sim (0), nor the integration test's (1)
    with NodeProcess('hand_sim', domain_id=domain, params={'sim_rate': 70.0, 'publish_rate': 50.0,
                                                          'use_sim_time': True}) as proc, \
            Collector({'/diagnostics': DiagnosticArray, 'joint_states': JointState}, domain_id=domain) as c:
        clock = c.publisher(Clock, '/clock')
        assert c.wait_for_subscribers(clock), proc.output()
        assert c.wait_for_publishers('joint_states'), proc.output()

        def readings():
            return [(a.header.stamp.sec + a.header.stamp.nanosec * 1e-9,
                     {kv.key: float(kv.value) for kv in s.values if kv.key in ('sim_time', 'skipped_time')})
                    for a in c.messages['/diagnostics'] for s in a.status if s.name == 'hand_grasp: hand_sim command']

        def stamp_ns(m) -> int:
            return m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
        for k in range(1, 201):                      # 20 ms ... 4 s of clock
            t = k * 20_000_000
            msg = Clock()
            msg.clock.sec, msg.clock.nanosec = divmod(t, 1_000_000_000)
            assert c.wait(lambda: (clock.publish(msg) or True) and bool(c.messages['joint_states']) and
                          stamp_ns(c.messages['joint_states'][-1]) >= t, 30), (k, proc.output())
        assert c.wait(lambda: len(readings()) >= 4, 30), proc.output()
        log = proc.output()
    (t1, v1), (t2, v2) = readings()[0], readings()[-1]
    assert t2 - t1 >= 2.5, readings()
    simulated = v2['sim_time'] - v1['sim_time'] + v2['skipped_time'] - v1['skipped_time']
    assert abs(simulated - (t2 - t1)) <= 2 * (1 / 50 + 1 / 70) + 0.002, (readings(), log)


def test_publications_keep_to_publish_rate_under_a_command_flood():
    """Every command acts on the simulation at once, but joint_states and contact_forces stay within
    publish_rate (they were published on every command)."""
    domain = suite_domain(3)
    rate = 5.0
    # a light simulation (100 Hz): on a loaded machine one at 1 kHz falls behind its clock, and each
    # queued command then costs a catch-up of up to 0.5 s of simulated time
    with NodeProcess('hand_sim', domain_id=domain, params={'publish_rate': rate, 'sim_rate': 100.0,
                                                           'workpiece.type': 'cylinder'}) \
            as proc, Collector({'joint_states': JointState, 'contact_forces': ContactForces}, domain_id=domain) as c:
        pub = c.publisher(Float64MultiArray, 'actuator_force')
        assert c.wait_for_subscribers(pub) and c.wait_for_publishers('joint_states'), proc.output()
        assert c.wait(lambda: c.count('joint_states') > 2), proc.output()
        start = {t: c.count(t) for t in c.messages}
        forces = [1.0 + 0.1 * (i % 10) for i in range(300)]
        for f in forces:                       # up to 100 commands per second, 20 times publish_rate
            pub.publish(Float64MultiArray(data=[f]))
            c.spin(0.01)
        # the node takes the queued commands in order: the last one acts (a publication shows it)
        assert c.wait(lambda: c.messages['joint_states'][-1].effort[4] == forces[-1], 60), proc.output()
        for topic in ('joint_states', 'contact_forces'):
            msgs = c.messages[topic][start[topic]:]
            t = [m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in msgs]
            assert len(msgs) - 1 <= rate * (t[-1] - t[0]) + 2, (topic, len(msgs), t[-1] - t[0])
        assert proc.alive()


def test_the_mujoco_engine_publishes_the_same_topics_and_fields():
    """engine:=mujoco, a free cylinder: the topics, joint names, message fields and the diagnostic of the
    quasi-static engine, MuJoCo's contact forces on the links, and the contacts the message has no place
    for on /diagnostics."""
    domain = suite_domain(2)    # not the module's hand_sim (0); the other tests on 2 have ended
    with NodeProcess('hand_sim', domain_id=domain, params={
            'engine': 'mujoco', 'workpiece.type': 'cylinder', 'workpiece.free': True, 'workpiece.mass': 0.05,
            'publish_rate': 50.0, 'marker_rate': 0.0}) as proc, Collector(TOPICS, domain_id=domain) as c:
        pub = c.publisher(Float64MultiArray, 'actuator_force')
        assert c.wait_for_subscribers(pub), proc.output()
        assert all(c.wait_for_publishers(t) for t in TOPICS), proc.output()
        assert c.wait(lambda: '1000 Hz simulation (mujoco)' in proc.output(), 30), proc.output()

        def closed():
            cf = c.messages['contact_forces']
            return bool(cf) and cf[-1].actuator_force[0] == 5.0 and sum(x.in_contact for x in cf[-1].contacts) >= 4
        assert command(c, pub, [5.0], closed, 60), proc.output()
        js = c.messages['joint_states'][-1]
        names = [f'finger_{i}_{j}' for i in (1, 2, 3) for j in ('theta1', 'theta2', 'theta6', 'theta7', 'actuator')]
        assert js.name[:15] == names and js.name == joint_names()
        assert len(js.position) == len(js.velocity) == len(js.effort) == 48
        assert [js.effort[k] for k in (4, 9, 14)] == [5.0] * 3 and 0.05 < js.position[4] < 0.2
        assert all(math.isfinite(x) for x in js.position + js.velocity + js.effort)
        rest = HandSim(FingerParams()).q_rest                        # closed: the fingers left the open posture
        assert np.max(np.abs(np.array(js.position[0:4]) - rest)) > 0.05
        cf = c.messages['contact_forces'][-1]
        assert len(cf.finger_status) == 3 and len(cf.contacts) == 12 and cf.header.frame_id == 'hand'
        assert [(x.finger, x.contact) for x in cf.contacts] == [(i, k) for i in (1, 2, 3) for k in (1, 2, 3, 4)]
        assert all(x.normal_force > 0 for x in cf.contacts if x.in_contact)
        assert all(x.normal_force == 0 for x in cf.contacts if not x.in_contact)
        assert all(abs(math.hypot(x.normal.x, x.normal.y, x.normal.z) - 1) < 1e-9 for x in cf.contacts)

        def diag():
            return [s for a in c.messages['/diagnostics'] for s in a.status if s.name == 'hand_grasp: hand_sim command']
        assert c.wait(lambda: any(float(_kv(s)['sim_time']) > 0.1 for s in diag()), 30), proc.output()
        kv = _kv(diag()[-1])
        assert kv['engine'] == 'mujoco' and {'finger_finger_contacts', 'finger_palm_contacts',
                                             'workpiece_palm_contacts', 'workpiece_position'} <= set(kv), kv
        # the hand turned palm down at run time, the fingers opened: the free cylinder falls out of the hand
        r = _set(c, hand__gravity=[0.0, 9.81])[0]
        assert not r.successful and 'hand.gravity' in r.reason, r.reason
        assert all(r.successful for r in _set(c, hand__gravity=[0.0, 0.0, 9.81]))
        pub.publish(Float64MultiArray(data=[0.0]))
        assert c.wait(lambda: float(_kv(diag()[-1])['workpiece_position'].split()[2]) > 0.2, 30), _kv(diag()[-1])
        assert proc.alive(), proc.output()


def _kv(status) -> dict[str, str]:
    return {v.key: v.value for v in status.values}

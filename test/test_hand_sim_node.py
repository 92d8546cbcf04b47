"""hand_sim end to end over DDS, and hand_sim + stability_monitor together."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from rclpy.serialization import deserialize_message
from std_srvs.srv import Trigger

from hand_grasp.model import FingerParams, evaluate, evaluate_at, load_params
from hand_grasp.monitor.core import Monitor, MonitorConfig
from hand_grasp.sim.quasistatic import HandSim
from hand_grasp.testing.ros import Collector, NodeProcess
from hand_grasp_msgs.msg import ContactForces, FingerStability, GraspStability

from monitor_cases import STABLE_PARAMS

TOPICS = {'joint_states': JointState, 'contact_forces': ContactForces, '/diagnostics': DiagnosticArray}


def call(c: Collector, srv_type, name: str, request, timeout=10.0):
    cli = c.node.create_client(srv_type, name)
    assert c.wait(cli.service_is_ready, timeout), f'{name} not available'
    fut = cli.call_async(request)
    assert c.wait(fut.done, timeout)
    return fut.result()


def command(c, pub, values, pred, timeout=15.0):
    def ok():
        pub.publish(Float64MultiArray(data=values))
        return pred()
    return c.wait(ok, timeout)


@pytest.fixture(scope='module')
def sim():
    domain = int(os.environ['ROS_DOMAIN_ID'])
    with NodeProcess('hand_sim', domain_id=domain, params={'workpiece.type': 'cylinder', 'publish_rate': 50.0}) as proc, \
            Collector(TOPICS, domain_id=domain) as c:
        pub = c.publisher(Float64MultiArray, 'actuator_force')
        assert c.wait_for_subscribers(pub), proc.output()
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
    assert len(js.name) == 15 and len(js.position) == len(js.velocity) == len(js.effort) == 15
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


@pytest.mark.parametrize('bad,words', [([float('nan')], 'non-finite'), ([-1.0], '>= 0 N'), ([1.0, 2.0], '1 or 3 values'),
                                       ([float('inf'), 1.0, 1.0], 'non-finite')])
def test_bad_commands_rejected_last_valid_kept(sim, bad, words):
    proc, c, pub = sim
    start = c.count('/diagnostics')

    def warned():
        return any(s.name == 'hand_grasp: hand_sim command' and s.level == DiagnosticStatus.WARN and words in s.message
                   for a in c.messages['/diagnostics'][start:] for s in a.status)
    assert command(c, pub, bad, warned), proc.output()
    n = c.count('contact_forces')
    assert c.wait(lambda: c.count('contact_forces') > n + 2)
    assert list(c.messages['contact_forces'][-1].actuator_force) == [2.0] * 3
    assert proc.alive()
    assert 'keeping' in proc.output()


def test_invalid_parameter_refused_valid_one_applied(sim):
    proc, c, pub = sim

    def set_param(name, value):
        v = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value)
        return call(c, SetParameters, '/hand_sim/set_parameters',
                    SetParameters.Request(parameters=[ParameterMsg(name=name, value=v)])).results[0]
    r = set_param('workpiece.type', 'cone')
    assert not r.successful and 'workpiece.type' in r.reason
    r = set_param('workpiece.type', 'sphere')
    assert r.successful
    assert 'workpiece now sphere' in (c.wait(lambda: 'workpiece now sphere' in proc.output(), 5) and proc.output())


def test_reset_opens_the_hand(sim):
    proc, c, pub = sim
    res = call(c, Trigger, '/hand_sim/reset', Trigger.Request())
    assert res.success
    rest = HandSim(FingerParams()).q_rest                            # the node runs the Table
    n = c.count('joint_states')
    assert c.wait(lambda: c.count('joint_states') > n)
    js = c.messages['joint_states'][n]
    np.testing.assert_allclose(js.position[0:4], rest, atol=0.05)   # at most a few steps after the reset
    assert js.effort[4] == 0.0


def test_with_stability_monitor_the_monitor_follows_the_model():
    """hand_sim and stability_monitor with the stable design: every reply is the model's criterion."""
    domain = int(os.environ['ROS_DOMAIN_ID']) + 1
    p = load_params(STABLE_PARAMS)
    with NodeProcess('hand_sim', domain_id=domain, params_file=str(STABLE_PARAMS),
                     params={'workpiece.type': 'cylinder', 'publish_rate': 50.0}) as sim_proc, \
            NodeProcess('stability_monitor', domain_id=domain, params_file=str(STABLE_PARAMS)) as mon_proc, \
            Collector({**TOPICS, 'grasp_stability': GraspStability}, domain_id=domain, raw=True,
                      name='hand_grasp_test_integration') as c:
        # raw: the collector only stores bytes while the nodes run, so it keeps up with them
        pub = c.publisher(Float64MultiArray, 'actuator_force')
        assert c.wait_for_subscribers(pub), sim_proc.output()
        assert c.wait(lambda: c.count('grasp_stability') > 5, 20), mon_proc.output()
        command(c, pub, [2.0], lambda: c.count('grasp_stability') > 150, 30)
        msgs = {t: [deserialize_message(d, TOPICS.get(t, GraspStability)) for d in c.messages[t]]
                for t in ('joint_states', 'contact_forces', 'grasp_stability')}
        by_stamp = {(m.header.stamp.sec, m.header.stamp.nanosec): m for m in msgs['joint_states']}
        cfs = sorted(msgs['contact_forces'], key=lambda m: (m.header.stamp.sec, m.header.stamp.nanosec))
        mon = Monitor(p, MonitorConfig())
        checked = 0
        kinds = set()
        for g in msgs['grasp_stability']:
            stamp = (g.header.stamp.sec, g.header.stamp.nanosec)
            js = by_stamp.get(stamp)
            if js is None:
                continue
            q = np.array(js.position).reshape(3, 5)[:, :4]
            f10 = np.array(js.effort).reshape(3, 5)[:, 4]
            # the monitor used one of the last contact_forces (they race with the joint states),
            # or none yet (all four contacts at their nominal locations)
            cands = [x for x in cfs if (x.header.stamp.sec, x.header.stamp.nanosec) <= stamp][-4:]
            expected = [(np.ones((3, 4), bool), evaluate(p, q, f10))]
            for cf in cands:
                closed = np.array([x.in_contact for x in cf.contacts]).reshape(3, 4)
                pts = np.array([(x.position.x, x.position.y, x.position.z) for x in cf.contacts]).reshape(3, 4, 3)
                expected.append((closed, evaluate_at(p, q, mon.contact_locations(q, pts, closed), f10)))
            got = np.array([fs.f for fs in g.fingers])
            cons_got = np.array([fs.contact_considered for fs in g.fingers])
            match = [crit for closed, crit in expected if np.array_equal(closed, cons_got)
                     and np.allclose(got, crit.f, rtol=1e-9, atol=1e-12)]
            assert match, (stamp, got, [e[1].f for e in expected])
            crit = match[0]
            for i, fs in enumerate(g.fingers):
                cons = np.array(fs.contact_considered)
                if cons.any():
                    model_stable = bool(np.all(crit.f[i][cons] >= 0))
                    assert fs.stable == model_stable
                    if not model_stable:           # WARN in the reply to the very same joint state
                        assert fs.status == FingerStability.EJECTION_RISK
                    kinds.add(model_stable)
            checked += 1
        assert checked > 100, (checked, len(msgs['grasp_stability']), len(msgs['joint_states']))
        assert kinds == {True, False}, kinds          # both verdicts occur during the closing
        print(f'checked {checked} replies; model verdicts seen: {sorted(kinds)}')

"""hand_sim and stability_monitor together: every reply of the monitor is the model's criterion.

In a module of its own, so that no other node of the suite runs meanwhile.
"""
from __future__ import annotations

import os

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from hand_grasp.model import evaluate, evaluate_at, load_params
from hand_grasp.monitor.core import Monitor, MonitorConfig
from hand_grasp.testing.ros import Collector, NodeProcess
from hand_grasp_msgs.msg import ContactForces, FingerStability, GraspStability

from monitor_cases import STABLE_PARAMS

TOPICS = {'joint_states': JointState, 'contact_forces': ContactForces, '/diagnostics': DiagnosticArray}


def command(c, pub, values, pred, timeout=15.0):
    def ok():
        pub.publish(Float64MultiArray(data=values))
        return pred()
    return c.wait(ok, timeout)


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
        # both flows established (discovery of every endpoint can take a few seconds) before counting
        assert c.wait(lambda: c.count('grasp_stability') > 5 and c.count('joint_states') > 5 and
                      c.count('contact_forces') > 5, 20), mon_proc.output()
        for v in c.messages.values():
            v.clear()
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
        assert checked > 100, (checked, len(msgs['grasp_stability']), len(msgs['joint_states']),
                               c.node.count_publishers('/joint_states'), sim_proc.output()[-400:])
        assert kinds == {True, False}, kinds          # both verdicts occur during the closing
        print(f'checked {checked} replies; model verdicts seen: {sorted(kinds)}')

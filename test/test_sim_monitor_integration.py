"""hand_sim and stability_monitor together: every reply of the monitor is the model's criterion.

In a module of its own, so that no other node of the suite runs meanwhile.
"""
from __future__ import annotations

import bisect

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from hand_grasp.model import evaluate, evaluate_closed, load_params
from hand_grasp.monitor.core import Monitor, MonitorConfig
from hand_grasp.testing.ros import WAIT_TIMEOUT, Collector, NodeProcess, suite_domain
from hand_grasp_msgs.msg import ContactForces, FingerStability, GraspStability

from monitor_cases import STABLE_PARAMS

TOPICS = {'joint_states': JointState, 'contact_forces': ContactForces, '/diagnostics': DiagnosticArray}


def command(c, pub, values, pred, timeout=WAIT_TIMEOUT):
    def ok():
        pub.publish(Float64MultiArray(data=values))
        return pred()
    return c.wait(ok, timeout)


def test_with_stability_monitor_the_monitor_follows_the_model():
    """hand_sim and stability_monitor with the stable design: every reply is the model's criterion (the
    paper's, criterion:=paper: no springs; test_sim_monitor_dds checks the default, the hand's)."""
    domain = suite_domain(1)
    p = load_params(STABLE_PARAMS)
    with NodeProcess('hand_sim', domain_id=domain, params_file=str(STABLE_PARAMS),
                     params={'workpiece.type': 'cylinder', 'publish_rate': 50.0}) as sim_proc, \
            NodeProcess('stability_monitor', domain_id=domain, params_file=str(STABLE_PARAMS),
                        params={'criterion': 'paper'}) as mon_proc, \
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
        # the bound only limits the wait: a loaded machine (hand_sim behind its clock) answers more slowly
        assert command(c, pub, [2.0], lambda: c.count('grasp_stability') > 150, 300), c.count('grasp_stability')
        msgs = {t: [deserialize_message(d, TOPICS.get(t, GraspStability)) for d in c.messages[t]]
                for t in ('joint_states', 'contact_forces', 'grasp_stability')}
        by_stamp = {(m.header.stamp.sec, m.header.stamp.nanosec): m for m in msgs['joint_states']}
        cfs = sorted(msgs['contact_forces'], key=lambda m: (m.header.stamp.sec, m.header.stamp.nanosec))
        cf_t = [m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in cfs]
        mon = Monitor(p, MonitorConfig())
        checked = 0
        kinds = set()
        for g in msgs['grasp_stability']:
            stamp = (g.header.stamp.sec, g.header.stamp.nanosec)
            js = by_stamp.get(stamp)
            if js is None:
                continue
            q = np.array(js.position[:15]).reshape(3, 5)[:, :4]
            f10 = np.array(js.effort[:15]).reshape(3, 5)[:, 4]
            got = np.array([fs.f for fs in g.fingers])
            cons_got = np.array([fs.contact_considered for fs in g.fingers])

            def matches(closed, crit):
                return np.array_equal(closed, cons_got) and np.allclose(got, crit.f, rtol=1e-9, atol=1e-12)
            # the monitor used none (all four contacts at their nominal locations), or a contact_forces
            # published no later than the joint state: the latest it had received within contact_timeout
            # of the joint state's reception. Reception times are not seen here, and under load they drift
            # from the stamps by more than contact_timeout (seen: one stamped 0.505 s before, received
            # within 0.5 s), so every earlier one is a candidate, the newest first
            crit = evaluate(p, q, f10)
            if not matches(np.ones((3, 4), bool), crit):
                t = stamp[0] + stamp[1] * 1e-9
                lo, hi = 0, bisect.bisect_right(cf_t, t)
                for cf in reversed(cfs[lo:hi]):          # the newest first: usually the one
                    closed = np.array([x.in_contact for x in cf.contacts]).reshape(3, 4)
                    pts = np.array([(x.position.x, x.position.y, x.position.z) for x in cf.contacts]).reshape(3, 4, 3)
                    crit = evaluate_closed(p, q, closed, f10, mon.contact_locations(q, pts, closed), None,
                                           mon.free_joints(q))
                    if matches(closed, crit):
                        break
                else:
                    if hi <= 2:
                        # among the first replies collected: the monitor may have judged on a
                        # contact_forces received before the collection began, which is not here
                        continue
                    raise AssertionError((stamp, got, cons_got, hi - lo, cf_t[max(hi - 4, 0):hi]))
            for i, fs in enumerate(g.fingers):
                cons = np.array(fs.contact_considered)
                kinds.add(fs.status)
                # a finger still moving with a contact open is CLOSING, judged once at rest; one loading
                # a stop is UNDEFINED (f not determined)
                if cons.any() and fs.status not in (FingerStability.CLOSING, FingerStability.UNDEFINED):
                    model_stable = bool(np.all(crit.f[i][cons] >= 0))
                    assert fs.stable == model_stable
                    if not model_stable:           # WARN in the reply to the very same joint state
                        assert fs.status == FingerStability.EJECTION_RISK
            checked += 1
        assert checked > 100, (checked, len(msgs['grasp_stability']), len(msgs['joint_states']),
                               c.node.count_publishers('/joint_states'), sim_proc.output()[-400:])
        # the closing is seen, then the grasp judged at rest
        assert FingerStability.CLOSING in kinds and kinds & {FingerStability.OK, FingerStability.EJECTION_RISK}, kinds
        print(f'checked {checked} replies; statuses seen: {sorted(kinds)}')

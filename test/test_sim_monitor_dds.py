"""One hand, one verdict over DDS (issue 19): hand_sim and stability_monitor started as the launch file
starts them (both with its default parameter file, config/hand.yaml, nothing else), on every scenario
of config/scenarios (its workpiece set on hand_sim at run time) at 1, 3 and 5 N: at rest, the
monitor's forces are the simulator's within 1e-6 N and each finger's verdict is what the simulator's
forces say. One process of each for all cases, the hand reset between them."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from rcl_interfaces.msg import Parameter as ParameterMsg, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from hand_grasp.scenario import load_scenario
from hand_grasp.testing.ros import Collector, NodeProcess, suite_domain, workpiece_request
from hand_grasp_msgs.msg import ContactForces, FingerStability, GraspStability

ROOT = Path(__file__).resolve().parents[1]
LAUNCH_PARAMS = ROOT / 'config' / 'hand.yaml'            # the launch file's params_file default
SCENARIOS = sorted((ROOT / 'config' / 'scenarios').glob('*.yaml'))
FORCES = (1.0, 3.0, 5.0)
TOL = 1e-6                 # N
REST = 1e-7                # rad/s: the published joint speeds below which the hand is taken at rest
JUDGED = (FingerStability.OK, FingerStability.EJECTION_RISK)
#: (scenario, f10) -> the fingers the monitor finds singular (cond(J_c) above COND_MAX) where the simulator
#: holds the part, as test_sim_monitor_agree's core comparison finds them: none on the 75 mm layout
SINGULAR: dict[tuple[str, float], set[int]] = {}


def stamp(m) -> tuple[int, int]:
    return m.header.stamp.sec, m.header.stamp.nanosec


def resting_reply(c, f10: float) -> tuple | None:
    """(joint state, contact_forces, grasp_stability) of the newest joint state at rest under f10 N (its
    actuator efforts) with a contact closed that the monitor answered, with the contact_forces of the
    same stamp; None while there is none."""
    gs = {stamp(m): m for m in c.messages['grasp_stability'][-20:]}
    cf = {stamp(m): m for m in c.messages['contact_forces'][-20:]}
    for js in reversed(c.messages['joint_states'][-20:]):
        efforts = [e for n, e in zip(js.name, js.effort) if n.endswith('_actuator')]
        if (len(js.velocity) and np.abs(js.velocity).max() < REST and efforts == [f10] * 3 and stamp(js) in gs
                and stamp(js) in cf and any(x.in_contact for x in cf[stamp(js)].contacts)):
            return js, cf[stamp(js)], gs[stamp(js)]
    return None


def check(js, cf, g, singular: set) -> list[str]:
    """The disagreements of one reply with the simulator's state ([] when none)."""
    out = []
    closed = np.array([x.in_contact for x in cf.contacts]).reshape(3, 4)
    force = np.array([x.normal_force for x in cf.contacts]).reshape(3, 4)
    for i, fs in enumerate(g.fingers):
        if list(fs.contact_considered) != closed[i].tolist():
            out.append(f'finger {i + 1}: considered {list(fs.contact_considered)}, closed {closed[i].tolist()}')
        elif (fs.status == FingerStability.SINGULAR) != (i + 1 in singular):
            out.append(f'finger {i + 1}: singular {i + 1 in singular} expected: {fs.message}')
        elif i + 1 in singular:
            continue
        elif fs.status not in JUDGED:
            out.append(f'finger {i + 1}: not judged: {fs.message}')
        else:
            d = np.abs(np.array(fs.f)[closed[i]] - force[i][closed[i]])
            if d.size and d.max() > TOL:
                out.append(f'finger {i + 1}: |f - sim| = {d.max():.3g} N: {fs.message}')
            if fs.stable != bool(np.all(force[i][closed[i]] >= 0)):
                out.append(f'finger {i + 1}: stable {fs.stable}: {fs.message}')
    if not singular and closed.any(axis=1).sum() >= 2:      # the grasp as a whole: its net force is the sim's
        normal = np.array([[x.normal.x, x.normal.y, x.normal.z] for x in cf.contacts]).reshape(3, 4, 3)
        want = np.einsum('fk,fki->i', np.where(closed, force, 0.0), normal)
        got = np.array([g.net_force.x, g.net_force.y, g.net_force.z])
        if not g.grasp_judged or np.abs(got - want).max() > 1e-3:
            out.append(f'grasp: judged {g.grasp_judged}, net force {got} N, the sim\'s {want} N')
    return out


def test_both_nodes_with_the_launch_defaults_agree_on_every_scenario():
    domain = suite_domain(1)
    topics = {'joint_states': JointState, 'contact_forces': ContactForces, 'grasp_stability': GraspStability}
    with NodeProcess('hand_sim', domain_id=domain, params_file=str(LAUNCH_PARAMS)) as sim_proc, \
            NodeProcess('stability_monitor', domain_id=domain, params_file=str(LAUNCH_PARAMS)) as mon_proc, \
            Collector(topics, domain_id=domain, name='hand_grasp_test_one_hand') as c:
        pub = c.publisher(Float64MultiArray, 'actuator_force')
        assert c.wait_for_subscribers(pub), sim_proc.output()
        assert c.wait(lambda: c.count('grasp_stability') > 5, 60), mon_proc.output()
        problems, seen = {}, {}
        for path in SCENARIOS:
            wp = load_scenario(path).workpiece
            r = c.call(SetParameters, '/hand_sim/set_parameters', workpiece_request(wp)).results
            assert all(x.successful for x in r), [x.reason for x in r]
            for f10 in FORCES:
                assert c.call(Trigger, '/hand_sim/reset', Trigger.Request()).success
                for v in c.messages.values():
                    v.clear()
                pub.publish(Float64MultiArray(data=[f10]))
                assert c.wait(lambda: resting_reply(c, f10) is not None, 120), (path.stem, f10, sim_proc.output()[-400:])
                js, cf, g = resting_reply(c, f10)
                seen[(path.stem, f10)] = [fs.status for fs in g.fingers]
                problems[(path.stem, f10)] = check(js, cf, g, SINGULAR.get((path.stem, f10), set()))
        bad = {k: v for k, v in problems.items() if v}
        assert not bad, (bad, seen)
        at_run_time(c, FORCES[-1], SINGULAR.get((SCENARIOS[-1].stem, FORCES[-1]), set()))


def set_monitor(c, name: str, value: ParameterValue):
    req = SetParameters.Request(parameters=[ParameterMsg(name=name, value=value)])
    return c.call(SetParameters, '/stability_monitor/set_parameters', req).results[0]


def at_run_time(c, f10: float, singular: set) -> None:
    """On the last case, at rest: a negative warn_margin, the springs and an unknown criterion are refused
    with their reason; criterion 'paper' is applied at once (its forces are no longer the simulator's)
    and 'hand' brings the agreement back."""
    def s(x):
        return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=x)
    r = set_monitor(c, 'warn_margin', ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=-1.0))
    assert not r.successful and r.reason, r.reason          # rclpy: outside the declared range [0, 100]
    r = set_monitor(c, 'hand.stiffness', ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY,
                                                        double_array_value=[0.0] * 4))
    assert not r.successful and 'read-only' in r.reason, r.reason
    r = set_monitor(c, 'criterion', s('springs'))
    assert not r.successful and "'criterion'" in r.reason and 'paper' in r.reason, r.reason
    for criterion, agree in (('paper', False), ('hand', True)):
        assert set_monitor(c, 'criterion', s(criterion)).successful
        for v in c.messages.values():
            v.clear()
        assert c.wait(lambda: resting_reply(c, f10) is not None, 30)
        assert (check(*resting_reply(c, f10), singular) == []) == agree, criterion

"""hand_sim's Grasp action over DDS (issue 20): an action client closes the hand on the scenarios' workpieces,
fails with the reason on one too small to be touched, cancels (the fingers back to neutral), preempts, is
refused bad goals with their reason; the result's verdict is stability_monitor's for the same state.

One hand_sim and one stability_monitor for the module, both with the launch file's parameter file
(config/hand.yaml, the Table's design: finger.* is read-only, so one process has one design); each
scenario's workpiece and force are set at run time (the design of each scenario's own file is closed on in
test_grasp_action_core.py), the hand reset before each case."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from action_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.srv import SetParameters
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from hand_grasp.scenario import load_scenario
from hand_grasp.sim.workpiece import Workpiece
from hand_grasp.testing.ros import Collector, NodeProcess, suite_domain, workpiece_request
from hand_grasp_msgs.action import Grasp
from hand_grasp_msgs.msg import ContactForces, FingerStability, GraspStability

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / 'config' / 'scenarios'
PARAMS = ROOT / 'config' / 'hand.yaml'          # the launch file's params_file default
TOPICS = {'joint_states': JointState, 'contact_forces': ContactForces, 'grasp_stability': GraspStability,
          '/diagnostics': DiagnosticArray}
#: a sphere the closed fingers do not reach (4 mm radius, 10 mm above the palm centre)
TINY = Workpiece.make('sphere', [0.004], [0.0, 0.0, 0.01, 0.0, 0.0, 0.0])
MODES = {'cylinder': 'cylindrical', 'sphere': 'spherical', 'box': 'spherical'}     # as the core finds them
RESULT_TIMEOUT = 60.0      # s of wall time for a result (a loaded machine slows the clock-paced simulation)


class Hand:
    """A running hand_sim (and maybe stability_monitor) with an action client on a collector's node."""

    def __init__(self, params_file: Path, domain: int, monitor: bool) -> None:
        from rclpy.action import ActionClient
        self.params_file = params_file
        self.domain = domain
        self.procs = [NodeProcess('hand_sim', domain_id=domain, params_file=str(params_file))]
        if monitor:
            self.procs.append(NodeProcess('stability_monitor', domain_id=domain, params_file=str(params_file)))
        for p in self.procs:
            p.__enter__()
        self.c = Collector(TOPICS, domain_id=domain, name='hand_grasp_test_grasp_client')
        self.client = ActionClient(self.c.node, Grasp, 'grasp')
        # the feedback as the server published it, per goal id: rclpy's ActionClient drops a goal's feedback
        # callback once its result is in, so a feedback sent just before the result (holding) and received
        # after it never reached the callback (seen under load)
        self.published: dict[bytes, list] = {}
        self.c.node.create_subscription(Grasp.Impl.FeedbackMessage, 'grasp/_action/feedback',
                                        lambda m: self.published.setdefault(bytes(m.goal_id.uuid), []).append(
                                            m.feedback), 1000)
        assert self.c.wait(self.client.server_is_ready, 60), self.output()
        if monitor:
            assert self.c.wait(lambda: self.c.count('grasp_stability') > 0, 60), self.output()

    def output(self) -> str:
        return '\n'.join(p.output()[-2000:] for p in self.procs)

    def prepare(self, wp: Workpiece) -> None:
        """The workpiece set and the hand reset (open, no force)."""
        r = self.c.call(SetParameters, '/hand_sim/set_parameters', workpiece_request(wp)).results
        assert all(x.successful for x in r), [x.reason for x in r]
        assert self.c.call(Trigger, '/hand_sim/reset', Trigger.Request()).success
        for v in self.c.messages.values():
            v.clear()

    def send(self, feedback: list | None = None, **goal):
        """Send a goal; its goal handle once hand_sim answered (accepted or not). ``feedback`` is then the
        list of the goal's feedback as published (filled as it arrives)."""
        fut = self.client.send_goal_async(Grasp.Goal(**goal))
        assert self.c.wait(fut.done, 30), self.output()
        handle = fut.result()
        if feedback is not None:
            mine = self.published.setdefault(bytes(handle.goal_id.uuid), [])
            feedback.extend(mine)
            self.published[bytes(handle.goal_id.uuid)] = feedback    # what comes next goes there
        return handle

    def result(self, handle):
        """(status, result) of an accepted goal."""
        fut = handle.get_result_async()
        assert self.c.wait(fut.done, RESULT_TIMEOUT), self.output()
        return fut.result().status, fut.result().result

    def close(self) -> None:
        import signal
        self.client.destroy()
        self.c.close()
        alive = [p.alive() for p in self.procs]
        for p in self.procs:                # both stop side by side
            if p.alive():
                p.proc.send_signal(signal.SIGINT)
        codes = [p.stop() for p in self.procs]
        out = self.output()
        for p in self.procs:
            p.__exit__(None, None, None)
        assert all(alive) and codes == [0] * len(codes), (codes, out)


@pytest.fixture(scope='module')
def hand():
    h = Hand(PARAMS, suite_domain(0), monitor=True)
    yield h
    h.close()


def phases(feedback) -> list[str]:
    out = []
    for fb in feedback:
        if fb.phase not in out:
            out.append(fb.phase)
    return out


def joints(js: JointState) -> np.ndarray:
    """rad (3, 4) theta1, theta2, theta6, theta7 of each finger from a joint state."""
    pos = dict(zip(js.name, js.position))
    return np.array([[pos[f'finger_{i}_{j}'] for j in ('theta1', 'theta2', 'theta6', 'theta7')] for i in (1, 2, 3)])


@pytest.mark.parametrize('name', ['cylinder', 'sphere', 'box'])
def test_a_client_closes_on_each_scenario_stable_in_its_grasp_mode(hand, name):
    """At the scenario's force (the cylinder) or 1 N (the sphere and the box: at their own 2 and 3 N the
    fingers interpenetrate and the goal aborts, test_grasp_action_core)."""
    sc = load_scenario(SCENARIOS / f'{name}.yaml')
    h = hand
    h.prepare(sc.workpiece)
    feedback: list = []
    f10 = list(sc.f10) if name == 'cylinder' else [1.0] * 3
    handle = h.send(feedback, force=f10)
    assert handle.accepted, h.output()
    status, r = h.result(handle)
    assert status == GoalStatus.STATUS_SUCCEEDED, r.reason
    assert r.success and r.stable and r.grasp_mode == MODES[name], r.reason
    assert r.reason == f'grasped, {MODES[name]}: all fingers stable'
    assert [f.finger for f in r.fingers] == [1, 2, 3] and all(f.status == FingerStability.OK and f.stable
                                                                for f in r.fingers)
    assert len(r.contacts.contacts) == 12 and all(any(c.in_contact for c in r.contacts.contacts[4 * i:4 * i + 4])
                                                  for i in range(3))
    assert list(r.contacts.actuator_force) == f10 and 0.1 < r.time_to_rest < 2.0
    assert h.c.wait(lambda: phases(feedback) == ['closing', 'settling', 'holding'], 10), phases(feedback)
    last = feedback[-1]
    assert len(last.finger_status) == len(last.contacts_closed) == len(last.margin) == 3
    assert all(n > 0 for n in last.contacts_closed) and all(m > 0 for m in last.margin)
    same_verdict_as_the_monitor(h, r)
    # the force stays on: the hand still holds, then a release opens it
    assert h.c.wait(lambda: h.c.count('joint_states') > 0)
    released: list = []
    status, r = h.result(h.send(released, release=True))
    assert status == GoalStatus.STATUS_SUCCEEDED and r.success and not r.stable, r.reason
    assert r.reason == 'released: the hand is open' and phases(released) == ['releasing']


def _stamp(m) -> tuple[int, int]:
    return m.header.stamp.sec, m.header.stamp.nanosec


def _forces(fingers) -> np.ndarray:
    """N (3, 5): each finger's f and margin."""
    return np.array([list(x.f) + [x.margin] for x in fingers])


def same_verdict_as_the_monitor(h: Hand, r) -> None:
    """The result's verdict is stability_monitor's on the joint state of the result (the stamp of its contacts).

    The same verdict, status and words; the forces within 1e-4 N: the monitor judges a joint state with the
    last contact_forces it has taken, and hand_sim publishes the joint state first, so over DDS that can be
    the previous state's contacts (10 ms earlier, while the fingers still creep at up to 1e-3 rad/s). On the
    very same state the two are equal field for field (test_grasp_action_core.py, in process).

    Further apart only when the monitor took an older state's contacts (a loaded machine: hand_sim steps more
    between two publications, the monitor takes its messages late; seen 1.4e-4 N on two scenarios of one run):
    the monitor's forces must then be, to 1e-9 N, the verdict's on this joint state with the contacts of one of
    the contact_forces published before it (the action's judge and Monitor, in process, on the launch file's
    design)."""
    from hand_grasp.action.session import judge, verdict_monitor
    from hand_grasp.model import load_params
    from hand_grasp.scenario import hand_from_params
    from hand_grasp.sim.quasistatic import SimConfig
    stamp = (r.contacts.header.stamp.sec, r.contacts.header.stamp.nanosec)

    def monitors():
        return [g for g in h.c.messages['grasp_stability'] if _stamp(g) == stamp]
    assert h.c.wait(lambda: monitors(), 10), 'stability_monitor did not judge the state of the result'
    g = monitors()[0]
    assert g.stable == r.stable and g.grasp_mode == r.grasp_mode
    for a, b in zip(g.fingers, r.fingers, strict=True):
        assert (a.finger, list(a.contact_considered), a.stable, a.status) == \
            (b.finger, list(b.contact_considered), b.stable, b.status), (a, b)
        assert a.message.split(' margin ')[0] == b.message.split(' margin ')[0]
    got, want = _forces(g.fingers), _forces(r.fingers)
    if np.allclose(got, want, rtol=0, atol=1e-4):
        return
    js = [m for m in h.c.messages['joint_states'] if _stamp(m) == stamp]
    assert js, ('no joint state with the stamp of the result', got, want)
    hand_layout, sim = hand_from_params(PARAMS)
    cfg = SimConfig(**sim)
    mon = verdict_monitor(load_params(PARAMS), hand_layout, cfg.stiffness, cfg.rest_offset)
    own = [cf for cf in h.c.messages['contact_forces'] if _stamp(cf) == stamp]
    earlier = [cf for cf in h.c.messages['contact_forces'] if _stamp(cf) < stamp][-50:]

    def with_contacts(cf) -> np.ndarray:
        closed = np.array([x.in_contact for x in cf.contacts], bool).reshape(3, 4)
        points = np.array([[x.position.x, x.position.y, x.position.z] for x in cf.contacts]).reshape(3, 4, 3)
        return _forces(judge(mon, js[0].name, js[0].position, js[0].velocity, js[0].effort, closed, points).fingers)
    # the in-process verdict is hand_sim's: with the result's own contacts, the result's forces
    assert own and np.allclose(with_contacts(own[0]), want, rtol=0, atol=1e-9), (want, own and with_contacts(own[0]))
    matches = [_stamp(cf) for cf in earlier if np.allclose(got, with_contacts(cf), rtol=0, atol=1e-9)]
    assert matches, ('the monitor\'s forces are neither the result\'s (1e-4 N) nor those of this joint state with '
                     'an earlier state\'s contacts', got, want, len(earlier))


def test_nothing_between_the_fingers_fails_with_the_no_contact_reason(hand):
    h = hand
    h.prepare(TINY)
    feedback: list = []
    status, r = h.result(h.send(feedback, force=[2.0], timeout=10.0))
    assert status == GoalStatus.STATUS_ABORTED and not r.success and not r.stable
    assert r.reason == 'no contact: nothing between the fingers', r.reason
    assert all(f.status == FingerStability.NO_CONTACT for f in r.fingers) and r.time_to_rest > 0.5
    assert 'holding' not in phases(feedback)


def test_cancel_during_closing_opens_the_fingers_to_neutral(hand):
    h = hand
    h.prepare(TINY)
    assert h.c.wait(lambda: h.c.count('joint_states') > 0)
    neutral = joints(h.c.messages['joint_states'][-1])            # the open hand, after the reset
    feedback: list = []
    handle = h.send(feedback, force=[2.0], timeout=10.0)
    assert h.c.wait(lambda: any(fb.phase == 'closing' for fb in feedback), 30)
    assert h.c.wait(lambda: np.abs(joints(h.c.messages['joint_states'][-1]) - neutral).max() > 0.05, 30)
    cancel = handle.cancel_goal_async()
    assert h.c.wait(cancel.done, 30) and len(cancel.result().goals_canceling) == 1
    status, r = h.result(handle)
    assert status == GoalStatus.STATUS_CANCELED and not r.success and r.reason == 'canceled: the hand is open'
    assert 'releasing' in phases(feedback)
    n = h.c.count('joint_states')
    assert h.c.wait(lambda: h.c.count('joint_states') > n)        # a joint state published after the result
    assert np.abs(joints(h.c.messages['joint_states'][-1]) - neutral).max() < 1e-3


def test_a_second_goal_preempts_the_first_and_actuator_force_preempts_a_goal(hand):
    h = hand
    # matched before the goals: the second goal ends by itself once the fingers rest (not held, a few
    # tenths of a second), so the command must reach hand_sim while it runs; discovering a new publisher
    # after the first result took longer than that under load (the second goal ended "not held")
    pub = h.c.publisher(Float64MultiArray, 'actuator_force')
    assert h.c.wait_for_subscribers(pub)
    h.prepare(TINY)
    first_fb: list = []
    first = h.send(first_fb, force=[2.0], timeout=10.0)
    assert h.c.wait(lambda: len(first_fb) > 0, 30)
    second_fb: list = []
    second = h.send(second_fb, force=[3.0], timeout=10.0)
    assert second.accepted
    assert h.c.wait(lambda: len(second_fb) > 0, 30)          # running
    pub.publish(Float64MultiArray(data=[1.0]))
    status, r = h.result(first)
    assert status == GoalStatus.STATUS_ABORTED and r.reason == 'preempted by a new goal' and not r.success
    status, r = h.result(second)
    assert status == GoalStatus.STATUS_ABORTED and r.reason == 'preempted by actuator_force', r.reason
    # last command wins: the hand runs on 1 N now
    assert h.c.wait(lambda: h.c.count('joint_states') > 0 and [
        e for n, e in zip(h.c.messages['joint_states'][-1].name, h.c.messages['joint_states'][-1].effort)
        if n.endswith('_actuator')] == [1.0] * 3, 10)
    # a ~/reset aborts a running goal too
    third = h.send(force=[2.0], timeout=10.0)
    assert h.c.call(Trigger, '/hand_sim/reset', Trigger.Request()).success
    status, r = h.result(third)
    assert status == GoalStatus.STATUS_ABORTED and r.reason.startswith('the hand was reset'), r.reason


def command_status(h: Hand):
    for arr in reversed(h.c.messages['/diagnostics']):
        for s in arr.status:
            if s.name == 'hand_grasp: hand_sim command':
                return {kv.key: kv.value for kv in s.values}
    return None


@pytest.mark.parametrize('goal,words', [
    (dict(force=[float('nan')]), 'non-finite'), (dict(force=[-1.0]), 'must be >= 0 N'),
    (dict(force=[25.0]), 'must be <= 20 N'), (dict(force=[1.0, 2.0]), 'needs 1 or 3 values, got 2'),
    (dict(force=[]), 'needs 1 or 3 values, got 0'), (dict(force=[1.0], timeout=-1.0), 'timeout must be')])
def test_a_bad_goal_is_rejected_with_its_reason_and_the_node_still_serves(hand, goal, words):
    h = hand
    before = command_status(h)
    n = int(before['rejected_goals']) if before else 0
    handle = h.send(**goal)
    assert not handle.accepted
    assert h.c.wait(lambda: (command_status(h) or {}).get('rejected_goals') == str(n + 1), 10), h.output()
    assert words in command_status(h)['last_rejected_goal'] and 'grasp goal rejected' in h.procs[0].output()
    status, r = h.result(h.send(release=True, timeout=5.0))          # still serving
    assert status == GoalStatus.STATUS_SUCCEEDED and r.success, r.reason


def test_gripper_command_is_served_where_control_msgs_imports(hand):
    pytest.importorskip('control_msgs', reason='control_msgs is not installed here (not on the package index): '
                        'hand_sim serves gripper_cmd only where it imports; the mapping is tested in '
                        'test_grasp_action_core.py')
    from control_msgs.action import GripperCommand
    from rclpy.action import ActionClient
    sc = load_scenario(SCENARIOS / 'cylinder.yaml')
    h = hand
    h.prepare(sc.workpiece)
    client = ActionClient(h.c.node, GripperCommand, 'gripper_cmd')
    assert h.c.wait(client.server_is_ready, 30)
    fut = client.send_goal_async(GripperCommand.Goal(command=dict(position=0.8, max_effort=4.0)))
    assert h.c.wait(fut.done, 30) and fut.result().accepted
    res = fut.result().get_result_async()
    assert h.c.wait(res.done, RESULT_TIMEOUT)
    r = res.result().result
    assert r.reached_goal and r.stalled and r.effort == 4.0 and r.position > 0


def test_the_readme_client_example_grasps(hand):
    """The README's rclpy client ("The grasp action") closes on the cylinder: success, stable, cylindrical."""
    import re
    import subprocess
    import sys

    from hand_grasp.testing.ros import ros_env
    text = (ROOT / 'README.md').read_text()
    body = re.search(r'^Here, with rclpy \(test_grasp_action.py runs this block.*?```python\n(.*?)^```$', text,
                     re.S | re.M).group(1)
    hand.prepare(load_scenario(SCENARIOS / 'cylinder.yaml').workpiece)
    r = subprocess.run([sys.executable, '-'], input=body, env=ros_env(hand.domain), capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    lines = r.stdout.splitlines()
    assert 'closing' in lines and lines[-1].startswith('True True cylindrical ') and \
        lines[-1].endswith('grasped, cylindrical: all fingers stable'), r.stdout

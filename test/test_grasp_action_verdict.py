"""One judgement (issue 20): the verdict hand_sim's grasp action takes of each state it publishes is
stability_monitor's own on the same joint state and contact_forces, field for field. Both nodes in this
process, hand_sim stepped by hand and each of its published states handed to the monitor's callbacks (the
contact_forces as CDR bytes, as its raw subscription takes them), through a closing, a hold, a release and
a closing on nothing."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

ROOT = Path(__file__).resolve().parents[1]


def same(a, b) -> list[str]:
    """The differences of two monitor.core.GraspResult ([] when none)."""
    out = [f'{k}: {getattr(a, k)!r} != {getattr(b, k)!r}' for k in ('stable', 'grasp_mode', 'level', 'message')
           if getattr(a, k) != getattr(b, k)]
    for x, y in zip(a.fingers, b.fingers, strict=True):
        for k in ('finger', 'stable', 'margin', 'status', 'level', 'message', 'f10'):
            if getattr(x, k) != getattr(y, k):
                out.append(f'finger {x.finger} {k}: {getattr(x, k)!r} != {getattr(y, k)!r}')
        if not (np.array_equal(x.f, y.f) and np.array_equal(x.considered, y.considered)):
            out.append(f'finger {x.finger} f: {x.f} != {y.f} or considered {x.considered} != {y.considered}')
    return out


@pytest.fixture(scope='module')
def nodes():
    """(hand_sim, stability_monitor) in this process on rclpy's default context (the nodes' constructors do
    not pass one; no other test of the suite uses it in process), hand_stable.yaml for both."""
    from hand_grasp.nodes.hand_sim import HandSimNode
    from hand_grasp.nodes.stability_monitor import StabilityMonitorNode
    from hand_grasp.testing.ros import suite_domain

    rclpy.init(domain_id=suite_domain(2), args=['--ros-args', '--params-file', str(ROOT / 'config' / 'hand_stable.yaml'),
                                                '-p', 'marker_rate:=0.0'])
    made = []
    try:
        made.append(HandSimNode())
        made.append(StabilityMonitorNode())
        yield tuple(made)
    finally:
        for node in made:
            node.destroy_node()
        rclpy.try_shutdown()


def test_the_action_s_verdict_is_stability_monitor_s_on_every_published_state(nodes):
    from rclpy.parameter import Parameter
    from rclpy.serialization import serialize_message

    sim, mon = nodes
    pairs = []
    tap = sim.grasp_action.on_state

    def on_state(st, js, cf):
        tap(st, js, cf)
        mon.on_contacts_cdr(serialize_message(cf))
        mon.on_joint_state(js)
        pairs.append((float(st.t), sim.grasp_action.last[0], mon.last_result))
    sim.grasp_action.on_state = on_state
    try:
        def hold(force, seconds):
            sim.command = np.full(3, force)
            for _ in range(int(seconds / 0.01)):
                sim.sim.steps(sim.command, 1e-3, 10)
                sim.publish(sim.sim.state)
        sim.set_parameters([Parameter('workpiece.type', value='cylinder')])
        hold(4.0, 0.6)
        hold(0.0, 1.0)
        sim.set_parameters([Parameter('workpiece.type', value='sphere'), Parameter('workpiece.size', value=[0.004]),
                            Parameter('workpiece.pose', value=[0.0, 0.0, 0.01, 0.0, 0.0, 0.0])])
        hold(2.0, 2.0)
    finally:
        sim.grasp_action.on_state = tap
    differ = {t: same(a, b) for t, a, b in pairs if same(a, b)}
    assert not differ, differ
    stable = [a.stable for _, a, _ in pairs]
    assert len(pairs) == 360 and any(stable[:60]) and not any(stable[60:])      # held, released, nothing
    assert pairs[-1][1].fingers[0].status == 6                                   # NO_CONTACT at the end


def test_goals_are_refused_while_the_node_refuses_commands(nodes):
    """The refusal hook (a lifecycle node's inactive state, a hand resetting): a goal is rejected with that
    reason, counted and said on the command status; valid goals are accepted again after it."""
    from rclpy.action import GoalResponse

    from hand_grasp_msgs.action import Grasp
    act = nodes[0].grasp_action
    before = act.rejected
    assert act.on_goal(Grasp.Goal(force=[1.0])) == GoalResponse.ACCEPT
    act.refusal = lambda: 'the hand is resetting'
    try:
        assert act.on_goal(Grasp.Goal(force=[1.0])) == GoalResponse.REJECT
        assert act.on_goal(Grasp.Goal(release=True)) == GoalResponse.REJECT
    finally:
        act.refusal = lambda: ''
    kv = {k.key: k.value for k in act.diagnostic_values()}
    assert kv['rejected_goals'] == str(before + 2) and kv['last_rejected_goal'] == 'grasp goal rejected: the hand is resetting'
    assert act.on_goal(Grasp.Goal(force=[25.0])) == GoalResponse.REJECT and 'max_actuator_force' in act.last_rejection
    assert act.on_goal(Grasp.Goal(release=True)) == GoalResponse.ACCEPT


class _Handle:
    """A goal handle stand-in for driving the server's execute coroutines by hand."""

    def __init__(self, request) -> None:
        self.request, self.is_active, self.is_cancel_requested = request, True, False
        self.end, self.feedback = None, []

    def publish_feedback(self, fb) -> None:
        self.feedback.append(fb)

    def succeed(self) -> None:
        self.end, self.is_active = 'succeeded', False

    def abort(self) -> None:
        self.end, self.is_active = 'aborted', False

    def canceled(self) -> None:
        self.end, self.is_active = 'canceled', False


def test_a_gripper_command_goal_runs_as_its_grasp_goal(nodes):
    """gripper_cmd's execute callback (served only where control_msgs imports) with GripperCommand's message
    classes stood in: position above open_position closes with max_effort, the result's stalled and
    reached_goal from the outcome, position the stroke; position 0 releases."""
    from types import SimpleNamespace

    from rclpy.parameter import Parameter
    sim, _ = nodes
    act = sim.grasp_action
    act._gripper_type = SimpleNamespace(Result=SimpleNamespace, Feedback=SimpleNamespace)
    sim.set_parameters([Parameter('workpiece.type', value='cylinder')])
    sim.on_reset(None, SimpleNamespace())

    def run(position, max_effort):
        handle = _Handle(SimpleNamespace(command=SimpleNamespace(position=position, max_effort=max_effort)))
        act.latest = handle
        coro = act.execute_gripper(handle)
        for _ in range(500):
            try:
                coro.send(None)
            except StopIteration as stop:
                return handle, stop.value
            sim.sim.steps(sim.command, 1e-3, 10)
            sim.publish(sim.sim.state)
        raise AssertionError('no result')
    handle, r = run(0.8, 4.0)
    assert handle.end == 'succeeded' and r.reached_goal and r.stalled and r.effort == 4.0, r
    assert 0.001 < r.position < 0.05 and handle.feedback and handle.feedback[0].reached_goal is False
    handle, r = run(0.0, 4.0)
    assert handle.end == 'succeeded' and r.reached_goal and not r.stalled and r.effort == 0.0 and r.position < 1e-4, r

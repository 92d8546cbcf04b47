"""hand_sim's Grasp action (`grasp`, hand_grasp_msgs/action/Grasp) and, where control_msgs is installed,
control_msgs/action/GripperCommand (`gripper_cmd`): the ROS edge of hand_grasp.action.

hand_sim creates one :class:`GraspActionServer` and calls it with every state it publishes
(:meth:`on_state`), with each valid actuator_force (:meth:`on_raw_command`) and on ~/reset
(:meth:`on_reset`). hand_sim is spun by one single-threaded executor (nodes.common.run): a goal's
execute callback is a coroutine that awaits the outcome the state updates resolve, so nothing blocks
and no thread is needed; every callback is in the node's default callback group.
"""
from __future__ import annotations

from typing import Callable

import numpy as np
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.task import Future

from hand_grasp.action.goal import DEFAULT_TIMEOUT, MAX_TIMEOUT, GraspGoal, gripper_goal, gripper_result, parse_goal
from hand_grasp.action.session import (ABORTED, CANCELED, PREEMPTED_BY_GOAL, PREEMPTED_BY_TOPIC, SUCCEEDED,
                                       GraspRun, Outcome, at_rest, judge, verdict_monitor)
from hand_grasp.sim.quasistatic import fault_text
from hand_grasp_msgs.action import Grasp

from .common import Param
from .stability_monitor import grasp_stability_msg

#: hand_sim's parameters of the action (added to its SPECS)
SPECS = [
    Param('grasp_timeout', DEFAULT_TIMEOUT, 's of simulated time a grasp goal may take to come to rest when its '
          'timeout is 0', 0.001, MAX_TIMEOUT, read_only=True),
    Param('open_position', 0.0, 'GripperCommand (gripper_cmd): a goal position at or below it opens the hand, above '
          'it closes with max_effort N', -1e6, 1e6, read_only=True),
]
#: s of simulated time between two feedback messages of one phase (a new phase's comes at once)
FEEDBACK_PERIOD = 0.05
RESET_REASON = 'the hand was reset (~/reset): force 0, hand open'


class GraspActionServer:
    """The `grasp` action server of a hand_sim node (and `gripper_cmd` where control_msgs imports).

    ``node`` is the HandSimNode: its parameters (``v``), its simulator (``sim``, ``design``) and
    ``set_command(force)``, which applies a force at once as a valid actuator_force does. ``refusal()``
    returns why goals are refused now ('' when they are accepted; e.g. an inactive lifecycle node)."""

    def __init__(self, node, refusal: Callable[[], str] | None = None) -> None:
        params, cfg, hand = node.design
        self.node = node
        self.refusal = refusal or (lambda: '')
        self.monitor = verdict_monitor(params, hand, cfg.stiffness, cfg.rest_offset, cfg.link_thickness)
        self.run: GraspRun | None = None
        self.handle = None                       # the goal handle of ``run``
        self.latest = None                       # the goal handle accepted last
        self.done: Future | None = None          # resolved with the Outcome of ``run``
        self.feedback: Callable | None = None    # session.Feedback -> the running action's feedback message
        self.feedback_at: float | None = None    # s, simulated time of the last feedback sent
        self.last: tuple | None = None           # (verdict, js, cf, status) of the last state published
        self.rejected = 0
        self.last_rejection = ''
        self.d0_open = np.asarray(node.sim.state.d0, float).copy()      # m, the open hand's actuator lengths
        self.server = ActionServer(node, Grasp, 'grasp', execute_callback=self.execute,
                                   goal_callback=self.on_goal, handle_accepted_callback=self.on_accepted,
                                   cancel_callback=self.on_cancel)
        self.gripper = self._gripper_server()

    def destroy(self) -> None:
        """The action servers removed (the node's cleanup); a running goal aborted first."""
        self.preempt('hand_sim cleaned up')
        self.server.destroy()
        if self.gripper is not None:
            self.gripper.destroy()

    # -- goals ------------------------------------------------------------------------------------
    def parse(self, force, timeout: float, release: bool) -> tuple[GraspGoal | None, str]:
        """The goal, or why it is refused (the node's refusal first)."""
        why = self.refusal()
        if why:
            return None, why
        return parse_goal(list(force), float(timeout), bool(release), max_force=self.node.v['max_actuator_force'],
                          default_timeout=self.node.v['grasp_timeout'])

    def on_goal(self, request) -> GoalResponse:
        """Accept a valid goal at once; reject a bad one with its reason in the log and on /diagnostics (the
        action protocol's goal response has no field for it)."""
        _, why = self.parse(request.force, request.timeout, request.release)
        return self._answer(why)

    def _answer(self, why: str) -> GoalResponse:
        if not why:
            return GoalResponse.ACCEPT
        self.rejected += 1
        self.last_rejection = f'grasp goal rejected: {why}'
        self.node.get_logger().warn(self.last_rejection)
        self.node.publish_diagnostics()
        return GoalResponse.REJECT

    def on_accepted(self, handle) -> None:
        """A new goal preempts the running one (aborted with that reason), then runs."""
        self.latest = handle
        self.preempt(PREEMPTED_BY_GOAL)
        handle.execute()

    def on_cancel(self, handle) -> CancelResponse:
        """Cancel = release: force 0 at once; the goal ends (canceled) once the hand is open."""
        if handle is not self.handle or self.run is None:
            return CancelResponse.ACCEPT              # not started yet (it starts releasing) or preempted
        if self.done is not None and self.done.done():
            return CancelResponse.REJECT              # it has just ended (succeeded: the hand holds)
        self.run.cancel()
        self.node.set_command(self.run.force)
        return CancelResponse.ACCEPT

    def preempt(self, reason: str) -> None:
        """End the running goal now (aborted with ``reason``); the force stays as the newer command sets it."""
        if self.run is not None and self.done is not None and not self.done.done():
            self.done.set_result(self.run.stop(reason))

    async def execute(self, handle) -> Grasp.Result:
        """Run one Grasp goal and return its result."""
        req = handle.request
        outcome = await self.run_goal(handle, *self.parse(req.force, req.timeout, req.release), self.grasp_feedback)
        return self.result(outcome)

    @staticmethod
    def grasp_feedback(fb) -> Grasp.Feedback:
        return Grasp.Feedback(phase=fb.phase, finger_status=fb.finger_status, contacts_closed=fb.contacts_closed,
                              margin=fb.margin)

    async def run_goal(self, handle, goal: GraspGoal | None, why: str, feedback: Callable) -> Outcome:
        """Apply the goal's force, await its outcome (resolved by on_state), end the goal handle with it.
        ``feedback(session.Feedback)`` is the action's feedback message."""
        if handle is not self.latest or goal is None:        # preempted before it started (or refused since)
            handle.abort()
            return Outcome(ABORTED, False, why or PREEMPTED_BY_GOAL, None, -1.0)
        self.run, self.handle, self.done = GraspRun(goal, self.node.sim.t), handle, Future()
        self.feedback, self.feedback_at = feedback, None
        if handle.is_cancel_requested:
            self.run.cancel()
        done = self.done
        self.node.set_command(self.run.force)
        outcome = await done
        {SUCCEEDED: handle.succeed, CANCELED: handle.canceled}.get(outcome.end, handle.abort)()
        self.node.get_logger().info(f'grasp goal {outcome.end}: {outcome.reason}')
        return outcome

    # -- states -------------------------------------------------------------------------------------
    def on_state(self, st, js, cf) -> None:
        """Every published state (joint_states ``js`` and contact_forces ``cf`` of HandState ``st``): judged
        by stability_monitor's verdict, then the running goal's feedback and outcome."""
        # the contacts as contact_forces carries them (in_contact, position: the same float64 values; reading
        # them back from the message's 12 nested fields costs more than the verdict)
        closed, points = np.asarray(st.in_contact, bool), np.asarray(st.position, float)
        verdict = judge(self.monitor, js.name, js.position, js.velocity, js.effort, closed, points,
                        prefix=self.node.v['joint_prefix'])
        status = [int(s) for s in st.status]
        self.last = (verdict, js, cf, status)
        if self.run is None or self.done is None or self.done.done():
            return
        seen = list(self.run.phases)
        feedback, outcome = self.run.update(st.t, st.f10, status, closed, verdict, fault_text(st))
        # at most FEEDBACK_PERIOD apart (s of simulated time), but at once in each new phase
        for fb in feedback:
            if self.handle.is_active and (fb.phase not in seen or self.feedback_at is None
                                          or st.t - self.feedback_at >= FEEDBACK_PERIOD):
                self.handle.publish_feedback(self.feedback(fb))
                self.feedback_at = st.t
        if outcome is not None:
            self.done.set_result(outcome)

    def on_raw_command(self) -> None:
        """A valid actuator_force: last command wins, the running goal is aborted."""
        self.preempt(PREEMPTED_BY_TOPIC)

    def on_reset(self) -> None:
        """~/reset: the running goal is aborted (the hand opens at once)."""
        self.preempt(RESET_REASON)

    def result(self, outcome: Outcome) -> Grasp.Result:
        """The Grasp result of an outcome, with the last published state's verdict and contacts."""
        out = Grasp.Result(success=outcome.success, stable=outcome.stable, grasp_mode=outcome.grasp_mode,
                           time_to_rest=float(outcome.time_to_rest), reason=outcome.reason)
        if outcome.verdict is not None:
            out.fingers = grasp_stability_msg(outcome.verdict, out.contacts.header).fingers
        if self.last is not None:
            out.contacts = self.last[2]
        return out

    def diagnostic_values(self) -> list:
        """Key-values of hand_sim's command status: the running goal, rejected goals and the last reason."""
        from diagnostic_msgs.msg import KeyValue
        running = 'none' if self.run is None or self.done is None or self.done.done() else \
            ('releasing' if self.run.releasing else f'closing with {list(self.run.force)} N')
        return [KeyValue(key='grasp_goal', value=running), KeyValue(key='rejected_goals', value=str(self.rejected)),
                KeyValue(key='last_rejected_goal', value=self.last_rejection or 'none')]

    # -- GripperCommand ------------------------------------------------------------------------------
    def _gripper_server(self):
        """control_msgs/action/GripperCommand on gripper_cmd, where control_msgs imports (None elsewhere)."""
        try:
            from control_msgs.action import GripperCommand
        except ImportError:
            return None
        self._gripper_type = GripperCommand
        return ActionServer(self.node, GripperCommand, 'gripper_cmd', execute_callback=self.execute_gripper,
                            goal_callback=self.on_gripper_goal, handle_accepted_callback=self.on_accepted,
                            cancel_callback=self.on_cancel)

    def gripper_parse(self, command) -> tuple[GraspGoal | None, str]:
        force, release = gripper_goal(command.position, command.max_effort, open_position=self.node.v['open_position'],
                                      nominal_force=self.node.v['finger.f10'])
        return self.parse(force, 0.0, release)

    def on_gripper_goal(self, request) -> GoalResponse:
        return self._answer(self.gripper_parse(request.command)[1])

    async def execute_gripper(self, handle):
        """A GripperCommand goal runs as the Grasp goal it maps to; its result is GripperCommand's."""
        goal, why = self.gripper_parse(handle.request.command)
        outcome = await self.run_goal(handle, goal, why, self.gripper_feedback)
        touching = self.last is not None and any(c.in_contact for c in self.last[2].contacts)
        r = gripper_result(release=bool(goal and goal.release), success=outcome.success, stable=outcome.stable,
                           at_rest=bool(self.last and at_rest(self.last[3])), touching=touching, stroke=self.stroke(),
                           effort=float(np.mean(self.node.command)))
        return self._gripper_type.Result(position=r.position, effort=r.effort, stalled=r.stalled,
                                         reached_goal=r.reached_goal)

    def gripper_feedback(self, fb):
        """GripperCommand's feedback: stroke (m), force (N), stalled (at rest on the workpiece), not yet reached."""
        touching = any(n > 0 for n in fb.contacts_closed)
        return self._gripper_type.Feedback(position=self.stroke(), effort=float(np.mean(self.node.command)),
                                           stalled=bool(at_rest(fb.finger_status) and touching), reached_goal=False)

    def stroke(self) -> float:
        """m, the mean actuator stroke from the open hand (|d0 - d0 open|) of the simulator's state."""
        return float(np.mean(np.abs(np.asarray(self.node.sim.state.d0, float) - self.d0_open)))

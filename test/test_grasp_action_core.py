"""The Grasp action's core without ROS (hand_grasp.action, issue 20): goals refused with their reason, the
GripperCommand mapping, the phases of a goal on the simulated hand judged by stability_monitor's verdict,
and the result's words."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hand_grasp.action.goal import (DEFAULT_TIMEOUT, MAX_TIMEOUT, GraspGoal, goal_problem, gripper_goal,
                                    gripper_result, parse_goal)
from hand_grasp.action.session import (ABORTED, CANCELED, CLOSING, HOLDING, RELEASING, SETTLING, SUCCEEDED,
                                       GraspRun, at_rest, failure_reason, finger_problems, judge, motion_phase,
                                       verdict_monitor)
from hand_grasp.monitor.core import (OK, S_CLOSING, S_EJECTION_RISK, S_NO_CONTACT, S_OK, S_SINGULAR, S_UNDEFINED,
                                     WARN, ERROR, FingerResult, GraspResult, JOINT_NAMES, joint_name)
from hand_grasp.scenario import load_scenario
from hand_grasp.sim.quasistatic import CLOSED_EMPTY, CONTACT, FAULT, MOVING, OPEN, STALLED, HandSim, SimConfig
from hand_grasp.sim.workpiece import Workpiece

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / 'config' / 'scenarios'


# -- goals -------------------------------------------------------------------------------------------
def test_a_valid_goal_gives_one_force_per_finger_and_its_timeout():
    goal, why = parse_goal([2.5], 3.0, False, max_force=20.0)
    assert why == '' and goal == GraspGoal((2.5, 2.5, 2.5), 3.0) and not goal.release
    goal, _ = parse_goal([1.0, 2.0, 3.0], 0.0, False, max_force=20.0, default_timeout=7.0)
    assert goal.force == (1.0, 2.0, 3.0) and goal.timeout == 7.0          # 0 s: the default
    assert parse_goal([1.0], 0.0, False, max_force=20.0)[0].timeout == DEFAULT_TIMEOUT
    assert parse_goal([20.0], 0.0, False, max_force=20.0)[0] is not None  # the limit itself is accepted


def test_release_and_force_zero_open_the_hand():
    goal, why = parse_goal([float('nan')], 0.0, True, max_force=20.0)     # release: the force is not used
    assert why == '' and goal.force == (0.0, 0.0, 0.0) and goal.release
    assert parse_goal([0.0], 0.0, False, max_force=20.0)[0].release
    assert not parse_goal([0.0, 0.0, 0.1], 0.0, False, max_force=20.0)[0].release


@pytest.mark.parametrize('force,words', [
    ([float('nan')], 'non-finite'), ([-1.0], '>= 0 N'), ([25.0], '<= 20 N (max_actuator_force)'),
    ([1.0, 2.0], 'needs 1 or 3 values, got 2'), ([], 'needs 1 or 3 values, got 0'),
    ([1.0, float('inf'), 1.0], 'non-finite')])
def test_a_bad_force_is_refused_with_its_reason(force, words):
    goal, why = parse_goal(force, 0.0, False, max_force=20.0)
    assert goal is None and why.startswith('force ') and words in why, why


def test_the_force_limit_is_the_node_s_max_actuator_force():
    assert 'must be <= 5 N' in goal_problem([6.0], 0.0, False, 5.0)
    assert goal_problem([5.0], 0.0, False, 5.0) == ''


@pytest.mark.parametrize('timeout', [-0.1, float('nan'), float('inf'), MAX_TIMEOUT * 2])
def test_a_bad_timeout_is_refused(timeout):
    goal, why = parse_goal([1.0], timeout, False, max_force=20.0)
    assert goal is None and why.startswith('timeout must be') and 'got' in why, why
    assert parse_goal([1.0], timeout, True, max_force=20.0)[0] is None      # a release too


# -- GripperCommand ------------------------------------------------------------------------------------
def test_gripper_position_at_or_below_open_position_releases():
    assert gripper_goal(0.0, 5.0, open_position=0.0, nominal_force=1.0) == ([0.0], True)
    assert gripper_goal(-0.2, 5.0, open_position=0.0, nominal_force=1.0) == ([0.0], True)
    assert gripper_goal(0.3, 5.0, open_position=0.5, nominal_force=1.0) == ([0.0], True)
    assert gripper_goal(float('nan'), 5.0, open_position=0.0, nominal_force=1.0)[1]


def test_gripper_max_effort_is_the_actuator_force():
    assert gripper_goal(0.8, 4.5, open_position=0.0, nominal_force=1.0) == ([4.5], False)
    assert gripper_goal(0.01, 4.5, open_position=0.0, nominal_force=1.0) == ([4.5], False)
    assert gripper_goal(0.8, 0.0, open_position=0.0, nominal_force=1.5) == ([1.5], False)    # no effort given
    force, release = gripper_goal(0.8, 50.0, open_position=0.0, nominal_force=1.0)
    assert parse_goal(force, 0.0, release, max_force=20.0)[0] is None                        # refused as any goal
    force, release = gripper_goal(0.8, float('nan'), open_position=0.0, nominal_force=1.0)
    assert 'non-finite' in parse_goal(force, 0.0, release, max_force=20.0)[1]


def test_gripper_result_stalled_is_at_rest_on_the_workpiece_and_reached_goal_stable():
    r = gripper_result(release=False, success=True, stable=True, at_rest=True, touching=True, stroke=0.01, effort=3.0)
    assert (r.position, r.effort, r.stalled, r.reached_goal) == (0.01, 3.0, True, True)
    r = gripper_result(release=False, success=False, stable=False, at_rest=True, touching=True, stroke=0.01, effort=3.0)
    assert r.stalled and not r.reached_goal                       # held but not stable
    r = gripper_result(release=False, success=False, stable=False, at_rest=True, touching=False, stroke=0.02, effort=3.0)
    assert not r.stalled                                          # closed on nothing
    r = gripper_result(release=False, success=False, stable=False, at_rest=False, touching=True, stroke=0.0, effort=3.0)
    assert not r.stalled                                          # still moving
    r = gripper_result(release=True, success=True, stable=False, at_rest=True, touching=False, stroke=0.0, effort=0.0)
    assert r.reached_goal and not r.stalled                       # open
    r = gripper_result(release=True, success=False, stable=False, at_rest=False, touching=False, stroke=0.0, effort=0.0)
    assert not r.reached_goal


# -- reasons -------------------------------------------------------------------------------------------
def finger(k, status, level=OK, f=(0.0, 0.0, 0.0, 0.0), considered=(False,) * 4, stable=False, message=''):
    return FingerResult(k, np.array(f, float), np.array(considered, bool), stable, 0.0, status, level,
                        message or f'finger {k}: ...', None, 1.0)


def grasp(*fingers, stable=False, message='m'):
    return GraspResult(list(fingers), stable, 'unknown', max(r.level for r in fingers), message, False)


def test_ejection_risk_names_the_contact_and_the_finger():
    v = grasp(finger(1, S_EJECTION_RISK, WARN, f=(0.2, 0.1, -0.0123, 0.5), considered=(1, 1, 1, 0)),
              finger(2, S_OK, considered=(1, 0, 0, 0), stable=True), finger(3, S_OK, considered=(1, 0, 0, 0), stable=True))
    assert failure_reason(v, [STALLED] * 3, [2.0] * 3) == 'ejection risk on f3 of finger 1 (f3 = -0.0123 N)'
    # an open contact's negative number is not named; with two below 0 both are
    v = grasp(finger(2, S_EJECTION_RISK, WARN, f=(-0.5, -0.1, 0.3, -9.0), considered=(1, 1, 1, 0)))
    assert finger_problems(v) == ['ejection risk on f1 and f2 of finger 2 (f1 = -0.5 N, f2 = -0.1 N)']


def test_a_stop_a_singular_and_an_undefined_finger_are_said_so():
    v = grasp(finger(1, S_OK, considered=(1, 0, 0, 0), stable=True),
              finger(2, S_UNDEFINED, WARN, considered=(1, 1, 0, 0)),
              finger(3, S_SINGULAR, ERROR, considered=(1, 1, 1, 1)))
    reason = failure_reason(v, [STALLED] * 3, [2.0] * 3)
    assert reason.startswith('finger 2 on its stop') and '; finger 3 in a singular configuration' in reason, reason
    v = grasp(finger(1, S_UNDEFINED, ERROR, message='finger 1: undefined configuration (loop 2)'))
    assert finger_problems(v) == ['finger 1: undefined configuration (loop 2)']


def test_no_contact_preload_and_not_held():
    empty = grasp(*(finger(k, S_NO_CONTACT, WARN) for k in (1, 2, 3)))
    assert failure_reason(empty, [CLOSED_EMPTY] * 3, [2.0] * 3) == 'no contact: nothing between the fingers'
    assert 'preload' in failure_reason(empty, [OPEN] * 3, [0.05] * 3)        # the fingers never moved
    one = grasp(finger(1, S_OK, considered=(1, 1, 0, 0), stable=True), finger(2, S_NO_CONTACT, WARN),
                finger(3, S_NO_CONTACT, WARN))
    assert failure_reason(one, [STALLED, CLOSED_EMPTY, CLOSED_EMPTY], [2.0] * 3) == (
        'not held: the workpiece is not touched by opposing fingers (only finger 1 touches it); '
        'fingers 2 and 3 closed on nothing')
    two = grasp(finger(1, S_NO_CONTACT, WARN), finger(2, S_OK, considered=(1, 0, 0, 0), stable=True),
                finger(3, S_OK, considered=(1, 0, 0, 0), stable=True))
    assert 'only fingers 2 and 3 touch it); finger 1 closed on nothing' in failure_reason(two, [STALLED] * 3, [2.0] * 3)


def test_phases_of_the_statuses():
    closing = grasp(finger(1, S_CLOSING), finger(2, S_OK), finger(3, S_OK))
    judged = grasp(finger(1, S_OK), finger(2, S_OK), finger(3, S_OK))
    assert motion_phase([CONTACT, STALLED, STALLED], closing) == CLOSING        # the monitor's "closing"
    assert motion_phase([CONTACT, STALLED, STALLED], judged) == SETTLING        # judged, still creeping
    assert motion_phase([MOVING, OPEN, OPEN], judged) == SETTLING
    assert motion_phase([STALLED, STALLED, CLOSED_EMPTY], judged) == HOLDING
    assert at_rest([OPEN, STALLED, CLOSED_EMPTY]) and not at_rest([OPEN, STALLED, CONTACT])
    assert not at_rest([MOVING, OPEN, OPEN])


# -- a goal on the simulated hand --------------------------------------------------------------------
def joint_state(st) -> tuple[list, list, list, list]:
    """The arrays of hand_sim's joint_states of state st (its publish())."""
    names, pos, vel, eff = [], [], [], []
    for i in range(3):
        names += [joint_name(i + 1, j) for j in JOINT_NAMES] + [joint_name(i + 1, 'actuator')]
        pos += [*st.q[i].tolist(), float(st.d0[i])]
        vel += [*st.qdot[i].tolist(), float(st.d0dot[i])]
        eff += [*st.torque[i].tolist(), float(st.f10[i])]
    return names, pos, vel, eff


class Hand:
    """HandSim of a scenario with the monitor hand_sim's action judges with, published every 10 ms."""

    def __init__(self, scenario: str, workpiece: Workpiece | None = None) -> None:
        sc = load_scenario(SCENARIOS / f'{scenario}.yaml')
        cfg = SimConfig(**sc.sim)
        self.sc = sc
        self.sim = HandSim(sc.params, cfg, sc.hand, workpiece or sc.workpiece)
        self.monitor = verdict_monitor(sc.params, sc.hand, cfg.stiffness, cfg.rest_offset)
        self.f10 = float(sc.f10_at(sc.hold_end - 0.01)[0])

    def drive(self, run: GraspRun, seconds: float, every: int = 10):
        """Step under the run's force, ``every`` ms between published states, until its outcome (or ``seconds``)."""
        feedback = []
        for _ in range(int(round(seconds / (every * 1e-3)))):
            st = self.sim.steps(np.array(run.force), 1e-3, every)
            verdict = judge(self.monitor, *joint_state(st), st.in_contact, st.position)
            fbs, out = run.update(st.t, st.f10, st.status, st.in_contact, verdict)
            feedback += fbs
            if out is not None:
                return feedback, out
        return feedback, None


@pytest.mark.parametrize('scenario,mode,f10', [('cylinder', 'cylindrical', None), ('sphere', 'spherical', 1.0),
                                               ('box', 'spherical', 1.0)])
def test_a_goal_closes_settles_and_holds_on_each_scenario(scenario, mode, f10):
    """At the scenario's force (the cylinder) or at 1 N (the sphere and the box: at their own 2 and 3 N
    fingers interpenetrate, the test below)."""
    hand = Hand(scenario)
    hand.f10 = f10 or hand.f10
    run = GraspRun(GraspGoal((hand.f10,) * 3, 5.0), hand.sim.t)
    feedback, out = hand.drive(run, 5.0)
    assert out is not None and out.end == SUCCEEDED and out.success and out.stable, out and out.reason
    assert run.phases == [CLOSING, SETTLING, HOLDING] and feedback[-1].phase == HOLDING
    assert out.grasp_mode == mode and out.reason == f'grasped, {mode}: all fingers stable'
    assert 0.1 < out.time_to_rest < 2.0 and out.status == [STALLED] * 3
    assert feedback[-1].contacts_closed == [int(n) for n in hand.sim.state.in_contact.sum(1)]
    assert all(m > 0 for m in feedback[-1].margin)
    # the force stays on: a second goal with the same force holds at once
    again = GraspRun(GraspGoal((hand.f10,) * 3, 5.0), hand.sim.t)
    feedback, out = hand.drive(again, 0.1)
    # at rest and stable on its first state, past a tiny timeout: it succeeds (the timeout is for getting there)
    quick = GraspRun(GraspGoal((hand.f10,) * 3, 0.005), hand.sim.t)
    assert hand.drive(quick, 0.1)[1].end == SUCCEEDED
    assert out.end == SUCCEEDED and again.phases == [HOLDING] and out.time_to_rest == pytest.approx(0.01)
    # then a release opens the hand: releasing until every finger is open at rest
    release = GraspRun(GraspGoal((0.0,) * 3, 5.0), hand.sim.t)
    feedback, out = hand.drive(release, 5.0)
    assert out.end == SUCCEEDED and out.reason == 'released: the hand is open' and release.phases == [RELEASING]
    assert np.abs(hand.sim.state.q - hand.sim.q_rest).max() < 1e-3 and not out.stable


@pytest.mark.parametrize('scenario,links', [('sphere', 'finger 2 distal x finger 3 distal'),
                                            ('box', 'finger 1 ')])
def test_a_goal_whose_fingers_interpenetrate_at_rest_aborts_naming_the_links(scenario, links):
    """Issue 19: at their own forces (2 N, 3 N) the distal phalanges reach across the sphere and the
    box and pass through another finger's links: every finger stable on its contacts, the goal aborted."""
    hand = Hand(scenario)
    run = GraspRun(GraspGoal((hand.f10,) * 3, 5.0), hand.sim.t)
    _, out = hand.drive(run, 5.0)
    assert out is not None and out.end == ABORTED and not out.success and not out.stable
    assert out.reason.startswith(f'fingers interpenetrate: {links}') and ' by ' in out.reason
    assert all(f.status == S_OK for f in out.verdict.fingers) and out.verdict.overlaps


def test_a_phase_between_two_published_states_comes_with_the_next_one():
    """A loaded machine publishes rarely (hand_sim steps the time it missed at once): 200 ms between states
    on the cylinder skips settling; it is reported, with the state at rest, before holding."""
    hand = Hand('cylinder')
    run = GraspRun(GraspGoal((hand.f10,) * 3, 5.0), hand.sim.t)
    feedback, out = hand.drive(run, 5.0, every=200)
    assert out.end == SUCCEEDED and [fb.phase for fb in feedback] == [CLOSING, SETTLING, HOLDING]
    assert feedback[1].finger_status == feedback[2].finger_status == [STALLED] * 3       # the same state


def test_nothing_between_the_fingers_fails_with_no_contact():
    hand = Hand('sphere', Workpiece.make('sphere', [0.004], [0.0, 0.0, 0.01, 0.0, 0.0, 0.0]))
    run = GraspRun(GraspGoal((2.0,) * 3, 5.0), hand.sim.t)
    _, out = hand.drive(run, 5.0)
    assert out.end == ABORTED and not out.success and out.reason == 'no contact: nothing between the fingers'
    assert out.status == [CLOSED_EMPTY] * 3 and out.time_to_rest > 0 and HOLDING not in run.phases


def test_a_goal_not_at_rest_within_its_timeout_is_aborted_saying_which_fingers_move():
    hand = Hand('box')
    run = GraspRun(GraspGoal((hand.f10,) * 3, 0.3), hand.sim.t)
    _, out = hand.drive(run, 1.0)
    assert out.end == ABORTED and out.reason.startswith('timeout: not at rest after 0.3 s (finger 1 ')
    assert out.time_to_rest == -1.0 and 0.3 <= hand.sim.t <= 0.3 + 0.0101     # the first state past the timeout


def test_cancel_releases_and_ends_canceled_once_the_hand_is_open():
    hand = Hand('sphere')
    run = GraspRun(GraspGoal((hand.f10,) * 3, 5.0), hand.sim.t)
    hand.drive(run, 0.05)
    assert run.outcome is None and run.phases == [CLOSING]
    run.cancel()
    assert run.force == (0.0, 0.0, 0.0)
    feedback, out = hand.drive(run, 5.0)
    assert out.end == CANCELED and not out.success and out.reason == 'canceled: the hand is open'
    assert {fb.phase for fb in feedback} == {RELEASING}
    assert np.abs(hand.sim.state.q - hand.sim.q_rest).max() < 1e-3


def test_states_from_before_the_goal_s_force_are_not_judged_and_stop_aborts():
    hand = Hand('cylinder')
    st = hand.sim.steps(np.zeros(3), 1e-3, 10)                 # the open hand at rest, no force
    verdict = judge(hand.monitor, *joint_state(st), st.in_contact, st.position)
    run = GraspRun(GraspGoal((hand.f10,) * 3, 5.0), st.t)
    assert run.update(st.t, st.f10, st.status, st.in_contact, verdict) == ([], None)     # t <= t0
    assert run.update(st.t, [hand.f10] * 3, st.status, st.in_contact, verdict) == ([], None)  # t0 itself, its force
    assert run.update(st.t + 0.01, st.f10, st.status, st.in_contact, verdict) == ([], None)  # not its force
    assert run.outcome is None
    out = run.stop('preempted by a new goal')
    assert (out.end, out.success, out.reason, out.verdict) == (ABORTED, False, 'preempted by a new goal', None)
    assert run.stop('later') is out and run.update(st.t + 1, [hand.f10] * 3, st.status, st.in_contact, verdict)[1] is out


def test_a_release_with_a_finger_still_closed_is_releasing_until_every_one_is_open():
    run = GraspRun(GraspGoal((0.0,) * 3, 5.0), 0.0)
    fb, out = run.update(0.01, (0.0,) * 3, [OPEN, STALLED, OPEN], np.zeros((3, 4), bool), grasp(finger(1, S_OK)))
    assert out is None and [f.phase for f in fb] == [RELEASING]


def test_a_finger_that_stays_faulted_aborts_the_goal_with_the_fault_s_reason():
    """ContactForces.STATUS_FAULT (the model flags the configuration, or the solver clipped a force) is not at
    rest: without this the goal stayed in settling until its timeout. Two states in a row with the other
    fingers at rest end it; one (an impact's force clipped, the box's closing) or others still moving do not."""
    why = 'finger 2: undefined configuration (lock): step refused'
    none = np.zeros((3, 4), bool)
    run = GraspRun(GraspGoal((2.0,) * 3, 5.0), 0.0)

    def state(t, status, force=2.0):
        return run.update(t, (force,) * 3, status, none, grasp(finger(1, S_OK)), [why])
    assert state(0.01, [MOVING, FAULT, MOVING])[1] is None
    assert state(0.02, [CONTACT, FAULT, MOVING])[1] is None                  # the others still move
    assert state(0.03, [CONTACT, CONTACT, STALLED])[1] is None               # the fault cleared: counted anew
    assert state(0.035, [STALLED, FAULT, STALLED], force=0.0) == ([], None)  # not the goal's force: not its state
    assert state(0.04, [STALLED, FAULT, STALLED])[1] is None                 # the first in a row
    fb, out = state(0.05, [STALLED, FAULT, STALLED])
    assert fb == [] and out is not None and (out.end, out.success, out.time_to_rest) == (ABORTED, False, -1.0)
    assert out.reason == f'fault: {why}' and out.status == [STALLED, FAULT, STALLED]
    assert state(0.06, [STALLED] * 3)[1] is out
    # a single faulted state does not end it; without hand_sim's words, the fingers; a release ends too
    release = GraspRun(GraspGoal((0.0,) * 3, 5.0), 0.0)
    assert release.update(0.01, (0.0,) * 3, [FAULT, OPEN, OPEN], none, grasp(finger(1, S_OK)))[1] is None
    assert release.update(0.02, (0.0,) * 3, [MOVING, OPEN, OPEN], none, grasp(finger(1, S_OK)))[1] is None
    for t in (0.03, 0.04):
        out = release.update(t, (0.0,) * 3, [FAULT, OPEN, FAULT], none, grasp(finger(1, S_OK)))[1]
    assert out.end == ABORTED and out.reason.startswith('fault: fingers 1 and 3 faulted (ContactForces.STATUS_FAULT')
    # not at rest within the timeout, a finger faulted: said so
    late = GraspRun(GraspGoal((2.0,) * 3, 0.1), 0.0)
    out = late.update(0.2, (2.0,) * 3, [MOVING, FAULT, MOVING], none, grasp(finger(1, S_OK)), [why])[1]
    assert out.reason == 'timeout: not at rest after 0.1 s (finger 1 still moving, finger 2 faulted, finger 3 still moving)'


def test_an_exact_zero_force_is_no_ejection_risk():
    from hand_grasp.action.session import _ejection
    assert _ejection(1, np.array([0.0, 0.2, -0.01, 0.3]), np.ones(4, bool)) == 'ejection risk on f3 of finger 1 (f3 = -0.01 N)'


def test_the_core_imports_no_ros():
    """hand_grasp.action is numpy only: the node (nodes/grasp_action.py) is its ROS edge."""
    import subprocess
    import sys
    code = 'import sys, hand_grasp.action.goal, hand_grasp.action.session\nprint("\\n".join(sys.modules))'
    r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    mods = set(r.stdout.split())
    assert not {m for m in mods if m.split('.')[0] in ('rclpy', 'hand_grasp_msgs', 'action_msgs')}, sorted(mods)

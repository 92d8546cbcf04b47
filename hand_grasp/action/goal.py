"""Goals of the Grasp action and of control_msgs' GripperCommand, as plain values (no ROS), SI.

A goal is refused with a reason a person can read (the words of hand.actuator_force_problem for the
force); a GripperCommand goal maps onto a Grasp goal with one function (:func:`gripper_goal`) and a
Grasp outcome back onto GripperCommand's result (:func:`gripper_result`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from hand_grasp.hand import N_FINGERS, actuator_force_problem

#: s of simulated time a goal may take to come to rest when its timeout is 0 (hand_sim's grasp_timeout)
DEFAULT_TIMEOUT = 10.0
#: s, the longest timeout accepted
MAX_TIMEOUT = 3600.0


@dataclass(frozen=True)
class GraspGoal:
    """A valid goal: the actuator force of each finger (N, (3,)) and the time it may take (s)."""

    force: tuple[float, float, float]
    timeout: float

    @property
    def release(self) -> bool:
        """True when the goal opens the hand (no force on any finger)."""
        return not any(f > 0.0 for f in self.force)


def goal_problem(force: Sequence[float], timeout: float, release: bool, max_force: float) -> str:
    """Why a Grasp goal (force N, 1 or 3 values; timeout s; release) is refused, '' when it is valid.
    ``max_force`` (N) is hand_sim's max_actuator_force; with ``release`` the force is not used."""
    if not (isinstance(timeout, (int, float)) and math.isfinite(timeout) and 0.0 <= timeout <= MAX_TIMEOUT):
        return f'timeout must be a number of seconds in [0, {MAX_TIMEOUT:g}] (0: the default), got {timeout!r}'
    if release:
        return ''
    problem = actuator_force_problem(list(force), max_force)
    return problem.replace('actuator_force', 'force', 1)


def parse_goal(force: Sequence[float], timeout: float, release: bool, *, max_force: float,
               default_timeout: float = DEFAULT_TIMEOUT) -> tuple[GraspGoal | None, str]:
    """(the goal, '') of a valid Grasp goal, (None, reason) of an invalid one (:func:`goal_problem`).
    A timeout of 0 s is ``default_timeout``; ``release`` or a force of 0 on every finger opens the hand."""
    problem = goal_problem(force, timeout, release, max_force)
    if problem:
        return None, problem
    values = [0.0] * N_FINGERS if release else [float(x) for x in force]
    if len(values) == 1:
        values = values * N_FINGERS
    return GraspGoal(tuple(values), float(timeout) if timeout > 0 else float(default_timeout)), ''


def gripper_goal(position: float, max_effort: float, *, open_position: float,
                 nominal_force: float) -> tuple[list[float], bool]:
    """(force N, release) of a control_msgs/GripperCommand goal (position, max_effort N).

    position <= ``open_position`` releases the hand; above it the hand closes with max_effort as the
    actuator force of every finger (max_effort <= 0, "no limit given": ``nominal_force``, finger.f10).
    The force is validated afterwards as any Grasp goal's (:func:`parse_goal`): a NaN or too large
    max_effort is refused there."""
    if not position > open_position:        # a NaN position is no closing request either
        return [0.0], True
    effort = float(max_effort)
    return [effort if not effort <= 0.0 else float(nominal_force)], False


@dataclass(frozen=True)
class GripperResult:
    """control_msgs/GripperCommand's result fields."""

    position: float         # m, the actuator stroke from the open hand (mean over the fingers)
    effort: float           # N, the actuator force applied (mean over the fingers)
    stalled: bool           # at rest on the workpiece (a contact closed)
    reached_goal: bool      # closing: the grasp is stable; release: the hand is open


def gripper_result(*, release: bool, success: bool, stable: bool, at_rest: bool, touching: bool,
                   stroke: float, effort: float) -> GripperResult:
    """GripperCommand's result of a Grasp outcome: stalled = at rest on the workpiece, reached_goal =
    stable (a release: the hand open, ``success``). ``stroke`` m and ``effort`` N are reported as they are."""
    reached = success if release else stable
    return GripperResult(float(stroke), float(effort), bool(at_rest and touching), bool(reached))

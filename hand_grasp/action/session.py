"""One Grasp goal from acceptance to result, without ROS: its phases (closing -> settling -> holding, or
releasing), when it ends, and the result's words; the verdict is stability_monitor's own (monitor.core).

hand_sim calls :meth:`GraspRun.update` with every state it publishes: the finger statuses it puts on
contact_forces (ContactForces.STATUS_*, sim.quasistatic.finger_status) and the monitor's verdict of
the same joint state and contacts (:func:`judge`, the calls stability_monitor makes on them). Times
are the simulator's (s of simulated time).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from hand_grasp.hand import LINK_THICKNESS, HandLayout
from hand_grasp.model import FingerParams
from hand_grasp.monitor.core import (S_CLOSING, S_EJECTION_RISK, S_NO_CONTACT, S_NO_DATA, S_SINGULAR,
                                     S_UNDEFINED, WARN, GraspResult, Monitor, MonitorConfig, parse_joint_state)
from hand_grasp.sim.quasistatic import CLOSED_EMPTY, CONTACT, FAULT, MOVING, OPEN, STALLED

from .goal import GraspGoal

CLOSING, SETTLING, HOLDING, RELEASING = 'closing', 'settling', 'holding', 'releasing'     # Grasp feedback phase
SUCCEEDED, ABORTED, CANCELED = 'succeeded', 'aborted', 'canceled'                         # how a goal ends
#: ContactForces.STATUS_* of a finger at rest
RESTING = (OPEN, STALLED, CLOSED_EMPTY)
_ORDER = (CLOSING, SETTLING, HOLDING)             # the phases of a closing goal, in their order
PREEMPTED_BY_GOAL = 'preempted by a new goal'
#: consecutive published states with a finger in ContactForces.STATUS_FAULT, the others at rest, that end a
#: goal (aborted with the fault's reason): one alone is an impact's force clipped to its bound (the box at
#: 1 and 3 N: one state at 60-70 ms), a refused step repeats its state
FAULT_STATES = 2
PREEMPTED_BY_TOPIC = 'preempted by actuator_force'


def verdict_monitor(params: FingerParams, hand: HandLayout, stiffness: Sequence[float],
                    rest_offset: Sequence[float], link_thickness: float = LINK_THICKNESS) -> Monitor:
    """A Monitor configured as stability_monitor is by default (criterion 'hand': the hand's return springs
    hand.stiffness N m/rad, hand.rest_offset rad; hand.link_thickness m; warn_margin, hysteresis,
    debounce, rest_speed and mode_threshold at their defaults), on the same finger and hand layout."""
    cfg = MonitorConfig(spring_stiffness=tuple(float(x) for x in stiffness),
                        spring_rest_offset=tuple(float(x) for x in rest_offset), link_thickness=float(link_thickness))
    return Monitor(params, cfg, hand=hand)


def judge(monitor: Monitor, names: Sequence[str], position: Sequence[float], velocity: Sequence[float],
          effort: Sequence[float], closed: np.ndarray, points: np.ndarray, prefix: str = '') -> GraspResult:
    """stability_monitor's verdict on one joint state (its arrays, as published) with the contacts of the
    contact_forces sent with it (closed bool (3, 4), points (3, 4, 3) m): the calls of
    StabilityMonitorNode.on_joint_state, parse_joint_state then Monitor.evaluate (grasp_verdict)."""
    parsed = parse_joint_state(names, position, velocity, effort, actuator_force=None,
                               nominal_f10=monitor.params.f10, ignore_unknown=False, prefix=prefix)
    return monitor.evaluate(parsed, closed, points)


def at_rest(status: Sequence[int]) -> bool:
    """Every finger at rest (ContactForces.STATUS_OPEN, STALLED or CLOSED_EMPTY)."""
    return all(int(s) in RESTING for s in status)


def motion_phase(status: Sequence[int], verdict: GraspResult) -> str:
    """closing while stability_monitor finds a finger closing (moving faster than its rest_speed with a contact
    open: "judged once at rest"), settling while it judges every finger but the simulator's fingers are not
    all at rest yet (ContactForces.STATUS_MOVING or CONTACT), holding at rest."""
    if any(r.status == S_CLOSING for r in verdict.fingers):
        return CLOSING
    if not at_rest(status):
        return SETTLING
    return HOLDING


def _ejection(k: int, f: np.ndarray, considered: np.ndarray) -> str:
    """'ejection risk on f3 of finger 1 (f3 = -0.0123 N)': the closed contacts below 0 N (else the lowest)."""
    idx = [n for n in range(4) if considered[n] and f[n] < 0.0]
    if not idx and considered.any():
        idx = [int(np.argmin(np.where(considered, f, np.inf)))]
    words = ' and '.join(f'f{n + 1}' for n in idx)
    values = ', '.join(f'f{n + 1} = {f[n]:.4g} N' for n in idx)
    return f'ejection risk on {words} of finger {k} ({values})'


def finger_problems(verdict: GraspResult) -> list[str]:
    """Each finger's reason not to call the grasp stable, in the words of the issue ('finger 2 on its stop',
    'ejection risk on f3 of finger 1 (...)'), from stability_monitor's statuses; [] when none."""
    out = []
    for r in verdict.fingers:
        if r.status == S_EJECTION_RISK:
            out.append(_ejection(r.finger, np.asarray(r.f), np.asarray(r.considered, bool)))
        elif r.status == S_UNDEFINED and r.level == WARN:      # the monitor's "presses it onto its stop"
            out.append(f'finger {r.finger} on its stop (the stop takes the load: its contact force is not determined)')
        elif r.status == S_SINGULAR:
            out.append(f'finger {r.finger} in a singular configuration (its contact forces are not determined)')
        elif r.status in (S_UNDEFINED, S_NO_DATA):
            out.append(r.message)
    return out


def failure_reason(verdict: GraspResult, status: Sequence[int], force: Sequence[float]) -> str:
    """Why a closing goal that came to rest did not give a stable grasp, for a person: the fingers'
    problems first, then 'no contact: nothing between the fingers', the springs' preload, or a part that
    opposing fingers do not hold."""
    problems = finger_problems(verdict)
    if problems:
        return '; '.join(problems)
    if verdict.overlaps:
        return verdict.message                  # 'fingers interpenetrate: finger 2 distal x ...'
    touching = [r.finger for r in verdict.fingers if np.asarray(r.considered, bool).any() and r.status != S_NO_DATA]
    if not touching:
        if all(int(s) == OPEN for s in status) and any(f > 0 for f in force):
            return (f'no contact: the fingers did not move (the force {max(force):g} N does not lift the springs\' '
                    'preload)')
        return 'no contact: nothing between the fingers'
    if any(r.status == S_CLOSING for r in verdict.fingers):
        return 'not at rest: ' + verdict.message
    empty = [r.finger for r in verdict.fingers if r.status == S_NO_CONTACT]
    tail = f'; {_fingers(empty)} closed on nothing' if empty else ''
    verb = 'touches' if len(touching) == 1 else 'touch'
    return f'not held: the workpiece is not touched by opposing fingers (only {_fingers(touching)} {verb} it){tail}'


def _fingers(ks: Sequence[int]) -> str:
    """'finger 1', 'fingers 2 and 3'."""
    if len(ks) == 1:
        return f'finger {ks[0]}'
    return 'fingers ' + ', '.join(str(k) for k in ks[:-1]) + f' and {ks[-1]}'


@dataclass
class Feedback:
    """Grasp feedback: phase, and per finger its ContactForces.STATUS_*, closed contacts (0..4), margin (N)."""

    phase: str
    finger_status: list[int]
    contacts_closed: list[int]
    margin: list[float]


@dataclass
class Outcome:
    """How a goal ended: SUCCEEDED, ABORTED or CANCELED, the result's fields and the verdict they come from."""

    end: str
    success: bool
    reason: str
    verdict: GraspResult | None
    time_to_rest: float              # s of simulated time from the goal to rest; -1: not at rest
    status: list[int] = field(default_factory=list)

    @property
    def stable(self) -> bool:
        return bool(self.verdict is not None and self.verdict.stable)

    @property
    def grasp_mode(self) -> str:
        return 'unknown' if self.verdict is None else self.verdict.grasp_mode


def feedback_of(phase: str, status: Sequence[int], closed: np.ndarray, verdict: GraspResult) -> Feedback:
    """The feedback of one state: the finger statuses, each finger's closed contacts (closed (3, 4)), the
    monitor's margins."""
    return Feedback(phase, [int(s) for s in status], [int(n) for n in np.asarray(closed, bool).sum(axis=1)],
                    [float(r.margin) for r in verdict.fingers])


def fault_reason(status: Sequence[int], faults: Sequence[str] = ()) -> str:
    """'fault: finger 2: undefined configuration (...): step refused' of the FAULT fingers of ``status``
    (ContactForces.STATUS_FAULT), in hand_sim's words ``faults`` (sim.quasistatic.fault_text, its
    'hand_sim model' diagnostics) where given; '' when no finger is faulted."""
    faulted = [i + 1 for i, s in enumerate(status) if int(s) == FAULT]
    if not faulted:
        return ''
    return 'fault: ' + ('; '.join(faults) if faults else
                        f'{_fingers(faulted)} faulted (ContactForces.STATUS_FAULT: the model is not to be trusted there)')


def _still_moving(status: Sequence[int]) -> str:
    """'finger 2 still moving, finger 3 settling on the workpiece' of the fingers not at rest."""
    words = {MOVING: 'still moving', CONTACT: 'settling on the workpiece', FAULT: 'faulted'}
    return ', '.join(f'finger {i + 1} {words[int(s)]}' for i, s in enumerate(status) if int(s) in words) or 'at rest'


class GraspRun:
    """One accepted goal, from the simulated time ``t0`` at which its force is applied to its outcome.

    Closing: closing -> settling -> at rest (:func:`motion_phase`), then stability_monitor's verdict decides: stable is success
    (phase holding; the force stays on), anything else ends the goal, aborted with the reason. Releasing
    (a release goal, or a cancel): force 0 until every finger is open at rest. Not at rest within the
    goal's timeout: aborted, saying which fingers still move. A finger faulted (ContactForces.STATUS_FAULT)
    in FAULT_STATES consecutive states under the goal's force, the other fingers at rest, ends any goal,
    aborted with the fault's reason (a single faulted state is a contact force clipped to its bound at an
    impact, which the closing goes past)."""

    def __init__(self, goal: GraspGoal, t0: float) -> None:
        self.goal = goal
        self.t0 = float(t0)
        self.releasing = goal.release
        self.canceled = False
        self.phases: list[str] = []            # the phases of the feedback, each once, in order
        self.outcome: Outcome | None = None
        self._last: tuple[GraspResult, list[int]] | None = None
        self._faulted = 0                      # consecutive states of this goal with a FAULT finger

    @property
    def force(self) -> tuple[float, float, float]:
        """N, the actuator force this goal applies now (0 once releasing)."""
        return (0.0, 0.0, 0.0) if self.releasing else self.goal.force

    def cancel(self) -> None:
        """Cancel = release: the force goes to 0 and the goal ends (canceled) once the hand is open."""
        self.releasing = self.canceled = True

    def stop(self, reason: str) -> Outcome:
        """End the goal now, aborted with ``reason`` (preempted, reset), on the last state it saw."""
        if self.outcome is None:
            verdict, status = self._last if self._last else (None, [])
            self.outcome = Outcome(ABORTED, False, reason, verdict, -1.0, status)
        return self.outcome

    def update(self, t: float, f10: Sequence[float], status: Sequence[int], closed: np.ndarray,
               verdict: GraspResult, faults: Sequence[str] = ()) -> tuple[list[Feedback], Outcome | None]:
        """One published state: simulated time t (s), the actuator forces applied (N, (3,)), the finger
        statuses, the closed contacts (3, 4), the monitor's verdict of it and why its FAULT fingers are
        (sim.quasistatic.fault_text, for the reason of the abort). Returns the feedback of it
        (none for a state from before the goal's force acted; a phase that passed between two published
        states, which a loaded machine makes far apart, with the next one: closing -> holding gives settling
        and holding) and the outcome once the goal ends."""
        if self.outcome is not None:
            return [], self.outcome
        if t <= self.t0 or not np.allclose(f10, self.force, rtol=0.0, atol=1e-12):
            return [], None
        status = [int(s) for s in status]
        self._last = (verdict, status)
        fault = fault_reason(status, faults)
        self._faulted = self._faulted + 1 if fault else 0
        if fault and self._faulted >= FAULT_STATES and all(int(s) in RESTING or int(s) == FAULT for s in status):
            self.outcome = Outcome(ABORTED, False, fault, verdict, -1.0, status)
            return [], self.outcome
        phase, end = self._decide(t, status, verdict)
        if end is None and t - self.t0 > self.goal.timeout:
            end = Outcome(ABORTED, False, f'timeout: not at rest after {self.goal.timeout:g} s '
                          f'({_still_moving(status)})', verdict, -1.0, status)
        self.outcome = end
        if phase is None:
            return [], end
        new = [phase]
        if phase in _ORDER and self.phases and self.phases[-1] in _ORDER:
            i, j = _ORDER.index(self.phases[-1]), _ORDER.index(phase)
            new = list(_ORDER[i + 1:j + 1]) if j > i + 1 else new
        for p in new:
            if p not in self.phases:
                self.phases.append(p)
        return [feedback_of(p, status, closed, verdict) for p in new], end

    def _decide(self, t: float, status: list[int], verdict: GraspResult) -> tuple[str | None, Outcome | None]:
        """(phase of the feedback or None, outcome or None) of one state within the timeout."""
        rest = at_rest(status)
        if self.releasing:
            if not (rest and all(s == OPEN for s in status)):
                return RELEASING, None
            if self.canceled:
                return RELEASING, Outcome(CANCELED, False, 'canceled: the hand is open', verdict, t - self.t0, status)
            return RELEASING, Outcome(SUCCEEDED, True, 'released: the hand is open', verdict, t - self.t0, status)
        phase = motion_phase(status, verdict)
        if not rest:
            return phase, None
        if verdict.stable:
            return HOLDING, Outcome(SUCCEEDED, True, f'grasped, {verdict.grasp_mode}: {verdict.message}', verdict,
                                    t - self.t0, status)
        return None, Outcome(ABORTED, False, failure_reason(verdict, status, self.goal.force), verdict,
                             t - self.t0, status)

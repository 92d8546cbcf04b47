"""The monitor's reference path, as it was before issue 22: the oracle the fast path is tested against.

:func:`parse_joint_state_reference` parses the names by regex on every message and
:class:`ReferenceMonitor` evaluates in numpy and Python (criterion.evaluate / evaluate_closed,
links.locate, Monitor._judge). test_monitor_fast.py checks that monitor.core's compiled path gives the
same results, bit for bit; nothing else calls these.
"""
from __future__ import annotations

import math
import re
from typing import Sequence

import numpy as np

from hand_grasp.hand import N_FINGERS
from hand_grasp.model import evaluate, evaluate_closed, reason_name
from hand_grasp.model.limits import JOINT_NAMES, out_of_range
from hand_grasp.model.reasons import SINGULAR_MASK, Reason

from .core import (_JOINTS, ERROR, OK, S_NO_DATA, S_SINGULAR, S_UNDEFINED, WARN, FingerInput, GraspResult, Monitor,
                   ParsedState, finger_f10, grasp_verdict, joint_name)


def parse_joint_state_reference(names: Sequence[str], position: Sequence[float], velocity: Sequence[float],
                      effort: Sequence[float], *, actuator_force: Sequence[float] | None, nominal_f10: float,
                      ignore_unknown: bool = False, prefix: str = '') -> ParsedState:
    """Check a sensor_msgs/JointState's arrays and split them per finger.

    ``actuator_force`` is the last valid command (1 or 3 values) used when the state carries no
    actuator effort; without either the parameters' nominal f10 is used (and said so). The hand's
    joints are named ``prefix + finger_<i>_<joint>``; other names are unknown joints. Its own regex,
    not monitor.core.parse_joint_name: the oracle stays independent of the code it checks.
    """
    pattern = re.compile('^' + re.escape(prefix) + _JOINTS)
    n = len(names)
    problems: list[str] = []
    if len(position) != n:
        return ParsedState([FingerInput(None, 0.0, 'none', 'mismatched lengths') for _ in range(N_FINGERS)],
                           f'position has {len(position)} values for {n} names')
    for label, arr in (('velocity', velocity), ('effort', effort)):
        if len(arr) not in (0, n):
            return ParsedState([FingerInput(None, 0.0, 'none', 'mismatched lengths') for _ in range(N_FINGERS)],
                               f'{label} has {len(arr)} values for {n} names')
    refused = len(set(names)) != n
    if refused:
        dup = sorted({x for x in names if list(names).count(x) > 1})
        problems.append(f'duplicate joint names: {", ".join(dup)}')
    index: dict[tuple[int, str], int] = {}
    unknown = []
    for i, name in enumerate(names):
        m = pattern.match(name)
        if m and 1 <= int(m.group(1)) <= N_FINGERS:
            index[(int(m.group(1)), m.group(2))] = i
        else:
            unknown.append(name)
    if unknown and not ignore_unknown:
        problems.append(f'unknown joint names: {", ".join(unknown[:5])}' + (' ...' if len(unknown) > 5 else ''))
    if refused:                     # which of the two values would count? The whole state is refused
        return ParsedState([FingerInput(None, 0.0, 'none', problems[0]) for _ in range(N_FINGERS)],
                           '; '.join(problems))
    fingers = []
    for k in range(1, N_FINGERS + 1):
        missing = [joint_name(k, j, prefix) for j in JOINT_NAMES if (k, j) not in index]
        if missing:
            fingers.append(FingerInput(None, 0.0, 'none', f'missing joint(s) {", ".join(missing)}'))
            continue
        q = np.array([float(position[index[(k, j)]]) for j in JOINT_NAMES])
        bad = [joint_name(k, j, prefix) for j, v in zip(JOINT_NAMES, q) if not math.isfinite(v)]
        if bad:
            fingers.append(FingerInput(None, 0.0, 'none', f'non-finite position of {", ".join(bad)}'))
            continue
        f10, source = finger_f10(k, index, effort, actuator_force, nominal_f10)
        if not (math.isfinite(f10) and f10 >= 0.0):
            fingers.append(FingerInput(None, 0.0, source, f'invalid actuator force {f10!r} N ({source})'))
            continue
        qdot = np.array([float(velocity[index[(k, j)]]) for j in JOINT_NAMES]) if len(velocity) else None
        fingers.append(FingerInput(q, f10, source, qdot=qdot if qdot is not None and np.all(np.isfinite(qdot))
                                   else None))
    return ParsedState(fingers, '; '.join(problems))



class ReferenceMonitor(Monitor):
    """Monitor with the evaluation as it was before issue 22 (numpy and Python per joint state)."""

    def evaluate(self, state: ParsedState, contacts: np.ndarray | None = None,
                 positions: np.ndarray | None = None) -> GraspResult:
        """Criterion for every finger of ``state``.

        contacts: bool (3, 4) closed contacts, or None (unknown: all four considered, the paper's
        criterion); positions: the measured contact points (3, 4, 3) m in the hand frame, or None (the
        nominal locations k1..k4). With contacts known, each finger is judged on the contacts it has
        closed (model.evaluate_closed: they balance the joints they hold, with the springs when
        configured) once at rest: a finger still moving with a contact open is CLOSING, one at rest with a
        force commanded and no contact closed NO_CONTACT.
        """
        before = [t.level for t in self._tracks] + [self._grasp_level]
        considered = np.ones((N_FINGERS, 4), bool) if contacts is None else np.asarray(contacts, bool)
        usable = [fi.q is not None for fi in state.fingers]
        q = np.stack([fi.q if fi.q is not None else self._home.q for fi in state.fingers])
        f10 = np.array([fi.f10 for fi in state.fingers])
        free = np.ones((N_FINGERS, 4), bool)
        if contacts is not None:
            k = (self.contact_locations(q, np.asarray(positions, float), considered) if positions is not None
                 else self._k_nominal)
            free = self.free_joints(q)
            crit = evaluate_closed(self.params, q, considered, f10, k, self.spring_torque(q), free)
        else:
            crit = evaluate(self.params, q, f10)           # one vectorized call for the three fingers
        oor = out_of_range(self.params, q)
        loc = ('contact locations from contact_forces' if positions is not None and contacts is not None else
               'nominal contact locations' + ('' if contacts is not None else ', all four contacts (no contact_forces)'))
        results = []
        for i, fi in enumerate(state.fingers):
            res = self._finger_reference(i, fi, considered[i], q[i], crit, free[i], oor[i], loc, contacts is not None)
            res.level = self._report(i, res.level)
            results.append(res)
        moving = any(fi.qdot is not None and float(np.max(np.abs(fi.qdot))) > self.config.rest_speed
                     for fi in state.fingers)
        stable, level, message, overlaps = self._gate(*grasp_verdict(results, state.error), q, moving)
        self._grasp_level = level
        after = [t.level for t in self._tracks] + [self._grasp_level]
        return GraspResult(results, stable, self.grasp_mode(q, usable), level, message, before != after, overlaps)

    def _finger_reference(self, i: int, fi, cons: np.ndarray, q: np.ndarray, crit, free: np.ndarray,
                          oor: np.ndarray, loc: str, known: bool):
        """Finger i's result (before debounce) from the criterion ``crit`` of the three fingers."""
        k = i + 1
        if fi.q is None:
            return self._result(k, np.zeros(4), cons, S_NO_DATA, ERROR, f'finger {k}: invalid input: {fi.error}',
                                None, fi.f10)
        if oor.any():
            names = [f'{joint_name(k, j)} = {q[n]:.4f} rad outside [{self._limits[n, 0]:.4f}, '
                     f'{self._limits[n, 1]:.4f}]' for n, j in enumerate(JOINT_NAMES) if oor[n]]
            return self._result(k, np.zeros(4), cons, S_UNDEFINED, ERROR,
                                f'finger {k}: out-of-range angle: {"; ".join(names)}', q, fi.f10)
        if int(crit.reason[i]) == Reason.STOP_LOADED:
            stops = [joint_name(k, j) for n, j in enumerate(JOINT_NAMES) if not free[n]]
            return self._result(k, np.zeros(4), cons, S_UNDEFINED, WARN,
                                f'finger {k}: the workpiece presses it onto its stop ({", ".join(stops)}): '
                                f'the stop takes the load of a closed contact, whose force is not determined; {loc}',
                                q, fi.f10)
        if not crit.valid[i]:
            code = int(crit.reason[i])
            status = S_SINGULAR if code & SINGULAR_MASK and not code & ~SINGULAR_MASK else S_UNDEFINED
            word = 'singular' if status == S_SINGULAR else 'undefined'
            return self._result(k, np.zeros(4), cons, status, ERROR,
                                f'finger {k}: {word} configuration ({reason_name(code)})', q, fi.f10)
        moving = fi.qdot is not None and float(np.max(np.abs(fi.qdot))) > self.config.rest_speed
        return self._judge(i, crit.f[i], cons, q, fi.f10, f'f10 from {fi.f10_source}; {loc}', known=known,
                           moving=moving)

"""Live grasp-stability monitoring, without ROS: parse joint states, evaluate the model, keep levels.

The node (hand_grasp.nodes.stability_monitor) turns messages into :func:`parse_joint_state` calls
and :class:`Monitor` results into GraspStability and DiagnosticArray messages. Every number is SI.
"""
from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass, field
from typing import NamedTuple, Sequence

import numpy as np

from hand_grasp.model import FingerParams, home, kernel, reason_name
from hand_grasp.model.criterion import _PREFERRED_TABLE, COND_MAX
from hand_grasp.model.geometry import block, layout
from hand_grasp.model.links import lengths, links_from_points, locate
from hand_grasp.description.tree import ACTIVE, PASSIVE
from hand_grasp.model.limits import JOINT_NAMES, joint_limits
from hand_grasp.model.reasons import SINGULAR_MASK
from hand_grasp.hand import CLOSED_TOL, LINK_THICKNESS, N_FINGERS, THETA2_SIGNS, HandLayout
from hand_grasp.fingers import Overlap, OverlapCache, interpenetration_message

from . import step

# the hand's joints: the judged ones and (hand_grasp.description) the passive joints of the tree that
# hand_sim publishes too, for robot_state_publisher: known, not judged
_JOINTS = r'finger_(\d+)_(' + '|'.join((*ACTIVE, *PASSIVE)) + r')$'
_JOINT_NAME = re.compile(r'^(.*)' + _JOINTS)

# Levels, as diagnostic_msgs/DiagnosticStatus.
OK, WARN, ERROR, STALE = 0, 1, 2, 3
LEVEL_NAMES = {OK: 'OK', WARN: 'WARN', ERROR: 'ERROR', STALE: 'STALE'}

# FingerStability.status
S_OK, S_EJECTION_RISK, S_SINGULAR, S_UNDEFINED, S_NO_DATA, S_CLOSING, S_NO_CONTACT = 0, 1, 2, 3, 4, 5, 6

# what a result says of the contact locations, per step mode (M_NONE, M_NOMINAL, M_MEASURED)
_LOCATIONS = ('nominal contact locations, all four contacts (no contact_forces)', 'nominal contact locations',
              'contact locations from contact_forces')
_MODES = ('unknown', 'neutral', 'cylindrical', 'spherical')       # by step.G_*
#: by a contact bit mask (bit c: contact S(c+1)): the contacts' indices and their names joined
_BIT_INDICES = tuple(tuple(c for c in range(4) if m >> c & 1) for m in range(16))
_CLOSED_WORDS = tuple(', '.join(f'S{c + 1}' for c in idx) or 'none' for idx in _BIT_INDICES)
_reason_word = functools.lru_cache(maxsize=1024)(reason_name)       # by reason code (enum flags are slow)


def joint_name(finger: int, joint: str, prefix: str = '') -> str:
    """Joint name as hand_sim publishes it, e.g. finger_2_theta6 (with prefix left_: left_finger_2_theta6)."""
    return f'{prefix}finger_{finger}_{joint}'


class JointName(NamedTuple):
    """A hand joint's name taken apart: ``prefix + finger_<finger>_<joint>``."""

    prefix: str
    finger: int                     # 1..N_FINGERS
    joint: str                      # theta1, theta2, theta6, theta7 or actuator


def parse_joint_name(name: str, prefix: str | None = '') -> JointName | None:
    """The inverse of :func:`joint_name`: None for a name that is not one of the hand's joints (another
    prefix than ``prefix``, a finger outside 1..N_FINGERS, another joint); ``prefix`` None: any prefix.
    The one parser of joint names (the monitor's layouts, the bag figures of viz.recording)."""
    m = _JOINT_NAME.match(name)
    if m is None or (prefix is not None and m.group(1) != prefix) or not 1 <= int(m.group(2)) <= N_FINGERS:
        return None
    return JointName(m.group(1), int(m.group(2)), m.group(3))


@dataclass
class FingerInput:
    """One finger's measured state."""

    q: np.ndarray | None               # rad, (4,): theta1, theta2, theta6, theta7; None when unusable
    f10: float                         # N
    f10_source: str                    # 'effort', 'actuator_force' or 'nominal'
    error: str = ''                    # why the input is unusable ('' when usable)
    qdot: np.ndarray | None = None     # rad/s, (4,); None when the joint state carries no velocities


@dataclass
class ParsedState:
    fingers: list[FingerInput]
    error: str = ''                    # a problem of the whole message (lengths, unknown names)
    # the fingers' q and qdot rows at once (3, 4), as parse_joint_state read them (rows of unusable
    # fingers meaningless; qdot None without velocities); None: take them from ``fingers``
    q: np.ndarray | None = None
    qdot: np.ndarray | None = None


@dataclass(frozen=True)
class _Layout:
    """Where each finger's joints are in a JointState's arrays, for one list of names (resolved once)."""

    problem: str                        # duplicate and (unless ignored) unknown names; '' when none
    duplicate: str                      # 'duplicate joint names: ...' (the message is refused) or ''
    index: dict                         # (finger, joint) -> position in the arrays, as the regex found it
    q_index: tuple                      # per finger: int array (4,) into position/velocity, or None if missing
    missing: tuple                      # per finger: 'missing joint(s) ...' or ''
    block: np.ndarray                   # int (3, 4): q_index of every finger (0 for a missing one)


#: layouts by (names, prefix, ignore_unknown); a few distinct lists in practice (one per publisher)
_LAYOUTS: dict[tuple, _Layout] = {}
_LAYOUTS_MAX = 64


def joint_layout(names: Sequence[str], prefix: str = '', ignore_unknown: bool = False) -> _Layout:
    """The :class:`_Layout` of ``names``, from the cache or resolved by regex (then cached)."""
    key = (tuple(names), prefix, ignore_unknown)
    lay = _LAYOUTS.get(key)
    if lay is None:
        if len(_LAYOUTS) >= _LAYOUTS_MAX:
            _LAYOUTS.clear()
        lay = _LAYOUTS[key] = _resolve(key[0], prefix, ignore_unknown)
    return lay


def _duplicates(names: Sequence[str]) -> str:
    """'duplicate joint names: a, b' (each named once, sorted), or '' when every name is distinct."""
    if len(set(names)) == len(names):
        return ''
    return f'duplicate joint names: {", ".join(sorted({x for x in names if names.count(x) > 1}))}'


def _resolve(names: tuple[str, ...], prefix: str, ignore_unknown: bool) -> _Layout:
    duplicate = _duplicates(names)
    problems = [duplicate] if duplicate else []
    index: dict[tuple[int, str], int] = {}
    unknown = []
    for i, name in enumerate(names):
        j = parse_joint_name(name, prefix)
        if j is not None:
            index[(j.finger, j.joint)] = i
        else:
            unknown.append(name)
    if unknown and not ignore_unknown:
        problems.append(f'unknown joint names: {", ".join(unknown[:5])}' + (' ...' if len(unknown) > 5 else ''))
    q_index, missing = [], []
    for k in range(1, N_FINGERS + 1):
        gone = [joint_name(k, j, prefix) for j in JOINT_NAMES if (k, j) not in index]
        missing.append(f'missing joint(s) {", ".join(gone)}' if gone else '')
        q_index.append(None if gone else np.array([index[(k, j)] for j in JOINT_NAMES]))
    block = np.array([np.zeros(4, int) if i is None else i for i in q_index])
    return _Layout('; '.join(problems), duplicate, index, tuple(q_index), tuple(missing), block)


def _bad_lengths(n: int, position: Sequence[float], velocity: Sequence[float], effort: Sequence[float]) -> str:
    if len(position) != n:
        return f'position has {len(position)} values for {n} names'
    for label, arr in (('velocity', velocity), ('effort', effort)):
        if len(arr) not in (0, n):
            return f'{label} has {len(arr)} values for {n} names'
    return ''


def parse_joint_state(names: Sequence[str], position: Sequence[float], velocity: Sequence[float],
                      effort: Sequence[float], *, actuator_force: Sequence[float] | None, nominal_f10: float,
                      ignore_unknown: bool = False, prefix: str = '') -> ParsedState:
    """Check a sensor_msgs/JointState's arrays and split them per finger.

    ``actuator_force`` is the last valid command (1 or 3 values) used when the state carries no
    actuator effort; without either the parameters' nominal f10 is used (and said so). The hand's
    joints are named ``prefix + finger_<i>_<joint>``; other names are unknown joints. The names'
    layout is resolved once per distinct list (:func:`joint_layout`). A state with mismatched array
    lengths or naming a joint twice (which value would count?) is refused: every finger unusable.
    """
    bad = _bad_lengths(len(names), position, velocity, effort)
    if bad:
        return ParsedState([FingerInput(None, 0.0, 'none', 'mismatched lengths') for _ in range(N_FINGERS)], bad)
    lay = joint_layout(names, prefix, ignore_unknown)
    if lay.duplicate:
        return ParsedState([FingerInput(None, 0.0, 'none', lay.duplicate) for _ in range(N_FINGERS)], lay.problem)
    q_all = np.asarray(position, dtype=float)[lay.block]
    qdot_all = np.asarray(velocity, dtype=float)[lay.block] if len(velocity) else None
    finite = _finite_rows(q_all)
    moving_ok = [False] * N_FINGERS if qdot_all is None else _finite_rows(qdot_all)
    fingers = []
    for k in range(1, N_FINGERS + 1):
        if lay.q_index[k - 1] is None:
            fingers.append(FingerInput(None, 0.0, 'none', lay.missing[k - 1]))
            continue
        q = q_all[k - 1]
        if not finite[k - 1]:
            bad_j = [joint_name(k, j, prefix) for j, v in zip(JOINT_NAMES, q) if not math.isfinite(v)]
            fingers.append(FingerInput(None, 0.0, 'none', f'non-finite position of {", ".join(bad_j)}'))
            continue
        f10, source = finger_f10(k, lay.index, effort, actuator_force, nominal_f10)
        if not (math.isfinite(f10) and f10 >= 0.0):
            fingers.append(FingerInput(None, 0.0, source, f'invalid actuator force {f10!r} N ({source})'))
            continue
        fingers.append(FingerInput(q, f10, source, qdot=qdot_all[k - 1] if moving_ok[k - 1] else None))
    return ParsedState(fingers, lay.problem, q_all, qdot_all)


def _finite_rows(a: np.ndarray) -> list[bool]:
    """Per row of ``a`` (fingers, joints): every value finite (a finite sum of all says so at once)."""
    rows = a.tolist()
    if math.isfinite(sum(map(sum, rows))):
        return [True] * len(rows)
    return [all(map(math.isfinite, r)) for r in rows]


def finger_f10(k: int, index: dict, effort: Sequence[float], command: Sequence[float] | None,
               nominal: float) -> tuple[float, str]:
    """(f10 N, source) of finger k: its actuator joint's effort, else the command (1 or N_FINGERS
    values), else ``nominal``; ``index`` maps (finger, joint) to positions in ``effort``."""
    i = index.get((k, 'actuator'))
    if i is not None and len(effort) > i:
        return float(effort[i]), 'effort'
    if command:
        return float(command[0] if len(command) == 1 else command[k - 1]), 'actuator_force'
    return float(nominal), 'nominal'


@dataclass
class MonitorConfig:
    warn_margin: float = 0.0       # N: a considered f_i below this is WARN (f_i < 0: ejection risk)
    hysteresis: float = 0.01       # N: back to OK only when the margin exceeds warn_margin + hysteresis
    debounce: int = 1              # evaluations a new OK/WARN level must persist before it is reported
    stale_timeout: float = 1.0     # s without a joint state: STALE
    rest_speed: float = 0.01       # rad/s: a finger whose joints all move slower is at rest
    stop_tolerance: float = 1e-4   # rad: a joint this close to a joint limit rests on its stop
    # the return springs (N m/rad, theta1, 2, 6, 7) and their free angles minus home (rad), when the
    # criterion is to include them (the paper neglects them: None)
    spring_stiffness: tuple[float, float, float, float] | None = None
    spring_rest_offset: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    # m, hand.link_thickness: at rest, links of two fingers whose axes pass closer than this
    # interpenetrate (hand_grasp.fingers), and the grasp is not called stable
    link_thickness: float = LINK_THICKNESS


@dataclass
class FingerResult:
    finger: int
    f: np.ndarray                  # N, (4,) (zeros where not computed)
    considered: np.ndarray         # bool, (4,)
    stable: bool
    margin: float                  # N
    status: int                    # S_* (FingerStability)
    level: int                     # OK/WARN/ERROR/STALE (reported, after hysteresis and debounce)
    message: str
    q: np.ndarray | None
    f10: float


class _Outputs(NamedTuple):
    """One evaluation's step outputs, copied out of the reused buffers (per finger)."""

    f: np.ndarray            # N (3, 4)
    q: np.ndarray            # rad (3, 4)
    closed: np.ndarray       # bool (3, 4)
    case: list[int]
    reason: list[int]
    mode: int                # step.G_*
    closed_bits: list[int]
    low_bits: list[int]
    margin: list[float]
    threshold: list[float]
    stable: list[bool]
    moving: list[bool]
    f_list: list[list[float]]   # f as Python floats, rows per finger


def _outputs(buffers: tuple) -> _Outputs:
    """The step's outputs out of its buffers (step.new_buffers): three array copies, three lists."""
    fin, _, bin_, fout, bout, iout = buffers
    case, reason, mode, closed_bits, low_bits = iout.T.tolist()
    margin, threshold = fout[:, 4:6].T.tolist()
    stable, moving = bout[:, 12:14].T.tolist()
    f = fout[:, 0:4].copy()
    return _Outputs(f, fin[:, 0:4].copy(), bin_[:, 0:4].copy(), case, reason, mode[0], closed_bits, low_bits, margin,
                    threshold, stable, moving, f.tolist())


@dataclass
class _Track:
    level: int = STALE
    candidate: int = STALE
    count: int = 0


@dataclass
class GraspResult:
    fingers: list[FingerResult]
    stable: bool
    grasp_mode: str
    level: int
    message: str
    changed: bool                  # some reported level changed with this evaluation
    overlaps: list[Overlap] = field(default_factory=list)   # at rest: links of two fingers interpenetrating


#: the fingers that oppose each other: finger 1 faces fingers 2 and 3
_OPPOSED = ((0, 1), (0, 2))


def grasp_verdict(results: Sequence[FingerResult], error: str = '') -> tuple[bool, int, str]:
    """(stable, level, message) of the grasp from its fingers' results (README "Verdicts").

    stable only when the hand holds something: no finger closing (every one at rest), the workpiece
    touched (a contact considered, f10 > 0) by finger 1 and by finger 2 or 3, and every touching finger stable
    (the criterion met on its closed contacts) and judged OK; no invalid input. The level is the
    worst finger's (ERROR for an invalid message); the message never says "stable" of a grasp that
    is not."""
    # a finger touches with a contact considered and a force on it: with f10 = 0 nothing is squeezed
    # (before any contact_forces every contact is considered, at its nominal location)
    return _grasp_verdict(results, [bool(r.considered.any()) for r in results], error)


def _grasp_verdict(results: Sequence[FingerResult], considered: Sequence[bool], error: str) -> tuple[bool, int, str]:
    """:func:`grasp_verdict` with whether each finger considers a contact given (from the step's bits)."""
    touching = [c and r.status != S_NO_DATA and r.f10 > 0.0 for c, r in zip(considered, results)]
    closing = any(r.status == S_CLOSING for r in results)
    held = any(touching[a] and touching[b] for a, b in _OPPOSED)
    judged = all(r.stable and r.status == S_OK for r, t in zip(results, touching) if t)
    stable = held and judged and not closing and not error and all(r.level == OK for r in results)
    level = max(r.level for r in results)
    msgs = [r.message for r in results if r.level != OK]
    if error:
        level = ERROR
        msgs.insert(0, f'invalid joint state: {error}')
    if msgs:
        return stable, level, '; '.join(msgs)
    if stable:
        return True, level, 'all fingers stable'
    if closing:
        return False, level, 'closing: judged once at rest'
    if not any(touching):
        return False, level, 'nothing held: no contact closed'
    return False, level, 'not held: the workpiece is not touched by opposing fingers'


def _open_held(k: int, f10: float, note: str) -> str:
    """The message of a finger at rest at its open posture with a force the springs' preload holds."""
    return f"finger {k}: open, f10 = {f10:.4g} N held by the springs' preload, no contact; {note}"


class Monitor:
    """Evaluates the paper's criterion per finger and keeps each finger's reported level.

    :meth:`evaluate` is one compiled call (monitor.step) per joint state; contact_locations,
    spring_torque, free_joints, _judge and grasp_mode are the numpy/Python forms of the same steps, which
    the reference path (monitor/reference.py) the tests compare it with still uses."""

    def __init__(self, params: FingerParams, config: MonitorConfig, *, mode_threshold: float = 0.05,
                 hand: HandLayout = HandLayout()) -> None:
        self.params = params
        self._block = block(params)                    # the kernel's parameter block, once
        self.G, self.R = hand.bases(params)
        self._k_nominal = np.array([params.k1, params.k2, params.k3, params.k4])
        self.config = config
        self.mode_threshold = mode_threshold
        self._home = home(params)
        self._limits = joint_limits(params)
        self._tracks = [_Track() for _ in range(N_FINGERS)]
        self._grasp_level = STALE
        self._buffers = step.new_buffers(N_FINGERS)      # the compiled step's buffers, reused
        self._io = step.io_views(self._buffers)          # their named views
        self._setup_key: tuple | None = None
        self._packed: tuple = ()
        self._judge_row = np.zeros(4)
        self._overlaps = OverlapCache(params, hand)
        self._judge_set: tuple | None = None              # the judge row's values as _fill last wrote them

    # -- levels ---------------------------------------------------------------------------------
    def _report(self, i: int, raw: int) -> int:
        """Hysteresis is applied by the caller; here debounce: OK<->WARN must persist; ERROR is at once."""
        t = self._tracks[i]
        if raw in (ERROR, STALE) or t.level in (ERROR, STALE) or self.config.debounce <= 1:
            t.level, t.candidate, t.count = raw, raw, 0
            return raw
        if raw == t.level:
            t.candidate, t.count = raw, 0
            return raw
        if raw != t.candidate:
            t.candidate, t.count = raw, 0
        t.count += 1
        if t.count >= self.config.debounce:
            t.level, t.count = raw, 0
        return t.level

    # -- evaluation -----------------------------------------------------------------------------
    def contact_locations(self, q: np.ndarray, positions: np.ndarray, closed: np.ndarray) -> np.ndarray:
        """k (3, 4) m: measured contact points (hand frame, (3, 4, 3)) projected on their links at q;
        the nominal k where a contact is open."""
        pts, _, _, _ = kernel.run(self._block, q, full=True)
        local = np.einsum('fji,fkj->fki', self.R, positions - self.G[:, None])      # R^T (p - G)
        k = locate(links_from_points(self.params, pts), local)
        return np.where(closed, k, self._k_nominal)

    def spring_torque(self, q: np.ndarray) -> np.ndarray | None:
        """N m, (3, 4): the configured return springs' torques -K (q - q_free), None when not configured."""
        K = self.config.spring_stiffness
        if K is None:
            return None
        return -np.asarray(K, float) * (q - (self._home.q + np.asarray(self.config.spring_rest_offset, float)))

    def at_open_posture(self, q: np.ndarray) -> bool:
        """q (4,) rad within CLOSED_TOL of the open posture: the springs' free angles (home +
        spring_rest_offset) clipped to the stops."""
        q_open = np.clip(self._home.q + np.asarray(self.config.spring_rest_offset, float), self._limits[:, 0],
                         self._limits[:, 1])
        return bool(np.max(np.abs(np.asarray(q, float) - q_open)) <= CLOSED_TOL)

    def free_joints(self, q: np.ndarray) -> np.ndarray:
        """bool (3, 4): the joints of q (3, 4) rad farther than stop_tolerance from both their stops."""
        lim, tol = self._limits, self.config.stop_tolerance
        return (q > lim[:, 0] + tol) & (q < lim[:, 1] - tol)

    def _setup(self) -> tuple:
        """The compiled step's constants for the current config, as step.pack_setup (rebuilt when the
        stop tolerance or the springs change); its judge row is set by :meth:`_fill`."""
        cfg = self.config
        key = (cfg.stop_tolerance, cfg.spring_stiffness, tuple(cfg.spring_rest_offset))
        if self._setup_key != key:
            lim, tol = self._limits, cfg.stop_tolerance
            K = np.zeros(4) if cfg.spring_stiffness is None else np.asarray(cfg.spring_stiffness, float)
            rows = np.array([self._k_nominal, lengths(self.params), lim[:, 0], lim[:, 1], lim[:, 0] + tol,
                             lim[:, 1] - tol, -K, self._home.q + np.asarray(cfg.spring_rest_offset, float)], float)
            scalars = (float(cfg.spring_stiffness is not None), float(layout(self.params).actuator_sign),
                       float(COND_MAX), float(self._home.theta2))
            self._packed = step.pack_setup(self._block, G=self.G, R=self.R, joint_rows=rows, scalars=scalars,
                                           theta2_signs=np.asarray(THETA2_SIGNS, float), preferred=_PREFERRED_TABLE)
            self._judge_row = step.setup_views(self._packed).judge
            self._judge_set = None
            self._setup_key = key
        return self._packed

    def _fill(self, state: ParsedState, contacts: np.ndarray | None, positions: np.ndarray | None) -> int:
        """Copy the inputs into the step's buffers; the step's mode (step.M_*)."""
        io, cfg = self._io, self.config
        if state.q is not None:
            io.q[:] = state.q
        if state.qdot is not None:
            io.qdot[:] = state.qdot
        for i, fi in enumerate(state.fingers):
            usable = fi.q is not None
            io.usable[i] = usable
            if not usable:
                io.q[i] = self._home.q
            elif state.q is None:
                io.q[i] = fi.q
            io.f10[i] = fi.f10
            io.has_qdot[i] = fi.qdot is not None
            if fi.qdot is not None and state.qdot is None:
                io.qdot[i] = fi.qdot
            io.was_warn[i] = self._tracks[i].level == WARN
        w, h, r, m = cfg.warn_margin, cfg.hysteresis, cfg.rest_speed, self.mode_threshold
        last = self._judge_set      # the objects last written (equal values may differ: -0.0, NaN)
        if last is None or w is not last[0] or h is not last[1] or r is not last[2] or m is not last[3]:
            self._judge_row[:] = self._judge_set = (w, h, r, m)
        if contacts is None:
            io.closed[:] = True
            return step.M_NONE
        io.closed[:] = np.asarray(contacts, bool)
        if positions is None:
            return step.M_NOMINAL
        positions = np.asarray(positions, float)
        if positions.shape != (N_FINGERS, 4, 3) or not np.isfinite(positions).all():
            raise ValueError(f'contact positions must be {N_FINGERS * 4} finite points (3, 4, 3) m, '
                             f'got shape {positions.shape}')
        io.positions[:] = positions
        return step.M_MEASURED

    def evaluate(self, state: ParsedState, contacts: np.ndarray | None = None,
                 positions: np.ndarray | None = None) -> GraspResult:
        """Criterion for every finger of ``state``, in one compiled call (monitor.step).

        contacts: bool (3, 4) closed contacts, or None (unknown: all four considered, the paper's
        criterion); positions: the measured contact points (3, 4, 3) m in the hand frame, or None (the
        nominal locations k1..k4). With contacts known, each finger is judged on the contacts it has
        closed (model.evaluate_closed: they balance the joints they hold, with the springs when
        configured) once at rest: a finger still moving with a contact open is CLOSING, one at rest with a
        force commanded and no contact closed NO_CONTACT. The same results as the reference path
        (monitor/reference.py), bit for bit.
        """
        before = self._levels()
        setup = self._setup()
        mode = self._fill(state, contacts, positions)
        step.step(setup, self._buffers, mode)
        loc = _LOCATIONS[mode]
        out = _outputs(self._buffers)
        results = []
        for i, fi in enumerate(state.fingers):
            res = self._finger(i, fi, loc, out)
            res.level = self._report(i, res.level)
            results.append(res)
        stable, level, message = _grasp_verdict(results, [b != 0 for b in out.closed_bits], state.error)
        moving = stable and any(out.moving)
        stable, level, message, overlaps = self._gate(stable, level, message, out.q, moving)
        self._grasp_level = level
        return GraspResult(results, stable, _MODES[out.mode], level, message, before != self._levels(), overlaps)

    def _levels(self) -> list[int]:
        """The reported levels: the fingers', then the grasp's."""
        return [t.level for t in self._tracks] + [self._grasp_level]

    def _gate(self, stable: bool, level: int, message: str, q: np.ndarray,
              moving: bool) -> tuple[bool, int, str, list[Overlap]]:
        """grasp_verdict's (stable, level, message) and the overlaps: a stable grasp at rest (no finger
        faster than rest_speed) whose fingers interpenetrate at q (3, 4) rad is not stable (WARN, the
        links named); the overlaps from a cache per distinct q, not computed otherwise."""
        overlaps = self._overlaps(q, self.config.link_thickness) if stable and not moving else []
        if overlaps:
            return False, max(level, WARN), interpenetration_message(overlaps), overlaps
        return stable, level, message, overlaps

    def _finger(self, i: int, fi: FingerInput, loc: str, out: _Outputs) -> FingerResult:
        """Finger i's result from the step's outputs: status, level and message of its branch."""
        io, k = self._io, i + 1
        case, cons = out.case[i], out.closed[i]
        if case == step.C_NO_DATA:
            return self._result(k, np.zeros(4), cons, S_NO_DATA, ERROR, f'finger {k}: invalid input: {fi.error}',
                                None, fi.f10)
        q = out.q[i]
        if case == step.C_OUT_OF_RANGE:
            lim = self._limits
            names = [f'{joint_name(k, j)} = {q[n]:.4f} rad outside [{lim[n, 0]:.4f}, {lim[n, 1]:.4f}]'
                     for n, j in enumerate(JOINT_NAMES) if io.oor[i, n]]
            return self._result(k, np.zeros(4), cons, S_UNDEFINED, ERROR,
                                f'finger {k}: out-of-range angle: {"; ".join(names)}', q, fi.f10)
        note = f'f10 from {fi.f10_source}; {loc}'
        if case == step.C_STOP_LOADED:
            stops = [joint_name(k, j) for n, j in enumerate(JOINT_NAMES) if not io.free[i, n]]
            return self._result(k, np.zeros(4), cons, S_UNDEFINED, WARN,
                                f'finger {k}: the workpiece presses it onto its stop ({", ".join(stops)}): '
                                f'the stop takes the load of a closed contact, whose force is not determined; {loc}',
                                q, fi.f10)
        if case == step.C_INVALID:
            code = out.reason[i]
            status = S_SINGULAR if code & SINGULAR_MASK and not code & ~SINGULAR_MASK else S_UNDEFINED
            word = 'singular' if status == S_SINGULAR else 'undefined'
            return self._result(k, np.zeros(4), cons, status, ERROR,
                                f'finger {k}: {word} configuration ({_reason_word(code)})', q, fi.f10)
        return self._verdict(i, out, fi.f10, note)

    def _verdict(self, i: int, out: _Outputs, f10: float, note: str) -> FingerResult:
        """The judged branches (as :meth:`_judge` words them), from the step's case, margin and low forces."""
        k, case, cons, q, f = i + 1, out.case[i], out.closed[i], out.q[i], out.f[i]
        if case == step.C_RELEASED:
            what = 'opening' if out.moving[i] else 'open'
            return self._result(k, f, cons, S_OK, OK, f'finger {k}: {what}, no force; {note}', q, f10,
                                stable=True, margin=0.0)
        if case == step.C_CLOSING_FREE:
            return self._result(k, f, cons, S_CLOSING, OK, f'finger {k}: closing, no contact yet; {note}', q, f10)
        if case == step.C_OPEN_HELD:
            return self._result(k, f, cons, S_OK, OK, _open_held(k, f10, note), q, f10, stable=True, margin=0.0)
        if case == step.C_NO_CONTACT:
            return self._result(k, f, cons, S_NO_CONTACT, WARN, f'finger {k}: at rest with f10 = {f10:.4g} N '
                                f'and no contact closed: nothing grasped; {note}', q, f10)
        margin, stable, threshold = out.margin[i], out.stable[i], out.threshold[i]
        closed = _CLOSED_WORDS[out.closed_bits[i]]
        fl = out.f_list[i]
        low = [f'f{n + 1} = {fl[n]:.4g} N' for n in _BIT_INDICES[out.low_bits[i]]] if out.low_bits[i] else []
        if case == step.C_CLOSING_ON:
            lows = f', {", ".join(low)} low' if low else ''
            return self._result(k, f, cons, S_CLOSING, OK, f'finger {k}: closing on {closed}, margin {margin:.4g} N'
                                f'{lows}; {note}', q, f10, stable=False, margin=margin)
        if case == step.C_LOW:
            what = 'ejection risk' if not stable else f'margin below {threshold:.4g} N'
            return self._result(k, f, cons, S_EJECTION_RISK, WARN, f'finger {k}: {what}: {", ".join(low)}; {note}',
                                q, f10, stable=stable, margin=margin)
        return self._result(k, f, cons, S_OK, OK, f'finger {k}: stable on {closed}, margin {margin:.4g} N; {note}',
                            q, f10, stable=stable, margin=margin)

    def _judge(self, i: int, f: np.ndarray, cons: np.ndarray, q: np.ndarray, f10: float, note: str, *,
               known: bool = False, moving: bool = False) -> FingerResult:
        """The verdict on finger i's closed (``known``) or assumed (all four) contacts."""
        k = i + 1
        closed = ', '.join(f'S{n + 1}' for n in range(4) if cons[n]) or 'none'
        if not cons.any():
            if f10 <= 0.0:              # released: at rest, or the springs bringing it back to neutral
                what = 'opening' if moving else 'open'
                return self._result(k, f, cons, S_OK, OK, f'finger {k}: {what}, no force; {note}', q, f10,
                                    stable=True, margin=0.0)
            if moving:
                return self._result(k, f, cons, S_CLOSING, OK, f'finger {k}: closing, no contact yet; {note}', q, f10)
            if self.at_open_posture(q):      # a force the springs' preload still holds: ramping, or released
                return self._result(k, f, cons, S_OK, OK, _open_held(k, f10, note), q, f10, stable=True, margin=0.0)
            return self._result(k, f, cons, S_NO_CONTACT, WARN, f'finger {k}: at rest with f10 = {f10:.4g} N '
                                f'and no contact closed: nothing grasped; {note}', q, f10)
        margin = float(np.min(f[cons]))
        stable = bool(np.all(f[cons] >= 0.0))
        cfg = self.config
        was_warn = self._tracks[i].level == WARN
        threshold = cfg.warn_margin + (cfg.hysteresis if was_warn else 0.0)
        low = [f'f{n + 1} = {f[n]:.4g} N' for n in range(4) if cons[n] and f[n] < threshold]
        if known and moving and not cons.all():
            # the criterion is a static balance: while the finger moves, the damping and the impacts of
            # new contacts load it too, so it is judged once at rest
            lows = f', {", ".join(low)} low' if low else ''
            return self._result(k, f, cons, S_CLOSING, OK, f'finger {k}: closing on {closed}, margin {margin:.4g} N'
                                f'{lows}; {note}', q, f10, stable=False, margin=margin)
        if low:
            what = 'ejection risk' if not stable else f'margin below {threshold:.4g} N'
            return self._result(k, f, cons, S_EJECTION_RISK, WARN, f'finger {k}: {what}: {", ".join(low)}; {note}',
                                q, f10, stable=stable, margin=margin)
        return self._result(k, f, cons, S_OK, OK, f'finger {k}: stable on {closed}, margin {margin:.4g} N; {note}',
                            q, f10, stable=stable, margin=margin)

    @staticmethod
    def _result(k, f, cons, status, level, message, q, f10, *, stable=False, margin=0.0) -> FingerResult:
        return FingerResult(k, np.asarray(f, float), np.asarray(cons, bool), stable, margin, status, level,
                            message, q, f10)

    def grasp_mode(self, q: np.ndarray, usable: Sequence[bool]) -> str:
        """From theta2 of fingers 2 and 3 and the hand's THETA2_SIGNS (docs/sim.md)."""
        if not (usable[1] and usable[2]):
            return 'unknown'
        d = (q[1:3, 1] - self._home.theta2) * np.asarray(THETA2_SIGNS[1:3])
        if np.all(np.abs(d) < self.mode_threshold):
            return 'neutral'
        if np.all(d >= self.mode_threshold):
            return 'cylindrical'
        if np.all(d <= -self.mode_threshold):
            return 'spherical'
        return 'unknown'

    def stale(self, elapsed: float | None = None) -> GraspResult:
        """Every finger STALE: no joint state for ``elapsed`` s (more than stale_timeout), or none
        received yet (None)."""
        before = [t.level for t in self._tracks] + [self._grasp_level]
        why = 'no joint state received yet' if elapsed is None else f'no joint state for {elapsed:.2f} s'
        results = []
        for i in range(N_FINGERS):
            self._tracks[i] = _Track(STALE, STALE, 0)
            results.append(self._result(i + 1, np.zeros(4), np.zeros(4, bool), S_NO_DATA, STALE,
                                        f'finger {i + 1}: {why}', None, 0.0))
        self._grasp_level = STALE
        return GraspResult(results, False, 'unknown', STALE, why, before != [STALE] * 4)

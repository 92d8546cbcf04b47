"""A grasp as time series, from a bag or from a scenario run by the simulation core (no ROS node).

:class:`Recording` holds what hand_sim publishes (joint angles, actuator forces, contacts) and what
stability_monitor judges (per finger f, margin, status), all SI in the hand frame, times in s from
the start. :func:`from_bag` reads a rosbag2 bag (joint_states, contact_forces, grasp_stability,
markers for the workpiece); :func:`from_scenario` steps hand_grasp.sim and judges each sample with
hand_grasp.monitor as the nodes would (the monitor given the closed contacts and their points).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from hand_grasp.hand import N_FINGERS, HandLayout
from hand_grasp.model import FingerParams
from hand_grasp.model.limits import JOINT_NAMES
from hand_grasp.sim.workpiece import Workpiece

#: the bag topics read (relative to --namespace)
TOPICS = ('joint_states', 'contact_forces', 'grasp_stability', 'actuator_force', 'markers')


class RecordingError(ValueError):
    """A bag that holds no grasp to draw (no joint_states, ...): the message says what is missing."""


@dataclass
class Recording:
    """A grasp over time. n hand samples (joint_states), m verdicts (grasp_stability)."""

    name: str
    params: FingerParams
    hand: HandLayout
    workpiece: Workpiece | None       # None: unknown (a bag without markers and no --workpiece)
    t: np.ndarray                     # s, (n,), from the start
    q: np.ndarray                     # rad, (n, 3, 4)
    f10: np.ndarray                   # N, (n, 3)
    force: np.ndarray                 # N, (n, 3, 4) contact forces (0 where open or unknown)
    in_contact: np.ndarray            # bool, (n, 3, 4)
    position: np.ndarray              # m, (n, 3, 4, 3) contact points (NaN where unknown)
    normal: np.ndarray                # unit, (n, 3, 4, 3) force directions on the workpiece (NaN where unknown)
    vt: np.ndarray                    # s, (m,) times of the verdicts (the joint states they judged)
    f: np.ndarray                     # N, (m, 3, 4) the model's f_i
    considered: np.ndarray            # bool, (m, 3, 4)
    margin: np.ndarray                # N, (m, 3)
    status: np.ndarray                # (m, 3) FingerStability status
    phases: list[tuple[str, float, float]] = field(default_factory=list)   # (phase, start s, end s), scenarios
    source: str = ''

    def grasp_ends(self) -> list[int]:
        """Sample indices where each grasp ends: for every run of samples with some f10 > 0, the last
        sample at that run's largest f10 (the end of the hold, before a release)."""
        on = np.max(self.f10, axis=1) > 0
        ends = []
        i = 0
        while i < len(on):
            if not on[i]:
                i += 1
                continue
            j = i
            while j + 1 < len(on) and on[j + 1]:
                j += 1
            top = np.max(self.f10[i:j + 1])
            at_top = np.nonzero(np.max(self.f10[i:j + 1], axis=1) >= top * (1 - 1e-9))[0]
            ends.append(i + int(at_top[-1]))
            i = j + 1
        return ends

    def sample_at(self, time: float) -> int:
        """Index of the last sample at or before ``time`` (s); ValueError outside the recording."""
        if not len(self.t) or time < self.t[0] - 1e-9 or time > self.t[-1] + 1e-9:
            span = f'[{self.t[0]:.3f}, {self.t[-1]:.3f}] s' if len(self.t) else 'empty'
            raise ValueError(f'time {time:g} s is outside the recording {span}')
        return int(np.searchsorted(self.t, time + 1e-9, side='right') - 1)


# -- from a scenario ------------------------------------------------------------------------------------
def from_scenario(scn, rate: float = 100.0, sim_rate: float = 1000.0,
                  progress: Callable[[float, str, object, object], None] | None = None) -> Recording:
    """Run scenario ``scn`` (hand_grasp.scenario.Scenario) in the simulation core, sampled at ``rate``
    Hz (hand_sim's publish_rate) with steps of 1/``sim_rate`` s; each sample judged by the monitor
    core with its default parameters (warn_margin 0 N, ...), given the closed contacts and their points
    as stability_monitor is by contact_forces. ``progress(t, phase, state, result)`` is called at every
    sample."""
    from hand_grasp.monitor.core import Monitor, MonitorConfig, joint_name, parse_joint_state
    from hand_grasp.sim.quasistatic import HandSim, SimConfig

    sim = HandSim(scn.params, SimConfig(**scn.sim), scn.hand, scn.workpiece)
    mon = Monitor(scn.params, MonitorConfig(), hand=scn.hand)
    names = [joint_name(i, j) for i in range(1, N_FINGERS + 1) for j in (*JOINT_NAMES, 'actuator')]
    dt = 1.0 / sim_rate
    every = max(1, int(round(sim_rate / rate)))
    n_steps = int(round(scn.duration / dt))
    rows: dict[str, list] = {k: [] for k in ('t', 'q', 'f10', 'force', 'in', 'pos', 'nrm', 'f', 'cons', 'margin',
                                             'status')}
    for step in range(n_steps + 1):
        if step:
            sim.step(np.asarray(scn.f10_at((step - 1) * dt)), dt)
        if step % every and step != n_steps:
            continue
        st = sim.state
        pos = np.concatenate([st.q, st.d0[:, None]], 1).ravel()
        eff = np.concatenate([st.torque, st.f10[:, None]], 1).ravel()
        parsed = parse_joint_state(names, pos.tolist(), [], eff.tolist(), actuator_force=None,
                                   nominal_f10=scn.params.f10)
        res = mon.evaluate(parsed, st.in_contact, st.position)
        for k, v in (('t', st.t), ('q', st.q), ('f10', st.f10), ('force', st.force), ('in', st.in_contact),
                     ('pos', st.position), ('nrm', st.normal), ('f', [r.f for r in res.fingers]),
                     ('cons', [r.considered for r in res.fingers]), ('margin', [r.margin for r in res.fingers]),
                     ('status', [r.status for r in res.fingers])):
            rows[k].append(np.array(v, copy=True))
        if progress is not None:
            progress(st.t, scn.phase_at(max(st.t - dt / 2, 0.0)), st, res)
    t = np.array(rows['t'])
    bounds, start = [], 0.0
    for p, d in scn.durations.items():               # the phases in order (hand_grasp.scenario.PHASES)
        if d > 0:
            bounds.append((p, start, start + d))
        start += d
    return Recording(scn.name, scn.params, scn.hand, scn.workpiece, t, np.array(rows['q']), np.array(rows['f10']),
                     np.array(rows['force']), np.array(rows['in']), np.array(rows['pos']), np.array(rows['nrm']),
                     t.copy(), np.array(rows['f']), np.array(rows['cons']), np.array(rows['margin']),
                     np.array(rows['status'], int), bounds, source=f'scenario {scn.path}')


# -- from a bag -----------------------------------------------------------------------------------------
def _topic(ns: str, name: str) -> str:
    ns = ns.strip('/')
    return f'/{ns}/{name}' if ns else f'/{name}'


def _stamp(header) -> int:
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def workpiece_from_markers(markers) -> Workpiece | None:
    """The workpiece of the last hand_sim MarkerArray that shows one (ns 'workpiece'), or None."""
    from visualization_msgs.msg import Marker
    for arr in reversed(markers):
        for m in arr.markers:
            if m.ns != 'workpiece':
                continue
            if m.action == Marker.DELETE:
                return Workpiece.make('none')
            if m.action != Marker.ADD:
                continue
            o, p, s = m.pose.orientation, m.pose.position, m.scale
            x, y, z, w = o.x, o.y, o.z, o.w
            roll = float(np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)))
            pitch = float(np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0)))
            yaw = float(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
            pose = (p.x, p.y, p.z, roll, pitch, yaw)
            if m.type == Marker.SPHERE:
                return Workpiece.make('sphere', [s.x / 2], pose)
            if m.type == Marker.CYLINDER:
                return Workpiece.make('cylinder', [s.x / 2, s.z], pose)
            if m.type == Marker.CUBE:
                return Workpiece.make('box', [s.x, s.y, s.z], pose)
    return None


def _hand_sample(msg, prefix: str | None, command: list | None) -> tuple[np.ndarray, np.ndarray]:
    """q (3, 4) rad and f10 (3,) N of a JointState ``msg``, its joints named as the monitor parses them
    (monitor.core.parse_joint_name, ``prefix`` None: any); f10 as the monitor takes it (finger_f10:
    the actuator's effort, else ``command``, the last actuator_force before it, else 0); joints absent 0."""
    from hand_grasp.monitor.core import finger_f10, parse_joint_name
    q = np.zeros((N_FINGERS, 4))
    index = {}
    for j, name in enumerate(msg.name):
        jn = parse_joint_name(name, prefix)
        if jn is None:
            continue
        index[(jn.finger, jn.joint)] = j
        if jn.joint in JOINT_NAMES:          # the passive joints of the robot description: not drawn from here
            q[jn.finger - 1, JOINT_NAMES.index(jn.joint)] = msg.position[j]
    if command is not None and len(command) not in (1, N_FINGERS):
        command = None                  # a malformed command: ignored, as the monitor ignores it
    f10 = [finger_f10(k, index, msg.effort, command, 0.0)[0] for k in range(1, N_FINGERS + 1)]
    return q, np.array(f10)


def from_bag(bag_dir: str | Path, params: FingerParams, hand: HandLayout, *, namespace: str = '',
             workpiece: Workpiece | None = None, prefix: str | None = None) -> Recording:
    """Read a bag recorded from hand_sim and stability_monitor (``namespace``: their namespace).

    params, hand: the design and layout the bag was recorded with (not in the bag; they place the
    links from the joint angles). The contacts are taken from contact_forces as recorded: a joint state
    gets the contact_forces of its own stamp (hand_sim stamps both alike); when the bag holds
    contact_forces, a joint state without the one of its stamp (recorded before the recorder
    subscribed to contact_forces, or after it stopped) is left out. workpiece: else the last one shown
    on markers, else None. prefix: the joints' prefix (hand_sim's joint_prefix); None: any.
    """
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64MultiArray
    from visualization_msgs.msg import MarkerArray

    from hand_grasp.bag import open_bag
    from hand_grasp_msgs.msg import ContactForces, GraspStability

    bag = open_bag(bag_dir)
    names = {k: _topic(namespace, k) for k in TOPICS}
    types = {'joint_states': JointState, 'contact_forces': ContactForces, 'grasp_stability': GraspStability,
             'actuator_force': Float64MultiArray, 'markers': MarkerArray}
    msgs: dict[str, list] = {k: [] for k in TOPICS}
    topic_key = {v: k for k, v in names.items()}
    for m in bag.messages([t for t in names.values() if t in bag.topics]):
        k = topic_key[m.topic]
        msgs[k].append((m.log_time, deserialize_message(m.data, types[k])))
    if not msgs['joint_states']:
        raise RecordingError(f'{bag_dir}: no {names["joint_states"]} messages '
                             f'(topics: {", ".join(sorted(bag.topics))})')
    # joint states, in stamp order
    cf = {_stamp(c.header): c for _, c in msgs['contact_forces']}
    js = sorted((x for x in msgs['joint_states'] if not cf or _stamp(x[1].header) in cf),
                key=lambda x: _stamp(x[1].header))
    if not js:
        raise RecordingError(f'{bag_dir}: no {names["joint_states"]} message has the {names["contact_forces"]} of '
                             'its stamp')
    t0 = _stamp(js[0][1].header)
    commands = [(lt, list(c.data)) for lt, c in msgs['actuator_force']]
    n = len(js)
    t = np.empty(n)
    q = np.zeros((n, N_FINGERS, 4))
    f10 = np.zeros((n, N_FINGERS))
    force = np.zeros((n, N_FINGERS, 4))
    in_contact = np.zeros((n, N_FINGERS, 4), bool)
    position = np.full((n, N_FINGERS, 4, 3), np.nan)
    normal = np.full((n, N_FINGERS, 4, 3), np.nan)
    ci = 0
    for r, (log_time, msg) in enumerate(js):
        stamp = _stamp(msg.header)
        t[r] = (stamp - t0) * 1e-9
        while ci < len(commands) and commands[ci][0] <= log_time:
            ci += 1
        q[r], f10[r] = _hand_sample(msg, prefix, commands[ci - 1][1] if ci else None)
        for c in cf[stamp].contacts if cf else []:
            if 1 <= c.finger <= N_FINGERS and 1 <= c.contact <= 4:
                i, kk = c.finger - 1, c.contact - 1
                force[r, i, kk] = c.normal_force
                in_contact[r, i, kk] = c.in_contact
                position[r, i, kk] = (c.position.x, c.position.y, c.position.z)
                normal[r, i, kk] = (c.normal.x, c.normal.y, c.normal.z)
    gs = sorted(((_stamp(g.header), g) for _, g in msgs['grasp_stability']), key=lambda x: x[0])
    m = len(gs)
    vt = np.array([(s - t0) * 1e-9 for s, _ in gs])
    f = np.zeros((m, N_FINGERS, 4))
    considered = np.zeros((m, N_FINGERS, 4), bool)
    margin = np.zeros((m, N_FINGERS))
    status = np.zeros((m, N_FINGERS), int)
    for r, (_, g) in enumerate(gs):
        for x in g.fingers:
            if 1 <= x.finger <= N_FINGERS:
                i = x.finger - 1
                f[r, i] = list(x.f)
                considered[r, i] = list(x.contact_considered)
                margin[r, i] = x.margin
                status[r, i] = x.status
    if workpiece is None:
        workpiece = workpiece_from_markers([a for _, a in msgs['markers']])
    return Recording(Path(bag_dir).name, params, hand, workpiece, t, q, f10, force, in_contact, position, normal,
                     vt.reshape(-1), f, considered, margin, status, source=f'bag {bag_dir}')

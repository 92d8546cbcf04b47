"""stability_monitor: the paper's criterion f = J^-T T^T t >= 0 on live joint states, with /diagnostics."""
from __future__ import annotations

import sys
from typing import Callable

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Vector3
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, Header
from visualization_msgs.msg import MarkerArray

from hand_grasp.hand import MAX_ACTUATOR_FORCE, HandLayout, actuator_force_problem
from hand_grasp.monitor.cdr import JointStateArrays, JointStateReader, contact_arrays, grasp_stability_cdr
from hand_grasp.grasp.judge import GraspJudge
from hand_grasp.grasp.wrench import GraspQuality
from hand_grasp.monitor.core import (ERROR, LEVEL_NAMES, N_FINGERS, OK, S_CLOSING, STALE, WARN, FingerResult, GraspResult,
                                     Monitor, MonitorConfig, parse_joint_state)
from hand_grasp.viz.markers import FORCE_SCALE, MARKER_RATE
from hand_grasp.viz.stability_markers import stability_markers
from hand_grasp_msgs.msg import ContactForces, FingerStability, GraspStability

from .common import (Param, StartupError, default_frame, finger_params, finger_params_spec, hand_params_spec,
                     run, with_namespace)
from . import warmup
from .lifecycle import AUTOSTART, ManagedNode
from .markers import marker_array, marker_array_cdr, marker_bytes_ok

SUMMARY = __doc__
TOPICS = """topics:
  subscribes joint_states (sensor_msgs/msg/JointState): <joint_prefix>finger_<i>_theta1|theta2|theta6|theta7
             (rad), <joint_prefix>finger_<i>_actuator effort = f10 (N), i = 1..3
  subscribes contact_forces (hand_grasp_msgs/msg/ContactForces): closed contacts and where (optional)
  subscribes actuator_force (std_msgs/msg/Float64MultiArray): f10 when joint states carry no effort
  publishes  grasp_stability (hand_grasp_msgs/msg/GraspStability), one per processed joint state
  publishes  stability_markers (visualization_msgs/msg/MarkerArray): at each considered contact f_i as an arrow
             (marker_force_scale m/N) coloured by the finger's verdict (green OK, red EJECTION_RISK, grey
             singular/undefined), a text with each finger's status; in frame_id, stamped as the joint state
             evaluated; at most marker_rate
  publishes  /diagnostics (diagnostic_msgs/msg/DiagnosticArray): one status per finger and one for the grasp,
             named 'hand_grasp: ...' (under a namespace NS: 'NS/hand_grasp: ...')
topics are relative: --ros-args -r __ns:=/left_hand puts them under /left_hand; /diagnostics stays global
lifecycle: a managed node (~/change_state, ~/get_state, lifecycle_msgs); autostart (default true) configures
  and activates it at start; inactive: nothing published, incoming messages refused (counted, on /diagnostics)
parameters other than finger.*, hand.* and joint_prefix can be set at run time (ros2 param set); hand.* is
the hand's description, shared with hand_sim: read-only in both, so that they never disagree"""

SPECS = [
    Param('warn_margin', 0.0, 'N: WARN when a considered f_i is below this (>= 0: below 0 the link would leave '
          'the workpiece)', 0.0, 100.0),
    Param('hysteresis', 0.01, 'N: a WARN clears only above warn_margin + hysteresis', 0.0, 100.0),
    Param('debounce', 1, 'evaluations an OK/WARN change must persist before it is reported', 1, 1000),
    Param('stale_timeout', 1.0, 's without a joint state before STALE', 0.01, 3600.0),
    Param('diagnostics_period', 1.0, 's between /diagnostics publications (also at once on a level change)',
          0.01, 60.0),
    Param('max_rate', 0.0, 'Hz cap of grasp_stability (0: one per joint state)', 0.0, 100000.0),
    Param('contact_timeout', 0.5, 's after which a contact_forces message no longer counts', 0.0, 3600.0),
    Param('hardware_id', 'hand_grasp', "hardware_id of the diagnostic statuses (default 'hand_grasp', under a "
          "namespace NS 'NS/hand_grasp')"),
    Param('ignore_unknown_joints', False, 'accept joint states that carry other joints too'),
    Param('mode_threshold', 0.05, 'rad: |theta2 - home| of fingers 2, 3 below which the grasp is neutral', 0.0, 3.0),
    Param('rest_speed', 0.01, 'rad/s: a finger whose joints all move slower is at rest (faster, with a contact '
          'open: closing)', 0.0, 100.0),
    Param('criterion', 'hand', "'hand': the criterion with the hand's return springs (hand.stiffness, "
          "hand.rest_offset), as the simulated or real hand has them; 'paper': without springs, the paper's "
          'f = J^-T T^T t (settable at run time)'),
    Param('joint_prefix', '', "prefix of the hand's joint names, as hand_sim's joint_prefix (e.g. left_)",
          read_only=True),
    Param('max_actuator_force', MAX_ACTUATOR_FORCE, 'N, largest actuator_force accepted as f10 (above it a '
          'command is ignored, with a warning)', 0.0, 1000.0),
    Param('frame_id', 'hand', "frame of the stability markers (the hand frame of contact_forces); default "
          "'<joint_prefix>hand'", read_only=True),
    Param('marker_rate', MARKER_RATE, 'Hz, most stability_markers per second (0: none)', 0.0, 1000.0),
    Param('marker_force_scale', FORCE_SCALE, 'm/N, length of an f_i arrow per newton', 0.0, 1.0),
    Param('mu', 0.5, 'Coulomb friction coefficient workpiece - links of the grasp-level judgement (balanced, '
          'force closure, epsilon on grasp_stability)', 0.0, 5.0),
    AUTOSTART,
] + hand_params_spec() + finger_params_spec()
CRITERIA = ('hand', 'paper')
INPUT_DEPTH = 1000          # joint_states and contact_forces kept while a callback runs: 0.5 s at 2 kHz


def hand_springs(v: dict) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(stiffness N m/rad, rest offset rad) of hand.*, validated as the simulator validates them
    (ValueError naming the parameter); the criterion's name checked too."""
    if v['criterion'] not in CRITERIA:
        raise ValueError(f"parameter 'criterion': one of {', '.join(CRITERIA)} (got {v['criterion']!r})")
    for name in ('hand.stiffness', 'hand.rest_offset', 'hand.damping'):
        if len(v[name]) != 4 or not all(np.isfinite(v[name])):
            raise ValueError(f"parameter '{name}': 4 finite values (got {list(v[name])})")
    if any(x < 0 for x in v['hand.stiffness']):
        raise ValueError(f"parameter 'hand.stiffness': must be >= 0 N m/rad (got {list(v['hand.stiffness'])})")
    return tuple(v['hand.stiffness']), tuple(v['hand.rest_offset'])


class StabilityMonitorNode(ManagedNode):
    """Subscribes joint states, evaluates the model per finger, publishes grasp_stability and /diagnostics;
    a managed node: parameters declared here, read at configure, judging while active."""

    def __init__(self) -> None:
        super().__init__('stability_monitor', SPECS, lambda node: {'hardware_id': with_namespace(node, 'hand_grasp'),
                                                                   'frame_id': default_frame})
        self.diag_timer = self.stale_timer = None
        self.watch(self.on_change)
        self.start()

    def configure(self) -> None:
        """Parameters validated (StartupError naming one), the monitor built, publishers (managed) and
        subscriptions created."""
        v = self.v
        self.params = finger_params(v)
        try:
            springs = hand_springs(v)
            hand = HandLayout(v['hand.palm_radius'], v['hand.finger_spacing'])
            hand.validate()
        except ValueError as exc:
            raise StartupError(str(exc)) from None
        cfg = MonitorConfig(warn_margin=v['warn_margin'], hysteresis=v['hysteresis'], debounce=v['debounce'],
                            stale_timeout=v['stale_timeout'], rest_speed=v['rest_speed'],
                            spring_stiffness=springs[0] if v['criterion'] == 'hand' else None,
                            spring_rest_offset=springs[1], link_thickness=v['hand.link_thickness'])
        self.springs = springs
        self.monitor = Monitor(self.params, cfg, mode_threshold=v['mode_threshold'], hand=hand)
        self.hand = hand
        self.grasp_judge = GraspJudge(self.params, hand, v['mu'])     # the grasp-level judgement, at rest
        self.last_markers: float | None = None                  # s, node clock
        self.name_prefix = with_namespace(self, 'hand_grasp')     # of the diagnostic status names
        self.command: list[float] | None = None                 # last valid actuator_force, N
        self.command_problem = ''                               # why the last actuator_force was ignored
        self.rejected = 0
        self.contacts: tuple[np.ndarray, np.ndarray, float] | None = None   # closed (3, 4), points (3, 4, 3), time
        self.last_js: float | None = None                       # s, receive time of the last joint state
        self.last_pub: float | None = None
        self.last_result: GraspResult | None = None
        self.logged = [STALE] * (N_FINGERS + 1)                 # levels last logged: fingers, grasp
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        self.pub_gs = self.own_publisher(GraspStability, 'grasp_stability', qos)
        self.pub_markers = self.own_publisher(MarkerArray, 'stability_markers', QoSProfile(
            depth=10, reliability=ReliabilityPolicy.RELIABLE))
        # when several messages wait at once the executor takes the subscriptions in the order they were
        # created: contacts and commands first, so a joint state is judged with what came with it
        # the inputs' queues hold 0.5 s at 2 kHz: the first judgement of a new grasp at rest (GraspJudge:
        # a 6-D hull and a linprog) takes 40-60 ms, during which 100 kept messages lost 15-94 joint states
        inputs = QoSProfile(depth=INPUT_DEPTH, reliability=ReliabilityPolicy.RELIABLE)
        self.own_subscription(ContactForces, 'contact_forces', self.on_contacts_cdr, inputs, raw=True)
        self.own_subscription(Float64MultiArray, 'actuator_force', self.on_command, 10)
        self.js_reader = JointStateReader()
        self.own_subscription(JointState, 'joint_states', self.on_joint_state_cdr, inputs, raw=True)
        self.serialized_out = serialized_output_ok()
        self.serialized_markers = marker_bytes_ok()             # stability_markers as bytes (nodes.markers)
        self.get_logger().info(f'monitoring joint_states: warn_margin {cfg.warn_margin} N, '
                               f'stale after {cfg.stale_timeout} s')

    def activate(self) -> None:
        """The diagnostics and STALE timers start; STALE counts from now (the time inactive is not a gap)."""
        self.last_js = None if self.last_js is None else self.now()
        self.diag_timer = self.run_timer(self.v['diagnostics_period'], self.publish_diagnostics)
        self.stale_timer = self.run_timer(self.stale_period(self.v['stale_timeout']), self.check_stale)

    def stop_timers(self) -> None:
        super().stop_timers()
        self.diag_timer = self.stale_timer = None

    @staticmethod
    def stale_period(timeout: float) -> float:
        """s between two checks for STALE."""
        return min(0.1, timeout / 2)

    def now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def on_change(self, changes: dict) -> str:
        """Run-time parameters (watch_parameters): validate all, then apply; '' or the reason."""
        if 'hardware_id' in changes and not str(changes['hardware_id']).strip():
            return "parameter 'hardware_id': must not be empty"
        if 'criterion' in changes and changes['criterion'] not in CRITERIA:
            return f"parameter 'criterion': one of {', '.join(CRITERIA)} (got {changes['criterion']!r})"
        self.v.update(changes)
        cfg = self.monitor.config
        for name in ('warn_margin', 'hysteresis', 'debounce', 'stale_timeout', 'rest_speed'):
            if name in changes:
                setattr(cfg, name, changes[name])
        if 'criterion' in changes:
            cfg.spring_stiffness = self.springs[0] if changes['criterion'] == 'hand' else None
        if 'mode_threshold' in changes:
            self.monitor.mode_threshold = changes['mode_threshold']
        if 'mu' in changes:
            self.grasp_judge.set_mu(changes['mu'])
        self.grasp_judge.forget()              # the forces it judged may have changed (criterion, springs)
        if 'stale_timeout' in changes and self.stale_timer is not None:
            self.stale_timer.timer_period_ns = int(self.stale_period(changes['stale_timeout']) * 1e9)
        if 'diagnostics_period' in changes and self.diag_timer is not None:
            self.diag_timer.timer_period_ns = int(changes['diagnostics_period'] * 1e9)
        self.get_logger().info('parameters now ' + ', '.join(f'{k} = {v!r}' for k, v in sorted(changes.items())))
        return ''

    def on_command(self, msg: Float64MultiArray) -> None:
        if not self.active:
            self.refuse('actuator_force')
            return
        data = list(msg.data)
        problem = actuator_force_problem(data, self.v['max_actuator_force'])
        if problem:
            self.rejected += 1
            self.command_problem = problem
            self.get_logger().warn(f'actuator_force ignored: {problem}', throttle_duration_sec=1.0)
            self.publish_diagnostics()
        else:
            self.command = data
            if self.command_problem:
                self.command_problem = ''
                self.publish_diagnostics()

    def on_contacts_cdr(self, data: bytes) -> None:
        """contact_forces as serialized (a raw subscription): read by monitor.cdr, or by rclpy when
        that does not know the encoding."""
        if not self.active:
            self.refuse('contact_forces')
            return
        arrays = contact_arrays(data, N_FINGERS)
        if arrays is None:
            self.on_contacts(deserialize_message(data, ContactForces))
        else:
            self.take_contacts(*arrays)

    def on_contacts(self, msg: ContactForces) -> None:
        closed = np.zeros((N_FINGERS, 4), bool)
        points = np.zeros((N_FINGERS, 4, 3))
        for c in msg.contacts:
            if 1 <= c.finger <= N_FINGERS and 1 <= c.contact <= 4:
                closed[c.finger - 1, c.contact - 1] = bool(c.in_contact)
                points[c.finger - 1, c.contact - 1] = (c.position.x, c.position.y, c.position.z)
        self.take_contacts(closed, points)

    def take_contacts(self, closed: np.ndarray, points: np.ndarray) -> None:
        """The closed contacts (3, 4) and their points (3, 4, 3) m for the joint states that follow."""
        if not np.all(np.isfinite(points)):
            self.get_logger().warn('contact_forces ignored: non-finite contact position', throttle_duration_sec=1.0)
            return
        self.contacts = (closed, points, self.now())

    def on_joint_state_cdr(self, data: bytes) -> None:
        """joint_states as serialized (a raw subscription): read by monitor.cdr, or deserialized by rclpy
        when that does not know the encoding."""
        if not self.active:
            self.refuse('joint_states')
            return
        arrays = self.js_reader.read(data)
        self.judge(arrays if arrays is not None else joint_state_arrays(deserialize_message(data, JointState)))

    def on_joint_state(self, msg: JointState) -> None:
        """A deserialized joint state (tests, tools): judged as the raw subscription's."""
        if not self.active:
            self.refuse('joint_states')
            return
        self.judge(joint_state_arrays(msg))

    def judge(self, js: JointStateArrays) -> None:
        """One joint state evaluated; grasp_stability (and markers, at most marker_rate) published."""
        now = self.now()
        self.last_js = now
        parsed = parse_joint_state(js.names, js.position, js.velocity, js.effort, actuator_force=self.command,
                                   nominal_f10=self.params.f10, ignore_unknown=self.v['ignore_unknown_joints'],
                                   prefix=self.v['joint_prefix'])
        contacts = positions = None
        if self.contacts is not None and now - self.contacts[2] <= self.v['contact_timeout']:
            contacts, positions = self.contacts[0], self.contacts[1]
        res = self.monitor.evaluate(parsed, contacts, positions)
        self.last_result = res
        rate = self.v['max_rate']
        if rate <= 0 or self.last_pub is None or now - self.last_pub >= 1.0 / rate or res.changed:
            closing = any(r.status == S_CLOSING for r in res.fingers)
            quality = None if parsed.error else self.grasp_judge.judge(res.fingers, positions, closing,
                                                                       js.sec + js.nanosec * 1e-9)
            self.publish_grasp(res, js, quality)
            self.last_pub = now
            self.publish_markers(res, positions, lambda: Time(sec=js.sec, nanosec=js.nanosec), now)   # stamped alike
        if res.changed:
            self.log_changes(res)
            self.publish_diagnostics()

    def publish_grasp(self, res: GraspResult, js: JointStateArrays, quality: GraspQuality | None) -> None:
        """grasp_stability stamped as the joint state: written as bytes (monitor.cdr) where the
        middleware's serialization is the one that writer knows, else as a message."""
        mu = self.grasp_judge.mu
        if self.serialized_out:
            self.pub_gs.publish(grasp_stability_cdr(js.sec, js.nanosec, js.frame_id, res.fingers, res.stable,
                                                    res.grasp_mode, quality, mu))
        else:
            header = Header(stamp=Time(sec=js.sec, nanosec=js.nanosec), frame_id=js.frame_id)
            self.pub_gs.publish(grasp_stability_msg(res, header, quality, mu))

    def publish_markers(self, res: GraspResult, positions: np.ndarray | None, stamp: Callable[[], Time], now: float,
                        force: bool = False) -> None:
        """stability_markers of ``res`` (hand_grasp.viz.stability_markers) at the contact points it
        used (``positions``, else nominal), stamped ``stamp()`` (called only when they are published: at
        most marker_rate, unless ``force``)."""
        rate = self.v['marker_rate']
        if rate <= 0 or not (force or self.last_markers is None or now - self.last_markers >= 1.0 / rate):
            return
        self.last_markers = now
        specs = stability_markers(self.params, self.hand, res.fingers, positions,
                                  force_scale=self.v['marker_force_scale'], prefix=self.v['joint_prefix'])
        t = stamp()
        if self.serialized_markers:         # written as bytes: the Python message took 0.5 ms to build and send
            self.pub_markers.publish(marker_array_cdr(specs, self.v['frame_id'], t.sec, t.nanosec))
        else:
            self.pub_markers.publish(marker_array(specs, self.v['frame_id'], t))

    def stale_for(self, now: float) -> float | None:
        """s since the last joint state (None: none received yet)."""
        return None if self.last_js is None else now - self.last_js

    def check_stale(self) -> None:
        now = self.now()
        if self.last_js is None or now - self.last_js > self.monitor.config.stale_timeout:
            res = self.monitor.stale(self.stale_for(now))
            self.last_result = res
            if res.changed:
                self.log_changes(res)
                self.publish_diagnostics()
                self.publish_markers(res, None, lambda: self.get_clock().now().to_msg(), now, force=True)

    def log_changes(self, res: GraspResult) -> None:
        """Each reported level change once, in the node's log at its level (OK: info)."""
        before, self.logged = self.logged, [r.level for r in res.fingers] + [res.level]
        if res.level == STALE or before[-1] == STALE:         # one line for the whole hand
            changes = [(before[-1], res.level, res.message)]
        else:
            changes = [(b, r.level, r.message) for b, r in zip(before, res.fingers) if b != r.level]
            if not changes and before[-1] != res.level:
                changes = [(before[-1], res.level, res.message)]
        log = self.get_logger()
        for old, new, message in changes:
            text = f'{LEVEL_NAMES[old]} -> {LEVEL_NAMES[new]}: {message}'
            if new == ERROR:
                log.error(text)
            elif new in (WARN, STALE):
                log.warn(text)
            else:
                log.info(text)

    def publish_diagnostics(self) -> None:
        t = self.get_clock().now()
        if self.last_result is None or self.last_result.level == STALE:     # with the time since now
            self.last_result = self.monitor.stale(self.stale_for(t.nanoseconds * 1e-9))
        arr = diagnostics_msg(self.last_result, self.v['hardware_id'], t.to_msg(), self.name_prefix)
        if self.rejected:           # only once a command was ignored: the outputs stay as before otherwise
            level = DiagnosticStatus.WARN if self.command_problem else DiagnosticStatus.OK
            arr.status.append(DiagnosticStatus(
                level=level, name=f'{self.name_prefix}: stability_monitor command', hardware_id=self.v['hardware_id'],
                message=self.command_problem or f'actuator_force {self.command} N',
                values=[KeyValue(key='rejected_commands', value=str(self.rejected))]))
        self.pub_diag.publish(arr)


def grasp_stability_msg(res: GraspResult, header, quality: GraspQuality | None = None, mu: float = 0.0) -> GraspStability:
    out = GraspStability(header=header, stable=bool(res.stable), grasp_mode=res.grasp_mode, mu=float(mu))
    if quality is not None:
        out.grasp_judged, out.balanced, out.force_closure = True, bool(quality.balanced), bool(quality.force_closure)
        out.net_force = Vector3(x=float(quality.net_force[0]), y=float(quality.net_force[1]), z=float(quality.net_force[2]))
        out.net_moment = Vector3(x=float(quality.net_moment[0]), y=float(quality.net_moment[1]),
                                 z=float(quality.net_moment[2]))
        out.epsilon, out.grasp_sigma_min = float(quality.epsilon), float(quality.sigma_min)
    for r in res.fingers:
        out.fingers.append(FingerStability(
            finger=r.finger, f=np.asarray(r.f, float).tolist(),
            contact_considered=np.asarray(r.considered, bool).tolist(),
            stable=bool(r.stable), margin=float(r.margin), status=r.status, message=r.message))
    return out


def joint_state_arrays(msg: JointState) -> JointStateArrays:
    """The fields of a deserialized JointState as monitor.cdr reads them from bytes."""
    h = msg.header
    return JointStateArrays(h.stamp.sec, h.stamp.nanosec, h.frame_id, tuple(msg.name), np.asarray(msg.position, float),
                            np.asarray(msg.velocity, float), np.asarray(msg.effort, float))


def serialized_output_ok() -> bool:
    """Whether monitor.cdr's GraspStability bytes are what this middleware's serialization writes (the
    same length, read back as the same message): then grasp_stability is published as bytes."""
    res = GraspResult([FingerResult(2, np.array([1.5, -2.0, 0.0, 3.25]), np.array([True, False, True, True]), True,
                                    -2.0, S_CLOSING, OK, 'finger 2: é', None, 1.0)], True, 'cylindrical', OK, '', False)
    quality = GraspQuality(np.array([0.5, -1.0, 2.0]), np.array([0.1, 0.2, -0.3]), True, False, 0.25, 0.5, 0.05, 3)
    header = Header(stamp=Time(sec=12, nanosec=345), frame_id='left_hand')
    msg = grasp_stability_msg(res, header, quality, 0.5)
    try:
        data = grasp_stability_cdr(12, 345, 'left_hand', res.fingers, True, 'cylindrical', quality, 0.5)
        return len(data) == len(serialize_message(msg)) and deserialize_message(data, GraspStability) == msg
    except Exception:           # any failure of the check means: publish messages  # noqa: BLE001
        return False


def diagnostics_msg(res: GraspResult, hardware_id: str, stamp, prefix: str = 'hand_grasp') -> DiagnosticArray:
    """One status per finger, '<prefix>: finger <i> stability', and '<prefix>: grasp stability'."""
    arr = DiagnosticArray()
    arr.header.stamp = stamp
    for r in res.fingers:
        values = [KeyValue(key=f'f{n + 1}', value=f'{r.f[n]:.6g}') for n in range(4)]
        values.append(KeyValue(key='margin', value=f'{r.margin:.6g}'))
        if r.q is not None:
            values += [KeyValue(key=k, value=f'{x:.6g}') for k, x in
                       zip(('theta1', 'theta2', 'theta6', 'theta7'), r.q)]
        values.append(KeyValue(key='f10', value=f'{r.f10:.6g}'))
        arr.status.append(DiagnosticStatus(level=bytes([r.level]), name=f'{prefix}: finger {r.finger} stability',
                                           message=r.message, hardware_id=hardware_id, values=values))
    arr.status.append(DiagnosticStatus(
        level=bytes([res.level]), name=f'{prefix}: grasp stability', message=res.message, hardware_id=hardware_id,
        values=[KeyValue(key='stable', value=str(res.stable)), KeyValue(key='grasp_mode', value=res.grasp_mode),
                KeyValue(key='level', value=LEVEL_NAMES[res.level])]))
    return arr


def main(argv: list[str] | None = None) -> int:
    return run('stability_monitor', SUMMARY, SPECS, TOPICS, StabilityMonitorNode, argv,
               warm_up=warmup.monitor_paths, executor_kind='events')   # 2 kHz of joint states (issue 22)


if __name__ == '__main__':
    sys.exit(main())

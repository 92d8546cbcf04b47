"""stability_monitor: the paper's criterion f = J^-T T^T t >= 0 on live joint states, with /diagnostics."""
from __future__ import annotations

import sys

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from hand_grasp.monitor.core import (ERROR, LEVEL_NAMES, N_FINGERS, GraspResult, Monitor, MonitorConfig,
                                     parse_joint_state)
from hand_grasp.hand import HandLayout, actuator_force_problem
from hand_grasp_msgs.msg import ContactForces, FingerStability, GraspStability

from .common import Param, StartupError, declare, finger_params, finger_params_spec, run

SUMMARY = __doc__
TOPICS = """topics:
  subscribes joint_states (sensor_msgs/msg/JointState): finger_<i>_theta1|theta2|theta6|theta7 (rad),
             finger_<i>_actuator effort = f10 (N), i = 1..3
  subscribes contact_forces (hand_grasp_msgs/msg/ContactForces): closed contacts and where (optional)
  subscribes actuator_force (std_msgs/msg/Float64MultiArray): f10 when joint states carry no effort
  publishes  grasp_stability (hand_grasp_msgs/msg/GraspStability), one per processed joint state
  publishes  /diagnostics (diagnostic_msgs/msg/DiagnosticArray): one status per finger and one for the grasp"""

SPECS = [
    Param('warn_margin', 0.0, 'N: WARN when a considered f_i is below this (f_i < 0: ejection risk)', -100.0, 100.0),
    Param('hysteresis', 0.01, 'N: a WARN clears only above warn_margin + hysteresis', 0.0, 100.0),
    Param('debounce', 1, 'evaluations an OK/WARN change must persist before it is reported', 1, 1000),
    Param('stale_timeout', 1.0, 's without a joint state before STALE', 0.01, 3600.0),
    Param('diagnostics_period', 1.0, 's between /diagnostics publications (also at once on a level change)',
          0.01, 60.0),
    Param('max_rate', 0.0, 'Hz cap of grasp_stability (0: one per joint state)', 0.0, 100000.0),
    Param('contact_timeout', 0.5, 's after which a contact_forces message no longer counts', 0.0, 3600.0),
    Param('hardware_id', 'hand_grasp', 'hardware_id of the diagnostic statuses'),
    Param('ignore_unknown_joints', False, 'accept joint states that carry other joints too'),
    Param('mode_threshold', 0.05, 'rad: |theta2 - home| of fingers 2, 3 below which the grasp is neutral', 0.0, 3.0),
    Param('hand.palm_radius', HandLayout().palm_radius, 'm, the hand layout that places the measured contacts',
          0.001, 1.0, read_only=True),
    Param('hand.finger_spacing', HandLayout().finger_spacing, 'm, distance between fingers 2 and 3', 0.001, 1.0,
          read_only=True),
] + finger_params_spec()


class StabilityMonitorNode(Node):
    """Subscribes joint states, evaluates the model per finger, publishes grasp_stability and /diagnostics."""

    def __init__(self) -> None:
        super().__init__('stability_monitor')
        v = declare(self, SPECS)
        self.v = v
        self.params = finger_params(v)
        cfg = MonitorConfig(warn_margin=v['warn_margin'], hysteresis=v['hysteresis'], debounce=v['debounce'],
                            stale_timeout=v['stale_timeout'])
        try:
            hand = HandLayout(v['hand.palm_radius'], v['hand.finger_spacing'])
            hand.validate()
        except ValueError as exc:
            raise StartupError(str(exc)) from None
        self.monitor = Monitor(self.params, cfg, mode_threshold=v['mode_threshold'], hand=hand)
        self.command: list[float] | None = None                 # last valid actuator_force, N
        self.contacts: tuple[np.ndarray, np.ndarray, float] | None = None   # closed (3, 4), points (3, 4, 3), time
        self.last_js: float | None = None                       # s, receive time of the last joint state
        self.last_pub: float | None = None
        self.last_result: GraspResult | None = None
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        self.pub_gs = self.create_publisher(GraspStability, 'grasp_stability', qos)
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_subscription(JointState, 'joint_states', self.on_joint_state, qos)
        self.create_subscription(ContactForces, 'contact_forces', self.on_contacts, qos)
        self.create_subscription(Float64MultiArray, 'actuator_force', self.on_command, 10)
        self.create_timer(v['diagnostics_period'], self.publish_diagnostics)
        self.create_timer(min(0.1, v['stale_timeout'] / 2), self.check_stale)
        self.get_logger().info(f'monitoring joint_states: warn_margin {cfg.warn_margin} N, '
                               f'stale after {cfg.stale_timeout} s')

    def now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def on_command(self, msg: Float64MultiArray) -> None:
        data = list(msg.data)
        problem = actuator_force_problem(data)
        if problem:
            self.get_logger().warn(f'actuator_force ignored: {problem}', throttle_duration_sec=1.0)
        else:
            self.command = data

    def on_contacts(self, msg: ContactForces) -> None:
        closed = np.zeros((N_FINGERS, 4), bool)
        points = np.zeros((N_FINGERS, 4, 3))
        for c in msg.contacts:
            if 1 <= c.finger <= N_FINGERS and 1 <= c.contact <= 4:
                closed[c.finger - 1, c.contact - 1] = bool(c.in_contact)
                points[c.finger - 1, c.contact - 1] = (c.position.x, c.position.y, c.position.z)
        if not np.all(np.isfinite(points)):
            self.get_logger().warn('contact_forces ignored: non-finite contact position', throttle_duration_sec=1.0)
            return
        self.contacts = (closed, points, self.now())

    def on_joint_state(self, msg: JointState) -> None:
        now = self.now()
        self.last_js = now
        parsed = parse_joint_state(msg.name, msg.position, msg.velocity, msg.effort, actuator_force=self.command,
                                   nominal_f10=self.params.f10, ignore_unknown=self.v['ignore_unknown_joints'])
        contacts = positions = None
        if self.contacts is not None and now - self.contacts[2] <= self.v['contact_timeout']:
            contacts, positions = self.contacts[0], self.contacts[1]
        res = self.monitor.evaluate(parsed, contacts, positions)
        self.last_result = res
        if res.level == ERROR:
            self.get_logger().error(res.message, throttle_duration_sec=1.0)
        rate = self.v['max_rate']
        if rate <= 0 or self.last_pub is None or now - self.last_pub >= 1.0 / rate or res.changed:
            self.pub_gs.publish(grasp_stability_msg(res, msg.header))
            self.last_pub = now
        if res.changed:
            self.publish_diagnostics()

    def check_stale(self) -> None:
        if self.last_js is None or self.now() - self.last_js > self.v['stale_timeout']:
            res = self.monitor.stale()
            self.last_result = res
            if res.changed:
                self.publish_diagnostics()

    def publish_diagnostics(self) -> None:
        if self.last_result is None:
            self.last_result = self.monitor.stale()
        self.pub_diag.publish(diagnostics_msg(self.last_result, self.v['hardware_id'],
                                              self.get_clock().now().to_msg()))


def grasp_stability_msg(res: GraspResult, header) -> GraspStability:
    out = GraspStability(header=header, stable=bool(res.stable), grasp_mode=res.grasp_mode)
    for r in res.fingers:
        out.fingers.append(FingerStability(
            finger=r.finger, f=[float(x) for x in r.f], contact_considered=[bool(x) for x in r.considered],
            stable=bool(r.stable), margin=float(r.margin), status=r.status, message=r.message))
    return out


def diagnostics_msg(res: GraspResult, hardware_id: str, stamp) -> DiagnosticArray:
    arr = DiagnosticArray()
    arr.header.stamp = stamp
    for r in res.fingers:
        values = [KeyValue(key=f'f{n + 1}', value=f'{r.f[n]:.6g}') for n in range(4)]
        values.append(KeyValue(key='margin', value=f'{r.margin:.6g}'))
        if r.q is not None:
            values += [KeyValue(key=k, value=f'{x:.6g}') for k, x in
                       zip(('theta1', 'theta2', 'theta6', 'theta7'), r.q)]
        values.append(KeyValue(key='f10', value=f'{r.f10:.6g}'))
        arr.status.append(DiagnosticStatus(level=bytes([r.level]), name=f'hand_grasp: finger {r.finger} stability',
                                           message=r.message, hardware_id=hardware_id, values=values))
    arr.status.append(DiagnosticStatus(
        level=bytes([res.level]), name='hand_grasp: grasp stability', message=res.message, hardware_id=hardware_id,
        values=[KeyValue(key='stable', value=str(res.stable)), KeyValue(key='grasp_mode', value=res.grasp_mode),
                KeyValue(key='level', value=LEVEL_NAMES[res.level])]))
    return arr


def main(argv: list[str] | None = None) -> int:
    return run('stability_monitor', SUMMARY, SPECS, TOPICS, StabilityMonitorNode, argv)


if __name__ == '__main__':
    sys.exit(main())

"""hand_sim: three under-actuated fingers closing quasi-statically on a workpiece (hand_grasp.sim)."""
from __future__ import annotations

import sys

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, Vector3
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from hand_grasp.hand import N_FINGERS, HandLayout, actuator_force_problem
from hand_grasp.sim.pacing import StepPacer
from hand_grasp.sim.quasistatic import HandSim, HandState, SimConfig
from hand_grasp.sim.workpiece import TYPES, Workpiece, WorkpieceError
from hand_grasp_msgs.msg import ContactForces, FingerContact

from .common import Param, StartupError, declare, finger_params, finger_params_spec, run

SUMMARY = __doc__
TOPICS = """topics:
  subscribes actuator_force (std_msgs/msg/Float64MultiArray): N, >= 0 closes; 1 value for all fingers or 3
  publishes  joint_states (sensor_msgs/msg/JointState): finger_<i>_theta1|theta2|theta6|theta7 (rad, rad/s,
             effort = contact torque J^T f in N m) and finger_<i>_actuator (position d0 in m,
             velocity in m/s, effort f10 in N)
  publishes  contact_forces (hand_grasp_msgs/msg/ContactForces): all 12 contacts, finger_status
  publishes  /diagnostics (diagnostic_msgs/msg/DiagnosticArray): 'hand_grasp: hand_sim command'
services:
  ~/reset (std_srvs/srv/Trigger): open the hand and clear the state"""

_DEF = SimConfig()
_HAND = HandLayout()
SPECS = [
    Param('sim_rate', 1000.0, 'Hz, simulation steps per second of simulated time', 10.0, 20000.0, read_only=True),
    Param('publish_rate', 100.0, 'Hz, joint_states and contact_forces', 1.0, 1000.0, read_only=True),
    Param('frame_id', 'hand', 'frame of the contact positions and normals (hand frame)', read_only=True),
    Param('workpiece.type', 'none', f'workpiece: {", ".join(TYPES)} (settable at run time)'),
    Param('workpiece.size', [0.0], 'm: sphere [radius], cylinder [radius, length], box [x, y, z]; [0.0] = default'),
    Param('workpiece.pose', [0.0], 'x, y, z (m), roll, pitch, yaw (rad) in the hand frame; [0.0] = centred'),
    Param('sim.stiffness', list(_DEF.stiffness), 'N m/rad, return springs of theta1, theta2, theta6, theta7',
          read_only=True),
    Param('sim.damping', list(_DEF.damping), 'N m s/rad, joint damping of the quasi-static law', read_only=True),
    Param('sim.rest_offset', list(_DEF.rest_offset), 'rad, rest (open) posture minus home', read_only=True),
    Param('sim.link_thickness', _DEF.link_thickness, 'm, thickness of the links (contact faces)', 0.0, 0.05,
          read_only=True),
    Param('hand.palm_radius', _HAND.palm_radius, 'm, distance of the fingers from the palm centre', 0.001, 1.0,
          read_only=True),
    Param('hand.finger_spacing', _HAND.finger_spacing, 'm, distance between fingers 2 and 3', 0.001, 1.0,
          read_only=True),
] + finger_params_spec()


def workpiece_from(type_: str, size, pose) -> Workpiece:
    """[0.0] (the declared default) means: the type's default size / centred pose."""
    size = [] if list(size) == [0.0] else list(size)
    pose = [] if list(pose) == [0.0] else list(pose)
    return Workpiece.make(type_, size, pose)


class HandSimNode(Node):
    def __init__(self) -> None:
        super().__init__('hand_sim')
        v = declare(self, SPECS)
        self.v = v
        params = finger_params(v)
        try:
            cfg = SimConfig(stiffness=tuple(v['sim.stiffness']), damping=tuple(v['sim.damping']),
                            rest_offset=tuple(v['sim.rest_offset']), link_thickness=v['sim.link_thickness'])
            cfg.validate()
            hand = HandLayout(v['hand.palm_radius'], v['hand.finger_spacing'])
            hand.validate()
            wp = workpiece_from(v['workpiece.type'], v['workpiece.size'], v['workpiece.pose'])
        except (ValueError, WorkpieceError) as exc:
            raise StartupError(str(exc)) from None
        self.sim = HandSim(params, cfg, hand, wp)
        self.dt = 1.0 / v['sim_rate']
        self.command = np.zeros(N_FINGERS)
        self.command_problem = ''
        self.rejected = 0
        self.pacer = StepPacer(self.dt)
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        self.pub_js = self.create_publisher(JointState, 'joint_states', qos)
        self.pub_cf = self.create_publisher(ContactForces, 'contact_forces', qos)
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_subscription(Float64MultiArray, 'actuator_force', self.on_command, qos)
        self.create_service(Trigger, '~/reset', self.on_reset)
        self.add_on_set_parameters_callback(self.on_set_parameters)
        self.create_timer(1.0 / v['publish_rate'], self.on_timer)
        self.create_timer(1.0, self.publish_diagnostics)
        self.get_logger().info(f'hand_sim: workpiece {wp.type} {list(wp.size)} at {list(wp.pose)}, '
                               f'{v["sim_rate"]:g} Hz simulation, {v["publish_rate"]:g} Hz publication')

    # -- inputs ----------------------------------------------------------------------------------
    def on_command(self, msg: Float64MultiArray) -> None:
        data = list(msg.data)
        problem = actuator_force_problem(data)
        if problem:
            self.rejected += 1
            self.command_problem = problem
            self.get_logger().warn(f'{problem}; keeping {self.command.tolist()}', throttle_duration_sec=1.0)
            self.publish_diagnostics()
            return
        self.command = np.broadcast_to(np.asarray(data, float), (N_FINGERS,)).copy()
        self.command_problem = ''
        # reflect the new command at once: step to just past now, then publish; those steps count
        # towards the simulated time, so commands do not make it run ahead of the clock
        self.advance(lead=True)
        self.publish(self.sim.state)

    def on_reset(self, request, response):
        self.sim.reset()
        self.command = np.zeros(N_FINGERS)
        self.pacer.reset()
        response.success = True
        response.message = 'hand opened, state cleared, actuator force set to 0 N'
        self.publish(self.sim.state)
        return response

    def on_set_parameters(self, params: list[Parameter]) -> SetParametersResult:
        changes = {p.name: p.value for p in params if p.name.startswith('workpiece.')}
        if not changes:
            return SetParametersResult(successful=True)
        type_ = changes.get('workpiece.type', self.sim.workpiece.type)
        keep = 'workpiece.type' not in changes        # a new type starts from its own defaults
        size = changes.get('workpiece.size', self.v['workpiece.size'] if keep else [0.0])
        pose = changes.get('workpiece.pose', self.v['workpiece.pose'] if keep else [0.0])
        try:
            wp = workpiece_from(str(type_), [float(x) for x in size], [float(x) for x in pose])
        except (WorkpieceError, TypeError, ValueError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        self.v.update({'workpiece.type': wp.type, 'workpiece.size': list(size), 'workpiece.pose': list(pose)})
        self.sim.set_workpiece(wp)
        self.get_logger().info(f'workpiece now {wp.type} {list(wp.size)} at {list(wp.pose)}')
        return SetParametersResult(successful=True)

    # -- stepping and outputs ------------------------------------------------------------------------
    def advance(self, lead: bool = False) -> None:
        """Take the steps due at the node's clock (StepPacer; a stall beyond 0.5 s is skipped)."""
        for _ in range(self.pacer.due(self.get_clock().now().nanoseconds * 1e-9, lead=lead)):
            self.sim.step(self.command, self.dt)

    def on_timer(self) -> None:
        self.advance()
        self.publish(self.sim.state)

    def publish(self, st: HandState) -> None:
        stamp = self.get_clock().now().to_msg()
        frame = self.v['frame_id']
        js = JointState()
        js.header.stamp = stamp
        js.header.frame_id = frame
        for i in range(N_FINGERS):
            for j, name in enumerate(('theta1', 'theta2', 'theta6', 'theta7')):
                js.name.append(f'finger_{i + 1}_{name}')
                js.position.append(float(st.q[i, j]))
                js.velocity.append(float(st.qdot[i, j]))
                js.effort.append(float(st.torque[i, j]))
            js.name.append(f'finger_{i + 1}_actuator')
            js.position.append(float(st.d0[i]))
            js.velocity.append(float(st.d0dot[i]))
            js.effort.append(float(st.f10[i]))
        self.pub_js.publish(js)
        cf = ContactForces()
        cf.header.stamp = stamp
        cf.header.frame_id = frame
        cf.actuator_force = [float(x) for x in st.f10]
        cf.finger_status = [int(x) for x in st.status]
        for i in range(N_FINGERS):
            for k in range(4):
                p, n = st.position[i, k], st.normal[i, k]
                cf.contacts.append(FingerContact(
                    finger=i + 1, contact=k + 1, in_contact=bool(st.in_contact[i, k]),
                    normal_force=float(st.force[i, k]), position=Point(x=float(p[0]), y=float(p[1]), z=float(p[2])),
                    normal=Vector3(x=float(n[0]), y=float(n[1]), z=float(n[2]))))
        self.pub_cf.publish(cf)

    def publish_diagnostics(self) -> None:
        arr = DiagnosticArray()
        arr.header.stamp = self.get_clock().now().to_msg()
        level = DiagnosticStatus.WARN if self.command_problem else DiagnosticStatus.OK
        msg = self.command_problem or f'actuator_force {self.command.tolist()} N'
        arr.status.append(DiagnosticStatus(level=level, name='hand_grasp: hand_sim command', message=msg,
                                           hardware_id='hand_sim', values=[
                                               KeyValue(key='rejected_commands', value=str(self.rejected)),
                                               KeyValue(key='sim_time', value=f'{self.sim.t:.3f}'),
                                               KeyValue(key='skipped_time', value=f'{self.pacer.skipped:.3f}')]))
        self.pub_diag.publish(arr)


def main(argv: list[str] | None = None) -> int:
    return run('hand_sim', SUMMARY, SPECS, TOPICS, HandSimNode, argv)


if __name__ == '__main__':
    sys.exit(main())

"""hand_sim: three under-actuated fingers closing on a workpiece: quasi-statically (hand_grasp.sim) or in MuJoCo
(hand_grasp.physics.engine, parameter engine)."""
from __future__ import annotations

import re
import sys
import time

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, Vector3
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

from hand_grasp.description.tree import PASSIVE, passive_joint_state
from hand_grasp.fingers import finger_overlaps, interpenetration_message, link_segments
from hand_grasp.hand import MAX_ACTUATOR_FORCE, N_FINGERS, HandLayout, actuator_force_problem
from hand_grasp.physics.config import PhysicsConfig
from hand_grasp.sim.pacing import SimClock, StepPacer
from hand_grasp.sim.quasistatic import HandSim, HandState, SimConfig, fault_text, workpiece_problem
from hand_grasp.sim.workpiece import TYPES, Workpiece, WorkpieceError
from hand_grasp.viz.markers import FORCE_SCALE, MARKER_RATE, delete_all, hand_markers
from hand_grasp_msgs.msg import ContactForces, FingerContact

from .common import (Param, StartupError, default_frame, finger_params, finger_params_spec, hand_params_spec,
                     run, with_namespace)
from . import grasp_action, warmup
from .lifecycle import AUTOSTART, ManagedNode
from .markers import marker_array

SUMMARY = __doc__
TOPICS = """topics:
  subscribes actuator_force (std_msgs/msg/Float64MultiArray): N, in [0, max_actuator_force], > 0 closes;
             1 value for all fingers or 3; acts on the simulation at once
  publishes  joint_states (sensor_msgs/msg/JointState): <joint_prefix>finger_<i>_theta1|theta2|theta6|theta7
             (rad, rad/s, effort = contact torque J^T f in N m) and <joint_prefix>finger_<i>_actuator
             (position d0 in m, velocity in m/s, effort f10 in N), then the passive joints of the robot
             description (hand_grasp.description: coupler, alpha_b, psi1, ...; rad from home, effort 0);
             at most publish_rate
  publishes  contact_forces (hand_grasp_msgs/msg/ContactForces): all 12 contacts, finger_status; with joint_states
  publishes  markers (visualization_msgs/msg/MarkerArray): palm, every link, the workpiece, an arrow per
             closed contact (marker_force_scale m/N) in frame_id, stamped as joint_states; at most marker_rate
  publishes  /diagnostics (diagnostic_msgs/msg/DiagnosticArray): 'hand_grasp: hand_sim command'
             (under a namespace NS: 'NS/hand_grasp: hand_sim command'), hardware_id; 'hand_grasp: hand_sim
             fingers': WARN naming the links of two fingers that pass through each other; 'hand_grasp: hand_sim
             model': ERROR naming each finger whose finger_status is STATUS_FAULT and why (the model flags its
             configuration singular or undefined, or a contact force above its bound: step refused)
  publishes  /clock (rosgraph_msgs/msg/Clock) with publish_clock: the simulated time, real_time_factor x wall
             time; joint_states, contact_forces, markers and /diagnostics stamped in it
services:
  ~/reset (std_srvs/srv/Trigger): open the hand and clear the state (markers: a DELETEALL)
lifecycle: a managed node (~/change_state, ~/get_state, lifecycle_msgs); autostart (default true) configures
  and activates it at start; inactive: nothing published, actuator_force and ~/reset refused with a reason
actions:
  grasp (hand_grasp_msgs/action/Grasp): close with a force until at rest, succeed when stability_monitor's verdict
             is stable (the force stays on); release, cancel or force 0 opens the hand; a new goal or an
             actuator_force preempts the running goal
  gripper_cmd (control_msgs/action/GripperCommand): where control_msgs is installed; position <= open_position
             opens, above closes with max_effort N
engine:=mujoco: the same topics; contact_forces carries MuJoCo's normal forces of the four contact links on
  the workpiece; finger-finger, finger-palm and workpiece-palm contacts are on /diagnostics (key-values)
topics are relative: --ros-args -r __ns:=/left_hand puts them under /left_hand; /diagnostics stays global"""

_PHYS = PhysicsConfig()
_NUMBER = r'[-+]?\d+(\.\d+)?(e[-+]?\d+)?'      # a number in a log line
SPECS = [
    Param('sim_rate', 1000.0, 'Hz, simulation steps per second of simulated time', 10.0, 20000.0, read_only=True),
    Param('publish_rate', 100.0, 'Hz, joint_states and contact_forces', 1.0, 1000.0, read_only=True),
    Param('frame_id', 'hand', 'frame of the contact positions and normals and of the markers (hand frame); '
          "default '<joint_prefix>hand'", read_only=True),
    Param('marker_rate', MARKER_RATE, 'Hz, most markers per second (0: no markers)', 0.0, 1000.0),
    Param('marker_force_scale', FORCE_SCALE, 'm/N, length of a contact force arrow per newton', 0.0, 1.0),
    Param('hardware_id', 'hand_sim', "hardware_id of the diagnostic status (default 'hand_sim', under a "
          "namespace NS 'NS/hand_sim')"),
    Param('joint_prefix', '', 'prefix of the joint names on joint_states, e.g. left_ gives left_finger_1_theta1',
          read_only=True),
    Param('max_actuator_force', MAX_ACTUATOR_FORCE, 'N, largest actuator_force accepted (above it a command is '
          'rejected); the simulator is not meant for more than the default', 0.0, MAX_ACTUATOR_FORCE),
    Param('workpiece.type', 'none', f'workpiece: {", ".join(TYPES)} (settable at run time)'),
    Param('workpiece.size', [0.0], 'm: sphere [radius], cylinder [radius, length], box [x, y, z]; [0.0] = default'),
    Param('workpiece.pose', [0.0], 'x, y, z (m), roll, pitch, yaw (rad) in the hand frame; [0.0] = centred'),
    Param('engine', 'quasistatic', "'quasistatic' (hand_grasp.sim: the paper's quasi-static hand, fast) or 'mujoco' "
          '(hand_grasp.physics: every link a body, dynamics, friction, a free workpiece)', read_only=True),
    Param('workpiece.free', False, 'mujoco: the workpiece on a free joint (mass, friction, gravity); false: fixed '
          'in the hand frame', read_only=True),
    Param('workpiece.mass', _PHYS.mass, 'kg, mass of a free workpiece (mujoco)', 1e-4, 10.0, read_only=True),
    Param('workpiece.friction', _PHYS.friction, "Coulomb friction coefficient workpiece - links (mujoco; the "
          "workpiece's wins)", 0.0, 5.0, read_only=True),
    Param('hand.gravity', list(_PHYS.gravity), "m/s^2, gravity in the hand frame, i.e. the hand's orientation in "
          'the world (mujoco): [0, 0, -9.81] palm up, [0, 0, 9.81] palm down; run time (turn or lift the hand)'),
    Param('physics.timestep', _PHYS.timestep, "s, MuJoCo's step (mujoco); 1/sim_rate must be a whole number of "
          'them', 1e-5, 1e-3, read_only=True),
    AUTOSTART,
    Param('publish_clock', False, 'true: publish /clock, the simulated time, and stamp every output in it (other '
          'nodes follow with use_sim_time:=true); not with use_sim_time', read_only=True),
    Param('real_time_factor', 1.0, 'simulated s per wall-clock s with publish_clock (an upper bound: a hand that '
          'cannot step that fast runs slower, /clock says how fast)', 0.01, 100.0, read_only=True),
] + hand_params_spec() + finger_params_spec() + grasp_action.SPECS
ENGINES = ('quasistatic', 'mujoco')


def workpiece_from(type_: str, size, pose) -> Workpiece:
    """[0.0] (the declared default) means: the type's default size / centred pose."""
    size = [] if list(size) == [0.0] else list(size)
    pose = [] if list(pose) == [0.0] else list(pose)
    if type_ == 'none' and size:
        raise WorkpieceError(f"parameter 'workpiece.size': {size} given, but workpiece.type is 'none' (no "
                             f"workpiece, no size); set workpiece.type ({', '.join(TYPES[1:])}) with it")
    return Workpiece.make(type_, size, pose)


def physics_from(v: dict) -> PhysicsConfig:
    """The MuJoCo engine's settings from hand_sim's parameters, validated (ValueError naming one)."""
    phys = PhysicsConfig(free=v['workpiece.free'], mass=v['workpiece.mass'], friction=v['workpiece.friction'],
                         gravity=tuple(v['hand.gravity']), timestep=v['physics.timestep'])
    phys.validate()
    if v['engine'] not in ENGINES:
        raise ValueError(f"parameter 'engine': must be one of {', '.join(ENGINES)} (got {v['engine']!r})")
    if v['engine'] != 'mujoco' and phys.free:
        raise ValueError("parameter 'workpiece.free': true needs engine 'mujoco' (the quasi-static engine has no "
                         'mass, friction or gravity)')
    sub = 1.0 / (v['sim_rate'] * phys.timestep)
    if v['engine'] == 'mujoco' and abs(sub - round(sub)) > 1e-6 * sub:
        raise ValueError(f"parameter 'physics.timestep': 1/sim_rate = {1.0 / v['sim_rate']:g} s must be a whole "
                         f'number of MuJoCo steps of {phys.timestep:g} s')
    return phys


def sim_clock_from(v: dict, use_sim_time: bool) -> SimClock | None:
    """The simulated clock hand_sim publishes (publish_clock), or None; ValueError naming a parameter."""
    if v['real_time_factor'] != 1.0 and not v['publish_clock']:
        raise ValueError(f"parameter 'real_time_factor': {v['real_time_factor']:g} needs publish_clock true (without "
                         '/clock hand_sim follows its node clock, the wall clock or the /clock of use_sim_time)')
    if v['publish_clock'] and use_sim_time:
        raise ValueError("parameter 'publish_clock': true with use_sim_time true (hand_sim would follow the /clock "
                         'it publishes); set use_sim_time false for the node that publishes the clock')
    return SimClock(1.0 / v['sim_rate'], v['real_time_factor']) if v['publish_clock'] else None


def make_engine(v: dict, params, cfg: SimConfig, hand: HandLayout, wp: Workpiece):
    """The simulator the parameter engine names: HandSim or MujocoHandSim (same step interface)."""
    if v['engine'] == 'mujoco':
        from hand_grasp.physics.engine import MujocoHandSim
        return MujocoHandSim(params, cfg, hand, wp, physics_from(v), joint_prefix=v['joint_prefix'])
    return HandSim(params, cfg, hand, wp)


class HandSimNode(ManagedNode):
    """hand_sim as a managed node: parameters declared here, read at configure (configure), stepping
    and publication while active (activate); autostart (default) does both at once."""

    def __init__(self) -> None:
        super().__init__('hand_sim', SPECS, lambda node: {'hardware_id': with_namespace(node, 'hand_sim'),
                                                          'frame_id': default_frame})
        self.sim = None
        self.grasp_action: grasp_action.GraspActionServer | None = None     # created at configure
        self._passive: tuple | None = None     # (state key, names, positions, velocities) of the passive joints
        self.sim_clock: SimClock | None = None         # publish_clock: the simulated time
        self.diag_name = f'{with_namespace(self, "hand_grasp")}: hand_sim command'
        self.fingers_diag_name = f'{with_namespace(self, "hand_grasp")}: hand_sim fingers'
        self.model_diag_name = f'{with_namespace(self, "hand_grasp")}: hand_sim model'
        self.faults: list[str] = []            # fault_text of the last published state
        self.watch(self.on_change, add=self.follow_type)
        self.start()

    def configure(self) -> None:
        """Parameters validated (StartupError naming one), the engine built, publishers (managed),
        the actuator_force subscription and ~/reset created."""
        v = self.v
        params = finger_params(v)
        try:
            cfg = SimConfig(stiffness=tuple(v['hand.stiffness']), damping=tuple(v['hand.damping']),
                            rest_offset=tuple(v['hand.rest_offset']), link_thickness=v['hand.link_thickness'])
            cfg.validate()
            hand = HandLayout(v['hand.palm_radius'], v['hand.finger_spacing'])
            hand.validate()
            wp = workpiece_from(v['workpiece.type'], v['workpiece.size'], v['workpiece.pose'])
            physics_from(v)
            self.sim_clock = sim_clock_from(v, self.use_sim_time())
        except (ValueError, WorkpieceError) as exc:
            raise StartupError(str(exc)) from None
        problem = workpiece_problem(params, cfg, hand, wp)
        if problem:
            raise StartupError(problem)
        self.design = (params, cfg, hand)          # what a new workpiece is checked against
        self.sim = make_engine(v, params, cfg, hand, wp)
        self.dt = 1.0 / v['sim_rate']
        self.command = np.zeros(N_FINGERS)
        self.command_problem = ''
        self.rejected = 0
        self.pacer = StepPacer(self.dt)
        self.period = 1.0 / v['publish_rate']          # s (simulated with publish_clock), least time between two publications
        self.last_publish: float | None = None          # s, node clock (simulated with publish_clock)
        self.last_markers: float | None = None          # s, node clock (simulated with publish_clock)
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        self.pub_js = self.own_publisher(JointState, 'joint_states', qos)
        self.pub_cf = self.own_publisher(ContactForces, 'contact_forces', qos)
        self.pub_markers = self.own_publisher(MarkerArray, 'markers', QoSProfile(
            depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.pub_clock = (self.own_publisher(Clock, '/clock', QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
                          if self.sim_clock is not None else None)
        self.own_subscription(Float64MultiArray, 'actuator_force', self.on_command, qos)
        self.own_service(Trigger, '~/reset', self.on_reset)
        # the grasp action (and gripper_cmd): created here, its goals refused unless active
        self.grasp_action = grasp_action.GraspActionServer(self, refusal=self.goal_refusal)
        self._owned.append((grasp_action.GraspActionServer.destroy, self.grasp_action))
        clock = '' if self.sim_clock is None else f', /clock at {self.sim_clock.real_time_factor:g} x real time'
        self.get_logger().info(f'hand_sim: workpiece {wp.type} {list(wp.size)} at {list(wp.pose)}, '
                               f'{v["sim_rate"]:g} Hz simulation ({v["engine"]}), {v["publish_rate"]:g} Hz publication'
                               + clock)

    def activate(self) -> None:
        """Stepping and publication start (timers); the time spent inactive is not simulated."""
        self.pacer.reset()
        wall_period = self.period / (self.sim_clock.real_time_factor if self.sim_clock else 1.0)
        self.publish_timer = self.run_timer(wall_period, self.on_timer)
        self.run_timer(1.0, self.publish_diagnostics)
        # (parts started at activate go here; they stop at deactivate with the timers)

    def release(self) -> None:
        super().release()
        self.sim = None
        self.grasp_action = None
        self._passive = None          # the passive joints of the last state (its design goes with the engine)

    # -- inputs ----------------------------------------------------------------------------------
    def now(self) -> float:
        """s: the simulated time with publish_clock, else the node's clock."""
        if self.sim_clock is not None:
            return self.sim_clock.seconds
        return self.get_clock().now().nanoseconds * 1e-9

    def stamp_msg(self) -> Time:
        """The stamp of every output: the simulated time with publish_clock, else the node's clock."""
        if self.sim_clock is not None:
            ns = self.sim_clock.nanoseconds
            return Time(sec=ns // 10**9, nanosec=ns % 10**9)
        return self.get_clock().now().to_msg()

    def on_command(self, msg: Float64MultiArray) -> None:
        if not self.active:
            self.refuse('actuator_force')
            return
        data = list(msg.data)
        problem = actuator_force_problem(data, self.v['max_actuator_force'])
        if problem:
            self.rejected += 1
            self.command_problem = problem
            self.get_logger().warn(f'{problem}; keeping {self.command.tolist()}', throttle_duration_sec=1.0)
            self.publish_diagnostics()
            return
        self.grasp_action.on_raw_command()          # last command wins: a running goal is aborted
        self.command = np.broadcast_to(np.asarray(data, float), (N_FINGERS,)).copy()
        self.command_problem = ''
        # the new command acts at once: step to just past now (those steps count towards the
        # simulated time, so commands do not make it run ahead of the clock); published at once
        # only if that keeps within publish_rate, else by the timer
        self.advance(lead=True)
        self.publish_if_due()

    def goal_refusal(self) -> str:
        """Why a grasp goal is refused now ('' while active)."""
        return '' if self.active else f'hand_sim is {self.state} (activate it first)'

    def on_deactivate(self, state):
        if self.grasp_action is not None:           # its states stop coming: end it now, with the reason
            self.grasp_action.preempt('hand_sim deactivated')
        return super().on_deactivate(state)

    def set_command(self, force) -> None:
        """A force (N, 1 or 3 values, valid) from the grasp action: acts at once, as a valid actuator_force."""
        self.command = np.broadcast_to(np.asarray(force, float), (N_FINGERS,)).copy()
        self.command_problem = ''
        self.advance(lead=True)
        self.publish_if_due()

    def on_reset(self, request, response):
        if not self.active:
            self.refuse('~/reset')
            response.success = False
            response.message = f'refused: hand_sim is {self.state} (activate it first)'
            return response
        self.grasp_action.on_reset()
        self.sim.reset()
        self.command = np.zeros(N_FINGERS)
        self.pacer.reset()
        if self.v['marker_rate'] > 0:           # a viewer drops every marker; the next state adds them again
            self.pub_markers.publish(marker_array(delete_all(), self.v['frame_id'], self.stamp_msg()))
            self.last_markers = None
        response.success = True
        response.message = 'hand opened, state cleared, actuator force set to 0 N'
        self.publish(self.sim.state)          # the open hand at once, before the reply (rare: not rate-limited)
        self.publish_timer.reset()
        return response

    def follow_type(self, changes: dict) -> dict:
        """A new workpiece.type starts from its own default size and centred pose, and the parameters
        say so (a `ros2 param dump` then loads back), unless the same call sets them."""
        if 'workpiece.type' in changes and changes['workpiece.type'] != self.v['workpiece.type']:
            return {'workpiece.size': [0.0], 'workpiece.pose': [0.0]}
        return {}

    def on_change(self, changes: dict) -> str:
        """Run-time parameters (watch_parameters): validate all, then apply; '' or the reason."""
        wp = None
        if any(k.startswith('workpiece.') for k in changes):
            try:
                wp = workpiece_from(str(changes.get('workpiece.type', self.v['workpiece.type'])),
                                    changes.get('workpiece.size', self.v['workpiece.size']),
                                    changes.get('workpiece.pose', self.v['workpiece.pose']))
            except WorkpieceError as exc:
                return str(exc)
            problem = workpiece_problem(*self.design, wp)
            if problem:
                return problem
        if 'hand.gravity' in changes:
            try:
                physics_from({**self.v, **changes})
            except ValueError as exc:
                return str(exc)
        self.v.update(changes)
        if 'hand.gravity' in changes and hasattr(self.sim, 'set_gravity'):
            self.sim.set_gravity(changes['hand.gravity'])
        if wp is not None:
            self.sim.set_workpiece(wp)
            self.get_logger().info(f'workpiece now {wp.type} {list(wp.size)} at {list(wp.pose)}')
        return ''

    # -- stepping and outputs ------------------------------------------------------------------------
    def advance(self, lead: bool = False) -> None:
        """Take the steps due at the node's clock (StepPacer; a stall beyond 0.5 s is skipped); with
        publish_clock, due at real_time_factor x the wall clock, and /clock published after them."""
        clock = self.sim_clock
        n = self.pacer.due(self.now() if clock is None else clock.target(time.monotonic()), lead=lead)
        if n:
            self.sim.steps(self.command, self.dt, n)
            if clock is not None:
                clock.advance(n)
                self.pub_clock.publish(Clock(clock=self.stamp_msg()))

    def on_timer(self) -> None:
        self.advance()
        self.publish(self.sim.state)

    def publish_if_due(self) -> None:
        """Publish now if the last publication is a period old, and restart the timer's period from
        now, so that joint_states and contact_forces never exceed publish_rate."""
        if self.last_publish is None or self.now() - self.last_publish >= self.period:
            self.publish(self.sim.state)
            self.publish_timer.reset()

    def publish(self, st: HandState) -> None:
        stamp = self.stamp_msg()
        self.last_publish = stamp.sec + stamp.nanosec * 1e-9
        frame = self.v['frame_id']
        prefix = self.v['joint_prefix']
        js = JointState()
        js.header.stamp = stamp
        js.header.frame_id = frame
        for i in range(N_FINGERS):
            for j, name in enumerate(('theta1', 'theta2', 'theta6', 'theta7')):
                js.name.append(f'{prefix}finger_{i + 1}_{name}')
                js.position.append(float(st.q[i, j]))
                js.velocity.append(float(st.qdot[i, j]))
                js.effort.append(float(st.torque[i, j]))
            js.name.append(f'{prefix}finger_{i + 1}_actuator')
            js.position.append(float(st.d0[i]))
            js.velocity.append(float(st.d0dot[i]))
            js.effort.append(float(st.f10[i]))
        self.add_passive_joints(js, st, prefix)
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
        self.note_faults(st)
        self.publish_markers(st, stamp)
        self.grasp_action.on_state(st, js, cf)      # the monitor's verdict of this state; the goal's progress

    def add_passive_joints(self, js: JointState, st: HandState, prefix: str) -> None:
        """The tree's passive joints after the 15 above (hand_grasp.description: the spherical mechanism's
        coupler, the transmission; rad, rad/s), so that robot_state_publisher places every link of the URDF;
        effort 0: no actuator, no spring on them."""
        key = st.q.tobytes() + st.qdot.tobytes()
        if self._passive is None or self._passive[0] != key:     # 1 ms: once per distinct state
            pos, vel = passive_joint_state(self.sim.params, self.sim.hand, st.q, st.qdot)
            names = [f'{prefix}finger_{i}_{j}' for i in range(1, N_FINGERS + 1) for j in PASSIVE]
            self._passive = (key, names, pos.ravel().tolist(), vel.ravel().tolist())
        _, names, pos, vel = self._passive
        js.name.extend(names)
        js.position.extend(pos)
        js.velocity.extend(vel)
        js.effort.extend([0.0] * len(pos))

    def publish_markers(self, st: HandState, stamp) -> None:
        """The markers of ``st`` (hand_grasp.viz.markers), stamped as its joint_states, if a period of
        marker_rate has passed since the last ones."""
        rate = self.v['marker_rate']
        if rate <= 0 or (self.last_markers is not None and self.last_publish - self.last_markers < 1.0 / rate):
            return
        self.last_markers = self.last_publish
        wp = self.sim.workpiece
        specs = hand_markers(self.sim.params, self.sim.hand, st.q, st.force, st.in_contact, st.position, st.normal,
                             (wp.type, wp.size, wp.pose), link_thickness=self.sim.config.link_thickness,
                             force_scale=self.v['marker_force_scale'], prefix=self.v['joint_prefix'])
        self.pub_markers.publish(marker_array(specs, self.v['frame_id'], stamp))

    def publish_diagnostics(self) -> None:
        arr = DiagnosticArray()
        arr.header.stamp = self.stamp_msg()
        level = DiagnosticStatus.WARN if self.command_problem else DiagnosticStatus.OK
        msg = self.command_problem or f'actuator_force {self.command.tolist()} N'
        arr.status.append(DiagnosticStatus(level=level, name=self.diag_name, message=msg,
                                           hardware_id=self.v['hardware_id'], values=[
                                               KeyValue(key='rejected_commands', value=str(self.rejected)),
                                               KeyValue(key='sim_time', value=f'{self.sim.t:.3f}'),
                                               KeyValue(key='skipped_time', value=f'{self.pacer.skipped:.3f}'),
                                               KeyValue(key='engine', value=self.v['engine']),
                                               *self.grasp_action.diagnostic_values(),
                                               *self.physics_values(), *self.clock_values()]))
        arr.status.append(self.fingers_status())
        arr.status.append(self.model_status())
        self.pub_diag.publish(arr)

    def note_faults(self, st: HandState) -> None:
        """When the FAULT fingers or their reasons change: an error log line (or one saying they cleared) and
        /diagnostics at once."""
        faults = fault_text(st)
        words = [re.sub(_NUMBER, '#', f) for f in faults]          # the same faults with other numbers: no change
        if words == [re.sub(_NUMBER, '#', f) for f in self.faults]:
            self.faults = faults
            return
        log = self.get_logger()
        if faults:
            log.error('hand_sim: ' + '; '.join(faults))
        else:
            log.info('hand_sim: no finger faulted any more (' + '; '.join(self.faults) + ' cleared)')
        self.faults = faults
        self.publish_diagnostics()

    def model_status(self) -> DiagnosticStatus:
        """'<ns>/hand_grasp: hand_sim model': ERROR naming each FAULT finger and why (sim.quasistatic.fault_text),
        else OK."""
        faults = self.faults
        return DiagnosticStatus(
            level=DiagnosticStatus.ERROR if faults else DiagnosticStatus.OK, name=self.model_diag_name,
            hardware_id=self.v['hardware_id'],
            message='; '.join(faults) if faults else 'every finger valid, contact forces within their bounds',
            values=[KeyValue(key='fault_fingers', value=' '.join(f.split(':')[0].split()[1] for f in faults))])

    def fingers_status(self) -> DiagnosticStatus:
        """'<ns>/hand_grasp: hand_sim fingers': WARN naming the links of two fingers that pass through each
        other (hand_grasp.fingers; the quasi-static engine has no finger-finger contact), else OK."""
        st = self.sim.state
        ov = finger_overlaps(link_segments(self.sim.params, self.sim.hand, st.q), self.sim.config.link_thickness)
        return DiagnosticStatus(
            level=DiagnosticStatus.WARN if ov else DiagnosticStatus.OK, name=self.fingers_diag_name,
            hardware_id=self.v['hardware_id'],
            message=interpenetration_message(ov) or 'no two fingers meet',
            values=[KeyValue(key='overlapping_link_pairs', value=str(len(ov))),
                    KeyValue(key='deepest_overlap', value=f'{ov[0].depth:.4f}' if ov else '0')])


    def clock_values(self) -> list[KeyValue]:
        """publish_clock: the simulated time (s) and real_time_factor."""
        if self.sim_clock is None:
            return []
        return [KeyValue(key='clock', value=f'{self.sim_clock.seconds:.3f}'),
                KeyValue(key='real_time_factor', value=f'{self.sim_clock.real_time_factor:g}')]

    def physics_values(self) -> list[KeyValue]:
        """mujoco: the contacts contact_forces has no place for (number, N) and the workpiece's centre (m)."""
        if not hasattr(self.sim, 'other_contacts'):
            return []
        out = [KeyValue(key=f'{k}_contacts', value=f'{n} ({f:.3f} N)')
               for k, (n, f) in self.sim.other_contacts().items()]
        x = self.sim.workpiece_position()
        return out + [KeyValue(key='workpiece_position', value=' '.join(f'{c:.4f}' for c in x))]


def main(argv: list[str] | None = None) -> int:
    return run('hand_sim', SUMMARY, SPECS, TOPICS, HandSimNode, argv, warm_up=warmup.sim_paths)


if __name__ == '__main__':
    sys.exit(main())

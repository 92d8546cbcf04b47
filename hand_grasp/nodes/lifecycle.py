"""Managed (lifecycle) nodes: what hand_sim and stability_monitor share (rclpy.lifecycle, public API).

    unconfigured --configure--> inactive --activate--> active --deactivate--> inactive --cleanup--> unconfigured
    any of them --shutdown--> finalized (the process then exits 0)

- constructor: every parameter declared (so that ``ros2 param set`` works while unconfigured); a value
  rclpy refuses is remembered, not fatal, unless ``autostart`` (then the node stops, exit 2, as before);
- configure: parameters read and validated (``configure()`` of the node); a bad one FAILS the
  transition with the parameter named in the log and on /diagnostics; publishers (managed:
  ``own_publisher``), subscriptions and services created;
- activate: publishers enabled, timers started (``activate()``); deactivate: timers stopped, publishers
  silent, commands refused with a reason (``refuse``: log, diagnostic, counted); cleanup: everything of
  configure released.

Parameters marked read-only in a node's specs are read at configure: settable while unconfigured,
refused while configured ("read-only while the node is inactive"), their ROS descriptors not read-only.

With ``use_sim_time`` a node that has seen no /clock for CLOCK_TIMEOUT s of wall time says so: a log
warning once, a '<node> clock' WARN status on /diagnostics every CLOCK_TIMEOUT s while it lasts (its
other diagnostics wait for the clock), and an info line and an OK status once /clock is back.
"""
from __future__ import annotations

import dataclasses
import time
from typing import Any, Callable, Sequence

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock as ClockMsg

from .common import Param, StartupError, declare, watch_parameters, with_namespace

AUTOSTART = Param('autostart', True, 'true: configure and activate at start (as ros2 run); false: start '
                  'unconfigured, for a lifecycle manager (ros2 lifecycle set NODE configure)', read_only=True)
#: s of wall time without a /clock message after which a node on use_sim_time says so
CLOCK_TIMEOUT = 1.0
#: s of wall time between two diagnostics of refused commands (each refusal is counted)
REFUSAL_DIAG_PERIOD = 0.5
SUCCESS, FAILURE, ERROR = (TransitionCallbackReturn.SUCCESS, TransitionCallbackReturn.FAILURE,
                           TransitionCallbackReturn.ERROR)


class ManagedNode(LifecycleNode):
    """A LifecycleNode whose parameters are declared from ``specs`` and read at configure.

    A subclass implements ``configure()`` (read ``self.v``, raise StartupError/ValueError naming a
    parameter; create entities with own_publisher / own_subscription / own_service), ``activate()``
    (timers with run_timer), and may extend ``release()``; it ends its constructor with ``start()``.
    """

    def __init__(self, name: str, specs: Sequence[Param],
                 defaults: Callable[['ManagedNode'], dict[str, Any]] | None = None) -> None:
        """``defaults(node)``: defaults that replace some specs' (e.g. derived from the namespace)."""
        super().__init__(name)
        self.specs = list(specs)
        self.fixed = {s.name for s in specs if s.read_only and s.name != AUTOSTART.name}   # read at configure
        self.problems: dict[str, str] = {}          # values rclpy refused at declaration, by parameter
        relaxed = [dataclasses.replace(s, read_only=False) if s.name in self.fixed else s for s in specs]
        self.v = declare(self, relaxed, defaults(self) if defaults else None, problems=self.problems)
        self.autostart = bool(self.v.get(AUTOSTART.name, True)) or AUTOSTART.name in self.problems
        if self.autostart and self.problems:
            raise StartupError(next(iter(self.problems.values())))
        self.state = 'unconfigured'
        self._starting = False                      # in start(): autostart's configure and activate
        self.finalized = False                      # run() leaves its loop
        self.configure_problem = ''
        self.refused = 0                            # commands refused while not active
        self.refused_what = ''
        self._last_refusal_diag: float | None = None
        self._owned: list[tuple[Callable[[Any], Any], Any]] = []   # (destroy, entity) of configure
        self._running: list[Any] = []               # timers of activate
        self.diag_prefix = with_namespace(self, 'hand_grasp')
        # plain (not managed): it says why a node is silent while it is not active
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.last_clock_msg: float | None = None    # s, steady, of the last /clock received
        self.clock_silent = False
        self._clock_said = 0.0                      # s, steady, of the last '<node> clock' WARN
        for srv in self.services:                   # rclpy raises on a transition the state has not
            if srv.srv_name.endswith('/change_state'):
                srv.callback = self._refusing_impossible(srv.callback)

    def _refusing_impossible(self, change_state: Callable[[Any, Any], Any]) -> Callable[[Any, Any], Any]:
        """~/change_state answering success false to a transition not possible from the current state
        (rclpy 7.1.6 raises RCLError out of the executor, which would end the node), with a log line."""
        def handle(request, response):
            try:
                return change_state(request, response)
            except Exception as exc:
                t = request.transition
                self.get_logger().warn(f'transition {t.label or t.id} refused: not possible from {self.state} '
                                       f'({str(exc).split(",")[0]})')
                response.success = False
                return response
        return handle

    # -- what a node implements --------------------------------------------------------------------
    def configure(self) -> None:
        """Read self.v, validate, build the core and the entities (raise StartupError naming a parameter)."""

    def activate(self) -> None:
        """Start the timers (run_timer): the parts that run only while active."""

    def watch(self, on_change: Callable[[dict], str], add: Callable[[dict], dict] | None = None) -> None:
        """watch_parameters, with the parameters read at configure refused while configured and every
        change only stored while unconfigured (read at the next configure)."""
        def guarded(changes: dict) -> str:
            if self.state == 'unconfigured':
                for k in changes:
                    self.problems.pop(k, None)
                self.v.update(changes)
                return ''
            if self.state == 'finalized':
                return f"parameter '{sorted(changes)[0]}': the node is finalized (shut down)"
            fixed = sorted(k for k in changes if k in self.fixed)
            if fixed:
                return (f"parameter '{fixed[0]}': read-only while the node is {self.state} (read at configure: "
                        'deactivate and clean up the node, set it, configure again)')
            return on_change(changes)
        watch_parameters(self, self.specs, guarded, add=add)

    def start(self) -> None:
        """autostart: configure and activate now (StartupError naming the problem if either fails);
        else stay unconfigured and say so."""
        if not self.autostart:
            self.get_logger().info('unconfigured (autostart false): waiting for configure '
                                   f'(ros2 lifecycle set {self.get_fully_qualified_name()} configure)')
            self.publish_lifecycle()
            return
        self._starting = True
        try:
            if self.trigger_configure() != SUCCESS:
                raise StartupError(self.configure_problem or 'configure failed')
            if self.trigger_activate() != SUCCESS:
                raise StartupError(self.configure_problem or 'activate failed')
        finally:
            self._starting = False

    # -- entities ------------------------------------------------------------------------------------
    def own_publisher(self, msg_type, topic: str, qos):
        """A managed publisher (silent unless active), destroyed at cleanup."""
        pub = self.create_lifecycle_publisher(msg_type, topic, qos)
        self._owned.append((self.destroy_lifecycle_publisher, pub))
        return pub

    def own_subscription(self, *args, **kwargs):
        sub = self.create_subscription(*args, **kwargs)
        self._owned.append((self.destroy_subscription, sub))
        return sub

    def own_service(self, *args, **kwargs):
        srv = self.create_service(*args, **kwargs)
        self._owned.append((self.destroy_service, srv))
        return srv

    def run_timer(self, period: float, callback: Callable[[], None], clock=None):
        """A timer of activate (s), destroyed at deactivate."""
        t = self.create_timer(period, callback, clock=clock)
        self._running.append(t)
        return t

    def stop_timers(self) -> None:
        for t in self._running:
            self.destroy_timer(t)
        self._running.clear()

    def release(self) -> None:
        """Everything of configure and activate destroyed (cleanup, shutdown, error, a failed configure)."""
        self.stop_timers()
        for destroy, entity in reversed(self._owned):
            destroy(entity)
        self._owned.clear()

    # -- transitions (rclpy calls them from the lifecycle services or trigger_*) ----------------------
    def read_parameters(self) -> dict[str, Any]:
        """The current values of the declared parameters, lists as floats."""
        out = {}
        for s in self.specs:
            value = self.get_parameter(s.name).value
            out[s.name] = [float(x) for x in value] if isinstance(s.default, list) else value
        return out

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        try:
            if self.problems:
                raise StartupError(next(iter(self.problems.values())))
            self.v = self.read_parameters()
            self.configure()
            self.own_clock_watch()
        except (StartupError, ValueError) as exc:
            return self.failed(str(exc))
        except Exception as exc:                  # a bug: logged, resources released, back to unconfigured
            self.configure_problem = f'{type(exc).__name__}: {exc}'
            self.get_logger().error(f'configure: {self.configure_problem}')
            self.release()
            return ERROR
        self.configure_problem = ''
        self.state = 'inactive'
        self.get_logger().info('configured (inactive)')
        if not self._starting:                  # autostart: /diagnostics as before lifecycle (nothing extra)
            self.publish_lifecycle()
        return super().on_configure(state)

    def failed(self, reason: str) -> TransitionCallbackReturn:
        """A configure that fails: released, logged with the reason (naming the parameter), on /diagnostics."""
        self.release()
        self.configure_problem = reason
        if not self._starting:                  # at autostart the FATAL line of run() says it, once
            self.get_logger().error(f'configure failed: {reason}')
            self.publish_lifecycle()
        return FAILURE

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        ret = super().on_activate(state)          # the managed publishers first
        if ret != SUCCESS:
            return ret
        self.state = 'active'
        self.last_clock_msg = time.monotonic()
        self.clock_silent = False
        self.activate()
        if self.use_sim_time():
            self.run_timer(CLOCK_TIMEOUT / 4, self.check_clock, clock=self.steady)
        if not self._starting:
            self.publish_lifecycle()
        self.get_logger().info('active')
        return SUCCESS

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.stop_timers()
        self.state = 'inactive'
        self.get_logger().info('inactive: nothing published, commands refused')
        self.publish_lifecycle()
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.release()
        self.state = 'unconfigured'
        self.get_logger().info('cleaned up (unconfigured)')
        self.publish_lifecycle()
        return super().on_cleanup(state)

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.release()
        self.state = 'finalized'
        self.get_logger().info(f'shut down (from {state.label}): exiting')
        self.publish_lifecycle()
        self.finalized = True
        return super().on_shutdown(state)

    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.release()
        self.state = 'unconfigured'
        self.get_logger().error(f'error in a transition from {state.label}: resources released, unconfigured')
        return SUCCESS

    # -- inactive: refusals, diagnostics ------------------------------------------------------------
    @property
    def active(self) -> bool:
        return self.state == 'active'

    def refuse(self, what: str) -> None:
        """A command (message or service call) that came while the node is not active: counted, logged
        (at most once a second) and on /diagnostics (at most every REFUSAL_DIAG_PERIOD s)."""
        self.refused += 1
        self.refused_what = what
        self.get_logger().warn(f'{what} refused: the node is {self.state} (activate it first)',
                               throttle_duration_sec=1.0)
        now = time.monotonic()
        if self._last_refusal_diag is None or now - self._last_refusal_diag >= REFUSAL_DIAG_PERIOD:
            self._last_refusal_diag = now
            self.publish_lifecycle()

    def lifecycle_status(self) -> DiagnosticStatus:
        """'<prefix>: <node> lifecycle': OK active, WARN otherwise, ERROR after a failed configure."""
        level, msg = DiagnosticStatus.OK, self.state
        if self.state != 'active':
            level = DiagnosticStatus.WARN
            msg = f'{self.state}: nothing published, commands refused'
            if self.refused_what:
                msg += f' (last: {self.refused_what})'
        if self.state == 'unconfigured' and self.configure_problem:
            level, msg = DiagnosticStatus.ERROR, f'unconfigured: configure failed: {self.configure_problem}'
        return DiagnosticStatus(level=level, name=f'{self.diag_prefix}: {self.get_name()} lifecycle', message=msg,
                                hardware_id=str(self.v.get('hardware_id', self.get_name())), values=[
                                    KeyValue(key='state', value=self.state),
                                    KeyValue(key='refused_commands', value=str(self.refused)),
                                    KeyValue(key='autostart', value=str(self.autostart).lower())])

    def publish_lifecycle(self) -> None:
        self.publish_statuses([self.lifecycle_status()])

    def publish_statuses(self, statuses: list[DiagnosticStatus]) -> None:
        """On /diagnostics, stamped by the node's clock (simulated time with use_sim_time)."""
        arr = DiagnosticArray(status=statuses)
        arr.header.stamp = self.stamp_msg()
        self.pub_diag.publish(arr)

    def stamp_msg(self):
        """The stamp of the node's outputs (builtin_interfaces/Time); hand_sim with publish_clock overrides."""
        return self.get_clock().now().to_msg()

    # -- use_sim_time without /clock ----------------------------------------------------------------------
    def use_sim_time(self) -> bool:
        return bool(self.get_parameter('use_sim_time').value)

    def own_clock_watch(self) -> None:
        """With use_sim_time: a raw subscription of /clock that only notes when one arrives (wall time)."""
        if self.use_sim_time():
            self.own_subscription(ClockMsg, '/clock', self.on_clock_seen,
                                  QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT), raw=True)

    def on_clock_seen(self, _data: bytes) -> None:
        self.last_clock_msg = time.monotonic()
        if self.clock_silent:
            self.clock_silent = False
            self.get_logger().info('/clock received again: the node follows simulated time')
            self.publish_statuses([self.clock_status('')])

    def check_clock(self) -> None:
        """Every CLOCK_TIMEOUT / 4 s of wall time while active: no /clock for CLOCK_TIMEOUT s -> a log
        warning once, and the '<node> clock' WARN status every CLOCK_TIMEOUT s until /clock comes (the
        node's own diagnostics run on the clock that stands still)."""
        if self.last_clock_msg is None:
            return
        now = time.monotonic()
        silent = now - self.last_clock_msg
        if silent < CLOCK_TIMEOUT or (self.clock_silent and now - self._clock_said < CLOCK_TIMEOUT):
            return
        why = ('use_sim_time is true but no /clock for 1 s: the node\'s time stands still (its timers, stamps '
               'and STALE checks wait for /clock; publish it, e.g. hand_sim publish_clock:=true, or set '
               'use_sim_time false)')
        if not self.clock_silent:
            self.get_logger().warn(why)
        self.clock_silent = True
        self._clock_said = now
        self.publish_statuses([self.clock_status(why, silent)])

    def clock_status(self, problem: str, silent: float = 0.0) -> DiagnosticStatus:
        """'<prefix>: <node> clock': WARN with the reason while /clock is missing (``silent`` s of wall
        time), OK once it is back."""
        return DiagnosticStatus(level=DiagnosticStatus.WARN if problem else DiagnosticStatus.OK,
                                name=f'{self.diag_prefix}: {self.get_name()} clock',
                                message=problem or '/clock received', hardware_id=str(self.v.get('hardware_id', '')),
                                values=[KeyValue(key='use_sim_time', value='true'),
                                        KeyValue(key='no_clock_for', value=f'{silent:.1f}')])

"""Installed nodes as processes on an isolated ROS domain, and an in-process node that collects,
publishes and calls services: what the demo, the benchmarks and the tests share.

Domain ids stay in 0..101 (DOMAIN_ID_MAX: with Fast DDS's port formula, higher ids reach the
ephemeral port range on Linux). An id is reserved for this process by binding TCP port
32768 + id, the convention of ROS's domain_coordinator (ament_cmake_ros's isolated tests), so
runs side by side on one machine never share a domain.
"""
from __future__ import annotations

import os
import socket

DOMAIN_ID_MAX = 101
RESERVATION_PORT_BASE = 32768          # domain_coordinator's: port 32768 + id held = id in use
_reserved: dict[int, socket.socket] = {}
# s: the default bound of Collector's waits, which end as soon as their condition holds. Generous: on a
# loaded machine (two test workers and another user's process on two cores) a node's start, discovery
# included, took over 15 s
WAIT_TIMEOUT = 60.0


def try_reserve_domain_id(domain: int) -> bool:
    """Reserve ``domain`` for this process unless another process holds it; whether it is ours now."""
    if domain in _reserved:
        return True
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        s.bind(('', RESERVATION_PORT_BASE + domain))
    except OSError:
        s.close()
        return False
    _reserved[domain] = s
    return True


def reserve_domain_ids(n: int, first: int | None = None) -> list[int]:
    """``n`` ROS_DOMAIN_IDs in 1..DOMAIN_ID_MAX that no other process has reserved, held until this
    process exits (or release_domain_ids). The search starts at ``first`` (default: from the process
    id). RuntimeError when fewer than ``n`` are free."""
    start = (os.getpid() % DOMAIN_ID_MAX) if first is None else first - 1
    out = []
    for k in range(DOMAIN_ID_MAX):
        d = 1 + (start + k) % DOMAIN_ID_MAX
        if d not in out and try_reserve_domain_id(d):
            out.append(d)
            if len(out) == n:
                return out
    release_domain_ids(out)
    raise RuntimeError(f'only {len(out)} of the {n} ROS domain ids needed are free in 1..{DOMAIN_ID_MAX} '
                       f'(ports {RESERVATION_PORT_BASE + 1}..{RESERVATION_PORT_BASE + DOMAIN_ID_MAX} in use)')


def release_domain_ids(ids) -> None:
    """Give reserved ids back."""
    for d in ids:
        s = _reserved.pop(d, None)
        if s is not None:
            s.close()


def isolated_domain_id(offset: int = 0) -> int:
    """A ROS_DOMAIN_ID in [1, 101] reserved for this process (see reserve_domain_ids), so that parallel
    runs do not meet; ``offset`` starts the search elsewhere, for a second id."""
    return reserve_domain_ids(1, first=1 + (os.getpid() + offset) % DOMAIN_ID_MAX)[0]


def ros_env(domain_id: int) -> dict[str, str]:
    """The current environment with ROS_DOMAIN_ID set and discovery limited to this host."""
    env = dict(os.environ)
    env['ROS_DOMAIN_ID'] = str(domain_id)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env.setdefault('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp')
    return env


def stop_process(proc, timeout: float = 10.0):
    """Stop a ROS process as a user would (SIGINT), SIGKILL only if it does not exit within ``timeout`` s.

    A SIGKILLed DDS participant leaves its shared-memory files in /dev/shm (remove_zombie_shm).
    Returns the exit code.
    """
    import signal
    import subprocess
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return proc.returncode


def executable(name: str, package: str = 'hand_grasp') -> str:
    """Path of an installed executable, resolved as `ros2 run PACKAGE NAME` does."""
    from pathlib import Path

    from ament_index_python.packages import get_package_prefix
    path = Path(get_package_prefix(package)) / 'lib' / package / name
    if not path.is_file():
        raise FileNotFoundError(f'{path} (is the workspace built and sourced?)')
    return str(path)


def output_log():
    """A temporary file for a child's stdout and stderr that this process reads while the child writes:
    opened O_APPEND, because the child shares the file's offset, which each read here rewinds. A
    TemporaryFile(mode='a+') is not: Python opens it by descriptor and O_APPEND is never set, so a line
    the child wrote while a read had rewound landed at 0, over the start of the log (a node's ready line
    overwritten: "not ready" after 120 s in test_node_shutdown)."""
    import fcntl
    import tempfile
    log = tempfile.TemporaryFile(mode='a+')
    fcntl.fcntl(log.fileno(), fcntl.F_SETFL, fcntl.fcntl(log.fileno(), fcntl.F_GETFL) | os.O_APPEND)
    return log


class NodeProcess:
    """Run an installed node as a subprocess on a ROS domain; stops it (SIGINT, then SIGKILL) on exit.

    >>> with NodeProcess('stability_monitor', domain_id=42, params={'warn_margin': 0.05}) as proc: ...
    """

    def __init__(self, name: str, *, domain_id: int, params: dict | None = None, params_file: str | None = None,
                 args: list[str] | None = None, env: dict[str, str] | None = None) -> None:
        """``env``: variables set for this process on top of ros_env(domain_id)."""
        self.cmd = [executable(name), *(args or []), '--ros-args']
        if params_file:
            self.cmd += ['--params-file', params_file]
        for k, v in (params or {}).items():
            self.cmd += ['-p', f'{k}:={_ros_value(v)}']
        self.env = dict(ros_env(domain_id), **(env or {}))
        self.proc = None
        self.log = None

    def __enter__(self) -> 'NodeProcess':
        import subprocess
        self.log = output_log()
        self.proc = subprocess.Popen(self.cmd, env=self.env, stdout=self.log, stderr=subprocess.STDOUT)
        return self

    def alive(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def output(self) -> str:
        self.log.flush()
        self.log.seek(0)
        return self.log.read()

    def stop(self, timeout: float = 10.0) -> int:
        return stop_process(self.proc, timeout)

    def __exit__(self, *exc) -> None:
        self.stop()
        self.log.close()


def _ros_value(v) -> str:
    if isinstance(v, bool):
        return 'true' if v else 'false'
    if isinstance(v, (list, tuple)):
        return '[' + ','.join(_ros_value(x) for x in v) + ']'
    return repr(v) if isinstance(v, float) else str(v)


class Collector:
    """An in-process node on its own context that records messages of some topics (raw: CDR bytes).

    >>> with Collector({'grasp_stability': GraspStability}) as c: c.wait(lambda: c.count('grasp_stability') > 0)
    """

    def __init__(self, topics: dict, *, domain_id: int | None = None, name: str = 'hand_grasp_test_collector',
                 raw: bool = False, events: bool = False) -> None:
        """``events``: spun by rclpy's events executor (where this rclpy has it), for a benchmark's rates."""
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.ctx)
        self.messages: dict[str, list] = {t: [] for t in topics}
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        self.subscriptions = {
            topic: self.node.create_subscription(mtype, topic, lambda m, t=topic: self.messages[t].append(m), qos,
                                                 raw=raw)
            for topic, mtype in topics.items()}
        self.executor = SingleThreadedExecutor(context=self.ctx)
        if events:
            try:
                from rclpy.experimental import EventsExecutor
                self.executor = EventsExecutor(context=self.ctx)
            except ImportError:
                pass
        self.executor.add_node(self.node)
        self._clients: dict[tuple, object] = {}

    def publisher(self, mtype, topic: str):
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        return self.node.create_publisher(mtype, topic, QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))

    def count(self, topic: str) -> int:
        return len(self.messages[topic])

    def spin(self, seconds: float) -> None:
        import time
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.05, max(0.0, end - time.monotonic())))

    def _drain(self, limit: int = 1000) -> None:
        """Take every message already waiting (one spin_once handles one callback)."""
        for _ in range(limit):
            before = sum(len(v) for v in self.messages.values())
            self.executor.spin_once(timeout_sec=0)
            if sum(len(v) for v in self.messages.values()) == before:
                return

    def wait(self, condition, timeout: float = WAIT_TIMEOUT) -> bool:
        """Spin until ``condition()`` holds or ``timeout`` s pass; returns whether it held."""
        import time
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if condition():
                return True
            self.executor.spin_once(timeout_sec=0.05)
            self._drain()
        return bool(condition())

    def wait_for_subscribers(self, pub, n: int = 1, timeout: float = WAIT_TIMEOUT) -> bool:
        """Until ``pub`` is matched with n subscriptions (discovery can take a few seconds)."""
        return self.wait(lambda: pub.get_subscription_count() >= n, timeout)

    def wait_for_publishers(self, topic: str, n: int = 1, timeout: float = WAIT_TIMEOUT) -> bool:
        """Until the collector's subscription of ``topic`` is matched with n publishers."""
        sub = self.subscriptions[topic]
        return self.wait(lambda: sub.get_publisher_count() >= n, timeout)

    def wait_for_node_subscriptions(self, node_name: str, topics, timeout: float = WAIT_TIMEOUT) -> bool:
        """Until the graph shows node ``node_name`` subscribed to every topic in ``topics``."""
        def subscribed() -> bool:
            return all(any(i.node_name == node_name for i in self.node.get_subscriptions_info_by_topic(t))
                       for t in topics)
        return self.wait(subscribed, timeout)

    #: services whose request may be sent again: the server does and answers the same
    IDEMPOTENT = frozenset({'GetState', 'GetParameters', 'ListParameters', 'DescribeParameters', 'GetParameterTypes',
                            'GetAvailableStates', 'GetAvailableTransitions'})

    def client(self, srv_type, name: str):
        """The client of service ``name``, created at the first call and kept: a reply to a new client can
        be lost (Fast DDS drops a response whose reader the server has not matched within 100 ms, which
        the client's ``service_is_ready`` cannot see: a call "ready" and never answered, seen under
        load), so a test creates the clients it will need early and each one meets that race once."""
        key = (srv_type, name)
        if key not in self._clients:
            self._clients[key] = self.node.create_client(srv_type, name)
        return self._clients[key]

    def call(self, srv_type, name: str, request, timeout: float = 30.0, ready_timeout: float = WAIT_TIMEOUT,
             resend: float | None = None):
        """Call service ``name`` and return its response; TimeoutError if it is not available within
        ``ready_timeout`` s or does not answer within ``timeout`` s. The request is sent again every
        ``resend`` s until answered (default 5 s for the IDEMPOTENT services, else never)."""
        import time
        cli = self.client(srv_type, name)
        if not self.wait(cli.service_is_ready, ready_timeout):
            raise TimeoutError(f'{name} not available after {ready_timeout:g} s')
        if resend is None and srv_type.__name__ in self.IDEMPOTENT:
            resend = 5.0
        end = time.monotonic() + timeout
        while True:
            fut = cli.call_async(request)
            left = end - time.monotonic()
            if self.wait(fut.done, left if resend is None else min(resend, left)):
                return fut.result()
            cli.remove_pending_request(fut)
            if resend is None or time.monotonic() >= end:
                raise TimeoutError(f'{name} did not answer within {timeout:g} s')

    def close(self) -> None:
        import rclpy
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.ctx)

    def __enter__(self) -> 'Collector':
        return self

    def __exit__(self, *exc) -> None:
        self.close()

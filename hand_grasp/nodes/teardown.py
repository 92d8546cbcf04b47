"""A node's ROS teardown, with a bound on the time it takes (rclpy imported only when it is used)."""
from __future__ import annotations

import sys
from contextlib import contextmanager
from typing import Any, Iterator

#: s that a node's ROS teardown (executor, destroy_node, rclpy shutdown) may take;
#: under ros2 launch a node that hangs would get SIGTERM after 5 s (which cannot stop it) and SIGKILL after 10 s
TEARDOWN_TIMEOUT = 5.0


@contextmanager
def bounded_teardown(timeout: float | None = None) -> Iterator[None]:
    """Within this block the process ends after ``timeout`` s (default TEARDOWN_TIMEOUT), whatever rcl
    and rmw do; leaving it disarms the watchdog (so ``main()`` may be called in-process).

    Rarely, rclpy's ``destroy_node`` never returns. Caught with gdb (after a sequence of hand_sim +
    stability_monitor pairs stopped together, 1 exit in 120): Fast DDS 2.14 deadlocks in
    rmw_destroy_node -> destroy_participant -> ``DomainParticipant::set_listener(nullptr)``, which waits
    for the participant's listener to be free while a receive thread, inside that listener
    (``onReaderDiscovery``: the other node's readers going away), waits for a mutex (gdb at 8 s);
    in CI and here the node was still there after 20 s. rclpy keeps the GIL in that call, so no
    Python thread or signal handler can run; faulthandler's watchdog is a C thread that can. It
    writes "Timeout (0:00:05)!" and where the process hangs to stderr, and ends it with exit status 1
    (as a SIGKILL would, the participant's
    files stay in /dev/shm: ``fastdds shm clean``, or testing.remove_zombie_shm). The participant goes
    with the last node (the stack above), so the block need not cover the interpreter's exit. One
    such watchdog per process: an earlier ``faulthandler.dump_traceback_later`` is replaced.
    """
    import faulthandler
    sys.stderr.flush()
    faulthandler.dump_traceback_later(TEARDOWN_TIMEOUT if timeout is None else timeout, exit=True,
                                      file=sys.stderr)
    try:
        yield
    finally:
        faulthandler.cancel_dump_traceback_later()


def shut_down(node: Any = None, executor: Any = None) -> None:
    """Every node's end: ``executor.shutdown``, ``node.destroy_node``, ``rclpy.try_shutdown`` (each
    where given), within bounded_teardown."""
    import rclpy
    with bounded_teardown():
        if executor is not None:
            executor.shutdown(timeout_sec=1.0)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()

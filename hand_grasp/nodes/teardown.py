"""A bound on the time a node takes to tear ROS down (no rclpy import: the bag nodes use it too)."""
from __future__ import annotations

import sys

#: s that a node's ROS teardown (executor, destroy_node, rclpy shutdown, interpreter exit) may take
TEARDOWN_TIMEOUT = 10.0


def bound_teardown(timeout: float | None = None) -> None:
    """From here on the process ends within ``timeout`` s (default TEARDOWN_TIMEOUT), whatever rcl
    and rmw do.

    Rarely (1 exit in about 200 under load, in CI), rclpy's ``destroy_node`` never returns: it waits
    inside rcl_node_fini / rmw_destroy_node (Fast DDS). rclpy holds the GIL there, so no Python
    thread or signal handler can run; faulthandler's watchdog is a C thread that can. It writes
    "Timeout (0:00:10)!" and where the process hangs to stderr, and ends it with exit status 1.
    Never cancelled: it also covers the interpreter's exit, where rclpy's last handles are collected.
    """
    import faulthandler
    sys.stderr.flush()
    faulthandler.dump_traceback_later(TEARDOWN_TIMEOUT if timeout is None else timeout, exit=True, file=sys.stderr)

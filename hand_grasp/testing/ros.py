"""Helpers for tests that start real ROS 2 processes: an isolated ROS_DOMAIN_ID, a clean environment."""
from __future__ import annotations

import os


def isolated_domain_id(offset: int = 0) -> int:
    """A ROS_DOMAIN_ID in [1, 101] derived from the process id, so parallel test runs do not meet."""
    return 1 + (os.getpid() + offset) % 101


def ros_env(domain_id: int) -> dict[str, str]:
    """The current environment with ROS_DOMAIN_ID set and discovery limited to this host."""
    env = dict(os.environ)
    env['ROS_DOMAIN_ID'] = str(domain_id)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env.setdefault('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp')
    return env

"""Shared fixtures: every ROS test of this suite runs on its own ROS_DOMAIN_ID, and the shared memory
left by the processes the tests kill on purpose (SIGKILL) is removed at the end."""
from __future__ import annotations

import os

import pytest

from hand_grasp.testing.ros import isolated_domain_id, remove_zombie_shm


@pytest.fixture(scope='session', autouse=True)
def _isolated_ros_domain():
    old = {k: os.environ.get(k) for k in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE')}
    os.environ['ROS_DOMAIN_ID'] = str(isolated_domain_id())
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    yield
    remove_zombie_shm(min_age=0.0)     # every process of the session has ended by now
    for k, v in old.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v

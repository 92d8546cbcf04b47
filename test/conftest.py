"""Session set-up of the suite: its ROS domains, the numba cache, and the shared memory its processes leave.

The suite runs on pytest-xdist workers (`./run.sh test`: `-n 2 --dist loadfile`, a file's tests on
one worker) or in one process (`-n 0`); each worker is a session of its own with four domains.
* ROS_DOMAIN_ID=D set in the environment: worker k runs on D+4k .. D+4k+3 (all of them must stay in
  0..101: D at most 94 with two workers, 98 in one process). Unset: four ids reserved by each worker
  (testing.ros.reserve_domain_ids), so that workers and runs side by side never meet.
  HAND_GRASP_TEST_DOMAINS (set for the processes of a session, e.g. a nested `colcon test`) names them
  outright (four a worker). Tests take theirs with testing.ros.suite_domain(k); ROS_DOMAIN_ID is the first.
* The model's and simulator's numba kernels are compiled once, as the installed nodes import them,
  before any worker starts (warmup.compile_cache: on a fresh machine about 57 s, once, which
  `./run.sh setup` has done already; then 2 s to load them from the cache); a session
  nested in this one (HAND_GRASP_KERNELS_WARMED=1 in its environment) does not warm them again.
* At the end, the Fast DDS files in /dev/shm that the session's own processes held and left behind
  (killed) are removed (testing.shm.ShmTracker); nobody else's.
"""
from __future__ import annotations

import os
import sys

import pytest

from hand_grasp.nodes import warmup
from hand_grasp.testing.ros import SUITE_DOMAINS_VAR, release_domain_ids, suite_domain_ids
from hand_grasp.testing.shm import ShmTracker


def _warm_kernels() -> None:
    for err in warmup.compile_cache():        # the tests of the model will say what is wrong
        print(f'conftest: kernel warm-up failed: {err}', file=sys.stderr)


WARMED_VAR = 'HAND_GRASP_KERNELS_WARMED'     # set for the processes of a session that warmed the cache


def pytest_sessionstart(session: pytest.Session) -> None:
    # the controller (or a run without workers), once; not again in a session nested in it (colcon
    # test, a session started by a test), which finds the kernels in the same cache
    if not hasattr(session.config, 'workerinput') and os.environ.get(WARMED_VAR) != '1':
        _warm_kernels()
        os.environ[WARMED_VAR] = '1'


@pytest.hookimpl(optionalhook=True)
def pytest_configure_node(node) -> None:
    """xdist, on the controller: each worker's slot for its block of domain ids."""
    node.workerinput['hand_grasp_domain_slot'] = int(node.gateway.id.removeprefix('gw'))


def _worker_slot(config: pytest.Config) -> tuple[int, int]:
    """(slot, number of workers) of this session; (0, 1) without xdist."""
    info = getattr(config, 'workerinput', None)
    if info is None:
        return 0, 1
    return info['hand_grasp_domain_slot'], int(info['workercount'])


@pytest.fixture(scope='session', autouse=True)
def _ros_session(pytestconfig: pytest.Config):
    keys = ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE', SUITE_DOMAINS_VAR)
    old = {k: os.environ.get(k) for k in keys}
    try:
        slot, slots = _worker_slot(pytestconfig)
        ids, _given = suite_domain_ids(slot=slot, slots=slots)
    except (ValueError, RuntimeError) as exc:
        pytest.exit(f'ROS domains: {exc}', returncode=4)
    os.environ['ROS_DOMAIN_ID'] = str(ids[0])
    os.environ[SUITE_DOMAINS_VAR] = ','.join(map(str, ids))
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    tracker = ShmTracker().start()
    yield
    tracker.stop()                   # every process of the session has ended by now
    tracker.remove_left_behind()
    release_domain_ids(ids)
    for k, v in old.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v

"""Session set-up of the suite: its ROS domains, the numba cache, and the shared memory its processes leave.

* ROS_DOMAIN_ID set in the environment: the suite runs on the ids ROS_DOMAIN_ID .. ROS_DOMAIN_ID+3
  (it must be at most 98: every id stays in 0..101). Unset: four ids reserved for this session
  (testing.ros.reserve_domain_ids), so that runs side by side do not meet. HAND_GRASP_TEST_DOMAINS
  (set for the processes of a session, e.g. a nested `colcon test`) names them outright. Tests take
  theirs with testing.ros.suite_domain(k); ROS_DOMAIN_ID is the first.
* The model's and simulator's numba kernels are compiled once, as the installed nodes import them,
  before any test starts a node (on a fresh machine about 30 s, once; then loaded from the cache).
* At the end, the Fast DDS files in /dev/shm that the session's own processes held and left behind
  (killed) are removed (testing.shm.ShmTracker); nobody else's.
"""
from __future__ import annotations

import os
import subprocess
import sys

import pytest

from hand_grasp.nodes import warmup
from hand_grasp.testing.ros import SUITE_DOMAINS_VAR, release_domain_ids, suite_domain_ids
from hand_grasp.testing.shm import ShmTracker

# run from outside the source tree, so that hand_grasp is imported from where the nodes import it
# (numba keys its cache by the source file's path)
# every node's kernels (warmup.all_paths), its parts in processes side by side: on a cold cache 65 s
# instead of 77 s on two cores (numba writes each cache file by an atomic rename)
WARM_UP = [f'from hand_grasp.nodes import warmup; warmup.{part.__name__}()' for part in warmup.PARTS]


def _warm_kernels() -> None:
    procs = [subprocess.Popen([sys.executable, '-c', code], cwd='/', stdout=subprocess.DEVNULL,
                              stderr=subprocess.PIPE, text=True) for code in WARM_UP]
    for p in procs:
        _, err = p.communicate(timeout=900)
        if p.returncode != 0:        # the tests of the model will say what is wrong
            print(f'conftest: kernel warm-up failed: {err[-2000:]}', file=sys.stderr)


@pytest.fixture(scope='session', autouse=True)
def _ros_session():
    keys = ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE', SUITE_DOMAINS_VAR)
    old = {k: os.environ.get(k) for k in keys}
    try:
        ids, _given = suite_domain_ids()
    except (ValueError, RuntimeError) as exc:
        pytest.exit(f'ROS domains: {exc}', returncode=4)
    os.environ['ROS_DOMAIN_ID'] = str(ids[0])
    os.environ[SUITE_DOMAINS_VAR] = ','.join(map(str, ids))
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    tracker = ShmTracker().start()
    _warm_kernels()
    yield
    tracker.stop()                   # every process of the session has ended by now
    tracker.remove_left_behind()
    release_domain_ids(ids)
    for k, v in old.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v

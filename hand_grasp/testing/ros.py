"""Helpers for tests that start real ROS 2 processes: the test session's domains, node processes,
collectors, shared-memory cleanup. The process and domain helpers live in hand_grasp.rosproc (the
demo and the benchmarks use them too) and are re-exported here, where users' tests import them.
"""
from __future__ import annotations

import os

from hand_grasp.rosproc import (DOMAIN_ID_MAX, RESERVATION_PORT_BASE, WAIT_TIMEOUT, Collector, NodeProcess,  # noqa: F401
                                executable, isolated_domain_id, output_log, release_domain_ids, reserve_domain_ids,
                                ros_env, stop_process, try_reserve_domain_id)

SUITE_DOMAINS_VAR = 'HAND_GRASP_TEST_DOMAINS'


def suite_domain_ids(env: dict | None = None, n: int = 4, slot: int = 0, slots: int = 1) -> tuple[list[int], bool]:
    """The ``n`` domain ids a test session uses, and whether they were given (not reserved by it).

    ``slot`` of ``slots``: a session run as one of ``slots`` parallel workers (pytest-xdist's worker
    ``slot``), which takes the ``slot``-th block of ``n`` of the ids given, so workers never share one.
    In this order: HAND_GRASP_TEST_DOMAINS=a,b,... (an outer session's, e.g. around `colcon test`;
    ``n * slots`` of them); ROS_DOMAIN_ID=D: D, D+1, ..., D+n*slots-1, which must fit in
    0..DOMAIN_ID_MAX (ValueError otherwise; reserved too where still free, so that other sessions keep
    off them); else n ids reserved for this process.
    """
    env = os.environ if env is None else env
    if not 0 <= slot < slots:
        raise ValueError(f'worker slot {slot} not in 0..{slots - 1}')
    total = n * slots
    listed = env.get(SUITE_DOMAINS_VAR, '').strip()
    if listed:
        try:
            ids = [int(x) for x in listed.split(',')]
        except ValueError:
            raise ValueError(f'{SUITE_DOMAINS_VAR}={listed!r} is not a list of integers') from None
        if len(ids) < total or len(set(ids)) != len(ids) or not all(0 <= d <= DOMAIN_ID_MAX for d in ids):
            raise ValueError(f'{SUITE_DOMAINS_VAR}={listed!r}: {total} different ids in 0..{DOMAIN_ID_MAX} '
                             f'needed ({n} for each of {slots} workers)')
        return ids[slot * n:(slot + 1) * n], True
    given = env.get('ROS_DOMAIN_ID', '').strip()
    if given:
        try:
            d = int(given)
        except ValueError:
            raise ValueError(f'ROS_DOMAIN_ID={given!r} is not an integer') from None
        if not 0 <= d <= DOMAIN_ID_MAX - (total - 1):
            raise ValueError(f'ROS_DOMAIN_ID={d}: the test suite uses ids {d}..{d + total - 1} ({n} for each of '
                             f'{slots} workers), which must lie in 0..{DOMAIN_ID_MAX}: set ROS_DOMAIN_ID to at '
                             f'most {DOMAIN_ID_MAX - (total - 1)}')
        ids = [d + slot * n + k for k in range(n)]
        for x in ids:
            try_reserve_domain_id(x)
        return ids, True
    return reserve_domain_ids(n), False


def suite_domain(k: int = 0) -> int:
    """The k-th domain of this test session (k taken modulo their number): tests that run at the same
    time (a module's node and another test) or one right after another use different k."""
    ids = [int(x) for x in os.environ.get(SUITE_DOMAINS_VAR, '').split(',') if x.strip()]
    if not ids:
        ids = [int(os.environ.get('ROS_DOMAIN_ID') or 0)]
    return ids[k % len(ids)]


def remove_zombie_shm(min_age: float = 5.0, directory: str = '/dev/shm') -> int:
    """Remove the Fast DDS shared-memory files whose owner is gone (killed), whoever it was, as
    ``fastdds shm clean`` does; returns how many locks. A test session removes only what its own
    processes left (testing.shm.ShmTracker).

    Each segment ``fastrtps_<16 hex>`` and each port ``fastrtps_port<N>`` (with its
    ``sem.fastrtps_port<N>_mutex``) has a lock file ``<name>_el`` that its live owner holds (flock);
    a lock that can be taken means a dead owner (the rule of Fast DDS's `fastdds shm clean`). Files
    younger than ``min_age`` s are left, as a participant starting now may not hold its lock yet.
    """
    import fcntl
    import re
    import time
    from pathlib import Path
    root = Path(directory)
    if not root.is_dir():
        return 0
    removed = 0
    for lock in root.glob('fastrtps_*_el'):
        name = lock.name[:-3]
        if re.fullmatch(r'fastrtps_[0-9a-f]{16}', name):
            files = [root / name]
        elif re.fullmatch(r'fastrtps_port\d+', name):
            files = [root / name, root / f'sem.{name}_mutex']
        else:
            continue
        try:
            if time.time() - lock.stat().st_mtime < min_age:
                continue
            with open(lock, 'ab') as fd:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)     # raises if the owner is alive
                for f in files:
                    f.unlink(missing_ok=True)
                lock.unlink(missing_ok=True)
                removed += 1
        except OSError:
            continue
    return removed


def workpiece_request(wp):
    """A rcl_interfaces SetParameters request that gives hand_sim the workpiece ``wp``
    (hand_grasp.sim.workpiece.Workpiece: type, size in m, pose in m and rad) at run time."""
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters

    def doubles(xs) -> ParameterValue:
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=[float(x) for x in xs])
    return SetParameters.Request(parameters=[
        Parameter(name='workpiece.type', value=ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=wp.type)),
        Parameter(name='workpiece.size', value=doubles(wp.size)), Parameter(name='workpiece.pose', value=doubles(wp.pose))])

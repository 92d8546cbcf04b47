"""Each custom message crosses between two processes over Fast DDS with every field intact."""
from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

rclpy = pytest.importorskip('rclpy')
from ros_msg_samples import SAMPLES  # noqa: E402


def test_custom_messages_cross_processes_intact():
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from hand_grasp.testing.ros import ros_env, stop_process, suite_domain

    env = ros_env(suite_domain(0))
    proc = subprocess.Popen([sys.executable, str(HERE / 'ros_msg_publisher.py'), '30'], env=env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('hand_grasp_msg_listener', context=ctx)
    received: dict[str, object] = {}
    subs = []
    for m in SAMPLES:
        name = type(m).__name__
        subs.append(node.create_subscription(type(m), f'sample_{name}',
                                             lambda msg, n=name: received.setdefault(n, msg),
                                             QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)))
    executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    try:
        deadline = time.monotonic() + 30
        while len(received) < len(SAMPLES) and time.monotonic() < deadline and proc.poll() is None:
            executor.spin_once(timeout_sec=0.1)
        assert set(received) == {type(m).__name__ for m in SAMPLES}, f'received only {sorted(received)}'
        for m in SAMPLES:
            got = received[type(m).__name__]
            assert got == m, f'{type(m).__name__}: {got} != {m}'   # generated __eq__ compares every field
        cf = received['ContactForces']
        assert len(cf.contacts) == 12 and cf.contacts[11].finger == 3 and cf.contacts[11].contact == 4
        assert list(received['GraspStability'].fingers[2].f) == [1.5, -0.25, 0.75, 5.0]
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
        stop_process(proc)


def test_zombie_shared_memory_is_removed_and_live_segments_kept(tmp_path):
    """A killed participant's segment (its lock file free) goes; one whose lock is held stays."""
    import fcntl

    from hand_grasp.testing.ros import remove_zombie_shm
    dead, live = 'fastrtps_00000000deadbeef', 'fastrtps_00000000abcdef01'
    for name in (dead, live):
        (tmp_path / name).write_bytes(b'\0' * 64)
        (tmp_path / f'{name}_el').write_bytes(b'')
    for name in ('fastrtps_port7411', 'fastrtps_port7411_el', 'sem.fastrtps_port7411_mutex',   # a dead port
                 'fastrtps_port7413'):                                                          # no lock: unknown
        (tmp_path / name).write_bytes(b'')
    with open(tmp_path / f'{live}_el', 'ab') as held:
        fcntl.flock(held, fcntl.LOCK_EX)
        assert remove_zombie_shm(min_age=60.0, directory=str(tmp_path)) == 0     # too young to judge
        old = os.stat(tmp_path / f'{dead}_el').st_mtime - 120
        for name in (dead, live, 'fastrtps_port7411'):
            os.utime(tmp_path / f'{name}_el', (old, old))
        assert remove_zombie_shm(min_age=60.0, directory=str(tmp_path)) == 2
        assert sorted(p.name for p in tmp_path.iterdir()) == sorted([live, f'{live}_el', 'fastrtps_port7413'])

"""Benchmark of bag_player's pre-roll: how long from its start to the first played message (figures
printed; nothing asserted).

    ./run.sh bench bench_player_start [--runs N] [--clock HZ ...]

A listener (a Collector, reliable /joint_states and /clock) is running; the player starts with
``--delay 0.2 --wait-for-subscribers 1`` and, for each HZ, ``--clock HZ`` (0: without /clock). The
time is from the player's Popen to the listener's first /joint_states (it includes the process's own
start, about 1.3-1.9 s here), median and maximum over the runs.
"""
from __future__ import annotations

import argparse
import subprocess
import tempfile
import time
from pathlib import Path


def small_bag(directory: Path) -> Path:
    """50 joint_states 10 ms apart (bag time 2.0 ... 2.49 s)."""
    import numpy as np
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_JAZZY)
    JS, H, T = (ts.types[x] for x in ('sensor_msgs/msg/JointState', 'std_msgs/msg/Header', 'builtin_interfaces/msg/Time'))
    d = directory / 'rb'
    with Writer(d, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        conn = w.add_connection('/joint_states', 'sensor_msgs/msg/JointState', typestore=ts)
        for i in range(50):
            msg = JS(header=H(stamp=T(sec=0, nanosec=i), frame_id='x'), name=['a'], position=np.array([float(i)]),
                     velocity=np.array([], float), effort=np.array([], float))
            w.write(conn, 2_000_000_000 + i * 10_000_000, ts.serialize_cdr(msg, 'sensor_msgs/msg/JointState'))
    return d


def first_message_after(bag: Path, clock: float, domain: int, timeout: float = 60.0) -> float:
    """s from the player's start to the first /joint_states the listener receives (inf: none)."""
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState

    from hand_grasp.rosproc import Collector, executable, ros_env, stop_process
    with Collector({'/joint_states': JointState, '/clock': Clock}, domain_id=domain) as c:
        t0 = time.monotonic()
        p = subprocess.Popen([executable('bag_player'), str(bag), '--delay', '0.2', '--wait-for-subscribers', '1',
                              '--clock', str(clock)], env=ros_env(domain), stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        try:
            got = c.wait(lambda: c.count('/joint_states') > 0, timeout)
            took = time.monotonic() - t0
        finally:
            stop_process(p)
    return took if got else float('inf')


def main() -> None:
    import statistics

    from hand_grasp.rosproc import isolated_domain_id
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--runs', type=int, default=3)
    ap.add_argument('--clock', type=float, nargs='+', default=[0.0, 50.0, 400.0])
    a = ap.parse_args()
    domain = isolated_domain_id(61)
    with tempfile.TemporaryDirectory() as tmp:
        bag = small_bag(Path(tmp))
        for hz in a.clock:
            t = [first_message_after(bag, hz, domain) for _ in range(a.runs)]
            print(f'--clock {hz:g}: first message after median {statistics.median(t):.2f} s, '
                  f'max {max(t):.2f} s ({", ".join(f"{x:.2f}" for x in t)})', flush=True)


if __name__ == '__main__':
    main()

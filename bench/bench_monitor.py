"""Benchmark of stability_monitor over DDS (figures printed; nothing asserted).

Starts the installed node, publishes joint states (three fingers at a stable configuration of
config/hand_stable.yaml) at increasing rates and measures, from the grasp_stability it returns
(its header is the joint state's), the latency (median, p99) and whether it keeps up (received /
sent, and whether the latency grows during the run, i.e. a backlog). Targets (issue 5): p99 < 5 ms,
>= 1 kHz without backlog.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'test'))

from monitor_cases import STABLE_PARAMS, cases, joint_state_arrays  # noqa: E402


def main() -> None:
    from sensor_msgs.msg import JointState

    from hand_grasp.testing.ros import Collector, NodeProcess, isolated_domain_id
    from hand_grasp_msgs.msg import GraspStability

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--rates', type=float, nargs='+', default=[100, 500, 1000, 2000])
    ap.add_argument('--seconds', type=float, default=3.0)
    a = ap.parse_args()
    _, q_ok, _, _ = cases()
    names, pos, vel, eff = joint_state_arrays([q_ok] * 3)
    domain = isolated_domain_id(7)
    with NodeProcess('stability_monitor', domain_id=domain, params_file=str(STABLE_PARAMS)) as proc, \
            Collector({'grasp_stability': GraspStability}, domain_id=domain) as c:
        pub = c.publisher(JointState, 'joint_states')
        c.wait_for_subscribers(pub)
        clock = c.node.get_clock()
        recv: list[tuple[float, float]] = []
        c.node.create_subscription(GraspStability, 'grasp_stability', lambda m: recv.append(
            (clock.now().nanoseconds * 1e-9, m.header.stamp.sec + m.header.stamp.nanosec * 1e-9)), 1000)
        c.spin(1.0)
        for rate in a.rates:
            recv.clear()
            n = int(rate * a.seconds)
            period = 1.0 / rate
            t0 = time.perf_counter()
            for i in range(n):
                msg = JointState(name=names, position=pos, velocity=vel, effort=eff)
                msg.header.stamp = clock.now().to_msg()
                pub.publish(msg)
                c.executor.spin_once(timeout_sec=0)
                wait = t0 + (i + 1) * period - time.perf_counter()
                while wait > 0:
                    c.executor.spin_once(timeout_sec=wait)
                    wait = t0 + (i + 1) * period - time.perf_counter()
            sent_rate = n / (time.perf_counter() - t0)
            c.spin(1.0)
            lat = np.array([r - s for r, s in recv]) * 1e3
            half = len(lat) // 2
            growth = (np.median(lat[half:]) - np.median(lat[:half])) if len(lat) > 10 else float('nan')
            print(f'rate {rate:7.0f} Hz (sent {sent_rate:7.0f}/s): received {len(recv)}/{n}, latency median '
                  f'{np.median(lat):.2f} ms, p99 {np.percentile(lat, 99):.2f} ms, '
                  f'second-half minus first-half median {growth:+.2f} ms')
        if not proc.alive():
            print(proc.output())


if __name__ == '__main__':
    main()

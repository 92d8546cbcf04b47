"""Benchmark of stability_monitor over DDS (figures printed; nothing asserted).

Starts the installed node, publishes joint states (three fingers at a stable configuration of
config/hand_stable.yaml) at increasing rates and measures, from the grasp_stability it returns
(its header is the joint state's), the latency (median, p99) and whether it keeps up (received /
sent, and whether the latency grows during the run, i.e. a backlog). Targets (issue 5): p99 < 5 ms,
>= 1 kHz without backlog.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from hand_grasp.model import default_params_path, evaluate, home, load_params
from hand_grasp.model.limits import out_of_range

STABLE_PARAMS = default_params_path().parent / 'hand_stable.yaml'


def stable_configuration(p) -> np.ndarray:
    """q (4,) rad of the largest min f_i on a grid around home, inside the joint limits."""
    h = home(p)
    axes = [np.linspace(h.theta1, h.theta1 + 0.6, 7), np.linspace(h.theta2 - 0.6, h.theta2 + 0.6, 13),
            np.linspace(h.theta6, h.theta6 + 1.4, 15), np.linspace(h.theta7, h.theta7 + 1.4, 15)]
    q = np.stack(np.meshgrid(*axes, indexing='ij'), -1).reshape(-1, 4)
    q = q[~out_of_range(p, q).any(-1)]
    c = evaluate(p, q)
    margin = np.where(c.valid, np.nan_to_num(np.min(c.f, -1), nan=-np.inf), -np.inf)
    return q[np.argmax(margin)]


def joint_state_arrays(qs, f10: float = 1.0):
    """names, positions (rad; m), velocities, efforts (N m; N) of three fingers at qs (3, 4)."""
    names, pos, eff = [], [], []
    for i, q in enumerate(qs, start=1):
        for j, v in zip(('theta1', 'theta2', 'theta6', 'theta7'), q):
            names.append(f'finger_{i}_{j}')
            pos.append(float(v))
            eff.append(0.0)
        names.append(f'finger_{i}_actuator')
        pos.append(0.1)
        eff.append(float(f10))
    return names, pos, [0.0] * len(names), eff


def main() -> None:
    from sensor_msgs.msg import JointState

    from hand_grasp.rosproc import Collector, NodeProcess, isolated_domain_id
    from hand_grasp_msgs.msg import GraspStability

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--rates', type=float, nargs='+', default=[100, 500, 1000, 2000])
    ap.add_argument('--seconds', type=float, default=3.0)
    a = ap.parse_args()
    q_ok = stable_configuration(load_params(STABLE_PARAMS))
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

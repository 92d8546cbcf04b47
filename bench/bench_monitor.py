"""Benchmark of stability_monitor over DDS (figures printed; nothing asserted).

Starts the installed node, publishes joint states (three fingers at a stable configuration of
config/hand_stable.yaml) at increasing rates and measures, from the grasp_stability it returns
(its header is the joint state's), the latency (median, p99) and whether it keeps up (received /
sent, and whether the latency grows during the run, i.e. a backlog) and the node's CPU share. With
``--contacts`` each joint state follows a contact_forces message (all twelve contacts closed, at the
model's points), as behind hand_sim. Beside it, in this process, the core's cost: parse_joint_state and
Monitor.evaluate in us per joint state (best of 5 batches, the same inputs). ``--executor single``
spins the node with SingleThreadedExecutor instead of the events executor. This process publishes
and receives serialized messages (restamped bytes out, the stamp read from the bytes in), so that
its own (de)serialization does not take the shared CPU from the node it measures. Targets (issue 22): in the
core <= 50 us with contacts and positions; over DDS 2 kHz without loss, p99 < 3 ms, 1 kHz p99 < 2 ms.

Nothing is discarded: the first joint state of the first rate is a grasp the node has not judged yet,
and its grasp-level judgement (grasp.judge.GraspJudge: a 6-D convex hull and a linprog, 40-60 ms here)
delays it and the few queued behind it; at 100 Hz for 3 s (300 messages) they are the p99. The
slowest message and its index are printed beside the percentiles.
"""
from __future__ import annotations

import argparse
import os
import struct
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


def contact_points(p, qs: np.ndarray) -> np.ndarray:
    """m, (3, 4, 3): the model's contact points S1..S4 of the three fingers at qs (3, 4), hand frame."""
    from hand_grasp.hand import HandLayout
    from hand_grasp.model import kernel
    from hand_grasp.model.geometry import block
    from hand_grasp.model.kernel import Pt
    G, R = HandLayout().bases(p)
    local = kernel.run(block(p), qs, full=True)[0][:, [Pt.S1, Pt.S2, Pt.S3, Pt.S4]][..., 0]
    return np.einsum('fij,fkj->fki', R, local) + G[:, None]


def in_process_us(p, arrays, points: np.ndarray | None, n: int = 2000, reference: bool = False) -> tuple[float, float]:
    """us per joint state of parse_joint_state + Monitor.evaluate (with all contacts closed at
    ``points`` when given): (best, median) of 5 batches of n. ``reference``: the path before issue 22
    (monitor/reference.py)."""
    from hand_grasp.monitor.core import Monitor, MonitorConfig, parse_joint_state
    from hand_grasp.monitor.reference import ReferenceMonitor, parse_joint_state_reference
    names, pos, vel, eff = arrays
    mon = (ReferenceMonitor if reference else Monitor)(p, MonitorConfig())
    parse = parse_joint_state_reference if reference else parse_joint_state
    closed = None if points is None else np.ones((3, 4), bool)

    def one() -> None:
        mon.evaluate(parse(names, pos, vel, eff, actuator_force=None, nominal_f10=p.f10), closed, points)
    one()
    batches = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(n):
            one()
        batches.append((time.perf_counter() - t0) / n * 1e6)
    return min(batches), float(np.median(batches))


_STAMP = struct.Struct('<iI')


def stamp_ns(data: bytes) -> int:
    """ns: the header stamp of a serialized (XCDR1) message."""
    sec, nanosec = _STAMP.unpack_from(data, 4)
    return sec * 1_000_000_000 + nanosec


def contact_forces_msg(points: np.ndarray):
    """hand_grasp_msgs/ContactForces: every contact closed at ``points`` (3, 4, 3) m."""
    from geometry_msgs.msg import Point
    from hand_grasp_msgs.msg import ContactForces, FingerContact
    cf = ContactForces()
    for i in range(3):
        for k in range(4):
            x, y, z = (float(v) for v in points[i, k])
            cf.contacts.append(FingerContact(finger=i + 1, contact=k + 1, in_contact=True, normal_force=1.0,
                                             position=Point(x=x, y=y, z=z)))
    return cf


def stamped(template: bytes, ns: int) -> bytes:
    """A serialized message with a header first (``template``, XCDR1) restamped ``ns`` (ns) in place of
    its stamp: publishing it costs this process no serialization, so the figures are the node's."""
    buf = bytearray(template)
    _STAMP.pack_into(buf, 4, ns // 1_000_000_000, ns % 1_000_000_000)
    return bytes(buf)


def send(c, pub, js: bytes, pub_cf, cf: bytes | None, rate: float, n: int) -> float:
    """Publish the serialized joint state ``js`` n times at ``rate`` Hz, stamped now (each after the
    serialized ``cf`` on ``pub_cf`` when given), spinning the collector between; s taken."""
    clock = c.node.get_clock()
    period = 1.0 / rate
    t0 = time.perf_counter()
    for i in range(n):
        ns = clock.now().nanoseconds
        if pub_cf is not None:
            pub_cf.publish(stamped(cf, ns))
        pub.publish(stamped(js, ns))
        c.executor.spin_once(timeout_sec=0)
        wait = t0 + (i + 1) * period - time.perf_counter()
        while wait > 0:
            c.executor.spin_once(timeout_sec=wait)
            wait = t0 + (i + 1) * period - time.perf_counter()
    return time.perf_counter() - t0


def main() -> None:
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState

    from hand_grasp.rosproc import Collector, NodeProcess, isolated_domain_id
    from hand_grasp_msgs.msg import ContactForces, GraspStability
    from procstat import cpu_seconds

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--rates', type=float, nargs='+', default=[100, 500, 1000, 2000])
    ap.add_argument('--seconds', type=float, default=3.0)
    ap.add_argument('--contacts', action='store_true', help='contact_forces (all closed) with every joint state')
    ap.add_argument('--executor', choices=('events', 'single'), default='events', help="the node's executor")
    a = ap.parse_args()
    p = load_params(STABLE_PARAMS)
    q_ok = stable_configuration(p)
    names, pos, vel, eff = joint_state_arrays([q_ok] * 3)
    points = contact_points(p, np.tile(q_ok, (3, 1))) if a.contacts else None
    what = 'with contacts and measured positions' if a.contacts else 'without contacts'
    for label, ref in (('compiled step', False), ('reference path (before issue 22)', True)):
        best, median = in_process_us(p, (names, pos, vel, eff), points, n=2000 if not ref else 400, reference=ref)
        print(f'in process, {what}, {label}: parse_joint_state + Monitor.evaluate {best:.1f} us per joint '
              f'state (median of 5 batches {median:.1f} us)')
    domain = isolated_domain_id(7)
    with NodeProcess('stability_monitor', domain_id=domain, params_file=str(STABLE_PARAMS),
                     env={'HAND_GRASP_EXECUTOR': a.executor}) as proc, \
            Collector({}, domain_id=domain, events=True) as c:      # one subscription: the one below
        pub = c.publisher(JointState, 'joint_states')
        c.wait_for_subscribers(pub)
        pub_cf = c.publisher(ContactForces, 'contact_forces') if a.contacts else None
        if pub_cf is not None:
            c.wait_for_subscribers(pub_cf)
        recv: list[tuple[int, bytes]] = []        # receive time (ns), the message's bytes: read after the run
        c.node.create_subscription(GraspStability, 'grasp_stability', lambda data: recv.append(
            (time.time_ns(), data)), 1000, raw=True)
        c.spin(1.0)
        js = serialize_message(JointState(name=names, position=pos, velocity=vel, effort=eff))   # restamped
        cf = None if pub_cf is None else serialize_message(contact_forces_msg(points))
        for rate in a.rates:
            recv.clear()
            n = int(rate * a.seconds)
            cpu0, own0 = cpu_seconds(proc.proc.pid), cpu_seconds(os.getpid())
            wall = send(c, pub, js, pub_cf, cf, rate, n)
            c.spin(1.0)
            cpu = (cpu_seconds(proc.proc.pid) - cpu0) / (wall + 1.0)
            own = (cpu_seconds(os.getpid()) - own0) / (wall + 1.0)
            lat = np.array([r - stamp_ns(data) for r, data in recv]) * 1e-6
            half = len(lat) // 2
            growth = (np.median(lat[half:]) - np.median(lat[:half])) if len(lat) > 10 else float('nan')
            worst = f'{lat.max():.2f} ms (message {int(np.argmax(lat))})' if len(lat) else 'none'
            print(f'rate {rate:7.0f} Hz (sent {n / wall:7.0f}/s): received {len(recv)}/{n}, latency median '
                  f'{np.median(lat):.2f} ms, p99 {np.percentile(lat, 99):.2f} ms, max {worst}, '
                  f'second-half minus first-half median {growth:+.2f} ms, CPU over the run and 1 s after: node '
                  f'{100 * cpu:.0f} %, this benchmark {100 * own:.0f} %')
        if not proc.alive():
            print(proc.output())


if __name__ == '__main__':
    main()

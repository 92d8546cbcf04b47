"""Benchmarks of hand_sim (figures printed; nothing asserted).

1. Simulation steps per second of the quasi-static hand (three fingers closing on the default
   cylinder), in-process. Target (issue 4): >= 5,000 steps/s (5x real time at 1 kHz).
2. Latency from an actuator_force message to the first contact_forces that reflects it (median,
   p99) over DDS with the installed node: until the benchmark receives it back, and until the node
   published it (its header stamp, same clock). Target: p99 < 5 ms.
3. CPU share of the node at the default rates (from /proc, over a few seconds).
4. The grasp action (issue 20): time from a goal (4 N, the cylinder scenario's force) to its result on the
   default cylinder, the open hand reset before each: wall time to acceptance and to the result, and the
   result's time_to_rest (simulated time).
"""
from __future__ import annotations

import time

import numpy as np
from procstat import cpu_seconds


def steps_per_second(n: int = 3000) -> float:
    from hand_grasp.model import FingerParams
    from hand_grasp.sim.quasistatic import HandSim
    from hand_grasp.sim.workpiece import Workpiece
    sim = HandSim(FingerParams(), workpiece=Workpiece.make('cylinder'))
    for _ in range(50):
        sim.step(2.0, 1e-3)
    t0 = time.perf_counter()
    for _ in range(n):
        sim.step(2.0, 1e-3)
    return n / (time.perf_counter() - t0)


def goal_to_result(c, runs: int = 5) -> None:
    """Print the grasp action's goal -> result times on the node of collector ``c`` (the cylinder set)."""
    from rclpy.action import ActionClient
    from std_srvs.srv import Trigger

    from hand_grasp_msgs.action import Grasp
    client = ActionClient(c.node, Grasp, 'grasp')
    c.wait(client.server_is_ready, 30)
    accept, total, rest, reasons = [], [], [], set()
    for _ in range(runs):
        c.call(Trigger, '/hand_sim/reset', Trigger.Request())
        t0 = time.perf_counter()
        goal = client.send_goal_async(Grasp.Goal(force=[4.0]))
        c.wait(goal.done, 30)
        accept.append((time.perf_counter() - t0) * 1e3)
        result = goal.result().get_result_async()
        c.wait(result.done, 60)
        total.append((time.perf_counter() - t0) * 1e3)
        r = result.result().result
        rest.append(r.time_to_rest * 1e3)
        reasons.add(f'success {r.success}, stable {r.stable}, {r.grasp_mode}: {r.reason}')
    client.destroy()
    print(f'grasp action, default cylinder, 4 N ({runs} goals): accepted after median {np.median(accept):.1f} ms; '
          f'result after median {np.median(total):.0f} ms (min {min(total):.0f}, max {max(total):.0f}); '
          f'time_to_rest {np.median(rest):.0f} ms simulated; {"; ".join(sorted(reasons))}')


def main() -> None:
    from std_msgs.msg import Float64MultiArray

    from hand_grasp.rosproc import Collector, NodeProcess, isolated_domain_id
    from hand_grasp_msgs.msg import ContactForces

    print(f'simulation: {steps_per_second():,.0f} steps/s (three fingers, cylinder)')
    domain = isolated_domain_id(11)
    with NodeProcess('hand_sim', domain_id=domain, params={'workpiece.type': 'cylinder'}) as proc, \
            Collector({'contact_forces': ContactForces}, domain_id=domain) as c:
        pub = c.publisher(Float64MultiArray, 'actuator_force')
        c.wait_for_subscribers(pub)
        c.wait(lambda: c.count('contact_forces') > 10)
        lat, pub_lat = [], []
        value = 1.0
        clock = c.node.get_clock()
        for _ in range(200):
            value = 1.0 if value != 1.0 else 1.5
            n = c.count('contact_forces')
            t0 = time.perf_counter()
            sent_ns = clock.now().nanoseconds
            pub.publish(Float64MultiArray(data=[value]))
            ok = c.wait(lambda: any(m.actuator_force[0] == value for m in c.messages['contact_forces'][n:]), 2.0)
            if ok:
                lat.append((time.perf_counter() - t0) * 1e3)
                m = next(m for m in c.messages['contact_forces'][n:] if m.actuator_force[0] == value)
                pub_lat.append((m.header.stamp.sec * 1e9 + m.header.stamp.nanosec - sent_ns) * 1e-6)
            c.spin(0.005)
        lat, pub_lat = np.array(lat), np.array(pub_lat)
        print(f'actuator_force -> contact_forces latency, received back: median {np.median(lat):.2f} ms, '
              f'p99 {np.percentile(lat, 99):.2f} ms; to its publication (header stamp): median '
              f'{np.median(pub_lat):.2f} ms, p99 {np.percentile(pub_lat, 99):.2f} ms ({len(lat)} of 200 commands)')
        c0, t0 = cpu_seconds(proc.proc.pid), time.monotonic()
        c.spin(5.0)
        share = (cpu_seconds(proc.proc.pid) - c0) / (time.monotonic() - t0)
        print(f'CPU share of hand_sim at 1 kHz simulation / 100 Hz publication: {100 * share:.0f} % of one core')
        goal_to_result(c)


if __name__ == '__main__':
    main()

"""Simulated time: hand_sim publish_clock:=true real_time_factor:=5 publishes /clock running 5 x the wall
clock and stamps its outputs in it; a stability_monitor on use_sim_time follows it (its verdicts and
/diagnostics in simulated time); the same monitor, before any /clock, says once that it has none.
One monitor process and one hand_sim process for the module; the two starts that must fail run beside
the first tests."""
from __future__ import annotations

import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from hand_grasp.nodes.lifecycle import CLOCK_TIMEOUT
from hand_grasp.testing.ros import Collector, NodeProcess, suite_domain
from hand_grasp_msgs.msg import GraspStability

RTF = 5.0
CLOCK_STATUS = 'hand_grasp: stability_monitor clock'
NO_CLOCK = 'use_sim_time is true but no /clock'


def ns(stamp) -> int:
    return stamp.sec * 10**9 + stamp.nanosec


@pytest.fixture(scope='module')
def cell():
    domain = suite_domain(2)
    topics = {'/clock': Clock, 'joint_states': JointState, 'grasp_stability': GraspStability,
              '/diagnostics': DiagnosticArray}
    with NodeProcess('stability_monitor', domain_id=domain, params={'use_sim_time': True}) as mon, \
            Collector(topics, domain_id=domain) as c:
        c.mon = mon
        assert c.wait_for_publishers('grasp_stability'), mon.output()
        yield c
        assert mon.alive(), mon.output()
    assert mon.proc.returncode == 0, mon.output()


def test_use_sim_time_without_clock_is_said_once(cell):
    c = cell
    t0 = time.monotonic()

    def said() -> list[DiagnosticStatus]:
        return [s for a in c.messages['/diagnostics'] for s in a.status if s.name == CLOCK_STATUS]
    assert c.wait(lambda: NO_CLOCK in c.mon.output() and said(), 30), c.mon.output()[-2000:]
    assert time.monotonic() - t0 < 30
    st = said()[0]
    assert st.level == DiagnosticStatus.WARN and NO_CLOCK in st.message and 'publish_clock' in st.message, st
    # logged once; the status repeated while it lasts (the node's other diagnostics wait for the clock)
    n = len(said())
    assert c.wait(lambda: len(said()) > n, 10 * CLOCK_TIMEOUT), c.mon.output()
    assert c.mon.output().count(NO_CLOCK) == 1
    assert '[WARN]' in next(x for x in c.mon.output().splitlines() if NO_CLOCK in x)


def clock_rate(arrivals: list[tuple[float, int]], nominal: float) -> float:
    """Simulated s per wall s of /clock messages ((wall s, clock ns) as they arrived), between the
    least late arrival of the first third and that of the last third: a message only ever arrives late
    (the listener scheduled late under load, then taking what waited at once), and the least late one
    (smallest wall - clock / ``nominal``) of each third was delayed least."""
    w, s = np.array([a[0] for a in arrivals]), np.array([a[1] for a in arrivals]) * 1e-9
    late = w - s / nominal
    third = len(w) // 3
    i, j = int(np.argmin(late[:third])), len(w) - third + int(np.argmin(late[-third:]))
    return float((s[j] - s[i]) / (w[j] - w[i]))


def test_clock_rate_is_the_clock_s_not_a_late_listener_s():
    wall = np.arange(0.0, 2.5, 0.01)
    steady = [(w, int(5.0 * w * 1e9)) for w in wall]
    assert abs(clock_rate(steady, 5.0) - 5.0) < 1e-6
    late = [(max(w, 0.6), c) for w, c in steady]       # the first 0.6 s taken at once, at 0.6 s
    assert abs(clock_rate(late, 5.0) - 5.0) < 1e-6
    assert (late[-1][1] - late[0][1]) * 1e-9 / (late[-1][0] - late[0][0]) > 1.25 * 5.0     # what the two ends said
    for rate in (7.0, 3.0):                                                   # a fast or slow clock is seen
        assert abs(clock_rate([(max(w, 0.6), int(rate * w * 1e9)) for w in wall], 5.0) - rate) < 1e-6


def test_clock_runs_at_real_time_factor_and_the_monitor_follows_it(cell):
    c = cell
    domain = suite_domain(2)
    with NodeProcess('hand_sim', domain_id=domain, params={
            'publish_clock': True, 'real_time_factor': RTF, 'sim_rate': 200.0, 'publish_rate': 20.0,
            'workpiece.type': 'cylinder', 'marker_rate': 0.0}) as sim:
        pub = c.publisher(Float64MultiArray, 'actuator_force')
        assert c.wait_for_publishers('/clock') and c.wait_for_subscribers(pub), sim.output()
        arrivals: list[tuple[float, int]] = []          # (wall s, /clock ns) as they arrive
        paced: list[tuple[float, float, float]] = []    # (wall s, clock s, skipped s) of hand_sim's diagnostics

        def on_diag(m):
            for st in m.status:
                if st.name == 'hand_grasp: hand_sim command':
                    kv = {x.key: x.value for x in st.values}
                    paced.append((time.monotonic(), float(kv['clock']), float(kv['skipped_time'])))
        sub = c.node.create_subscription(Clock, '/clock', lambda m: arrivals.append((time.monotonic(), ns(m.clock))),
                                         100)
        diag = c.node.create_subscription(DiagnosticArray, '/diagnostics', on_diag, 100)
        assert c.wait(lambda: len(arrivals) > 2 and arrivals[-1][0] - arrivals[0][0] >= 2.0 and len(paced) > 2
                      and paced[-1][0] - paced[0][0] >= 2.0, 60), sim.output()
        c.node.destroy_subscription(sub)
        c.node.destroy_subscription(diag)
        s1 = arrivals[-1][1]
        ratio = clock_rate(arrivals, RTF)
        # the pacer's clock runs at RTF x the wall clock: the simulated time plus what the node skipped when
        # its stepping fell more than 0.5 s behind (hand_sim's diagnostics); generous: a loaded machine delays
        # the messages
        (v0, c0, k0), (v1, c1, k1) = paced[0], paced[-1]
        target = (c1 - c0 + k1 - k0) / (v1 - v0)
        assert 0.6 * RTF < target < 1.25 * RTF, (target, paced, sim.output()[-1000:])
        # the simulated time itself never beyond RTF, and at RTF unless the node skipped (seen at load 11 on
        # the two cores: 1.9 x, the stepping behind; the node said so, skipped_time)
        assert ratio < 1.25 * RTF, (ratio, len(arrivals), sim.output()[-1000:])
        assert ratio > 0.6 * RTF or k1 > k0, (ratio, paced, sim.output()[-1000:])
        assert s1 * 1e-9 < 1000.0                       # simulated time from 0, not the wall clock's epoch
        # joint_states stamped in simulated time, and the monitor judges them and stamps in it too
        pub.publish(Float64MultiArray(data=[2.0]))
        assert c.wait(lambda: c.count('grasp_stability') > 5, 60), (sim.output()[-1000:], c.mon.output()[-1000:])
        clock_now = ns(c.messages['/clock'][-1].clock)
        js = c.messages['joint_states'][-1]
        assert 0 < ns(js.header.stamp) <= clock_now + 10**9, (js.header.stamp, clock_now)
        stamps = {ns(g.header.stamp) for g in c.messages['grasp_stability']}      # the joint states' own
        assert max(stamps) * 1e-9 < 1000.0 and stamps & {ns(m.header.stamp) for m in c.messages['joint_states']}
        def statuses(name: str) -> list[tuple[int, dict]]:
            """(stamp ns, key-values) of every status ``name`` received so far."""
            return [(ns(a.header.stamp), {kv.key: kv.value for kv in s.values})
                    for a in c.messages['/diagnostics'] for s in a.status if s.name == name]
        # the monitor's own diagnostics (its timers run on the /clock it follows), stamped in simulated time
        assert c.wait(lambda: any(t > 0 for t, _ in statuses('hand_grasp: grasp stability')), 30), c.mon.output()[-1000:]
        assert all(t * 1e-9 < 1000.0 for t, _ in statuses('hand_grasp: grasp stability'))
        # the monitor says /clock is back; hand_sim's diagnostics show the clock
        assert c.wait(lambda: '/clock received again' in c.mon.output(), 30), c.mon.output()[-1000:]
        assert c.wait(lambda: bool(statuses('hand_grasp: hand_sim command')), 30), sim.output()[-1000:]
        t, kv = statuses('hand_grasp: hand_sim command')[-1]
        assert kv['real_time_factor'] == '5' and float(kv['clock']) > 0 and 0 < t * 1e-9 < 1000.0, (t, kv)
        assert sim.alive(), sim.output()
    assert sim.proc.returncode == 0, sim.output()


BAD_CLOCK = [(['-p', 'real_time_factor:=2.0'], 'real_time_factor'),
             (['-p', 'publish_clock:=true', '-p', 'use_sim_time:=true'], 'publish_clock')]


@pytest.fixture(scope='module', autouse=True)
def bad_clock_starts():
    """The starts that must fail (the last test), run side by side with the module's first tests: a future
    each, on a domain of their own (3)."""
    import subprocess
    from concurrent.futures import ThreadPoolExecutor
    from hand_grasp.testing.ros import executable, ros_env

    def run(args):
        return subprocess.run([executable('hand_sim'), '--ros-args', *args], env=ros_env(suite_domain(3)),
                              capture_output=True, text=True, timeout=120)
    with ThreadPoolExecutor(len(BAD_CLOCK)) as pool:
        yield {name: pool.submit(run, args) for args, name in BAD_CLOCK}


@pytest.mark.parametrize('args,name', BAD_CLOCK)
def test_clock_parameters_that_cannot_work_stop_the_node_naming_them(args, name, bad_clock_starts):
    """real_time_factor without publish_clock (the stamps would be no clock's time), publish_clock with
    use_sim_time (it would follow itself): exit 2 at start-up, one line naming the parameter."""
    r = bad_clock_starts[name].result()
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = [x for x in r.stderr.splitlines() if x.strip()]
    assert len(lines) == 1 and lines[0].startswith('[hand_sim] FATAL: ') and f"'{name}'" in lines[0], r.stderr

"""stability_monitor on simulated time (/clock from the test): STALE exactly after stale_timeout, and
its message says how long there has been no joint state. Independent of the machine's speed: the
node's clock only moves when the test publishes /clock."""
from __future__ import annotations


from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from hand_grasp.nodes.stability_monitor import SPECS
from hand_grasp.testing.ros import Collector, NodeProcess, suite_domain
from hand_grasp_msgs.msg import GraspStability

from monitor_cases import STABLE_PARAMS, cases, joint_state_arrays

P, Q_OK, Q_BAD, Q_UNDEF = cases()
GRASP = 'hand_grasp: grasp stability'


def test_stale_after_stale_timeout_of_simulated_time_saying_how_long():
    timeout = next(s.default for s in SPECS if s.name == 'stale_timeout')
    assert timeout == 1.0                       # the README's default; the node runs with it
    domain = suite_domain(3)
    with NodeProcess('stability_monitor', domain_id=domain, params_file=str(STABLE_PARAMS),
                     params={'use_sim_time': True, 'diagnostics_period': 0.2}) as proc, \
            Collector({'grasp_stability': GraspStability, '/diagnostics': DiagnosticArray}, domain_id=domain) as c:
        clock = c.publisher(Clock, '/clock')
        pub = c.publisher(JointState, 'joint_states')
        assert c.wait_for_subscribers(clock) and c.wait_for_subscribers(pub), proc.output()
        assert c.wait_for_publishers('grasp_stability') and c.wait_for_publishers('/diagnostics'), proc.output()

        def at(t: float) -> None:
            ns = round(t * 1e9)
            clock.publish(Clock(clock=Time(sec=ns // 10**9, nanosec=ns % 10**9)))

        def grasp_at(t: float) -> list[DiagnosticStatus]:
            """The grasp statuses of the diagnostics stamped t (s of simulated time)."""
            ns = round(t * 1e9)
            return [s for a in c.messages['/diagnostics'] if a.header.stamp.sec * 10**9 + a.header.stamp.nanosec == ns
                    for s in a.status if s.name == GRASP]

        def wait_at(t: float, pred=lambda s: True) -> bool:
            return c.wait(lambda: (at(t), any(pred(s) for s in grasp_at(t)))[1], 20)

        assert wait_at(100.0), proc.output()                   # the node's clock is at 100 s
        names, pos, vel, eff = joint_state_arrays([Q_OK] * 3)
        msg = JointState(name=names, position=pos, velocity=vel, effort=eff)
        msg.header.frame_id = 'sim-time-test'

        pub.publish(msg)        # once (reliable, matched): a copy taken later would be received later
        assert c.wait(lambda: any(g.header.frame_id == 'sim-time-test' for g in c.messages['grasp_stability']), 20), \
            proc.output()                                       # received at 100 s
        assert wait_at(100 + 0.8 * timeout), proc.output()
        assert all(s.level == DiagnosticStatus.OK for s in grasp_at(100 + 0.8 * timeout))
        # just after stale_timeout: STALE, saying for how long (was always "1 s")
        assert wait_at(100 + 1.25 * timeout, lambda s: s.level == DiagnosticStatus.STALE), \
            (proc.output(), [(a.header.stamp, [s.level for s in a.status]) for a in c.messages['/diagnostics'][-5:]])
        stale = [s for s in grasp_at(100 + 1.25 * timeout) if s.level == DiagnosticStatus.STALE][0]
        assert stale.message == f'no joint state for {1.25 * timeout:.2f} s', stale.message
        assert wait_at(103.0, lambda s: s.message == 'no joint state for 3.00 s'), proc.output()
        out = proc.output()
        assert out.count(f'OK -> STALE: no joint state for {1.25 * timeout:.2f} s') == 1, out
        assert '[WARN]' in out.split('OK -> STALE')[0].splitlines()[-1]

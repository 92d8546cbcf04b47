"""hand_sim and stability_monitor as managed nodes, driven through their lifecycle services
(lifecycle_msgs ChangeState / GetState, as `ros2 lifecycle set/get` and nav2's lifecycle manager do):
autostart false starts them unconfigured; a bad parameter fails configure naming it (log and
/diagnostics), a parameter set fixes it; inactive: nothing published, commands refused with a reason
and counted; active: they work; deactivate, cleanup (publishers gone), configure again, shutdown (the
process exits 0). One process per node, both started at once."""
from __future__ import annotations

import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from lifecycle_msgs.msg import State, Transition
from lifecycle_msgs.srv import ChangeState, GetState
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

from hand_grasp.testing.ros import Collector, NodeProcess, suite_domain
from hand_grasp_msgs.msg import ContactForces, GraspStability

from monitor_cases import cases, joint_state_arrays

P, Q_OK, Q_BAD, Q_UNDEF = cases()
# each node: a bad parameter (name, value), its fix, the topics it publishes, the command it refuses
NODES = {
    'hand_sim': dict(bad=('hand.stiffness', [-0.01, 0.01, 0.005, 0.0015]), fix=[0.01, 0.01, 0.005, 0.0015],
                     words='>= 0', fixed_param=('sim_rate', 500.0),
                     topics={'joint_states': JointState, 'contact_forces': ContactForces, 'markers': MarkerArray}),
    # 2.0 m: outside finger.l1's declared range [0, 1], refused by rclpy at declaration
    'stability_monitor': dict(bad=('finger.l1', 2.0), fix=0.061, words='finger.l1', fixed_param=('frame_id', 'hand2'),
                              topics={'grasp_stability': GraspStability, 'stability_markers': MarkerArray}),
}


def pvalue(x) -> ParameterValue:
    if isinstance(x, list):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=x)
    if isinstance(x, float):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=x)
    return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=x)


def change(c, node: str, transition: int) -> bool:
    req = ChangeState.Request(transition=Transition(id=transition))
    return c.call(ChangeState, f'/{node}/change_state', req).success


def state(c, node: str) -> int:
    return c.call(GetState, f'/{node}/get_state', GetState.Request()).current_state.id


def set_param(c, node: str, name: str, value):
    req = SetParameters.Request(parameters=[ParameterMsg(name=name, value=pvalue(value))])
    return c.call(SetParameters, f'/{node}/set_parameters', req).results[0]


def lifecycle_statuses(c, node: str) -> list[DiagnosticStatus]:
    return [s for a in c.messages['/diagnostics'] for s in a.status if s.name == f'hand_grasp: {node} lifecycle']


def command(c, node: str):
    """One command the node acts on when active: a force for hand_sim, a joint state for the monitor."""
    if node == 'hand_sim':
        c.cmd.publish(Float64MultiArray(data=[2.0]))
    else:
        names, pos, vel, eff = joint_state_arrays([Q_OK] * 3)
        c.cmd.publish(JointState(name=names, position=pos, velocity=vel, effort=eff))


def refused(c, node: str) -> int:
    """The refused_commands of the node's last lifecycle status (0 before any)."""
    st = lifecycle_statuses(c, node)
    return int({kv.key: kv.value for kv in st[-1].values}['refused_commands']) if st else 0


def silent_while_refusing(c, node: str, proc) -> None:
    """Commands are refused (counted, on /diagnostics, in the log) and nothing is published: after the
    node has said it refused a command sent after this point, no output arrived."""
    n = refused(c, node)
    assert c.wait(lambda: (command(c, node), refused(c, node) > n)[1], 30), proc.output()[-2000:]
    # counted once the node has refused one: an output it published while still active may arrive
    # after the transition's reply (seen once in a fresh-clone run: 8 grasp_stability against 7)
    before = {t: c.count(t) for t in NODES[node]['topics']}
    assert c.wait(lambda: (command(c, node), refused(c, node) > n + 1)[1], 30), proc.output()[-2000:]
    assert {t: c.count(t) for t in before} == before, proc.output()[-2000:]
    st = lifecycle_statuses(c, node)[-1]
    assert st.level == DiagnosticStatus.WARN and 'inactive' in st.message and 'refused' in st.message, st
    assert 'refused: the node is inactive' in proc.output()


DOMAIN = {'hand_sim': 1, 'stability_monitor': 2}         # suite_domain(k): one each, both started at once


@pytest.fixture(scope='module')
def started():
    """Both nodes' processes, started side by side when the module's first test asks (each test drives its
    own node from its start to its shutdown, on a domain of its own)."""
    procs = {}
    for node, spec in NODES.items():
        bad_name, bad_value = spec['bad']
        params = ({'autostart': False, bad_name: bad_value, 'workpiece.type': 'cylinder'} if node == 'hand_sim' else
                  {'autostart': False, bad_name: bad_value, 'diagnostics_period': 0.2})
        procs[node] = NodeProcess(node, domain_id=suite_domain(DOMAIN[node]), params=params).__enter__()
    yield procs
    for proc in procs.values():
        proc.__exit__(None, None, None)


@pytest.mark.parametrize('node', list(NODES))
def test_every_transition_through_the_lifecycle_services(node, started):
    spec = NODES[node]
    domain = suite_domain(DOMAIN[node])
    bad_name, bad_value = spec['bad']
    topics = dict(spec['topics'], **{'/diagnostics': DiagnosticArray})
    proc = started[node]
    with Collector(topics, domain_id=domain) as c:
        c.cmd = (c.publisher(Float64MultiArray, 'actuator_force') if node == 'hand_sim'
                 else c.publisher(JointState, 'joint_states'))
        for srv_type, srv in ((GetState, 'get_state'), (ChangeState, 'change_state'), (SetParameters, 'set_parameters')):
            c.client(srv_type, f'/{node}/{srv}')       # matched while the first calls go (Collector.client)
        assert state(c, node) == State.PRIMARY_STATE_UNCONFIGURED, proc.output()
        assert 'waiting for configure' in proc.output()
        # a bad parameter: configure fails, naming it in the log and on /diagnostics; the node stays up
        assert not change(c, node, Transition.TRANSITION_CONFIGURE)
        assert state(c, node) == State.PRIMARY_STATE_UNCONFIGURED and proc.alive()
        line = next(x for x in proc.output().splitlines() if 'configure failed' in x)
        assert f"'{bad_name}'" in line and spec['words'] in line, line
        assert c.wait(lambda: any(s.level == DiagnosticStatus.ERROR and f"'{bad_name}'" in s.message
                                  for s in lifecycle_statuses(c, node)), 30), proc.output()
        # fixed with a parameter set while unconfigured (also one that is read-only once configured)
        assert set_param(c, node, bad_name, spec['fix']).successful
        assert set_param(c, node, *spec['fixed_param']).successful
        assert change(c, node, Transition.TRANSITION_CONFIGURE), proc.output()[-2000:]
        assert state(c, node) == State.PRIMARY_STATE_INACTIVE
        r = set_param(c, node, *spec['fixed_param'])
        assert not r.successful and 'read-only while the node is inactive' in r.reason, r.reason
        assert all(c.wait_for_publishers(t) for t in spec['topics']), proc.output()[-2000:]
        silent_while_refusing(c, node, proc)
        if node == 'hand_sim':
            r = c.call(Trigger, '/hand_sim/reset', Trigger.Request())
            assert not r.success and 'inactive' in r.message, r.message
        first = spec['topics'] and next(iter(spec['topics']))
        # active: it works
        assert change(c, node, Transition.TRANSITION_ACTIVATE)
        assert state(c, node) == State.PRIMARY_STATE_ACTIVE
        n = c.count(first)
        assert c.wait(lambda: (command(c, node), c.count(first) > n + 2)[1], 30), proc.output()[-2000:]
        if node == 'hand_sim':
            assert c.call(Trigger, '/hand_sim/reset', Trigger.Request()).success
        # deactivate: silent again, refusing
        assert change(c, node, Transition.TRANSITION_DEACTIVATE)
        assert state(c, node) == State.PRIMARY_STATE_INACTIVE
        silent_while_refusing(c, node, proc)
        # cleanup: the publishers are gone; configure and activate again work
        assert change(c, node, Transition.TRANSITION_CLEANUP)
        assert state(c, node) == State.PRIMARY_STATE_UNCONFIGURED
        sub = c.subscriptions[first]
        assert c.wait(lambda: sub.get_publisher_count() == 0, 30)
        assert change(c, node, Transition.TRANSITION_CONFIGURE) and change(c, node, Transition.TRANSITION_ACTIVATE)
        assert c.wait_for_publishers(first)
        n = c.count(first)
        assert c.wait(lambda: (command(c, node), c.count(first) > n + 2)[1], 30), proc.output()[-2000:]
        # a transition that does not exist from here is refused, the state unchanged
        assert not change(c, node, Transition.TRANSITION_CONFIGURE)
        assert state(c, node) == State.PRIMARY_STATE_ACTIVE
        # shutdown from active: finalized, the process ends by itself with status 0
        assert change(c, node, Transition.TRANSITION_ACTIVE_SHUTDOWN)
        proc.proc.wait(timeout=30)
        assert proc.proc.returncode == 0, proc.output()[-2000:]
        assert 'shut down (from active)' in proc.output()

"""markers (hand_sim) and stability_markers (stability_monitor) over DDS, the nodes as processes.

Whatever the grasp (the simulator is being re-tuned), each marker message is compared with the
messages of the same stamp: hand_sim stamps its markers as its joint_states and contact_forces, the
monitor its markers as the joint state it judged, like its grasp_stability.
"""
from __future__ import annotations


import numpy as np
import pytest
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

from hand_grasp.model import load_params
from hand_grasp.monitor.core import S_EJECTION_RISK, S_OK
from hand_grasp.nodes.markers import marker_specs
from hand_grasp.testing.ros import Collector, NodeProcess, suite_domain
from hand_grasp.viz.links import LINK_NAMES
from hand_grasp.viz.markers import contact_id
from hand_grasp.viz.stability_markers import STATUS_NAMES, status_colour
from hand_grasp_msgs.msg import ContactForces, GraspStability

from monitor_cases import STABLE_PARAMS

SCALE = 0.05                 # m/N, marker_force_scale of both nodes (not the default)
MARKER_RATE = 10.0           # Hz
TOPICS = {'markers': MarkerArray, 'stability_markers': MarkerArray, 'contact_forces': ContactForces,
          'grasp_stability': GraspStability, 'joint_states': JointState}


def stamp(msg_header) -> tuple[int, int]:
    return (msg_header.stamp.sec, msg_header.stamp.nanosec)


def array_stamp(arr: MarkerArray) -> tuple[int, int]:
    stamps = {stamp(m.header) for m in arr.markers}
    frames = {m.header.frame_id for m in arr.markers}
    assert len(stamps) == 1 and frames == {'hand'}, (stamps, frames)
    return stamps.pop()


@pytest.fixture(scope='module')
def session():
    """The open hand, then hand_sim closing on the cylinder with 2 N, then the monitor's warn_margin raised to
    100 N (every considered contact an ejection risk), then f10 = 0 and ~/reset; every message of the five
    topics."""
    domain = suite_domain(1)
    common = {'marker_rate': MARKER_RATE, 'marker_force_scale': SCALE}
    with NodeProcess('hand_sim', domain_id=domain, params_file=str(STABLE_PARAMS),
                     params={'workpiece.type': 'cylinder', 'publish_rate': 50.0, **common}) as sim, \
            NodeProcess('stability_monitor', domain_id=domain, params_file=str(STABLE_PARAMS), params=common) as mon, \
            Collector(TOPICS, domain_id=domain, raw=True, name='hand_grasp_test_markers') as c:
        pub = c.publisher(Float64MultiArray, 'actuator_force')
        assert c.wait_for_subscribers(pub, 2), sim.output()
        assert all(c.wait_for_publishers(t) for t in TOPICS), sim.output() + mon.output()
        assert c.wait(lambda: c.count('stability_markers') > 2, 20), mon.output()       # the open hand first

        def closed() -> bool:
            return any(x.in_contact for x in deserialize_message(c.messages['contact_forces'][-1],
                                                                  ContactForces).contacts) \
                if c.count('contact_forces') else False

        def command_until(pred, timeout):
            def ok():
                pub.publish(Float64MultiArray(data=[2.0]))
                return pred()
            return c.wait(ok, timeout)
        assert command_until(closed, 30), sim.output()
        n = c.count('stability_markers')
        assert command_until(lambda: c.count('stability_markers') > n + 5, 30), mon.output()
        high = ParameterMsg(name='warn_margin', value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                                     double_value=100.0))
        res = c.call(SetParameters, '/stability_monitor/set_parameters', SetParameters.Request(parameters=[high]))
        assert res.results[0].successful, res.results[0].reason
        n = c.count('stability_markers')
        assert command_until(lambda: c.count('stability_markers') > n + 5, 30), mon.output()
        # f10 = 0 first, so that no queued 2 N command acts after the reset
        def released() -> bool:
            pub.publish(Float64MultiArray(data=[0.0]))
            return c.count('contact_forces') > 0 and list(deserialize_message(
                c.messages['contact_forces'][-1], ContactForces).actuator_force) == [0.0] * 3
        assert c.wait(released, 20), sim.output()
        before = c.count('markers')
        r = c.call(Trigger, '/hand_sim/reset', Trigger.Request())
        assert r.success

        deleted_at: list[int] = []

        def shown_after_reset() -> bool:     # the DELETEALL, and three markers after it
            data = c.messages['markers']
            if not deleted_at:
                deleted_at.extend(i for i in range(before, len(data)) if any(
                    m.action == m.DELETEALL for m in deserialize_message(data[i], MarkerArray).markers))
            return bool(deleted_at) and len(data) - deleted_at[0] > 3
        assert c.wait(shown_after_reset, 20), sim.output()
        msgs = {t: [deserialize_message(d, TOPICS[t]) for d in c.messages[t]] for t in TOPICS}
        yield msgs, before, load_params(STABLE_PARAMS)
        assert sim.alive() and mon.alive(), sim.output() + mon.output()


def test_hand_sim_markers_every_link_and_arrows_at_the_closed_contacts(session):
    msgs, before, p = session
    cf = {stamp(m.header): m for m in msgs['contact_forces']}
    checked = with_arrows = 0
    for arr in msgs['markers'][:before]:
        specs = {(s.ns, s.id): s for s in marker_specs(arr)}
        assert len(specs) == len(arr.markers)
        for i in (1, 2, 3):
            assert [specs[(f'finger_{i}', j)].kind for j in range(len(LINK_NAMES))] == ['cylinder'] * 6
        assert specs[('palm', 0)].kind == 'cylinder' and specs[('workpiece', 0)].kind == 'cylinder'
        if not min(cf) <= array_stamp(arr) <= max(cf):     # outside the window where both were received
            continue
        contacts = cf.get(array_stamp(arr))
        assert contacts is not None, 'markers without the contact_forces of their stamp'
        for x in contacts.contacts:
            a = specs[('contact_forces', contact_id(x.finger, x.contact))]
            if not x.in_contact:
                assert a.kind == 'delete'
                continue
            assert a.kind == 'arrow'
            start, end = np.array(a.points)
            np.testing.assert_allclose(start, [x.position.x, x.position.y, x.position.z], atol=0)
            np.testing.assert_allclose(end - start, SCALE * x.normal_force * np.array([x.normal.x, x.normal.y,
                                                                                      x.normal.z]), atol=1e-15)
            with_arrows += 1
        checked += 1
    assert checked > 3 and with_arrows > 0


def test_marker_ids_stable_and_rate_limited(session):
    msgs, before, _ = session
    keys = [[(m.ns, m.id) for m in arr.markers] for arr in msgs['markers'][:before]]
    assert all(k == keys[0] for k in keys), 'a marker changed its namespace or id between messages'
    assert len(keys[0]) == 1 + 18 + 1 + 12
    kinds = {}
    for arr in msgs['markers'][:before]:
        for m in arr.markers:
            if m.ns != 'contact_forces':
                assert kinds.setdefault((m.ns, m.id), m.type) == m.type, 'a marker changed its type'
    t = [s + ns * 1e-9 for s, ns in (array_stamp(a) for a in msgs['markers'][:before])]
    assert np.all(np.diff(t) >= 1.0 / MARKER_RATE - 1e-9), np.diff(t).min()    # on the node's own clock


def test_reset_deletes_all_markers_then_shows_the_open_hand(session):
    msgs, before, _ = session
    after = msgs['markers'][before:]
    first = next(i for i, arr in enumerate(after) if any(m.action == m.DELETEALL for m in arr.markers))
    assert len(after[first].markers) == 1
    following = [marker_specs(arr) for arr in after[first + 1:]]
    assert following, 'no markers after the DELETEALL'
    # the hand opened with f10 = 0: every link again, no arrow (no contact force once it let go)
    last = {(s.ns, s.id): s for s in following[-1]}
    assert all(last[(f'finger_{i}', j)].kind == 'cylinder' for i in (1, 2, 3) for j in range(6))
    assert all(last[('contact_forces', k)].kind == 'delete' for k in range(12))


def test_stability_markers_colour_each_considered_contact_by_its_verdict(session):
    msgs, _, _ = session
    gs = {stamp(m.header): m for m in msgs['grasp_stability']}
    first, last = min(gs), max(gs)      # the window where both topics were received
    checked = arrows = 0
    seen = set()                 # (what, status): the colours of texts and of arrows met
    for arr in msgs['stability_markers']:
        if not first <= array_stamp(arr) <= last:
            continue
        verdict = gs.get(array_stamp(arr))
        specs = {(s.ns, s.id): s for s in marker_specs(arr)}
        assert len(specs) == 12 + 3
        if verdict is None:      # only when the monitor went STALE (no joint state for stale_timeout)
            assert all(specs[('stability_text', i)].text.endswith(('NO_DATA, margin +0.000 N',)) for i in range(3)) \
                and all(specs[('stability_forces', k)].kind == 'delete' for k in range(12)), \
                'stability_markers without the grasp_stability of their stamp'
            continue
        for x in verdict.fingers:
            colour = status_colour(x.status)
            text = specs[('stability_text', x.finger - 1)]
            assert text.kind == 'text' and STATUS_NAMES[x.status] in text.text
            np.testing.assert_allclose(text.color, colour, atol=1e-6)          # float32 in the message
            seen.add(('text', x.status))
            for k in range(4):
                a = specs[('stability_forces', contact_id(x.finger, k + 1))]
                if not x.contact_considered[k]:
                    assert a.kind == 'delete'
                    continue
                np.testing.assert_allclose(a.color, colour, atol=1e-6)
                seen.add(('contact', x.status))
                if a.kind == 'arrow':
                    start, end = np.array(a.points)
                    assert np.linalg.norm(end - start) == pytest.approx(SCALE * abs(x.f[k]), rel=1e-9, abs=1e-15)
                    arrows += 1
                else:
                    assert a.kind == 'sphere' and STATUS_NAMES[x.status] in ('SINGULAR', 'UNDEFINED')
        checked += 1
    assert checked > 5 and arrows > 0
    # the open hand is OK (green), a considered contact below warn_margin = 100 N an ejection risk (red)
    assert {('text', S_OK), ('contact', S_EJECTION_RISK)} <= seen, seen

"""Two hands side by side in one domain (issue 13): hand_sim and stability_monitor under /left_hand and
/right_hand, with joint prefixes, keep their commands, states, verdicts and diagnostics apart; and in
one viewer (issue 23) they are two hands: each in its own frame (<joint_prefix>hand by default), its
marker namespaces prefixed, no (frame, namespace, id) of a marker in common."""
from __future__ import annotations

from contextlib import ExitStack

from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from visualization_msgs.msg import MarkerArray

from hand_grasp.testing.ros import Collector, NodeProcess, suite_domain
from hand_grasp_msgs.msg import GraspStability

from monitor_cases import STABLE_PARAMS

SIDES = ('left', 'right')


def statuses(c: Collector) -> dict:
    """The latest status of each name on /diagnostics."""
    out = {}
    for a in c.messages['/diagnostics']:
        for s in a.status:
            out[s.name] = s
    return out


def test_two_namespaced_hands_keep_apart():
    domain = suite_domain(3)
    topics = {'/diagnostics': DiagnosticArray}
    for side in SIDES:
        topics[f'/{side}_hand/joint_states'] = JointState
        topics[f'/{side}_hand/grasp_stability'] = GraspStability
        topics[f'/{side}_hand/markers'] = MarkerArray
        topics[f'/{side}_hand/stability_markers'] = MarkerArray
    with ExitStack() as stack:
        procs = {}
        for side in SIDES:
            ns = ['--ros-args', '-r', f'__ns:=/{side}_hand']          # as `ros2 run ... -r __ns:=/left_hand`
            # light simulations (200 Hz) and a long stale_timeout: four nodes on a loaded machine
            procs[f'{side} sim'] = stack.enter_context(NodeProcess(
                'hand_sim', domain_id=domain, args=ns, params_file=str(STABLE_PARAMS),
                params={'workpiece.type': 'cylinder', 'publish_rate': 50.0, 'sim_rate': 200.0,
                        'joint_prefix': f'{side}_'}))
            procs[f'{side} monitor'] = stack.enter_context(NodeProcess(
                'stability_monitor', domain_id=domain, args=ns, params_file=str(STABLE_PARAMS),
                params={'joint_prefix': f'{side}_', 'diagnostics_period': 0.2, 'stale_timeout': 30.0}))
        c = stack.enter_context(Collector(topics, domain_id=domain))

        def out() -> str:
            return '\n'.join(f'--- {k}\n{p.output()[-1500:]}' for k, p in procs.items())
        left_cmd = c.publisher(Float64MultiArray, '/left_hand/actuator_force')
        assert c.wait_for_subscribers(left_cmd, 2, timeout=30), out()          # the left sim and monitor
        assert all(c.wait_for_publishers(t, timeout=30) for t in topics if t != '/diagnostics'), out()
        assert c.node.count_subscribers('/actuator_force') == 0 and c.node.count_publishers('/joint_states') == 0

        def last(side: str, what: str):
            return c.messages[f'/{side}_hand/{what}'][-1]

        def closed_left() -> bool:
            left_cmd.publish(Float64MultiArray(data=[2.0]))
            js = last('left', 'joint_states') if c.count('/left_hand/joint_states') else None
            s = statuses(c).get('left_hand/hand_grasp: finger 1 stability')
            return js is not None and js.effort[4] == 2.0 and s is not None and \
                {kv.key: kv.value for kv in s.values}.get('f10') == '2'
        assert c.wait(closed_left, 30), out()
        names = {f'{side}_hand/hand_grasp: {what}' for side in SIDES
                 for what in ('grasp stability', 'hand_sim command', 'finger 1 stability')}
        assert c.wait(lambda: names <= set(statuses(c)), 30), sorted(statuses(c))     # the sims' at 1 Hz

        def left_sim_saw_it() -> bool:       # the sim's diagnostics come at 1 Hz: one after the command
            left_cmd.publish(Float64MultiArray(data=[2.0]))
            return '[2.0, 2.0, 2.0]' in statuses(c)['left_hand/hand_grasp: hand_sim command'].message
        assert c.wait(left_sim_saw_it, 30), statuses(c)['left_hand/hand_grasp: hand_sim command']

        def answered(side: str) -> bool:     # its monitor has judged one of its joint states (discovery done)
            own = {(m.header.stamp.sec, m.header.stamp.nanosec) for m in c.messages[f'/{side}_hand/joint_states']}
            return any((g.header.stamp.sec, g.header.stamp.nanosec) in own
                       for g in c.messages[f'/{side}_hand/grasp_stability'])
        assert c.wait(lambda: all(answered(side) for side in SIDES), 30), out()
        c.spin(0.5)

        # the command moved the left hand only
        left, right = last('left', 'joint_states'), last('right', 'joint_states')
        assert left.name[0] == 'left_finger_1_theta1' and right.name[0] == 'right_finger_1_theta1'
        assert all(n.startswith('left_finger_') for n in left.name) and all(n.startswith('right_finger_')
                                                                         for n in right.name)
        assert [left.effort[k] for k in (4, 9, 14)] == [2.0] * 3
        assert [right.effort[k] for k in (4, 9, 14)] == [0.0] * 3
        assert all(m.effort[4] == 0.0 for m in c.messages['/right_hand/joint_states'])
        assert left.position[4] != right.position[4]                       # d0: the left actuator moved

        # every diagnostic status names its hand, in its name and hardware_id
        st = statuses(c)
        for side, f10 in (('left', '2'), ('right', '0')):
            ns = f'{side}_hand'
            grasp = st[f'{ns}/hand_grasp: grasp stability']
            assert grasp.hardware_id == f'{ns}/hand_grasp'
            for i in (1, 2, 3):
                s = st[f'{ns}/hand_grasp: finger {i} stability']
                assert s.hardware_id == f'{ns}/hand_grasp'
                # the f10 each monitor saw: its own hand's actuator (2 N on the left only, ever)
                seen = {kv.value for a in c.messages['/diagnostics'] for x in a.status
                        if x.name == f'{ns}/hand_grasp: finger {i} stability' for kv in x.values if kv.key == 'f10'}
                assert f10 in seen and seen <= ({'0', '2'} if side == 'left' else {'0'}), (ns, i, seen)
            assert f'{ns}/hand_grasp: hand_sim command' in st, sorted(st)
            sim = st[f'{ns}/hand_grasp: hand_sim command']
            assert sim.hardware_id == f'{ns}/hand_sim' and f'[{float(f10)}, {float(f10)}, {float(f10)}]' in sim.message
            assert 'invalid joint state' not in grasp.message and 'unknown joint' not in grasp.message
        assert not [n for n in st if not n.startswith(('left_hand/', 'right_hand/'))], sorted(st)

        # each monitor judged its own hand's joint states (the header of the state evaluated)
        for side, other in (('left', 'right'), ('right', 'left')):
            own = {(m.header.stamp.sec, m.header.stamp.nanosec) for m in c.messages[f'/{side}_hand/joint_states']}
            theirs = {(m.header.stamp.sec, m.header.stamp.nanosec) for m in c.messages[f'/{other}_hand/joint_states']}
            replies = [(g.header.stamp.sec, g.header.stamp.nanosec) for g in c.messages[f'/{side}_hand/grasp_stability']]
            matched = [r for r in replies if r in own]
            assert matched and not [r for r in replies if r in theirs and r not in own], \
                (side, len(matched), len(replies), len(own), replies[-3:], sorted(own)[-3:])
        # in one viewer: two frames, prefixed namespaces, nothing in common (markers and stability markers)
        assert c.wait(lambda: all(c.count(f'/{side}_hand/{t}') for side in SIDES
                                  for t in ('markers', 'stability_markers')), 30), out()
        seen = {}
        for side in SIDES:
            marks = [m for t in ('markers', 'stability_markers') for a in c.messages[f'/{side}_hand/{t}']
                     for m in a.markers]
            assert {m.header.frame_id for m in marks} == {f'{side}_hand'}, side
            assert all(m.ns.startswith(f'{side}_') for m in marks), {m.ns for m in marks}
            assert {f'{side}_palm', f'{side}_finger_1', f'{side}_stability_text'} <= {m.ns for m in marks}
            for msg in c.messages[f'/{side}_hand/joint_states']:
                assert msg.header.frame_id == f'{side}_hand'
            seen[side] = {(m.header.frame_id, m.ns, m.id) for m in marks} | {(m.ns, m.id) for m in marks}
        assert not seen['left'] & seen['right'], sorted(seen['left'] & seen['right'])[:5]
        assert all(p.alive() for p in procs.values()), out()

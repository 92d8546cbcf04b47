"""Run by test_node_startup as ``python ros_warmup_probe.py NODE``: NODE's warm-up (hand_grasp.nodes.warmup),
then the node itself, in-process, its callbacks called with messages that take its branches. Prints one
JSON line: the numba dispatchers that compiled a signature after the warm-up ({} when none did) and
how many calls were made."""
from __future__ import annotations

import json
import sys
import time


def signatures() -> dict[str, int]:
    """Compiled signatures of every numba dispatcher in the loaded hand_grasp modules."""
    from numba.core.registry import CPUDispatcher
    out = {}
    for name, mod in list(sys.modules.items()):
        if name.startswith('hand_grasp') and mod is not None:
            for v in vars(mod).values():
                if isinstance(v, CPUDispatcher):
                    out[f'{v.py_func.__module__}.{v.py_func.__qualname__}'] = len(v.signatures)
    return out


def joint_state(q, velocity=True, effort=True):
    """A JointState of the three fingers at q (3, 4) rad, with or without velocities and actuator efforts."""
    from monitor_cases import joint_state_arrays      # this script's directory is on sys.path
    from sensor_msgs.msg import JointState
    names, pos, vel, eff = joint_state_arrays(q, f10=2.0)
    msg = JointState(name=names, position=pos, velocity=vel if velocity else [], effort=eff if effort else [])
    msg.header.stamp.sec = int(time.time())
    return msg


def contact_forces(closed):
    from geometry_msgs.msg import Point
    from hand_grasp_msgs.msg import ContactForces, FingerContact
    msg = ContactForces()
    for i in range(3):
        for k in range(4):
            msg.contacts.append(FingerContact(finger=i + 1, contact=k + 1, in_contact=bool(closed[i][k]),
                                              normal_force=1.0 if closed[i][k] else 0.0,
                                              position=Point(x=0.01 * i, y=0.02, z=0.05 + 0.01 * k)))
    return msg


def exercise_monitor(node) -> int:
    import numpy as np
    from std_msgs.msg import Float64MultiArray

    from hand_grasp.model import home
    q0 = np.tile(home(node.params).q, (3, 1))
    flexed = q0 + [0.0, 0.1, 0.4, 0.6]
    calls = 0
    for q in (q0, flexed, q0 + [0.0, -0.2, 0.8, 1.0], q0 + [5.0, 0.0, 0.0, 0.0]):   # the last out of range
        for vel, eff in ((True, True), (False, False), (True, False)):
            node.on_joint_state(joint_state(q, vel, eff))             # no contact_forces yet: the paper's criterion
            calls += 1
    node.on_command(Float64MultiArray(data=[1.5]))
    for closed in ([[1, 1, 1, 1]] * 3, [[1, 0, 0, 1], [0, 0, 0, 0], [0, 1, 1, 0]], [[0, 0, 0, 0]] * 3):
        node.on_contacts(contact_forces(closed))
        for q in (q0, flexed):
            node.on_joint_state(joint_state(q))
            node.on_joint_state(joint_state(q, effort=False))
            calls += 2
    bad = joint_state(q0)
    bad.position[0] = float('nan')
    node.on_joint_state(bad)
    node.last_js = node.now() - 10.0
    node.check_stale()
    node.publish_diagnostics()
    return calls + 2


def exercise_sim(node) -> int:
    from rclpy.parameter import Parameter
    from std_msgs.msg import Float64MultiArray
    from std_srvs.srv import Trigger

    calls = 0
    for type_ in ('sphere', 'box', 'none', 'cylinder'):
        node.set_parameters([Parameter('workpiece.type', value=type_)])
        node.on_command(Float64MultiArray(data=[3.0]))
        node.on_command(Float64MultiArray(data=[1.0, 2.0, 3.0]))
        # 0.3 s of timer ticks, and at least 8 of them: on a loaded machine a tick took 66 ms, and 0.3 s
        # gave 18 calls in all, below the 20 the test asks to see that the node was driven
        end, ticks = time.monotonic() + 0.3, 0
        while time.monotonic() < end or ticks < 8:
            node.on_timer()
            time.sleep(0.005)
            calls += 1
            ticks += 1
        node.on_reset(Trigger.Request(), Trigger.Response())
    return calls


def main(name: str) -> int:
    from hand_grasp.nodes import warmup
    getattr(warmup, {'hand_sim': 'sim_paths', 'hand_sim_mujoco': 'sim_paths',
                     'stability_monitor': 'monitor_paths'}[name])()
    before = signatures()
    import rclpy
    # hand_sim_mujoco: the node on MuJoCo (not in the suite; docs/physics.md has the result)
    extra = ['-p', 'engine:=mujoco'] if name == 'hand_sim_mujoco' else []
    rclpy.init(args=['--ros-args', '-p', 'marker_rate:=1000.0', *extra])
    try:
        if name.startswith('hand_sim'):
            from hand_grasp.nodes.hand_sim import HandSimNode
            node = HandSimNode()
            calls = exercise_sim(node)
        else:
            from hand_grasp.nodes.stability_monitor import StabilityMonitorNode
            node = StabilityMonitorNode()
            calls = exercise_monitor(node)
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
    after = signatures()
    new = {k: n - before.get(k, 0) for k, n in after.items() if n > before.get(k, 0)}
    print(json.dumps({'compiled_after_warm_up': new, 'calls': calls, 'dispatchers': len(after)}))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1]))

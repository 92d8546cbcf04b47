"""demo: the main job of the README. Evaluates the paper's finger and a stable design found by the sweep.

Writes under --out (default ./out): stability maps (CSV + PNG) of config/hand.yaml (the paper's
Table, at home theta1, theta7) and of config/hand_stable.yaml (distal closed by 0.8 rad, where its
stable region crosses the map), a design sweep around the Table, and the simulated hand closing on
a cylinder and on a sphere judged by the monitor's logic; then (unless --no-ros) the same over
ROS 2: the hand_sim and stability_monitor nodes on an isolated domain, recorded by bag_recorder to
out/demo_bag (play it again with `bag_player out/demo_bag`); prints the figures.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hand_grasp.model import default_params_path, home, load_params

from . import design_sweep, stability_map


def simulate(params, wp_type: str, f10: float = 2.0, seconds: float = 2.5, dt: float = 1e-3) -> None:
    """Quasi-static closing (hand_grasp.sim) judged by the monitor's logic (hand_grasp.monitor), no ROS."""
    import numpy as np

    from hand_grasp.monitor.core import Monitor, MonitorConfig, parse_joint_state
    from hand_grasp.hand import THETA2_SIGNS
    from hand_grasp.sim.quasistatic import HandSim
    from hand_grasp.sim.workpiece import Workpiece

    sim = HandSim(params, workpiece=Workpiece.make(wp_type))
    first: dict[tuple[int, int], float] = {}
    for _ in range(int(seconds / dt)):
        st = sim.step(f10, dt)
        for i, k in zip(*np.nonzero(st.in_contact)):
            first.setdefault((int(i) + 1, int(k) + 1), st.t)
    order = ', '.join(f'finger {i} S{k} at {t * 1e3:.0f} ms' for (i, k), t in sorted(first.items(), key=lambda x: x[1]))
    print(f'contacts: {order or "none"}')
    d2 = (st.q[:, 1] - sim.home.theta2) * np.asarray(THETA2_SIGNS)
    print(f'theta2 turned towards the cylindrical arrangement (rad): {np.round(d2, 4).tolist()}')
    print(f'contact forces (N): {np.round(st.force, 4).tolist()}')
    names = [f'finger_{i}_{j}' for i in (1, 2, 3) for j in ('theta1', 'theta2', 'theta6', 'theta7')]
    state = parse_joint_state(names, st.q.ravel().tolist(), [], [], actuator_force=[f10], nominal_f10=f10)
    res = Monitor(params, MonitorConfig()).evaluate(state, st.in_contact)
    print(f'monitor: grasp {"stable" if res.stable else "NOT stable"}, mode {res.grasp_mode}; {res.message}')


def ros_session(params_file: Path, bag: Path, f10: float = 2.0, seconds: float = 2.5) -> None:
    """hand_sim + stability_monitor as ROS 2 processes, an actuator_force command, all recorded to a bag."""
    import shutil
    import signal
    import subprocess
    import time

    from rclpy.serialization import deserialize_message
    from rclpy.time import Time
    from std_msgs.msg import Float64MultiArray

    from hand_grasp.bag import open_bag
    from hand_grasp_msgs.msg import FingerStability, GraspStability
    from hand_grasp.rosproc import Collector, NodeProcess, executable, isolated_domain_id, ros_env

    shutil.rmtree(bag, ignore_errors=True)
    domain = isolated_domain_id(77)
    params = {'workpiece.type': 'cylinder'}
    with NodeProcess('hand_sim', domain_id=domain, params_file=str(params_file), params=params), \
            NodeProcess('stability_monitor', domain_id=domain, params_file=str(params_file)):
        rec = subprocess.Popen([executable('bag_recorder'), '-o', str(bag)], env=ros_env(domain),
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            with Collector({'/grasp_stability': GraspStability}, domain_id=domain, name='demo_commander',
                           raw=True) as c:
                pub = c.publisher(Float64MultiArray, 'actuator_force')
                if not (c.wait_for_subscribers(pub, 2, timeout=20) and c.wait_for_publishers('/grasp_stability')):
                    raise RuntimeError('hand_sim, stability_monitor or bag_recorder did not come up')
                c.spin(1.0)                      # the recorder subscribes to what it discovered
                # command for `seconds`, and on a loaded machine until as many verdicts came as at
                # full speed (hand_sim publishes at 100 Hz), at most 120 s
                start, wanted = time.monotonic(), c.count('/grasp_stability') + int(seconds * 100)
                while time.monotonic() - start < seconds or \
                        (c.count('/grasp_stability') < wanted and time.monotonic() - start < 120.0):
                    pub.publish(Float64MultiArray(data=[f10]))
                    c.spin(0.1)
                c.spin(0.5)
        finally:
            rec.send_signal(signal.SIGINT)
            text = rec.communicate(timeout=30)[0]
    print('\n'.join(ln for ln in text.splitlines() if ': received' in ln or ln.startswith('wrote')))
    b = open_bag(bag)
    verdicts = [deserialize_message(m.data, GraspStability) for m in b.messages(['/grasp_stability'])]
    if verdicts:
        last = verdicts[-1]
        names = {getattr(FingerStability, n): n for n in ('OK', 'EJECTION_RISK', 'SINGULAR', 'UNDEFINED', 'NO_DATA')}
        fingers = ', '.join(f'finger {x.finger} {names.get(x.status, x.status)} (margin {x.margin:+.4f} N)'
                          for x in last.fingers)
        print(f'{len(verdicts)} grasp_stability verdicts recorded, {sum(v.stable for v in verdicts)} stable; '
              f'last: {"stable" if last.stable else "NOT stable"}, mode {last.grasp_mode}; {fingers}')
        # how the verdict went: runs of the same (stable, contacts considered per finger); the count
        # before the command depends on how fast the processes came up
        t0 = Time.from_msg(verdicts[0].header.stamp).nanoseconds
        runs: list[list] = []
        for v in verdicts:
            key = (v.stable, tuple(sum(x.contact_considered) for x in v.fingers))
            if runs and runs[-1][0] == key:
                runs[-1][2] += 1
            else:
                runs.append([key, (Time.from_msg(v.header.stamp).nanoseconds - t0) * 1e-9, 1])
        cmds = b.messages(['/actuator_force'])
        if cmds:
            print(f'  actuator_force f10 = {f10:g} N from {(cmds[0].log_time - t0) * 1e-9:.2f} s on')
        for (stable, considered), t, n in runs[:12]:
            print(f'  from {t:6.2f} s: {"stable    " if stable else "NOT stable"} x{n:<4d} contacts considered '
                  f'per finger {list(considered)}')
        if len(runs) > 12:
            print(f'  ... {len(runs) - 12} more changes')


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='demo', description=__doc__)
    ap.add_argument('--out', type=Path, default=Path('out'), help='output folder (created)')
    ap.add_argument('--no-ros', action='store_true', help='skip the ROS 2 part (nodes, bag)')
    a = ap.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    cfg = default_params_path().parent
    stable_theta7 = home(load_params(cfg / 'hand_stable.yaml')).theta7 + 0.8   # distal 0.8 rad closed
    for name, out, extra in (('hand', 'map_hand', []),
                             ('hand', 'map_hand_wrap', ['--axes', 'theta6', 'theta7']),
                             ('hand_stable', 'map_hand_stable', ['--theta7', repr(stable_theta7)])):
        print(f'== stability map, {name}.yaml {" ".join(extra)} ==')
        stability_map.main(['--params', str(cfg / f'{name}.yaml'), '--csv', str(a.out / f'{out}.csv'),
                            '--png', str(a.out / f'{out}.png'), *extra])
    for wp_type in ('cylinder', 'sphere'):
        print(f'== hand closing on the default {wp_type} (config/hand_stable.yaml, f10 = 2 N, 2.5 s) ==')
        simulate(load_params(cfg / 'hand_stable.yaml'), wp_type)
    print('== design sweep around the Table (delta7 x c2) ==')
    design_sweep.main(['--params', str(cfg / 'hand.yaml'), '--sweep', 'delta7', '0.5', '2.0', '7',
                       '--sweep', 'c2', '0.008', '0.024', '5', '--csv', str(a.out / 'design_sweep.csv'),
                       '--png', str(a.out / 'design_sweep.png'), '--quiet'])
    if not a.no_ros:
        print(f'== ROS 2: hand_sim + stability_monitor closing on the cylinder (hand_stable.yaml, f10 = 2 N), '
              f'recorded to {a.out / "demo_bag"} ==')
        ros_session(cfg / 'hand_stable.yaml', a.out / 'demo_bag')
    return 0


if __name__ == '__main__':
    sys.exit(main())

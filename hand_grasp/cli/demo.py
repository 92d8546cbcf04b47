"""demo: the main job of the README. Evaluates the paper's finger and a stable design found by the sweep.

Writes under --out (default ./out): stability maps (CSV + PNG) of config/hand.yaml (the paper's
Table, at home theta1, theta7) and of config/hand_stable.yaml (distal closed by 0.8 rad, where its
stable region crosses the map); the scenarios of config/scenarios/*.yaml (or --scenario FILE ...)
run in the simulation core and judged by the monitor's logic, with progress lines and their grasp
figures in out/scenario_<name>/ (grasp_figure); a design sweep around the Table; the criterion against
MuJoCo on 40 configurations of hand_stable.yaml (physics_check: out/physics_check.csv, .png); then (unless
--no-ros) the cylinder scenario (or the first --scenario) over ROS 2: the hand_sim and
stability_monitor nodes on ROS_DOMAIN_ID when set (else a free domain), the force profile published as it runs, everything
recorded by bag_recorder to out/demo_bag (markers included: it opens in Foxglove; play it again
with `bag_player out/demo_bag`) and drawn from the bag into out/demo_bag_figures/. Every scenario
file is checked before anything starts (exit 2 naming the field). Prints the figures, and at the
end every file written.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Callable

from hand_grasp.model import default_params_path, home, load_params
from hand_grasp.scenario import ScenarioError, load_scenario, scenarios_dir, shipped_scenarios

from . import design_sweep, physics_check, stability_map

#: the shipped scenario that the demo runs over ROS 2 (without --scenario)
ROS_SCENARIO = 'cylinder'
PUBLISH_RATE = 100.0            # Hz, hand_sim's publish_rate in the demo
MAX_HOLD_EXTENSION = 30.0       # s
RECORDED_TOPICS = ('/actuator_force', '/joint_states', '/contact_forces', '/grasp_stability', '/diagnostics',
                   '/markers', '/stability_markers')     # what the demo's bag holds


class Progress:
    """Progress lines of a running scenario: one at the start of each phase and every ``every`` s
    (time, phase, f10, the closed contacts' forces, each finger's verdict), and one when a finger's
    verdict changes (a warning, or its end), at most one per finger per ``quiet`` s."""

    def __init__(self, name: str, every: float = 0.5, quiet: float = 0.1) -> None:
        self.name, self.every, self.quiet = name, every, quiet
        self.phase = ''
        self.next = 0.0
        self.status: list[int | None] = [None] * 3
        self.changed_at = [-1e9] * 3
        self.lines = 0

    def __call__(self, t: float, phase: str, f10, force, statuses, messages) -> None:
        """t s, phase, f10 (3,) N, force (3, 4) N (None: not known yet), statuses (3,) FingerStability
        status or None, messages (3,) the monitor's text per finger."""
        from hand_grasp.viz.stability_markers import STATUS_NAMES
        for i, (st, msg) in enumerate(zip(statuses, messages)):
            if st is None or st == self.status[i] or t - self.changed_at[i] < self.quiet:
                continue
            if self.status[i] is not None or st != 0:
                what = f'WARNING {msg.split(";")[0]}' if st != 0 else f'finger {i + 1}: OK again'
                self._print(t, phase, what)
            self.status[i], self.changed_at[i] = st, t
        if phase != self.phase or t >= self.next:
            self.phase, self.next = phase, t + self.every
            if force is None:
                forces = 'no contact_forces yet'
            else:
                forces = ' | '.join(f'{i + 1}: ' + (' '.join(f'S{k + 1} {force[i][k]:.3f}' for k in range(4)
                                                              if force[i][k] > 0) or '-') for i in range(3))
            verdicts = ' '.join(STATUS_NAMES.get(s, '?') if s is not None else '-' for s in statuses)
            self._print(t, phase, f'f10 {max(f10):5.2f} N  contact forces (N) {forces}  verdicts {verdicts}')

    def note(self, t: float, text: str) -> None:
        """A line of its own (e.g. why the run departs from the profile)."""
        self._print(t, self.phase, text)

    def _print(self, t: float, phase: str, text: str) -> None:
        self.lines += 1
        print(f'  [{self.name}] t {t:5.2f} s {phase:<7} {text}', flush=True)


def run_scenario(scn, out: Path) -> list[tuple[Path, str]]:
    """Scenario ``scn`` in the simulation core (hand_grasp.sim), judged by the monitor's logic
    (hand_grasp.monitor), no ROS: progress lines, what happened, and its figures in ``out``."""
    import numpy as np

    from hand_grasp.hand import THETA2_SIGNS
    from hand_grasp.model import home as home_of
    from hand_grasp.viz.recording import from_scenario

    from .grasp_figure import write_figures

    progress = Progress(scn.name)
    first: dict[tuple[int, int], float] = {}

    def step(t, phase, st, res) -> None:
        for i, k in zip(*np.nonzero(st.in_contact)):
            first.setdefault((int(i) + 1, int(k) + 1), t)
        progress(t, phase, st.f10, st.force, [r.status for r in res.fingers], [r.message for r in res.fingers])
    rec = from_scenario(scn, progress=step)
    order = ', '.join(f'finger {i} S{k} at {t * 1e3:.0f} ms' for (i, k), t in sorted(first.items(), key=lambda x: x[1]))
    print(f'contacts: {order or "none"}')
    for g, e in enumerate(rec.grasp_ends()):
        d2 = (rec.q[e, :, 1] - home_of(scn.params).theta2) * np.asarray(THETA2_SIGNS)
        print(f'end of grasp {g + 1} (t = {rec.t[e]:.2f} s): theta2 turned towards the cylindrical arrangement '
              f'(rad): {np.round(d2, 4).tolist()}')
        print(f'  contact forces (N): {np.round(rec.force[e], 4).tolist()}')
        from hand_grasp.viz.stability_markers import STATUS_NAMES
        print('  monitor: ' + ', '.join(f'finger {i + 1} {STATUS_NAMES[int(rec.status[e, i])]} (margin '
                                        f'{rec.margin[e, i]:+.4f} N)' for i in range(3)))
    figures = write_figures(rec, out)
    return figures.files


STARTED_TOPICS = {'/actuator_force', '/joint_states', '/contact_forces', '/grasp_stability'}   # from the first 0 N on


def recording(lines: list[str]) -> set[str]:
    """The topics bag_recorder's output ``lines`` says it received a first message on."""
    from hand_grasp.nodes.bag_recorder import FIRST
    return {ln[len(FIRST):].strip() for ln in list(lines) if ln.startswith(FIRST)}


def ros_session(scn, bag: Path, hold: float | None = None) -> None:
    """hand_sim + stability_monitor as ROS 2 processes, scenario ``scn``'s force profile published on
    actuator_force (progress lines as it runs), everything recorded to a bag by bag_recorder.
    ``hold``: the profile's hold (s) instead of the scenario's (it runs in real time)."""
    import dataclasses
    import shutil
    import signal
    import subprocess
    import threading
    import time

    from rclpy.serialization import deserialize_message
    from rclpy.time import Time
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64MultiArray

    from hand_grasp.bag import open_bag
    from hand_grasp_msgs.msg import ContactForces, GraspStability
    from hand_grasp.rosproc import Collector, NodeProcess, executable, isolated_domain_id, ros_env

    if hold is not None:
        scn = dataclasses.replace(scn, durations={**scn.durations, 'hold': hold})
    shutil.rmtree(bag, ignore_errors=True)
    domain, whose = demo_domain(lambda: isolated_domain_id(77))
    print(f'ROS_DOMAIN_ID {domain} ({whose})', flush=True)
    params_file = str(scn.params_file)
    with NodeProcess('hand_sim', domain_id=domain, params_file=params_file,
                     params={**scn.hand_sim_parameters(), 'publish_rate': PUBLISH_RATE}) as sim, \
            NodeProcess('stability_monitor', domain_id=domain, params_file=params_file) as mon:
        rec = subprocess.Popen([executable('bag_recorder'), '-o', str(bag)], env=ros_env(domain),
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        lines: list[str] = []                       # the recorder's output as it comes
        reader = threading.Thread(target=lambda: lines.extend(iter(rec.stdout.readline, '')), daemon=True)
        reader.start()
        try:
            with Collector({'/grasp_stability': GraspStability, '/contact_forces': ContactForces}, domain_id=domain,
                           name='demo_commander') as c:
                pub = c.publisher(Float64MultiArray, 'actuator_force')
                if not (c.wait_for_subscribers(pub, 2, timeout=20) and c.wait_for_publishers('/grasp_stability')):
                    raise RuntimeError('hand_sim, stability_monitor or bag_recorder did not come up')
                # the profile starts once the bag holds the topics published from the start (on a loaded
                # machine its subscriptions match the publishers seconds late, and a fixed pause lost the
                # start of the profile): the recorder says so at each topic's first message; the hand
                # stays open meanwhile, commanded 0 N
                rest = Float64MultiArray(data=[0.0])
                if not c.wait(lambda: (pub.publish(rest), STARTED_TOPICS <= recording(lines))[1], 30):
                    raise RuntimeError('bag_recorder received nothing on ' + ', '.join(sorted(STARTED_TOPICS -
                                                                                           recording(lines))))
                progress = Progress(scn.name)
                # the profile runs on the wall clock; on a machine too loaded for hand_sim to simulate
                # in real time (it then publishes less often), the hold is extended until as many
                # verdicts came as at 80 % of full speed, at most MAX_HOLD_EXTENSION s more
                n0, expected = c.count('/grasp_stability'), int(0.8 * scn.hold_end * PUBLISH_RATE)
                start, offset, held_from = time.monotonic(), 0.0, None
                while True:
                    now = time.monotonic()
                    t = now - start - offset               # s, profile time
                    got = c.count('/grasp_stability') - n0
                    if held_from is None and offset == 0.0 and t > scn.hold_end and got < expected:
                        held_from = now              # the profile's time stops at hold_end meanwhile
                        progress.note(scn.hold_end, f'hold extended: {got} verdicts of the {expected} expected by now '
                                         '(hand_sim behind the clock: a loaded machine), until they came or '
                                         f'{MAX_HOLD_EXTENSION:g} s more')
                    if held_from is not None:
                        if got >= expected or now - held_from >= MAX_HOLD_EXTENSION:
                            progress.note(scn.hold_end, f'hold extended by {now - held_from:.1f} s: {got} verdicts')
                            offset, held_from = now - start - scn.hold_end, None     # the profile resumes
                            t = scn.hold_end
                        else:
                            t = scn.hold_end - 1e-9
                    if t >= scn.duration:
                        break
                    f10 = scn.f10_at(t)
                    pub.publish(Float64MultiArray(data=list(f10)))
                    c.spin(0.05)
                    cf = c.messages['/contact_forces'][-1] if c.count('/contact_forces') else None
                    force = None
                    if cf is not None:
                        force = [[0.0] * 4 for _ in range(3)]
                        for x in cf.contacts:
                            force[x.finger - 1][x.contact - 1] = x.normal_force
                    gs = c.messages['/grasp_stability'][-1].fingers if c.count('/grasp_stability') else []
                    progress(t, scn.phase_at(t), f10, force, [x.status for x in gs] or [None] * 3,
                             [x.message for x in gs] or [''] * 3)
                pub.publish(Float64MultiArray(data=[0.0]))
                c.spin(0.5)
        finally:
            rec.send_signal(signal.SIGINT)
            rec.wait(timeout=30)
            reader.join(10)
            text = ''.join(lines)
            for node in (mon, sim):          # both shut down side by side (leaving the with waits for each)
                if node.alive():
                    node.proc.send_signal(signal.SIGINT)
    print('\n'.join(ln for ln in text.splitlines() if ': received' in ln or ln.startswith('wrote')))
    b = open_bag(bag)
    verdicts = [deserialize_message(m.data, GraspStability) for m in b.messages(['/grasp_stability'])]
    if verdicts:
        last = verdicts[-1]
        from hand_grasp.viz.stability_markers import STATUS_NAMES   # the monitor's codes are FingerStability's
        fingers = ', '.join(f'finger {x.finger} {STATUS_NAMES.get(x.status, x.status)} (margin {x.margin:+.4f} N)'
                          for x in last.fingers)
        print(f'{len(verdicts)} grasp_stability verdicts recorded, {sum(v.stable for v in verdicts)} stable; '
              f'last: {"stable" if last.stable else "NOT stable"}, mode {last.grasp_mode}; {fingers}')
        # the monitor answers each joint state with a verdict stamped as it: of the states recorded while
        # it published, how many it answered (fewer: it fell behind and its queue dropped some)
        stamps = sorted(Time.from_msg(v.header.stamp).nanoseconds for v in verdicts)
        states = [s for s in sorted(Time.from_msg(deserialize_message(m.data, JointState).header.stamp).nanoseconds
                                    for m in b.messages(['/joint_states'])) if stamps[0] <= s <= stamps[-1]]
        print(f'stability_monitor answered {len(set(stamps) & set(states))} of the {len(states)} joint states '
              'recorded while it published')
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
            print(f'  actuator_force: scenario {scn.name}, f10 up to {max(scn.f10):g} N, from '
                  f'{(cmds[0].log_time - t0) * 1e-9:.2f} s on (a profile of {scn.duration:g} s)')
        for (stable, considered), t, n in runs[:12]:
            print(f'  from {t:6.2f} s: {"stable    " if stable else "NOT stable"} x{n:<4d} contacts considered '
                  f'per finger {list(considered)}')
        if len(runs) > 12:
            print(f'  ... {len(runs) - 12} more changes')


def demo_domain(isolated: Callable[[], int]) -> tuple[int, str]:
    """(domain id, whose): the user's ROS_DOMAIN_ID when set (so that their tools see the session),
    else ``isolated()``, a free one of this process's own."""
    import os
    given = os.environ.get('ROS_DOMAIN_ID', '').strip()
    if given:
        if not given.isdigit() or not 0 <= int(given) <= 232:
            raise SystemExit(f'demo: ROS_DOMAIN_ID={given!r}: an integer in [0, 232] (or unset: a free one)')
        return int(given), 'your ROS_DOMAIN_ID'
    return isolated(), 'a free one; set ROS_DOMAIN_ID to choose it'


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='demo', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--out', type=Path, default=Path('out'), help='output folder (created)')
    ap.add_argument('--no-ros', action='store_true', help='skip the ROS 2 part (nodes, bag)')
    ap.add_argument('--scenario', type=Path, action='append', metavar='FILE',
                    help='a scenario file (repeatable) instead of config/scenarios/*.yaml; the first one runs '
                         f'over ROS 2 (default: {ROS_SCENARIO}.yaml)')
    ap.add_argument('--ros-hold', type=float, metavar='S',
                    help="the ROS 2 session's hold in s instead of its scenario's (it runs in real time)")
    a = ap.parse_args(argv)
    if a.ros_hold is not None and not (a.ros_hold >= 0 and a.ros_hold < 1e3):
        ap.error(f'--ros-hold: seconds in [0, 1000) (got {a.ros_hold!r})')
    # every scenario is checked before anything starts
    files = a.scenario or shipped_scenarios()
    try:
        scenarios = [load_scenario(f) for f in files]
    except ScenarioError as exc:
        print(f'demo: error: {exc}', file=sys.stderr)
        return 2
    if not scenarios:
        print(f'demo: error: no scenario file in {scenarios_dir()}', file=sys.stderr)
        return 2
    a.out.mkdir(parents=True, exist_ok=True)
    written: list[tuple[Path, str]] = []
    cfg = default_params_path().parent
    stable_theta7 = home(load_params(cfg / 'hand_stable.yaml')).theta7 + 0.8   # distal 0.8 rad closed
    for name, out, extra in (('hand', 'map_hand', []),
                             ('hand', 'map_hand_wrap', ['--axes', 'theta6', 'theta7']),
                             ('hand_stable', 'map_hand_stable', ['--theta7', repr(stable_theta7)])):
        print(f'== stability map, {name}.yaml {" ".join(extra)} ==')
        stability_map.main(['--params', str(cfg / f'{name}.yaml'), '--csv', str(a.out / f'{out}.csv'),
                            '--png', str(a.out / f'{out}.png'), *extra])
        written += [(a.out / f'{out}.csv', f'stability map of {name}.yaml {" ".join(extra)}'.strip()),
                    (a.out / f'{out}.png', 'its figure')]
    for scn in scenarios:
        print(f'== scenario {scn.name} ({scn.path}): {scn.description or scn.workpiece.type}; '
              f'{scn.params_file.name}, f10 {max(scn.f10):g} N, ramp {scn.durations["ramp"]:g} s, hold '
              f'{scn.durations["hold"]:g} s, release {scn.durations["release"]:g} s; simulation core, no ROS ==')
        written += run_scenario(scn, a.out / f'scenario_{scn.name}')
    print('== design sweep around the Table (delta7 x c2) ==')
    design_sweep.main(['--params', str(cfg / 'hand.yaml'), '--sweep', 'delta7', '0.5', '2.0', '7',
                       '--sweep', 'c2', '0.008', '0.024', '5', '--csv', str(a.out / 'design_sweep.csv'),
                       '--png', str(a.out / 'design_sweep.png'), '--quiet'])
    written += [(a.out / 'design_sweep.csv', 'design sweep (delta7 x c2)'), (a.out / 'design_sweep.png', 'its figure')]
    print('== the criterion against MuJoCo (physics_check), hand_stable.yaml, 40 configurations ==')
    physics_check.main(['--params', str(cfg / 'hand_stable.yaml'), '--n', '40', '--map-n', '8',
                        '--out', str(a.out / 'physics_check.csv'), '--png', str(a.out / 'physics_check.png')])
    written += [(a.out / 'physics_check.csv', 'the criterion against MuJoCo (residual, pin forces, ejection)'),
                (a.out / 'physics_check.png', 'its figure: the stability map with the engine verdict')]
    if not a.no_ros:
        # the first --scenario, else the shipped cylinder
        scn = scenarios[0] if a.scenario else next((x for x in scenarios if x.name == ROS_SCENARIO), scenarios[0])
        bag = a.out / 'demo_bag'
        print(f'== ROS 2: hand_sim + stability_monitor, scenario {scn.name} ({scn.params_file.name}), '
              f'recorded to {bag} ==')
        ros_session(scn, bag, a.ros_hold)
        written.append((bag, 'the bag (MCAP; markers and stability_markers open in Foxglove); replay: '
                             f'bag_player {bag}'))
        from hand_grasp.viz.recording import from_bag

        from .grasp_figure import write_figures
        print(f'== grasp figures from {bag} ==')
        written += write_figures(from_bag(bag, scn.params, scn.hand), a.out / 'demo_bag_figures').files
    print(f'== summary: {len(written)} files written ==')
    for path, what in written:
        print(f'  {path}: {what}')
    return 0


if __name__ == '__main__':
    sys.exit(main())

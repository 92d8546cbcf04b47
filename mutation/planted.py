"""The planted bugs of issue 14: each is planted in the work tree, its tests run, and it is reverted.

    ./run.sh exec python mutation/planted.py [NAME ...] [--list]

Each bug is one textual replacement in one file (it must match exactly once); the script prints the
tests that failed with it (the ones that catch it). The file is restored in a `finally` and at exit,
and the script refuses to start on a file with uncommitted changes (so `git checkout` restores it
if the run is killed outright). The node tests run the installed executables, which import the
work tree (colcon --symlink-install), so they see the bug as well.
"""
from __future__ import annotations

import argparse
import atexit
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

MODEL = ['test/test_model_invariants.py', 'test/test_paper_forms.py', 'test/test_model_properties.py',
         'test/test_model_mutants.py']
MONITOR = ['test/test_monitor_core.py', 'test/test_monitor_mutants.py']
MONITOR_NODE = ['test/test_stability_monitor_node.py', 'test/test_stability_monitor_time.py',
                'test/test_stability_monitor_params.py']

BUGS = {
    'a_contacts_s3_s4_swapped': (
        'hand_sim publishes contact positions of S3 and S4 swapped in contact_forces',
        'hand_grasp/nodes/hand_sim.py',
        'p, n = st.position[i, k], st.normal[i, k]',
        'p, n = st.position[i, (0, 1, 3, 2)[k]], st.normal[i, k]',
        ['test/test_hand_sim_node.py', 'test/test_sim_monitor_integration.py']),
    'b_mcap_sequence_off_by_one': (
        'the bag writer numbers MCAP messages from 1 (sequence off by one)',
        'hand_grasp/bag/writer.py',
        'int(log_time_ns if publish_time_ns is None else publish_time_ns), t.count)',
        'int(log_time_ns if publish_time_ns is None else publish_time_ns), t.count + 1)',
        ['test/test_bag_format.py', 'test/test_bag_mutants.py', 'test/test_bags.py']),
    'c_f10_finiteness_check_removed': (
        "the monitor's check of the actuator force removed (a NaN effort then judged)",
        'hand_grasp/monitor/core.py',
        'if not (math.isfinite(f10) and f10 >= 0.0):',
        'if False:',
        MONITOR + ['test/test_stability_monitor_node.py']),
    'd_stale_timeout_four_times_longer': (
        'stability_monitor waits four times stale_timeout before STALE',
        'hand_grasp/nodes/stability_monitor.py',
        'now - self.last_js > self.monitor.config.stale_timeout:',
        'now - self.last_js > 4 * self.monitor.config.stale_timeout:',
        MONITOR_NODE),
    'e_singular_j_never_set': (
        "evaluate_closed never sets SINGULAR_J (kernel.closed_contacts: a singular J_c judged valid)",
        'hand_grasp/model/kernel.py',
        '            reason[i] |= SINGULAR_J\n',
        '            reason[i] |= 0\n',
        MODEL + MONITOR),
    'e2_singular_j_never_set_kernel': (
        "the kernel never sets SINGULAR_J (evaluate's singular J judged valid)",
        'hand_grasp/model/kernel.py',
        '        bits |= SINGULAR_J\n',
        '        bits |= 0\n',
        MODEL + MONITOR),
    'f_criterion_stable_inverted': (
        'Criterion.stable inverted',
        'hand_grasp/model/criterion.py',
        "return self.valid & np.all(self.f >= 0.0, axis=-1)",
        "return ~(self.valid & np.all(self.f >= 0.0, axis=-1))",
        MODEL + MONITOR + ['test/test_sim.py', 'test/test_grasping.py']),
    'g_monitor_warm_up_skips_the_paper_criterion': (
        "stability_monitor's warm-up skips Monitor.evaluate without contacts (kernel.forces compiled at the "
        'first joint state: the failure of CI at e259892)',
        'hand_grasp/nodes/warmup.py',
        'for contacts, points in ((None, None), (closed, None), (closed, positions)):',
        'for contacts, points in ((closed, None), (closed, positions)):',
        ['test/test_node_startup.py']),
    'h_sim_warm_up_steps_no_workpiece': (
        "hand_sim's warm-up steps no workpiece (the simulator's kernels compiled at the first command)",
        'hand_grasp/nodes/warmup.py',
        '    for type_ in TYPES:\n',
        '    for type_ in TYPES[:0]:\n',
        ['test/test_node_startup.py']),
    'i_signal_while_compiling_ignored': (
        'a node ignores Ctrl-C while it compiles its kernels (it stops only once compiled)',
        'hand_grasp/nodes/common.py',
        "        stop.exit_now = f'[{prog}] stopped while compiling its kernels'\n",
        '        stop.exit_now = None\n',
        ['test/test_node_shutdown.py']),
    'j_teardown_unbounded': (
        "a node's ROS teardown has no bound: Fast DDS's deadlock in destroy_node hangs it until SIGKILL",
        'hand_grasp/nodes/teardown.py',
        '    with bounded_teardown():\n',
        '    with bounded_teardown(1e9):\n',
        ['test/test_node_shutdown.py']),
    # issue 21: the MJCF and the physics check (test/test_physics.py)
    'p21a_mjcf_theta6_axis_wrong': (
        "the MJCF's theta6 hinge turns about n_pi instead of y6",
        'hand_grasp/physics/mjcf.py',
        "('intermediate', 'coupler', 'O6', 'theta6', 'hinge', 'y6'),",
        "('intermediate', 'coupler', 'O6', 'theta6', 'hinge', 'minus_n_pi'),",
        ['test/test_physics.py']),
    'p21b_actuator_gear_10_percent_strong': (
        "the MJCF's actuator pushes 10 % harder than f10",
        'hand_grasp/physics/mjcf.py',
        "'gear': repr(-layout(p).actuator_sign)",
        "'gear': repr(-1.1 * layout(p).actuator_sign)",
        ['test/test_physics.py']),
    'p21c_loop3_closed_by_one_connect': (
        'the rod P3P4 closed on the rocker by one connect (a ball, not a revolute): one dof too many',
        'hand_grasp/physics/mjcf.py',
        "    ('loop3_P4_axis', 'rod_p3p4', 'rocker', 'P4n'),\n",
        '',
        ['test/test_physics.py']),
    'p21d_separation_never_seen': (
        'the ejection run calls a contact separated only past 1 mm (it stops at 0.1 mm)',
        'hand_grasp/physics/check.py',
        'SEPARATION_GAP = 1e-5 ',
        'SEPARATION_GAP = 1e-3 ',
        ['test/test_physics.py']),
}


def plant(name: str, python: str, only: list[str] | None = None) -> tuple[list[str], float, str]:
    _, rel, old, new, tests = BUGS[name]
    tests = only or tests
    path = ROOT / rel
    if subprocess.run(['git', 'diff', '--quiet', '--', rel], cwd=ROOT).returncode != 0:
        raise SystemExit(f'{rel} has uncommitted changes: commit or stash them first')
    original = path.read_text()
    if original.count(old) != 1:
        raise SystemExit(f'{name}: {old!r} occurs {original.count(old)} times in {rel}')
    restore = lambda: path.write_text(original)      # noqa: E731
    atexit.register(restore)
    tests = [t for t in tests if (ROOT / t).exists()]
    t0 = time.monotonic()
    try:
        path.write_text(original.replace(old, new))
        r = subprocess.run([python, '-m', 'pytest', '-q', '-rfE', '-p', 'no:cacheprovider', '--no-header', *tests],
                           cwd=ROOT, capture_output=True, text=True)
    finally:
        restore()
    failed = sorted(set(re.findall(r'^(?:FAILED|ERROR) (\S+)', r.stdout, re.M)))
    return failed, time.monotonic() - t0, r.stdout.strip().splitlines()[-1] if r.stdout.strip() else r.stderr[-500:]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('names', nargs='*', help=f'bugs to plant (default: all): {", ".join(BUGS)}')
    ap.add_argument('--list', action='store_true')
    ap.add_argument('--tests', nargs='+', help='run these tests instead of the bug\'s own')
    args = ap.parse_args()
    if args.list:
        for n, b in BUGS.items():
            print(f'{n}: {b[0]} ({b[1]})')
        return 0
    uncaught = 0
    for name in args.names or BUGS:
        failed, secs, summary = plant(name, sys.executable, args.tests)
        print(f'## {name}: {BUGS[name][0]}  [{summary}; {secs:.0f} s]', flush=True)
        for f in failed:
            print(f'   caught by {f}', flush=True)
        if not failed:
            print('   NOT CAUGHT', flush=True)
            uncaught += 1
    return 1 if uncaught else 0


if __name__ == '__main__':
    sys.exit(main())

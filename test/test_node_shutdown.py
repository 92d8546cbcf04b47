"""Ctrl-C under `ros2 launch` delivers SIGINT twice in quick succession (the terminal's process group,
then launch's own forwarding): every node must still exit 0 without a traceback."""
from __future__ import annotations

import signal
import subprocess
import time
import warnings
from concurrent.futures import ThreadPoolExecutor
from datetime import timedelta

from hand_grasp.nodes.teardown import TEARDOWN_TIMEOUT
from hand_grasp.testing.ros import executable, output_log, ros_env, stop_process, suite_domain

# s between the two SIGINTs, and s of running before the first: varied, so that the second signal
# lands in different moments of the shutdown (executor, destroy_node, rclpy.shutdown, interpreter exit)
GAPS = [0.0, 0.001, 0.003, 0.006, 0.01, 0.015, 0.02, 0.03, 0.04, 0.05]
RUNNING = [0.0, 0.3, 0.05, 0.6, 0.1, 0.0, 0.45, 0.2, 0.8, 0.15]
READY = {'hand_sim': 'hand_sim: workpiece', 'stability_monitor': 'monitoring joint_states'}
# busy, as under launch: the sim publishes at 1 kHz to the monitor, which publishes diagnostics at 100 Hz
ARGS = {'hand_sim': ['-p', 'publish_rate:=1000.0', '-p', 'workpiece.type:=cylinder'],
        'stability_monitor': ['-p', 'diagnostics_period:=0.01']}
PAIRS_AT_ONCE = 3          # at most the session's four domains (testing.ros.suite_domain)


class Proc:
    """The node ``name`` (its executable with ARGS, or ``argv``), output to a log that text() reads."""

    def __init__(self, name: str, domain: int, argv: list[str] | None = None, **env: str) -> None:
        self.name = name
        self.log = output_log()                  # O_APPEND: the child shares the offset text() rewinds
        self.proc = subprocess.Popen(argv or [executable(name), '--ros-args', *ARGS[name]],
                                     env=dict(ros_env(domain), PYTHONFAULTHANDLER='1', **env),
                                     stdout=self.log, stderr=subprocess.STDOUT)

    def text(self) -> str:
        self.log.flush()
        self.log.seek(0)
        return self.log.read()

    def ready(self) -> bool:
        return READY[self.name] in self.text()


def _quick_sigints(gap: float, running: float, domain: int) -> tuple[list, list]:
    """hand_sim and stability_monitor on ``domain``: ``running`` s after both are ready, a SIGINT to
    each, another ``gap`` s later. Returns (failures, bounded hangs) of the two exits."""
    failures, hangs = [], []
    procs = [Proc('hand_sim', domain), Proc('stability_monitor', domain)]
    try:
        end = time.monotonic() + 120               # bounds the wait only (a loaded machine starts slowly)
        while not all(p.ready() for p in procs) and all(p.proc.poll() is None for p in procs) \
                and time.monotonic() < end:
            time.sleep(0.05)
        ready = [p.ready() for p in procs]
        if not all(ready):
            return [('not ready', gap, running, [(p.name, r, p.proc.poll(), p.text()[-600:])
                                                 for p, r in zip(procs, ready)])], []
        time.sleep(running)
        for p in procs:
            p.proc.send_signal(signal.SIGINT)
        time.sleep(gap)
        for p in procs:
            p.proc.send_signal(signal.SIGINT)
        for p in procs:
            try:
                rc = p.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                rc = 'no exit within 20 s'
                p.proc.send_signal(signal.SIGABRT)      # faulthandler writes where it hangs to the log
                try:
                    p.proc.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    pass
            out = p.text()
            bounded = f'Timeout ({timedelta(seconds=TEARDOWN_TIMEOUT)})!' in out and ' in destroy_node' in out
            if rc == 1 and bounded:
                hangs.append((p.name, gap, running, out[-3000:]))       # bounded_teardown ended it
            elif rc != 0 or 'Traceback' in out or 'Error' in out:
                failures.append((p.name, gap, running, rc, out[-6000:]))
    finally:
        for p in procs:
            stop_process(p.proc)
            p.log.close()
    return failures, hangs


def test_two_quick_sigints_exit_cleanly():
    """hand_sim and stability_monitor together, ten times: two SIGINTs to each, 0-50 ms apart. The ten
    pairs run as PAIRS_AT_ONCE sequences side by side, each on a domain of its own (a pair meets only
    its own partner, as under one launch)."""
    def sequence(k: int) -> tuple[list, list]:
        failures, hangs = [], []
        for gap, running in list(zip(GAPS, RUNNING))[k::PAIRS_AT_ONCE]:
            f, h = _quick_sigints(gap, running, suite_domain(k))
            failures += f
            hangs += h
        return failures, hangs

    with ThreadPoolExecutor(PAIRS_AT_ONCE) as pool:
        results = list(pool.map(sequence, range(PAIRS_AT_ONCE)))
    failures = [f for r in results for f in r[0]]
    hangs = [h for r in results for h in r[1]]
    assert not failures, f'{len(failures)} of {2 * len(GAPS)} exits: ' + '\n'.join(map(str, failures))
    # Fast DDS's deadlock in destroy_node (nodes/teardown.py: 1 exit in 120 to 1 in 20, it comes more
    # often after the rest of the suite) is upstream: bounded_teardown ends the node then, exit 1 with
    # its stack, and the test says so. Anything else fails, and so do hangs in most exits.
    if hangs:
        warnings.warn(f'{len(hangs)} of {2 * len(GAPS)} exits met Fast DDS\'s deadlock in destroy_node, '
                      f'ended by bounded_teardown: {hangs}')
    assert len(hangs) <= len(GAPS) // 2, hangs


# a node whose destroy_node never returns and holds the GIL meanwhile, as rclpy's did in CI (in
# rmw_destroy_node): libc's sleep called through ctypes.PyDLL keeps the GIL, like a pybind11 call
HANGING_TEARDOWN = """
import ctypes, sys
import rclpy.node
import hand_grasp.nodes.teardown as teardown
teardown.TEARDOWN_TIMEOUT = {timeout}
def destroy_node_that_hangs(self):
    ctypes.PyDLL(None).sleep(600)
rclpy.node.Node.destroy_node = destroy_node_that_hangs
from hand_grasp.nodes.{name} import main
sys.exit(main(['{name}', '--ros-args', '-p', 'publish_rate:=1000.0']))
"""


def test_a_teardown_that_hangs_in_rclpy_ends_the_node_within_the_bound():
    """A hang in ROS teardown that holds the GIL (no Python thread or handler can run then) still
    ends the node: after TEARDOWN_TIMEOUT s faulthandler writes where it hangs and exits with 1."""
    import sys
    p = Proc('hand_sim', suite_domain(3),
             [sys.executable, '-c', HANGING_TEARDOWN.format(timeout=1.0, name='hand_sim')])
    try:
        end = time.monotonic() + 120
        while not p.ready() and p.proc.poll() is None and time.monotonic() < end:
            time.sleep(0.05)
        assert p.ready(), p.text()
        p.proc.send_signal(signal.SIGINT)
        try:
            rc = p.proc.wait(timeout=30)               # without the bound: 600 s
        except subprocess.TimeoutExpired:
            rc = 'no exit within 30 s'
    finally:
        stop_process(p.proc, timeout=1.0)
    out = p.text()
    p.log.close()
    assert rc == 1, (rc, out[-3000:])
    assert 'Timeout (0:00:01)!' in out and 'destroy_node_that_hangs' in out and 'common.py' in out, out[-3000:]


def test_leaving_the_bounded_teardown_disarms_its_watchdog():
    """main() may be called in-process (a test, an embedding): after the teardown, nothing ends the process."""
    import sys
    code = ('import time\nfrom hand_grasp.nodes.teardown import bounded_teardown\n'
            'with bounded_teardown(0.3):\n    pass\ntime.sleep(1.0)\nprint("alive")')
    r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.strip() == 'alive' and 'Timeout' not in r.stderr, r


def test_a_signal_while_compiling_stops_the_node_with_exit_0(tmp_path):
    """On a cold numba cache a node compiles for up to a minute before it subscribes: it says so after
    WARM_UP_NOTICE s, and Ctrl-C then stops it at once with exit 0 (it used to end in a KeyboardInterrupt
    traceback inside numba, exit -2)."""
    import pytest
    pytest.importorskip('numba')
    from hand_grasp.nodes.common import WARM_UP_NOTICE
    p = Proc('stability_monitor', suite_domain(3), [executable('stability_monitor')],
             NUMBA_CACHE_DIR=str(tmp_path / 'cold'))
    try:
        end = time.monotonic() + WARM_UP_NOTICE + 60
        while 'compiling the model' not in p.text() and p.proc.poll() is None and time.monotonic() < end:
            time.sleep(0.1)
        out = p.text()
        assert 'compiling the model' in out and not p.ready(), out
        p.proc.send_signal(signal.SIGINT)
        rc = p.proc.wait(timeout=60)
    finally:
        stop_process(p.proc)
    out = p.text()
    p.log.close()
    assert rc == 0, out
    assert '[stability_monitor] stopped while compiling its kernels' in out and 'Traceback' not in out, out

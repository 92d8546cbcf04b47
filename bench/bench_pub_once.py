"""How often a command published as `ros2 topic pub --once` does lands in the bag, in the launch's order
(issue 23; figures printed, nothing asserted).

Each trial, on its own ROS domain: bag_recorder (``--topics /actuator_force``, or its defaults with
--defaults) started, its ready line awaited; then hand_sim's stand-in (a new participant subscribing
to actuator_force as hand_sim does: reliable, keep last 100; --real: hand_sim itself with a cylinder)
and, with --monitor, stability_monitor's (reliable, keep last 10); once they are subscribed (or at
once, --at-once: the command typed right after the launch), test/ros_pub_once.py (ros2 topic pub --once,
step by step) with -w N (--wait, default 1: plain --once); then the recorder is stopped and its bag read.

    ./run.sh exec python bench/bench_pub_once.py [--trials 30] [--wait N] [--defaults] [--real] [--at-once]
"""
from __future__ import annotations

import argparse
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
PUB_ONCE = HERE.parent / 'test' / 'ros_pub_once.py'
READY = 'bag_recorder: ready'
SUBSCRIBED = 'stand-in: subscribed'


def stand_in(depth: int) -> None:
    """The subprocess mode: subscribe to actuator_force (reliable, keep last ``depth``), say so, spin."""
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Float64MultiArray
    rclpy.init()
    node = rclpy.create_node('hand_sim_stand_in')
    node.create_subscription(Float64MultiArray, 'actuator_force', lambda m: None,
                             QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE))
    print(SUBSCRIBED, flush=True)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, Exception):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


class Lines:
    """A process's stdout lines, read by a thread."""

    def __init__(self, proc: subprocess.Popen) -> None:
        self.proc, self.lines = proc, []
        self.thread = threading.Thread(target=lambda: self.lines.extend(iter(proc.stdout.readline, '')), daemon=True)
        self.thread.start()

    def wait_for(self, text: str, timeout: float = 60.0) -> bool:
        end = time.monotonic() + timeout
        while not any(text in ln for ln in list(self.lines)):
            if time.monotonic() > end or self.proc.poll() is not None:
                return False
            time.sleep(0.01)
        return True


def popen(cmd: list[str], env: dict, cwd: Path | None = None) -> subprocess.Popen:
    return subprocess.Popen(cmd, env=env, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def trial(a, domain: int, workdir: Path) -> tuple[bool, str]:
    """(in the bag, what the publisher said) of one trial."""
    from hand_grasp.bag.format import open_bag
    from hand_grasp.rosproc import executable, ros_env
    env = ros_env(domain)
    bag = workdir / 'bag'
    recorder = [sys.executable, a.recorder] if a.recorder else [executable('bag_recorder')]
    rec = popen(recorder + ['-o', str(bag)] + ([] if a.defaults else ['--topics', '/actuator_force']), env)
    rec_out = Lines(rec)
    others = []
    try:
        if not rec_out.wait_for(READY):
            raise RuntimeError('no ready line: ' + ''.join(rec_out.lines))
        if a.real:
            others.append(popen([executable('hand_sim'), '--ros-args', '-p', 'workpiece.type:=cylinder'], env))
        else:
            others.append(popen([sys.executable, __file__, '--stand-in', '100'], env))
        if a.monitor:
            others.append(popen([sys.executable, __file__, '--stand-in', '10'], env))
        outs = [Lines(p) for p in others]
        if not a.at_once:
            for o in outs:
                if not o.wait_for('hand_sim: workpiece' if a.real and o is outs[0] else SUBSCRIBED):
                    raise RuntimeError('stand-in not up: ' + ''.join(o.lines))
        pub = subprocess.run([sys.executable, str(PUB_ONCE), '/actuator_force', 'std_msgs/msg/Float64MultiArray',
                              '{data: [2.0]}', '-w', str(a.wait), '--max-wait-time-secs', '30'],
                             env=env, capture_output=True, text=True, timeout=60)
        time.sleep(0.3)
    finally:
        stop(rec)
        for p in others:
            stop(p)
        rec_out.thread.join(5)
    try:
        got = sum(1 for _ in open_bag(bag).messages(['/actuator_force']))
    except Exception as exc:  # noqa: BLE001 - a bag without the topic
        got = 0
        pub_note = f' (bag: {exc})'
    else:
        pub_note = ''
    said = (pub.stdout + pub.stderr).strip().splitlines()
    return got == 1, (said[-1] if said else f'rc {pub.returncode}') + pub_note


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--trials', type=int, default=30)
    ap.add_argument('--wait', type=int, default=1, help='-w of the publisher (1: plain --once)')
    ap.add_argument('--defaults', action='store_true', help="the recorder's default topics, not --topics /actuator_force")
    ap.add_argument('--real', action='store_true', help='hand_sim itself, not its stand-in')
    ap.add_argument('--monitor', action='store_true', help="stability_monitor's stand-in too")
    ap.add_argument('--at-once', action='store_true', help='publish without waiting for the subscribers to be up')
    ap.add_argument('--recorder', metavar='FILE', help='another bag_recorder.py (e.g. an older one), run with python')
    ap.add_argument('--stand-in', type=int, metavar='DEPTH', help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.stand_in:
        stand_in(a.stand_in)
        return 0
    from hand_grasp.rosproc import isolated_domain_id
    domain = isolated_domain_id()
    hits, said = 0, {}
    start = time.monotonic()
    for k in range(a.trials):
        with tempfile.TemporaryDirectory() as d:
            ok, s = trial(a, domain, Path(d))
        hits += ok
        key = ('in the bag: ' if ok else 'MISSED: ') + s
        said[key] = said.get(key, 0) + 1
        print(f'trial {k + 1}/{a.trials}: {"in the bag" if ok else "MISSED"} ({s})', flush=True)
    print(f'{hits} of {a.trials} in the bag (-w {a.wait}{", defaults" if a.defaults else ""}'
          f'{", real hand_sim" if a.real else ""}{", monitor" if a.monitor else ""}{", at once" if a.at_once else ""}),'
          f' {time.monotonic() - start:.0f} s')
    for key, n in sorted(said.items()):
        print(f'  {n} x {key}')
    return 0


if __name__ == '__main__':
    sys.exit(main())

"""bag_recorder (issue 23): without -o its bag is named with a timestamp as rosbag2 names its bags; at its
ready line it is already subscribed to hand_grasp's topics asked for, publisher or not; and a command
published once after that line as the README says, `ros2 topic pub --once -w N` (test/ros_pub_once.py,
step by step: a new participant, the 0.5 s discovery spin, wait for N matched subscriptions, publish,
linger 0.1 s, exit), with N counting the recorder, is in the bag.

Plain `--once` (-w 1) in the launch is not tested with hand_sim beside the recorder: it publishes as soon
as it matched one subscription, hand_sim's or the recorder's, and DDS gives no order between the
discovery of two participants (bench/bench_pub_once.py measures how often it misses: README, "Launch")."""
from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from pathlib import Path

from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from hand_grasp.bag.format import open_bag
from hand_grasp.nodes import bag_recorder
from hand_grasp.testing.ros import Collector, executable, ros_env, stop_process, suite_domain

PUB_ONCE = Path(__file__).resolve().parent / 'ros_pub_once.py'


def pub_once(domain: int, topic: str, msg_type: str, values: str, wait: int = 1,
             max_wait: float = 30.0) -> subprocess.CompletedProcess:
    """`ros2 topic pub --once -w WAIT TOPIC TYPE VALUES --max-wait-time-secs MAX_WAIT`, as ros2cli runs it."""
    return subprocess.run([sys.executable, str(PUB_ONCE), topic, msg_type, values, '-w', str(wait),
                           '--max-wait-time-secs', str(max_wait)], env=ros_env(domain), capture_output=True,
                          text=True, timeout=max_wait + 60)


def test_default_bag_name_is_timestamped_as_rosbag2s():
    t = time.mktime((2026, 12, 21, 18, 5, 9, 0, 0, -1))
    assert bag_recorder.default_output(t) == 'hand_grasp_2026_12_21-18_05_09'
    assert re.fullmatch(r'hand_grasp_\d{4}_\d\d_\d\d-\d\d_\d\d_\d\d', bag_recorder.parse([]).output)
    assert bag_recorder.parse(['-o', 'mine']).output == 'mine'
    assert bag_recorder.default_output(t, '/cell/left_hand') == 'hand_grasp_cell_left_hand_2026_12_21-18_05_09'


def wait_line(proc: subprocess.Popen, lines: list[str], text: str, timeout: float = 60.0):
    """Read ``proc``'s stdout into ``lines`` (a thread, returned) until one contains ``text``; AssertionError
    after ``timeout`` s or when it exits first."""
    import threading
    reader = threading.Thread(target=lambda: lines.extend(iter(proc.stdout.readline, '')), daemon=True)
    reader.start()
    end = time.monotonic() + timeout
    while not any(text in ln for ln in list(lines)):
        if time.monotonic() > end or proc.poll() is not None:
            raise AssertionError(f'no {text!r} from bag_recorder: {"".join(lines)}')
        time.sleep(0.05)
    return reader


def test_subscribed_at_ready_and_a_command_published_once_with_w_2_is_in_the_bag(tmp_path):
    """The launch's order: the recorder, its ready line, then hand_sim (here a stand-in subscription)."""
    domain = suite_domain(2)
    lines: list[str] = []
    reader = None
    rec = subprocess.Popen([executable('bag_recorder'), '--topics', '/actuator_force', '/joint_states'], cwd=tmp_path,
                           env=ros_env(domain), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        reader = wait_line(rec, lines, bag_recorder.READY)
        # hand_sim's stand-in, after the ready line; the graph shows the recorder on both topics with no publisher
        with Collector({'/actuator_force': Float64MultiArray}, domain_id=domain) as c:
            assert c.wait_for_node_subscriptions('bag_recorder', ['/actuator_force', '/joint_states'], 30), ''.join(lines)
            assert c.node.count_publishers('/actuator_force') == 0
            # -w 2 (the simulator and the recorder), as the README says to record the first command
            pub = pub_once(domain, '/actuator_force', 'std_msgs/msg/Float64MultiArray', '{data: [2.0]}', wait=2)
            assert pub.returncode == 0 and '(2 matched)' in pub.stdout, pub.stdout + pub.stderr + ''.join(lines)
            assert c.wait(lambda: c.count('/actuator_force') == 1, 10)
            # a best-effort publisher of a topic subscribed at start (reliable): subscribed again, as it offers
            be = c.node.create_publisher(JointState, '/joint_states',
                                         QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
            assert c.wait_for_subscribers(be, 1, 30), ''.join(lines)
            assert c.wait(lambda: any('/joint_states (sensor_msgs/msg/JointState, best effort)' in ln
                                      for ln in list(lines)), 10), ''.join(lines)
            for k in range(10):
                be.publish(JointState(name=['j'], position=[float(k)]))
                c.spin(0.02)
    finally:
        rec.send_signal(signal.SIGINT)
        rec.wait(timeout=30)
        stop_process(rec)
        if reader is not None:
            reader.join(10)
        text = ''.join(lines)
    assert rec.returncode == 0, text
    bags = list(tmp_path.glob('hand_grasp_*'))
    assert len(bags) == 1 and re.fullmatch(r'hand_grasp_\d{4}_\d\d_\d\d-\d\d_\d\d_\d\d', bags[0].name), text
    from rclpy.serialization import deserialize_message
    bag = open_bag(bags[0])
    got = [deserialize_message(m.data, Float64MultiArray).data.tolist() for m in bag.messages(['/actuator_force'])]
    assert got == [[2.0]], text
    assert 1 <= sum(1 for _ in bag.messages(['/joint_states'])) <= 10, text
    assert ': not recorded (' not in text, text       # the end's report: both recorded


def test_a_topic_subscribed_at_start_without_a_publisher_is_reported_not_recorded(tmp_path):
    """Subscribed at start is not recorded: no publisher ever, so not in the bag and listed at the end; the
    default bag name in a namespace carries it."""
    domain = suite_domain(2)
    rec = subprocess.Popen([executable('bag_recorder'), '--topics', 'actuator_force', '--ros-args', '-r', '__ns:=/left'],
                           cwd=tmp_path, env=ros_env(domain), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines: list[str] = []
    try:
        reader = wait_line(rec, lines, bag_recorder.READY)
        assert 'recording 1 topic(s)' in ''.join(lines)
    finally:
        rec.send_signal(signal.SIGINT)
        rec.wait(timeout=30)
        stop_process(rec)
        reader.join(10)
    text = ''.join(lines)
    assert rec.returncode == 0 and '/left/actuator_force: not recorded (no publisher seen)' in text, text
    # in a namespace the default name carries it: two hands' recorders started in one second keep apart
    bags = list(tmp_path.glob('hand_grasp_*'))
    assert len(bags) == 1 and re.fullmatch(r'hand_grasp_left_\d{4}_\d\d_\d\d-\d\d_\d\d_\d\d', bags[0].name), text
    assert '/left/actuator_force' not in open_bag(bags[0]).topics, text

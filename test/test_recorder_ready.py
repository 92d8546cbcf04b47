"""bag_recorder (issue 23): without -o its bag is named with a timestamp as rosbag2 names its bags, and
once it prints its ready line a command published once, as `ros2 topic pub --once` does (it waits for
its matching subscriptions, publishes, lingers 0.1 s and exits), is in the bag."""
from __future__ import annotations

import re
import signal
import subprocess
import time

from std_msgs.msg import Float64MultiArray

from hand_grasp.bag.format import open_bag
from hand_grasp.nodes import bag_recorder
from hand_grasp.testing.ros import Collector, executable, ros_env, stop_process, suite_domain


def test_default_bag_name_is_timestamped_as_rosbag2s():
    t = time.mktime((2026, 12, 21, 18, 5, 9, 0, 0, -1))
    assert bag_recorder.default_output(t) == 'hand_grasp_2026_12_21-18_05_09'
    assert re.fullmatch(r'hand_grasp_\d{4}_\d\d_\d\d-\d\d_\d\d_\d\d', bag_recorder.parse([]).output)
    assert bag_recorder.parse(['-o', 'mine']).output == 'mine'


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


def test_a_command_published_once_after_the_ready_line_is_in_the_bag(tmp_path):
    domain = suite_domain(2)
    # a stand-in of hand_sim's subscription: `ros2 topic pub --once` alone would wait for it only
    lines: list[str] = []
    reader = None
    with Collector({'/actuator_force': Float64MultiArray}, domain_id=domain) as c:
        rec = subprocess.Popen([executable('bag_recorder'), '--topics', '/actuator_force'], cwd=tmp_path,
                               env=ros_env(domain), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            reader = wait_line(rec, lines, bag_recorder.READY)
            pub = c.publisher(Float64MultiArray, '/actuator_force')
            # -w 2 (the simulator and the recorder), as the README says to record the first command
            assert c.wait_for_subscribers(pub, 2, timeout=30), ''.join(lines)
            pub.publish(Float64MultiArray(data=[2.0]))
            assert c.wait(lambda: c.count('/actuator_force') == 1, 10)
            c.spin(0.1)                                   # --keep-alive 0.1
            c.node.destroy_publisher(pub)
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
    got = [deserialize_message(m.data, Float64MultiArray).data.tolist()
           for m in open_bag(bags[0]).messages(['/actuator_force'])]
    assert got == [[2.0]], text

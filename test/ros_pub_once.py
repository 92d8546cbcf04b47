"""`ros2 topic pub --once` of ros2cli 0.36 (Jazzy), step by step, for tests and bench/bench_pub_once.py
(no ros2 CLI here):

    python ros_pub_once.py TOPIC TYPE VALUES [-w N] [--max-wait-time-secs S] [--keep-alive S] [--spin-time S]

as ros2topic/verb/pub.py with ros2cli/node/direct.py does, without the daemon: rclpy.init; a new node
``_ros2cli_<pid>`` (a new DDS participant, no parameter services); spin it --spin-time s (0.5, DirectNode's
wait for discovery); create the publisher (the 'default' QoS preset: reliable, volatile, keep last 10);
while its matched subscriptions are fewer than N (-w, default 1 as with --once), sleep 0.1 s (exit 1
after --max-wait-time-secs); publish once; sleep --keep-alive s (0.1); destroy the node and exit 0.
"""
from __future__ import annotations

import argparse
import os
import sys
import time

DEFAULT_WAIT_TIME = 0.1     # ros2topic.verb.pub.DEFAULT_WAIT_TIME
DEFAULT_SPIN_TIME = 0.5     # ros2cli.node.direct.DEFAULT_TIMEOUT


def parse(argv: list[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog='ros_pub_once', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('topic_name')
    ap.add_argument('message_type', help='e.g. std_msgs/msg/Float64MultiArray')
    ap.add_argument('values', nargs='?', default='{}', help='YAML dictionary of the fields')
    ap.add_argument('-w', '--wait-matching-subscriptions', type=int, default=1)
    ap.add_argument('--max-wait-time-secs', type=float, default=None)
    ap.add_argument('--keep-alive', type=float, default=0.1)
    ap.add_argument('--spin-time', type=float, default=DEFAULT_SPIN_TIME)
    return ap.parse_args(argv)


def set_fields(msg, values: dict) -> None:
    """rosidl_runtime_py.set_message_fields for what the tests publish: fields by name, nested dicts."""
    for name, v in values.items():
        if isinstance(v, dict):
            set_fields(getattr(msg, name), v)
        else:
            setattr(msg, name, v)


def main(argv: list[str] | None = None) -> int:
    a = parse(sys.argv[1:] if argv is None else argv)
    import rclpy
    import yaml
    from rclpy.qos import QoSPresetProfiles

    from hand_grasp.bag.msgtypes import message_class as get_message     # rosidl_runtime_py is not installed here

    rclpy.init()
    node = rclpy.create_node(f'_ros2cli_{os.getpid()}', start_parameter_services=False)
    try:
        done = []
        timer = node.create_timer(a.spin_time, lambda: done.append(True))
        while not done:
            rclpy.spin_once(node)
        node.destroy_timer(timer)

        msg_type = get_message(a.message_type)
        pub = node.create_publisher(msg_type, a.topic_name, QoSPresetProfiles.get_from_short_key('default'))
        waited = 0.0
        while pub.get_subscription_count() < a.wait_matching_subscriptions:
            if a.max_wait_time_secs is not None and a.max_wait_time_secs <= waited:
                print(f'Timed out waiting for subscribers: Expected {a.wait_matching_subscriptions} subcribers '
                      f'but only got {pub.get_subscription_count()} subscribers', file=sys.stderr)
                return 1
            time.sleep(DEFAULT_WAIT_TIME)
            waited += DEFAULT_WAIT_TIME
        msg = msg_type()
        set_fields(msg, yaml.safe_load(a.values) or {})
        print(f'publisher: beginning loop ({pub.get_subscription_count()} matched)', flush=True)
        pub.publish(msg)
        time.sleep(a.keep_alive)
        return 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())

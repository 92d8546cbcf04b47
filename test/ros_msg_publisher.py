"""Subprocess of test_ros_messages.py: publishes one instance of every hand_grasp_msgs type, repeatedly."""
from __future__ import annotations

import sys
import time

import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

sys.path.insert(0, __file__.rsplit('/', 1)[0])
from ros_msg_samples import SAMPLES  # noqa: E402


def main() -> None:
    rclpy.init()
    node = rclpy.create_node('hand_grasp_msg_publisher')
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
    pubs = [(node.create_publisher(type(m), f'sample_{type(m).__name__}', qos), m) for m in SAMPLES]
    deadline = time.monotonic() + float(sys.argv[1] if len(sys.argv) > 1 else 20)
    try:
        while time.monotonic() < deadline:
            for pub, msg in pubs:
                pub.publish(msg)
            time.sleep(0.05)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()

"""Subprocess of test_bags.py: publish joint_states and contact_forces at a rate, print what was sent.

    python ros_load_publisher.py RATE_HZ SECONDS [MIN_SUBSCRIBERS] [--ros-args ...]

Waits for MIN_SUBSCRIBERS (default 1) on both topics, publishes, waits until every matched
subscription has acknowledged every message (reliable: they are in its queue), then prints
'sent <joint_states> <contact_forces> <monotonic start> <monotonic end>'; keeps running (idle) until
killed if the environment variable HOLD is set, else until its subscribers have gone (at most 10 s).
The topic names are relative (--ros-args -r __ns:=/x).
"""
from __future__ import annotations

import os
import sys
import time

import rclpy
import rclpy.utilities
from rclpy.duration import Duration
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from hand_grasp_msgs.msg import ContactForces, FingerContact


def main() -> None:
    argv = rclpy.utilities.remove_ros_args(sys.argv)
    rate, seconds = float(argv[1]), float(argv[2])
    need = int(argv[3]) if len(argv) > 3 else 1
    rclpy.init()
    node = rclpy.create_node('load_publisher')
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    pj = node.create_publisher(JointState, 'joint_states', qos)
    pc = node.create_publisher(ContactForces, 'contact_forces', qos)
    deadline = time.monotonic() + 60.0
    while pj.get_subscription_count() < need or pc.get_subscription_count() < need:
        if time.monotonic() > deadline:
            sys.exit('load_publisher: no subscriber after 60 s')
        rclpy.spin_once(node, timeout_sec=0.05)
    # no settling time: the recorder subscribes once it has discovered these publishers, so its readers
    # have matched them before they match its readers; a reader that matches later (a second publisher
    # on the topic) gets what it missed resent from the history (reliable, depth 1000)
    js = JointState(name=[f'finger_{i}_theta{j}' for i in (1, 2, 3) for j in (1, 2, 6, 7)],
                    position=[0.1] * 12, velocity=[0.0] * 12, effort=[0.0] * 12)
    cf = ContactForces(actuator_force=[1.0] * 3, finger_status=[0] * 3,
                       contacts=[FingerContact(finger=i, contact=k) for i in (1, 2, 3) for k in (1, 2, 3, 4)])
    nj = nc = 0
    t0 = time.monotonic()
    period = 1.0 / rate
    while time.monotonic() - t0 < seconds:
        js.position[0] = float(nj)
        pj.publish(js)
        nj += 1
        if nj % 2 == 0:
            pc.publish(cf)
            nc += 1
        wait = t0 + nj * period - time.monotonic()
        if wait > 0:
            time.sleep(wait)
    t1 = time.monotonic()
    if need:
        for p in (pj, pc):
            p.wait_for_all_acked(Duration(seconds=60))
    print(f'sent {nj} {nc} {t0} {t1}', flush=True)
    # until killed with HOLD, else until the subscribers have gone (the recorder stopped), at most 10 s
    end = time.monotonic() + 10.0
    while os.environ.get('HOLD') or (time.monotonic() < end and
                                     (pj.get_subscription_count() or pc.get_subscription_count())):
        time.sleep(0.05)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == '__main__':
    main()

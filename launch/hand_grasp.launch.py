"""hand_sim and stability_monitor (and bag_recorder with record:=true) for a full ROS 2 Jazzy install.

    ros2 launch hand_grasp hand_grasp.launch.py [params_file:=FILE] [workpiece:=cylinder]
        [namespace:=left_hand] [joint_prefix:=left_] [record:=true] [bag:=DIR] [autostart:=false]

Both nodes read the same parameter file (default: the package's config/hand.yaml, the paper's Table)
and joint_prefix; in a namespace their topics are the namespace's (/left_hand/joint_states, ...) and
their /diagnostics statuses and hardware_id carry it ('left_hand/hand_grasp: grasp stability').
Both are managed nodes: autostart:=false starts them unconfigured, for a lifecycle manager (README, "Lifecycle").
"""
from __future__ import annotations

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = 'hand_grasp'
WORKPIECES = ('none', 'sphere', 'cylinder', 'box')


def arguments() -> list[DeclareLaunchArgument]:
    config = os.path.join(get_package_share_directory(PACKAGE), 'config', 'hand.yaml')
    return [
        DeclareLaunchArgument('params_file', default_value=config,
                              description='ROS 2 parameter file of both nodes (finger.*, hand.*, node parameters)'),
        DeclareLaunchArgument('workpiece', default_value='',
                              description="hand_sim's workpiece.type: none, sphere, cylinder, box "
                                          "('': as in params_file, else none)"),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of the nodes and their topics, e.g. left_hand '
                                          '(/diagnostics stays global)'),
        DeclareLaunchArgument('joint_prefix', default_value='',
                              description='prefix of the joint names on joint_states, e.g. left_'),
        DeclareLaunchArgument('record', default_value='false', description='true: bag_recorder records too'),
        DeclareLaunchArgument('bag', default_value='hand_grasp_bag',
                              description='bag directory of bag_recorder (record:=true); must not exist'),
        DeclareLaunchArgument('autostart', default_value='true',
                              description='true: both nodes configure and activate themselves; false: they start '
                                          'unconfigured, for a lifecycle manager (nav2 lifecycle_manager, ros2 lifecycle)'),
    ]


def nodes(context) -> list[Node]:
    """The nodes, from the evaluated arguments."""
    arg = {name: LaunchConfiguration(name).perform(context)
           for name in ('params_file', 'workpiece', 'namespace', 'joint_prefix', 'record', 'bag', 'autostart')}
    if arg['workpiece'] not in ('',) + WORKPIECES:
        raise RuntimeError(f"workpiece:={arg['workpiece']}: must be one of {', '.join(WORKPIECES)}")
    ns = arg['namespace'].strip('/')
    if arg['autostart'].lower() not in ('true', 'false'):
        raise RuntimeError(f"autostart:={arg['autostart']}: must be true or false")
    shared = [arg['params_file'], {'joint_prefix': arg['joint_prefix'], 'autostart': arg['autostart'].lower() == 'true'}]
    sim = dict(shared[1], **({'workpiece.type': arg['workpiece']} if arg['workpiece'] else {}))
    out = [Node(package=PACKAGE, executable='hand_sim', namespace=ns, parameters=[shared[0], sim], output='screen'),
           Node(package=PACKAGE, executable='stability_monitor', namespace=ns, parameters=shared, output='screen')]
    if arg['record'].lower() in ('true', '1', 'yes'):
        out.append(Node(package=PACKAGE, executable='bag_recorder', namespace=ns, arguments=['-o', arg['bag']],
                        output='screen'))
    return out


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription(arguments() + [OpaqueFunction(function=nodes)])

"""hand_sim and stability_monitor (and bag_recorder with record:=true) for a full ROS 2 Jazzy install.

    ros2 launch hand_grasp hand_grasp.launch.py [params_file:=FILE] [workpiece:=cylinder]
        [namespace:=left_hand] [joint_prefix:=left_] [frame_id:=FRAME] [record:=true] [bag:=DIR]
        [autostart:=false]

Both nodes read the same parameter file (default: the package's config/hand.yaml, the paper's Table)
and joint_prefix; in a namespace their topics are the namespace's (/left_hand/joint_states, ...) and
their /diagnostics statuses and hardware_id carry it ('left_hand/hand_grasp: grasp stability'). Their
frame_id is '<joint_prefix>hand' unless frame_id:= says otherwise.
Where robot_state_publisher is installed, it runs in the same namespace with the hand's URDF generated
from params_file and joint_prefix (hand_grasp.description), so TF has every link of the hand under
<joint_prefix>hand; otherwise the launch says so and goes on without it.

With record:=true bag_recorder starts first, and the nodes only once it said it is ready (its READY
line), so that what they publish from then on is in the bag; it is required: its exit ends the launch.
A node that exits with an error (e.g. a bad params_file: exit 2) ends the launch with that reason and
a non-zero status of `ros2 launch`.
Both are managed nodes: autostart:=false starts them unconfigured, for a lifecycle manager (README, "Lifecycle").
"""
from __future__ import annotations

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, LogInfo, OpaqueFunction, RegisterEventHandler, Shutdown
from launch.event_handlers import OnProcessExit, OnProcessIO
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = 'hand_grasp'
WORKPIECES = ('none', 'sphere', 'cylinder', 'box')
READY = b'bag_recorder: ready'          # hand_grasp.nodes.bag_recorder.READY, on its stdout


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
        DeclareLaunchArgument('frame_id', default_value='',
                              description="frame of the contacts and markers of both nodes ('': <joint_prefix>hand)"),
        DeclareLaunchArgument('record', default_value='false', description='true: bag_recorder records too'),
        DeclareLaunchArgument('bag', default_value='',
                              description="bag directory of bag_recorder (record:=true); must not exist "
                                          "('': hand_grasp_YYYY_MM_DD-hh_mm_ss, as rosbag2 names its bags; "
                                          "in a namespace hand_grasp_<namespace>_YYYY_...)"),
        DeclareLaunchArgument('autostart', default_value='true',
                              description='true: both nodes configure and activate themselves; false: they start '
                                          'unconfigured, for a lifecycle manager (nav2 lifecycle_manager, ros2 lifecycle)'),
    ]


class ExitError(RuntimeError):
    """A launched process exited with an error: raised from its exit handler, launch logs it, shuts
    everything down with it as the reason and `ros2 launch` returns 1 (a Shutdown action alone gives 0)."""


def exit_actions(name: str, returncode: int | None, required: bool, shutting_down: bool) -> list:
    """What the launch does when process ``name`` exits: nothing while it shuts down anyway (Ctrl-C);
    an ExitError on a non-zero status; a Shutdown with the reason when a required process ends."""
    if shutting_down:
        return []
    if returncode:
        raise ExitError(f'{name} exited with status {returncode} (its output above says why): stopping the launch')
    if required:
        return [Shutdown(reason=f'{name} (a required process) exited: stopping the launch')]
    return []


def on_exit_of(name: str, required: bool = False):
    def handler(event, context) -> list:
        return exit_actions(name, event.returncode, required, context.is_shutdown)
    return handler


def when_ready(actions: list):
    """An on_stdout handler that returns ``actions`` once, on the recorder's READY line."""
    started = []

    def handler(event) -> list | None:
        if started or READY not in event.text:
            return None
        started.append(True)
        return actions
    return handler


def nodes(context) -> list:
    """The nodes and their exit handlers, from the evaluated arguments."""
    arg = {name: LaunchConfiguration(name).perform(context)
           for name in ('params_file', 'workpiece', 'namespace', 'joint_prefix', 'frame_id', 'record', 'bag',
                         'autostart')}
    if arg['workpiece'] not in ('',) + WORKPIECES:
        raise RuntimeError(f"workpiece:={arg['workpiece']}: must be one of {', '.join(WORKPIECES)}")
    ns = arg['namespace'].strip('/')
    if arg['autostart'].lower() not in ('true', 'false'):
        raise RuntimeError(f"autostart:={arg['autostart']}: must be true or false")
    common = {'joint_prefix': arg['joint_prefix'], 'autostart': arg['autostart'].lower() == 'true', **({'frame_id': arg['frame_id']} if arg['frame_id'] else {})}
    sim = dict(common, **({'workpiece.type': arg['workpiece']} if arg['workpiece'] else {}))
    hand = [Node(package=PACKAGE, executable='hand_sim', namespace=ns, parameters=[arg['params_file'], sim],
                 output='screen'),
            Node(package=PACKAGE, executable='stability_monitor', namespace=ns,
                 parameters=[arg['params_file'], common], output='screen')]
    exits = [RegisterEventHandler(OnProcessExit(target_action=n, on_exit=on_exit_of(e)))
             for n, e in zip(hand, ('hand_sim', 'stability_monitor'))]
    rsp = robot_state_publisher(arg['params_file'], arg['joint_prefix'], ns)
    if arg['record'].lower() not in ('true', '1', 'yes'):
        return hand + exits + rsp
    rec = Node(package=PACKAGE, executable='bag_recorder', namespace=ns,
               arguments=['-o', arg['bag']] if arg['bag'] else [], output='screen')
    return [*exits, RegisterEventHandler(OnProcessExit(target_action=rec, on_exit=on_exit_of('bag_recorder', True))),
            RegisterEventHandler(OnProcessIO(target_action=rec, on_stdout=when_ready(hand + rsp))), rec]


def robot_state_publisher(params_file: str, prefix: str, ns: str) -> list:
    """robot_state_publisher with the hand's URDF (TF of every link from hand_sim's joint_states), or a
    message when the package is not installed."""
    from ament_index_python.packages import PackageNotFoundError
    try:
        get_package_share_directory('robot_state_publisher')
    except PackageNotFoundError:
        return [LogInfo(msg='robot_state_publisher is not installed: no TF of the hand '
                            '(apt install ros-jazzy-robot-state-publisher)')]
    from hand_grasp.description.urdf import urdf_from_file
    return [Node(package='robot_state_publisher', executable='robot_state_publisher', namespace=ns,
                 parameters=[{'robot_description': urdf_from_file(params_file, prefix)}], output='screen')]


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription(arguments() + [OpaqueFunction(function=nodes)])

"""launch/hand_grasp.launch.py: installed where `ros2 launch hand_grasp hand_grasp.launch.py` finds it,
declares the arguments the README lists, and, where launch and launch_ros are importable (a full ROS 2
install; not on the package index here), starts hand_sim and stability_monitor in a namespace and stops
them on Ctrl-C with every process exiting cleanly."""
from __future__ import annotations

import ast
import importlib.util
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ARGUMENTS = ['params_file', 'workpiece', 'namespace', 'joint_prefix', 'record', 'bag', 'autostart']
HAVE_LAUNCH = all(importlib.util.find_spec(m) is not None for m in ('launch', 'launch_ros'))

# what `ros2 launch FILE ARG:=VALUE ...` does (ros2launch), without ros2cli
RUNNER = '''
import sys
from launch import LaunchDescription, LaunchService
from launch.actions import IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource
ls = LaunchService(argv=sys.argv[2:])
ls.include_launch_description(IncludeLaunchDescription(PythonLaunchDescriptionSource(sys.argv[1]),
    launch_arguments=[a.split(':=', 1) for a in sys.argv[2:]]))
sys.exit(ls.run())
'''


def installed() -> Path:
    from ament_index_python.packages import get_package_share_directory
    return Path(get_package_share_directory('hand_grasp')) / 'launch' / 'hand_grasp.launch.py'


def test_launch_file_is_installed_and_declares_its_arguments():
    path = installed()
    assert path.is_file() and path.read_text() == (ROOT / 'launch' / 'hand_grasp.launch.py').read_text()
    tree = ast.parse(path.read_text())
    declared = [n.args[0].value for n in ast.walk(tree) if isinstance(n, ast.Call) and
                getattr(n.func, 'id', None) == 'DeclareLaunchArgument']
    assert declared == ARGUMENTS
    assert any(isinstance(n, ast.FunctionDef) and n.name == 'generate_launch_description' for n in tree.body)
    readme = (ROOT / 'README.md').read_text()
    assert 'ros2 launch hand_grasp hand_grasp.launch.py' in readme and all(f'`{a}' in readme for a in ARGUMENTS)


@pytest.mark.skipif(not HAVE_LAUNCH, reason='launch and launch_ros are not importable (a full ROS 2 install has '
                                            'them; they are not on the package index here)')
def test_launch_starts_both_nodes_in_a_namespace_and_ctrl_c_stops_them_cleanly(tmp_path):
    from diagnostic_msgs.msg import DiagnosticArray

    from hand_grasp.testing.ros import Collector, ros_env, suite_domain
    from hand_grasp_msgs.msg import GraspStability
    domain = suite_domain(3)
    for attempt in range(3):           # Ctrl-C three times, at different moments after start-up
        log = (tmp_path / f'launch{attempt}.log').open('a+')   # append: the child shares the offset we rewind
        proc = subprocess.Popen([sys.executable, '-c', RUNNER, str(installed()), 'namespace:=test_hand',
                                 'workpiece:=cylinder', 'joint_prefix:=test_'], env=ros_env(domain),
                                stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            with Collector({'/test_hand/grasp_stability': GraspStability, '/diagnostics': DiagnosticArray},
                           domain_id=domain) as c:
                assert c.wait(lambda: c.count('/test_hand/grasp_stability') > 3, 60), log.name
                want = {'test_hand/hand_grasp: hand_sim command', 'test_hand/hand_grasp: grasp stability'}

                def names() -> set[str]:
                    return {s.name for a in c.messages['/diagnostics'] for s in a.status}
                assert c.wait(lambda: want <= names(), 15), names()
            time.sleep(0.2 * attempt)
            # Ctrl-C in a terminal: SIGINT to the whole process group (launch then forwards its own)
            os.killpg(proc.pid, signal.SIGINT)
            rc = proc.wait(timeout=30)
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
        log.seek(0)
        out = log.read()
        assert rc == 0, out
        assert 'process has died' not in out and 'Traceback' not in out, out
        assert out.count('process has finished cleanly') == 2, out

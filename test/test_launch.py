"""launch/hand_grasp.launch.py: installed where `ros2 launch hand_grasp hand_grasp.launch.py` finds it,
declares the arguments the README lists, and, where launch and launch_ros are importable (a full ROS 2
install; not on the package index here), starts hand_sim and stability_monitor in a namespace and stops
them on Ctrl-C with every process exiting cleanly, and exits non-zero with the reason when a node fails.
Everywhere, the file is also run against stand-ins of launch's classes (the entities it returns and its
event handlers' decisions: the recorder first, the nodes on its ready line, exits ending the launch)."""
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
ARGUMENTS = ['params_file', 'workpiece', 'namespace', 'joint_prefix', 'frame_id', 'record', 'bag', 'autostart']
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


def test_launch_starts_robot_state_publisher_with_the_generated_urdf_when_installed():
    """The robot_state_publisher block: the URDF of params_file with joint_prefix, in the namespace, and a
    message instead where the package is missing (what it passes is tested in test_description.py)."""
    tree = ast.parse((ROOT / 'launch' / 'hand_grasp.launch.py').read_text())
    fn = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == 'robot_state_publisher')
    src = ast.unparse(fn)
    assert "get_package_share_directory('robot_state_publisher')" in src and 'except PackageNotFoundError' in src
    assert "LogInfo(msg='robot_state_publisher is not installed" in src
    assert "'robot_description': urdf_from_file(params_file, prefix)" in src and 'namespace=ns' in src
    nodes = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == 'nodes')
    assert "robot_state_publisher(arg['params_file'], arg['joint_prefix'], ns)" in ast.unparse(nodes)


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


class _Entity:
    """Stand-in of a launch entity: keeps its arguments."""

    def __init__(self, *args, **kwargs) -> None:
        self.args, self.kwargs = args, kwargs
        self.__dict__.update(kwargs)          # an event's fields (text, returncode)


class _Config(_Entity):
    def perform(self, context: dict) -> str:
        return context[self.args[0]]


@pytest.fixture()
def launch_file(monkeypatch):
    """The launch file's module, run against stand-ins of launch / launch_ros (none is installed here)."""
    import runpy
    import types
    names = {'launch': ['LaunchDescription'], 'launch.actions': ['DeclareLaunchArgument', 'LogInfo', 'OpaqueFunction',
                                                                 'RegisterEventHandler', 'Shutdown'],
             'launch.event_handlers': ['OnProcessExit', 'OnProcessIO'], 'launch.substitutions': [],
             'launch_ros': [], 'launch_ros.actions': ['Node']}
    for mod, classes in names.items():
        m = types.ModuleType(mod)
        for c in classes:
            setattr(m, c, type(c, (_Entity,), {}))
        monkeypatch.setitem(sys.modules, mod, m)
    sys.modules['launch.substitutions'].LaunchConfiguration = _Config
    return types.SimpleNamespace(**runpy.run_path(str(ROOT / 'launch' / 'hand_grasp.launch.py')))


def evaluated(launch_file, **given) -> list:
    ld = launch_file.generate_launch_description()
    defaults = {a.args[0]: a.kwargs['default_value'] for a in ld.args[0][:-1]}
    return ld.args[0][-1].kwargs['function']({**defaults, **given})


def kind(e) -> str:
    return type(e).__name__


def test_launch_record_starts_the_recorder_first_and_the_nodes_on_its_ready_line(launch_file):
    from hand_grasp.nodes.bag_recorder import READY
    assert launch_file.READY == READY.encode()
    out = evaluated(launch_file, record='true', joint_prefix='left_')
    started = [e for e in out if kind(e) == 'Node']
    assert [e.kwargs['executable'] for e in started] == ['bag_recorder'] and started[0].kwargs['arguments'] == []
    io = [e.args[0] for e in out if kind(e) == 'RegisterEventHandler' and kind(e.args[0]) == 'OnProcessIO']
    assert len(io) == 1 and io[0].kwargs['target_action'] is started[0]
    on_stdout = io[0].kwargs['on_stdout']
    assert on_stdout(_Entity(text=b'[INFO] recording /joint_states')) is None
    after = on_stdout(_Entity(text=READY.encode() + b': recording 0 topic(s) to x\n'))
    nodes = [n for n in after if kind(n) == 'Node']
    assert [n.kwargs['executable'] for n in nodes] == ['hand_sim', 'stability_monitor']
    # robot_state_publisher is not installed here: the launch says so (with the nodes, after the ready line)
    assert [kind(n) for n in after if kind(n) != 'Node'] == ['LogInfo']
    assert on_stdout(_Entity(text=READY.encode())) is None                 # once
    for n in nodes:                     # frame_id left to the nodes' default, <joint_prefix>hand
        assert n.kwargs['parameters'][1]['joint_prefix'] == 'left_' and 'frame_id' not in n.kwargs['parameters'][1]
    named = evaluated(launch_file, record='true', bag='my_bag', frame_id='cell_hand')
    assert [e.kwargs['arguments'] for e in named if kind(e) == 'Node'] == [['-o', 'my_bag']]
    without = evaluated(launch_file, frame_id='cell_hand')
    assert [e.kwargs['executable'] for e in without if kind(e) == 'Node'] == ['hand_sim', 'stability_monitor']
    assert all(e.kwargs['parameters'][1]['frame_id'] == 'cell_hand' for e in without if kind(e) == 'Node')


def test_launch_ends_with_an_error_when_a_node_fails_and_when_the_recorder_exits(launch_file):
    out = evaluated(launch_file, record='true', bag='exists')
    handlers = {}
    for e in out:
        if kind(e) == 'RegisterEventHandler' and kind(e.args[0]) == 'OnProcessExit':
            h = e.args[0].kwargs
            handlers[h['target_action'].kwargs['executable']] = h['on_exit']
    assert sorted(handlers) == ['bag_recorder', 'hand_sim', 'stability_monitor']
    running, stopping = _Entity(), _Entity()
    running.is_shutdown, stopping.is_shutdown = False, True
    for name, on_exit in handlers.items():
        with pytest.raises(launch_file.ExitError, match=f'{name} exited with status 2'):
            on_exit(_Entity(returncode=2), running)          # e.g. 'output directory exists', a bad params_file
        assert on_exit(_Entity(returncode=1), stopping) == []  # Ctrl-C: the launch is ending anyway
    assert handlers['hand_sim'](_Entity(returncode=0), running) == []
    shutdown = handlers['bag_recorder'](_Entity(returncode=0), running)
    assert [kind(a) for a in shutdown] == ['Shutdown'] and 'bag_recorder' in shutdown[0].kwargs['reason']


@pytest.mark.skipif(not HAVE_LAUNCH, reason='launch and launch_ros are not importable (a full ROS 2 install has '
                                            'them; they are not on the package index here)')
def test_launch_exits_non_zero_with_the_reason_when_its_nodes_fail(tmp_path):
    from hand_grasp.testing.ros import ros_env, suite_domain
    bad = tmp_path / 'bad.yaml'
    bad.write_text('/**:\n  ros__parameters:\n    warn_margn: 0.1\n')
    r = subprocess.run([sys.executable, '-c', RUNNER, str(installed()), f'params_file:={bad}'],
                       env=ros_env(suite_domain(3)), capture_output=True, text=True, timeout=120)
    assert r.returncode != 0, r.stdout + r.stderr
    assert 'exited with status 2' in r.stdout + r.stderr and 'did you mean warn_margin' in r.stdout + r.stderr

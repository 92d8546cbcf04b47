"""package.xml declares what the code imports, with the rosdep keys that exist (a full-ROS user
installs dependencies from it with rosdep)."""
from __future__ import annotations

import ast
import functools
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# Python modules that are not ROS packages -> their rosdep key (rosdistro rosdep/python.yaml)
PYTHON_KEYS = {
    'numpy': 'python3-numpy', 'numba': 'python3-numba', 'yaml': 'python3-yaml',
    'matplotlib': 'python3-matplotlib', 'pytest': 'python3-pytest', 'catkin_pkg': 'python3-catkin-pkg',
    'rosbags': 'python3-rosbags-pip',          # a pip rule: no apt package
    'mcap_ros2': 'mcap-ros2-support',          # a pip rule
    'mcap': 'mcap-ros2-support',               # no key of its own: mcap-ros2-support depends on it
    'dask': 'python3-dask', 'distributed': 'python3-distributed', 'scipy': 'python3-scipy',
    'tqdm': 'python3-tqdm',
    'hypothesis': 'python3-hypothesis',
    'mujoco': 'python3-mujoco-pip',            # a pip rule
    'yourdfpy': 'python3-yourdfpy-pip',        # a pip rule (the robot description's tests)
}
# declared although nothing imports them yet, and why
PLANNED: dict[str, str] = {}
# ROS packages imported only where they are installed (not on the package index here), and where
OPTIONAL_ROS = {'control_msgs': "hand_sim's GripperCommand server (nodes/grasp_action.py), issue 20"}


@functools.lru_cache(maxsize=None)
def imported(folder: Path) -> dict[str, set[str]]:
    """Top-level modules imported anywhere under ``folder`` (in functions too) -> the files importing them,
    without the standard library, hand_grasp itself and the folder's own modules. Parsed once per folder
    (two tests read hand_grasp/'s: 3-7 s each); the callers only read the result."""
    own = {p.stem for p in folder.glob('*.py')}
    out: dict[str, set[str]] = {}
    for f in sorted(folder.rglob('*.py')):
        for node in ast.walk(ast.parse(f.read_text(), str(f))):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module else []
            for n in names:
                top = n.split('.')[0]
                if top not in sys.stdlib_module_names and top != 'hand_grasp' and top not in own:
                    out.setdefault(top, set()).add(str(f.relative_to(ROOT)))
    return out


@pytest.fixture(scope='module')
def package():
    from catkin_pkg.package import parse_package       # as colcon and rosdep read it
    return parse_package(str(ROOT / 'package.xml'))


@pytest.fixture(scope='module')
def ros_packages() -> set[str]:
    from ament_index_python.packages import get_packages_with_prefixes
    return set(get_packages_with_prefixes())


def key(module: str, ros_packages: set[str]) -> str:
    if module in ros_packages or module in OPTIONAL_ROS:
        return module
    assert module in PYTHON_KEYS, f'{module}: neither a ROS package nor in PYTHON_KEYS (add its rosdep key)'
    return PYTHON_KEYS[module]


def test_every_module_the_package_imports_is_an_exec_depend(package, ros_packages):
    run = {d.name for d in package.exec_depends}
    missing = {m: sorted(files) for m, files in imported(ROOT / 'hand_grasp').items()
               if key(m, ros_packages) not in run}
    assert not missing, f'imported but not declared as exec_depend: {missing}'


def test_every_module_the_tests_import_is_declared(package, ros_packages):
    declared = {d.name for d in package.exec_depends} | {d.name for d in package.test_depends}
    missing = {m: sorted(files) for m, files in imported(ROOT / 'test').items()
               if key(m, ros_packages) not in declared}
    assert not missing, f'imported by the tests but not declared: {missing}'


def test_every_exec_depend_is_imported_or_planned(package, ros_packages):
    used = {key(m, ros_packages) for m in imported(ROOT / 'hand_grasp')}
    unused = {d.name for d in package.exec_depends} - used - set(PLANNED)
    assert not unused, f'declared but imported nowhere in hand_grasp/: {sorted(unused)}'


def test_the_pip_only_keys_are_listed_for_a_ros_workspace_with_the_pinned_versions():
    def pins(path: Path) -> dict[str, str]:
        out = {}
        for line in path.read_text().splitlines():
            line = line.split('#')[0].strip()
            if '==' in line:
                name, version = line.split('==')
                out[name.strip().lower()] = version.strip()
        return out
    ws, venv = pins(ROOT / 'requirements-pip.txt'), pins(ROOT / 'requirements.txt')
    assert set(ws) == {'rosbags', 'mcap', 'mcap-ros2-support', 'mujoco'}
    assert all(venv[name] == version for name, version in ws.items()), (ws, venv)

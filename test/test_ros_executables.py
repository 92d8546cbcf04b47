"""Every declared executable resolves exactly as `ros2 run hand_grasp EXE` does, and runs with --help."""
from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def declared_executables() -> list[str]:
    text = (ROOT / 'setup.py').read_text()
    block = re.search(r'CONSOLE_SCRIPTS = \[(.*?)\]', text, re.S).group(1)
    return re.findall(r"'(\w+) = ", block)


def test_some_executables_are_declared():
    assert {'stability_map', 'design_sweep'} <= set(declared_executables())


@pytest.mark.parametrize('exe', declared_executables())
def test_ros2_run_resolution_and_help(exe):
    from ament_index_python.packages import get_package_prefix
    prefix = Path(get_package_prefix('hand_grasp'))
    path = prefix / 'lib' / 'hand_grasp' / exe          # what `ros2 run hand_grasp EXE` executes
    assert path.is_file(), f'{path} missing: run ./run.sh setup'
    assert os.access(path, os.X_OK)
    r = subprocess.run([str(path), '--help'], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert 'usage:' in r.stdout and exe in r.stdout


def test_config_installed_to_share():
    from ament_index_python.packages import get_package_share_directory
    share = Path(get_package_share_directory('hand_grasp'))
    assert (share / 'config' / 'hand.yaml').is_file()
    assert (share / 'package.xml').is_file()

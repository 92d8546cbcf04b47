"""`colcon test` runs this package's pytest suite (here restricted to one file to stay quick)."""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.skipif(os.environ.get('HAND_GRASP_IN_COLCON_TEST') == '1', reason='already inside colcon test')
def test_colcon_test_runs_pytest(tmp_path):
    if shutil.which('colcon') is None:
        pytest.skip('colcon not on PATH (run through ./run.sh)')
    env = dict(os.environ, HAND_GRASP_IN_COLCON_TEST='1')
    r = subprocess.run(['colcon', '--log-base', str(tmp_path / 'log'), 'test', '--base-paths', '.', 'msg_defs',
                        '--packages-select', 'hand_grasp', '--build-base', 'build', '--install-base', 'install',
                        '--test-result-base', str(tmp_path / 'results'),
                        '--pytest-args', 'test/test_params.py', '-q'],
                       cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    xml = (tmp_path / 'results' / 'hand_grasp' / 'pytest.xml').read_text()
    assert 'testsuite' in xml and 'failures="0"' in xml and 'errors="0"' in xml
    assert 'test_params' in xml

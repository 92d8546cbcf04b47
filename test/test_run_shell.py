"""./run.sh shell (issue 23): python is .venv's even when ~/.bashrc puts another first (pyenv does)."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_shell_puts_the_venvs_python_first_after_bashrc(tmp_path):
    fake = tmp_path / 'pyenv' / 'shims'
    fake.mkdir(parents=True)
    (fake / 'python').write_text('#!/bin/sh\necho not the venv\n')
    (fake / 'python').chmod(0o755)
    (tmp_path / '.bashrc').write_text(f'export PATH={fake}:$PATH\nexport FROM_BASHRC=yes\n')
    env = dict(os.environ, HOME=str(tmp_path))
    r = subprocess.run([str(ROOT / 'run.sh'), 'shell'], input='command -v python\necho "bashrc: $FROM_BASHRC"\n'
                       'python -c "import rclpy; print(\'rclpy ok\')"\nexit\n', env=env, capture_output=True,
                       text=True, timeout=300, cwd=ROOT)
    out = r.stdout.splitlines()
    assert str(Path(sys.prefix) / 'bin' / 'python') in out or str(ROOT / '.venv' / 'bin' / 'python') in out, r
    assert 'bashrc: yes' in out and 'rclpy ok' in out, (r.stdout, r.stderr[-2000:])

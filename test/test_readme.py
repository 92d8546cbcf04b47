"""The README's rclpy equivalents of its `ros2` examples (no ros2 command here) do what they say,
against a running hand_sim."""
from __future__ import annotations

import re
import subprocess
import sys
import time
from pathlib import Path

from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.srv import GetParameters
from sensor_msgs.msg import JointState

from hand_grasp.testing.ros import Collector, NodeProcess, ros_env, suite_domain

ROOT = Path(__file__).resolve().parents[1]


def scripts() -> dict[str, str]:
    """The README's `./run.sh exec python - <<'PY'  # ros2 ...` scripts, by the ros2 command they replace."""
    text = (ROOT / 'README.md').read_text()
    found = re.findall(r"^\./run\.sh exec python - <<'PY' +# (ros2 [^\n]*)\n(.*?)^PY$", text, re.S | re.M)
    return {cmd.split(' (')[0]: body for cmd, body in found}


def test_readme_ros2_equivalents_work():
    s = scripts()
    assert {c.split()[1] + ' ' + c.split()[2] for c in s} == {'topic pub', 'param set', 'service call', 'topic echo'}
    domain = suite_domain(2)
    env = ros_env(domain)

    def run(cmd: str) -> str:
        body = next(v for k, v in s.items() if k.startswith(cmd))
        r = subprocess.run([sys.executable, '-'], input=body, env=env, capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, r.stderr
        return r.stdout
    with NodeProcess('hand_sim', domain_id=domain, params={'workpiece.type': 'cylinder', 'sim_rate': 200.0}) as proc, \
            Collector({'/joint_states': JointState, '/diagnostics': DiagnosticArray}, domain_id=domain) as c:
        assert c.wait_for_publishers('/joint_states'), proc.output()
        run('ros2 topic pub')
        assert c.wait(lambda: c.count('/joint_states') and c.messages['/joint_states'][-1].effort[4] == 2.0, 60), \
            proc.output()
        out = run('ros2 param set')
        assert 'successful=True' in out, out
        v = c.call(GetParameters, '/hand_sim/get_parameters', GetParameters.Request(names=['workpiece.type']))
        assert v.values[0].string_value == 'sphere'
        out = run('ros2 service call')
        assert 'success=True' in out, out
        assert c.wait(lambda: c.messages['/joint_states'][-1].effort[4] == 0.0, 60), proc.output()
        body = next(v for k, v in s.items() if k.startswith('ros2 topic echo'))
        echo = subprocess.Popen([sys.executable, '-c', body], env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                text=True)
        try:
            lines = []
            end = time.monotonic() + 30
            while time.monotonic() < end and not any('hand_sim command' in x for x in lines):
                lines.append(echo.stdout.readline())
            assert any('hand_sim command' in x for x in lines), lines[-5:]
        finally:
            echo.kill()
            echo.wait()

"""The direction of the imports (design/layout.md): the monitor does not import the simulator, the
model knows neither; both take the hand layout from hand_grasp.hand."""
from __future__ import annotations

import subprocess
import sys

import pytest


def imported(module: str) -> set[str]:
    """The hand_grasp modules that importing ``module`` loads (in a fresh interpreter)."""
    code = (f'import sys, {module}\n'
            'print("\\n".join(m for m in sys.modules if m.startswith("hand_grasp")))')
    r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return set(r.stdout.split())


@pytest.mark.parametrize('module', ['hand_grasp.monitor.core', 'hand_grasp.nodes.stability_monitor'])
def test_monitor_does_not_import_the_simulator(module):
    mods = imported(module)
    assert 'hand_grasp.hand' in mods
    assert not {m for m in mods if m.startswith('hand_grasp.sim')}, sorted(mods)


def test_model_imports_neither_simulator_nor_monitor():
    mods = imported('hand_grasp.model')
    assert not {m for m in mods if m.split('.')[1:2] in (['sim'], ['monitor'], ['nodes'], ['cli'], ['testing'],
                                                          ['hand'])}, sorted(mods)


def test_the_simulator_uses_the_same_hand_layout():
    import hand_grasp.hand as hand
    import hand_grasp.sim.quasistatic as qs
    assert qs.HandLayout is hand.HandLayout and qs.N_FINGERS == hand.N_FINGERS


@pytest.mark.parametrize('module', ['hand_grasp.viz.markers', 'hand_grasp.viz.stability_markers'])
def test_marker_content_needs_neither_ros_nor_the_simulator(module):
    """The markers are built without rclpy (the nodes only convert them), and the monitor's without
    the simulator, as the monitor itself."""
    code = f'import sys, {module}\nprint("\\n".join(sys.modules))'
    r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    mods = set(r.stdout.split())
    assert not {m for m in mods if m.split('.')[0] in ('rclpy', 'visualization_msgs', 'geometry_msgs')}, sorted(mods)
    assert not {m for m in mods if m.startswith('hand_grasp.sim')}, sorted(mods)


@pytest.mark.parametrize('module', ['hand_grasp.nodes.hand_sim', 'hand_grasp.nodes.stability_monitor'])
def test_the_nodes_import_mujoco_only_for_the_mujoco_engine(module):
    """Every node process starts faster without mujoco (0.13 s an import); hand_sim loads it with engine:=mujoco."""
    code = f'import sys, {module}\nprint("mujoco" in sys.modules)'
    r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == 'False'

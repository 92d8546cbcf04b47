"""The direction of the imports (design/layout.md): the monitor does not import the simulator, the
model knows neither; both take the hand layout from hand_grasp.hand."""
from __future__ import annotations

import functools
import subprocess
import sys

import pytest


@functools.lru_cache(maxsize=None)
def loaded(module: str, then: str = '') -> frozenset[str]:
    """Every module that importing ``module`` (then running the statement ``then``) loads, in a fresh
    interpreter (one per module: the tests asking about the same module share it)."""
    code = f'import sys, {module}\n{then}\nprint("\\n".join(sys.modules))'
    r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return frozenset(r.stdout.split())


def imported(module: str) -> set[str]:
    """The hand_grasp modules that importing ``module`` loads (in a fresh interpreter)."""
    return {m for m in loaded(module) if m.startswith('hand_grasp')}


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
    mods = loaded(module)
    assert not {m for m in mods if m.split('.')[0] in ('rclpy', 'visualization_msgs', 'geometry_msgs')}, sorted(mods)
    assert not {m for m in mods if m.startswith('hand_grasp.sim')}, sorted(mods)


@pytest.mark.parametrize('module', ['hand_grasp.nodes.hand_sim', 'hand_grasp.nodes.stability_monitor'])
def test_the_nodes_import_mujoco_only_for_the_mujoco_engine(module):
    """Every node process starts faster without mujoco (0.13 s an import); hand_sim loads it with engine:=mujoco."""
    assert 'mujoco' not in loaded(module)


@pytest.mark.parametrize('module', ['hand_grasp.nodes.hand_sim', 'hand_grasp.nodes.stability_monitor'])
def test_the_nodes_import_scipy_s_solvers_only_where_they_judge_a_grasp(module):
    """scipy.optimize and scipy.spatial (0.5 s of CPU at each hand_sim start, about 30 in the suite) are
    not imported with a node's module: grasp.wrench imports them where it calls them; hand_sim never
    judges a grasp, and stability_monitor, which judges in its joint-state callback, loads them in its
    warm-up rather than there."""
    assert not {'scipy.optimize', 'scipy.spatial'} & loaded(module)
    assert {'scipy.optimize', 'scipy.spatial'} <= loaded('hand_grasp.nodes.warmup', 'hand_grasp.nodes.warmup.monitor_paths()')

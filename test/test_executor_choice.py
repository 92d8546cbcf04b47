"""nodes.common.make_executor: the executor a node is spun by (issue 22)."""
from __future__ import annotations

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor

from hand_grasp.nodes.common import StartupError, make_executor
from hand_grasp.testing.ros import suite_domain


@pytest.fixture
def context():
    """The default context, initialized on this session's domain unless another test of this process
    already did (executors are built on it); shut down after only if initialized here."""
    mine = not rclpy.ok()
    if mine:
        rclpy.init(domain_id=suite_domain(2))
    yield rclpy.get_default_context()
    if mine:
        rclpy.try_shutdown()


def test_the_default_kind_unless_the_environment_chooses(context, monkeypatch):
    monkeypatch.delenv('HAND_GRASP_EXECUTOR', raising=False)
    assert type(make_executor('single')) is SingleThreadedExecutor
    events = make_executor('events')
    assert not isinstance(events, SingleThreadedExecutor)          # rclpy.experimental's, this rclpy has it
    assert hasattr(events, 'spin_once') and hasattr(events, 'add_node')
    monkeypatch.setenv('HAND_GRASP_EXECUTOR', 'single')
    assert type(make_executor('events')) is SingleThreadedExecutor
    monkeypatch.setenv('HAND_GRASP_EXECUTOR', 'events')
    assert not isinstance(make_executor('single'), SingleThreadedExecutor)


def test_an_unknown_kind_is_a_startup_error_naming_the_variable(context, monkeypatch):
    monkeypatch.setenv('HAND_GRASP_EXECUTOR', 'multi')
    with pytest.raises(StartupError, match="HAND_GRASP_EXECUTOR.*'multi'"):
        make_executor()

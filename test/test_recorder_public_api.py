"""bag_recorder's default loop records on rclpy's public API only (issue 23, item 8).

In-process: the recorder's own code (frames of the module hand_grasp.nodes.bag_recorder) is watched
while its default loop records: an import of rclpy's implementation modules (rclpy._rclpy_pybind11,
rclpy.impl) or a read of an rclpy object's ``handle`` (the implementation object behind a node,
subscription, service, timer, context...) by its own bytecode is a finding (rclpy's C++ executors read
the handles of what they run: not the recorder's doing). The same watch sees the private wait-set
loop (HAND_GRASP_RECORDER_LOOP=waitset), so the test can fail.
"""
from __future__ import annotations

import builtins
import dis
import sys
import time

import pytest
import rclpy
from rclpy.client import Client
from rclpy.context import Context
from rclpy.guard_condition import GuardCondition
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.service import Service
from rclpy.subscription import Subscription
from rclpy.timer import Timer
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

from hand_grasp.bag import BagWriter
from hand_grasp.nodes import bag_recorder
from hand_grasp.nodes.bag_recorder import RECORDER_LOOPS, Recorder, WaitSetLoop, loop_kind
from hand_grasp.testing.ros import suite_domain

MODULE = bag_recorder.__name__
PRIVATE_MODULES = ('rclpy._rclpy_pybind11', 'rclpy.impl')
WITH_HANDLE = (Node, Subscription, Publisher, Service, Client, Timer, GuardCondition, Context)
MESSAGES = 20
DEADLINE = 30.0      # s: the recording is stopped then, whatever it received (the counts then fail)


class PrivateUseWatch:
    """Records the recorder module's imports of rclpy's implementation and its reads of ``handle``."""

    def __init__(self, monkeypatch) -> None:
        self.seen: list[str] = []
        real_import = builtins.__import__

        def watched_import(name, globals=None, locals=None, fromlist=(), level=0):
            if (globals or {}).get('__name__') == MODULE and name.startswith(PRIVATE_MODULES):
                self.seen.append(f'import {name}')
            return real_import(name, globals, locals, fromlist, level)
        monkeypatch.setattr(builtins, '__import__', watched_import)
        for cls in WITH_HANDLE:
            prop = cls.__dict__['handle']
            monkeypatch.setattr(cls, 'handle', property(self._watched(cls.__name__, prop.fget), prop.fset))

    def _watched(self, owner: str, fget):
        def get(obj):
            if reads_handle(sys._getframe(1)):
                self.seen.append(f'{owner}.handle')
            return fget(obj)
        return get


def reads_handle(frame) -> bool:
    """The frame is the recorder module's and its current instruction reads ``.handle`` (not a call
    into rclpy's C++, e.g. EventsExecutor.spin_once, which reads the handles of what it runs)."""
    if frame.f_globals.get('__name__') != MODULE:
        return False
    ins = next((i for i in dis.get_instructions(frame.f_code) if i.offset == frame.f_lasti), None)
    return ins is not None and ins.opname in ('LOAD_ATTR', 'LOAD_METHOD') and ins.argval == 'handle'


def mcap_records(bag_dir) -> list[tuple[int, int, float]]:
    """(log time, publish time, position[0]) of each message of the bag's files."""
    from mcap.reader import make_reader
    out = []
    for f in sorted(bag_dir.glob('*.mcap')):
        with open(f, 'rb') as fh:
            out += [(m.log_time, m.publish_time, deserialize_message(m.data, JointState).position[0])
                    for _, _, m in make_reader(fh).iter_messages()]
    return out


@pytest.fixture
def context():
    """A context of its own on this session's domain (the default one is left to other tests)."""
    ctx = Context()
    rclpy.init(context=ctx, domain_id=suite_domain(3))
    yield ctx
    rclpy.try_shutdown(context=ctx)


def test_the_default_loop_is_the_events_loop(monkeypatch):
    monkeypatch.delenv('HAND_GRASP_RECORDER_LOOP', raising=False)
    assert RECORDER_LOOPS[loop_kind()] is bag_recorder.EventsLoop


def test_the_default_loop_records_without_touching_rclpys_implementation(context, tmp_path, monkeypatch):
    monkeypatch.delenv('HAND_GRASP_RECORDER_LOOP', raising=False)
    watch = PrivateUseWatch(monkeypatch)
    loop_class = RECORDER_LOOPS[loop_kind()]
    node = rclpy.create_node('bag_recorder', context=context)
    talker = rclpy.create_node('talker', context=context)
    pub = talker.create_publisher(JointState, 'joint_states', 10)
    writer = BagWriter(str(tmp_path / 'bag'))
    rec = Recorder(node, writer, ['/joint_states'], message_info=loop_class.MESSAGE_INFO)
    loop = loop_class(rec)
    loop.executor.add_node(talker)
    began, sent = time.time_ns(), []
    stop_at = time.monotonic() + DEADLINE

    def talk() -> None:
        if pub.get_subscription_count() and len(sent) < MESSAGES:
            pub.publish(JointState(name=['j'], position=[float(len(sent))]))
            sent.append(1)
        if rec.received() >= MESSAGES or time.monotonic() > stop_at:
            rec.stopping = True
    talker.create_timer(0.01, talk)
    try:
        loop.spin()
        loop.drain()
    finally:
        writer.close()
        loop.executor.shutdown(timeout_sec=1.0)
        talker.destroy_node()
        node.destroy_node()
    ended = time.time_ns()
    assert watch.seen == []
    t = rec.topics['/joint_states']
    assert (t.received, t.written, t.lost) == (MESSAGES, MESSAGES, 0)
    # stamped with the node's clock in the callback: log time = publish time, while the test ran, in
    # the order of publication (the position counts the messages)
    records = mcap_records(tmp_path / 'bag')
    assert len(records) == MESSAGES and all(began < log == pub < ended for log, pub, _ in records)
    assert [pos for _, _, pos in sorted(records)] == [float(k) for k in range(MESSAGES)]


def test_the_watch_sees_the_private_wait_set_loop(context, tmp_path, monkeypatch):
    watch = PrivateUseWatch(monkeypatch)
    node = rclpy.create_node('bag_recorder', context=context)
    writer = BagWriter(str(tmp_path / 'bag'))
    try:
        WaitSetLoop(Recorder(node, writer, ['/joint_states']))
    finally:
        writer.close()
        node.destroy_node()
    assert 'import rclpy.impl.implementation_singleton' in watch.seen and 'Context.handle' in watch.seen

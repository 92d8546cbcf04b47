"""bag_recorder: record topics to a rosbag2 MCAP bag (serialized messages, QoS matched to the publishers).

    bag_recorder [-o DIR] [--topics T ...] [--all] [--max-duration S] [--max-size BYTES]
                 [--compression none|zstd|lz4] [--flush-interval S] [--use-sim-time]
    bag_recorder --repair DIR

Finalizes the bag on SIGINT and SIGTERM; closes and writes a chunk at least every --flush-interval
seconds, so that after SIGKILL the .mcap reads back up to its last complete chunk (then
`bag_recorder --repair DIR` rewrites its summary, indexes and metadata.yaml). Prints, at exit, the
messages received and written per topic, and any loss: messages received but not written, and,
for a topic with a single publisher, the samples the transport dropped (gaps in the publication
sequence numbers). Exits 1 on any loss or write error.

hand_grasp's own topics asked for (the defaults, by name in any namespace: :data:`KNOWN_TYPES`) are
subscribed at start, reliable and volatile, before any publisher appears: at the ready line the
recorder is already a subscriber of actuator_force, so a command publisher that waits for N matched
subscriptions, N counting the recorder (``ros2 topic pub --once -w 3`` in the launch), has its first
message recorded. Plain ``--once`` waits for one, whichever it discovers first: see the README, "Launch".
Such a topic is in the bag from its first publisher seen or its first message on; a publisher of another
type or QoS (best effort, transient local) before any message: subscribed again, as it offers.

Topic names are resolved as every ROS node resolves them: a relative name (the default topics, or
`--topics joint_states`) in the node's namespace (`--ros-args -r __ns:=/left` records
/left/joint_states ...), with the node's remappings. A topic asked for that has no publisher yet is
warned about after MISSING_WARN_AFTER s of waiting, and every topic asked for but not recorded is
listed at the end with the reason (no publisher seen, several types, a type this installation lacks).

Messages are stamped as rosbag2's recorder stamps them, with the node's clock when the message is
received: log time = publish time = the node's clock (ns since the epoch; with --use-sim-time or
use_sim_time:=true, the simulated time of the last /clock the node had received, 0 before the first
one, as rclpy's sim time) read in the subscription's callback, which rclpy's EventsExecutor runs in
the order the messages arrived. That default loop (:class:`EventsLoop`) is rclpy's public API, and
keeps 2,000 joint_states/s here; EventsExecutor gives a callback no message info, so the transport's
drops are not counted there (a loss is then messages received but not written) and the publish time
is the log time. HAND_GRASP_RECORDER_LOOP=waitset or =executor choose a loop that takes the message
info: log time = DDS reception time (with sim time: the last /clock received before it, by DDS
reception time), publish time = the publisher's source timestamp, drops counted from the
publication sequence numbers; 'waitset' on rclpy's implementation module (not its public API),
'executor' on SingleThreadedExecutor (public, about 3,000 messages/s at most here).
"""
from __future__ import annotations

import argparse
import signal
import sys
import time
from dataclasses import dataclass

from hand_grasp.bag import BagError, BagWriter, repair
from hand_grasp.bag.msgtypes import message_class
from hand_grasp.bag.qos import profile_dict
from hand_grasp.bag.simclock import SimClock
from hand_grasp.nodes.teardown import shut_down

DEFAULT_TOPICS = ['actuator_force', 'joint_states', 'contact_forces', 'grasp_stability', '/diagnostics', 'markers',
                  'stability_markers']
QUEUE_DEPTH = 5000          # per subscription: 0.5 s of joint_states at 10 kHz while a chunk is written
DISCOVERY_PERIOD = 0.1      # s between graph scans for new topics
WAIT_TIMEOUT_NS = 50_000_000    # the wait set's wait: a signal is seen within 50 ms
SPIN_TIMEOUT = 0.05         # s: the executor's, the same
DRAIN_ROUND = 200           # spins without a message that end the drain after a stop
DRAIN_MAX = 2.0             # s, the longest drain (ExecutorLoop, EventsLoop): the queues hold less than that
MISSING_WARN_AFTER = 2.0    # s of waiting before a topic asked for without a publisher is warned about


DEFAULT_PREFIX = 'hand_grasp'
#: the line printed (stdout, flushed) once the recorder is subscribed to the topics that have publishers
#: and records any that appears from then on: what a launch file or a script waits for before publishing
READY = 'bag_recorder: ready'
FIRST = 'bag_recorder: first message on'      # stdout, once per topic: what waits for the bag to hold a topic reads it


def first_message(topic: str) -> None:
    """``FIRST: <topic>`` on stdout: the topic's first message is being written."""
    print(f'{FIRST} {topic}', flush=True)


def default_output(now: float | None = None, namespace: str = '/') -> str:
    """The bag directory without -o: ``hand_grasp_YYYY_MM_DD-hh_mm_ss`` at ``now`` (s since the epoch,
    default the current time), local time, as rosbag2's ``rosbag2_YYYY_MM_DD-hh_mm_ss``; in a namespace
    ``/left_hand`` ``hand_grasp_left_hand_YYYY...``, so that the recorders of two hands started in the same
    second (two launches with record:=true) do not both want one directory."""
    ns = namespace.strip('/').replace('/', '_')
    return time.strftime(f'{DEFAULT_PREFIX}_{ns + "_" if ns else ""}%Y_%m_%d-%H_%M_%S', time.localtime(now))


#: hand_grasp's topics (its nodes' default names, in any namespace) and their types: the recorder
#: subscribes to those asked for at its start, before any publisher appears (:meth:`Recorder.presubscribe`)
KNOWN_TYPES = {'actuator_force': 'std_msgs/msg/Float64MultiArray', 'joint_states': 'sensor_msgs/msg/JointState',
               'contact_forces': 'hand_grasp_msgs/msg/ContactForces',
               'grasp_stability': 'hand_grasp_msgs/msg/GraspStability',
               'markers': 'visualization_msgs/msg/MarkerArray', 'stability_markers': 'visualization_msgs/msg/MarkerArray'}
KNOWN_GLOBAL_TYPES = {'/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray'}


def known_type(topic: str) -> str:
    """The type of ``topic`` (a resolved name) if it is one of hand_grasp's topics, else ''."""
    return KNOWN_GLOBAL_TYPES.get(topic) or KNOWN_TYPES.get(topic.rsplit('/', 1)[-1], '')


def report_ready(rec, output: str) -> None:
    """The subscriptions to hand_grasp's topics asked for (:meth:`Recorder.presubscribe`), one discovery
    (subscribed to every other wanted topic that has a publisher now), then :data:`READY` on stdout.
    From then on, a command on actuator_force is recorded from its first message on whenever its
    publisher counts the recorder among its matched subscriptions before it publishes, as
    ``ros2 topic pub --once -w N`` does with N counting the recorder (plain ``--once`` waits for the
    first subscription it matches, which may be another node's: README, "Launch")."""
    rec.presubscribe()
    rec.discover()
    print(f'{READY}: recording {len(rec.topics)} topic(s) to {output} (subscribed, with or without a publisher), '
          'and each new one as it appears', flush=True)


def parse(argv: list[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog='bag_recorder', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('-o', '--output', help='bag directory to create (must not exist or be empty; default '
                    f'{DEFAULT_PREFIX}_YYYY_MM_DD-hh_mm_ss, local time, as rosbag2 names its bags)')
    ap.add_argument('--topics', nargs='+', default=None, help=f'topics (default: {" ".join(DEFAULT_TOPICS)})')
    ap.add_argument('--all', action='store_true', help='every topic discovered')
    ap.add_argument('--max-duration', type=float, default=0.0, help='s per file before splitting (0: none)')
    ap.add_argument('--max-size', type=int, default=0, help='bytes per file before splitting (0: none)')
    ap.add_argument('--compression', choices=('none', 'zstd', 'lz4'), default='none', help='chunk compression')
    ap.add_argument('--flush-interval', type=float, default=1.0, help='s between chunk write-throughs (> 0)')
    ap.add_argument('--use-sim-time', action='store_true', help='stamp messages with the simulated time (/clock) at which they were received')
    ap.add_argument('--repair', metavar='DIR', help='repair a bag left by a crash and exit')
    a = ap.parse_args(argv)
    a.named = bool(a.output)
    if not a.repair and not a.output:
        a.output = default_output()
    if a.flush_interval <= 0:
        ap.error('--flush-interval must be > 0 s')
    if a.max_duration < 0 or a.max_size < 0:
        ap.error('--max-duration and --max-size must be >= 0')
    return a


@dataclass
class _Topic:
    name: str
    sub: object                 # rclpy Subscription (raw), its callback a _TopicRecorder
    received: int = 0
    written: int = 0
    gaps: int = 0               # samples the transport dropped (publication sequence gaps)
    last_seq: int = -1
    single: bool = True         # a single publisher: its sequence numbers reveal drops
    added: bool = True          # in the bag; False: subscribed at start (presubscribe), no publisher nor message yet
    type_name: str = ''

    @property
    def lost(self) -> int:
        return self.received - self.written + self.gaps


class _Sink:
    """Where every message goes: the bag writer, the loss counts, the recording's first failure."""

    def __init__(self, node, writer: BagWriter, use_sim_time: bool) -> None:
        self.node, self.writer = node, writer
        self.failure: str = ''
        self.sim_clock = SimClock() if use_sim_time else None

    def stamp(self, received: int) -> int:
        """Log time (ns) of a message received (DDS reception time) at ``received`` ns."""
        return self.sim_clock.at(received) if self.sim_clock is not None else (received or time.time_ns())

    def write(self, topic: str, data: bytes, received: int, published: int) -> bool:
        """Write one message received (DDS reception time) at ``received`` ns, published (source
        time) at ``published`` ns; False once the recording has failed (the message then not written)."""
        return self.write_at(topic, data, self.stamp(received), published)

    def write_at(self, topic: str, data: bytes, log_time: int, published: int) -> bool:
        """Write one message with its log time (ns, already on the bag's clock); False as :meth:`write`."""
        if self.failure:
            return False
        try:
            self.writer.write(topic, data, log_time, published)
            return True
        except BagError as exc:
            self.fail(exc)
            return False

    def flush(self) -> None:
        """Write the chunk in progress through when --flush-interval has passed."""
        if self.failure:
            return
        try:
            self.writer.maybe_flush(time.monotonic())
        except BagError as exc:
            self.fail(exc)

    def fail(self, exc: Exception) -> None:
        self.failure = str(exc)
        self.node.get_logger().error(f'recording stopped: {exc}')


class _TopicRecorder:
    """One topic: its raw subscription's callback writes each message with its message info."""

    def __init__(self, topic: _Topic, sink: _Sink, add) -> None:
        self.topic, self.sink, self.add = topic, sink, add

    def __call__(self, data: bytes, info: dict) -> None:
        t = self.topic
        if not t.added:
            self.add(t)
        if not t.received:
            first_message(t.name)
        t.received += 1
        seq = info['publication_sequence_number']
        if t.single and t.last_seq >= 0 and seq > t.last_seq + 1:
            # a second publisher interleaves its own numbers: check at the gap, not per message
            if self.sink.node.count_publishers(t.name) > 1:
                t.single = False
            else:
                t.gaps += seq - t.last_seq - 1
        t.last_seq = seq
        if self.sink.write(t.name, data, info['received_timestamp'], info['source_timestamp']):
            t.written += 1


class _TopicRecorderAtReceipt:
    """One topic, without message info (:class:`EventsLoop`): its raw subscription's callback stamps
    each message with the node's clock as it runs (log time and publish time, ns), as rosbag2 does."""

    def __init__(self, topic: _Topic, sink: _Sink, add, clock) -> None:
        self.topic, self.sink, self.add, self.clock = topic, sink, add, clock

    def __call__(self, data: bytes) -> None:
        t = self.topic
        if not t.added:
            self.add(t)
        if not t.received:
            first_message(t.name)
        t.received += 1
        now = self.clock.now().nanoseconds
        if self.sink.write_at(t.name, data, now, now):
            t.written += 1


class Recorder:
    """Subscribes to the topics asked for as they appear, with raw subscriptions (the serialized
    messages). With ``message_info`` their callbacks (:class:`_TopicRecorder`) take the message info
    (reception and source timestamps, publication sequence numbers), else
    (:class:`_TopicRecorderAtReceipt`) they stamp with the node's clock. A loop (:class:`EventsLoop`,
    :class:`WaitSetLoop`, :class:`ExecutorLoop`) delivers the messages to them."""

    def __init__(self, node, writer: BagWriter, wanted: list[str] | None, use_sim_time: bool = False,
                 message_info: bool = True) -> None:
        self.node, self.writer, self.wanted = node, writer, wanted
        self.message_info = message_info
        self.sink = _Sink(node, writer, use_sim_time and message_info)
        self.topics: dict[str, _Topic] = {}
        self.skipped: set[str] = set()
        self.why_not: dict[str, str] = {}       # topic asked for -> why it is not (yet) recorded
        self._started = time.monotonic()
        self._warned: set[str] = set()
        self.stopping = False       # set by the SIGINT/SIGTERM handler; the loop ends within one wait
        self._clock_sub = None
        if use_sim_time and not message_info:
            _use_sim_time(node)         # the node's clock follows /clock: its TimeSource subscribes
        elif use_sim_time:
            from rosgraph_msgs.msg import Clock
            from rclpy.qos import QoSProfile, ReliabilityPolicy
            self._clock_sub = node.create_subscription(
                Clock, '/clock', self._on_clock, QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT))

    @property
    def failure(self) -> str:
        return self.sink.failure

    def _on_clock(self, msg, info: dict) -> None:
        c = msg.clock
        self.sink.sim_clock.update(info['received_timestamp'], c.sec * 1_000_000_000 + c.nanosec)

    # -- topics -----------------------------------------------------------------------------------
    def discover(self) -> None:
        """Subscribe to each topic asked for (or every one, --all) that has appeared since."""
        node = self.node
        for topic, types in node.get_topic_names_and_types():
            if topic in self.topics and not self.topics[topic].added:
                self._publishers_of_presubscribed(self.topics[topic], types)
            if topic in self.topics or topic in self.skipped or (self.wanted is not None and topic not in self.wanted):
                continue
            if len(types) != 1:
                self.why_not[topic] = f'several types: {", ".join(sorted(types))}'
                continue
            infos = node.get_publishers_info_by_topic(topic)
            if not infos:
                self.why_not[topic] = 'no publisher seen (subscribers only)'
                continue
            self._subscribe(topic, types[0], infos)
        for t in self.topics.values():   # sequence numbers are per publisher: only trust a single one
            if t.single and node.count_publishers(t.name) > 1:
                t.single = False
        self._warn_missing()

    def _subscribe(self, topic: str, type_name: str, infos) -> None:
        """Add ``topic`` to the bag and subscribe with the QoS its publishers offer."""
        node = self.node
        qos, rel = _matching_qos(infos)
        try:
            hashes = {str(i.topic_type_hash) for i in infos}      # 'INVALID' when not announced
            type_hash = hashes.pop() if len(hashes) == 1 else ''
            self.writer.add_topic(topic, type_name, [profile_dict(i.qos_profile) for i in infos],
                                  type_hash if type_hash.startswith('RIHS') else '')
            mtype = message_class(type_name)
        except (BagError, ImportError, AttributeError) as exc:
            node.get_logger().warn(f'not recording {topic}: {exc}')
            self.skipped.add(topic)
            self.why_not[topic] = f'cannot record its type {type_name}: {exc}'
            return
        self.why_not.pop(topic, None)
        t = _Topic(topic, None, single=len(infos) == 1 and self.message_info, type_name=type_name)
        self._create_subscription(t, mtype, qos)
        node.get_logger().info(f'recording {topic} ({type_name}, {"reliable" if rel else "best effort"})')

    def _create_subscription(self, t: _Topic, mtype, qos) -> None:
        """The raw subscription of ``t`` (its callback records each message), ``t`` in :attr:`topics`."""
        record = (_TopicRecorder(t, self.sink, self._add_presubscribed) if self.message_info
                  else _TopicRecorderAtReceipt(t, self.sink, self._add_presubscribed, self.node.get_clock()))
        t.sub = self.node.create_subscription(mtype, t.name, record, qos, raw=True)
        self.topics[t.name] = t

    # -- hand_grasp's topics, subscribed at start --------------------------------------------------
    def presubscribe(self) -> None:
        """Subscribe now to each of hand_grasp's topics asked for (:data:`KNOWN_TYPES`), reliable and
        volatile as hand_grasp's nodes publish and subscribe them, before any publisher appears: a
        publisher that appears later matches the recorder as it matches hand_sim, and its first message
        is recorded as long as it was matched to the recorder when it published. Such a topic enters the
        bag when its first publisher is seen or its first message comes (:meth:`_add_presubscribed`);
        a publisher of another type, or one the subscription does not match (best effort, transient
        local), before any message: subscribed again as :meth:`discover` subscribes."""
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        if self.wanted is None:
            return
        qos = QoSProfile(depth=QUEUE_DEPTH, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
        for topic in self.wanted:
            type_name = known_type(topic)
            if not type_name or topic in self.topics:
                continue
            try:
                mtype = message_class(type_name)
            except (ImportError, AttributeError):
                continue
            self._create_subscription(_Topic(topic, None, added=False, type_name=type_name), mtype, qos)

    def _add_presubscribed(self, t: _Topic) -> None:
        """A topic subscribed at start enters the bag: with its publishers' QoS profiles where the graph
        shows them (else the subscription's own), at its first publisher seen or its first message."""
        infos = self.node.get_publishers_info_by_topic(t.name)
        try:
            hashes = {str(i.topic_type_hash) for i in infos}
            type_hash = hashes.pop() if len(hashes) == 1 else ''
            self.writer.add_topic(t.name, t.type_name, [profile_dict(i.qos_profile) for i in infos] or None,
                                  type_hash if type_hash.startswith('RIHS') else '')
        except BagError as exc:
            self.sink.fail(exc)
        t.added, t.single = True, len(infos) <= 1 and self.message_info
        self.why_not.pop(t.name, None)
        self.node.get_logger().info(f'recording {t.name} ({t.type_name}, reliable; subscribed at start)')

    def _publishers_of_presubscribed(self, t: _Topic, types: list[str]) -> None:
        """Publishers seen on ``t``, subscribed at start and without a message yet: into the bag when
        the subscription matches them all; else the subscription dropped, for :meth:`discover` to
        subscribe with their type and QoS."""
        infos = self.node.get_publishers_info_by_topic(t.name)
        if not infos:
            return
        from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
        if types == [t.type_name] and all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE
                                          and i.qos_profile.durability == DurabilityPolicy.VOLATILE for i in infos):
            self._add_presubscribed(t)
            return
        self.node.destroy_subscription(t.sub)
        del self.topics[t.name]

    def missing(self) -> dict[str, str]:
        """The topics asked for that are not recorded, each with the reason."""
        if self.wanted is None:
            return {}
        return {t: self.why_not.get(t, 'no publisher seen') for t in self.wanted
                if t not in self.topics or not self.topics[t].added}

    def _warn_missing(self) -> None:
        """Once per topic, after MISSING_WARN_AFTER s: a topic asked for that is still not recorded."""
        if time.monotonic() - self._started < MISSING_WARN_AFTER:
            return
        for t, why in self.missing().items():
            if t not in self._warned:
                self._warned.add(t)
                self.node.get_logger().warn(f'{t} not recorded yet ({why}); waiting for it')

    # -- loop -------------------------------------------------------------------------------------
    def received(self) -> int:
        """Messages received so far, every topic."""
        return sum(t.received for t in self.topics.values())

    def subscriptions(self) -> list:
        """The raw subscriptions (each one's callback records a message with its info), /clock's first."""
        return ([self._clock_sub] if self._clock_sub is not None else []) + [t.sub for t in self.topics.values()]

    def tick(self) -> None:
        """Every DISCOVERY_PERIOD: the graph scan, the chunk write-through when it is due."""
        self.discover()
        self.sink.flush()


class ExecutorLoop:
    """The recorder on rclpy's public API with the message info: SingleThreadedExecutor runs the
    subscriptions' callbacks (message and message info), a timer the ticks, and the node's parameter
    services. Its dispatch costs about 130 us of CPU a message here (bench_bags: 906 of 9,786
    joint_states lost at 2,000/s, at most ~3,000 messages/s)."""

    #: the subscriptions' callbacks take the message info
    MESSAGE_INFO = True

    def __init__(self, rec: Recorder) -> None:
        self.rec = rec
        self.executor = self.make_executor(rec.node.context)
        self.executor.add_node(rec.node)
        rec.node.create_timer(DISCOVERY_PERIOD, rec.tick)

    @staticmethod
    def make_executor(context):
        """The executor of this loop, on ``context`` (the node's)."""
        from rclpy.executors import SingleThreadedExecutor
        return SingleThreadedExecutor(context=context)

    def spin(self) -> None:
        """Record until SIGINT or SIGTERM (``stopping``), a shutdown of the context, or a write failure."""
        rec = self.rec
        rec.discover()
        ctx = rec.node.context
        while ctx.ok() and not rec.failure and not rec.stopping:
            self.executor.spin_once(timeout_sec=SPIN_TIMEOUT)

    def drain(self) -> None:
        """Take what is still queued: spin without waiting until DRAIN_ROUND spins bring no message;
        nothing after a write failure (nothing more can be written), and for at most DRAIN_MAX s (a
        publisher still flooding would keep it going for ever)."""
        end = time.monotonic() + DRAIN_MAX
        while self.rec.node.context.ok() and not self.rec.failure and time.monotonic() < end:
            before = self.rec.received()
            for _ in range(DRAIN_ROUND):
                self.executor.spin_once(timeout_sec=0.0)
            if self.rec.received() == before:
                return


class EventsLoop(ExecutorLoop):
    """The recorder's default loop, on rclpy's public API: rclpy.experimental.EventsExecutor runs the
    callbacks as the messages arrive, without the message info (rclpy 7.1.6 never calls a subscription
    callback that takes it: "null argument to internal routine"), so each message is stamped with the
    node's clock in its callback (:class:`_TopicRecorderAtReceipt`), as rosbag2 stamps with its node's
    clock. bench_bags here: see docs/testing.md ("The recorder's loops")."""

    MESSAGE_INFO = False

    @staticmethod
    def make_executor(context):
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)


class WaitSetLoop:
    """A loop with the message info (HAND_GRASP_RECORDER_LOOP=waitset; before, the default): every waiting message of a ready subscription taken at once, from
    one wait set, then given to the same callbacks as :class:`ExecutorLoop`'s. It uses rclpy's
    implementation module (rclpy.impl.implementation_singleton: WaitSet, take_message,
    service_take_request), not its public API, because no public path keeps the pace with the message
    info: bench_bags on this machine, 5 s per rate, recorder CPU share and loss --
    this loop: 2,925 / 2,735 / 5,551 messages/s written (the publisher's pace) at 17-21 % CPU, none lost;
    ExecutorLoop (SingleThreadedExecutor): 13 % of the joint_states lost at 2,000/s (32 % CPU), 47 % at
    5,000/s; EventsExecutor: none lost at 17-19 % CPU, but without the message info (no reception or
    source timestamps, no sequence numbers: the bag's log and publish times and the loss count need
    them). :class:`EventsLoop`, the default now, keeps that pace on the public API without the info."""

    MESSAGE_INFO = True

    def __init__(self, rec: Recorder) -> None:
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
        self.rec, self._rclpy = rec, _rclpy
        self._wake = _rclpy.GuardCondition(rec.node.context.handle)    # a wait set must not be empty
        self._services = list(rec.node.services)    # the parameter services, answered by the loop
        self._ws = None
        self._subs: list = []

    def spin(self) -> None:
        """Record until SIGINT or SIGTERM (``stopping``), a shutdown of the context, or a write failure."""
        rec = self.rec
        ctx = rec.node.context
        next_tick = 0.0
        while ctx.ok() and not rec.failure and not rec.stopping:
            now = time.monotonic()
            if now >= next_tick:
                rec.tick()
                next_tick = now + DISCOVERY_PERIOD
            ws = self._wait_set()
            ws.wait(WAIT_TIMEOUT_NS)
            self._serve(ws)
            self._take_all()

    def _wait_set(self):
        """The wait set of the subscriptions and services (rebuilt when a topic was added), refilled."""
        subs = self.rec.subscriptions()
        if self._ws is None or len(subs) != len(self._subs):
            self._subs = subs
            self._ws = self._rclpy.WaitSet(len(subs), 1, 0, 0, len(self._services), 0, self.rec.node.context.handle)
        ws = self._ws
        ws.clear_entities()
        for s in subs:
            ws.add_subscription(s.handle)
        for srv in self._services:
            ws.add_service(srv.handle)
        ws.add_guard_condition(self._wake)
        return ws

    def _serve(self, ws) -> None:
        """Answer the node's own services (its parameter services: `ros2 param list /bag_recorder`)."""
        ready = ws.get_ready_entities('service')
        for srv in self._services:
            if srv.handle.pointer not in ready:
                continue
            request, header = srv.handle.service_take_request(srv.srv_type.Request)
            if header is not None:
                srv.send_response(srv.callback(request, srv.srv_type.Response()), header)

    def _take_all(self, limit: int = 2000) -> None:
        """/clock first (the data are stamped from it), then up to ``limit`` messages per topic, each
        given to its subscription's callback with its info."""
        for sub in self.rec.subscriptions():
            take, cls, raw, record = sub.handle.take_message, sub.msg_type, sub.raw, sub.callback
            for _ in range(limit):
                r = take(cls, raw)
                if r is None:
                    break
                record(*r)

    def drain(self) -> None:
        """Take what is still queued (after the stop was asked), so nothing received is left unwritten."""
        self._take_all(limit=1 << 30)


def _matching_qos(infos):
    """(QoS, reliable) of a subscription every publisher in ``infos`` matches: reliable and transient
    local only when all of them are, depth QUEUE_DEPTH."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    rel = all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE for i in infos)
    tl = all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos)
    return QoSProfile(depth=QUEUE_DEPTH, reliability=ReliabilityPolicy.RELIABLE if rel else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if tl else DurabilityPolicy.VOLATILE), rel


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv if argv is None else argv
    ros_at = argv.index('--ros-args') if '--ros-args' in argv else len(argv)
    a = parse(argv[1:ros_at])
    if a.repair:
        try:
            meta = repair(a.repair)
        except BagError as exc:
            print(f'bag_recorder: error: {exc}', file=sys.stderr)
            return 1
        info = meta['rosbag2_bagfile_information']
        print(f'repaired {a.repair}: {info["message_count"]} messages in {len(info["files"])} file(s)')
        return 0
    try:
        kind = loop_kind()
    except ValueError as exc:
        print(f'bag_recorder: error: {exc}', file=sys.stderr)
        return 1
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    # Our own handlers only set a flag: an exception raised between taking a message and writing it
    # would lose that message.
    rclpy.init(args=argv[ros_at:] and ['bag_recorder', *argv[ros_at:]],
               signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('bag_recorder')
    if not a.named and node.get_namespace() != '/':
        a.output = default_output(namespace=node.get_namespace())
    try:
        wanted = None if a.all else resolve_topics(node, a.topics or DEFAULT_TOPICS)
        writer = BagWriter(a.output, compression=a.compression, max_bytes=a.max_size, max_duration=a.max_duration,
                           flush_interval=a.flush_interval)
    except (BagError, ValueError) as exc:
        print(f'bag_recorder: error: {exc}', file=sys.stderr)
        shut_down(node)
        return 1
    # --use-sim-time, or the ROS way: --ros-args -p use_sim_time:=true
    sim = a.use_sim_time or bool(node.get_parameter('use_sim_time').value)
    loop_class = RECORDER_LOOPS[kind]
    rec = Recorder(node, writer, wanted, use_sim_time=sim, message_info=loop_class.MESSAGE_INFO)
    loop = loop_class(rec)

    def stop(_signum, _frame) -> None:
        rec.stopping = True
    signal.signal(signal.SIGINT, stop)
    signal.signal(signal.SIGTERM, stop)
    started = time.monotonic()
    try:
        report_ready(rec, a.output)
        loop.spin()
    finally:
        loop.drain()
        failure = [rec.failure] if rec.failure else []
        try:
            meta = writer.close()
        except BagError as exc:
            failure.append(str(exc))
            meta = None
        shut_down(node, getattr(loop, 'executor', None))
    for t in sorted((t for t in rec.topics.values() if t.added), key=lambda t: t.name):
        print(f'{t.name}: received {t.received}, written {t.written}, lost {t.lost} '
              f'(dropped in transport: {transport_drops(t, rec.message_info)})')
    missing = rec.missing()
    for name, why in missing.items():
        print(f'{name}: not recorded ({why})')
    if missing:
        print(f'bag_recorder: warning: {len(missing)} topic(s) asked for were not recorded: '
              f'{", ".join(missing)}', file=sys.stderr)
    if meta is not None:
        info = meta['rosbag2_bagfile_information']
        print(f'wrote {a.output}: {info["message_count"]} messages, {len(info["files"])} file(s), '
              f'{time.monotonic() - started:.1f} s')
    if failure:
        print(f'bag_recorder: error: {failure[0]}', file=sys.stderr)
        return 1
    lost = sum(t.lost for t in rec.topics.values())
    if lost:
        print(f'bag_recorder: lost {lost} messages', file=sys.stderr)
        return 1
    return 0


def loop_kind() -> str:
    """HAND_GRASP_RECORDER_LOOP: 'events' (the default, :class:`EventsLoop`, public API, no message
    info), 'waitset' (:class:`WaitSetLoop`, message info, rclpy's implementation module) or 'executor'
    (:class:`ExecutorLoop`, message info, public API, slower); ValueError for another."""
    import os
    kind = os.environ.get('HAND_GRASP_RECORDER_LOOP') or DEFAULT_LOOP
    if kind not in RECORDER_LOOPS:
        raise ValueError(f"HAND_GRASP_RECORDER_LOOP: one of {', '.join(RECORDER_LOOPS)} (got {kind!r})")
    return kind


RECORDER_LOOPS = {'events': EventsLoop, 'waitset': WaitSetLoop, 'executor': ExecutorLoop}
DEFAULT_LOOP = 'events'


def transport_drops(t: _Topic, message_info: bool) -> str:
    """What the exit report says of the samples the transport dropped on topic ``t``."""
    if not message_info:
        return 'not counted: no message info in this loop'
    return str(t.gaps) if t.single else 'unknown, several publishers'


def _use_sim_time(node) -> None:
    """Set the node's use_sim_time parameter (its clock then reads /clock, 0 before the first one)."""
    from rclpy.parameter import Parameter
    node.set_parameters([Parameter('use_sim_time', Parameter.Type.BOOL, True)])


def resolve_topics(node, names: list[str]) -> list[str]:
    """Fully qualified names as the node resolves them (namespace, remappings); ValueError naming a bad one."""
    out = []
    for n in names:
        try:
            out.append(node.resolve_topic_name(n))
        except Exception as exc:  # noqa: BLE001 - rclpy raises its own RCLError for an invalid name
            raise ValueError(f'invalid topic name {n!r}: {exc}') from None
    return out


if __name__ == '__main__':
    sys.exit(main())

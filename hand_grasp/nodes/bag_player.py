"""bag_player: replay a rosbag2 MCAP bag with its recorded timing.

    bag_player DIR [--rate R] [--loop] [--topics T ...] [--clock HZ] [--start-offset S]
               [--delay S] [--discovery S] [--wait-for-subscribers N] [--wait-timeout S] [--keep-going]

Publishes the serialized messages as recorded (no deserialization), each topic with the QoS its
publishers offered, at the recorded times scaled by 1/--rate; publishes /clock (rosgraph_msgs/Clock,
the bag's time) at --clock Hz when asked, from the start of the pre-roll on (so that sim-time nodes
have the bag's start time before its first message); exits when done, or loops. Before the last
publishers go, it waits until their messages are acknowledged (reliable subscriptions).

The pre-roll, so that subscribers that are already running lose nothing to discovery: the player
watches the ROS graph for at least --discovery s (default 4 s: one announcement period of Fast
DDS's discovery, 3 s, within which every participant already running makes itself known to a
newcomer, and 1 s for the endpoint exchange that follows on a loaded machine; 0 with
--wait-for-subscribers) and waits until every QoS-compatible subscription the graph shows on
a played topic (and on /clock, with --clock) is matched, and at least N with --wait-for-subscribers
N; it plays once that has held, with nothing newly matched, for --delay s (the subscribers' side of
discovery settles) and every reliable /clock subscriber has acknowledged a start time published
since (the start time goes out at --clock Hz, but not over one a reliable subscriber has yet to
acknowledge; /clock is keep last 1, so Fast DDS asks for the acknowledgement with each sample).
--wait-timeout bounds the pre-roll: N subscriptions missing then is an error (exit 1); a
subscription the graph shows that never matches is a warning, and the player plays.

A damaged bag is an error naming the file and the problem; --keep-going plays what can be read.
SIGINT or SIGTERM stops it between two publications (exit 0): it waits for the acknowledgements as at
the end (a second signal: it leaves at once) and prints the messages it published.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from dataclasses import dataclass

import numpy as np

from hand_grasp.bag import BagError, open_bag
from hand_grasp.bag.msgtypes import message_class
from hand_grasp.bag.qos import is_reliable, is_transient_local
from hand_grasp.nodes.teardown import shut_down


# s: Fast DDS's participant announcement period (leaseDuration_announcementperiod, 3 s) and 1 s for the
# endpoint exchange after it: with 3 s, a listener already running was matched only after the playing
# had begun (3.4 s after the start; once in seven runs of the suite)
DISCOVERY = 4.0
ACK_TIMEOUT = 10.0       # s: at most this long for the subscribers to acknowledge the last messages


def parse(argv: list[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog='bag_player', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('bag', help='bag directory')
    ap.add_argument('--rate', type=float, default=1.0, help='playback speed factor (> 0)')
    ap.add_argument('--loop', action='store_true', help='start again at the end, until interrupted')
    ap.add_argument('--topics', nargs='+', default=None, help='only these topics')
    ap.add_argument('--clock', type=float, default=0.0, metavar='HZ', help='publish /clock at HZ (0: no)')
    ap.add_argument('--start-offset', type=float, default=0.0, metavar='S', help='skip the first S s of the bag')
    ap.add_argument('--delay', type=float, default=0.5, metavar='S',
                    help='play once the subscriptions have been matched, with no new match, for S s')
    ap.add_argument('--discovery', type=float, default=None, metavar='S',
                    help='watch the graph for subscribers for at least S s before playing '
                         f'(default {DISCOVERY:g}; 0 with --wait-for-subscribers)')
    ap.add_argument('--wait-for-subscribers', type=int, default=0, metavar='N',
                    help='also wait until every played topic (and /clock with --clock) has N matched subscriptions')
    ap.add_argument('--wait-timeout', type=float, default=30.0, metavar='S',
                    help='longest pre-roll: give up (exit 1) if --wait-for-subscribers is not met within S s')
    ap.add_argument('--keep-going', action='store_true', help='play what can be read of a damaged bag')
    a = ap.parse_args(argv)
    if not a.rate > 0:
        ap.error('--rate must be > 0')
    if a.discovery is None:
        a.discovery = 0.0 if a.wait_for_subscribers else DISCOVERY
    if min(a.clock, a.start_offset, a.delay, a.discovery, a.wait_for_subscribers, a.wait_timeout) < 0:
        ap.error('--clock, --start-offset, --delay, --discovery, --wait-for-subscribers and --wait-timeout '
                 'must be >= 0')
    return a


def qos_profile(offered: list[dict]):
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    """The QoS to replay a topic with: reliable unless a publisher offered best effort, transient local
    when every publisher offered it, keep last 1000."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                      reliability=ReliabilityPolicy.RELIABLE if is_reliable(offered) else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if is_transient_local(offered)
                      else DurabilityPolicy.VOLATILE)


def next_tick(tick: float, period: float, now: float) -> float:
    """The first tick of the grid ``tick + k*period`` (k >= 1) that is after ``now`` (s).

    A player that fell behind (host stall, slow publish) skips the /clock ticks it missed instead of
    publishing a burst of stale times, and never schedules a tick in the past.
    """
    if now < tick:
        return tick + period
    return tick + period * (math.floor((now - tick) / period) + 1)


def sleep_time(now: float, due: float, next_clock: float | None, cap: float = 0.01) -> float:
    """How long to sleep (s, >= 0) before the next message is ``due`` or the next /clock tick."""
    wake = due if next_clock is None else min(due, next_clock)
    return min(max(wake - now, 0.0), cap)


def compatible_subscriptions(node, topic: str, pub, msgtype: str) -> int:
    """How many subscriptions the node's graph shows on ``topic`` that ``pub`` can match: of type
    ``msgtype`` ('pkg/msg/Name') and with a QoS compatible with the publisher's."""
    from rclpy.qos import QoSCompatibility, qos_check_compatible
    n = 0
    for info in node.get_subscriptions_info_by_topic(topic):
        compatibility, _ = qos_check_compatible(pub.qos_profile, info.qos_profile)
        n += info.topic_type == msgtype and compatibility != QoSCompatibility.ERROR
    return n


@dataclass
class Preroll:
    """When to start playing: every subscription the graph shows (at least ``n``) matched, the graph
    watched for ``discovery`` s, and nothing newly shown or matched for ``delay`` s (times in s)."""

    n: int
    discovery: float
    delay: float
    start: float
    last_change: float = 0.0
    seen: tuple | None = None      # (shown, matched) at the last change

    def __post_init__(self) -> None:
        self.last_change = self.start

    def missing(self, shown: dict[str, int], matched: dict[str, int], now: float) -> list[str]:
        """The topics short of their subscriptions; notes the time of any change in the picture."""
        if (shown, matched) != self.seen:
            self.seen = (dict(shown), dict(matched))
            self.last_change = now
        return [t for t in matched if matched[t] < max(self.n, shown.get(t, 0))]

    def ready(self, missing: list[str], now: float) -> bool:
        return not missing and now - self.start >= self.discovery and now - self.last_change >= self.delay

    def short_of_n(self, matched: dict[str, int]) -> list[str]:
        """The topics with fewer than ``n`` matched subscriptions (--wait-for-subscribers)."""
        return [t for t, m in matched.items() if m < self.n]


class StopSignals:
    """SIGINT and SIGTERM only set a flag and count (no KeyboardInterrupt, rclpy's handlers off): the
    player stops between two publications, so the count it prints is what it published. (common's
    StopSignals imports the model, numba included: too slow a start for a player.)"""

    def __init__(self) -> None:
        import signal
        self.signals = 0
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, self._handle)

    @property
    def requested(self) -> bool:
        return self.signals > 0

    def _handle(self, _signum, _frame) -> None:
        self.signals += 1

    @staticmethod
    def ignore_sigint() -> None:
        """For the teardown (bounded by teardown.bounded_teardown): a SIGINT in the interpreter's exit
        would kill the process (exit -2)."""
        import signal
        signal.signal(signal.SIGINT, signal.SIG_IGN)


class PlayError(Exception):
    """A bag this installation cannot play (the message says why)."""


def wanted_topics(a: argparse.Namespace) -> set[str] | None:
    """--topics as absolute names (None: every topic of the bag)."""
    return {t if t.startswith('/') else '/' + t for t in a.topics} if a.topics else None


def load(a: argparse.Namespace):
    """(bag, messages to play, t0: bag time of the start in ns); PlayError if there is nothing to play."""
    try:
        bag = open_bag(a.bag, strict=not a.keep_going)
    except BagError as exc:
        raise PlayError(str(exc)) from None
    for p in bag.problems:
        print(f'bag_player: warning: {p}; playing what was read', file=sys.stderr)
    msgs = bag.messages(wanted_topics(a))
    if not msgs:
        raise PlayError(f'nothing to play in {a.bag}')
    t0 = msgs[0].log_time + int(a.start_offset * 1e9)
    return bag, [m for m in msgs if m.log_time >= t0], t0


def make_publishers(node, bag, topics: set[str] | None, clock_hz: float):
    """({topic: publisher}, {topic: type}, /clock publisher or None); PlayError for a type this
    installation cannot publish. /clock is reliable, keep last 1: each sample then carries Fast DDS's
    heartbeat, so a reliable subscriber acknowledges it at once (with a deeper history, only at the
    writer's periodic heartbeat, every 3 s)."""
    from rosgraph_msgs.msg import Clock
    pubs, types = {}, {}
    for topic, (msgtype, offered) in bag.topics.items():
        if topics is not None and topic not in topics:
            continue
        try:
            pubs[topic] = node.create_publisher(message_class(msgtype), topic, qos_profile(offered))
        except (ImportError, AttributeError, ValueError) as exc:
            raise PlayError(f'{bag.directory}: topic {topic} has type {msgtype!r} that this installation '
                            f'cannot publish ({exc})') from None
        types[topic] = msgtype
    clock_pub = node.create_publisher(Clock, '/clock', 1) if clock_hz > 0 else None
    return pubs, types, clock_pub


def _no_wait():
    from rclpy.duration import Duration
    return Duration(nanoseconds=0)


class Player:
    """One run of the player: the pre-roll, the playing (once or looped), the wait for acknowledgements.

    ``stop.requested`` (StopSignals: SIGINT and SIGTERM only set it) ends the pre-roll or the
    playing between two publications, so ``count`` is always the number of messages published.
    ``now``/``sleep`` (s) are time.monotonic/time.sleep but for tests.
    """

    def __init__(self, node, pubs: dict, types: dict[str, str], clock_pub, msgs: list, t0: int,
                 a: argparse.Namespace, stop, *, now=time.monotonic, sleep=time.sleep) -> None:
        self.node, self.pubs, self.clock_pub = node, pubs, clock_pub
        self.msgs, self.t0, self.a, self.stop, self.now, self.sleep = msgs, t0, a, stop, now, sleep
        self.period = 1.0 / a.clock if clock_pub is not None else None      # s between two /clock
        self.waited = dict(pubs, **({'/clock': clock_pub} if clock_pub is not None else {}))
        self.types = dict(types, **{'/clock': 'rosgraph_msgs/msg/Clock'})
        self.count = 0                      # messages published
        self.errors: list[float] = []       # s: each publication's lateness against its recorded time
        self.next_clock = 0.0               # monotonic s of the next /clock
        self.start_time_sent: float | None = None   # monotonic s of the last start time on /clock (pre-roll)

    def run(self) -> int:
        """Pre-roll, play, wait for the acknowledgements; the exit status."""
        rc = self.preroll()
        if rc is not None:
            return rc
        self.play()
        self.wait_for_acks()
        return 0

    # the pre-roll
    def preroll(self) -> int | None:
        """Until the subscribers are ready (None: play), or 1 when --wait-for-subscribers fails within
        --wait-timeout, or 0 when stopped by a signal."""
        pre = Preroll(self.a.wait_for_subscribers, self.a.discovery, self.a.delay, self.now())
        while not self.stop.requested:
            now = self.now()
            matched = {t: p.get_subscription_count() for t, p in self.waited.items()}
            shown = {t: compatible_subscriptions(self.node, t, p, self.types[t]) for t, p in self.waited.items()}
            missing = pre.missing(shown, matched, now)
            if pre.ready(missing, now) and self.start_time_received(pre.last_change):
                return None
            if now - pre.start >= self.a.wait_timeout:
                return self.timed_out(pre, matched, missing)
            self.idle()
        return 0

    def start_time_received(self, since: float) -> bool:
        """Every reliable /clock subscription acknowledged a start time published after ``since`` (s):
        it has matched us on its side too and has the bag's start time before the first message."""
        if self.clock_pub is None:
            return True
        return self.start_time_sent is not None and self.start_time_sent >= since \
            and self.clock_pub.wait_for_all_acked(_no_wait())

    def idle(self) -> None:
        """One pre-roll round (10 ms at most): the start time on /clock at --clock Hz, except while a
        reliable subscription has yet to acknowledge the last one (a new one would replace it)."""
        now = self.now()
        if self.clock_pub is not None and now >= self.next_clock and \
                (self.start_time_sent is None or self.clock_pub.wait_for_all_acked(_no_wait())):
            self.publish_clock(self.t0)
            self.start_time_sent = now
            self.next_clock = next_tick(self.next_clock, self.period, now)
        self.sleep(min(0.01, self.period) if self.period else 0.01)

    def timed_out(self, pre: Preroll, matched: dict[str, int], missing: list[str]) -> int | None:
        """--wait-timeout reached: 1 with an error if N subscriptions are missing, else a warning and play."""
        if short := pre.short_of_n(matched):
            print(f'bag_player: error: no {self.a.wait_for_subscribers} subscription(s) within '
                  f'{self.a.wait_timeout:g} s on {", ".join(short)}', file=sys.stderr)
            return 1
        if missing:
            print(f'bag_player: warning: after {self.a.wait_timeout:g} s, subscriptions the graph shows are '
                  f'not matched on {", ".join(missing)}; playing', file=sys.stderr)
        return None

    # the playing
    def play(self) -> None:
        """The messages at their recorded times / --rate, once, or again and again with --loop."""
        while self.play_once() and self.a.loop:
            pass

    def play_once(self) -> bool:
        """One pass over the messages; False if stopped by a signal."""
        start = self.next_clock = self.now()
        for m in self.msgs:
            due = start + (m.log_time - self.t0) * 1e-9 / self.a.rate
            if not self.wait_until(due, start):
                return False
            self.pubs[m.topic].publish(m.data)
            self.count += 1
            self.errors.append(self.now() - due)
        return not self.stop.requested

    def wait_until(self, due: float, start: float) -> bool:
        """Until monotonic time ``due`` (s), publishing /clock (the bag's time since ``start``) on its
        grid; False if stopped by a signal first."""
        while not self.stop.requested:
            now = self.now()
            if self.clock_pub is not None and now >= self.next_clock:
                self.publish_clock(self.t0 + int((now - start) * self.a.rate * 1e9))
                self.next_clock = next_tick(self.next_clock, self.period, now)
            if now >= due:
                return True
            self.sleep(sleep_time(now, due, self.next_clock if self.clock_pub is not None else None))
        return False

    def publish_clock(self, bag_ns: int) -> None:
        from rosgraph_msgs.msg import Clock
        c = Clock()
        c.clock.sec, c.clock.nanosec = divmod(bag_ns, 1_000_000_000)
        self.clock_pub.publish(c)

    # the end
    def wait_for_acks(self, timeout: float = ACK_TIMEOUT) -> None:
        """Until the subscribers have acknowledged every message, at most ``timeout`` s, or until one
        more signal (a second Ctrl-C leaves at once)."""
        from rclpy.duration import Duration
        signals, end = self.stop.signals, self.now() + timeout
        for p in self.waited.values():
            while not p.wait_for_all_acked(Duration(nanoseconds=int(1e9 * max(0.0, min(0.1, end - self.now()))))):
                if self.stop.signals > signals or self.now() >= end:
                    return

    def report(self) -> str | None:
        """The closing line: messages played, timing error (ms); None if nothing was played."""
        if not self.errors:
            return None
        e = np.array(self.errors) * 1e3
        return (f'played {self.count} messages of {len(self.pubs)} topic(s) from {self.a.bag}; timing error '
                f'median {np.median(e):.3f} ms, p99 {np.percentile(e, 99):.3f} ms')


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv if argv is None else argv
    ros_at = argv.index('--ros-args') if '--ros-args' in argv else len(argv)
    a = parse(argv[1:ros_at])
    try:
        bag, msgs, t0 = load(a)
    except PlayError as exc:
        print(f'bag_player: error: {exc}', file=sys.stderr)
        return 1
    stop = StopSignals()
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    try:
        rclpy.init(args=['bag_player', *argv[ros_at:]], signal_handler_options=SignalHandlerOptions.NO)
    except Exception as exc:                 # rcl's argument parsing (RCLError): one line, not a traceback
        print(f'bag_player: error: {str(exc).splitlines()[0]}', file=sys.stderr)
        return 1
    node = rclpy.create_node('bag_player')
    player = None
    try:
        player = Player(node, *make_publishers(node, bag, wanted_topics(a), a.clock), msgs, t0, a, stop)
        rc = player.run()
    except PlayError as exc:
        print(f'bag_player: error: {exc}', file=sys.stderr)
        rc = 1
    finally:
        stop.ignore_sigint()
        shut_down(node)
    if player is not None and (line := player.report()):
        print(line)
    return rc


if __name__ == '__main__':
    sys.exit(main())

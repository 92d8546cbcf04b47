"""bag_player: replay a rosbag2 MCAP bag with its recorded timing.

    bag_player DIR [--rate R] [--loop] [--topics T ...] [--clock HZ] [--start-offset S]
               [--delay S] [--discovery S] [--wait-for-subscribers N] [--wait-timeout S] [--keep-going]

Publishes the serialized messages as recorded (no deserialization), each topic with the QoS its
publishers offered, at the recorded times scaled by 1/--rate; publishes /clock (rosgraph_msgs/Clock,
the bag's time) at --clock Hz when asked, from the start of the pre-roll on (so that sim-time nodes
have the bag's start time before its first message); exits when done, or loops. Before the last
publishers go, it waits until their messages are acknowledged (reliable subscriptions).

The pre-roll, so that subscribers that are already running lose nothing to discovery: the player
watches the ROS graph for at least --discovery s (default 3 s, one announcement period of Fast
DDS's discovery, within which every participant already running makes itself known to a newcomer;
0 with --wait-for-subscribers) and waits until every QoS-compatible subscription the graph shows on
a played topic (and on /clock, with --clock) is matched, and at least N with --wait-for-subscribers
N; it plays once that has held, with nothing newly matched, for --delay s (the subscribers' side of
discovery settles) and every reliable /clock subscriber has received the start time.
--wait-timeout bounds the pre-roll: N subscriptions missing then is an error (exit 1); a
subscription the graph shows that never matches is a warning, and the player plays.

A damaged bag is an error naming the file and the problem; --keep-going plays what can be read.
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


DISCOVERY = 3.0          # s: Fast DDS's participant announcement period (leaseDuration_announcementperiod)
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


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv if argv is None else argv
    ros_at = argv.index('--ros-args') if '--ros-args' in argv else len(argv)
    a = parse(argv[1:ros_at])
    try:
        bag = open_bag(a.bag, strict=not a.keep_going)
    except BagError as exc:
        print(f'bag_player: error: {exc}', file=sys.stderr)
        return 1
    for p in bag.problems:
        print(f'bag_player: warning: {p}; playing what was read', file=sys.stderr)
    topics = {t if t.startswith('/') else '/' + t for t in a.topics} if a.topics else None
    msgs = bag.messages(topics)
    if not msgs:
        print(f'bag_player: nothing to play in {a.bag}', file=sys.stderr)
        return 1
    t0 = msgs[0].log_time + int(a.start_offset * 1e9)
    msgs = [m for m in msgs if m.log_time >= t0]

    import rclpy
    from rclpy.duration import Duration
    from rclpy.executors import ExternalShutdownException
    from rosgraph_msgs.msg import Clock

    rclpy.init(args=['bag_player', *argv[ros_at:]])
    node = rclpy.create_node('bag_player')
    pubs = {}
    for topic, (msgtype, offered) in bag.topics.items():
        if topics is not None and topic not in topics:
            continue
        try:
            pubs[topic] = node.create_publisher(message_class(msgtype), topic, qos_profile(offered))
        except (ImportError, AttributeError, ValueError) as exc:
            print(f'bag_player: error: {bag.directory}: topic {topic} has type {msgtype!r} that this '
                  f'installation cannot publish ({exc})', file=sys.stderr)
            shut_down(node)
            return 1
    clock_pub = node.create_publisher(Clock, '/clock', 10) if a.clock > 0 else None
    errors: list[float] = []
    count = 0

    def publish(pub, msg) -> None:
        """pub.publish(msg); a SIGINT that shut the context down in between ends the playing."""
        try:
            pub.publish(msg)
        except Exception:                  # RCLError: the publisher's context is invalid
            if rclpy.ok():
                raise
            raise ExternalShutdownException() from None

    def publish_clock(bag_ns: int) -> None:
        c = Clock()
        c.clock.sec, c.clock.nanosec = divmod(bag_ns, 1_000_000_000)
        publish(clock_pub, c)

    def idle(seconds: float) -> None:
        """Before the first message: sim-time subscribers get the bag's start time first."""
        if clock_pub is not None:
            publish_clock(t0)
        time.sleep(min(seconds, 1.0 / a.clock if clock_pub is not None else 1.0))

    try:
        waited = dict(pubs, **({'/clock': clock_pub} if clock_pub is not None else {}))
        types = {t: bag.topics[t][0] for t in pubs} | {'/clock': 'rosgraph_msgs/msg/Clock'}
        pre = Preroll(a.wait_for_subscribers, a.discovery, a.delay, time.monotonic())
        acked_before = False
        while True:
            now = time.monotonic()
            shown = {t: compatible_subscriptions(node, t, p, types[t]) for t, p in waited.items()}
            matched = {t: p.get_subscription_count() for t, p in waited.items()}
            missing = pre.missing(shown, matched, now)
            # a reliable /clock subscriber that acknowledged has matched us on its side too; acknowledged
            # twice in a row, it has received the start time published in between
            acked = clock_pub is None or clock_pub.wait_for_all_acked(Duration(seconds=0))
            if pre.ready(missing, now) and acked and acked_before:
                break
            acked_before = acked
            if now - pre.start >= a.wait_timeout:
                if short := pre.short_of_n(matched):
                    print(f'bag_player: error: no {a.wait_for_subscribers} subscription(s) within '
                          f'{a.wait_timeout:g} s on {", ".join(short)}', file=sys.stderr)
                    return 1
                if missing:
                    print(f'bag_player: warning: after {a.wait_timeout:g} s, subscriptions the graph shows are '
                          f'not matched on {", ".join(missing)}; playing', file=sys.stderr)
                break
            idle(0.01)
        while True:
            start = time.monotonic()
            next_clock = start
            for m in msgs:
                due = start + (m.log_time - t0) * 1e-9 / a.rate
                while True:
                    now = time.monotonic()
                    if clock_pub is not None and now >= next_clock:
                        publish_clock(t0 + int((now - start) * a.rate * 1e9))
                        next_clock = next_tick(next_clock, 1.0 / a.clock, now)
                    if now >= due:
                        break
                    time.sleep(sleep_time(now, due, next_clock if clock_pub else None))
                publish(pubs[m.topic], m.data)
                errors.append(time.monotonic() - due)
                count += 1
                if not rclpy.ok():
                    raise ExternalShutdownException()
            if not a.loop:
                break
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        acked_by = time.monotonic() + ACK_TIMEOUT    # the last messages reach the subscribers before we go
        for p in [*pubs.values(), *([clock_pub] if clock_pub is not None else [])]:
            try:
                p.wait_for_all_acked(Duration(nanoseconds=max(0, int((acked_by - time.monotonic()) * 1e9))))
            except Exception:  # noqa: BLE001 - the context is already shut down (Ctrl-C): nothing to wait for
                break
        shut_down(node)
    e = np.array(errors) * 1e3
    if len(e):
        print(f'played {count} messages of {len(pubs)} topic(s) from {a.bag}; timing error median '
              f'{np.median(e):.3f} ms, p99 {np.percentile(e, 99):.3f} ms')
    return 0


if __name__ == '__main__':
    sys.exit(main())

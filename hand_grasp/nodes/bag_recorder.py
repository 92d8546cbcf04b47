"""bag_recorder: record topics to a rosbag2 MCAP bag (serialized messages, QoS matched to the publishers).

    bag_recorder -o DIR [--topics T ...] [--all] [--max-duration S] [--max-size BYTES]
                 [--compression none|zstd|lz4] [--flush-interval S]
    bag_recorder --repair DIR

Finalizes the bag on SIGINT and SIGTERM; closes and writes a chunk at least every --flush-interval
seconds, so that after SIGKILL the .mcap reads back up to its last complete chunk (then
`bag_recorder --repair DIR` rewrites its summary, indexes and metadata.yaml). Prints, at exit, the
messages received and written per topic, and any loss: messages received but not written, and,
for a topic with a single publisher, the samples the transport dropped (gaps in the publication
sequence numbers). Exits 1 on any loss or write error.
"""
from __future__ import annotations

import argparse
import sys
import time

from hand_grasp.bag.format import BagError, BagWriter, repair
from hand_grasp.bag.msgtypes import message_class

DEFAULT_TOPICS = ['actuator_force', 'joint_states', 'contact_forces', 'grasp_stability', '/diagnostics']


def qos_dict(profile) -> dict:
    """rclpy QoSProfile -> rosbag2 v9 metadata layout."""
    def dur(d):
        return {'sec': d.nanoseconds // 1_000_000_000, 'nsec': d.nanoseconds % 1_000_000_000}
    name = lambda e: e.name.lower()  # noqa: E731
    return {'history': name(profile.history), 'depth': int(profile.depth), 'reliability': name(profile.reliability),
            'durability': name(profile.durability), 'deadline': dur(profile.deadline),
            'lifespan': dur(profile.lifespan), 'liveliness': name(profile.liveliness),
            'liveliness_lease_duration': dur(profile.liveliness_lease_duration),
            'avoid_ros_namespace_conventions': bool(profile.avoid_ros_namespace_conventions)}


def parse(argv: list[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog='bag_recorder', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('-o', '--output', help='bag directory to create (must not exist or be empty)')
    ap.add_argument('--topics', nargs='+', default=None, help=f'topics (default: {" ".join(DEFAULT_TOPICS)})')
    ap.add_argument('--all', action='store_true', help='every topic discovered')
    ap.add_argument('--max-duration', type=float, default=0.0, help='s per file before splitting (0: none)')
    ap.add_argument('--max-size', type=int, default=0, help='bytes per file before splitting (0: none)')
    ap.add_argument('--compression', choices=('none', 'zstd', 'lz4'), default='none', help='chunk compression')
    ap.add_argument('--flush-interval', type=float, default=1.0, help='s between chunk write-throughs (> 0)')
    ap.add_argument('--repair', metavar='DIR', help='repair a bag left by a crash and exit')
    a = ap.parse_args(argv)
    if not a.repair and not a.output:
        ap.error('-o DIR is required (or --repair DIR)')
    if a.flush_interval <= 0:
        ap.error('--flush-interval must be > 0 s')
    return a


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
        writer = BagWriter(a.output, compression=a.compression, max_bytes=a.max_size, max_duration=a.max_duration,
                           flush_interval=a.flush_interval)
    except BagError as exc:
        print(f'bag_recorder: error: {exc}', file=sys.stderr)
        return 1

    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    rclpy.init(args=argv[ros_at:] and ['bag_recorder', *argv[ros_at:]])
    node = rclpy.create_node('bag_recorder')
    wanted = None if a.all else [n if n.startswith('/') else '/' + n for n in (a.topics or DEFAULT_TOPICS)]
    received: dict[str, int] = {}
    written: dict[str, int] = {}
    gaps: dict[str, int] = {}           # samples the transport dropped (publication sequence gaps)
    last_seq: dict[str, int] = {}
    single: dict[str, bool] = {}        # a single publisher: its sequence numbers reveal drops
    subs = {}
    failure: list[str] = []

    def on_message(topic: str, data: bytes, info: dict) -> None:
        received[topic] += 1
        seq = info.get('publication_sequence_number')
        if seq is not None and single[topic]:
            prev = last_seq.get(topic)
            if prev is not None and seq > prev + 1:
                gaps[topic] += seq - prev - 1
            last_seq[topic] = seq
        if failure:
            return
        try:
            writer.write(topic, data, node.get_clock().now().nanoseconds)
            written[topic] += 1
        except BagError as exc:
            failure.append(str(exc))
            node.get_logger().error(f'recording stopped: {exc}')
            rclpy.try_shutdown()

    def discover() -> None:
        for topic, types in node.get_topic_names_and_types():
            if topic in subs or (wanted is not None and topic not in wanted) or len(types) != 1:
                continue
            infos = node.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            rel = all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE for i in infos)
            tl = all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos)
            qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE if rel else ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if tl else DurabilityPolicy.VOLATILE)
            try:
                writer.add_topic(topic, types[0], [qos_dict(i.qos_profile) for i in infos])
                mtype = message_class(types[0])
            except (BagError, ImportError, AttributeError) as exc:
                node.get_logger().warn(f'not recording {topic}: {exc}', once=True)
                subs[topic] = None
                continue
            received[topic] = written[topic] = gaps[topic] = 0
            single[topic] = len(infos) == 1
            subs[topic] = node.create_subscription(mtype, topic, lambda d, i, t=topic: on_message(t, d, i), qos,
                                                   raw=True)
            node.get_logger().info(f'recording {topic} ({types[0]}, {"reliable" if rel else "best effort"})')

    def flush() -> None:
        for topic in list(single):          # sequence numbers are per publisher: only trust a single one
            if single[topic] and node.count_publishers(topic) != 1:
                single[topic] = False
        if failure:
            return
        try:
            writer.maybe_flush()
        except BagError as exc:
            failure.append(str(exc))
            node.get_logger().error(f'recording stopped: {exc}')
            rclpy.try_shutdown()

    node.create_timer(0.1, discover)
    node.create_timer(min(a.flush_interval, 0.25), flush)
    discover()
    started = time.monotonic()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rc = 0
        try:
            meta = writer.close()
        except BagError as exc:
            failure.append(str(exc))
            meta = None
        node.destroy_node()
        rclpy.try_shutdown()
    lost = {t: received[t] - written[t] + gaps[t] for t in received}
    for t in sorted(received):
        print(f'{t}: received {received[t]}, written {written[t]}, lost {lost[t]} '
              f'(dropped in transport: {gaps[t] if single[t] else "unknown, several publishers"})')
    if meta is not None:
        info = meta['rosbag2_bagfile_information']
        print(f'wrote {a.output}: {info["message_count"]} messages, {len(info["files"])} file(s), '
              f'{time.monotonic() - started:.1f} s')
    if failure:
        print(f'bag_recorder: error: {failure[0]}', file=sys.stderr)
        rc = 1
    elif any(lost.values()):
        print(f'bag_recorder: lost {sum(lost.values())} messages', file=sys.stderr)
        rc = 1
    return rc


if __name__ == '__main__':
    sys.exit(main())

"""bag_recorder and bag_player: rosbag2 layout, signals, crash recovery, faults, interop."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from hand_grasp.bag.format import BagError, BagWriter, open_bag, read_metadata_record, repair
from hand_grasp.testing.ros import Collector, executable, ros_env, stop_process, suite_domain
from test_bag_format import sequences

HERE = Path(__file__).resolve().parent
#: what the exit report says of the transport's drops with the default loop (no message info)
NO_INFO = 'not counted: no message info in this loop'
MSG_DIR = HERE.parent / 'msg_defs' / 'msg'


def domain(k: int) -> int:
    """The session's domain for the test numbered k (consecutive tests: different domains)."""
    return suite_domain(k)


def record(tmp_path: Path, k: int, *, rate=1000.0, seconds=2.0, stop=signal.SIGINT, args=(), hold=False,
           before_stop=None, rec_env=None):
    """Recorder + load publisher; once the recorder has acknowledged every message (all are in its queue),
    ``before_stop(bag dir, messages sent)`` if given, then stop the recorder with ``stop``. rec_env:
    more environment of the recorder. Returns (bag dir, recorder output, sent, recorder exit code)."""
    out = tmp_path / f'bag{k}'
    env = ros_env(domain(k))
    rec = subprocess.Popen([executable('bag_recorder'), '-o', str(out), '--topics', 'joint_states', 'contact_forces',
                            *args], env=dict(env, **(rec_env or {})), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True)
    penv = dict(env, HOLD='1') if hold else env
    pub = subprocess.Popen([sys.executable, str(HERE / 'ros_load_publisher.py'), str(rate), str(seconds)],
                           env=penv, stdout=subprocess.PIPE, text=True)
    line = pub.stdout.readline().split()
    try:
        sent = (int(line[1]), int(line[2]), float(line[3]), float(line[4]))
        if before_stop is not None:
            before_stop(out, sent[0] + sent[1])
    finally:
        rec.send_signal(stop)
        try:
            text = rec.communicate(timeout=30)[0]
        finally:
            stop_process(pub)
    return out, text, sent, rec.returncode


class Lines:
    """The output of a running process, read line by line in a thread (so a test can wait for a line)."""

    def __init__(self, proc: subprocess.Popen) -> None:
        import threading
        self.proc, self.lines, self._cv = proc, [], threading.Condition()
        self._thread = threading.Thread(target=self._read, daemon=True)
        self._thread.start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            with self._cv:
                self.lines.append(line)
                self._cv.notify_all()
        with self._cv:
            self.lines.append(None)          # end of output
            self._cv.notify_all()

    def wait_for(self, text: str, timeout: float = 60.0) -> bool:
        """Until a line containing ``text`` was printed (False: the output ended or ``timeout`` s passed)."""
        with self._cv:
            return self._cv.wait_for(lambda: any(text in ln for ln in self.lines if ln) or None in self.lines,
                                     timeout) and any(text in ln for ln in self.lines if ln)

    def text(self, timeout: float = 30.0) -> str:
        """Everything printed, once the process has exited."""
        self.proc.wait(timeout)
        self._thread.join(timeout)
        return ''.join(ln for ln in self.lines if ln)


def decode_all(bag_dir: Path) -> int:
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    ts = get_typestore(Stores.ROS2_JAZZY)
    for f in sorted(MSG_DIR.glob('*.msg')):
        ts.register(get_types_from_msg(f.read_text(), f'hand_grasp_msgs/msg/{f.stem}'))
    n = 0
    with AnyReader([bag_dir], default_typestore=ts) as r:
        for c, _, raw in r.messages():
            r.deserialize(raw, c.msgtype)
            n += 1
    return n


def type_hash(pkg: str, name: str) -> str:
    """RIHS01 hash of a message type, from the type description rosidl installed with it."""
    import json

    from ament_index_python.packages import get_package_share_directory
    d = json.loads((Path(get_package_share_directory(pkg)) / 'msg' / f'{name}.json').read_text())
    return next(h['hash_string'] for h in d['type_hashes'] if h['type_name'] == f'{pkg}/msg/{name}')


@pytest.mark.parametrize('stop', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_record_under_load_finalizes_on_signal_with_no_loss(tmp_path, stop):
    began = time.time_ns()
    out, text, (nj, nc, _, _), rc = record(tmp_path, 0 if stop == signal.SIGINT else 1, rate=2000.0, stop=stop)
    ended = time.time_ns()
    assert rc == 0, text
    # the default loop (bag_recorder.EventsLoop) has no message info: no transport drops counted
    for topic, n in (('/joint_states', nj), ('/contact_forces', nc)):
        assert f'{topic}: received {n}, written {n}, lost 0 (dropped in transport: {NO_INFO})' in text, text
    meta = yaml.safe_load((out / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['version'] == 9 and meta['storage_identifier'] == 'mcap' and meta['message_count'] == nj + nc
    topics = {t['topic_metadata']['name']: t for t in meta['topics_with_message_count']}
    assert topics['/joint_states']['message_count'] == nj
    assert topics['/contact_forces']['topic_metadata']['type'] == 'hand_grasp_msgs/msg/ContactForces'
    assert topics['/joint_states']['topic_metadata']['serialization_format'] == 'cdr'
    assert topics['/joint_states']['topic_metadata']['offered_qos_profiles'][0]['reliability'] == 'reliable'
    assert meta['relative_file_paths'] == [f'{out.name}_0.mcap'] and meta['duration']['nanoseconds'] > 0
    for topic, pkg, name in (('/joint_states', 'sensor_msgs', 'JointState'),
                             ('/contact_forces', 'hand_grasp_msgs', 'ContactForces')):
        assert topics[topic]['topic_metadata']['type_description_hash'] == type_hash(pkg, name)
    # the MCAP file: ros2 profile, ros2msg schemas with dependencies, cdr, summary, embedded metadata
    from mcap.reader import make_reader
    with open(out / f'{out.name}_0.mcap', 'rb') as fh:
        r = make_reader(fh)
        assert r.get_header().profile == 'ros2'
        s = r.get_summary()
        assert s.statistics.message_count == nj + nc and s.statistics.chunk_count >= 2 and s.chunk_indexes
        schema = {x.name: x for x in s.schemas.values()}['hand_grasp_msgs/msg/ContactForces']
        assert schema.encoding == 'ros2msg' and b'MSG: hand_grasp_msgs/FingerContact' in schema.data
        assert all(c.message_encoding == 'cdr' for c in s.channels.values())
    assert 'serialized_metadata' in read_metadata_record(out / f'{out.name}_0.mcap')
    # each record's MCAP sequence is its index in its topic
    assert sequences(out) == {'/joint_states': list(range(nj)), '/contact_forces': list(range(nc))}
    # stamps as rosbag2 writes them: the node's clock at reception (the default loop: publish time =
    # log time, no message info), on this host's clock while the test ran
    with open(out / f'{out.name}_0.mcap', 'rb') as fh:
        stamps = [(m.log_time, m.publish_time) for _, _, m in make_reader(fh).iter_messages()]
    assert all(began < pub == log < ended for log, pub in stamps)
    assert len({pub for _, pub in stamps}) > 0.9 * len(stamps)
    # interop: every message decodes with rosbags and with mcap-ros2-support
    assert decode_all(out) == nj + nc
    from mcap_ros2.reader import read_ros2_messages
    assert sum(1 for _ in read_ros2_messages(str(out / f'{out.name}_0.mcap'))) == nj + nc


@pytest.mark.parametrize('loop', ['waitset', 'executor'])
def test_the_loops_with_message_info_stamp_reception_and_source_times(tmp_path, loop):
    """HAND_GRASP_RECORDER_LOOP=waitset (rclpy's implementation module) or =executor (rclpy's
    SingleThreadedExecutor; slower, docs/testing.md says how much), message info in the callbacks:
    at a pace both keep, nothing lost, the transport's drops counted, every message written with its
    DDS reception time (log) and the publisher's source time (publish), each topic's sequence."""
    began = time.time_ns()
    out, text, (nj, nc, _, _), rc = record(tmp_path, 18, rate=300.0, seconds=1.0,
                                           rec_env={'HAND_GRASP_RECORDER_LOOP': loop})
    ended = time.time_ns()
    assert rc == 0, text
    assert f'/joint_states: received {nj}, written {nj}, lost 0 (dropped in transport: 0)' in text, text
    assert f'/contact_forces: received {nc}, written {nc}, lost 0 (dropped in transport: 0)' in text, text
    assert sequences(out) == {'/joint_states': list(range(nj)), '/contact_forces': list(range(nc))}
    from mcap.reader import make_reader
    with open(out / f'{out.name}_0.mcap', 'rb') as fh:
        stamps = [(m.log_time, m.publish_time) for _, _, m in make_reader(fh).iter_messages()]
    assert len(stamps) == nj + nc and all(began < pub < log < ended for log, pub in stamps)


def test_an_unknown_recorder_loop_is_refused_before_anything_is_written(tmp_path):
    r = subprocess.run([executable('bag_recorder'), '-o', str(tmp_path / 'x')], capture_output=True, text=True,
                       timeout=60, env=dict(ros_env(domain(19)), HAND_GRASP_RECORDER_LOOP='fast'))
    assert r.returncode == 1 and "HAND_GRASP_RECORDER_LOOP: one of events, waitset, executor (got 'fast')" in r.stderr
    assert not (tmp_path / 'x').exists()


def _on_disk(bag_dir: Path, n: int, timeout: float = 60.0) -> None:
    """Until the bag's files read back ``n`` messages (complete chunks only), at most ``timeout`` s."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            if len(open_bag(bag_dir, strict=False).messages()) >= n:
                return
        except BagError:
            pass                                 # the file's header is not written yet
        time.sleep(0.1)
    raise AssertionError(f'{n} messages not written through to {bag_dir} within {timeout:g} s')


def test_sigkill_keeps_what_was_written_through_and_repair_rebuilds(tmp_path):
    """The recorder writes its chunks through without being stopped (every --flush-interval; the
    chunk size alone, 1 MiB, would hold all of them in memory); SIGKILL then loses none of them."""
    out, text, (nj, nc, t0, t1), rc = record(tmp_path, 2, rate=500.0, seconds=3.0, stop=signal.SIGKILL,
                                             args=('--flush-interval', '0.5'), hold=True, before_stop=_on_disk)
    assert rc == -signal.SIGKILL
    assert not (out / 'metadata.yaml').exists()
    with pytest.raises(BagError, match='metadata.yaml: missing'):
        open_bag(out)
    partial = open_bag(out, strict=False)
    assert partial.problems and ('no summary' in partial.problems[0] or 'truncated' in partial.problems[0])
    r = subprocess.run([executable('bag_recorder'), '--repair', str(out)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    bag = open_bag(out)                           # strict: now complete
    assert len(bag.messages()) == nj + nc
    assert decode_all(out) == nj + nc
    assert list(out.glob('*.damaged'))


def test_split_by_size(tmp_path):
    out, text, (nj, nc, _, _), rc = record(tmp_path, 3, rate=500.0, seconds=1.5, args=('--max-size', '60000'))
    assert rc == 0, text
    meta = yaml.safe_load((out / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert len(meta['relative_file_paths']) >= 2
    assert meta['relative_file_paths'][1] == f'{out.name}_1.mcap'
    from mcap.reader import make_reader
    for name in meta['relative_file_paths']:          # every topic in every file, as rosbag2 splits
        with open(out / name, 'rb') as fh:
            topics = {c.topic for c in make_reader(fh).get_summary().channels.values()}
        assert topics == {'/joint_states', '/contact_forces'}
    assert sum(f['message_count'] for f in meta['files']) == nj + nc == meta['message_count']
    assert len(open_bag(out).messages()) == nj + nc
    assert decode_all(out) == nj + nc


def test_split_by_duration(tmp_path):
    out, text, (nj, nc, _, _), rc = record(tmp_path, 8, rate=500.0, seconds=2.0, args=('--max-duration', '0.5'))
    assert rc == 0, text
    meta = yaml.safe_load((out / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    n = len(meta['files'])
    assert n >= 4 and meta['relative_file_paths'] == [f'{out.name}_{i}.mcap' for i in range(n)]
    assert all(f['duration']['nanoseconds'] <= 0.5e9 for f in meta['files'])
    starts = [f['starting_time']['nanoseconds_since_epoch'] for f in meta['files']]
    assert starts == sorted(starts) and starts[-1] - starts[0] >= 1.4e9
    assert sum(f['message_count'] for f in meta['files']) == nj + nc == meta['message_count']
    assert decode_all(out) == nj + nc


@pytest.mark.parametrize('compression', ['zstd', 'lz4'])
def test_chunk_compression_is_inside_the_storage(tmp_path, compression):
    # rosbag2's compression_format/mode mean its own per-message or per-file compression: a bag with
    # compressed MCAP chunks declares neither, or ros2 bag play would decompress the CDR again
    bag = _small_bag(tmp_path, compression=compression)
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['compression_format'] == '' and meta['compression_mode'] == ''
    from mcap.reader import make_reader
    with open(bag / 'b_0.mcap', 'rb') as fh:
        s = make_reader(fh).get_summary()
    assert s.chunk_indexes and {c.compression for c in s.chunk_indexes} == {compression}
    assert decode_all(bag) == 200 and len(open_bag(bag).messages()) == 200


def _small_bag(tmp_path: Path, name='b', n=200, compression='none') -> Path:
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_JAZZY)
    JS, H, T = (ts.types[x] for x in ('sensor_msgs/msg/JointState', 'std_msgs/msg/Header', 'builtin_interfaces/msg/Time'))
    import numpy as np
    w = BagWriter(tmp_path / name, chunk_size=2000, compression=compression)
    w.add_topic('/joint_states', 'sensor_msgs/msg/JointState')
    for i in range(n):
        msg = JS(header=H(stamp=T(sec=i, nanosec=0), frame_id='hand'), name=['a'], position=np.array([float(i)]),
                 velocity=np.array([], float), effort=np.array([], float))
        w.write('/joint_states', bytes(ts.serialize_cdr(msg, 'sensor_msgs/msg/JointState')), 1_000_000_000 + i * 5_000_000)
    w.close()
    return tmp_path / name


def test_damaged_bags_are_clear_errors_never_tracebacks(tmp_path):
    bag = _small_bag(tmp_path)
    mcap = bag / 'b_0.mcap'
    data = bytearray(mcap.read_bytes())
    mid = len(data) // 2
    data[mid:mid + 16] = b'\xff' * 16                 # corrupt a chunk in the middle
    mcap.write_bytes(bytes(data))
    with pytest.raises(BagError, match=r'b_0\.mcap: (corrupt chunk|truncated or damaged)'):
        open_bag(bag)
    r = subprocess.run([executable('bag_player'), str(bag), '--delay', '0'], capture_output=True, text=True,
                       timeout=60, env=ros_env(domain(4)))
    assert r.returncode == 1 and 'b_0.mcap' in r.stderr and 'Traceback' not in r.stderr
    r = subprocess.run([executable('bag_player'), str(bag), '--delay', '0', '--discovery', '0', '--keep-going',
                        '--rate', '100'],
                       capture_output=True, text=True, timeout=60, env=ros_env(domain(4)))
    assert r.returncode == 0 and 'warning' in r.stderr and 'played' in r.stdout, r.stderr
    played = int(r.stdout.split('played ')[1].split()[0])
    assert 0 < played < 200
    # truncated file
    bag2 = _small_bag(tmp_path, 'c')
    m2 = bag2 / 'c_0.mcap'
    m2.write_bytes(m2.read_bytes()[: m2.stat().st_size // 3])
    with pytest.raises(BagError, match=r'c_0\.mcap: truncated'):
        open_bag(bag2)
    # missing directory, missing listed file
    with pytest.raises(BagError, match='no such bag directory'):
        open_bag(tmp_path / 'nope')
    (bag2 / 'c_0.mcap').unlink()
    with pytest.raises(BagError, match='listed in metadata.yaml but missing'):
        open_bag(bag2)


def test_unknown_type_is_reported(tmp_path):
    from mcap.writer import Writer
    d = tmp_path / 'u'
    d.mkdir()
    with open(d / 'u_0.mcap', 'wb') as fh:
        w = Writer(fh)
        w.start(profile='ros2')
        sid = w.register_schema('foo_msgs/msg/Bar', 'ros2msg', b'int32 x')
        cid = w.register_channel('/bar', 'cdr', sid)
        w.add_message(cid, 1, b'\x00\x01\x00\x00\x05\x00\x00\x00', 1)
        w.finish()
    repair(d)                                   # writes metadata.yaml: the type stays unknown
    with pytest.raises(BagError, match=r'unknown message type\(s\) foo_msgs/msg/Bar'):
        open_bag(d, strict=True)
    r = subprocess.run([executable('bag_player'), str(d), '--delay', '0'], capture_output=True, text=True,
                       timeout=60, env=ros_env(domain(5)))
    assert r.returncode == 1 and 'foo_msgs/msg/Bar' in r.stderr and 'Traceback' not in r.stderr


def test_unwritable_output_fails_at_once(tmp_path):
    ro = tmp_path / 'ro'
    ro.mkdir()
    ro.chmod(0o500)
    try:
        if os.access(ro, os.W_OK):            # root ignores the mode: use a path under a file instead
            target = tmp_path / 'afile'
            target.write_text('x')
            out = target / 'bag'
        else:
            out = ro / 'bag'
        # it exits by itself, before any topic is discovered (the timeout only bounds the wait)
        r = subprocess.run([executable('bag_recorder'), '-o', str(out)], capture_output=True, text=True, timeout=60)
        assert r.returncode == 1 and 'cannot create the bag directory' in r.stderr, r.stderr
        assert 'recording' not in r.stderr
    finally:
        ro.chmod(0o700)
    with pytest.raises(BagError, match='not empty'):
        BagWriter(tmp_path)


def test_bag_written_by_rosbags_plays_with_bag_player(tmp_path):
    import numpy as np
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_JAZZY)
    JS, H, T = (ts.types[x] for x in ('sensor_msgs/msg/JointState', 'std_msgs/msg/Header', 'builtin_interfaces/msg/Time'))
    d = tmp_path / 'rb'
    n = 50
    with Writer(d, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        conn = w.add_connection('/joint_states', 'sensor_msgs/msg/JointState', typestore=ts)
        for i in range(n):
            msg = JS(header=H(stamp=T(sec=0, nanosec=i), frame_id='x'), name=['a'], position=np.array([float(i)]),
                     velocity=np.array([], float), effort=np.array([], float))
            w.write(conn, 2_000_000_000 + i * 10_000_000, ts.serialize_cdr(msg, 'sensor_msgs/msg/JointState'))
    dom = domain(6)
    with Collector({'/joint_states': JointState, '/clock': Clock}, domain_id=dom) as c:
        t_start = time.monotonic()
        p = subprocess.Popen([executable('bag_player'), str(d), '--delay', '0.2', '--wait-for-subscribers', '1',
                              '--clock', '50'],
                             env=ros_env(dom), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        assert c.wait(lambda: c.count('/clock') > 0, 60), p.poll()      # its pre-roll has begun
        # issue 18: the pre-roll with --clock took 18-32 s (it waited for two acknowledgements in a row
        # of /clock messages published 10 ms apart, which Fast DDS acknowledges every 3 s); now it ends
        # once the graph has settled for --delay (0.2 s) and the start time is acknowledged
        assert c.wait(lambda: c.count('/joint_states') > 0, 10), c.count('/clock')
        assert c.wait(lambda: p.poll() is not None, 60)    # it exits once we acknowledged everything
        ran = time.monotonic() - t_start
        c.wait(lambda: c.count('/joint_states') >= n, 10)
        c.spin(0.1)
        out, err = p.communicate(timeout=20)
    assert p.returncode == 0, err
    assert [m.position[0] for m in c.messages['/joint_states']] == [float(i) for i in range(n)]
    clock = [m.clock.sec + m.clock.nanosec * 1e-9 for m in c.messages['/clock']]
    # the bag's time, not the wall clock: the start (2.0 s) while waiting (we acknowledged it before the
    # first message), then on with the bag; before its last message (2.49 s) the player published a
    # /clock less than one period (20 ms) older, and no /clock can be ahead of the time it ran
    assert clock and clock[0] == 2.0 and clock == sorted(clock), clock
    assert 2.49 - 0.02 - 1e-9 <= clock[-1] <= 2.0 + ran, (clock[-1], ran)
    assert f'played {n} messages' in out


@pytest.fixture
def tiny_disk(tmp_path):
    """A 256 kB tmpfs (needs root, as on these machines and in CI); skipped where mounting is refused."""
    d = tmp_path / 'tiny'
    d.mkdir()
    r = subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=256k', 'tmpfs', str(d)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f'cannot mount a small tmpfs here: {r.stderr.strip()}')
    yield d
    subprocess.run(['umount', '-l', str(d)], check=False)


def test_full_disk_is_an_error_at_once_and_what_was_written_stays_readable(tiny_disk):
    out = tiny_disk / 'bag'
    env = ros_env(domain(7))
    rec = subprocess.Popen([executable('bag_recorder'), '-o', str(out), '--topics', 'joint_states', 'contact_forces',
                            '--flush-interval', '0.05'], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True)
    # the publisher sends for 10 min unless stopped: far more than the disk holds
    pub = subprocess.Popen([sys.executable, str(HERE / 'ros_load_publisher.py'), '1000', '600'], env=env,
                           stdout=subprocess.PIPE, text=True)
    pub_out = Lines(pub)
    try:
        text = rec.communicate(timeout=120)[0]
        # the recorder stopped on the error by itself, while the publisher was still sending
        still_sending = pub.poll() is None and not any(ln and ln.startswith('sent') for ln in pub_out.lines)
    finally:
        stop_process(pub)
    assert rec.returncode == 1, text
    assert 'No space left on device' in text and 'bag_0.mcap' in text, text
    assert still_sending
    bag = open_bag(out, strict=False)
    # every chunk written before the disk filled: with a chunk every 0.05 s (about 50 kB at this load),
    # what reads back is the disk's 256 kB less the chunk that did not fit and the file's overhead
    assert bag.problems and sum(len(m.data) for m in bag.messages()) > 128_000


def _positions(c: Collector) -> list[int]:
    return [int(m.position[0]) for m in c.messages['/joint_states']]


def test_player_start_offset_skips_the_first_seconds(tmp_path):
    bag = _small_bag(tmp_path)                     # 200 messages 5 ms apart, position i
    dom = domain(9)
    with Collector({'/joint_states': JointState}, domain_id=dom) as c:
        p = subprocess.Popen([executable('bag_player'), str(bag), '--delay', '0.2', '--wait-for-subscribers', '1',
                              '--start-offset', '0.5', '--rate', '4'],
                             env=ros_env(dom), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        out, err = p.communicate(timeout=30)
        assert c.wait(lambda: c.count('/joint_states') >= 100, 10)
        c.spin(0.3)
    assert p.returncode == 0, err
    assert _positions(c) == list(range(100, 200))
    assert 'played 100 messages' in out


def test_player_by_default_loses_nothing_to_listeners_already_running(tmp_path):
    """No option: the player finds the listeners in the graph (Fast DDS can take up to its 3 s
    announcement period to show participants already running), waits until they are matched,
    and before it exits until they have acknowledged every message."""
    bag = _small_bag(tmp_path)                     # 200 messages 5 ms apart, position i
    dom = domain(17)
    with Collector({'/joint_states': JointState}, domain_id=dom, name='listener_a') as la, \
            Collector({'/joint_states': JointState}, domain_id=dom, name='listener_b') as lb:
        la.spin(0.1)
        lb.spin(0.1)
        r = subprocess.run([executable('bag_player'), str(bag)], env=ros_env(dom), capture_output=True, text=True,
                           timeout=120)
        assert r.returncode == 0, r.stderr
        for c in (la, lb):                        # every message is in their queues: take them
            assert c.wait(lambda c=c: c.count('/joint_states') >= 200, 10), (c.count('/joint_states'), r.stderr)
            c.spin(0.1)
    assert _positions(la) == list(range(200)) and _positions(lb) == list(range(200))
    assert 'played 200 messages' in r.stdout


def test_player_preroll_waits_for_what_the_graph_shows_then_settles():
    """The pre-roll's rule without ROS: the graph's subscriptions (at least N) matched, the graph
    watched for --discovery s, nothing new for --delay s."""
    from hand_grasp.nodes.bag_player import Preroll
    pre = Preroll(n=0, discovery=3.0, delay=0.5, start=10.0)
    assert pre.missing({'/a': 0}, {'/a': 0}, 10.0) == []
    assert not pre.ready([], 12.9)                                  # still discovering
    assert pre.missing({'/a': 2}, {'/a': 1}, 13.0) == ['/a']        # the graph shows two, one matched
    assert not pre.ready(['/a'], 14.0)
    assert pre.missing({'/a': 2}, {'/a': 2}, 14.0) == []            # the second one matched at 14.0 s
    assert not pre.ready([], 14.4) and pre.ready([], 14.5)          # then 0.5 s without change
    strict = Preroll(n=1, discovery=0.0, delay=0.2, start=0.0)
    assert strict.missing({'/a': 0}, {'/a': 0}, 0.0) == ['/a'] and strict.short_of_n({'/a': 0}) == ['/a']
    assert strict.missing({'/a': 1}, {'/a': 1}, 1.0) == [] and strict.ready([], 1.25) and not strict.ready([], 1.1)


def test_player_waiting_for_subscribers_gives_up_with_a_clear_error(tmp_path):
    bag = _small_bag(tmp_path)
    r = subprocess.run([executable('bag_player'), str(bag), '--wait-for-subscribers', '1', '--wait-timeout', '1',
                        '--clock', '100'], env=ros_env(domain(14)), capture_output=True, text=True, timeout=30)
    assert r.returncode == 1
    assert 'no 1 subscription(s) within 1 s on' in r.stderr and '/joint_states' in r.stderr, r.stderr
    assert '/clock' in r.stderr and 'Traceback' not in r.stderr


def test_player_loops_until_interrupted(tmp_path):
    bag = _small_bag(tmp_path)                     # 1 s of bag; at --rate 2, a pass every 0.5 s
    dom = domain(10)
    with Collector({'/joint_states': JointState}, domain_id=dom) as c:
        p = subprocess.Popen([executable('bag_player'), str(bag), '--delay', '0.2', '--wait-for-subscribers', '1',
                              '--loop', '--rate', '2'],
                             env=ros_env(dom), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            assert c.wait(lambda: c.count('/joint_states') >= 500, 30), c.count('/joint_states')
        finally:
            p.send_signal(signal.SIGINT)
            out, err = p.communicate(timeout=30)
        assert p.returncode == 0, err
        played = int(out.split('played ')[1].split()[0])
        # it stopped between two publications and waited for our acknowledgements: every message it
        # counted is in our queue, and no other (the count was one short when the signal landed
        # between a publication and its count, issue 18)
        assert c.wait(lambda: c.count('/joint_states') >= played, 10), (c.count('/joint_states'), played)
        c.spin(0.1)
    got = _positions(c)
    assert len(got) == played >= 500
    assert got == (list(range(200)) * (played // 200 + 1))[:played]


@pytest.mark.parametrize('how, loop', [(['--use-sim-time'], 'events'), (['--ros-args', '-p', 'use_sim_time:=true'], 'events'),
                                       (['--use-sim-time'], 'waitset')],
                         ids=['option', 'ros-parameter', 'option-waitset'])
def test_recorder_use_sim_time_stamps_with_the_players_clock(tmp_path, how, loop):
    """The default loop reads the node's clock (on /clock); the wait-set loop looks the /clock up by
    DDS reception time (bag.simclock): both give the bag's own time axis."""
    bag = _small_bag(tmp_path)                     # bag time 1.000 ... 1.995 s
    out = tmp_path / 'sim'
    dom = domain(11)
    env = dict(ros_env(dom), HAND_GRASP_RECORDER_LOOP=loop)
    rec = subprocess.Popen([executable('bag_recorder'), '-o', str(out), '--topics', 'joint_states', *how],
                           env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        t_start = time.monotonic()
        r = subprocess.run([executable('bag_player'), str(bag), '--delay', '0.5', '--wait-for-subscribers', '1',
                            '--clock', '400'], env=env,
                           capture_output=True, text=True, timeout=60)
        ran = time.monotonic() - t_start
        assert r.returncode == 0, r.stderr            # it exited once the recorder acknowledged every message
    finally:
        rec.send_signal(signal.SIGINT)
        text = rec.communicate(timeout=30)[0]
    assert rec.returncode == 0, text
    from rclpy.serialization import deserialize_message
    msgs = open_bag(out).messages()
    assert len(msgs) == 200, text
    stamp = {int(deserialize_message(m.data, JointState).position[0]): m.log_time for m in msgs}
    t = [stamp[i] for i in range(200)]               # by position: the order they were published in
    # the bag's own time axis, not the wall clock: each message is stamped with the last /clock
    # received before it (0 before the first one), so in publication order, and never beyond the
    # bag's start (1.0 s) plus the time the player ran; the SimClock test checks the lookup itself
    assert t == sorted(t) and t[-1] >= 1_000_000_000, (t[:3], t[-3:])
    assert all(x == 0 or 1_000_000_000 <= x <= 1_000_000_000 + ran * 1e9 for x in t), (t[:3], t[-3:], ran)


def test_two_publishers_on_a_topic_give_no_false_loss(tmp_path):
    # publication sequence numbers are per publisher: interleaved, they must not read as drops (the
    # loops with message info count drops from them: the wait-set loop here)
    out = tmp_path / 'two'
    env = dict(ros_env(domain(12)), HAND_GRASP_RECORDER_LOOP='waitset')
    rec = subprocess.Popen([executable('bag_recorder'), '-o', str(out), '--topics', 'joint_states', 'contact_forces'],
                           env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    pubs = [subprocess.Popen([sys.executable, str(HERE / 'ros_load_publisher.py'), '500', '2'], env=env,
                             stdout=subprocess.PIPE, text=True) for _ in range(2)]
    try:
        sent = [p.stdout.readline().split() for p in pubs]      # each after every message was acknowledged
    finally:
        rec.send_signal(signal.SIGINT)
        text = rec.communicate(timeout=30)[0]
        for p in pubs:
            stop_process(p)
    nj, nc = (sum(int(s[k]) for s in sent) for k in (1, 2))
    assert rec.returncode == 0, text
    assert f'/joint_states: received {nj}, written {nj}, lost 0 (dropped in transport: unknown, several publishers)' \
        in text, text
    assert f'/contact_forces: received {nc}, written {nc}, lost 0' in text, text
    assert len(open_bag(out).messages()) == nj + nc


def test_recorder_in_a_namespace_records_its_topics_and_reports_those_that_never_appear(tmp_path):
    """--ros-args -r __ns:=/left: relative names (the default topics, --topics T) resolve in /left; a
    topic asked for that never appears is warned about while waiting and listed at the end."""
    out = tmp_path / 'ns'
    env = ros_env(domain(16))
    rec = subprocess.Popen([executable('bag_recorder'), '-o', str(out), '--topics', 'joint_states', 'contact_forces',
                            'no_such_topic', '/diagnostics', '--ros-args', '-r', '__ns:=/left'],
                           env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    rec_out = Lines(rec)
    # the global topics have a publisher too (it waits for nobody): they must not be recorded
    glob = subprocess.Popen([sys.executable, str(HERE / 'ros_load_publisher.py'), '200', '1', '0'], env=env,
                            stdout=subprocess.PIPE, text=True)
    left = subprocess.Popen([sys.executable, str(HERE / 'ros_load_publisher.py'), '200', '1', '1',
                             '--ros-args', '-r', '__ns:=/left'], env=env, stdout=subprocess.PIPE, text=True)
    try:
        sent = left.stdout.readline().split()          # after the recorder's subscriptions acknowledged all
        assert sent and sent[0] == 'sent', rec_out.lines
        assert rec_out.wait_for('/left/no_such_topic not recorded yet'), rec_out.lines
    finally:
        rec.send_signal(signal.SIGINT)
        text = rec_out.text()
        for p in (glob, left):
            stop_process(p)
    nj, nc = int(sent[1]), int(sent[2])
    assert rec.returncode == 0, text
    assert f'/left/joint_states: received {nj}, written {nj}, lost 0' in text, text
    assert f'/left/contact_forces: received {nc}, written {nc}, lost 0' in text, text
    assert '/left/no_such_topic: not recorded (no publisher seen)' in text, text
    assert '/diagnostics: not recorded (no publisher seen)' in text, text
    assert 'warning: 2 topic(s) asked for were not recorded: /left/no_such_topic, /diagnostics' in text, text
    bag = open_bag(out)
    assert set(bag.topics) == {'/left/joint_states', '/left/contact_forces'}, sorted(bag.topics)
    assert len(bag.messages(['/left/joint_states'])) == nj


def test_all_records_every_discovered_topic(tmp_path):
    out, text, (nj, nc, _, _), rc = record(tmp_path, 13, rate=200.0, seconds=1.0, args=('--all',))
    # record() names two topics; --all makes the recorder take every topic it discovers besides
    assert rc == 0, text
    bag = open_bag(out)
    assert {'/joint_states', '/contact_forces', '/parameter_events'} <= set(bag.topics), sorted(bag.topics)
    counts = {t: 0 for t in bag.topics}
    for m in bag.messages():
        counts[m.topic] += 1
    assert counts['/joint_states'] == nj and counts['/contact_forces'] == nc
    assert bag.topics['/parameter_events'][0] == 'rcl_interfaces/msg/ParameterEvent'


def test_player_clock_schedule_never_sleeps_a_negative_time():
    """A player stalled past several /clock periods (CI seen: next tick 2 periods behind) skips them."""
    from hand_grasp.nodes.bag_player import next_tick, sleep_time
    period = 1 / 400
    assert next_tick(1.0, period, 0.5) == pytest.approx(1.0 + period)       # on time: the next tick
    late = next_tick(1.0, period, 1.0 + 3.5 * period)                         # 3.5 periods late
    assert late == pytest.approx(1.0 + 4 * period)
    assert late > 1.0 + 3.5 * period
    assert next_tick(1.0, period, 1.0 + 3 * period) == pytest.approx(1.0 + 4 * period)
    assert sleep_time(now=2.0, due=1.9, next_clock=1.8) == 0.0               # behind on both: no sleep
    assert sleep_time(now=2.0, due=2.005, next_clock=2.002) == pytest.approx(0.002)
    assert sleep_time(now=2.0, due=2.005, next_clock=None) == pytest.approx(0.005)
    assert sleep_time(now=2.0, due=3.0, next_clock=None) == pytest.approx(0.01)


def test_sim_clock_stamps_by_reception_time_not_by_when_a_batch_is_taken():
    from hand_grasp.bag.simclock import SimClock
    c = SimClock(keep=100)
    assert c.at(5) == 0                                  # before any /clock: 0, as rclpy's sim time
    wall0, sim0 = 1_000_000_000_000, 2_000_000_000
    for k in range(40):                                  # /clock at 400 Hz: 2.5 ms apart, sim = wall - offset
        c.update(wall0 + k * 2_500_000, sim0 + k * 2_500_000)
    # a batch of messages received during those 100 ms, all taken after the last /clock
    for recv in range(wall0, wall0 + 97_500_000, 1_000_000):
        assert 0 <= (recv - wall0 + sim0) - c.at(recv) < 2_500_000
    assert c.at(wall0 - 1) == 0                          # received before the first /clock
    assert c.at(wall0 + 10**9) == sim0 + 39 * 2_500_000  # after the last: the latest
    assert c.at(0) == sim0 + 39 * 2_500_000              # reception time unknown: the latest
    for k in range(40, 200):                             # the history keeps the last 100 readings
        c.update(wall0 + k * 2_500_000, sim0 + k * 2_500_000)
    assert c.at(wall0) == sim0 + 100 * 2_500_000         # older than what is kept: the oldest kept
    c.update(wall0, 5)                                   # a reception stamp out of order is kept in order
    assert c.at(wall0 + 199 * 2_500_000) == 5


def test_recorder_answers_its_parameter_services(tmp_path):
    """Its own wait-set loop also serves the node's services: `ros2 param list /bag_recorder` works
    (with the executor loop, the executor serves them)."""
    from rcl_interfaces.srv import GetParameters, ListParameters
    dom = domain(15)
    rec = subprocess.Popen([executable('bag_recorder'), '-o', str(tmp_path / 'p'), '--topics', 'joint_states'],
                           env=ros_env(dom), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        with Collector({}, domain_id=dom) as c:
            names = c.call(ListParameters, '/bag_recorder/list_parameters', ListParameters.Request(),
                           ready_timeout=20.0).result.names
            assert 'use_sim_time' in names
            v = c.call(GetParameters, '/bag_recorder/get_parameters', GetParameters.Request(names=['use_sim_time']),
                       ready_timeout=20.0)
            assert v.values[0].bool_value is False
    finally:
        rec.send_signal(signal.SIGINT)
        text = rec.communicate(timeout=30)[0]
    assert rec.returncode == 0, text


class _SimTime:
    """Simulated monotonic time (s) for the player's loops: ``sleep`` advances it."""

    def __init__(self, t: float = 100.0) -> None:
        self.t = t

    def now(self) -> float:
        return self.t

    def sleep(self, seconds: float) -> None:
        self.t += seconds


class _FakePub:
    """A reliable publisher, keep last 1, matched with one subscription from ``matched_at`` (s) on,
    which acknowledges a sample ``rtt`` s after it was published; a sample published before the match
    is nobody's (volatile) and counts as acknowledged, as DDS counts it. ``on_publish(n)`` after the
    n-th publication (e.g. a signal)."""

    def __init__(self, clock: _SimTime, matched_at: float, rtt: float = 0.0, on_publish=None) -> None:
        self.clock, self.matched_at, self.rtt, self.on_publish = clock, matched_at, rtt, on_publish
        self.sent: list[tuple[float, object]] = []

    def get_subscription_count(self) -> int:
        return int(self.clock.t >= self.matched_at)

    def publish(self, msg) -> None:
        self.sent.append((self.clock.t, msg))
        if self.on_publish is not None:
            self.on_publish(len(self.sent))

    def acked(self) -> bool:
        if not self.sent or self.sent[-1][0] < self.matched_at:
            return True
        return self.clock.t >= self.sent[-1][0] + self.rtt

    def wait_for_all_acked(self, timeout) -> bool:
        if not self.acked():                       # blocks until acknowledged or the timeout
            self.clock.t = min(self.sent[-1][0] + self.rtt, self.clock.t + timeout.nanoseconds * 1e-9)
        return self.acked()


class _FakeNode:
    def get_subscriptions_info_by_topic(self, topic: str) -> list:
        return []                                  # the graph shows nothing more than what is matched


class _NoSignal:
    signals = 0
    requested = False


def _fake_player(args: list[str], clock: _SimTime, *, matched_at: float, rtt: float, n: int = 200,
                 stop=None, on_publish=None):
    """A Player on fake publishers (``n`` joint_states 5 ms apart from bag time 1 s) and simulated time."""
    from collections import namedtuple

    from hand_grasp.nodes.bag_player import Player, parse
    Msg = namedtuple('Msg', 'topic data log_time')
    msgs = [Msg('/joint_states', i, 1_000_000_000 + i * 5_000_000) for i in range(n)]
    a = parse(['bag', *args])
    js = _FakePub(clock, matched_at, rtt, on_publish)
    clk = _FakePub(clock, matched_at, rtt) if a.clock > 0 else None
    player = Player(_FakeNode(), {'/joint_states': js}, {'/joint_states': 'sensor_msgs/msg/JointState'}, clk,
                    msgs, msgs[0].log_time, a, stop or _NoSignal(), now=clock.now, sleep=clock.sleep)
    return player, js, clk


@pytest.mark.parametrize('rtt', [0.0, 0.005, 0.03, 0.2])
def test_player_preroll_with_clock_ends_a_few_rounds_after_the_graph_settles(rtt):
    """Issue 18: with --clock the pre-roll waited for the /clock publisher to be acknowledged twice in
    a row while publishing a new start time every 10 ms; an acknowledgement slower than that (here
    ``rtt`` s; over Fast DDS with depth 10, 3 s) never let it end before --wait-timeout (30 s). Now it
    ends as soon as the graph has settled (--delay) and a start time published since is acknowledged."""
    clock = _SimTime()
    player, js, clk = _fake_player(['--delay', '0.2', '--wait-for-subscribers', '1', '--clock', '50'], clock,
                                   matched_at=100.5, rtt=rtt)
    assert player.preroll() is None
    settled = 100.5 + 0.2
    assert clock.t <= settled + 2 * (rtt + 0.02) + 0.02, clock.t - settled     # a few rounds, not 30 s
    # ... and never before the subscriber has the start time: one published after the match, acknowledged
    after_match = [t for t, _ in clk.sent if t >= 100.5]
    assert after_match and clock.t >= after_match[-1] + rtt and clock.t >= settled
    assert {(m.clock.sec, m.clock.nanosec) for _, m in clk.sent} == {(1, 0)}     # the bag's start time only
    if rtt == 0.0:                                                              # at --clock Hz meanwhile
        assert len(clk.sent) >= 0.7 * 50 * 0.7


def test_player_preroll_without_clock_ends_once_the_graph_settles():
    clock = _SimTime()
    player, js, clk = _fake_player(['--delay', '0.2', '--wait-for-subscribers', '1'], clock, matched_at=100.5,
                                   rtt=1.0)
    assert clk is None and player.preroll() is None
    assert 100.7 <= clock.t <= 100.7 + 0.02


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
@pytest.mark.parametrize('at', [1, 137, 333])
def test_player_counts_every_message_it_published_whenever_the_signal_lands(sig, at):
    """Issue 18: a SIGINT between a publication and its count printed one message fewer than published
    (`assert 499 >= 500`). Here the signal arrives inside the ``at``-th publication (the worst moment):
    the pass stops after it, and the count is what was published."""
    from hand_grasp.nodes.bag_player import StopSignals
    old = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        stop = StopSignals()
        clock = _SimTime()
        player, js, _ = _fake_player(['--delay', '0', '--wait-for-subscribers', '1', '--loop', '--rate', '10'],
                                     clock, matched_at=0.0, rtt=0.0, stop=stop,
                                     on_publish=lambda n: n == at and signal.raise_signal(sig))
        assert player.run() == 0
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    assert player.count == len(js.sent) == at
    assert f'played {at} messages' in player.report()

"""Bag format tests without ROS that kill mutants test_bag_format.py lets live (./run.sh mutate bag).

The oracles are independent of hand_grasp.bag: rosbags' own rosbag2 reader, mcap's record reader,
and the values the tests wrote themselves."""
from __future__ import annotations

import struct
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml
from mcap.records import Message
from mcap.stream_reader import StreamReader

from hand_grasp.bag import BagError, BagWriter, open_bag, repair
from hand_grasp.bag.metadata import (file_entry, qos_from_yaml, qos_yaml, read_metadata, span, write_metadata)
from hand_grasp.bag.qos import INFINITE, default_qos, is_reliable, is_transient_local, profile_dict
from hand_grasp.bag.reader import file_index, scan_file

T0 = 1_700_000_000_000_000_000


def f64(x: float) -> bytes:
    return b'\x00\x01\x00\x00' + struct.pack('<d', x)


def write_bag(d: Path, n: int = 50, dt: int = 10_000_000, **kw) -> list[tuple[str, int, bytes]]:
    """n messages on /a (Float64), every fifth also one on /b, dt ns apart; returns what was written."""
    w = BagWriter(d, **kw)
    w.add_topic('/a', 'std_msgs/msg/Float64')
    w.add_topic('/b', 'std_msgs/msg/Float64', qos=[default_qos(reliable=False, depth=3)], type_hash='RIHS01_ab')
    w.add_topic('/a', 'std_msgs/msg/String')               # declared again: ignored
    out, t = [], T0
    for i in range(n):
        out.append(('/a', t, f64(i)))
        w.write('/a', f64(i), t, publish_time_ns=t - 5)
        t += dt
        if i % 5 == 4:
            out.append(('/b', t, f64(-i)))
            w.write('/b', f64(-i), t)
            t += dt
    w.close()
    return out


def info(d: Path) -> dict:
    return yaml.safe_load((d / 'metadata.yaml').read_text())['rosbag2_bagfile_information']


def test_rosbags_reads_back_every_message_with_its_topic_time_and_bytes(tmp_path):
    from rosbags.rosbag2 import Reader
    d = tmp_path / 'bag'
    wrote = write_bag(d, max_duration=0.1)
    with Reader(d) as r:
        got = [(c.topic, t, bytes(raw)) for c, t, raw in r.messages()]
        conns = {c.topic: c for c in r.connections}
        assert r.message_count == len(wrote)
    assert got == wrote
    assert conns['/a'].msgtype == 'std_msgs/msg/Float64' and conns['/a'].msgcount == 50
    assert conns['/b'].msgcount == 10 and conns['/b'].digest == 'RIHS01_ab'
    qb = conns['/b'].ext.offered_qos_profiles[0]
    assert qb.depth == 3 and 'best_effort' in str(qb.reliability).lower()


def test_metadata_counts_times_and_files_of_a_split_bag(tmp_path):
    d = tmp_path / 'bag'
    wrote = write_bag(d, max_duration=0.1)
    m = info(d)
    times = [t for _, t, _ in wrote]
    assert m['version'] == 9 and m['storage_identifier'] == 'mcap' and m['ros_distro'] == 'jazzy'
    assert m['message_count'] == len(wrote)
    assert m['starting_time']['nanoseconds_since_epoch'] == min(times)
    assert m['duration']['nanoseconds'] == max(times) - min(times)
    counts = {e['topic_metadata']['name']: e['message_count'] for e in m['topics_with_message_count']}
    assert counts == {'/a': 50, '/b': 10}
    assert m['relative_file_paths'] == [f['path'] for f in m['files']] == [f'bag_{i}.mcap' for i in range(len(m['files']))]
    assert len(m['files']) >= 4
    total = 0
    for f in m['files']:                                   # each entry against the file's own records
        with open(d / f['path'], 'rb') as fh:
            lt = [r.log_time for r in StreamReader(fh).records if isinstance(r, Message)]
        assert f['message_count'] == len(lt) and lt
        assert f['starting_time']['nanoseconds_since_epoch'] == min(lt)
        assert f['duration']['nanoseconds'] == max(lt) - min(lt)
        assert max(lt) - min(lt) <= 0.1e9 + 2 * 10_000_000
        total += len(lt)
    for f in m['files'][:-1]:                              # split only once max_duration has passed
        assert f['duration']['nanoseconds'] >= 0.1e9 - 2 * 10_000_000
    assert total == len(wrote)
    # the writer's metadata() says the same while a bag is still open
    w = BagWriter(tmp_path / 'open')
    w.add_topic('/a', 'std_msgs/msg/Float64')
    w.write('/a', f64(1.0), T0)
    w.write('/a', f64(2.0), T0 + 7)
    mo = w.metadata()['rosbag2_bagfile_information']
    assert mo['message_count'] == 2 and mo['duration']['nanoseconds'] == 7
    assert mo['starting_time']['nanoseconds_since_epoch'] == T0
    w.close()


def test_publish_time_and_sequence_as_written(tmp_path):
    d = tmp_path / 'bag'
    write_bag(d, n=10)
    with open(d / 'bag_0.mcap', 'rb') as fh:
        recs = [r for r in StreamReader(fh).records if isinstance(r, Message)]
    a = [r for r in recs if r.channel_id == recs[0].channel_id]
    assert all(r.publish_time == r.log_time - 5 for r in a) and [r.sequence for r in a] == list(range(10))


def test_split_by_size_keeps_each_file_near_max_bytes(tmp_path):
    d = tmp_path / 'bag'
    write_bag(d, n=400, max_bytes=6000, chunk_size=256)
    m = info(d)
    assert len(m['files']) >= 3 and sum(f['message_count'] for f in m['files']) == 480
    sizes = [(d / f['path']).stat().st_size for f in m['files']]
    assert all(s > 6000 for s in sizes[:-1]), sizes          # a file is split only once past max_bytes
    assert m['files'] == sorted(m['files'], key=lambda f: f['starting_time']['nanoseconds_since_epoch'])


def test_writer_refusals(tmp_path):
    (tmp_path / 'full').mkdir()
    (tmp_path / 'full' / 'x').write_text('x')
    with pytest.raises(BagError, match='not empty'):
        BagWriter(tmp_path / 'full')
    with pytest.raises(BagError, match='compression must be one of none, zstd, lz4'):
        BagWriter(tmp_path / 'c', compression='gzip')
    w = BagWriter(tmp_path / 'u')
    with pytest.raises(BagError, match='unknown message type'):
        w.add_topic('/x', 'no_pkg/msg/Nothing')
    assert '/x' not in w.topics
    w.add_topic('/a', 'std_msgs/msg/Float64')
    w.close()
    assert w.close()['rosbag2_bagfile_information']['message_count'] == 0          # closing twice is harmless
    with pytest.raises(BagError, match='already closed'):
        w.write('/a', f64(0.0), T0)
    with pytest.raises(BagError, match='already closed'):
        w.add_topic('/c', 'std_msgs/msg/Float64')
    m = info(tmp_path / 'u')
    assert [e['topic_metadata']['name'] for e in m['topics_with_message_count']] == ['/a']   # listed, no message
    assert m['duration']['nanoseconds'] == 0 and m['starting_time']['nanoseconds_since_epoch'] == 0


@pytest.mark.parametrize('compression', ['zstd', 'lz4'])
def test_compressed_chunks_read_back(tmp_path, compression):
    d = tmp_path / 'bag'
    wrote = write_bag(d, n=20, compression=compression)
    assert [(m.topic, m.log_time, m.data) for m in open_bag(d).messages()] == wrote


# -- metadata -----------------------------------------------------------------------------------------
def test_file_entry_and_span():
    assert file_entry('x.mcap', None, 0, 0) == {'path': 'x.mcap', 'starting_time': {'nanoseconds_since_epoch': 0},
                                                'duration': {'nanoseconds': 0}, 'message_count': 0}
    assert file_entry('x.mcap', 100, 40, 1)['duration'] == {'nanoseconds': 0}          # never negative
    assert file_entry('x.mcap', 100, 250, 2)['duration'] == {'nanoseconds': 150}
    files = [file_entry('a', 500, 900, 3), file_entry('b', 0, 0, 0), file_entry('c', 1000, 1200, 1)]
    assert span(files) == (500, 700)                       # the empty entry does not pull the start to 0
    assert span([file_entry('b', 0, 0, 0)]) == (0, 0) and span([]) == (0, 0)
    assert span([file_entry('a', 300, 300, 1)]) == (300, 0)


def test_metadata_file_read_and_write(tmp_path):
    assert read_metadata(tmp_path) is None
    write_metadata(tmp_path, {'rosbag2_bagfile_information': {'version': 9}})
    assert read_metadata(tmp_path) == {'rosbag2_bagfile_information': {'version': 9}}
    assert not (tmp_path / 'metadata.yaml.tmp').exists()
    (tmp_path / 'metadata.yaml').write_text('a: [1\n')
    with pytest.raises(BagError, match='not a rosbag2 metadata file'):
        read_metadata(tmp_path)
    (tmp_path / 'metadata.yaml').write_text('other: 1\n')
    with pytest.raises(BagError, match='not a rosbag2 metadata file'):
        read_metadata(tmp_path)
    with pytest.raises(BagError, match='write failed'):
        write_metadata(tmp_path / 'absent', {})


def test_qos_yaml_round_trip():
    q = [default_qos(), default_qos(reliable=False, depth=1)]
    assert qos_from_yaml(qos_yaml(q)) == q
    assert yaml.safe_load(qos_yaml(q))[1]['reliability'] == 'best_effort'
    assert qos_from_yaml('') == [] and qos_from_yaml('a: 1') == [] and qos_from_yaml('null') == []


# -- qos ----------------------------------------------------------------------------------------------
def test_default_qos_is_rosbag2s_layout():
    q = default_qos()
    assert q == {'history': 'keep_last', 'depth': 10, 'reliability': 'reliable', 'durability': 'volatile',
                 'deadline': {'sec': 2147483647, 'nsec': 4294967295},
                 'lifespan': {'sec': 2147483647, 'nsec': 4294967295}, 'liveliness': 'automatic',
                 'liveliness_lease_duration': {'sec': 2147483647, 'nsec': 4294967295},
                 'avoid_ros_namespace_conventions': False}
    q['deadline']['sec'] = 0
    assert INFINITE['sec'] == 2147483647 and default_qos()['deadline']['sec'] == 2147483647   # copies


def test_profile_dict_of_a_qos_profile():
    e = lambda n: SimpleNamespace(name=n)                            # noqa: E731 - as rclpy's enums
    ns = lambda x: SimpleNamespace(nanoseconds=x)                    # noqa: E731 - as rclpy's Duration
    p = SimpleNamespace(history=e('KEEP_LAST'), depth=7, reliability=e('BEST_EFFORT'),
                        durability=e('TRANSIENT_LOCAL'), deadline=ns(1_500_000_000), lifespan=ns(999),
                        liveliness=e('AUTOMATIC'), liveliness_lease_duration=ns(3_000_000_007),
                        avoid_ros_namespace_conventions=0)
    assert profile_dict(p) == {
        'history': 'keep_last', 'depth': 7, 'reliability': 'best_effort', 'durability': 'transient_local',
        'deadline': {'sec': 1, 'nsec': 500_000_000}, 'lifespan': {'sec': 0, 'nsec': 999},
        'liveliness': 'automatic', 'liveliness_lease_duration': {'sec': 3, 'nsec': 7},
        'avoid_ros_namespace_conventions': False}


def test_reliability_and_durability_of_offered_profiles():
    rel, be = default_qos(), default_qos(reliable=False)
    tl = dict(rel, durability='transient_local')
    assert is_reliable([]) and is_reliable([rel, tl]) and not is_reliable([rel, be]) and not is_reliable([be])
    assert not is_transient_local([]) and is_transient_local([tl]) and not is_transient_local([tl, rel])


# -- reader -------------------------------------------------------------------------------------------
def test_file_index_orders_split_files_numerically():
    names = [Path(f'bag_{i}.mcap') for i in (10, 2, 0, 1, 11)]
    assert [file_index(p) for p in names] == [10, 2, 0, 1, 11]
    assert file_index(Path('bag.mcap')) == 0 and file_index(Path('bag_x.mcap')) == 0
    assert sorted(names, key=file_index)[-2:] == [Path('bag_10.mcap'), Path('bag_11.mcap')]


def test_open_bag_without_metadata_reads_files_in_index_order(tmp_path):
    d = tmp_path / 'bag'
    wrote = write_bag(d, n=300, max_bytes=2500, chunk_size=256)
    assert len(info(d)['files']) > 10                               # bag_10 sorts after bag_9
    (d / 'metadata.yaml').unlink()
    with pytest.raises(BagError, match='missing'):
        open_bag(d)
    b = open_bag(d, strict=False)
    assert b.metadata is None and [f.path.name for f in b.files] == [f'bag_{i}.mcap' for i in range(len(b.files))]
    assert [(m.topic, m.log_time, m.data) for m in b.messages()] == wrote
    assert [m.log_time for m in b.messages(['/b'])] == [t for topic, t, _ in wrote if topic == '/b']
    assert b.topics['/b'][0] == 'std_msgs/msg/Float64' and b.topics['/b'][1][0]['depth'] == 3
    assert b.problems == []


def test_open_bag_errors(tmp_path):
    with pytest.raises(BagError, match='no such bag directory'):
        open_bag(tmp_path / 'absent')
    (tmp_path / 'empty').mkdir()
    with pytest.raises(BagError, match='no .mcap file'):
        open_bag(tmp_path / 'empty', strict=False)
    d = tmp_path / 'bag'
    write_bag(d, n=5)
    (d / 'bag_0.mcap').rename(d / 'gone.mcap')
    with pytest.raises(BagError, match='bag_0.mcap: listed in metadata.yaml but missing'):
        open_bag(d)


def _truncate(d: Path, keep: float = 0.6) -> int:
    p = d / 'bag_0.mcap'
    data = p.read_bytes()
    p.write_bytes(data[:int(len(data) * keep)])
    return len(data)


def test_a_truncated_file_reads_up_to_its_last_complete_chunk(tmp_path):
    d = tmp_path / 'bag'
    wrote = write_bag(d, n=200, chunk_size=300)
    _truncate(d)
    s = scan_file(d / 'bag_0.mcap')
    assert not s.complete and s.problem and 0 < len(s.messages) < len(wrote)
    assert [m.log_time for m in s.messages] == [t for _, t, _ in wrote[:len(s.messages)]]
    with pytest.raises(BagError, match='bag_0.mcap'):
        open_bag(d)
    b = open_bag(d, strict=False)
    assert len(b.problems) == 1 and 'bag_0.mcap' in b.problems[0] and len(b.messages()) == len(s.messages)
    assert scan_file(d / 'absent.mcap').problem.startswith('cannot open')


def test_repair_rebuilds_metadata_from_what_survives(tmp_path):
    d = tmp_path / 'bag'
    wrote = write_bag(d, n=200, chunk_size=300)
    _truncate(d)
    (d / 'metadata.yaml').unlink()
    n = len(scan_file(d / 'bag_0.mcap').messages)
    meta = repair(d)['rosbag2_bagfile_information']
    assert (d / 'bag_0.mcap.damaged').exists()
    kept = wrote[:n]
    assert meta == info(d) and meta['message_count'] == n
    assert meta['starting_time']['nanoseconds_since_epoch'] == kept[0][1]
    assert meta['duration']['nanoseconds'] == kept[-1][1] - kept[0][1]
    counts = {e['topic_metadata']['name']: e['message_count'] for e in meta['topics_with_message_count']}
    assert counts == {t: sum(1 for x in kept if x[0] == t) for t in ('/a', '/b')}
    hashes = {e['topic_metadata']['name']: e['topic_metadata']['type_description_hash']
              for e in meta['topics_with_message_count']}
    assert hashes['/b'] == 'RIHS01_ab'
    b = open_bag(d)
    assert [(m.topic, m.log_time, m.data) for m in b.messages()] == kept
    assert b.files[0].complete and b.topics['/b'][1][0]['reliability'] == 'best_effort'
    with pytest.raises(BagError, match='no such bag directory'):
        repair(tmp_path / 'absent')
    (tmp_path / 'empty').mkdir()
    with pytest.raises(BagError, match='no .mcap file'):
        repair(tmp_path / 'empty')


# -- registry -----------------------------------------------------------------------------------------
def test_registry_definitions_and_the_projects_own_types():
    from hand_grasp.bag.registry import TypeRegistry
    r = TypeRegistry()
    assert r.definition('std_msgs/msg/Float64').strip() == 'float64 data'
    text = r.definition('hand_grasp_msgs/msg/ContactForces')
    assert 'FingerContact[] contacts' in text and 'MSG: hand_grasp_msgs/FingerContact' in text
    assert r.known('hand_grasp_msgs/msg/FingerContact') and not r.known('no_pkg/msg/Nothing')
    with pytest.raises(BagError, match="unknown message type 'no_pkg/msg/Nothing'"):
        r.definition('no_pkg/msg/Nothing')
    assert r.type_hash('no_pkg/msg/Nothing') == ''


def test_registry_type_hash_is_the_installed_rihs01_hash():
    """type_hash is the type's own entry of the type description rosidl installed (not one of its
    dependencies'); skipped only where that file is not installed."""
    import json
    import re
    from hand_grasp.bag.registry import TypeRegistry
    ament = pytest.importorskip('ament_index_python.packages')
    r = TypeRegistry()
    checked = 0
    for t in ('std_msgs/msg/Float64', 'hand_grasp_msgs/msg/ContactForces', 'sensor_msgs/msg/JointState'):
        pkg, kind, name = t.split('/')
        try:
            desc = Path(ament.get_package_share_directory(pkg)) / kind / f'{name}.json'
        except Exception:  # noqa: BLE001
            continue
        if not desc.exists():
            continue
        own = [h['hash_string'] for h in json.loads(desc.read_text())['type_hashes'] if h['type_name'] == t]
        assert r.type_hash(t) == own[0] and re.fullmatch(r'RIHS01_[0-9a-f]{64}', own[0]), t
        checked += 1
    if not checked:
        pytest.skip('no type descriptions installed')


def test_metadata_of_an_open_split_bag_lists_the_open_files_messages(tmp_path):
    """BagWriter.metadata() (format.metadata_dict) while recording: the open file's entry counts its
    messages, so the entries add up to message_count; a file just opened is an empty entry."""
    w = BagWriter(tmp_path / 'bag', max_duration=0.05)
    w.add_topic('/a', 'std_msgs/msg/Float64')
    fresh = w.metadata()['rosbag2_bagfile_information']['files']
    assert fresh == [file_entry('bag_0.mcap', 0, 0, 0)]
    for i in range(25):
        w.write('/a', f64(i), T0 + i * 10_000_000)
    m = w.metadata()['rosbag2_bagfile_information']
    assert len(m['files']) >= 4 and m['message_count'] == 25
    assert sum(f['message_count'] for f in m['files']) == 25
    last = m['files'][-1]
    assert last['path'] == f'bag_{len(m["files"]) - 1}.mcap' and last['message_count'] > 0
    assert last['starting_time']['nanoseconds_since_epoch'] + last['duration']['nanoseconds'] == T0 + 24 * 10_000_000
    assert m['files'][0]['starting_time']['nanoseconds_since_epoch'] == T0
    assert m['relative_file_paths'] == [f['path'] for f in m['files']]
    w.close()
    assert info(tmp_path / 'bag')['files'] == m['files']


def _chunks(path: Path) -> int:
    from mcap.records import Chunk
    with open(path, 'rb') as fh:
        return sum(isinstance(r, Chunk) for r in StreamReader(fh, emit_chunks=True).records)


def test_chunks_close_at_chunk_size_or_flush_not_per_message(tmp_path):
    w = BagWriter(tmp_path / 'big', flush_interval=3600.0)            # the default chunk_size (1 MiB)
    w.add_topic('/a', 'std_msgs/msg/Float64')
    for i in range(200):
        w.write('/a', f64(i), T0 + i)
    w.close()
    assert _chunks(tmp_path / 'big' / 'big_0.mcap') == 1
    w = BagWriter(tmp_path / 'small', flush_interval=3600.0, chunk_size=200)
    w.add_topic('/a', 'std_msgs/msg/Float64')
    for i in range(200):
        w.write('/a', f64(i), T0 + i)
    w.close()
    assert 10 < _chunks(tmp_path / 'small' / 'small_0.mcap') < 200


def test_flush_interval_closes_the_chunk_once_it_has_passed(tmp_path):
    import threading
    w = BagWriter(tmp_path / 'bag', flush_interval=1.0)
    w.add_topic('/a', 'std_msgs/msg/Float64')
    w.write('/a', f64(0.0), T0)
    size = w._file.fh.tell()
    w._last_flush = 100.0
    w.maybe_flush(100.5)
    assert w._file.fh.tell() == size                                  # not yet: still in memory
    w.maybe_flush(101.0)
    assert w._file.fh.tell() > size and w._last_flush == 101.0        # the chunk written through
    w._last_flush = 1e12                                              # write's own check: not due
    w.write('/a', f64(1.0), T0 + 1)
    size = w._file.fh.tell()
    w._last_flush = 100.0
    w.maybe_flush(300.5)                                              # long after: flushed too
    assert w._file.fh.tell() > size
    done = threading.Event()
    threading.Thread(target=lambda: (w.close(), done.set()), daemon=True).start()
    assert done.wait(30), 'close() hangs on the background fsync of the flushed chunks'
    assert [m.data for m in open_bag(tmp_path / 'bag').messages()] == [f64(0.0), f64(1.0)]


def test_own_message_definitions_installed_first_else_the_source_tree(monkeypatch):
    from hand_grasp.bag import registry
    ament = pytest.importorskip('ament_index_python.packages')
    try:
        share = Path(ament.get_package_share_directory('hand_grasp_msgs'))
    except Exception:  # noqa: BLE001
        pytest.skip('hand_grasp_msgs not installed here')
    assert registry.own_msg_dirs() == [share / 'msg']

    def absent(_pkg):
        raise LookupError(_pkg)
    monkeypatch.setattr(ament, 'get_package_share_directory', absent)
    src = Path(registry.__file__).resolve().parents[2] / 'msg_defs' / 'msg'
    assert registry.own_msg_dirs() == [src] and (src / 'ContactForces.msg').exists()


def test_durability_other_than_transient_local_is_not_latched():
    for other in ('volatile', 'system_default', 'best_available', 'unknown'):
        assert not is_transient_local([dict(default_qos(), durability=other)]), other
    assert not is_transient_local([{'reliability': 'reliable'}])            # no durability given


def test_open_bag_options_are_keyword_only(tmp_path):
    d = tmp_path / 'bag'
    write_bag(d, n=3)
    assert len(open_bag(directory=d, strict=True).messages()) == 3
    with pytest.raises(TypeError):
        open_bag(d, False)


def test_strict_open_names_the_first_damaged_file(tmp_path):
    d = tmp_path / 'bag'
    write_bag(d, n=300, max_bytes=3000, chunk_size=256)
    names = info(d)['relative_file_paths']
    for n in names[:2]:
        p = d / n
        p.write_bytes(p.read_bytes()[:-200])
    b = open_bag(d, strict=False)
    assert [x.split(':')[0] for x in b.problems] == [str(d / names[0]), str(d / names[1])]
    with pytest.raises(BagError, match=names[0]):
        open_bag(d)


def test_each_file_embeds_rosbag2s_metadata_record(tmp_path):
    from hand_grasp.bag import read_metadata_record
    d = tmp_path / 'bag'
    write_bag(d, n=20)
    rec = read_metadata_record(d / 'bag_0.mcap')
    assert set(rec) == {'serialized_metadata'}
    assert yaml.safe_load(rec['serialized_metadata']) == info(d)


def test_a_bag_on_a_simulated_clock_from_zero(tmp_path):
    """Log times from 0 (use_sim_time, the clock starting at 0): the start is 0 and the duration the
    last time, in the metadata and in the file's entry."""
    w = BagWriter(tmp_path / 'sim')
    w.add_topic('/a', 'std_msgs/msg/Float64')
    for t in (0, 10, 20):
        w.write('/a', f64(t), t)
    m = w.close()['rosbag2_bagfile_information']
    assert m['starting_time']['nanoseconds_since_epoch'] == 0 and m['duration']['nanoseconds'] == 20
    assert m['files'][0]['duration']['nanoseconds'] == 20 and m['files'][0]['message_count'] == 3


def test_qos_yaml_is_block_style_as_rosbag2_writes_it():
    text = qos_yaml([default_qos()])
    assert text.splitlines()[0] == '- history: keep_last' and '{' not in text
    assert '  deadline:\n    sec: 2147483647\n    nsec: 4294967295' in text


def test_transient_local_read_back_from_a_bags_yaml():
    tl = dict(default_qos(), durability='transient_local')
    assert is_transient_local(qos_from_yaml(qos_yaml([tl])))           # strings parsed, not the literals
    assert is_reliable(qos_from_yaml(qos_yaml([tl])))


def test_a_file_cut_after_a_flush_keeps_every_flushed_message(tmp_path):
    """A recorder killed after a flush leaves whole chunks and no summary: the read keeps every
    flushed message and says where the file ends (mcap raises EndOfFile there); a cut inside a
    chunk keeps the chunks before it. Either way the problem says the file is truncated."""
    w = BagWriter(tmp_path / 'bag', flush_interval=3600.0)
    w.add_topic('/a', 'std_msgs/msg/Float64')
    for i in range(10):
        w.write('/a', f64(i), T0 + i)
    w.flush()
    w._file.fh.flush()
    cut = w._file.fh.tell()
    data = (tmp_path / 'bag' / 'bag_0.mcap').read_bytes()[:cut]
    w.close()
    (tmp_path / 'cut').mkdir()
    (tmp_path / 'cut' / 'cut_0.mcap').write_bytes(data)
    s = scan_file(tmp_path / 'cut' / 'cut_0.mcap')
    assert not s.complete and s.problem.startswith('truncated or damaged after 10 messages') and len(s.messages) == 10
    (tmp_path / 'cut' / 'cut_0.mcap').write_bytes(data[:-20])
    s = scan_file(tmp_path / 'cut' / 'cut_0.mcap')
    assert not s.complete and s.problem.startswith(('truncated or damaged', 'corrupt chunk')), s.problem
    assert scan_file(tmp_path / 'bag' / 'bag_0.mcap').problem == ''


def test_file_index_of_a_bag_whose_name_has_underscores():
    assert file_index(Path('grasp_2026_12_7.mcap')) == 7 and file_index(Path('my_bag_10.mcap')) == 10


def test_the_rosbag2_metadata_record_among_others(tmp_path):
    from mcap.writer import Writer
    from hand_grasp.bag import read_metadata_record
    p = tmp_path / 'x.mcap'
    with open(p, 'wb') as fh:
        w = Writer(fh)
        w.start(profile='ros2', library='test')
        w.add_metadata('a_tool', {'k': 'v'})
        w.add_metadata('rosbag2', {'serialized_metadata': 'x: 1'})
        w.add_metadata('zz_tool', {'k': 'w'})
        w.finish()
    assert read_metadata_record(p) == {'serialized_metadata': 'x: 1'}
    q = tmp_path / 'y.mcap'
    with open(q, 'wb') as fh:
        w = Writer(fh)
        w.start(profile='ros2', library='test')
        w.add_metadata('a_tool', {'k': 'v'})
        w.finish()
    assert read_metadata_record(q) is None


def test_an_empty_bag_and_its_repair(tmp_path):
    """A bag with topics and no message: its file entry is empty (no duration); repair rebuilds it."""
    d = tmp_path / 'bag'
    w = BagWriter(d)
    w.add_topic('/a', 'std_msgs/msg/Float64')
    m = w.close()['rosbag2_bagfile_information']
    assert m['files'] == [file_entry('bag_0.mcap', 0, 0, 0)] and m['message_count'] == 0
    (d / 'metadata.yaml').unlink()
    r = repair(d)['rosbag2_bagfile_information']
    assert r['message_count'] == 0 and r['files'][0]['message_count'] == 0
    assert [e['topic_metadata']['name'] for e in r['topics_with_message_count']] == ['/a']


def test_split_only_beyond_max_bytes_not_at_it(tmp_path):
    """max_bytes is a bound the file may reach: a file whose size is exactly max_bytes when the next
    message comes is not split yet (the same writes, watched without a bound, give the sizes)."""
    def writes(w, tells=None):
        w.add_topic('/a', 'std_msgs/msg/Float64')
        for i in range(200):
            if tells is not None:
                tells.append(w._file.fh.tell())
            w.write('/a', f64(i), T0 + i)
        w.close()
    tells: list[int] = []
    writes(BagWriter(tmp_path / 'free', chunk_size=200, flush_interval=3600.0), tells)
    i = next(n for n in range(1, 200) if tells[n] > tells[n - 1] and tells[n] > tells[0])   # a size reached
    bound = tells[i]
    j = next(n for n in range(200) if tells[n] > bound)                                    # first one beyond
    d = tmp_path / 'bound'
    writes(BagWriter(d, chunk_size=200, flush_interval=3600.0, max_bytes=bound))
    assert info(d)['files'][0]['message_count'] == j > i

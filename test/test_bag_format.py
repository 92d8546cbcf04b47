"""The bag format code without ROS: the MCAP records themselves, as another reader sees them."""
from __future__ import annotations

from pathlib import Path

import pytest
from mcap.records import Channel, Message
from mcap.stream_reader import StreamReader

from hand_grasp.bag import BagWriter, open_bag, repair

TOPICS = {'/a': 'std_msgs/msg/Float64', '/b': 'std_msgs/msg/String'}


def _cdr_float64(x: float) -> bytes:
    import struct
    return b'\x00\x01\x00\x00' + struct.pack('<d', x)


def _cdr_string(s: str) -> bytes:
    import struct
    raw = s.encode() + b'\0'
    return b'\x00\x01\x00\x00' + struct.pack('<I', len(raw)) + raw


def _write(tmp_path: Path, n: int = 300, **kw) -> Path:
    """n messages on /a, one on /b after every third of /a, 1 ms apart."""
    w = BagWriter(tmp_path / 'seq', chunk_size=512, **kw)
    for t, ty in TOPICS.items():
        w.add_topic(t, ty)
    t_ns = 1_000_000_000
    for i in range(n):
        w.write('/a', _cdr_float64(float(i)), t_ns)
        t_ns += 1_000_000
        if i % 3 == 2:
            w.write('/b', _cdr_string(f'b{i}'), t_ns)
            t_ns += 1_000_000
    w.close()
    return tmp_path / 'seq'


def sequences(bag_dir: Path) -> dict[str, list[int]]:
    """Per topic, the MCAP ``sequence`` of every message record, file by file in the metadata's order
    (records read one by one, not through the summary or a library's message iterator)."""
    import yaml
    files = yaml.safe_load((bag_dir / 'metadata.yaml').read_text())['rosbag2_bagfile_information']['relative_file_paths']
    out: dict[str, list[int]] = {}
    for name in files:
        channels: dict[int, str] = {}
        with open(bag_dir / name, 'rb') as fh:
            for rec in StreamReader(fh).records:
                if isinstance(rec, Channel):
                    channels[rec.id] = rec.topic
                elif isinstance(rec, Message):
                    out.setdefault(channels[rec.channel_id], []).append(rec.sequence)
    return out


def test_mcap_sequence_is_each_messages_index_in_its_topic_across_split_files(tmp_path):
    bag = _write(tmp_path, max_bytes=4000)
    meta = open_bag(bag).metadata['rosbag2_bagfile_information']
    assert len(meta['relative_file_paths']) >= 3                      # the count goes on across files
    seq = sequences(bag)
    assert seq == {'/a': list(range(300)), '/b': list(range(100))}
    # repair keeps every record's sequence
    (bag / 'metadata.yaml').unlink()
    repair(bag)
    assert sequences(bag) == seq


@pytest.mark.parametrize('compression', ['none', 'zstd'])
def test_messages_read_back_in_order_with_their_times(tmp_path, compression):
    bag = _write(tmp_path, n=30, compression=compression)
    msgs = open_bag(bag).messages()
    assert [m.topic for m in msgs[:4]] == ['/a', '/a', '/a', '/b']
    assert [m.log_time for m in msgs] == [1_000_000_000 + k * 1_000_000 for k in range(40)]
    assert msgs[0].data == _cdr_float64(0.0) and msgs[3].data == _cdr_string('b2')


def test_the_old_format_module_names_the_same_objects():
    """hand_grasp.bag.format re-exports the split modules' names (imports written before the split)."""
    import hand_grasp.bag as pkg
    from hand_grasp.bag import format as fmt
    for name in pkg.__all__:
        assert getattr(fmt, name) is getattr(pkg, name), name

"""Repairing a bag left by a crash: summary, indexes and metadata.yaml rebuilt from what survives."""
from __future__ import annotations

from pathlib import Path

from mcap.writer import CompressionType, Writer

from .errors import BagError
from .metadata import TopicInfo, file_entry, metadata, qos_from_yaml, span, write_metadata
from .reader import file_index, scan_file


def repair(directory: str | Path) -> dict:
    """Rewrite every MCAP file of a bag from what survives, with summary and indexes, and metadata.yaml.

    Returns the new metadata. Files are replaced atomically; the damaged originals are kept as
    ``*.mcap.damaged``. Every record keeps its times and its sequence.
    """
    d = Path(directory)
    if not d.is_dir():
        raise BagError(f'{d}: no such bag directory')
    paths = sorted(d.glob('*.mcap'), key=file_index)
    if not paths:
        raise BagError(f'{d}: no .mcap file to repair')
    topics: dict[str, TopicInfo] = {}
    files = []
    for p in paths:
        scan = scan_file(p)
        if not scan.schemas and not scan.messages:
            raise BagError(f'{p}: nothing readable to repair ({scan.problem or "empty"})')
        tmp = p.with_suffix('.mcap.tmp')
        with open(tmp, 'wb') as fh:
            w = Writer(fh, compression=CompressionType.NONE)
            w.start(profile='ros2', library='hand_grasp bag repair')
            sid = {k: w.register_schema(s.name, s.encoding, s.data) for k, s in scan.schemas.items()}
            cid = {k: w.register_channel(c.topic, c.message_encoding, sid.get(c.schema_id, 0), c.metadata)
                   for k, c in scan.channels.items()}
            for c in scan.channels.values():
                schema = scan.schemas.get(c.schema_id)
                topics.setdefault(c.topic, TopicInfo(c.topic, schema.name if schema else '?',
                                                     qos_from_yaml(c.metadata.get('offered_qos_profiles', '')),
                                                     c.metadata.get('topic_type_hash', '')))
            start, end = None, 0
            for m in scan.messages:
                w.add_message(cid[m.channel_id], m.log_time, m.data, m.publish_time, m.sequence)
                topics[scan.channels[m.channel_id].topic].count += 1
                start = m.log_time if start is None else min(start, m.log_time)
                end = max(end, m.log_time)
            files.append(file_entry(p.name, start, end, len(scan.messages)))
            w.finish()
        if not scan.complete or scan.problem:
            p.replace(p.with_suffix('.mcap.damaged'))
        tmp.replace(p)
    start, duration = span(files)
    meta = metadata(topics.values(), files, start, duration)
    write_metadata(d, meta)
    return meta

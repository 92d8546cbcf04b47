"""rosbag2's ``metadata.yaml`` (version 9, top key ``rosbag2_bagfile_information``); no rclpy here."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable

import yaml

from .errors import BagError
from .qos import default_qos

ROS_DISTRO = 'jazzy'
VERSION = 9
METADATA_FILE = 'metadata.yaml'


@dataclass
class TopicInfo:
    """One topic of a bag: its type, the QoS its publishers offered, its type hash, its message count."""

    name: str
    msgtype: str
    qos: list[dict] = field(default_factory=lambda: [default_qos()])
    type_hash: str = ''          # 'RIHS01_<hex>' as the publishers announced it ('' when unknown)
    count: int = 0
    channel_id: int = -1


def file_entry(path: str, start_ns: int | None, end_ns: int, count: int) -> dict:
    """One entry of ``files``: name, start (ns since the epoch), duration (ns), message count."""
    return {'path': path, 'starting_time': {'nanoseconds_since_epoch': int(start_ns or 0)},
            'duration': {'nanoseconds': max(0, int(end_ns) - int(start_ns or 0))}, 'message_count': int(count)}


def span(files: Iterable[dict]) -> tuple[int, int]:
    """(start, duration) in ns over the entries of ``files`` that hold messages; (0, 0) when none do."""
    starts, ends = [], []
    for f in files:
        if f['message_count']:
            starts.append(f['starting_time']['nanoseconds_since_epoch'])
            ends.append(starts[-1] + f['duration']['nanoseconds'])
    start = min(starts) if starts else 0
    return start, (max(ends) - start) if ends else 0


def metadata(topics: Iterable[TopicInfo], files: list[dict], start: int, duration: int) -> dict:
    """The whole metadata document, as rosbag2 on Jazzy writes it."""
    topics = list(topics)
    return {'rosbag2_bagfile_information': {
        'version': VERSION,
        'storage_identifier': 'mcap',
        'duration': {'nanoseconds': int(duration)},
        'starting_time': {'nanoseconds_since_epoch': int(start)},
        'message_count': sum(t.count for t in topics),
        'topics_with_message_count': [
            {'topic_metadata': {'name': t.name, 'type': t.msgtype, 'serialization_format': 'cdr',
                                'offered_qos_profiles': t.qos, 'type_description_hash': t.type_hash},
             'message_count': t.count} for t in topics],
        # MCAP compresses its chunks inside the storage (as rosbag2's zstd storage presets do); these two
        # name rosbag2's own per-message or per-file compression, which ros2 bag play would undo again.
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': [f['path'] for f in files],
        'files': files,
        'custom_data': None,
        'ros_distro': ROS_DISTRO,
    }}


def write_metadata(directory: Path, meta: dict) -> None:
    """Write ``directory/metadata.yaml`` atomically (a temporary file renamed over it)."""
    tmp = directory / f'{METADATA_FILE}.tmp'
    try:
        tmp.write_text(yaml.safe_dump(meta, sort_keys=False))
        tmp.replace(directory / METADATA_FILE)
    except OSError as exc:
        raise BagError(f'{directory / METADATA_FILE}: write failed: {exc.strerror}') from None


def read_metadata(directory: Path) -> dict | None:
    """The metadata document of a bag directory; None when it has no metadata.yaml."""
    path = directory / METADATA_FILE
    if not path.exists():
        return None
    try:
        meta = yaml.safe_load(path.read_text())
        meta['rosbag2_bagfile_information']['version']
    except Exception as exc:  # noqa: BLE001
        raise BagError(f'{path}: not a rosbag2 metadata file ({exc})') from None
    return meta


def qos_yaml(qos: list[dict]) -> str:
    """The ``offered_qos_profiles`` channel metadata of an MCAP channel (YAML, as rosbag2 writes it)."""
    return yaml.safe_dump(qos, default_flow_style=False, sort_keys=False).strip()


def qos_from_yaml(text: str) -> list[dict]:
    """The offered QoS profiles from a channel's ``offered_qos_profiles`` ([] when absent or not a list)."""
    qos = yaml.safe_load(text or '[]') or []
    return qos if isinstance(qos, list) else []

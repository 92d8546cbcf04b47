"""Reading a rosbag2 MCAP bag directory record by record, damaged or not (no rclpy here).

Every MCAP file is read sequentially (not through its summary), so that a file left by a crash
reads back up to its last complete, CRC-valid chunk; :class:`Bag` says what was found and what was
wrong (``problems``), and :func:`open_bag` turns any problem into a :class:`BagError` when strict.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping

from mcap.records import Channel, Chunk, DataEnd, Footer, Message, Metadata, Schema
from mcap.stream_reader import StreamReader, breakup_chunk

from .errors import BagError
from .metadata import METADATA_FILE, qos_from_yaml, read_metadata
from .registry import TypeRegistry


@dataclass
class BagMessage:
    """One message as stored: topic, type, log time (ns since the epoch) and CDR bytes."""

    topic: str
    msgtype: str
    log_time: int          # ns
    data: bytes            # CDR


@dataclass
class FileScan:
    """What a sequential read of one MCAP file found."""

    path: Path
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    complete: bool = False           # reached the footer
    problem: str = ''                # why the read stopped early ('' when complete)


def scan_file(path: Path) -> FileScan:
    """Read an MCAP file record by record, keeping every complete, CRC-valid chunk before a problem."""
    scan = FileScan(path)
    try:
        fh = open(path, 'rb')   # noqa: SIM115
    except OSError as exc:
        scan.problem = f'cannot open: {exc.strerror}'
        return scan
    with fh:
        try:
            for rec in StreamReader(fh, emit_chunks=True, record_size_limit=1 << 30).records:
                if isinstance(rec, Chunk):
                    try:
                        inner = breakup_chunk(rec, validate_crc=True)
                    except Exception as exc:  # noqa: BLE001 - a corrupt chunk ends what can be trusted
                        scan.problem = f'corrupt chunk at message {len(scan.messages)}: {exc}'
                        return scan
                    for r in inner:
                        _take(scan, r)
                else:
                    _take(scan, rec)
                if isinstance(rec, (DataEnd, Footer)):
                    scan.complete = True
        except Exception as exc:  # noqa: BLE001 - McapError, EOFError, ValueError, OSError, MemoryError, and
            # mcap raises plain exceptions for short reads: all mean the rest of the file cannot be read
            scan.problem = f'truncated or damaged after {len(scan.messages)} messages ({type(exc).__name__}: {exc})'
    if not scan.complete and not scan.problem:
        scan.problem = 'no summary (the recorder did not finish)'
    return scan


def _take(scan: FileScan, rec: Any) -> None:
    if isinstance(rec, Schema):
        scan.schemas[rec.id] = rec
    elif isinstance(rec, Channel):
        scan.channels[rec.id] = rec
    elif isinstance(rec, Message):
        scan.messages.append(rec)


@dataclass
class Bag:
    """A bag directory as read: its files, its metadata (None when missing) and its topics."""

    directory: Path
    files: list[FileScan]
    metadata: dict | None
    topics: dict[str, tuple[str, list[dict]]]     # topic -> (type, offered QoS profiles)

    @property
    def problems(self) -> list[str]:
        return [f'{f.path}: {f.problem}' for f in self.files if f.problem]

    def messages(self, topics: Iterable[str] | None = None) -> list[BagMessage]:
        """Every readable message, in log-time order (stable across files)."""
        wanted = set(topics) if topics else None
        out = []
        for f in self.files:
            for m in f.messages:
                ch = f.channels.get(m.channel_id)
                if ch is None or (wanted is not None and ch.topic not in wanted):
                    continue
                out.append(BagMessage(ch.topic, self.topics[ch.topic][0], m.log_time, m.data))
        out.sort(key=lambda m: m.log_time)
        return out


def file_index(p: Path) -> int:
    """N of ``DIR_N.mcap`` (0 when the name has no index)."""
    try:
        return int(p.stem.rsplit('_', 1)[1])
    except (IndexError, ValueError):
        return 0


def open_bag(directory: str | Path, *, strict: bool = True, registry: TypeRegistry | None = None) -> Bag:
    """Read a bag directory. strict: raise BagError on any damaged file or unknown type; else keep
    what can be read (see Bag.problems)."""
    d = Path(directory)
    if not d.is_dir():
        raise BagError(f'{d}: no such bag directory')
    meta = read_metadata(d)
    if meta is not None:
        names = meta['rosbag2_bagfile_information'].get('relative_file_paths') or []
        paths = [d / n for n in names]
        missing = [str(p) for p in paths if not p.exists()]
        if missing:
            raise BagError(f'{missing[0]}: listed in {METADATA_FILE} but missing')
    else:
        if strict:
            raise BagError(f'{d / METADATA_FILE}: missing (a bag left by a crash? run bag_recorder --repair {d})')
        paths = sorted(d.glob('*.mcap'), key=file_index)
    if not paths:
        raise BagError(f'{d}: no .mcap file')
    scans = [scan_file(p) for p in paths]
    topics: dict[str, tuple[str, list[dict]]] = {}
    registry = registry or TypeRegistry()
    for s in scans:
        for ch in s.channels.values():
            schema = s.schemas.get(ch.schema_id)
            topics.setdefault(ch.topic, (schema.name if schema else '?',
                                         qos_from_yaml(ch.metadata.get('offered_qos_profiles', ''))))
    bag = Bag(d, scans, meta, topics)
    if strict:
        if bag.problems:
            raise BagError(bag.problems[0])
        unknown = sorted({t for t, _ in topics.values() if not registry.known(t)})
        if unknown:
            raise BagError(f'{d}: unknown message type(s) {", ".join(unknown)}')
    return bag


def read_metadata_record(path: Path) -> Mapping[str, str] | None:
    """The embedded rosbag2 metadata record of an MCAP file, if any."""
    for rec in StreamReader(str(path)).records:
        if isinstance(rec, Metadata) and rec.name == 'rosbag2':
            return rec.metadata
    return None

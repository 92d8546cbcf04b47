"""rosbag2 bags in MCAP storage, as rosbag2 on Jazzy writes them (no rclpy here).

A bag is a directory DIR with ``DIR_0.mcap`` (``DIR_1.mcap``, ... when split) and
``metadata.yaml`` (version 9, top key ``rosbag2_bagfile_information``). Each MCAP file has profile
``ros2``, one schema per message type (encoding ``ros2msg``, the full definition text with its
dependencies), one channel per topic (message encoding ``cdr``, channel metadata
``offered_qos_profiles`` as YAML), chunks with message indexes, a summary, and the embedded
rosbag2 metadata record (name ``rosbag2``, key ``serialized_metadata``).

The writer closes a chunk at least every ``flush_interval`` seconds and writes it through to the
file (fsync in a background thread, so a slow disk sync never stalls the recording), so that
after a crash or a power cut the file reads back up to its last complete chunk; :func:`repair`
rebuilds the summary, the indexes and ``metadata.yaml`` of such a file.
"""
from __future__ import annotations

import io
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Iterator, Mapping

import yaml
from mcap.exceptions import McapError
from mcap.records import Channel, Chunk, DataEnd, Footer, Message, Metadata, Schema
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap.writer import CompressionType, Writer

ROS_DISTRO = 'jazzy'
COMPRESSION = {'none': CompressionType.NONE, 'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4}


class BagError(RuntimeError):
    """A bag that cannot be read or written as asked; the message names the file and the problem."""


# --- message definitions ---------------------------------------------------------------------------
class TypeRegistry:
    """Full ros2msg definitions of the Jazzy types and of hand_grasp_msgs (rosbags' typestore)."""

    def __init__(self, extra_msg_dirs: Iterable[Path] = ()) -> None:
        from rosbags.typesys import Stores, get_types_from_msg, get_typestore
        self.store = get_typestore(Stores.ROS2_JAZZY)
        self._hashes: dict[str, str] = {}
        types = {}
        for d in [*extra_msg_dirs, *_own_msg_dirs()]:
            for f in sorted(Path(d).glob('*.msg')):
                types.update(get_types_from_msg(f.read_text(), f'hand_grasp_msgs/msg/{f.stem}'))
        if types:
            self.store.register(types)

    def definition(self, msgtype: str) -> str:
        """The ros2msg text of ``msgtype`` with its dependencies; BagError for an unknown type."""
        try:
            text, _ = self.store.generate_msgdef(msgtype, ros_version=2)
        except Exception as exc:  # noqa: BLE001 - rosbags raises its own TypesysError
            raise BagError(f'unknown message type {msgtype!r}: {exc}') from None
        return text

    def known(self, msgtype: str) -> bool:
        return msgtype in self.store.fielddefs

    def type_hash(self, msgtype: str) -> str:
        """The RIHS01 type hash of ``msgtype`` from the type description rosidl installed with it
        (``share/PKG/msg/NAME.json``); '' when the package is not installed."""
        if msgtype not in self._hashes:
            self._hashes[msgtype] = ''
            try:
                import json

                from ament_index_python.packages import get_package_share_directory
                pkg, kind, name = msgtype.split('/')
                desc = json.loads((Path(get_package_share_directory(pkg)) / kind / f'{name}.json').read_text())
                self._hashes[msgtype] = next(h['hash_string'] for h in desc['type_hashes']
                                             if h['type_name'] == msgtype)
            except Exception:  # noqa: BLE001 - not installed, or no type description: no hash
                pass
        return self._hashes[msgtype]


def _own_msg_dirs() -> list[Path]:
    out = []
    try:
        from ament_index_python.packages import get_package_share_directory
        out.append(Path(get_package_share_directory('hand_grasp_msgs')) / 'msg')
    except Exception:  # noqa: BLE001 - not installed: the source tree
        pass
    out.append(Path(__file__).resolve().parents[2] / 'msg_defs' / 'msg')
    return [d for d in out if d.is_dir()][:1]


# --- QoS -------------------------------------------------------------------------------------------
def default_qos(reliable: bool = True, depth: int = 10) -> dict:
    """A QoS profile in rosbag2's v9 metadata layout."""
    inf = {'sec': 2147483647, 'nsec': 4294967295}     # rmw's 'infinite' duration
    return {'history': 'keep_last', 'depth': depth, 'reliability': 'reliable' if reliable else 'best_effort',
            'durability': 'volatile', 'deadline': dict(inf), 'lifespan': dict(inf), 'liveliness': 'automatic',
            'liveliness_lease_duration': dict(inf), 'avoid_ros_namespace_conventions': False}


# --- writing ---------------------------------------------------------------------------------------
@dataclass
class TopicInfo:
    name: str
    msgtype: str
    qos: list[dict] = field(default_factory=lambda: [default_qos()])
    type_hash: str = ''          # 'RIHS01_<hex>' as the publishers announced it ('' when unknown)
    count: int = 0
    channel_id: int = -1


@dataclass
class _File:
    path: Path
    fh: io.BufferedWriter
    writer: Writer
    start: int | None = None
    end: int = 0
    count: int = 0
    channels: dict[str, int] = field(default_factory=dict)


class _Syncer:
    """fsyncs one file descriptor at a time in a background thread; requests made while a sync runs
    are merged into the next one. An fsync error is kept in ``error``; the writer raises it at its
    next flush or close."""

    def __init__(self) -> None:
        self._cv = threading.Condition()
        self._fd: int | None = None
        self._busy = self._stop = False
        self.error: OSError | None = None
        threading.Thread(target=self._run, name='bag-fsync', daemon=True).start()

    def request(self, fd: int) -> None:
        with self._cv:
            self._fd = fd
            self._cv.notify_all()

    def wait(self) -> None:
        """Until every requested sync is done."""
        with self._cv:
            while self._fd is not None or self._busy:
                self._cv.wait()

    def stop(self) -> None:
        with self._cv:
            self._stop = True
            self._cv.notify_all()

    def _run(self) -> None:
        while True:
            with self._cv:
                while self._fd is None and not self._stop:
                    self._cv.wait()
                if self._fd is None:
                    return
                fd, self._fd, self._busy = self._fd, None, True
            try:
                os.fsync(fd)
            except OSError as exc:
                self.error = exc
            with self._cv:
                self._busy = False
                self._cv.notify_all()


class BagWriter:
    """Writes a rosbag2 MCAP bag directory; :meth:`close` finalizes it (summary + metadata.yaml)."""

    def __init__(self, directory: str | Path, *, compression: str = 'none', max_bytes: int = 0,
                 max_duration: float = 0.0, flush_interval: float = 1.0, chunk_size: int = 1 << 20,
                 registry: TypeRegistry | None = None) -> None:
        self.dir = Path(directory)
        if self.dir.exists() and any(self.dir.iterdir()):
            raise BagError(f'{self.dir}: output directory exists and is not empty')
        if compression not in COMPRESSION:
            raise BagError(f'compression must be one of {", ".join(COMPRESSION)} (got {compression!r})')
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise BagError(f'{self.dir}: cannot create the bag directory: {exc.strerror}') from None
        self.compression = compression
        self.max_bytes, self.max_duration = int(max_bytes), float(max_duration)
        self.flush_interval, self.chunk_size = float(flush_interval), int(chunk_size)
        self.registry = registry or TypeRegistry()
        self.topics: dict[str, TopicInfo] = {}
        self.files: list[dict] = []
        self._defs: dict[str, str] = {}
        self._file: _File | None = None
        self._last_flush = time.monotonic()
        self._syncer = _Syncer()
        self.closed = False
        self._open_file()

    # -- files ------------------------------------------------------------------------------------
    def _open_file(self) -> None:
        path = self.dir / f'{self.dir.name}_{len(self.files)}.mcap'
        try:
            fh = open(path, 'wb')   # noqa: SIM115 - kept open for the bag's life
        except OSError as exc:
            raise BagError(f'{path}: cannot open for writing: {exc.strerror}') from None
        w = Writer(fh, chunk_size=self.chunk_size, compression=COMPRESSION[self.compression])
        w.start(profile='ros2', library='hand_grasp bag_recorder')
        self._file = _File(path, fh, w)
        self.files.append({'path': path.name, 'starting_time': {'nanoseconds_since_epoch': 0},
                           'duration': {'nanoseconds': 0}, 'message_count': 0})
        self._schemas: dict[str, int] = {}
        for t in self.topics.values():             # as rosbag2 does on a split: every topic in every file
            self._channel(t)
        self._io(fh.flush)

    def _io(self, fn, *args):
        try:
            return fn(*args)
        except OSError as exc:
            raise BagError(f'{self._file.path if self._file else self.dir}: write failed: {exc.strerror}') from None

    def _channel(self, topic: TopicInfo) -> int:
        f = self._file
        if topic.name not in f.channels:
            if topic.msgtype not in self._schemas:
                text = self._defs.get(topic.msgtype) or self.registry.definition(topic.msgtype)
                self._defs[topic.msgtype] = text
                self._schemas[topic.msgtype] = f.writer.register_schema(topic.msgtype, 'ros2msg', text.encode())
            qos = yaml.safe_dump(topic.qos, default_flow_style=False, sort_keys=False).strip()
            f.channels[topic.name] = f.writer.register_channel(topic.name, 'cdr', self._schemas[topic.msgtype],
                                                               {'offered_qos_profiles': qos,
                                                                'topic_type_hash': topic.type_hash})
        return f.channels[topic.name]

    def add_topic(self, name: str, msgtype: str, qos: list[dict] | None = None, type_hash: str = '') -> None:
        """Declare a topic: its type, the QoS profiles its publishers offered, its type hash (RIHS01_...;
        default: the installed type's)."""
        if self.closed:
            raise BagError(f'{self.dir}: bag already closed')
        if name in self.topics:
            return
        self.registry.definition(msgtype)          # unknown types fail here, before any message
        self.topics[name] = TopicInfo(name, msgtype, qos or [default_qos()],
                                      type_hash or self.registry.type_hash(msgtype))
        self._channel(self.topics[name])           # a topic without messages is still listed

    # -- messages ---------------------------------------------------------------------------------
    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int | None = None) -> None:
        """Append one serialized (CDR) message of a topic added with :meth:`add_topic`.

        log_time_ns: reception time (ns since the epoch); publish_time_ns: the publisher's source
        timestamp (default: log_time_ns), as rosbag2 on Jazzy writes them.
        """
        if self.closed:
            raise BagError(f'{self.dir}: bag already closed')
        f = self._file
        if (self.max_bytes and f.fh.tell() > self.max_bytes) or \
                (self.max_duration and f.start is not None and log_time_ns - f.start > self.max_duration * 1e9):
            self._close_file()
            self._open_file()
            f = self._file
        t = self.topics[topic]
        cid = self._channel(t)
        self._io(f.writer.add_message, cid, int(log_time_ns), bytes(data),
                 int(log_time_ns if publish_time_ns is None else publish_time_ns), t.count)
        t.count += 1
        f.count += 1
        f.start = log_time_ns if f.start is None else min(f.start, log_time_ns)
        f.end = max(f.end, log_time_ns)
        self.maybe_flush()

    def maybe_flush(self, now: float | None = None) -> None:
        """Close the current chunk and write it through when flush_interval has passed."""
        now = time.monotonic() if now is None else now
        if now - self._last_flush >= self.flush_interval:
            self.flush()
            self._last_flush = now

    def flush(self) -> None:
        """Close the chunk in progress, write it to the file and start its fsync."""
        f = self._file
        self._check_sync()
        self._io(f.writer.flush)
        self._syncer.request(f.fh.fileno())

    def _check_sync(self) -> None:
        exc = self._syncer.error
        if exc is not None:
            raise BagError(f'{self._file.path if self._file else self.dir}: fsync failed: {exc.strerror}')

    def _close_file(self) -> None:
        f = self._file
        info = self.files[-1]
        info.update(starting_time={'nanoseconds_since_epoch': f.start or 0},
                    duration={'nanoseconds': max(0, f.end - (f.start or 0))}, message_count=f.count)
        meta = metadata_dict(self)
        self._io(f.writer.add_metadata, 'rosbag2',
                 {'serialized_metadata': yaml.safe_dump(meta['rosbag2_bagfile_information'], sort_keys=False)})
        self._syncer.wait()           # no sync of this descriptor may still run when it is closed
        self._check_sync()
        self._io(f.writer.finish)
        self._io(f.fh.flush)
        self._io(os.fsync, f.fh.fileno())
        self._io(f.fh.close)
        self._file = None

    def close(self) -> dict:
        """Finish the open file and write metadata.yaml; returns the metadata."""
        if self.closed:
            return metadata_dict(self)
        try:
            self._close_file()
        finally:
            self._syncer.stop()
        self.closed = True
        meta = metadata_dict(self)
        write_metadata(self.dir, meta)
        return meta


def metadata_dict(bag: 'BagWriter') -> dict:
    starts = [f['starting_time']['nanoseconds_since_epoch'] for f in bag.files if f['message_count']]
    ends = [f['starting_time']['nanoseconds_since_epoch'] + f['duration']['nanoseconds']
            for f in bag.files if f['message_count']]
    if bag._file is not None and bag._file.count:
        starts.append(bag._file.start)
        ends.append(bag._file.end)
    start = min(starts) if starts else 0
    return _metadata(bag.topics.values(), bag.files, start, (max(ends) - start) if ends else 0)


def _metadata(topics: Iterable[TopicInfo], files: list[dict], start: int, duration: int) -> dict:
    topics = list(topics)
    return {'rosbag2_bagfile_information': {
        'version': 9,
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
    tmp = directory / 'metadata.yaml.tmp'
    try:
        tmp.write_text(yaml.safe_dump(meta, sort_keys=False))
        tmp.replace(directory / 'metadata.yaml')
    except OSError as exc:
        raise BagError(f'{directory / "metadata.yaml"}: write failed: {exc.strerror}') from None


# --- reading ---------------------------------------------------------------------------------------
@dataclass
class BagMessage:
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
        except (McapError, EOFError, ValueError, OSError, MemoryError) as exc:
            scan.problem = f'truncated or damaged after {len(scan.messages)} messages ({type(exc).__name__}: {exc})'
        except Exception as exc:  # noqa: BLE001 - mcap raises plain exceptions for short reads
            scan.problem = f'truncated or damaged after {len(scan.messages)} messages ({type(exc).__name__}: {exc})'
    if not scan.complete and not scan.problem:
        scan.problem = 'no summary (the recorder did not finish)'
    return scan


def _take(scan: FileScan, rec) -> None:
    if isinstance(rec, Schema):
        scan.schemas[rec.id] = rec
    elif isinstance(rec, Channel):
        scan.channels[rec.id] = rec
    elif isinstance(rec, Message):
        scan.messages.append(rec)


@dataclass
class Bag:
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


def open_bag(directory: str | Path, *, strict: bool = True, registry: TypeRegistry | None = None) -> Bag:
    """Read a bag directory. strict: raise BagError on any damaged file or unknown type; else keep
    what can be read (see Bag.problems)."""
    d = Path(directory)
    if not d.is_dir():
        raise BagError(f'{d}: no such bag directory')
    meta = None
    mpath = d / 'metadata.yaml'
    if mpath.exists():
        try:
            meta = yaml.safe_load(mpath.read_text())
            meta['rosbag2_bagfile_information']['version']
        except Exception as exc:  # noqa: BLE001
            raise BagError(f'{mpath}: not a rosbag2 metadata file ({exc})') from None
        names = meta['rosbag2_bagfile_information'].get('relative_file_paths') or []
        paths = [d / n for n in names]
        missing = [str(p) for p in paths if not p.exists()]
        if missing:
            raise BagError(f'{missing[0]}: listed in metadata.yaml but missing')
    else:
        if strict:
            raise BagError(f'{mpath}: missing (a bag left by a crash? run bag_recorder --repair {d})')
        paths = sorted(d.glob('*.mcap'), key=lambda p: _index(p))
    if not paths:
        raise BagError(f'{d}: no .mcap file')
    scans = [scan_file(p) for p in paths]
    topics: dict[str, tuple[str, list[dict]]] = {}
    registry = registry or TypeRegistry()
    for s in scans:
        for ch in s.channels.values():
            schema = s.schemas.get(ch.schema_id)
            msgtype = schema.name if schema else '?'
            qos = yaml.safe_load(ch.metadata.get('offered_qos_profiles', '') or '[]') or []
            topics.setdefault(ch.topic, (msgtype, qos if isinstance(qos, list) else []))
    bag = Bag(d, scans, meta, topics)
    if strict:
        if bag.problems:
            raise BagError(bag.problems[0])
        unknown = sorted({t for t, _ in topics.values() if not registry.known(t)})
        if unknown:
            raise BagError(f'{d}: unknown message type(s) {", ".join(unknown)}')
    return bag


def _index(p: Path) -> int:
    try:
        return int(p.stem.rsplit('_', 1)[1])
    except (IndexError, ValueError):
        return 0


# --- repair ----------------------------------------------------------------------------------------
def repair(directory: str | Path) -> dict:
    """Rewrite every MCAP file of a bag from what survives, with summary and indexes, and metadata.yaml.

    Returns the new metadata. Files are replaced atomically; the damaged originals are kept as
    ``*.mcap.damaged``.
    """
    d = Path(directory)
    if not d.is_dir():
        raise BagError(f'{d}: no such bag directory')
    paths = sorted(d.glob('*.mcap'), key=_index)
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
            for k, c in scan.channels.items():
                schema = scan.schemas.get(c.schema_id)
                qos = yaml.safe_load(c.metadata.get('offered_qos_profiles', '') or '[]') or []
                topics.setdefault(c.topic, TopicInfo(c.topic, schema.name if schema else '?', qos,
                                                     c.metadata.get('topic_type_hash', '')))
            start, end = None, 0
            for m in scan.messages:
                w.add_message(cid[m.channel_id], m.log_time, m.data, m.publish_time, m.sequence)
                topics[scan.channels[m.channel_id].topic].count += 1
                start = m.log_time if start is None else min(start, m.log_time)
                end = max(end, m.log_time)
            info = {'path': p.name, 'starting_time': {'nanoseconds_since_epoch': start or 0},
                    'duration': {'nanoseconds': max(0, end - (start or 0))}, 'message_count': len(scan.messages)}
            files.append(info)
            w.finish()
        if not scan.complete or scan.problem:
            p.replace(p.with_suffix('.mcap.damaged'))
        tmp.replace(p)
    starts = [f['starting_time']['nanoseconds_since_epoch'] for f in files if f['message_count']]
    ends = [f['starting_time']['nanoseconds_since_epoch'] + f['duration']['nanoseconds'] for f in files
            if f['message_count']]
    start = min(starts) if starts else 0
    meta = _metadata(topics.values(), files, start, (max(ends) - start) if ends else 0)
    write_metadata(d, meta)
    return meta


def read_metadata_record(path: Path) -> Mapping[str, str] | None:
    """The embedded rosbag2 metadata record of an MCAP file, if any."""
    for rec in StreamReader(str(path)).records:
        if isinstance(rec, Metadata) and rec.name == 'rosbag2':
            return rec.metadata
    return None

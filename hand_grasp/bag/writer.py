"""Writing a rosbag2 bag directory in MCAP storage, as rosbag2 on Jazzy writes it (no rclpy here).

A bag is a directory DIR with ``DIR_0.mcap`` (``DIR_1.mcap``, ... when split) and ``metadata.yaml``.
Each MCAP file has profile ``ros2``, one schema per message type (encoding ``ros2msg``, the full
definition text with its dependencies), one channel per topic (message encoding ``cdr``, channel
metadata ``offered_qos_profiles`` as YAML and ``topic_type_hash``), chunks with message indexes, a
summary, and the embedded rosbag2 metadata record (name ``rosbag2``, key ``serialized_metadata``).
Each message's MCAP ``sequence`` is its index in its topic (0, 1, 2, ... in write order, continued
across split files).

The writer closes a chunk at least every ``flush_interval`` seconds and writes it through to the
file (fsync in a background thread, so a slow disk sync never stalls the recording), so that after
a crash or a power cut the file reads back up to its last complete chunk (see repair.py).
"""
from __future__ import annotations

import io
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import yaml
from mcap.writer import CompressionType, Writer

from .errors import BagError
from .metadata import TopicInfo, file_entry, metadata, qos_yaml, span, write_metadata
from .qos import default_qos
from .registry import TypeRegistry

COMPRESSION = {'none': CompressionType.NONE, 'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4}


@dataclass
class _File:
    path: Path
    fh: io.BufferedWriter
    writer: Writer
    start: int | None = None     # ns, first log time
    end: int = 0                 # ns, last log time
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
    """Writes a rosbag2 MCAP bag directory; :meth:`close` finalizes it (summary + metadata.yaml).

    max_bytes, max_duration (s): split to a new file beyond them (0: never); flush_interval (s):
    the longest time a written message stays only in memory; chunk_size (bytes) of the MCAP chunks.
    """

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
        self._schemas: dict[str, int] = {}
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
        self.files.append(file_entry(path.name, 0, 0, 0))
        self._schemas = {}
        for t in self.topics.values():             # as rosbag2 does on a split: every topic in every file
            self._channel(t)
        self._io(fh.flush)

    def _io(self, fn: Callable[..., Any], *args: Any) -> Any:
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
            f.channels[topic.name] = f.writer.register_channel(topic.name, 'cdr', self._schemas[topic.msgtype],
                                                               {'offered_qos_profiles': qos_yaml(topic.qos),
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
        timestamp (default: log_time_ns), as rosbag2 on Jazzy writes them. Its MCAP sequence is the
        number of messages of ``topic`` written before it.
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
        """Close the current chunk and write it through when flush_interval (s, monotonic) has passed."""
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
        self.files[-1] = file_entry(f.path.name, f.start, f.end, f.count)
        meta = self.metadata()
        self._io(f.writer.add_metadata, 'rosbag2',
                 {'serialized_metadata': yaml.safe_dump(meta['rosbag2_bagfile_information'], sort_keys=False)})
        self._syncer.wait()           # no sync of this descriptor may still run when it is closed
        self._check_sync()
        self._io(f.writer.finish)
        self._io(f.fh.flush)
        self._io(os.fsync, f.fh.fileno())
        self._io(f.fh.close)
        self._file = None

    def metadata(self) -> dict:
        """The bag's metadata as it stands (the open file's messages included)."""
        files = list(self.files)
        f = self._file
        if f is not None and f.count:
            files[-1] = file_entry(f.path.name, f.start, f.end, f.count)
        start, duration = span(files)
        return metadata(self.topics.values(), files, start, duration)

    def close(self) -> dict:
        """Finish the open file and write metadata.yaml; returns the metadata."""
        if self.closed:
            return self.metadata()
        try:
            self._close_file()
        finally:
            self._syncer.stop()
        self.closed = True
        meta = self.metadata()
        write_metadata(self.dir, meta)
        return meta


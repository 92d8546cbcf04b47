"""Fast DDS shared memory in /dev/shm: the files a session's own processes held, and removing those
that such a process left behind when it was killed. No other file is touched.

Fast DDS gives each participant a segment ``fastrtps_<16 hex>`` and each port it listens on a file
``fastrtps_port<N>`` (with ``sem.fastrtps_port<N>_mutex``); each has a lock file ``<name>_el`` on
which its live owner holds a flock. A SIGKILLed owner cannot remove them, and its lock is then free.
Whether a free lock was ours cannot be told afterwards, so :class:`ShmTracker` looks while the
processes live: every ``interval`` s it reads /proc/locks and notes the lock files held by the
session's process or its descendants (the nodes and tools a test starts). At the end it removes
the noted files whose lock is free, that did not exist before it started, and that are still the
same files (same inode), so a name another process created meanwhile is left alone.
"""
from __future__ import annotations

import fcntl
import os
import re
import threading
from pathlib import Path

LOCK_SUFFIX = '_el'
_SEGMENT = re.compile(r'fastrtps_[0-9a-f]{16}')
_PORT = re.compile(r'fastrtps_port\d+')


def files_of(root: Path, name: str) -> list[Path] | None:
    """The files that go with lock ``<name>_el`` (the lock last); None for a name Fast DDS does not use."""
    if _SEGMENT.fullmatch(name):
        return [root / name, root / f'{name}{LOCK_SUFFIX}']
    if _PORT.fullmatch(name):
        return [root / name, root / f'sem.{name}_mutex', root / f'{name}{LOCK_SUFFIX}']
    return None


def lock_holders(text: str) -> dict[tuple[int, int, int], int]:
    """(device major, minor, inode) -> pid of each FLOCK in the text of /proc/locks."""
    out = {}
    for line in text.splitlines():
        parts = line.split()
        # '1: FLOCK  ADVISORY  WRITE 26644 00:1c:10180 0 EOF' (a '->' column marks a blocked waiter)
        if len(parts) < 6 or parts[1] != 'FLOCK' or '->' in parts:
            continue
        try:
            pid = int(parts[4])
            major, minor, inode = parts[5].split(':')
            out[(int(major, 16), int(minor, 16), int(inode))] = pid
        except ValueError:
            continue
    return out


def is_descendant(pid: int, ancestor: int, proc: str = '/proc') -> bool:
    """Whether ``pid`` is ``ancestor`` or one of its descendants (by the parent ids in /proc)."""
    seen = set()
    while pid > 1 and pid not in seen:
        if pid == ancestor:
            return True
        seen.add(pid)
        try:
            stat = Path(proc, str(pid), 'stat').read_text()
        except OSError:
            return False
        pid = int(stat.rsplit(')', 1)[1].split()[1])       # field 4, after the command in parentheses
    return pid == ancestor


def lock_is_free(lock: Path) -> bool:
    """Whether nobody holds the flock of ``lock`` (taking it for an instant)."""
    try:
        with open(lock, 'ab') as fd:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            fcntl.flock(fd, fcntl.LOCK_UN)
            return True
    except OSError:
        return False


class ShmTracker:
    """Notes the Fast DDS lock files held by process ``owner`` (default: this one) and its descendants.

    >>> t = ShmTracker(); t.start(); ...; t.stop(); t.remove_left_behind()
    """

    def __init__(self, root: str | Path = '/dev/shm', owner: int | None = None, interval: float = 0.25,
                 locks: str = '/proc/locks', proc: str = '/proc') -> None:
        self.root = Path(root)
        self.owner = os.getpid() if owner is None else owner
        self.interval, self.locks, self.proc = float(interval), locks, proc
        self.before: dict[str, int] = self._lock_files()      # lock file name -> inode, at the start
        self.owned: dict[str, int] = {}                       # lock files our processes held -> inode
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        try:
            st = os.stat(self.root)
            self._dev = (os.major(st.st_dev), os.minor(st.st_dev))
        except OSError:
            self._dev = (-1, -1)

    def _lock_files(self) -> dict[str, int]:
        try:
            return {e.name: e.inode() for e in os.scandir(self.root)
                    if e.name.endswith(LOCK_SUFFIX) and files_of(self.root, e.name[:-len(LOCK_SUFFIX)])}
        except OSError:
            return {}

    def scan(self) -> None:
        """Note the lock files that the owner or a descendant of it holds now."""
        try:
            holders = lock_holders(Path(self.locks).read_text())
        except OSError:
            return
        if not holders:
            return
        for name, inode in self._lock_files().items():
            pid = holders.get((*self._dev, inode))
            if pid is not None and name not in self.owned and is_descendant(pid, self.owner, self.proc):
                self.owned[name] = inode

    def _run(self) -> None:
        while not self._stop.wait(self.interval):
            self.scan()

    def start(self) -> 'ShmTracker':
        """Scan every ``interval`` s in a background thread until :meth:`stop`."""
        self.scan()
        self._thread = threading.Thread(target=self._run, name='shm-tracker', daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        self.scan()

    def remove_left_behind(self) -> int:
        """Remove the files of every noted lock that is now free, was not there at the start and is
        still the same file; returns how many locks (each with its segment or port files)."""
        removed = 0
        now = self._lock_files()
        for name, inode in self.owned.items():
            if now.get(name) != inode or self.before.get(name) == inode:
                continue
            lock = self.root / name
            if not lock_is_free(lock):
                continue
            for f in files_of(self.root, name[:-len(LOCK_SUFFIX)]) or []:
                try:
                    f.unlink(missing_ok=True)
                except OSError:
                    pass
            removed += 1
        return removed

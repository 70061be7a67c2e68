"""The session journal's writer: one JSON object per line, appended and fsynced before anyone is told
"accepted".

The format (version 2) and the reader are :mod:`.journal_format`'s; this module writes it. Version 1
lines (a snapshot of the learner after every change) are still read, and a version-1 journal resumed by
this writer goes on with version-2 lines.

Guarantees of :meth:`Journal.append`: it returns only once the line is written and fsynced; when the
write or the fsync fails (disk full, I/O error) the file is cut back to the end of the last good
line, nothing of the event stays behind to be written later (there is no write buffer: the line goes
to the file descriptor in one ``os.write`` loop) and :class:`JournalWriteError` says so. Reopening
drops a tail no writer acknowledged (a torn last line, NUL padding, blank lines), reports what was cut
(:attr:`Journal.notes`) and refuses damage anywhere else. Files are created 0600, a new folder 0700.
"""
from __future__ import annotations

import errno
import fcntl
import json
import math
import os
import stat
import threading
import time
from pathlib import Path
from typing import Any, Callable, Iterator, List, Optional, Tuple

# The format's names stay importable from here (the writer's callers import them with Journal).
from .journal_format import (CONTROL_EVENT_NAMES, EVENT_TYPES, JOURNAL_VERSION,  # noqa: F401
                             READABLE_VERSIONS, JournalError, parse_journal, unacknowledged_tail)

FILE_MODE = 0o600
DIR_MODE = 0o700


class JournalWriteError(JournalError):
    """An event could not be made durable (disk full, I/O error). The journal was cut back to its last
    good line, so the event is not in it; the caller must treat the event as never having happened."""


def _clean(value: Any) -> Any:
    """JSON-safe copy: numpy scalars/arrays to Python, non-finite floats to None (JSON has no NaN)."""
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if hasattr(value, "tolist"):          # numpy array or scalar
        return _clean(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def journal_path(journal_dir: os.PathLike | str, participant: str) -> Path:
    """``<journal_dir>/<participant>.jsonl``; the id must be a plain pseudonym (no path parts)."""
    from .participant_id import participant_id_problem
    why = participant_id_problem(participant)
    if why:
        raise JournalError(why)
    return Path(journal_dir) / f"{participant}.jsonl"


def make_private_dir(folder: os.PathLike | str) -> List[str]:
    """Create ``folder`` (and missing parents) with mode 0700 for participant data; return notes.

    An existing folder is left as it is (it may be shared, such as /tmp), with a note when group or
    others can read it."""
    d = Path(folder)
    notes: List[str] = []
    if not d.is_dir():
        d.mkdir(mode=DIR_MODE, parents=True, exist_ok=True)
        os.chmod(d, DIR_MODE)                 # the umask may have taken bits away from the owner
    else:
        mode = stat.S_IMODE(d.stat().st_mode)
        if mode & 0o077:
            notes.append(f"{d} is open to other users (mode {mode:04o}); participant data belongs in a "
                         f"0700 folder (chmod 700 {d})")
    return notes


def open_private(path: os.PathLike | str, flags: int) -> int:
    """``os.open`` of a participant file, created 0600 (an existing one of ours is tightened to 0600)."""
    fd = os.open(path, flags | os.O_CLOEXEC, FILE_MODE)
    try:
        st = os.fstat(fd)
        if stat.S_IMODE(st.st_mode) & 0o077 and st.st_uid == os.geteuid():
            os.fchmod(fd, FILE_MODE)
    except OSError:
        os.close(fd)
        raise
    return fd


def scan(data: bytes, where: str = "journal") -> Tuple[List[dict], int, str]:
    """Parse a journal's bytes with :func:`~.journal_format.parse_journal`: (events, length of the good
    part, a note on the unacknowledged tail past it or '').

    Raises JournalError with the line and column on damage that is not such a tail."""
    parsed = parse_journal(data, where)
    note = ""
    if parsed.tail:
        note = (f"{where}: cut {parsed.tail_bytes} bytes at the end from line {parsed.tail_line} on "
                f"({parsed.tail}): written by no acknowledged append")
    return parsed.events, parsed.good_end, note


def read_events(path: os.PathLike | str, *, repair: bool = False) -> List[dict]:
    """All events of a journal, in order (see :func:`scan` for what is refused).

    An unacknowledged tail is dropped; with ``repair`` it is also cut from the file (and a missing
    final newline added)."""
    p = Path(path)
    events, good_end, _ = scan(p.read_bytes(), str(p))
    if repair:
        fd = os.open(p, os.O_RDWR | os.O_CLOEXEC)
        try:
            _cut_to_good(fd, good_end)
        finally:
            os.close(fd)
    return events


def _cut_to_good(fd: int, good_end: int) -> int:
    """Cut the file behind ``fd`` to ``good_end`` bytes and end it with a newline; return its length."""
    size = os.fstat(fd).st_size
    if size > good_end:
        os.ftruncate(fd, good_end)
        os.fsync(fd)
    if good_end > 0:
        last = os.pread(fd, 1, good_end - 1)
        if last != b"\n":
            os.pwrite(fd, b"\n", good_end)
            os.fsync(fd)
            return good_end + 1
    return good_end


class Journal:
    """Append-only, fsynced JSON-lines journal of one participant's session (thread-safe).

    ``clock``: wall-clock seconds (time.time by default; injected in tests). ``fsync`` False only for
    fast simulations. ``write``/``sync``: the os.write/os.fsync seam (tests inject failures there).
    ``notes``: what opening found and did (a tail cut, a folder open to others), for the log.
    """

    def __init__(self, path: os.PathLike | str, clock: Callable[[], float] = time.time,
                 fsync: bool = True, write: Callable[[int, Any], int] = os.write,
                 sync: Callable[[int], None] = os.fsync) -> None:
        self.path = Path(path)
        self._clock = clock
        self._fsync = fsync
        self._write, self._sync = write, sync
        self._lock = threading.Lock()
        self.notes: List[str] = make_private_dir(self.path.parent)
        existed = self.path.exists()
        self._fd: Optional[int] = open_private(self.path, os.O_RDWR | os.O_APPEND | os.O_CREAT)
        try:
            # One writer per journal: a second session on the same participant (a node started twice,
            # a respawn before the old process died) is refused instead of interleaving lines.
            fcntl.flock(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(self._fd)
            self._fd = None
            raise JournalError(f"{self.path} is in use by another process (is a teach node for this "
                               "participant already running?)") from None
        try:
            data = self.path.read_bytes() if existed else b""
            self.events, good_end, note = scan(data, str(self.path))
            if note:
                self.notes.append(note)
            self._end = _cut_to_good(self._fd, good_end)
        except JournalError:
            self.close()
            raise
        except OSError as exc:
            self.close()
            raise JournalWriteError(f"the journal {self.path} cannot be opened and repaired "
                                    f"([Errno {exc.errno}] {exc.strerror or exc})") from exc
        self._dirty = False                 # a failed write whose bytes could not be cut yet
        if not existed:
            self._fsync_dir()

    @property
    def next_seq(self) -> int:
        return len(self.events)

    @property
    def size(self) -> int:
        """Bytes of the journal's good part (every acknowledged line)."""
        return self._end

    def append(self, type_: str, trial: int, **fields: Any) -> dict:
        """Write one event and return it once it is on disk (write + fsync).

        JournalWriteError when it cannot be: the file then ends where it did before the call."""
        if type_ not in EVENT_TYPES:
            raise JournalError(f"unknown event type {type_!r}")
        with self._lock:
            if self._fd is None:
                raise JournalWriteError(f"{self.path}: the journal is closed")
            ev = {"v": JOURNAL_VERSION, "seq": len(self.events), "t": self._clock(), "type": type_,
                  "trial": int(trial)}
            for k, v in fields.items():
                if k in ev:
                    raise JournalError(f"field {k!r} is reserved")
                ev[k] = _clean(v)
            line = (json.dumps(ev, separators=(",", ":"), allow_nan=False) + "\n").encode("utf-8")
            if self._dirty:
                self._cut_back("an earlier failed write")
            try:
                view, done = memoryview(line), 0
                while done < len(line):
                    n = self._write(self._fd, view[done:])
                    if not n or n < 0:
                        raise OSError(errno.EIO, "the write made no progress")
                    done += n
                if self._fsync:
                    self._sync(self._fd)
            except OSError as exc:
                self._dirty = True
                how = self._cut_back(exc.strerror or str(exc), raise_=False)
                raise JournalWriteError(f"the journal {self.path} cannot be written "
                                        f"([Errno {exc.errno}] {exc.strerror or exc}); {how}") from exc
            self._end += len(line)
            self.events.append(ev)
            return ev

    def _cut_back(self, why: str, raise_: bool = True) -> str:
        # Caller holds the lock. Truncating never needs free space, so this normally succeeds even on
        # a full disk; if it does not, every later append tries again before it writes.
        try:
            os.ftruncate(self._fd, self._end)
            if self._fsync:
                self._sync(self._fd)
        except OSError as exc:
            if raise_:
                raise JournalWriteError(f"the journal {self.path} still holds the remains of {why} and "
                                        f"cannot be cut back ({exc.strerror or exc})") from exc
            return f"its remains could not be cut yet ({exc.strerror or exc}): every append retries"
        self._dirty = False
        return "nothing of the event was kept"

    def _fsync_dir(self) -> None:
        # A new file's directory entry must reach the disk too, or a crash can lose the whole file.
        try:
            fd = os.open(self.path.parent, os.O_RDONLY)
        except OSError:
            return
        try:
            os.fsync(fd)
        except OSError:
            pass
        finally:
            os.close(fd)

    def close(self) -> None:
        with self._lock:
            if self._fd is not None:
                os.close(self._fd)
                self._fd = None

    def __iter__(self) -> Iterator[dict]:
        return iter(list(self.events))

    def last(self, type_: str) -> Optional[dict]:
        """The most recent event of ``type_`` (None if there is none)."""
        for ev in reversed(self.events):
            if ev["type"] == type_:
                return ev
        return None

"""The session journal: one JSON object per line, appended and fsynced before anyone is told "accepted".

Format (version 1, see docs/contracts.md): every line is
``{"v": 1, "seq": int, "t": unix seconds, "type": str, "trial": int, ...type-specific fields}``.
``seq`` counts from 0 without gaps. A process killed mid-write can leave a torn last line; opening the
journal again drops that tail (it was never acknowledged, since the fsync had not returned) and keeps
everything before it.
"""
from __future__ import annotations

import fcntl
import json
import math
import os
import threading
import time
from pathlib import Path
from typing import Any, Callable, Iterator, List, Optional

JOURNAL_VERSION = 1

EVENT_TYPES = (
    "session_started", "pair_proposed", "execution", "control", "feedback", "hit_mark",
    "demonstration", "learner_state", "session_paused", "session_resumed", "session_finished", "arm_status",
    "hit_correction",
)
"""Types a version-1 journal may hold."""

CONTROL_EVENT_NAMES = (
    "exploration", "speed", "demonstration_start", "demonstration_stop", "load_fallback", "replay",
    "heart", "guidance", "correction", "save_fallback", "emergency_stop", "mark_hit",
)


class JournalError(ValueError):
    """The journal file is malformed (not JSON, wrong version, seq gap) or cannot be written."""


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


def read_events(path: os.PathLike | str, *, repair: bool = False) -> List[dict]:
    """All events of a journal, in order.

    A torn last line (no trailing newline, not valid JSON) is dropped; with ``repair`` it is also cut
    from the file. Any other malformed line, a wrong version or a seq gap raises JournalError naming
    the line.
    """
    p = Path(path)
    data = p.read_bytes()
    events: List[dict] = []
    good_end = 0
    pos = 0
    lineno = 0
    while pos < len(data):
        nl = data.find(b"\n", pos)
        last = nl < 0
        raw = data[pos:] if last else data[pos:nl]
        lineno += 1
        try:
            ev = json.loads(raw.decode("utf-8"))
            if not isinstance(ev, dict):
                raise ValueError("not an object")
        except (ValueError, UnicodeDecodeError) as exc:
            if last or (nl == len(data) - 1 and not data[pos:nl].strip()):
                break                       # torn tail of a write that was never acknowledged
            raise JournalError(f"{p}:{lineno}: not a JSON object: {exc}") from None
        if last:
            # Complete JSON but no newline: the write got that far, the fsync may not have. It is a
            # whole event, so keep it and add the newline on repair.
            pass
        if ev.get("v") != JOURNAL_VERSION:
            raise JournalError(f"{p}:{lineno}: journal version {ev.get('v')!r}, this reader knows {JOURNAL_VERSION}")
        if ev.get("seq") != len(events):
            raise JournalError(f"{p}:{lineno}: seq {ev.get('seq')!r} where {len(events)} was expected")
        if ev.get("type") not in EVENT_TYPES:
            raise JournalError(f"{p}:{lineno}: unknown event type {ev.get('type')!r}")
        events.append(ev)
        pos = len(data) if last else nl + 1
        good_end = pos
    if repair and good_end < len(data):
        with open(p, "r+b") as fh:
            fh.truncate(good_end)
            fh.flush()
            os.fsync(fh.fileno())
    if repair and data and good_end == len(data) and not data.endswith(b"\n"):
        with open(p, "ab") as fh:
            fh.write(b"\n")
            fh.flush()
            os.fsync(fh.fileno())
    return events


class Journal:
    """Append-only, fsynced JSON-lines journal of one participant's session (thread-safe).

    ``clock``: wall-clock seconds (time.time by default; injected in tests).
    """

    def __init__(self, path: os.PathLike | str, clock: Callable[[], float] = time.time,
                 fsync: bool = True) -> None:
        self.path = Path(path)
        self._clock = clock
        self._fsync = fsync
        self._lock = threading.Lock()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        existed = self.path.exists()
        self._fh = open(self.path, "ab")
        try:
            # One writer per journal: a second session on the same participant (a node started twice,
            # a respawn before the old process died) is refused instead of interleaving lines.
            fcntl.flock(self._fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self._fh.close()
            raise JournalError(f"{self.path} is in use by another process (is a teach node for this "
                               "participant already running?)") from None
        try:
            self.events: List[dict] = read_events(self.path, repair=True) if existed else []
        except JournalError:
            self._fh.close()
            raise
        if not existed:
            self._fsync_dir()

    @property
    def next_seq(self) -> int:
        return len(self.events)

    def append(self, type_: str, trial: int, **fields: Any) -> dict:
        """Write one event and return it once it is on disk (flush + fsync)."""
        if type_ not in EVENT_TYPES:
            raise JournalError(f"unknown event type {type_!r}")
        with self._lock:
            ev = {"v": JOURNAL_VERSION, "seq": len(self.events), "t": self._clock(), "type": type_,
                  "trial": int(trial)}
            for k, v in fields.items():
                if k in ev:
                    raise JournalError(f"field {k!r} is reserved")
                ev[k] = _clean(v)
            line = json.dumps(ev, separators=(",", ":"), allow_nan=False) + "\n"
            try:
                self._fh.write(line.encode("utf-8"))
                self._fh.flush()
                if self._fsync:
                    os.fsync(self._fh.fileno())
            except OSError as exc:
                raise JournalError(f"{self.path}: cannot write the journal: {exc}") from exc
            self.events.append(ev)
            return ev

    def _fsync_dir(self) -> None:
        # A new file's directory entry must reach the disk too, or a crash can lose the whole file.
        try:
            fd = os.open(self.path.parent, os.O_RDONLY)
        except OSError:
            return
        try:
            os.fsync(fd)
        finally:
            os.close(fd)

    def close(self) -> None:
        with self._lock:
            if not self._fh.closed:
                self._fh.close()

    def __iter__(self) -> Iterator[dict]:
        return iter(list(self.events))

    def last(self, type_: str) -> Optional[dict]:
        """The most recent event of ``type_`` (None if there is none)."""
        for ev in reversed(self.events):
            if ev["type"] == type_:
                return ev
        return None

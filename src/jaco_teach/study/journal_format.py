"""The session journal's format and its one reader (docs/journal.md, docs/contracts.md "Journal").

Every line is ``{"v": 2, "seq": int, "t": unix seconds, "type": str, "trial": int, ...}``: ``v`` one of
:data:`READABLE_VERSIONS` and never lower than the line before, ``seq`` counting from 0 without gaps,
``t`` a finite number, ``type`` one of :data:`EVENT_TYPES`, ``trial`` an integer >= 0.

:func:`parse_journal` is the reader every part uses: the writer when it reopens a journal
(``study.journal``), the start check, the export, the resume and the analysis. It drops a tail no
writer acknowledged (a torn last line, NUL padding, blank lines: a crash mid-write) and refuses
everything else with :class:`JournalError` naming file, line and column. A file that no session could
have written (a line nested thousands of levels deep, an integer of 5000 digits) gets the same kind of
error, never a traceback or a huge allocation. Nothing here imports the rest of the package.
"""
from __future__ import annotations

import json
import math
import os
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Any, List, Optional, Sequence, Tuple

__all__ = ["JOURNAL_VERSION", "READABLE_VERSIONS", "EVENT_TYPES", "CONTROL_EVENT_NAMES", "MAX_TRIALS",
           "JournalError", "Line", "ParsedJournal", "unacknowledged_tail", "parse_journal", "parse_lines",
           "read_journal_text"]

JOURNAL_VERSION = 2
"""The version this package writes."""

READABLE_VERSIONS = (1, 2)
"""Versions this reader accepts; a journal's versions never decrease from line to line. The envelope
and the event types are the same in both (version 2 changed when ``learner_state`` is written)."""

EVENT_TYPES = (
    "session_started", "pair_proposed", "execution", "control", "feedback", "hit_mark",
    "demonstration", "learner_state", "session_paused", "session_resumed", "session_finished", "arm_status",
    "hit_correction",
)
"""Types a journal may hold (the same in versions 1 and 2)."""

CONTROL_EVENT_NAMES = (
    "exploration", "speed", "demonstration_start", "demonstration_stop", "load_fallback", "replay",
    "heart", "guidance", "correction", "save_fallback", "emergency_stop", "mark_hit",
)
"""Values of a ``control`` event's ``name``."""

MAX_TRIALS = 10_000
"""Largest ``trials`` a ``session_started`` may declare. The study has 40; the analysis allocates
arrays of this length per participant, so an absurd value must be refused before it is used (a
journal claiming 10^15 trials once asked for 1.78 PiB)."""


class JournalError(ValueError):
    """A journal is malformed, or cannot be opened or written.

    ``JournalError(path, line, column, message)`` for a place in a file (1-based; ``column`` counts
    characters; 0 = the whole file or line), ``JournalError(message)`` for a problem that has no place
    (a second writer, an unknown type handed to ``append``); then ``path`` is '' and line and column 0.
    """

    def __init__(self, *args: Any) -> None:
        if len(args) == 4:
            path, line, column, message = args
        elif len(args) == 1:
            path, line, column, message = "", 0, 0, args[0]
        else:
            raise TypeError("JournalError(message) or JournalError(path, line, column, message)")
        super().__init__(*args)               # the args, not the text: an error pickles across processes
        self.path, self.line, self.column, self.message = str(path), int(line), int(column), str(message)

    def __str__(self) -> str:
        if not self.path:
            return self.message
        where = self.path + (f", line {self.line}" if self.line else "") + \
            (f", column {self.column}" if self.column else "")
        return f"{where}: {self.message}"


def _short(v: object, limit: int = 60) -> str:
    # A hostile value (a list of a million items) must not turn the error message into the file.
    try:
        s = repr(v)
    except (RecursionError, ValueError):
        s = f"<{type(v).__name__}>"
    return s if len(s) <= limit else s[:limit] + "..."


def _col(text: str, key: str) -> int:
    """1-based column of ``"key"`` in a JSON line (1 if absent), to point errors at the field."""
    i = text.find(f'"{key}"')
    return i + 1 if i >= 0 else 1


class Line:
    """One parsed event with the text it came from, for errors that point at a field.

    ``path``: the journal; ``lineno``: 1-based line; ``text``: the raw line; ``ev``: the decoded object.
    """

    def __init__(self, path: str, lineno: int, text: str, ev: dict):
        self.path, self.lineno, self.text, self.ev = path, lineno, text, ev

    @property
    def type(self) -> str:
        return self.ev["type"]

    @property
    def trial(self) -> int:
        return self.ev["trial"]

    def fail(self, key: str, message: str) -> JournalError:
        """A :class:`JournalError` at the column of field ``key`` of this line."""
        return JournalError(self.path, self.lineno, _col(self.text, key), message)

    def get(self, key: str, kind: str, *, choices: Sequence = (), lo: Optional[float] = None,
            hi: Optional[float] = None, optional: bool = False) -> Any:
        """Field ``key`` checked to be of ``kind`` (bool, int, number = finite int or float, str, pair =
        two booleans, any), one of ``choices`` and within [lo, hi]; None if ``optional`` and absent."""
        if key not in self.ev:
            if optional:
                return None
            raise self.fail(key, f"{self.ev.get('type')} event lacks the field '{key}'")
        v = self.ev[key]
        if kind == "bool":
            ok = isinstance(v, bool)
        elif kind == "int":
            ok = isinstance(v, int) and not isinstance(v, bool)
        elif kind == "number":
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
        elif kind == "str":
            ok = isinstance(v, str)
        elif kind == "pair":           # [bool, bool], one flag per movement
            ok = isinstance(v, list) and len(v) == 2 and all(isinstance(b, bool) for b in v)
        else:
            ok = True
        if not ok:
            raise self.fail(key, f"'{key}' must be {kind.replace('pair', 'a pair of booleans')}, got {_short(v)}")
        if choices and v not in choices:
            raise self.fail(key, f"'{key}' must be one of {list(choices)}, got {_short(v)}")
        if (lo is not None and v < lo) or (hi is not None and v > hi):
            raise self.fail(key, f"'{key}' = {_short(v)} is out of range [{lo}, {hi}]")
        return v

    def number_or_none(self, key: str) -> float:
        """Optional finite number field as float; NaN when absent or null."""
        v = self.ev.get(key)
        if v is None:
            return math.nan
        return float(self.get(key, "number"))


def unacknowledged_tail(rest: bytes) -> Optional[str]:
    """What a journal's end ``rest`` (from the first line that does not parse) is, if it is a tail no
    writer acknowledged: a torn line (no newline after it), NUL padding (a crash after the file grew
    but before its blocks were written; newlines may follow the NULs) and blank lines, in any mix.
    None: it is damage (a line with content after it, or a complete line that is not an event)."""
    stop = min([i for i in (rest.find(b"\n"), rest.find(b"\x00")) if i >= 0], default=len(rest))
    fragment, after = rest[:stop], rest[stop:]
    if after.replace(b"\x00", b"").strip(b" \t\r\n"):
        return None                           # a line with content follows: damage in the middle
    torn = bool(fragment.strip(b" \t\r"))
    if torn and after.startswith(b"\n"):
        return None                           # a complete line that is not an event: damage
    parts = [f"a torn line of {len(fragment)} bytes"] if torn else []
    if b"\x00" in after:
        parts.append(f"{after.count(bytes(1))} NUL bytes")
    n_lines = after.count(b"\n")
    if n_lines:
        parts.append(f"{n_lines} line ends")
    return ", ".join(parts) or "blanks"


@dataclass(frozen=True)
class ParsedJournal:
    """What :func:`parse_journal` read: the checked ``lines``; ``good_end``, the bytes of the good part
    (every whole event); ``tail``, what the unacknowledged tail past it is ('' if there is none),
    starting on line ``tail_line`` and ``tail_bytes`` long."""
    lines: List[Line]
    good_end: int
    tail: str = ""
    tail_line: int = 0
    tail_bytes: int = 0

    @property
    def events(self) -> List[dict]:
        """The decoded events, in order."""
        return [ln.ev for ln in self.lines]


def _chars(raw: bytes) -> int:
    """Characters in the UTF-8 bytes ``raw`` (a broken sequence counts as one), for columns."""
    return len(raw.decode("utf-8", "replace"))


def _check_envelope(ln: Line, seq_expected: int, last_v: int) -> None:
    v = ln.ev.get("v")
    if v not in READABLE_VERSIONS or isinstance(v, bool):
        raise ln.fail("v", f"journal version {_short(v)}; this reader knows versions {list(READABLE_VERSIONS)}")
    if v < last_v:
        raise ln.fail("v", f"version {v} after a version-{last_v} line")
    seq = ln.get("seq", "int")
    if seq != seq_expected:
        raise ln.fail("seq", f"seq {_short(seq)} where {seq_expected} was expected (lines lost or duplicated)")
    ln.get("t", "number")
    type_ = ln.get("type", "str")
    if type_ not in EVENT_TYPES:
        raise ln.fail("type", f"unknown event type {_short(type_)}: 'type' must be one of {list(EVENT_TYPES)}")
    ln.get("trial", "int", lo=0)


def parse_journal(data: bytes, path: str = "journal") -> ParsedJournal:
    """Read a journal's bytes ``data`` into checked lines (the envelope of every line; the module says
    which). ``path`` names the file in errors.

    An unacknowledged tail (see :func:`unacknowledged_tail`) ends the reading and is described in the
    result; the writer fsyncs each line before it acknowledges it, so such a tail is nothing anybody
    was told had been recorded. Raises :class:`JournalError` with line and column for anything else: a
    line that is not JSON, not UTF-8 or not an object, an empty or NUL line with events after it, a
    version unknown or lower than the line before, a seq gap, a bad ``t``, ``type`` or ``trial``.
    """
    lines: List[Line] = []
    pos, lineno, good_end, last_v = 0, 0, 0, 0
    while pos < len(data):
        nl = data.find(b"\n", pos)
        last = nl < 0
        raw = data[pos:] if last else data[pos:nl]
        lineno += 1
        problem: Optional[Tuple[int, str]] = None      # (column, message): the line is no event
        text, ev = "", None
        if b"\x00" in raw:
            problem = (_chars(raw[:raw.find(b"\x00")]) + 1, "not valid JSON: NUL bytes inside the journal")
        elif not raw.strip():
            problem = (1, "empty line inside the journal")
        else:
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError as exc:
                problem = (_chars(raw[:exc.start]) + 1,
                           f"not UTF-8 (byte {raw[exc.start]:#04x}); journals are written as UTF-8, so this "
                           f"line was changed by something else")
            else:
                try:
                    ev = json.loads(text)
                except json.JSONDecodeError as exc:
                    problem = (exc.colno, f"not valid JSON: {exc.msg}")
                except RecursionError:
                    raise JournalError(path, lineno, 1, "JSON nested too deeply to read (a session never "
                                                        "writes more than a few levels)") from None
                except ValueError as exc:          # e.g. an integer of more than 4300 digits
                    raise JournalError(path, lineno, 1, f"not a readable JSON value: {exc}") from None
        if problem is not None:
            kind = unacknowledged_tail(data[pos:])
            if kind is not None:
                return ParsedJournal(lines, good_end, kind, lineno, len(data) - pos)
            raise JournalError(path, lineno, *problem)
        if not isinstance(ev, dict):
            raise JournalError(path, lineno, 1, f"each line must be a JSON object, got {type(ev).__name__}")
        ln = Line(path, lineno, text, ev)
        _check_envelope(ln, len(lines), last_v)
        last_v = ev["v"]
        lines.append(ln)
        # Complete JSON without its newline: the write got that far, the fsync perhaps not. It is a
        # whole event, so it is kept (and the writer adds the newline when it reopens the file).
        pos = len(data) if last else nl + 1
        good_end = pos
    return ParsedJournal(lines, good_end)


def parse_lines(text: str, path: str) -> Tuple[List[Line], List[str]]:
    """:func:`parse_journal` of a journal's text: (lines, notes), a note when an unacknowledged tail
    was dropped. ``text`` as :func:`read_journal_text` returns it (bytes that are not UTF-8 kept as
    surrogate escapes, so that a torn multi-byte character in a tail is dropped like the writer drops
    it, and one anywhere else is refused with its line and column)."""
    parsed = parse_journal(text.encode("utf-8", "surrogateescape"), path)
    notes = []
    if parsed.tail and parsed.tail != "blanks":
        notes.append(f"line {parsed.tail_line}: unacknowledged tail of a crash mid-write ignored ({parsed.tail})")
    return parsed.lines, notes


def read_journal_text(path: os.PathLike | str) -> str:
    """The text of the journal file at ``path``: UTF-8, any byte that is not kept as a surrogate escape
    (:func:`parse_lines` turns it back into the byte and decides whether it is damage).

    Raises :class:`JournalError` (line 0) when it is not a regular file (a folder or a FIFO that happens
    to be named ``*.jsonl``) or cannot be read.
    """
    p = str(path)
    try:
        st = os.stat(p)
    except OSError as exc:
        raise JournalError(p, 0, 0, f"cannot read: {exc.strerror}") from None
    if stat.S_ISDIR(st.st_mode):
        raise JournalError(p, 0, 0, "is a folder, not a journal file; move it out of the journal folder")
    if not stat.S_ISREG(st.st_mode):
        raise JournalError(p, 0, 0, "is not a regular file (a device, FIFO or socket); journals are plain files")
    try:
        raw = Path(p).read_bytes()
    except OSError as exc:
        raise JournalError(p, 0, 0, f"cannot read: {exc.strerror}") from None
    return raw.decode("utf-8", "surrogateescape")

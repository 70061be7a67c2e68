"""Reading session journals for the analysis: tolerant of a torn last line, strict and precise about
everything else, and safe against hostile files.

The journal format is docs/contracts.md ("Journal"); ``study.journal`` writes it. This reader is the
analysis' own (the writer's ``read_events`` stops at the first problem and assumes a sane file): it
checks every line's envelope (``v``, ``seq``, ``t``, ``type``, ``trial``) and reports each problem as
:class:`JournalError` with file, line and column. A file that no session could have written (a folder
named ``x.jsonl``, a FIFO, a line nested thousands of levels deep, an integer of 5000 digits, a session
of 10^15 trials) gets the same kind of error, never a traceback or a huge allocation.
"""
from __future__ import annotations

import json
import math
import os
import stat
from pathlib import Path
from typing import List, Sequence, Tuple

__all__ = ["JOURNAL_VERSION", "EVENT_TYPES", "MAX_TRIALS", "JournalError", "Line", "parse_lines",
           "read_journal_text"]

JOURNAL_VERSION = 2
READABLE_VERSIONS = (1, 2)
"""Versions read (docs/journal.md); the envelope and the fields used here are the same in both."""

EVENT_TYPES = ("session_started", "pair_proposed", "execution", "control", "feedback", "hit_mark",
               "demonstration", "learner_state", "session_paused", "session_resumed", "session_finished", "arm_status",
               "hit_correction")

MAX_TRIALS = 10_000
"""Largest ``trials`` a ``session_started`` may declare. The study has 40; the analysis allocates
arrays of this length per participant, so an absurd value must be refused before it is used (a
journal claiming 10^15 trials once asked for 1.78 PiB)."""


class JournalError(ValueError):
    """A journal is malformed; ``path``, ``line`` and ``column`` (1-based characters; 0 = the whole file
    or line) say where."""

    def __init__(self, path: str, line: int, column: int, message: str):
        self.path, self.line, self.column = path, line, column
        where = path + (f", line {line}" if line else "") + (f", column {column}" if column else "")
        super().__init__(f"{where}: {message}")


def _col(line: str, key: str) -> int:
    """1-based column of ``"key"`` in a JSON line (1 if absent), to point errors at the field."""
    i = line.find(f'"{key}"')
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

    def get(self, key: str, kind: str, *, choices: Sequence = (), lo: float | None = None,
            hi: float | None = None, optional: bool = False):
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


def _short(v: object, limit: int = 60) -> str:
    # A hostile value (a list of a million items) must not turn the error message into the file.
    try:
        s = repr(v)
    except (RecursionError, ValueError):
        s = f"<{type(v).__name__}>"
    return s if len(s) <= limit else s[:limit] + "..."


def _decode(raw: str, path: str, lineno: int) -> object:
    try:
        return json.loads(raw)
    except json.JSONDecodeError:
        raise
    except RecursionError:
        raise JournalError(path, lineno, 1, "JSON nested too deeply to read (a session never writes "
                                            "more than a few levels)") from None
    except ValueError as exc:          # e.g. an integer of more than 4300 digits
        raise JournalError(path, lineno, 1, f"not a readable JSON value: {exc}") from None


def parse_lines(text: str, path: str) -> Tuple[List[Line], List[str]]:
    """Split a journal's text into checked :class:`Line` objects (envelope fields validated: ``v`` in
    1, 2 and never lower than the line before, ``seq`` counting from 0 without gaps, ``t`` a finite
    number, ``type`` known, ``trial`` >= 0).

    Returns (lines, notes); a tail no writer acknowledged (a torn last line, NUL padding, blank lines:
    a crash mid-write) is dropped with a note, as the writer itself cuts it on reopening. Raises
    :class:`JournalError` for anything else, an empty or NUL line with events after it included.
    """
    from jaco_teach.study.journal import unacknowledged_tail
    lines: List[Line] = []
    notes: List[str] = []
    raw_lines = text.split("\n")
    last_v = 0

    def tail(i: int) -> bool:
        # The writer fsyncs each line before acknowledging it, so such a tail is nothing anybody was
        # told had been recorded.
        kind = unacknowledged_tail("\n".join(raw_lines[i - 1:]).encode("utf-8", "replace"))
        if kind is not None and kind != "blanks":
            notes.append(f"line {i}: unacknowledged tail of a crash mid-write ignored ({kind})")
        return kind is not None

    for i, raw in enumerate(raw_lines, 1):
        if not raw.strip() or "\x00" in raw:
            if tail(i):
                break
            if not raw.strip():
                raise JournalError(path, i, 1, "empty line inside the journal")
            raise JournalError(path, i, raw.find("\x00") + 1, "not valid JSON: NUL bytes inside the journal")
        try:
            ev = _decode(raw, path, i)
        except json.JSONDecodeError as exc:
            if tail(i):
                break
            raise JournalError(path, i, exc.colno, f"not valid JSON: {exc.msg}") from None
        if not isinstance(ev, dict):
            raise JournalError(path, i, 1, f"each line must be a JSON object, got {type(ev).__name__}")
        ln = Line(path, i, raw, ev)
        v = ev.get("v")
        if v not in READABLE_VERSIONS or isinstance(v, bool):
            raise ln.fail("v", f"journal version {_short(v)}; this reader knows versions {list(READABLE_VERSIONS)}")
        if v < last_v:
            raise ln.fail("v", f"version {v} after a version-{last_v} line")
        last_v = v
        seq = ln.get("seq", "int")
        if seq != len(lines):
            raise ln.fail("seq", f"seq {_short(seq)} where {len(lines)} was expected (lines lost or duplicated)")
        ln.get("t", "number")
        ln.get("type", "str", choices=EVENT_TYPES)
        ln.get("trial", "int", lo=0)
        lines.append(ln)
    return lines, notes


def read_journal_text(path: os.PathLike | str) -> str:
    """The text of the journal file at ``path`` (UTF-8).

    Raises :class:`JournalError` (line 0) when it is not a regular file (a folder or a FIFO that happens
    to be named ``*.jsonl``), cannot be read, or (with the line and column) is not UTF-8.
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
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise JournalError(p, line, col, f"not UTF-8 (byte {raw[exc.start]:#04x}); journals are written "
                                         f"as UTF-8, so this file was changed by something else") from None

"""Reading the post-interaction questionnaires (CSV) of a study.

Three files, each with a header row; column order is free, names are fixed (see docs/analysis.md):

- satisfaction: ``participant, group, satisfaction``; one row per participant, satisfaction is the
  5-point Likert answer 1..5 (1 = not at all satisfied, 5 = very satisfied), group 1 or 2.
- SUS: ``participant, modality, q1 .. q10``; one row per participant and meta-modality, each item the
  raw answer 1..5 (1 = strongly disagree, 5 = strongly agree), items in Brooke's order.
- ranking: ``participant, modality, rank, reason, reason_category``; one row per participant and ranked
  meta-modality, rank 1 = best; a participant's ranks are 1..n without gaps or repeats. ``reason`` is
  free text (may be empty), ``reason_category`` a short label from the lab's coding scheme (may be
  empty when there is no reason).

Encoding: UTF-8 (a byte-order mark from spreadsheet exports is accepted). A file that is not UTF-8 is
read as Windows-1252 (what Excel writes for "CSV" on a German Windows; Latin-1 when a byte is undefined
in Windows-1252) and :func:`decode` returns a note saying so, with the non-ASCII characters as read,
so that a wrong guess is visible; an explicit ``encoding`` turns the guess off. The delimiter is a
comma, or a semicolon when the header line has semicolons and no commas (German spreadsheet exports).
Extra columns are refused, so a misspelt column name cannot silently drop data.

Every problem of a file is reported at once: :class:`QuestionnaireError` names the file, line and
column (1-based field number and name) of the first and holds all of them in ``errors``; its message
lists each on its own line.
"""
from __future__ import annotations

import codecs
import csv
import io
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence, Tuple

__all__ = [
    "META_MODALITIES", "QuestionnaireError", "SatisfactionRow", "SusRow", "RankingRow",
    "read_satisfaction", "read_sus", "read_ranking", "read_questionnaire", "decode",
    "parse_satisfaction", "parse_sus", "parse_ranking",
    "SATISFACTION_COLUMNS", "SUS_COLUMNS", "RANKING_COLUMNS", "MAX_ERRORS",
]

META_MODALITIES: Tuple[str, ...] = ("guidance", "correction", "demonstration", "exploration", "speed",
                                    "fallback")
"""The six meta-modalities of the paper, as written in the questionnaire files (lower case)."""

SATISFACTION_COLUMNS: Tuple[str, ...] = ("participant", "group", "satisfaction")
SUS_COLUMNS: Tuple[str, ...] = ("participant", "modality") + tuple(f"q{i}" for i in range(1, 11))
RANKING_COLUMNS: Tuple[str, ...] = ("participant", "modality", "rank", "reason", "reason_category")

MAX_ERRORS = 200
"""Errors listed per file; a file with more (the wrong file, say) ends its list with a count."""


class QuestionnaireError(ValueError):
    """A questionnaire file is malformed; ``path``, ``line`` and ``column`` (1-based, 0 = whole row or
    file) say where the first problem is; ``errors`` holds every problem found in the file (each a
    QuestionnaireError of its own, ``[self]`` for a single one)."""

    def __init__(self, path: str, line: int, column: int, message: str, column_name: str = "",
                 errors: Optional[Sequence["QuestionnaireError"]] = None):
        self.path, self.line, self.column, self.column_name = path, line, column, column_name
        self.message = message
        where = f"{path}, line {line}" if line else path
        if column:
            where += f", column {column}" + (f" ({column_name})" if column_name else "")
        self.errors: List[QuestionnaireError] = list(errors) if errors else [self]
        text = f"{where}: {message}"
        if len(self.errors) > 1:
            # one problem per line, the first (this one's) first
            text = "\n".join([text] + [str(e) for e in self.errors[1:]])
        super().__init__(text)

    @classmethod
    def several(cls, errors: Sequence["QuestionnaireError"], more: int = 0) -> "QuestionnaireError":
        """One error carrying all of ``errors`` (in file order); ``more`` not listed ones are counted."""
        errs = sorted(errors, key=lambda e: e.line)           # stable: in the order found within a line
        if more:
            errs.append(cls(errs[0].path, 0, 0, f"... and {more} more errors in this file"))
        first = errs[0]
        return cls(first.path, first.line, first.column, first.message, first.column_name, errs)


@dataclass(frozen=True)
class SatisfactionRow:
    """One participant's overall satisfaction (Likert 1..5) and group (1|2)."""
    participant: str
    group: int
    satisfaction: int
    line: int
    group_column: int = 0


@dataclass(frozen=True)
class SusRow:
    """One participant's ten raw SUS answers (each 1..5, Brooke's item order) for one meta-modality."""
    participant: str
    modality: str
    items: Tuple[int, ...]
    line: int


@dataclass(frozen=True)
class RankingRow:
    """One participant's rank (1 = best) of one meta-modality, with the free-text reason and its
    category."""
    participant: str
    modality: str
    rank: int
    reason: str
    reason_category: str
    line: int


class _Errors:
    """Collects a file's errors; a failing cell records its error and yields None."""

    def __init__(self) -> None:
        self.items: List[QuestionnaireError] = []
        self.more = 0

    def add(self, e: QuestionnaireError) -> None:
        if len(self.items) < MAX_ERRORS:
            self.items.append(e)
        else:
            self.more += 1

    def check(self, fn: Callable, *args):
        try:
            return fn(*args)
        except QuestionnaireError as e:
            self.add(e)
            return None

    def raise_if_any(self) -> None:
        if self.items:
            if len(self.items) == 1 and not self.more:
                raise self.items[0]
            raise QuestionnaireError.several(self.items, self.more)


class _Cell:
    """Where a value came from, to put into an error."""

    def __init__(self, path: str, line: int, column: int, name: str, text: str):
        self.path, self.line, self.column, self.name, self.text = path, line, column, name, text

    def fail(self, message: str) -> QuestionnaireError:
        return QuestionnaireError(self.path, self.line, self.column, message, self.name)

    def integer(self, lo: int, hi: int, what: str) -> int:
        s = self.text.strip()
        if not s:
            raise self.fail(f"missing {what} (expected a whole number {lo}..{hi})")
        try:
            v = int(s) if len(s) < 20 else None
        except ValueError:
            v = None
        if v is None:
            raise self.fail(f"{what} {s[:40]!r} is not a whole number (expected {lo}..{hi})")
        if not lo <= v <= hi:
            raise self.fail(f"{what} {v} is out of range (expected {lo}..{hi})")
        return v

    def word(self, what: str) -> str:
        s = self.text.strip()
        if not s:
            raise self.fail(f"missing {what}")
        return s

    def choice(self, choices: Sequence[str], what: str) -> str:
        s = self.text.strip().lower()
        if s not in choices:
            raise self.fail(f"unknown {what} {self.text.strip()[:40]!r}; expected one of {list(choices)}")
        return s


def _rows(text: str, path: str, columns: Sequence[str], errors: _Errors) -> List[Tuple[int, Dict[str, _Cell]]]:
    """Split CSV ``text`` into (line, {column: cell}) after checking the header against ``columns``.
    Problems of the header stop here (nothing else can be read); row problems are collected."""
    if text.startswith("\ufeff"):
        text = text[1:]
    first = text.split("\n", 1)[0]
    delimiter = ";" if (";" in first and "," not in first) else ","
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=delimiter, strict=True)
    out: List[Tuple[int, Dict[str, _Cell]]] = []
    header: List[str] | None = None
    prev_end = 0
    try:
        for fields in reader:
            line = prev_end + 1          # a quoted field may span lines: report where the row starts
            prev_end = reader.line_num
            if not fields or all(not f.strip() for f in fields):
                continue                 # blank lines (and trailing ones from spreadsheets) carry nothing
            if header is None:
                header = [f.strip().lower() for f in fields]
                bad = []
                for i, name in enumerate(header, 1):
                    if not name:
                        continue         # spreadsheets add unnamed empty columns; their cells must be empty
                    if name not in columns:
                        bad.append(QuestionnaireError(path, line, i, f"unknown column {name[:40]!r}; expected "
                                                      f"the columns {list(columns)}", name[:40]))
                    elif header.index(name) != i - 1:
                        bad.append(QuestionnaireError(path, line, i, f"column {name!r} appears twice", name))
                missing = [c for c in columns if c not in header]
                if missing:
                    bad.append(QuestionnaireError(path, line, 0, f"header lacks the column(s) {missing}"))
                if bad:
                    for e in bad:
                        errors.add(e)
                    return []
                continue
            if len(fields) != len(header):
                col = min(len(fields), len(header)) + 1
                errors.add(QuestionnaireError(path, line, col, f"row has {len(fields)} fields, the header "
                                              f"has {len(header)}"))
                continue
            ok = True
            for i, (name, f) in enumerate(zip(header, fields), 1):
                if not name and f.strip():
                    errors.add(QuestionnaireError(path, line, i,
                                                  f"value {f.strip()[:40]!r} in a column without a name"))
                    ok = False
            if ok:
                out.append((line, {name: _Cell(path, line, i, name, f)
                                   for i, (name, f) in enumerate(zip(header, fields), 1) if name}))
    except csv.Error as exc:
        errors.add(QuestionnaireError(path, reader.line_num, 0, f"not valid CSV: {exc} (nothing after this "
                                      f"line was read)"))
    if header is None and not errors.items:
        errors.add(QuestionnaireError(path, 1, 0, f"empty file; expected a header with {list(columns)}"))
    return out


def _duplicate(seen: Dict[tuple, int], key: tuple, cell: _Cell, what: str) -> None:
    if key in seen:
        raise cell.fail(f"{what} already given on line {seen[key]}")
    seen[key] = cell.line


def parse_satisfaction(text: str, path: str = "<satisfaction>") -> List[SatisfactionRow]:
    """Parse the satisfaction CSV text; ``path`` only names the file in errors."""
    errs, out, seen = _Errors(), [], {}
    for line, c in _rows(text, path, SATISFACTION_COLUMNS, errs):
        p = errs.check(c["participant"].word, "participant id")
        if p is not None:
            errs.check(_duplicate, seen, (p,), c["participant"], f"participant {p!r}")
        g = errs.check(c["group"].integer, 1, 2, "group")
        s = errs.check(c["satisfaction"].integer, 1, 5, "satisfaction")
        if None not in (p, g, s):
            out.append(SatisfactionRow(p, g, s, line, c["group"].column))
    errs.raise_if_any()
    return out


def parse_sus(text: str, path: str = "<sus>") -> List[SusRow]:
    """Parse the SUS CSV text (raw answers, not scores); ``path`` only names the file in errors."""
    errs, out, seen = _Errors(), [], {}
    for line, c in _rows(text, path, SUS_COLUMNS, errs):
        p = errs.check(c["participant"].word, "participant id")
        m = errs.check(c["modality"].choice, META_MODALITIES, "modality")
        if p is not None and m is not None:
            errs.check(_duplicate, seen, (p, m), c["modality"], f"SUS of {p!r} for {m!r}")
        items = tuple(errs.check(c[f"q{i}"].integer, 1, 5, f"SUS item {i}") for i in range(1, 11))
        if p is not None and m is not None and None not in items:
            out.append(SusRow(p, m, items, line))
    errs.raise_if_any()
    return out


def parse_ranking(text: str, path: str = "<ranking>") -> List[RankingRow]:
    """Parse the ranking CSV text and check each participant's ranks are 1..n, each once."""
    errs = _Errors()
    out: List[RankingRow] = []
    seen: Dict[tuple, int] = {}
    rank_cells: Dict[str, List[Tuple[int, _Cell]]] = {}
    for line, c in _rows(text, path, RANKING_COLUMNS, errs):
        p = errs.check(c["participant"].word, "participant id")
        m = errs.check(c["modality"].choice, META_MODALITIES, "modality")
        if p is not None and m is not None:
            errs.check(_duplicate, seen, (p, m), c["modality"], f"a rank of {p!r} for {m!r}")
        r = errs.check(c["rank"].integer, 1, len(META_MODALITIES), "rank")
        if p is not None and r is not None:
            if errs.check(_duplicate, seen, (p, "#rank", r), c["rank"], f"rank {r} of {p!r}") is None:
                rank_cells.setdefault(p, []).append((r, c["rank"]))
        if None not in (p, m, r):
            out.append(RankingRow(p, m, r, c["reason"].text.strip(), c["reason_category"].text.strip(), line))
    for p, cells in rank_cells.items():
        n = len(cells)
        for r, cell in cells:
            if r > n:
                errs.add(cell.fail(f"rank {r} of {p!r}, who ranked only {n} modalities: ranks must be "
                                   f"1..{n} without gaps"))
    errs.raise_if_any()
    return out


def decode(raw: bytes, path: str, encoding: Optional[str] = None) -> Tuple[str, str]:
    """Text of a questionnaire file's bytes and a note ('' for UTF-8 or a given ``encoding``).

    Without ``encoding``: UTF-8, else Windows-1252, else Latin-1 (which never fails), with a note that
    names the guess and shows the non-ASCII characters as read. With ``encoding`` (any Python codec
    name): that one, and a decoding error names the line.
    """
    nul = raw.find(b"\x00")
    if nul >= 0 and (encoding or "").lower().replace("-", "").replace("_", "")[:6] not in ("utf16", "utf32"):
        what = "a ZIP file such as an Excel workbook (.xlsx)" if raw.startswith(b"PK\x03\x04") else "binary data"
        raise QuestionnaireError(path, raw[:nul].count(b"\n") + 1, 0,
                                 f"contains NUL bytes, so it is {what}, not a CSV text file; save it as CSV "
                                 f"(or give --encoding utf-16 for a UTF-16 export)")
    if encoding is not None:
        try:
            codecs.lookup(encoding)
        except LookupError:
            raise QuestionnaireError(path, 0, 0, f"unknown encoding {encoding!r}") from None
        try:
            return raw.decode(encoding), ""
        except UnicodeDecodeError as exc:
            line = raw[:exc.start].count(b"\n") + 1
            raise QuestionnaireError(path, line, 0, f"not {encoding} (byte {raw[exc.start]:#04x} cannot be "
                                     f"decoded); save the file as UTF-8 or give its encoding") from None
    try:
        return raw.decode("utf-8"), ""
    except UnicodeDecodeError as exc:
        first_bad = raw[:exc.start].count(b"\n") + 1
    for enc, name in (("cp1252", "Windows-1252 (Excel's CSV on Windows)"), ("latin-1", "Latin-1")):
        try:
            text = raw.decode(enc)
        except UnicodeDecodeError:
            continue
        odd = sorted({ch for ch in text if ord(ch) > 127})
        shown = " ".join(odd[:20]) + (" ..." if len(odd) > 20 else "")
        return text, (f"{path} is not UTF-8 (first at line {first_bad}); read as {name}. Characters beyond "
                      f"ASCII as read: {shown}. If they look wrong, give the file's encoding "
                      f"(--encoding) or save it as UTF-8.")
    raise AssertionError("latin-1 decodes any bytes")  # pragma: no cover


_PARSERS = {"satisfaction": parse_satisfaction, "sus": parse_sus, "ranking": parse_ranking}


def read_questionnaire(kind: str, path: os.PathLike | str, encoding: Optional[str] = None) -> Tuple[list, str]:
    """Read questionnaire file ``path`` of ``kind`` (satisfaction | sus | ranking): (rows, note), the
    note from :func:`decode` ('' when the file is UTF-8 or ``encoding`` was given)."""
    if kind not in _PARSERS:
        raise ValueError(f"unknown questionnaire kind {kind!r}; expected one of {list(_PARSERS)}")
    p = str(path)
    if Path(p).is_dir():
        raise QuestionnaireError(p, 0, 0, "is a folder, not a CSV file")
    try:
        raw = Path(p).read_bytes()
    except OSError as exc:
        raise QuestionnaireError(p, 0, 0, f"cannot read: {exc.strerror}") from None
    text, note = decode(raw, p, encoding)
    return _PARSERS[kind](text, p), note


def read_satisfaction(path: os.PathLike | str, encoding: Optional[str] = None) -> List[SatisfactionRow]:
    """Read a satisfaction CSV file (schema in the module docstring)."""
    return read_questionnaire("satisfaction", path, encoding)[0]


def read_sus(path: os.PathLike | str, encoding: Optional[str] = None) -> List[SusRow]:
    """Read a SUS CSV file (schema in the module docstring)."""
    return read_questionnaire("sus", path, encoding)[0]


def read_ranking(path: os.PathLike | str, encoding: Optional[str] = None) -> List[RankingRow]:
    """Read a ranking CSV file (schema in the module docstring)."""
    return read_questionnaire("ranking", path, encoding)[0]

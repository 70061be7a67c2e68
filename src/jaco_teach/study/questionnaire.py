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

Files are UTF-8 (a byte-order mark from spreadsheet exports is accepted); the delimiter is a comma, or a
semicolon when the header line has semicolons and no commas (German spreadsheet exports). Extra
columns are refused, so a misspelt column name cannot silently drop data. Every problem raises
:class:`QuestionnaireError` naming the file, the line and the column (1-based field number and name).
"""
from __future__ import annotations

import csv
import io
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, List, Sequence, Tuple

__all__ = [
    "META_MODALITIES", "QuestionnaireError", "SatisfactionRow", "SusRow", "RankingRow",
    "read_satisfaction", "read_sus", "read_ranking",
    "parse_satisfaction", "parse_sus", "parse_ranking",
    "SATISFACTION_COLUMNS", "SUS_COLUMNS", "RANKING_COLUMNS",
]

META_MODALITIES: Tuple[str, ...] = ("guidance", "correction", "demonstration", "exploration", "speed",
                                    "fallback")
"""The six meta-modalities of the paper, as written in the questionnaire files (lower case)."""

SATISFACTION_COLUMNS: Tuple[str, ...] = ("participant", "group", "satisfaction")
SUS_COLUMNS: Tuple[str, ...] = ("participant", "modality") + tuple(f"q{i}" for i in range(1, 11))
RANKING_COLUMNS: Tuple[str, ...] = ("participant", "modality", "rank", "reason", "reason_category")


class QuestionnaireError(ValueError):
    """A questionnaire file is malformed; ``path``, ``line`` and ``column`` (1-based, 0 = whole row or
    file) say where."""

    def __init__(self, path: str, line: int, column: int, message: str, column_name: str = ""):
        self.path, self.line, self.column, self.column_name = path, line, column, column_name
        where = f"{path}, line {line}" if line else path
        if column:
            where += f", column {column}" + (f" ({column_name})" if column_name else "")
        super().__init__(f"{where}: {message}")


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
            v = int(s)
        except ValueError:
            raise self.fail(f"{what} {s!r} is not a whole number (expected {lo}..{hi})") from None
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
            raise self.fail(f"unknown {what} {self.text.strip()!r}; expected one of {list(choices)}")
        return s


def _rows(text: str, path: str, columns: Sequence[str]) -> List[Tuple[int, Dict[str, _Cell]]]:
    """Split CSV ``text`` into (line, {column: cell}) after checking the header against ``columns``."""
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
                for i, name in enumerate(header, 1):
                    if not name:
                        continue         # spreadsheets add unnamed empty columns; their cells must be empty
                    if name not in columns:
                        raise QuestionnaireError(path, line, i, f"unknown column {name!r}; expected "
                                                 f"the columns {list(columns)}", name)
                    if header.index(name) != i - 1:
                        raise QuestionnaireError(path, line, i, f"column {name!r} appears twice", name)
                missing = [c for c in columns if c not in header]
                if missing:
                    raise QuestionnaireError(path, line, 0, f"header lacks the column(s) {missing}")
                continue
            if len(fields) != len(header):
                col = min(len(fields), len(header)) + 1
                raise QuestionnaireError(path, line, col, f"row has {len(fields)} fields, the header "
                                         f"has {len(header)}")
            for i, (name, f) in enumerate(zip(header, fields), 1):
                if not name and f.strip():
                    raise QuestionnaireError(path, line, i, f"value {f.strip()!r} in a column without a name")
            out.append((line, {name: _Cell(path, line, i, name, f)
                               for i, (name, f) in enumerate(zip(header, fields), 1) if name}))
    except csv.Error as exc:
        raise QuestionnaireError(path, reader.line_num, 0, f"not valid CSV: {exc}") from None
    if header is None:
        raise QuestionnaireError(path, 1, 0, f"empty file; expected a header with {list(columns)}")
    return out


def _duplicate(seen: Dict[tuple, int], key: tuple, cell: _Cell, what: str) -> None:
    if key in seen:
        raise cell.fail(f"{what} already given on line {seen[key]}")
    seen[key] = cell.line


def parse_satisfaction(text: str, path: str = "<satisfaction>") -> List[SatisfactionRow]:
    """Parse the satisfaction CSV text; ``path`` only names the file in errors."""
    out, seen = [], {}
    for line, c in _rows(text, path, SATISFACTION_COLUMNS):
        p = c["participant"].word("participant id")
        _duplicate(seen, (p,), c["participant"], f"participant {p!r}")
        out.append(SatisfactionRow(p, c["group"].integer(1, 2, "group"),
                                   c["satisfaction"].integer(1, 5, "satisfaction"), line, c["group"].column))
    return out


def parse_sus(text: str, path: str = "<sus>") -> List[SusRow]:
    """Parse the SUS CSV text (raw answers, not scores); ``path`` only names the file in errors."""
    out, seen = [], {}
    for line, c in _rows(text, path, SUS_COLUMNS):
        p = c["participant"].word("participant id")
        m = c["modality"].choice(META_MODALITIES, "modality")
        _duplicate(seen, (p, m), c["modality"], f"SUS of {p!r} for {m!r}")
        items = tuple(c[f"q{i}"].integer(1, 5, f"SUS item {i}") for i in range(1, 11))
        out.append(SusRow(p, m, items, line))
    return out


def parse_ranking(text: str, path: str = "<ranking>") -> List[RankingRow]:
    """Parse the ranking CSV text and check each participant's ranks are 1..n, each once."""
    out: List[RankingRow] = []
    seen: Dict[tuple, int] = {}
    rank_cells: Dict[str, List[Tuple[int, _Cell]]] = {}
    for line, c in _rows(text, path, RANKING_COLUMNS):
        p = c["participant"].word("participant id")
        m = c["modality"].choice(META_MODALITIES, "modality")
        _duplicate(seen, (p, m), c["modality"], f"a rank of {p!r} for {m!r}")
        r = c["rank"].integer(1, len(META_MODALITIES), "rank")
        _duplicate(seen, (p, "#rank", r), c["rank"], f"rank {r} of {p!r}")
        rank_cells.setdefault(p, []).append((r, c["rank"]))
        out.append(RankingRow(p, m, r, c["reason"].text.strip(), c["reason_category"].text.strip(), line))
    for p, cells in rank_cells.items():
        n = len(cells)
        for r, cell in cells:
            if r > n:
                raise cell.fail(f"rank {r} of {p!r}, who ranked only {n} modalities: ranks must be "
                                f"1..{n} without gaps")
    return out


def _read(path: os.PathLike | str, parse: Callable[[str, str], list]) -> list:
    p = str(path)
    try:
        raw = Path(p).read_bytes()
    except OSError as exc:
        raise QuestionnaireError(p, 0, 0, f"cannot read: {exc.strerror}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise QuestionnaireError(p, line, 0, f"not UTF-8 (byte {raw[exc.start]:#04x} at character "
                                 f"{col}); save the file as UTF-8") from None
    return parse(text, p)


def read_satisfaction(path: os.PathLike | str) -> List[SatisfactionRow]:
    """Read a satisfaction CSV file (schema in the module docstring)."""
    return _read(path, parse_satisfaction)


def read_sus(path: os.PathLike | str) -> List[SusRow]:
    """Read a SUS CSV file (schema in the module docstring)."""
    return _read(path, parse_sus)


def read_ranking(path: os.PathLike | str) -> List[RankingRow]:
    """Read a ranking CSV file (schema in the module docstring)."""
    return _read(path, parse_ranking)

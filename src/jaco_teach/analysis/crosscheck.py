"""Questionnaires against journals: who is missing where.

Every journal participant should have a satisfaction row; every Group 2 participant SUS rows and a
ranking (Group 1 had no meta-modalities to rate). Every questionnaire id should have a journal. A
mismatch is usually a typing slip (``G1-07`` for ``g1_07``), so each unknown id comes with the journal
ids it most resembles. Rows of ids without a journal are left out of the statistics (their group
cannot be checked); the report lists them, and ``--strict`` makes any mismatch an error.
"""
from __future__ import annotations

import difflib
import re
from dataclasses import dataclass, field
from typing import Dict, Iterable, List, Mapping, Sequence, Tuple

__all__ = ["FileCheck", "cross_check", "suggest", "EXPECTED_GROUPS"]

EXPECTED_GROUPS = {"satisfaction": (1, 2), "sus": (2,), "ranking": (2,)}
"""Which journals' participants each questionnaire should cover."""


def _norm(pid: str) -> str:
    return re.sub(r"[^0-9a-z]", "", pid.lower())


def suggest(pid: str, known: Iterable[str], n: int = 2) -> List[str]:
    """Journal ids that ``pid`` may have been meant as: equal but for case and punctuation first,
    then the closest spellings (difflib ratio >= 0.6)."""
    known = sorted(set(known))
    same = [k for k in known if _norm(k) == _norm(pid)]
    if same:
        return same[:n]
    by_norm = {_norm(k): k for k in known}
    return [by_norm[k] for k in difflib.get_close_matches(_norm(pid), list(by_norm), n=n, cutoff=0.6)]


@dataclass
class FileCheck:
    """One questionnaire file against the journals.

    ``missing``: journal participants (of the expected groups) without a row; ``unknown``: id ->
    (first line, suggested journal ids) for ids without a journal; ``other_group``: ids of
    participants outside the expected groups who answered anyway (e.g. SUS from Group 1).
    """
    kind: str
    path: str
    missing: List[str] = field(default_factory=list)
    unknown: Dict[str, Tuple[int, List[str]]] = field(default_factory=dict)
    other_group: List[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.missing and not self.unknown

    def mismatches(self) -> List[str]:
        """Missing rows and unknown ids in words, one per line (what ``--strict`` refuses)."""
        out = []
        if self.missing:
            out.append(f"{self.path}: no row for {len(self.missing)} participant(s) with a journal: "
                       + ", ".join(self.missing))
        for pid, (line, sug) in self.unknown.items():
            hint = f" (did you mean {' or '.join(sug)}?)" if sug else ""
            out.append(f"{self.path}, line {line}: participant {pid!r} has no journal{hint}; not counted")
        return out

    def lines(self) -> List[str]:
        """Every finding in words, one per line (empty when everything matches)."""
        out = self.mismatches()
        if self.other_group:
            out.append(f"{self.path}: answers from participant(s) outside the expected group(s): "
                       + ", ".join(self.other_group))
        return out


def cross_check(kind: str, path: str, rows: Sequence, journal_groups: Mapping[str, int]) -> FileCheck:
    """Check the questionnaire ``rows`` (objects with ``participant`` and ``line``) of file ``path`` of
    ``kind`` (satisfaction | sus | ranking) against ``journal_groups`` (participant -> group)."""
    expected = EXPECTED_GROUPS[kind]
    first_line: Dict[str, int] = {}
    for r in rows:
        first_line.setdefault(r.participant, r.line)
    chk = FileCheck(kind, path)
    chk.missing = sorted(p for p, g in journal_groups.items() if g in expected and p not in first_line)
    for pid, line in first_line.items():
        if pid not in journal_groups:
            chk.unknown[pid] = (line, suggest(pid, journal_groups))
        elif journal_groups[pid] not in expected:
            chk.other_group.append(pid)
    return chk

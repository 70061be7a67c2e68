"""Comparing journals of the same seed: what must be identical between two runs, and what may differ.

Pure functions over journal events (lists of dicts, as ``journal.read_events`` returns them). Clock
fields (``t``, an execution's ``t_start``/``t_end``) and the path of the journal differ between runs by
nature; everything else of an uninterrupted lockstep run is the same for the same seed.
"""
from __future__ import annotations

from typing import Iterable, List

CLOCK_FIELDS = ("t", "t_start", "t_end")
RUN_FIELDS = CLOCK_FIELDS + ("request_id",)
"""Fields that differ between runs: the clock's, and the client's request ids (random per client)."""


def without_clock(events: Iterable[dict]) -> List[dict]:
    """The events without the fields that differ between runs (:data:`RUN_FIELDS`)."""
    return [{k: v for k, v in e.items() if k not in RUN_FIELDS} for e in events]


def learner_after_feedback(events: Iterable[dict]) -> List[str]:
    """The learner state journaled after each feedback, in order: the learner's whole history.

    For version-1 journals, which follow each feedback with exactly one snapshot; a version-2 journal
    snapshots only every few trials: use ``resume.states_after_feedback`` there."""
    out: List[str] = []
    waiting = False
    for e in events:
        if e["type"] == "feedback":
            waiting = True
        elif e["type"] == "learner_state" and waiting:
            out.append(e["state"])
            waiting = False
    return out


def first_difference(a: List[dict], b: List[dict]) -> str:
    """'' when ``a == b``; else where and how the two event lists first differ (for a report)."""
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            keys = sorted(k for k in set(x) | set(y) if x.get(k) != y.get(k))
            return f"event {i} ({x.get('type')} / {y.get('type')}) differs in {keys}"
    if len(a) != len(b):
        return f"{len(a)} events against {len(b)}"
    return ""

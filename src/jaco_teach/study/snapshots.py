"""Learner snapshots for the journal: when one is due, and writing one off the reply path.

A ``learner_state`` snapshot only shortens a resume (the journal's events re-derive the learner from
the snapshot before them, study/resume.py), so it is not part of any reply: the session queues it on
its worker, which writes it before it proposes the next pair. The journal's order stays the same
from run to run (feedback, learner_state, pair_proposed), and a committed learner is never changed
again (the session changes forks: ports.LearnerPort.fork), so it is serialised without a lock.

When: :func:`snapshot_due` after at least ``every`` feedbacks since the last snapshot and at least
``growth`` times the feedbacks the last one included. A snapshot holds every kept sample, so its size
grows with the trials; spacing them out in proportion keeps the journal's size linear in the trials
(the snapshots add up to about (1 + growth) / growth times the last one), while a resume replays at
most max(every, growth x feedbacks) trials.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Optional

from .journal import Journal

if TYPE_CHECKING:
    from .ports import LearnerPort


def snapshot_due(feedbacks: int, in_last: int, every: int, growth: float) -> bool:
    """Whether a snapshot is due after ``feedbacks`` feedbacks when the last one included ``in_last``.

    ``every`` [feedbacks] >= 1, ``growth`` [-] >= 0 (0: every ``every`` feedbacks)."""
    since = feedbacks - in_last
    return since >= every and since >= growth * in_last


def dumps_in_pieces(value: Any) -> str:
    """``json.dumps(value, allow_nan=False)``, the same text, built from one C-encoded piece per list
    of scalars (a row of samples) so that the interpreter can switch threads between pieces: one
    ``json.dumps`` of a 1 MB learner state holds the GIL for about 0.1 s and would stall a reply."""
    if isinstance(value, dict):
        return "{" + ", ".join(json.dumps(str(k)) + ": " + dumps_in_pieces(v) for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        if not any(isinstance(v, (dict, list, tuple)) for v in value):
            return json.dumps(value, allow_nan=False)
        return "[" + ", ".join(dumps_in_pieces(v) for v in value) + "]"
    return json.dumps(value, allow_nan=False)


@dataclass(frozen=True)
class SnapshotJob:
    """A committed ``learner`` whose state includes the events up to ``after_seq``; ``feedbacks`` of
    them are feedbacks; ``trial``, ``exploration`` and ``speed`` are the session's at that point."""

    learner: "LearnerPort"
    after_seq: int
    feedbacks: int
    trial: int
    exploration: int
    speed: float

    def write(self, journal: Journal, state: Optional[str] = None) -> dict:
        """Append the snapshot (``state``: the learner's JSON if already made) to ``journal``, fsynced;
        JournalWriteError when the journal cannot take it."""
        return journal.append("learner_state", self.trial,
                              state=self.learner.snapshot_json() if state is None else state,
                              exploration=self.exploration, speed=self.speed, after_seq=self.after_seq)

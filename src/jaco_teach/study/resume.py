"""Where a journaled session stands, and the learner re-derived from it: the pure reading of a journal
that a resumed session starts from.

The learner is restored from the journal's last ``learner_state`` snapshot and then every event after
the point that snapshot stands for (its ``after_seq``; a version-1 snapshot stands for every event
before it) that changed the learner is applied again, in order: ``pair_proposed`` (proposed again and
checked against the journaled weights), ``feedback``, the commanded ``control``\\ s ``exploration``,
``speed`` and ``load_fallback``, and a used ``demonstration`` (its recording fitted again). The learner
is deterministic for a given state and calls, so this gives it back bit for bit.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .marks import marks_in_force
from .ports import LearnerFactory, LearnerPort, Pair


class ResumeError(RuntimeError):
    """The journal cannot be resumed consistently (other participant or group, weights that differ)."""


@dataclass
class ResumePoint:
    """``state_index``: index of the last learner_state event (None: there is none yet); ``replay_from``
    the index of the first event its state does not include; ``trial`` the trial the session was in;
    ``exploration``/``speed`` the snapshot's settings (None when not stated); ``hits`` the mark in force
    per (trial, movement) (corrections applied); ``finished``: session_finished seen; ``feedbacks`` feedback events in all and
    ``feedbacks_in_state`` those the snapshot includes."""

    state_index: Optional[int]
    replay_from: int
    trial: int
    exploration: Optional[int]
    speed: Optional[float]
    hits: Dict[Tuple[int, int], bool] = field(default_factory=dict)
    finished: bool = False
    feedbacks: int = 0
    feedbacks_in_state: int = 0


def snapshot_covers(events: Sequence[dict], index: int) -> int:
    """Number of leading events the learner_state at ``index`` includes (its ``after_seq`` + 1)."""
    after = events[index].get("after_seq")
    if after is None:
        return index                      # version 1: written right after the change it records
    after = int(after)
    if not -1 <= after < index:
        raise ResumeError(f"learner_state {index}: after_seq {after} is not an earlier event")
    return after + 1


def find_resume_point(events: List[dict], participant: str, group: int, where: str = "journal") -> ResumePoint:
    """Read ``events`` (a journal's, in order) of ``participant`` in ``group``; ResumeError on a mismatch."""
    if not events:
        raise ResumeError(f"{where}: the journal is empty")
    first = events[0]
    if first["type"] != "session_started":
        raise ResumeError(f"{where}: first event is {first['type']!r}, not session_started")
    if first.get("participant") != participant:
        raise ResumeError(f"{where}: journal belongs to {first.get('participant')!r}, not {participant!r}")
    if int(first.get("group", 0)) != int(group):
        raise ResumeError(f"{where}: participant {participant} is in group {first.get('group')}, not "
                          f"{int(group)}; refusing to mix conditions")
    hits = marks_in_force(events)
    finished = any(e["type"] == "session_finished" for e in events)
    trial = max(int(e["trial"]) for e in events)
    feedbacks = sum(1 for e in events if e["type"] == "feedback")
    states = [i for i, e in enumerate(events) if e["type"] == "learner_state"]
    if not states:
        return ResumePoint(None, 0, trial, None, None, hits=hits, finished=finished, feedbacks=feedbacks)
    idx = states[-1]
    snap = events[idx]
    start = snapshot_covers(events, idx)
    return ResumePoint(idx, start, trial, snap.get("exploration"), snap.get("speed"), hits=hits,
                       finished=finished, feedbacks=feedbacks,
                       feedbacks_in_state=sum(1 for e in events[:start] if e["type"] == "feedback"))


@dataclass
class Replayed:
    """What replaying left: ``pair`` the proposed pair still awaiting feedback (None: none);
    ``exploration``/``speed`` the last commanded values (None: none replayed); ``speed_note`` the note
    of the last speed change; ``events`` how many events changed the learner."""

    pair: Optional[Pair] = None
    exploration: Optional[int] = None
    speed: Optional[float] = None
    speed_note: str = ""
    events: int = 0


def changes_learner(e: dict) -> bool:
    """Whether journal event ``e`` is one the learner took (and a replay must apply again)."""
    t = e["type"]
    if t in ("pair_proposed", "feedback"):
        return True
    if t == "demonstration":
        return bool(e.get("used", True)) and "t_rec" in e
    if t == "control":
        return e.get("name") in ("exploration", "speed", "load_fallback") and not e.get("clicked")
    return False


def replay(learner: LearnerPort, events: Sequence[dict], start: int, where: str = "journal") -> Replayed:
    """Apply to ``learner`` (restored from a snapshot including ``events[:start]``) every later event
    that changed the learner, in journal order; ResumeError naming the event when one does not go
    through or a proposal differs from the journaled weights."""
    out = Replayed()
    for e in events[start:]:
        if not changes_learner(e):
            continue
        t, seq = e["type"], e["seq"]
        try:
            if t == "pair_proposed":
                pair = learner.propose()
                want = np.asarray(e["weights"], dtype=float)
                if pair.weights.shape != want.shape or not np.array_equal(pair.weights, want):
                    raise ResumeError(f"{where}: event {seq}: the restored learner proposes a pair different "
                                      "from the journal's: the learner state or its generator did not "
                                      "round-trip")
                out.pair = pair
            elif t == "feedback":
                learner.feedback(e["pair_id"], e["preference"], tuple(e["guidance"]), tuple(e["correction"]),
                                 tuple(e["save_fallback"]))
                out.pair = None
            elif t == "demonstration":
                learner.demonstrate(np.asarray(e["t_rec"], float), np.asarray(e["q_rec"], float))
                out.pair = None
            elif e["name"] == "load_fallback":
                learner.load_fallback()
                out.pair = None
            elif e["name"] == "exploration":
                learner.set_exploration(int(e["value"]))
                out.exploration = int(e["value"])
            else:
                out.speed = float(e["value"])
                _, out.speed_note = learner.set_speed(out.speed)
        except (ValueError, KeyError, TypeError) as exc:
            raise ResumeError(f"{where}: event {seq} ({t}) cannot be applied again: {exc}") from exc
        out.events += 1
    return out


def states_after_feedback(events: Sequence[dict], learners: LearnerFactory) -> List[str]:
    """The learner's JSON after each feedback of a journal, re-derived from its first snapshot by
    replaying every later event (``learners`` restores that snapshot): the learner's whole history, for
    comparing sessions across interruptions (a version-1 journal holds these states as snapshots)."""
    first = next((i for i, e in enumerate(events) if e["type"] == "learner_state"), None)
    if first is None:
        return []
    learner = learners.from_json(events[first]["state"])
    out: List[str] = []
    for e in events[snapshot_covers(events, first):]:
        if changes_learner(e):
            replay(learner, [e], 0)
            if e["type"] == "feedback":
                out.append(learner.to_json())
    return out

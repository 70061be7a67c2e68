"""Where a journaled session stands: the pure reading of a journal that a resumed session starts from."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from .marks import marks_in_force


class ResumeError(RuntimeError):
    """The journal cannot be resumed consistently (other participant or group, weights that differ)."""


@dataclass
class ResumePoint:
    """``state_index``: index of the last learner_state event (None: there is none yet); ``trial`` the
    trial it belongs to, or the trial of the pair proposed after it; ``pending_weights`` (2, D*K) of that
    pair (None when no pair followed); ``controls`` the exploration/speed commands used after it, in order,
    as (name, value); ``hits`` the mark in force per (trial, movement) (corrections applied); ``finished``: session_finished seen."""

    state_index: Optional[int]
    trial: int
    exploration: Optional[int]
    speed: Optional[float]
    pending_weights: Optional[np.ndarray] = None
    controls: List[Tuple[str, Any]] = field(default_factory=list)
    hits: Dict[Tuple[int, int], bool] = field(default_factory=dict)
    finished: bool = False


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
    states = [i for i, e in enumerate(events) if e["type"] == "learner_state"]
    if not states:
        return ResumePoint(None, 0, None, None, hits=hits, finished=finished)
    idx = states[-1]
    snap = events[idx]
    point = ResumePoint(idx, int(snap["trial"]), snap.get("exploration"), snap.get("speed"), hits=hits,
                        finished=finished)
    later = events[idx + 1:]
    proposed = [e for e in later if e["type"] == "pair_proposed"]
    if proposed:
        point.pending_weights = np.asarray(proposed[0]["weights"], dtype=float)
        point.trial = int(proposed[0]["trial"])
        # commands only: a GUI click journaled with record_control (clicked) changed nothing
        point.controls = [(e["name"], e["value"]) for e in later
                          if e["type"] == "control" and e["name"] in ("exploration", "speed") and not e.get("clicked")]
    return point

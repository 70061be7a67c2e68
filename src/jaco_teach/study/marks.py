"""Hit marks as a journal holds them: the mark in force per (trial, movement), corrections applied.

A ``hit_mark`` event marks a movement of the trial it is journaled in (its ``trial`` field): the
simulation judge's verdict or the experimenter's mark. A ``hit_correction`` event, journaled in the
trial the session was in when the experimenter made it, sets the mark of an earlier trial
(``of_trial``); the original events stay in the journal. The later event wins, in journal order. A
pair proposed again within a trial (after a demonstration or a loaded fallback) starts that trial's
marks and showings afresh: they were about the pair it replaced.
Pure functions over event dicts; the analysis applies the same rule to its own checked reading.
"""
from __future__ import annotations

from typing import Dict, Iterable, Tuple


def marks_in_force(events: Iterable[dict]) -> Dict[Tuple[int, int], bool]:
    """(trial, movement) -> hit, the last mark or correction of each movement in journal order."""
    out: Dict[Tuple[int, int], bool] = {}
    for e in events:
        if e.get("type") == "pair_proposed":
            for m in (1, 2):
                out.pop((int(e["trial"]), m), None)
        elif e.get("type") == "hit_mark":
            out[(int(e["trial"]), int(e["movement"]))] = bool(e["hit"])
        elif e.get("type") == "hit_correction":
            out[(int(e["of_trial"]), int(e["movement"]))] = bool(e["hit"])
    return out


def executions_run(events: Iterable[dict]) -> Dict[Tuple[int, int], int]:
    """(trial, movement) -> seq of the last completed first showing (not a replay) of that movement."""
    out: Dict[Tuple[int, int], int] = {}
    for e in events:
        if e.get("type") == "pair_proposed":
            for m in (1, 2):
                out.pop((int(e["trial"]), m), None)
        elif e.get("type") == "execution" and not e.get("replay") and e.get("ok", True) is not False:
            out[(int(e["trial"]), int(e["movement"]))] = int(e.get("seq", -1))
    return out

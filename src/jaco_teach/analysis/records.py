"""One journal reduced to what the analysis needs: a :class:`Participant` record (hits, uses, settings
per trial) and the rows of the tidy tables (one per movement execution, one per trial).

Counting rules (docs/analysis.md states them for the report's reader):

- A movement is one execution of movement 1 or 2 of a trial, replays excluded; movement index
  ``m = 2 (trial - 1) + movement``, 1..2T for T trials (T = 40: 1..80). Trial index 1..T.
- A movement is a hit when the last ``hit_mark`` for (trial, movement) says so, or a later
  ``hit_correction`` of that trial's movement (``of_trial``; the experimenter corrected a past trial,
  the original stays in the journal); marks made before a pair replaced the trial's pair (a
  demonstration, a loaded fallback) are about the old pair and do not count; an unmarked movement is a miss and is counted in the data-quality table. A journal
  with no ``hit_mark`` at all falls back to the ``outcome`` of its non-replay ``execution`` events.
- First hit: the index of the first hit movement (per movement) or trial with a hit (per trial). A
  participant who never hits is coded one past the last index: 2T + 1 per movement (81), T + 1 per
  trial (41).
- Modality uses (Group 2): guidance, correction and fallback save are the marks in submitted
  feedback (a toggled-then-cleared click never reached the learner); fallback load is a
  ``control load_fallback`` event; demonstration a completed ``demonstration`` event; exploration and
  speed a ``control`` event that changes the requested value. Controls journaled as GUI clicks
  (``"clicked": true``) are not uses: the command they lead to is.
- Decision time of a trial: seconds from the end of the last execution of the trial (a replay
  included) to its feedback; session length: first to last event of the journal.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from jaco_teach.study.journal_format import MAX_TRIALS, JournalError, Line, _short, parse_lines

__all__ = ["USAGE_MODALITIES", "Participant", "JournalRecord", "read_journal", "participant_from_journal",
           "first_hit_movement", "first_hit_trial", "total_hits", "trials_with_hit",
           "percent_hitting_per_trial"]

USAGE_MODALITIES: Tuple[str, ...] = ("guidance", "correction", "demonstration", "exploration", "speed",
                                     "fallback_save", "fallback_load")
"""The meta-modality uses counted from journals (the paper splits fallback into save and load)."""


@dataclass(eq=False)
class Participant:
    """One participant's session reduced to what the statistics need.

    ``hits`` and ``marked``: bool arrays of shape (T, 2), row = trial 1..T, column = movement 1|2.
    ``usage``: modality -> int array (T,) of uses per trial (see the module docstring), or None when
    the source recorded only totals (simulate_study's summary); ``usage_totals``: modality -> uses.
    ``speed``: (T,) mean speed factor asked for (the slider) in the trial's non-replay executions (NaN if
    none); ``speed_effective`` the same of the factor they ran at.
    ``exploration``: (T,) exploration level 0..4 in effect when the trial's pair was proposed.
    ``warnings``: data-quality remarks (unfinished session, torn last line, unmarked movements).
    """
    participant: str
    group: int
    path: str
    trials: int
    hits: np.ndarray
    marked: np.ndarray
    feedback_trials: int
    finished: bool
    usage: Dict[str, np.ndarray]
    speed: np.ndarray
    exploration: np.ndarray
    hit_source: str
    warnings: List[str] = field(default_factory=list)
    usage_totals: Dict[str, int] = field(default_factory=dict)
    speed_effective: Optional[np.ndarray] = None
    """(T,) mean factor the trial's non-replay executions ran at (the joints' limits may slow a movement
    below the slider's ``speed``); None when the source recorded only the asked speed."""

    def __post_init__(self) -> None:
        for m, per_trial in self.usage.items():
            if m not in self.usage_totals:
                if per_trial is None:
                    raise ValueError(f"{self.path}: no per-trial uses and no total for {m!r}")
                self.usage_totals[m] = int(np.sum(per_trial))


@dataclass(eq=False)
class JournalRecord:
    """Everything one journal gives: the :class:`Participant`, its execution rows and trial rows
    (dicts keyed by the column names of ``analysis.tables``), and session timing in seconds
    (``session_length_s``: first to last event; ``paused_s``: inside pauses)."""
    participant: Participant
    executions: List[dict]
    trials: List[dict]
    session_length_s: float
    paused_s: float


_NAN = math.nan


def _outcome(ln: Line) -> Optional[dict]:
    out = ln.ev.get("outcome")
    if out is None:
        return None
    if not isinstance(out, dict) or not isinstance(out.get("hit"), bool):
        raise ln.fail("outcome", "'outcome' must be an object with a boolean 'hit'")
    dist = out.get("distance")
    rest = out.get("rest")
    ok_num = lambda v: isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)  # noqa: E731
    if dist is not None and not ok_num(dist):
        raise ln.fail("outcome", f"outcome 'distance' must be a finite number or null, got {dist!r:.60}")
    if rest is not None and not (isinstance(rest, list) and len(rest) == 2 and all(ok_num(v) for v in rest)):
        raise ln.fail("outcome", "outcome 'rest' must be [x, y] in metres or null")
    contact = out.get("contact")
    return {"hit": out["hit"], "distance": _NAN if dist is None else float(dist),
            "rest_x": _NAN if rest is None else float(rest[0]), "rest_y": _NAN if rest is None else float(rest[1]),
            "contact": contact if isinstance(contact, bool) else None}


def read_journal(text: str, path: str = "<journal>", *, initial_exploration: int = 2,
                 initial_speed: float = 1.0) -> JournalRecord:
    """Reduce one journal's text (JSON lines, docs/contracts.md "Journal") to a :class:`JournalRecord`.

    ``initial_exploration``: level 0..4 in effect before any change (the design's middle level), and
    ``initial_speed``: speed factor before any change (dimensionless, 1 = generated speed), both used
    only when the journal's first ``learner_state`` (trial 0) does not state them.
    Raises :class:`JournalError` naming ``path``, line and column on malformed input.
    """
    lines, notes = parse_lines(text, path)
    starts = [ln for ln in lines if ln.type == "session_started"]
    if not starts:
        raise JournalError(path, 1, 1, "no session_started event: cannot tell participant and group")
    first = starts[0]
    pid = first.get("participant", "str")
    if not pid or len(pid) > 200:
        raise first.fail("participant", "participant id must be 1..200 characters")
    group = first.get("group", "int", choices=(1, 2))
    trials = first.get("trials", "int", lo=1, hi=MAX_TRIALS)
    for ln in starts[1:]:
        for key, want in (("participant", pid), ("group", group), ("trials", trials)):
            if ln.ev.get(key) != want:
                raise ln.fail(key, f"session_started says {key}={ln.ev.get(key)!r:.60}, line {first.lineno} "
                                   f"said {want!r}")

    hits = np.zeros((trials, 2), bool)
    marked = np.zeros((trials, 2), bool)
    mark_distance = np.full((trials, 2), np.nan)
    mark_source = [["", ""] for _ in range(trials)]
    usage = {m: np.zeros(trials, int) for m in USAGE_MODALITIES}
    # The session journals its settings with the learner state before the first trial; that beats
    # the caller's defaults, which only matter for journals without it.
    for ln in lines:
        if ln.type == "learner_state" and ln.trial == 0:
            e0 = ln.get("exploration", "number", lo=0, hi=4, optional=True)
            s0 = ln.get("speed", "number", lo=0.0, optional=True)
            initial_exploration = int(e0) if e0 is not None else initial_exploration
            initial_speed = float(s0) if s0 is not None else initial_speed
            break
    explo, speed, applied = int(initial_exploration), float(initial_speed), float(initial_speed)
    trial_rows: Dict[int, dict] = {}
    execs: List[dict] = []
    finished = False
    pause_started: Optional[float] = None
    paused = 0.0
    explo_end: Dict[int, int] = {}      # level after the last event of each trial number (0 = before the first)

    def trial_of(ln: Line, before_first: bool = False) -> int:
        # ``before_first``: a control used before the first pair was proposed (trial 0) belongs to
        # trial 1, the first one it can affect.
        k = ln.trial
        if before_first and k == 0:
            k = 1
        if not 1 <= k <= trials:
            raise ln.fail("trial", f"{ln.type} event in trial {_short(k)}; the session has trials 1..{trials}")
        return k - 1

    def row(k: int) -> dict:
        return trial_rows.setdefault(k, {"pair_id": None, "exploration": None, "preference": None,
                                         "marks": None, "t_shown": _NAN, "t_feedback": _NAN,
                                         "last_end": _NAN, "replays": [0, 0]})

    for ln in lines:
        ev, typ = ln.ev, ln.type
        if typ == "hit_mark":
            k = trial_of(ln)
            m = ln.get("movement", "int", choices=(1, 2)) - 1
            hits[k, m] = ln.get("hit", "bool")
            marked[k, m] = True
            mark_distance[k, m] = ln.number_or_none("distance")
            mark_source[k][m] = str(ev.get("source", ""))[:40]
        elif typ == "hit_correction":
            k = ln.get("of_trial", "int", lo=1, hi=min(trials, ln.trial)) - 1
            m = ln.get("movement", "int", choices=(1, 2)) - 1
            hits[k, m] = ln.get("hit", "bool")
            marked[k, m] = True
            mark_source[k][m] = "correction"
        elif typ == "execution":
            k = trial_of(ln)
            m = ln.get("movement", "int", choices=(1, 2))
            replay = ln.get("replay", "bool")
            s = float(ln.get("speed", "number", lo=0.0))
            t0, t1 = ln.number_or_none("t_start"), ln.number_or_none("t_end")
            ok = ev.get("ok", True) is not False
            eff = ln.number_or_none("applied_speed")
            r = row(k)
            if replay:
                r["replays"][m - 1] += 1
            if not math.isnan(t1):
                r["last_end"] = t1 if math.isnan(r["last_end"]) else max(r["last_end"], t1)
            execs.append({"trial": k + 1, "movement": m, "replay": replay,
                          "replay_number": r["replays"][m - 1] if replay else 0, "ok": ok,
                          "speed_asked": s, "speed_effective": applied if math.isnan(eff) else eff,
                          "t_start": t0, "t_end": t1, "duration_s": t1 - t0,
                          "held_back_s": ln.number_or_none("held_back") if "held_back" in ev else 0.0,
                          "outcome": _outcome(ln), "line": ln.lineno})
        elif typ == "feedback":
            k = trial_of(ln)
            r = row(k)
            r["preference"] = ln.get("preference", "str", choices=("none", "first", "second", "both"))
            r["t_feedback"] = float(ev["t"])
            marks = {}
            for key, mod in (("guidance", "guidance"), ("correction", "correction"),
                             ("save_fallback", "fallback_save")):
                flags = ln.get(key, "pair", optional=True) or [False, False]
                marks[mod] = (bool(flags[0]), bool(flags[1]))
                usage[mod][k] += int(flags[0]) + int(flags[1])
            r["marks"] = marks
        elif typ == "demonstration":
            usage["demonstration"][trial_of(ln, True)] += 1
        elif typ == "pair_proposed":
            if ln.trial >= 1:
                k = trial_of(ln)
                # a pair replaced within its trial (demonstration, fallback): the marks so far were
                # about the pair it replaced
                hits[k], marked[k], mark_distance[k] = False, False, np.nan
                mark_source[k] = ["", ""]
                r = row(k)
                r["exploration"] = explo
                r["pair_id"] = ev.get("pair_id")
                if math.isnan(r["t_shown"]):
                    r["t_shown"] = float(ev["t"])
        elif typ == "control":
            name = ln.get("name", "str")
            if ev.get("clicked") is True:
                pass        # a GUI click journaled as it happened; the command it led to is the use
            elif name == "load_fallback":
                usage["fallback_load"][trial_of(ln, True)] += 1
            elif name == "exploration":
                v = ln.get("value", "number", lo=0, hi=4)
                if v != int(v):
                    raise ln.fail("value", f"exploration level must be a whole number 0..4, got {v!r}")
                if int(v) != explo:
                    usage["exploration"][trial_of(ln, True)] += 1
                explo = int(v)
            elif name == "speed":
                v = float(ln.get("value", "number", lo=0.0))
                if v != speed:
                    usage["speed"][trial_of(ln, True)] += 1
                speed = v
                a = ln.number_or_none("applied")
                applied = v if math.isnan(a) else a
        elif typ == "session_finished":
            finished = True
        elif typ == "session_paused":
            pause_started = float(ev["t"]) if pause_started is None else pause_started
        elif typ in ("session_resumed", "session_started") and pause_started is not None:
            paused += max(0.0, float(ev["t"]) - pause_started)
            pause_started = None
        explo_end[ln.trial] = explo
    if pause_started is not None and lines:
        paused += max(0.0, float(lines[-1].ev["t"]) - pause_started)

    exploration = np.empty(trials)
    level = float(explo_end.get(0, int(initial_exploration)))
    for k in range(trials):
        got = trial_rows.get(k, {}).get("exploration")
        exploration[k] = level if got is None else got
        level = explo_end.get(k + 1, level)

    # Hits: the experimenter's (or the simulation judge's) marks; without any, the outcomes.
    counted: Dict[Tuple[int, int], int] = {}          # (k, m) -> index in execs of the counted execution
    for i, e in enumerate(execs):
        if not e["replay"] and e["ok"]:
            counted[(e["trial"] - 1, e["movement"] - 1)] = i
    out_hits = np.zeros((trials, 2), bool)
    out_marked = np.zeros((trials, 2), bool)
    for (k, m), i in counted.items():
        o = execs[i]["outcome"]
        if o is not None:
            out_hits[k, m], out_marked[k, m] = o["hit"], True
    if marked.any():
        source = "hit_mark"
    elif out_marked.any():
        source, hits, marked = "execution outcome", out_hits, out_marked
    else:
        source = "none"
    feedback_trials = sorted(k for k, r in trial_rows.items() if r["preference"] is not None)
    n_fb = len(feedback_trials)
    if not finished:
        notes.append(f"session not finished ({n_fb} of {trials} trials with feedback)")
    unmarked = int((~marked[:n_fb]).sum()) if n_fb else 0
    if unmarked:
        notes.append(f"{unmarked} movement(s) of the completed trials without a hit mark (counted as misses)")
    speed_sum, speed_n, eff_sum = np.zeros(trials), np.zeros(trials, int), np.zeros(trials)
    for e in execs:
        if not e["replay"] and e["ok"]:
            speed_sum[e["trial"] - 1] += e["speed_asked"]
            eff_sum[e["trial"] - 1] += e["speed_effective"]
            speed_n[e["trial"] - 1] += 1
    with np.errstate(invalid="ignore", divide="ignore"):
        spd = np.where(speed_n > 0, speed_sum / np.maximum(speed_n, 1), np.nan)
        spd_eff = np.where(speed_n > 0, eff_sum / np.maximum(speed_n, 1), np.nan)
    p = Participant(pid, group, path, trials, hits, marked, n_fb, finished, usage, spd, exploration,
                    source, notes, speed_effective=spd_eff)
    ex_rows = _execution_rows(p, execs, counted, trial_rows, mark_distance, mark_source)
    tr_rows = _trial_rows(p, trial_rows, mark_distance, ex_rows)
    t_all = [float(ln.ev["t"]) for ln in lines]
    return JournalRecord(p, ex_rows, tr_rows, max(t_all) - min(t_all), paused)


def _decision_time(r: dict) -> float:
    if math.isnan(r["t_feedback"]) or math.isnan(r["last_end"]):
        return _NAN
    return r["t_feedback"] - r["last_end"]


def _trial_uses(p: Participant, k: int) -> Dict[str, int]:
    return {f"trial_uses_{m}": int(p.usage[m][k]) for m in USAGE_MODALITIES}


def _execution_rows(p: Participant, execs: List[dict], counted: Dict[Tuple[int, int], int],
                    trial_rows: Dict[int, dict], mark_distance: np.ndarray,
                    mark_source: List[List[str]]) -> List[dict]:
    is_counted = {i: km for km, i in counted.items()}
    out = []
    for i, e in enumerate(execs):
        k, m = e["trial"] - 1, e["movement"] - 1
        o = e["outcome"] or {}
        tr = trial_rows.get(k, {})
        marks = tr.get("marks") or {}
        row = {"participant": p.participant, "group": p.group, "trial": k + 1, "movement": m + 1,
               "movement_index": 2 * k + m + 1, "replay": e["replay"], "replay_number": e["replay_number"],
               "ok": e["ok"], "counted": i in is_counted, "speed_asked": e["speed_asked"],
               "speed_effective": e["speed_effective"], "t_start": e["t_start"], "t_end": e["t_end"],
               "duration_s": e["duration_s"], "held_back_s": e["held_back_s"]}
        if i in is_counted:
            hit = bool(p.hits[k, m]) if p.marked[k, m] else None
            src = {"hit_mark": mark_source[k][m] or "hit_mark", "execution outcome": "outcome"}.get(p.hit_source, "")
            dist = mark_distance[k, m] if p.hit_source == "hit_mark" else _NAN
            if math.isnan(dist):
                dist = o.get("distance", _NAN)
            if not p.marked[k, m]:
                src = "unmarked"
        else:
            hit, src, dist = o.get("hit"), ("outcome" if o else None), o.get("distance", _NAN)
        row.update(hit=hit, hit_source=src, distance_m=dist, rest_x_m=o.get("rest_x", _NAN),
                   rest_y_m=o.get("rest_y", _NAN), contact=o.get("contact"),
                   exploration_level=tr.get("exploration"), preference=tr.get("preference"),
                   decision_time_s=_decision_time(tr) if tr else _NAN,
                   guidance=marks["guidance"][m] if marks else None,
                   correction=marks["correction"][m] if marks else None,
                   fallback_save=marks["fallback_save"][m] if marks else None,
                   journal_line=e["line"])
        row.update(_trial_uses(p, k))
        out.append(row)
    return out


def _trial_rows(p: Participant, trial_rows: Dict[int, dict], mark_distance: np.ndarray,
                ex_rows: List[dict]) -> List[dict]:
    dist = np.full((p.trials, 2), np.nan)
    eff = {}
    for r in ex_rows:
        if r["counted"]:
            dist[r["trial"] - 1, r["movement"] - 1] = r["distance_m"]
            eff.setdefault(r["trial"], []).append(r["speed_effective"])
    out = []
    for k in sorted(trial_rows):
        tr = trial_rows[k]
        marks = tr["marks"] or {}
        d = dist[k]
        row = {"participant": p.participant, "group": p.group, "trial": k + 1, "pair_id": tr["pair_id"],
               "completed": tr["preference"] is not None, "preference": tr["preference"],
               "exploration_level": float(p.exploration[k]), "speed_asked": float(p.speed[k]),
               "speed_effective": float(np.mean(eff[k + 1])) if k + 1 in eff else _NAN,
               "hit_1": bool(p.hits[k, 0]), "hit_2": bool(p.hits[k, 1]), "hits": int(p.hits[k].sum()),
               "distance_1_m": d[0], "distance_2_m": d[1],
               "best_distance_m": float(np.nanmin(d)) if np.isfinite(d).any() else _NAN,
               "replays_1": tr["replays"][0], "replays_2": tr["replays"][1],
               "decision_time_s": _decision_time(tr), "t_shown": tr["t_shown"], "t_feedback": tr["t_feedback"]}
        for mod in ("guidance", "correction", "fallback_save"):
            flags = marks.get(mod)
            row[f"{mod}_1"] = None if flags is None else flags[0]
            row[f"{mod}_2"] = None if flags is None else flags[1]
        row.update(_trial_uses(p, k))
        out.append(row)
    return out


def participant_from_journal(text: str, path: str = "<journal>", *, initial_exploration: int = 2,
                             initial_speed: float = 1.0) -> Participant:
    """The :class:`Participant` of :func:`read_journal` (same arguments and errors)."""
    return read_journal(text, path, initial_exploration=initial_exploration,
                        initial_speed=initial_speed).participant


# --------------------------------------------------------------------------------------------------
# Hits
# --------------------------------------------------------------------------------------------------

def first_hit_movement(p: Participant) -> int:
    """Index 1..2T of the first hit movement (m = 2 (trial-1) + movement); 2T + 1 if it never hit."""
    idx = np.flatnonzero(p.hits.reshape(-1))
    return int(idx[0]) + 1 if idx.size else 2 * p.trials + 1


def first_hit_trial(p: Participant) -> int:
    """Index 1..T of the first trial with a hit (either movement); T + 1 if it never hit."""
    idx = np.flatnonzero(p.hits.any(axis=1))
    return int(idx[0]) + 1 if idx.size else p.trials + 1


def total_hits(p: Participant) -> int:
    """Number of hit movements, 0..2T."""
    return int(p.hits.sum())


def trials_with_hit(p: Participant) -> int:
    """Number of trials in which at least one movement hit, 0..T."""
    return int(p.hits.any(axis=1).sum())


def percent_hitting_per_trial(ps: Sequence[Participant]) -> np.ndarray:
    """(T,) percentage of ``ps`` with at least one hit movement in each trial 1..T."""
    if not ps:
        return np.zeros(0)
    t = {p.trials for p in ps}
    if len(t) != 1:
        raise ValueError(f"participants have different trial counts {sorted(t)}")
    return 100.0 * np.mean([p.hits.any(axis=1) for p in ps], axis=0)

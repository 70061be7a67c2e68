"""``load_study``: the journals of one or more folders and the questionnaires, as tidy pandas tables.

Three tables (columns, units and meanings in ``analysis.columns`` and the written ``codebook.md``):
``executions`` (one row per movement execution, replays included), ``trials`` (one row per trial) and
``per_participant`` (one row per participant with the paper's measures and the questionnaire answers).
:func:`write_tables` writes each as CSV and Parquet.
"""
from __future__ import annotations

import json
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Union

import numpy as np
import pandas as pd

from jaco_teach.stats import sus_score
from jaco_teach.study.journal_format import MAX_TRIALS, JournalError, read_journal_text

from . import records as R
from .columns import EXECUTION_COLUMNS, PARTICIPANT_COLUMNS, TRIAL_COLUMNS, codebook
from .crosscheck import FileCheck, cross_check
from .questionnaire import (QuestionnaireError, RankingRow, SatisfactionRow, SusRow, read_questionnaire)

__all__ = ["Study", "load_study", "write_tables", "frame"]

PathLike = Union[str, os.PathLike]


@dataclass
class Study:
    """A loaded study.

    ``participants``: one :class:`~jaco_teach.analysis.records.Participant` per journal (sorted by
    group, id); ``satisfaction``, ``sus``, ``ranking``: questionnaire rows of participants with a
    journal (rows of unknown ids are listed in ``checks`` and left out); ``sources``: input paths;
    ``executions``, ``trials``, ``per_participant``: the tidy tables; ``checks``: questionnaire vs
    journal findings per file; ``notes``: data-quality remarks about the inputs (encoding guesses);
    ``session_s``: participant -> (session length, time paused), seconds.
    """
    participants: List[R.Participant]
    satisfaction: List[SatisfactionRow] = field(default_factory=list)
    sus: List[SusRow] = field(default_factory=list)
    ranking: List[RankingRow] = field(default_factory=list)
    sources: Dict[str, str] = field(default_factory=dict)
    executions: Optional[pd.DataFrame] = None
    trials: Optional[pd.DataFrame] = None
    per_participant: Optional[pd.DataFrame] = None
    checks: List[FileCheck] = field(default_factory=list)
    notes: List[str] = field(default_factory=list)
    session_s: Dict[str, tuple] = field(default_factory=dict)


def _missing(v: object) -> bool:
    return v is None or v is pd.NA or (isinstance(v, float) and math.isnan(v))


def frame(rows: Sequence[dict], schema: Dict[str, tuple]) -> pd.DataFrame:
    """DataFrame of ``rows`` (dicts; absent keys are unknown) with exactly the columns of ``schema``,
    in its order and dtypes."""
    data = {}
    for col, (dtype, _, _) in schema.items():
        vals = [r.get(col) for r in rows]
        if dtype == "float64":
            data[col] = np.array([math.nan if _missing(v) else float(v) for v in vals], dtype=float)
        elif dtype == "Int64":
            data[col] = pd.array([None if _missing(v) else int(v) for v in vals], dtype="Int64")
        elif dtype == "boolean":
            data[col] = pd.array([None if _missing(v) else bool(v) for v in vals], dtype="boolean")
        else:
            data[col] = pd.array([None if _missing(v) else str(v) for v in vals], dtype="string")
    return pd.DataFrame(data, columns=list(schema))


def _from_simulation(path: Path) -> List[R.JournalRecord]:
    """Adapter for ``scripts/simulate_study``'s ``summary.json`` (not a journal): hits per movement,
    speed and exploration per trial, and each participant's usage totals. Its records hold no
    per-trial modality uses, so those correlations are reported as unavailable."""
    where = str(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise JournalError(where, exc.lineno, exc.colno, f"not valid JSON: {exc.msg}") from None
    except (OSError, UnicodeDecodeError, RecursionError, ValueError) as exc:
        raise JournalError(where, 0, 0, f"cannot read: {exc}") from None
    try:
        n_trials = int(data["summary"]["n_trials"])
        if not 1 <= n_trials <= MAX_TRIALS:
            raise ValueError(f"n_trials {n_trials}")
        out = []
        for i, r in enumerate(data["participants"]):
            at = f"participants[{i}]"
            hits = np.zeros((n_trials, 2), bool)
            marked = np.zeros((n_trials, 2), bool)
            speed_sum, speed_n = np.zeros(n_trials), np.zeros(n_trials)
            group = int(r["group"])
            if group not in (1, 2):
                raise ValueError(f"{at}: group {group!r}")
            ex_rows, ex_explo = [], []
            for j, m in enumerate(r["movements"]):
                k, mv = int(m["trial"]) - 1, int(m["movement"]) - 1
                if not (0 <= k < n_trials and mv in (0, 1) and isinstance(m["hit"], bool)):
                    raise ValueError(f"{at}.movements[{j}]: trial, movement or hit out of range: {m!r:.80}")
                hits[k, mv], marked[k, mv] = m["hit"], True
                speed_sum[k] += float(m["speed"])
                speed_n[k] += 1
                ex_rows.append({"participant": str(r["participant"]), "group": group, "trial": k + 1,
                                "movement": mv + 1, "movement_index": 2 * k + mv + 1, "replay": False,
                                "replay_number": 0, "ok": True, "counted": True,
                                "speed_effective": float(m["speed"]), "held_back_s": 0.0, "hit": m["hit"],
                                "hit_source": "sim", "distance_m": float(m["closest"]),
                                "rest_x_m": float(m["rest_x"]), "rest_y_m": float(m["rest_y"]),
                                "contact": m.get("contact")})
                ex_explo.append(k)
            trials = r["trials"]
            # a trial record holds the settings *after* its answer, i.e. those of the next pair
            explo = np.array([2.0] + [float(t["exploration"]) for t in trials[:-1]] +
                             [math.nan] * (n_trials - len(trials)))[:n_trials]
            for e, k in zip(ex_rows, ex_explo):
                e["exploration_level"] = explo[k]
            u = r["usage"]
            totals = {"guidance": u["guidance"], "correction": u["correction"],
                      "demonstration": u["demonstration"], "exploration": u["exploration"],
                      "speed": u["speed"], "fallback_save": u["save_fallback"],
                      "fallback_load": u["load_fallback"]}
            p = R.Participant(
                str(r["participant"]), group, f"{where}#{at}", n_trials, hits, marked, len(trials),
                len(trials) == n_trials, {m: None for m in R.USAGE_MODALITIES},
                np.where(speed_n > 0, speed_sum / np.maximum(speed_n, 1), np.nan), explo,
                "simulation", ["simulated: modality uses known as totals only"],
                {m: int(v) for m, v in totals.items()})
            dist = np.full((n_trials, 2), np.nan)
            for e in ex_rows:
                dist[e["trial"] - 1, e["movement"] - 1] = e["distance_m"]
            tr_rows = [{"participant": p.participant, "group": group, "trial": k + 1, "completed": k < len(trials),
                        "preference": trials[k]["preference"] if k < len(trials) else None,
                        "exploration_level": explo[k], "speed_asked": p.speed[k],
                        "hit_1": bool(hits[k, 0]), "hit_2": bool(hits[k, 1]), "hits": int(hits[k].sum()),
                        "distance_1_m": dist[k, 0], "distance_2_m": dist[k, 1],
                        "best_distance_m": float(np.nanmin(dist[k])) if np.isfinite(dist[k]).any() else math.nan}
                       for k in range(n_trials)]
            out.append(R.JournalRecord(p, ex_rows, tr_rows, math.nan, math.nan))
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise JournalError(where, 0, 0, f"not simulate_study's summary.json as expected: {exc!r:.200}") from None
    return out


def _journal_paths(d: Path) -> List[Path]:
    return sorted(d.glob("*.jsonl")) if d.is_dir() else []


def _read_records(dirs: Sequence[Path], progress: bool) -> List[R.JournalRecord]:
    paths: List[Path] = []
    sims: List[Path] = []
    for d in dirs:
        found = _journal_paths(d)
        sim = d if d.suffix == ".json" else d / "summary.json"
        if not found and sim.is_file():
            sims.append(sim)
        elif not found:
            raise JournalError(str(d), 0, 0, "no *.jsonl journal in this directory")
        paths += found
    recs: List[R.JournalRecord] = []
    for s in sims:
        recs += _from_simulation(s)
    it = paths
    if progress and paths:
        from tqdm import tqdm
        it = tqdm(paths, desc="journals", unit="file", file=sys.stderr, leave=False)
    for p in it:
        recs.append(R.read_journal(read_journal_text(p), str(p)))
    return recs


def load_study(dirs: Union[PathLike, Sequence[PathLike]], satisfaction: Optional[PathLike] = None,
               sus: Optional[PathLike] = None, ranking: Optional[PathLike] = None, *,
               encoding: Optional[str] = None, progress: bool = False) -> Study:
    """Read every journal of ``dirs`` (one folder or several; each may instead be simulate_study's
    output folder or its summary.json) and the given questionnaire files into a :class:`Study`.

    Checks: one journal per participant across all folders; all journals with the same number of
    trials; satisfaction groups equal to the journals' groups. ``encoding``: of the questionnaire
    files (default: UTF-8, else a Windows-1252 guess with a note). ``progress``: a bar on stderr.
    Raises :class:`JournalError` or :class:`QuestionnaireError` naming file, line and column.
    """
    if isinstance(dirs, (str, os.PathLike)):
        dirs = [dirs]
    dirs = [Path(d) for d in dirs]
    if not dirs:
        raise JournalError("<no folder>", 0, 0, "no journal folder given")
    recs = _read_records(dirs, progress)
    seen: Dict[str, str] = {}
    for rec in recs:
        p = rec.participant
        if p.participant in seen:
            raise JournalError(p.path, 1, 1, f"participant {p.participant!r} also has journal {seen[p.participant]}")
        seen[p.participant] = p.path
    if not recs:
        raise JournalError(", ".join(map(str, dirs)), 0, 0, "no participants")
    trials = {r.participant.trials for r in recs}
    if len(trials) != 1:
        raise JournalError(", ".join(map(str, dirs)), 0, 0,
                           f"journals disagree on the number of trials: {sorted(trials)}")
    recs.sort(key=lambda r: (r.participant.group, r.participant.participant))
    ps = [r.participant for r in recs]
    study = Study(ps, sources={"journals": ", ".join(map(str, dirs))})
    groups = {p.participant: p.group for p in ps}
    for kind, path in (("satisfaction", satisfaction), ("sus", sus), ("ranking", ranking)):
        if path is None:
            continue
        rows, note = read_questionnaire(kind, path, encoding)
        if note:
            study.notes.append(note)
        study.sources[kind] = str(path)
        chk = cross_check(kind, str(path), rows, groups)
        study.checks.append(chk)
        if kind == "satisfaction":
            for r in rows:
                if r.participant in groups and groups[r.participant] != r.group:
                    raise QuestionnaireError(str(path), r.line, r.group_column,
                                             f"{r.participant!r} is in group {groups[r.participant]} by "
                                             f"their journal, not {r.group}", "group")
        setattr(study, kind, [r for r in rows if r.participant in groups])
    study.session_s = {r.participant.participant: (r.session_length_s, r.paused_s) for r in recs}
    study.executions = frame([row for r in recs for row in r.executions], EXECUTION_COLUMNS)
    study.trials = frame([row for r in recs for row in r.trials], TRIAL_COLUMNS)
    study.per_participant = frame(_participant_rows(study, recs), PARTICIPANT_COLUMNS)
    return study


def _participant_rows(study: Study, recs: Sequence[R.JournalRecord]) -> List[dict]:
    sat = {r.participant: r.satisfaction for r in study.satisfaction}
    sus: Dict[str, Dict[str, float]] = {}
    for r in study.sus:
        sus.setdefault(r.participant, {})[r.modality] = sus_score(r.items)
    ranks: Dict[str, Dict[str, int]] = {}
    for r in study.ranking:
        ranks.setdefault(r.participant, {})[r.modality] = r.rank
    out = []
    for rec in recs:
        p = rec.participant
        done = [t for t in rec.trials if t.get("completed")]
        dts = np.array([t.get("decision_time_s", math.nan) for t in done], float)
        dts = dts[np.isfinite(dts)]
        replays = None if p.hit_source == "simulation" else sum(int(e["replay"]) for e in rec.executions)
        row = {"participant": p.participant, "group": p.group, "journal": p.path, "trials": p.trials,
               "trials_completed": p.feedback_trials, "finished": p.finished, "hit_source": p.hit_source,
               "first_hit_movement": R.first_hit_movement(p), "first_hit_trial": R.first_hit_trial(p),
               "never_hit": R.total_hits(p) == 0, "hits": R.total_hits(p), "trials_with_hit": R.trials_with_hit(p),
               **{f"uses_{m}": p.usage_totals[m] for m in R.USAGE_MODALITIES},
               "uses_total": sum(p.usage_totals.values()), "replays": replays,
               "speed_asked_mean": float(np.nanmean(p.speed)) if np.isfinite(p.speed).any() else math.nan,
               "decision_time_median_s": float(np.median(dts)) if dts.size else math.nan,
               "decision_time_mean_s": float(np.mean(dts)) if dts.size else math.nan,
               "session_length_min": rec.session_length_s / 60.0, "paused_min": rec.paused_s / 60.0,
               "satisfaction": sat.get(p.participant)}
        for m in ("guidance", "correction", "demonstration", "exploration", "speed", "fallback"):
            row[f"sus_{m}"] = sus.get(p.participant, {}).get(m, math.nan)
            row[f"rank_{m}"] = ranks.get(p.participant, {}).get(m)
        out.append(row)
    return out


def _csv_ready(df: pd.DataFrame) -> pd.DataFrame:
    # Booleans as 1/0 for SPSS and JASP (R reads either); NA stays empty.
    out = df.copy()
    for c in out.columns:
        if str(out[c].dtype) == "boolean":
            out[c] = out[c].astype("Int64")
    return out


def write_tables(study: Study, out_dir: PathLike) -> List[Path]:
    """Write ``executions``, ``trials`` and ``participants`` as CSV and Parquet into ``out_dir``, and
    ``codebook.md`` describing their columns; returns the written paths."""
    d = Path(out_dir)
    d.mkdir(parents=True, exist_ok=True)
    written = []
    for name, df in (("executions", study.executions), ("trials", study.trials),
                     ("participants", study.per_participant)):
        csv_path, pq_path = d / f"{name}.csv", d / f"{name}.parquet"
        _csv_ready(df).to_csv(csv_path, index=False, encoding="utf-8")
        df.to_parquet(pq_path, index=False)
        written += [csv_path, pq_path]
    cb = d / "codebook.md"
    cb.write_text(codebook(), encoding="utf-8")
    return written + [cb]

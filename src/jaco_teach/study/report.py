"""``analyze_study``: journals and questionnaires in, a Markdown report with tables and PNG figures out.

Reads every ``*.jsonl`` journal of a directory (``study.analysis.participant_from_journal``), the
questionnaire CSV files (``study.questionnaire``), runs the paper's measures and tests
(``study.analysis``), draws the figures (``study.figures``) and writes ``report.md`` beside a
``figures/`` folder. Errors in any input stop the run with a message naming file, line and column.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np

from jaco_teach.study import analysis as A
from jaco_teach.study import figures as F
from jaco_teach.study.questionnaire import (META_MODALITIES, QuestionnaireError, RankingRow, SatisfactionRow,
                                            SusRow, read_ranking, read_satisfaction, read_sus)

__all__ = ["StudyData", "load_study", "write_report", "main", "PAPER"]

PAPER = {
    "first_hit": {1: "34.60 (27.93)", 2: "17.56 (13.65)"},   # "attempts" to the first hit, mean (SD)
    "first_hit_test": "Z = 1.7622, p = 0.0796",               # the paper's exact WMW test
    "hits_test": "Z = -3.24, p = 0.0007",
    "satisfaction": {1: "3.31 (1.14)", 2: "4.17 (0.857)"},
}
"""The paper's Results figures that the report sets beside ours."""

SUS_EXCLUDED_DEFAULT = ("demonstration",)
"""Left out of the Friedman test by default, as in the paper (too sparsely used to be representative)."""


@dataclass
class StudyData:
    """Everything read from disk: participants by journal, questionnaire rows, input paths."""
    participants: List[A.Participant]
    satisfaction: List[SatisfactionRow] = field(default_factory=list)
    sus: List[SusRow] = field(default_factory=list)
    ranking: List[RankingRow] = field(default_factory=list)
    sources: Dict[str, str] = field(default_factory=dict)


def _from_simulation(path: Path) -> List[A.Participant]:
    """Adapter for ``scripts/simulate_study``'s ``summary.json`` (not a journal): hits per movement,
    speed and exploration per trial, and each participant's usage totals. Its records hold no
    per-trial modality uses, so those correlations are reported as unavailable."""
    where = str(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise A.JournalError(where, exc.lineno, exc.colno, f"not valid JSON: {exc.msg}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise A.JournalError(where, 0, 0, f"cannot read: {exc}") from None
    try:
        n_trials = int(data["summary"]["n_trials"])
        out = []
        for i, r in enumerate(data["participants"]):
            at = f"participants[{i}]"
            hits = np.zeros((n_trials, 2), bool)
            marked = np.zeros((n_trials, 2), bool)
            speed_sum, speed_n = np.zeros(n_trials), np.zeros(n_trials)
            for j, m in enumerate(r["movements"]):
                k, mv = int(m["trial"]) - 1, int(m["movement"]) - 1
                if not (0 <= k < n_trials and mv in (0, 1) and isinstance(m["hit"], bool)):
                    raise ValueError(f"{at}.movements[{j}]: trial, movement or hit out of range: {m!r}")
                hits[k, mv], marked[k, mv] = m["hit"], True
                speed_sum[k] += float(m["speed"])
                speed_n[k] += 1
            trials = r["trials"]
            # a trial record holds the settings *after* its answer, i.e. those of the next pair
            explo = np.array([2.0] + [float(t["exploration"]) for t in trials[:-1]] +
                             [math.nan] * (n_trials - len(trials)))[:n_trials]
            u = r["usage"]
            totals = {"guidance": u["guidance"], "correction": u["correction"],
                      "demonstration": u["demonstration"], "exploration": u["exploration"],
                      "speed": u["speed"], "fallback_save": u["save_fallback"],
                      "fallback_load": u["load_fallback"]}
            group = int(r["group"])
            if group not in (1, 2):
                raise ValueError(f"{at}: group {group!r}")
            out.append(A.Participant(
                str(r["participant"]), group, f"{where}#{at}", n_trials, hits, marked, len(trials),
                len(trials) == n_trials, {m: None for m in A.USAGE_MODALITIES},
                np.where(speed_n > 0, speed_sum / np.maximum(speed_n, 1), np.nan), explo,
                "simulation", ["simulated: modality uses known as totals only"],
                {m: int(v) for m, v in totals.items()}))
    except (KeyError, TypeError, ValueError) as exc:
        raise A.JournalError(where, 0, 0, f"not simulate_study's summary.json as expected: {exc!r}") from None
    return out


def load_study(journal_dir: Path, satisfaction: Optional[Path] = None, sus: Optional[Path] = None,
               ranking: Optional[Path] = None) -> StudyData:
    """Read all journals of ``journal_dir`` and the given questionnaire files; check they agree
    (one journal per participant, satisfaction groups equal to the journals' groups).

    ``journal_dir`` may instead be simulate_study's output folder (no journals, a ``summary.json``)
    or that file itself; see :func:`_from_simulation`.
    """
    journal_dir = Path(journal_dir)
    paths = sorted(journal_dir.glob("*.jsonl")) if journal_dir.is_dir() else []
    sim = journal_dir if journal_dir.suffix == ".json" else journal_dir / "summary.json"
    ps: List[A.Participant] = []
    seen: Dict[str, str] = {}
    if not paths and sim.is_file():
        ps = _from_simulation(sim)
    elif not paths:
        raise A.JournalError(str(journal_dir), 0, 0, "no *.jsonl journal in this directory")
    for p in paths:
        try:
            text = p.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise A.JournalError(str(p), 0, 0, f"not UTF-8: {exc.reason}") from None
        rec = A.participant_from_journal(text, str(p))
        if rec.participant in seen:
            raise A.JournalError(str(p), 1, 1, f"participant {rec.participant!r} also has journal {seen[rec.participant]}")
        seen[rec.participant] = str(p)
        ps.append(rec)
    if not ps:
        raise A.JournalError(str(journal_dir), 0, 0, "no participants")
    trials = {p.trials for p in ps}
    if len(trials) != 1:
        raise A.JournalError(str(journal_dir), 0, 0, f"journals disagree on the number of trials: {sorted(trials)}")
    data = StudyData(ps, sources={"journals": str(journal_dir)})
    groups = {p.participant: p.group for p in ps}
    if satisfaction is not None:
        data.satisfaction = read_satisfaction(satisfaction)
        data.sources["satisfaction"] = str(satisfaction)
        for r in data.satisfaction:
            if r.participant in groups and groups[r.participant] != r.group:
                raise QuestionnaireError(str(satisfaction), r.line, r.group_column,
                                         f"{r.participant!r} is in group {groups[r.participant]} by "
                                         f"their journal, not {r.group}", "group")
    if sus is not None:
        data.sus = read_sus(sus)
        data.sources["sus"] = str(sus)
    if ranking is not None:
        data.ranking = read_ranking(ranking)
        data.sources["ranking"] = str(ranking)
    return data


# --------------------------------------------------------------------------------------------------
# Markdown helpers
# --------------------------------------------------------------------------------------------------

def _f(v: float, nd: int = 2) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "n/a"
    return f"{v:.{nd}f}"


def _p(v: float) -> str:
    if v is not None and 0 < v < 1e-4:
        return f"{v:.1e}"
    return _f(v, 4)


def _table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> List[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out + [""]


def _test_row(name: str, r: A.GroupComparison, paper: Optional[str] = None) -> List[str]:
    how = "exact (all relabellings)" if r.permutation_exact else \
        f"Monte Carlo, {r.n_resamples} resamples, 99 % CI {_p(r.p_permutation_ci[0])}-{_p(r.p_permutation_ci[1])}"
    paper_s = paper or ""
    return [name, f"{r.n_x} / {r.n_y}", _f(r.u, 1), _f(r.z, 4), _p(r.p_asymptotic),
            _p(r.p_scipy_exact) + (" (ties ignored)" if r.ties else ""), _p(r.p_permutation), how, paper_s]


# --------------------------------------------------------------------------------------------------
# The report
# --------------------------------------------------------------------------------------------------

def write_report(data: StudyData, out_dir: Path, *, seed: int = 0, n_resamples: int = 100_000,
                 exact_limit: int = 200_000, sus_exclude: Sequence[str] = SUS_EXCLUDED_DEFAULT) -> Path:
    """Compute every measure, draw the figures into ``out_dir/figures`` and write ``out_dir/report.md``.
    Returns the report's path."""
    out_dir = Path(out_dir)
    fig_dir = out_dir / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    ps = sorted(data.participants, key=lambda p: (p.group, p.participant))
    by_group = {g: [p for p in ps if p.group == g] for g in (1, 2)}
    T = ps[0].trials
    md: List[str] = ["# Study analysis", ""]
    md += [f"Journals: `{data.sources.get('journals')}`; " + "; ".join(
        f"{k}: `{v}`" for k, v in data.sources.items() if k != "journals"), ""]
    md += [f"Participants: {len(by_group[1])} in Group 1 (preference only), {len(by_group[2])} in Group 2 "
           f"(all meta-modalities); {T} trials of two movements each.", ""]

    md += ["## Data quality", ""]
    md += _table(["participant", "group", "trials with feedback", "finished", "hits from", "remarks"],
                 [[p.participant, p.group, p.feedback_trials, "yes" if p.finished else "no", p.hit_source,
                   "; ".join(p.warnings) or "-"] for p in ps])

    # ---- first hit and hits
    md += ["## First hit and hits", "",
           f"Counting rule: a movement is one execution of movement 1 or 2 of a trial (replays excluded), "
           f"numbered 1..{2 * T} (movement m of trial k is 2(k-1)+m); a trial counts as a hit if either "
           f"movement hit. A participant who never hits is coded {2 * T + 1} per movement and {T + 1} per "
           f"trial (one past the last). SD is the sample SD (n-1). The paper's \"attempts\" are compared "
           f"with the per-movement count: with {T} trials and never coded {T + 1}, its Group 1 mean of "
           f"34.60 could not have an SD of 27.93, whereas per movement it can.", ""]
    md += _table(["participant", "group", "first hit (movement)", "first hit (trial)", "hits (movements)",
                  "trials with a hit"],
                 [[p.participant, p.group, A.first_hit_movement(p), A.first_hit_trial(p), A.total_hits(p),
                   A.trials_with_hit(p)] for p in ps])
    measures = {
        "first hit (movement)": A.first_hit_movement, "first hit (trial)": A.first_hit_trial,
        "hits (movements)": A.total_hits, "trials with a hit": A.trials_with_hit,
    }
    rows = []
    for name, fn in measures.items():
        for g in (1, 2):
            s = A.describe([fn(p) for p in by_group[g]])
            total = sum(fn(p) for p in by_group[g]) if name.startswith(("hits", "trials")) else ""
            paper = ""
            if name == "first hit (movement)":
                paper = PAPER["first_hit"][g]
            rows.append([name, g, s.n, _f(s.mean), _f(s.sd), _f(s.median), total, paper])
    md += ["### Per group", ""]
    md += _table(["measure", "group", "n", "mean", "SD", "median", "total", "paper mean (SD)"], rows)

    md += ["### Group 1 vs Group 2 (Wilcoxon-Mann-Whitney, two-sided)", "",
           "U is Group 1's. Z is the normal score with tie correction (no continuity correction), > 0 "
           "when Group 1's values are larger. scipy's exact p (method='exact') assumes no ties and is "
           "too small when there are ties; **the p-value we use is the permutation test of the same U** "
           "(scipy.stats.permutation_test), which conditions on the ties: exact (all relabellings) when "
           f"there are at most {exact_limit} of them, otherwise Monte Carlo (seed {seed}).", ""]
    if by_group[1] and by_group[2]:
        tests = []
        for name, fn, paper in (("first hit (movement)", A.first_hit_movement, PAPER["first_hit_test"]),
                                ("first hit (trial)", A.first_hit_trial, None),
                                ("hits (movements)", A.total_hits, PAPER["hits_test"]),
                                ("trials with a hit", A.trials_with_hit, None)):
            r = A.compare_groups([fn(p) for p in by_group[1]], [fn(p) for p in by_group[2]],
                                 exact_limit=exact_limit, n_resamples=n_resamples, seed=seed)
            tests.append(_test_row(name, r, paper))
        md += _table(["measure", "n1 / n2", "U", "Z", "p (asymptotic)", "p (scipy exact)", "p (permutation)",
                      "permutation", "paper"], tests)
    else:
        md += ["Both groups are needed for the comparison.", ""]

    pct = {g: A.percent_hitting_per_trial(by_group[g]) for g in (1, 2) if by_group[g]}
    fig = F.hits_per_trial(pct, fig_dir / "hits_per_trial.png")
    md += ["### Participants hitting in each trial (%)", "", f"![hits per trial](figures/{fig.name})", ""]
    md += _table(["trial"] + [f"Group {g} (%)" for g in pct],
                 [[k + 1] + [_f(pct[g][k], 1) for g in pct] for k in range(T)])

    # ---- satisfaction
    md += ["## Overall satisfaction (5-point Likert)", ""]
    if data.satisfaction:
        sat = {g: [r.satisfaction for r in data.satisfaction if r.group == g] for g in (1, 2)}
        rows = []
        for g in (1, 2):
            s = A.describe(sat[g])
            rows.append([g, s.n, _f(s.mean), _f(s.sd), _f(s.median), PAPER["satisfaction"][g]])
        md += _table(["group", "n", "mean", "SD", "median", "paper mean (SD)"], rows)
        if sat[1] and sat[2]:
            k = A.kruskal_groups(sat)
            md += [f"Kruskal-Wallis (asymptotic, tie-corrected): H = chi2({k.df}, N = {k.n}) = {_f(k.h, 4)}, "
                   f"p = {_p(k.p)} (paper: chi2(1, 34) = 5.3026, p = 0.022).", ""]
    else:
        md += ["No satisfaction file given.", ""]

    # ---- SUS
    md += ["## SUS per meta-modality", "",
           "Standard scoring (Brooke): odd items answer-1, even items 5-answer, sum times 2.5 (0..100).", ""]
    if data.sus:
        scores: Dict[str, Dict[str, float]] = {}
        for r in data.sus:
            scores.setdefault(r.participant, {})[r.modality] = A.sus_score(r.items)
        g1 = sorted(p for p in scores if any(q.participant == p and q.group == 1 for q in ps))
        if g1:
            md += [f"Note: SUS answers from Group 1 participant(s) {g1}, who had no meta-modalities.", ""]
        per_mod = {m: [s[m] for s in scores.values() if m in s] for m in META_MODALITIES}
        rows = []
        for m in META_MODALITIES:
            s = A.describe(per_mod[m])
            if s.n:
                rows.append([m, s.n, _f(s.mean), _f(s.sd), _f(s.median)])
        md += _table(["modality", "n", "mean", "SD", "median"], rows)
        fig = F.sus_per_modality({m: v for m, v in per_mod.items() if v}, fig_dir / "sus_per_modality.png")
        md += [f"![SUS per modality](figures/{fig.name})", ""]
        mods = [m for m in META_MODALITIES if per_mod[m] and m not in sus_exclude]
        try:
            fr = A.friedman_with_posthoc(scores, mods, n_resamples=n_resamples, seed=seed)
        except ValueError as exc:
            md += [f"Friedman test not run: {exc}.", ""]
        else:
            md += [f"Friedman test over {', '.join(fr.modalities)} (excluded: {', '.join(sus_exclude) or 'none'}), "
                   f"{fr.n} participants with all of them: chi2({fr.df}, N = {fr.n}) = {_f(fr.chi2, 4)}, "
                   f"p = {_p(fr.p)} (paper: chi2(4, 19) = 17.777, p = 0.0013).", "",
                   "Post-hoc: Wilcoxon signed-rank per pair (zero differences discarded), p from the exact "
                   "sign-flip permutation test of R+ (scipy.stats.permutation_test), **Holm** correction "
                   "over all pairs.", ""]
            md += _table(["a", "b", "n", "non-zero", "W", "median a-b", "p", "p (Holm)"],
                         [[q.a, q.b, q.n, q.n_nonzero, _f(q.w, 1), _f(q.median_diff), _p(q.p), _p(q.p_holm)]
                          for q in fr.pairs])
    else:
        md += ["No SUS file given.", ""]

    # ---- ranking
    md += ["## Ranking of the meta-modalities", ""]
    if data.ranking:
        positions = max(r.rank for r in data.ranking)
        ranks = {m: [r.rank for r in data.ranking if r.modality == m] for m in META_MODALITIES}
        ranks = {m: v for m, v in ranks.items() if v}
        dist = A.ranking_distribution(ranks, positions)
        md += ["Share of each modality's rankings at each position (%), n = times ranked.", ""]
        md += _table(["modality", "n"] + [f"rank {i + 1}" for i in range(positions)],
                     [[m, len(ranks[m])] + [_f(v, 1) for v in dist[m]] for m in dist])
        fig = F.ranking_distribution(dist, fig_dir / "ranking_distribution.png")
        md += [f"![ranking distribution](figures/{fig.name})", ""]
        cats: Dict[str, List[int]] = {}
        for r in data.ranking:
            if r.reason_category:
                cats.setdefault(r.reason_category, [0] * positions)[r.rank - 1] += 1
        if cats:
            ordered = dict(sorted(cats.items(), key=lambda kv: (-sum(kv[1]), kv[0])))
            md += ["Reason categories by the rank they justified (counts), largest first.", ""]
            md += _table(["category", "total"] + [f"rank {i + 1}" for i in range(positions)],
                         [[c, sum(v)] + v for c, v in ordered.items()])
            fig = F.reason_categories(ordered, fig_dir / "reason_categories.png")
            md += [f"![reason categories](figures/{fig.name})", ""]
    else:
        md += ["No ranking file given.", ""]

    # ---- usage
    md += ["## Modality usage (Group 2)", ""]
    g2 = by_group[2]
    if g2:
        u = A.usage_frequency(g2)
        md += ["Participants: share of Group 2 who used the modality at least once. Uses: share of all "
               "meta-modality uses (guidance, correction and fallback save counted as marks in submitted "
               "feedback; fallback load, demonstration as events; exploration and speed as changes).", ""]
        md += _table(["modality", "participants (%)", "uses (%)", "uses"],
                     [[m, _f(u.participants_pct[m], 2), _f(u.interactions_pct[m], 2), u.uses[m]]
                      for m in A.USAGE_MODALITIES])
        fig = F.modality_usage(u.participants_pct, u.interactions_pct, fig_dir / "modality_usage.png")
        md += [f"![modality usage](figures/{fig.name})", ""]
        md += ["### Modality use and hits per trial (Spearman)", "",
               "All completed trials of Group 2 pooled; per trial, the uses of each modality (and the speed "
               "factor and exploration level in effect) against the number of hit movements (0..2). "
               "Trials of one participant are not independent, so the p-values are optimistic.", ""]
        md += _table(["variable", "n", "rho", "p", "note"],
                     [[c.variable, c.n, _f(c.rho, 4), _p(c.p), c.note or "-"] for c in A.usage_correlations(g2)])
    else:
        md += ["No Group 2 journals.", ""]

    path = out_dir / "report.md"
    path.write_text("\n".join(md), encoding="utf-8")
    return path


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Command line of ``scripts/analyze_study``; returns the exit code (2 on bad input)."""
    ap = argparse.ArgumentParser(prog="analyze_study", description=__doc__.split("\n")[0])
    ap.add_argument("journal_dir", type=Path,
                    help="folder with one <participant>.jsonl journal each (or simulate_study's output "
                         "folder, or its summary.json)")
    ap.add_argument("--satisfaction", type=Path, help="satisfaction CSV (participant, group, satisfaction)")
    ap.add_argument("--sus", type=Path, help="SUS CSV (participant, modality, q1..q10)")
    ap.add_argument("--ranking", type=Path, help="ranking CSV (participant, modality, rank, reason, reason_category)")
    ap.add_argument("-o", "--out", type=Path, default=Path("study_report"), help="output folder (default study_report)")
    ap.add_argument("--seed", type=int, default=0, help="seed of Monte Carlo permutation tests")
    ap.add_argument("--resamples", type=int, default=100_000, help="Monte Carlo resamples when not exact")
    ap.add_argument("--exact-limit", type=int, default=200_000,
                    help="enumerate all relabellings of the group tests up to this many")
    ap.add_argument("--sus-exclude", default=",".join(SUS_EXCLUDED_DEFAULT),
                    help="comma-separated modalities left out of the Friedman test (default demonstration)")
    a = ap.parse_args(argv)
    if a.resamples < 1 or a.exact_limit < 1:
        ap.error("--resamples and --exact-limit must be positive")
    excl = tuple(m.strip() for m in a.sus_exclude.split(",") if m.strip())
    bad = [m for m in excl if m not in META_MODALITIES]
    if bad:
        ap.error(f"--sus-exclude: unknown modality {bad}; expected some of {list(META_MODALITIES)}")
    try:
        data = load_study(a.journal_dir, a.satisfaction, a.sus, a.ranking)
        path = write_report(data, a.out, seed=a.seed, n_resamples=a.resamples, exact_limit=a.exact_limit,
                            sus_exclude=excl)
    except (A.JournalError, QuestionnaireError) as exc:
        print(f"analyze_study: {exc}", file=sys.stderr)
        return 2
    print(f"report written to {path}")
    return 0

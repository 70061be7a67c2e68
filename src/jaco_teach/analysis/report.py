"""The Markdown report: every measure of the paper's Results section with effect sizes and confidence
intervals, the figures in three formats, and the tidy tables beside it.

``write_report(study, out_dir)`` writes ``out_dir/report.md``, ``out_dir/figures/*.{png,pdf,svg}``
and ``out_dir/data/*.{csv,parquet}`` (with ``codebook.md``). Sections: data quality (with the
questionnaire cross-check), first hit and hits, learning progress, decision time and session length,
satisfaction, SUS, ranking, modality usage. The prose is English; ``lang`` sets the figures' labels.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence

import numpy as np

from jaco_teach import stats as S

from . import effects as E
from . import figures as F
from . import labels as L
from . import records as R
from . import usage as U
from .markdown import ci, f, figure_links, p, table
from .questionnaire import META_MODALITIES
from .tables import Study, write_tables

__all__ = ["PAPER", "SUS_EXCLUDED_DEFAULT", "write_report"]

PAPER = {
    "first_hit": {1: "34.60 (27.93)", 2: "17.56 (13.65)"},   # "attempts" to the first hit, mean (SD)
    "first_hit_test": "Z = 1.7622, p = 0.0796",               # the paper's exact WMW test
    "hits_test": "Z = -3.24, p = 0.0007",
    "satisfaction": {1: "3.31 (1.14)", 2: "4.17 (0.857)"},
}
"""The paper's Results figures that the report sets beside ours."""

SUS_EXCLUDED_DEFAULT = ("demonstration",)
"""Left out of the Friedman test by default, as in the paper (too sparsely used to be representative)."""

_STEPS = ("tables", "first hit and hits", "hits per trial", "learning progress", "decision time",
          "satisfaction", "SUS", "ranking", "usage")


@dataclass
class _Ctx:
    study: Study
    out: Path
    fig_dir: Path
    seed: int
    n_resamples: int
    exact_limit: int
    boot: int
    lang: str
    by_group: Dict[int, List[R.Participant]]
    formats: Sequence[str] = F.FORMATS

    def fig(self, name: str) -> Path:
        return self.fig_dir / name

    def links(self, title: str, paths: Sequence[Path]) -> List[str]:
        return figure_links(title, paths, self.out)

    def delta(self, x: Sequence[float], y: Sequence[float]) -> E.Interval:
        return E.cliffs_delta_ci(x, y, n_resamples=self.boot, seed=self.seed)


def _group_rows(ctx: _Ctx, name: str, values: Dict[int, List[float]], paper: Dict[int, str] | None = None,
                total: bool = False) -> List[list]:
    rows = []
    for g in (1, 2):
        v = values.get(g, [])
        s = S.describe(v)
        m = E.mean_ci(v, n_resamples=ctx.boot, seed=ctx.seed)
        md = E.median_ci(v, n_resamples=ctx.boot, seed=ctx.seed)
        rows.append([name, g, s.n, f(s.mean), f(s.sd), f(s.median), int(sum(v)) if total else "",
                     (paper or {}).get(g, ""), ci(m), ci(md)])
    return rows


_GROUP_HEAD = ["measure", "group", "n", "mean", "SD", "median", "total", "paper mean (SD)", "mean 95 % CI",
               "median 95 % CI"]

_TEST_HEAD = ["measure", "n1 / n2", "U", "Z", "p (asymptotic)", "p (scipy exact)", "p (permutation)",
              "permutation", "paper", "Cliff's δ (G1 vs G2)", "δ 95 % CI"]


def _test_row(ctx: _Ctx, name: str, x: Sequence[float], y: Sequence[float], paper: Optional[str] = None) -> list:
    r = S.compare_groups(x, y, exact_limit=ctx.exact_limit, n_resamples=ctx.n_resamples, seed=ctx.seed)
    how = "exact (all relabellings)" if r.permutation_exact else \
        f"Monte Carlo, {r.n_resamples} resamples, 99 % CI {p(r.p_permutation_ci[0])}-{p(r.p_permutation_ci[1])}"
    d = ctx.delta(x, y)
    return [name, f"{r.n_x} / {r.n_y}", f(r.u, 1), f(r.z, 4), p(r.p_asymptotic),
            p(r.p_scipy_exact) + (" (ties ignored)" if r.ties else ""), p(r.p_permutation), how, paper or "",
            f(d.estimate, 3), ci(d, 3)]


_TEST_NOTE = ("U is Group 1's. Z is the normal score with tie correction (no continuity correction), > 0 "
              "when Group 1's values are larger. scipy's exact p (method='exact') assumes no ties and is "
              "too small when there are ties; **the p-value we use is the permutation test of the same U** "
              "(scipy.stats.permutation_test), which conditions on the ties: exact (all relabellings) when "
              "there are at most {limit} of them, otherwise Monte Carlo (seed {seed}). Effect size: Cliff's "
              "δ = P(G1 > G2) - P(G1 < G2), equal to the rank-biserial correlation 2U/(n1 n2) - 1, with a "
              "95 % bootstrap interval (BCa, {boot} resamples, groups resampled separately, seed {seed}; "
              "'percentile' where BCa is undefined).")


def _quality(ctx: _Ctx, ps: List[R.Participant]) -> List[str]:
    md = ["## Data quality", ""]
    md += table(["participant", "group", "trials with feedback", "finished", "hits from", "remarks"],
                [[q.participant, q.group, q.feedback_trials, "yes" if q.finished else "no", q.hit_source,
                  "; ".join(q.warnings) or "-"] for q in ps])
    st = ctx.study
    if st.notes:
        md += ["### Input files", ""] + [f"- {n}" for n in st.notes] + [""]
    md += ["### Questionnaires and journals", ""]
    if not st.checks:
        md += ["No questionnaire file given.", ""]
    for chk in st.checks:
        found = chk.lines()
        md += [f"- **{chk.kind}** (`{chk.path}`):" + (" every expected participant has a row and every row a "
                                                     "journal" if not found else "")]
        md += [f"  - {line}" for line in found]
    md += ["", "Expected: a satisfaction row for every journal, SUS rows and a ranking for every Group 2 "
           "journal. Rows of ids without a journal are not counted (their group cannot be checked); "
           "`--strict` turns any mismatch into an error.", ""]
    return md


def _hits(ctx: _Ctx, ps: List[R.Participant], T: int) -> List[str]:
    bg = ctx.by_group
    md = ["## First hit and hits", "",
          f"Counting rule: a movement is one execution of movement 1 or 2 of a trial (replays excluded), "
          f"numbered 1..{2 * T} (movement m of trial k is 2(k-1)+m); a trial counts as a hit if either "
          f"movement hit. A participant who never hits is coded {2 * T + 1} per movement and {T + 1} per "
          f"trial (one past the last). SD is the sample SD (n-1); confidence intervals are 95 % bootstrap "
          f"intervals (BCa, {ctx.boot} resamples). The paper's \"attempts\" are compared with the "
          f"per-movement count: with {T} trials and never coded {T + 1}, its Group 1 mean of 34.60 could "
          f"not have an SD of 27.93, whereas per movement it can.", ""]
    md += table(["participant", "group", "first hit (movement)", "first hit (trial)", "hits (movements)",
                 "trials with a hit"],
                [[q.participant, q.group, R.first_hit_movement(q), R.first_hit_trial(q), R.total_hits(q),
                  R.trials_with_hit(q)] for q in ps])
    measures = (("first hit (movement)", R.first_hit_movement, PAPER["first_hit"], PAPER["first_hit_test"]),
                ("first hit (trial)", R.first_hit_trial, None, None),
                ("hits (movements)", R.total_hits, None, PAPER["hits_test"]),
                ("trials with a hit", R.trials_with_hit, None, None))
    rows = []
    for name, fn, paper, _ in measures:
        rows += _group_rows(ctx, name, {g: [fn(q) for q in bg[g]] for g in (1, 2)}, paper,
                            total=name.startswith(("hits", "trials")))
    md += ["### Per group", ""] + table(_GROUP_HEAD, rows)
    md += ["### Group 1 vs Group 2 (Wilcoxon-Mann-Whitney, two-sided)", "",
           _TEST_NOTE.format(limit=ctx.exact_limit, seed=ctx.seed, boot=ctx.boot), ""]
    if bg[1] and bg[2]:
        md += table(_TEST_HEAD, [_test_row(ctx, name, [fn(q) for q in bg[1]], [fn(q) for q in bg[2]], test)
                                 for name, fn, _, test in measures])
    else:
        md += ["Both groups are needed for the comparison.", ""]
    return md


def _hits_per_trial(ctx: _Ctx, T: int) -> List[str]:
    bg = ctx.by_group
    pct = {g: R.percent_hitting_per_trial(bg[g]) for g in (1, 2) if bg[g]}
    figs = F.hits_per_trial(pct, {g: len(bg[g]) for g in pct}, ctx.fig("hits_per_trial"), ctx.lang, ctx.formats)
    md = ["### Participants hitting in each trial (%)", ""] + ctx.links("hits per trial", figs)
    md += table(["trial"] + [f"Group {g} (%)" for g in pct],
                [[k + 1] + [f(pct[g][k], 1) for g in pct] for k in range(T)])
    return md


def _progress(ctx: _Ctx, T: int) -> List[str]:
    tr = ctx.study.trials
    dist: Dict[int, np.ndarray] = {}
    for g in (1, 2):
        ids = [q.participant for q in ctx.by_group[g]]
        m = np.full((len(ids), T), np.nan)
        sub = tr[tr["group"] == g]
        index = {pid: i for i, pid in enumerate(ids)}
        for pid, k, d in zip(sub["participant"], sub["trial"], sub["best_distance_m"]):
            m[index[pid], int(k) - 1] = d
        if ids:
            dist[g] = m
    figs = F.learning_progress(dist, ctx.fig("learning_progress"), ctx.lang, ctx.formats)
    md = ["## Learning progress", "",
          "Per trial, the better of its two movements: the closest distance of the ball to the hole (m, 0 "
          "for a hit; the simulation's judge or the experimenter's hit mark records it, a hand mark without "
          "a distance leaves it unknown). Line: the group's median over participants, band: interquartile "
          "range; n: participants with at least one distance.", ""]
    md += ctx.links("learning progress", figs)
    rows = []
    for k in range(T):
        row: List[object] = [k + 1]
        for g in (1, 2):
            col = dist.get(g, np.full((0, T), np.nan))[:, k]
            col = col[np.isfinite(col)]
            q25, q50, q75 = np.percentile(col, (25, 50, 75)) if col.size else (np.nan,) * 3
            row += [col.size, f(float(q50), 3), f"{f(float(q25), 3)}-{f(float(q75), 3)}" if col.size else "n/a"]
        rows.append(row)
    md += table(["trial", "G1 n", "G1 median (m)", "G1 IQR (m)", "G2 n", "G2 median (m)", "G2 IQR (m)"], rows)
    return md


def _timing(ctx: _Ctx) -> List[str]:
    pp = ctx.study.per_participant
    md = ["## Decision time and session length", "",
          "Decision time of a trial: seconds from the end of its last execution (a replay included) to the "
          "submitted feedback; per participant the median over the completed trials. Session length: "
          "first to last journal event, pauses included (their total is in the participants table). "
          "Simulated participants decide in no simulated time, so their decision times are 0.", ""]
    rows, tests, vals = [], [], {}
    for col, name in (("decision_time_median_s", "decision time (s, participant median)"),
                      ("session_length_min", "session length (min)")):
        v = {g: [float(x) for x in pp.loc[pp["group"] == g, col] if np.isfinite(x)] for g in (1, 2)}
        vals[col] = v
        rows += _group_rows(ctx, name, v)
        if len(v[1]) and len(v[2]) and np.ptp(v[1] + v[2]) > 0:
            tests.append(_test_row(ctx, name, v[1], v[2]))
    md += table(_GROUP_HEAD, rows)
    if tests:
        md += ["Group 1 vs Group 2, as for hits:", ""] + table(_TEST_HEAD, tests)
    else:
        md += ["No group comparison: a group without values, or every value equal.", ""]
    figs = F.per_group(vals["decision_time_median_s"], "decision_y", "decision_title", ctx.fig("decision_time"),
                       ctx.lang, ctx.formats)
    md += ctx.links("decision time", figs)
    figs = F.per_group(vals["session_length_min"], "length_y", "length_title", ctx.fig("session_length"),
                       ctx.lang, ctx.formats)
    md += ctx.links("session length", figs)
    return md


def _satisfaction(ctx: _Ctx) -> List[str]:
    md = ["## Overall satisfaction (5-point Likert)", ""]
    st = ctx.study
    if not st.satisfaction:
        return md + ["No satisfaction file given (or no row with a journal).", ""]
    sat = {g: [r.satisfaction for r in st.satisfaction if r.group == g] for g in (1, 2)}
    rows = []
    for g in (1, 2):
        s = S.describe(sat[g])
        rows.append([g, s.n, f(s.mean), f(s.sd), f(s.median), PAPER["satisfaction"][g],
                     ci(E.mean_ci(sat[g], n_resamples=ctx.boot, seed=ctx.seed)),
                     ci(E.median_ci(sat[g], n_resamples=ctx.boot, seed=ctx.seed))])
    md += table(["group", "n", "mean", "SD", "median", "paper mean (SD)", "mean 95 % CI", "median 95 % CI"], rows)
    if sat[1] and sat[2]:
        k = S.kruskal_groups(sat)
        d = ctx.delta(sat[1], sat[2])
        md += [f"Kruskal-Wallis (asymptotic, tie-corrected): H = chi2({k.df}, N = {k.n}) = {f(k.h, 4)}, "
               f"p = {p(k.p)} (paper: chi2(1, 34) = 5.3026, p = 0.022). Cliff's δ (G1 vs G2) = "
               f"{f(d.estimate, 3)}, 95 % CI {ci(d, 3)}.", ""]
    return md


def _sus(ctx: _Ctx, ps: List[R.Participant], sus_exclude: Sequence[str]) -> List[str]:
    md = ["## SUS per meta-modality", "",
          "Standard scoring (Brooke): odd items answer-1, even items 5-answer, sum times 2.5 (0..100).", ""]
    st = ctx.study
    if not st.sus:
        return md + ["No SUS file given (or no row with a journal).", ""]
    scores: Dict[str, Dict[str, float]] = {}
    for r in st.sus:
        scores.setdefault(r.participant, {})[r.modality] = S.sus_score(r.items)
    g1 = sorted(q for q in scores if any(x.participant == q and x.group == 1 for x in ps))
    if g1:
        md += [f"Note: SUS answers from Group 1 participant(s) {g1}, who had no meta-modalities.", ""]
    per_mod = {m: [s[m] for s in scores.values() if m in s] for m in META_MODALITIES}
    rows = []
    for m in META_MODALITIES:
        s = S.describe(per_mod[m])
        if s.n:
            rows.append([L.modality(m), s.n, f(s.mean), f(s.sd), f(s.median),
                         ci(E.mean_ci(per_mod[m], n_resamples=ctx.boot, seed=ctx.seed)),
                         ci(E.median_ci(per_mod[m], n_resamples=ctx.boot, seed=ctx.seed))])
    md += table(["modality", "n", "mean", "SD", "median", "mean 95 % CI", "median 95 % CI"], rows)
    figs = F.sus_per_modality({m: v for m, v in per_mod.items() if v}, ctx.fig("sus_per_modality"), ctx.lang,
                              ctx.formats)
    md += ctx.links("SUS per modality", figs)
    mods = [m for m in META_MODALITIES if per_mod[m] and m not in sus_exclude]
    try:
        fr = S.friedman_with_posthoc(scores, mods, n_resamples=ctx.n_resamples, seed=ctx.seed)
    except ValueError as exc:
        return md + [f"Friedman test not run: {exc}.", ""]
    complete = sorted(q for q, s in scores.items() if all(m in s for m in fr.modalities))
    md += [f"Friedman test over {', '.join(fr.modalities)} (excluded: {', '.join(sus_exclude) or 'none'}), "
           f"{fr.n} participants with all of them: chi2({fr.df}, N = {fr.n}) = {f(fr.chi2, 4)}, "
           f"p = {p(fr.p)} (paper: chi2(4, 19) = 17.777, p = 0.0013).", "",
           "Post-hoc: Wilcoxon signed-rank per pair (zero differences discarded), p from the exact "
           "sign-flip permutation test of R+ (scipy.stats.permutation_test), **Holm** correction over all "
           "pairs. Effect size: matched-pairs rank-biserial r = (R+ - R-)/(R+ + R-) of a - b, with a 95 % "
           f"bootstrap interval over participants ({ctx.boot} resamples).", ""]
    rows = []
    for q in fr.pairs:
        a = [scores[x][q.a] for x in complete]
        b = [scores[x][q.b] for x in complete]
        r = E.paired_rank_biserial_ci(a, b, n_resamples=ctx.boot, seed=ctx.seed)
        rows.append([L.modality(q.a), L.modality(q.b), q.n, q.n_nonzero, f(q.w, 1), f(q.median_diff), p(q.p),
                     p(q.p_holm), f(r.estimate, 3), ci(r, 3)])
    md += table(["a", "b", "n", "non-zero", "W", "median a-b", "p", "p (Holm)", "r (rank-biserial)", "r 95 % CI"],
                rows)
    return md


def _ranking(ctx: _Ctx) -> List[str]:
    md = ["## Ranking of the meta-modalities", ""]
    st = ctx.study
    if not st.ranking:
        return md + ["No ranking file given (or no row with a journal).", ""]
    positions = max(r.rank for r in st.ranking)
    ranks = {m: [r.rank for r in st.ranking if r.modality == m] for m in META_MODALITIES}
    ranks = {m: v for m, v in ranks.items() if v}
    dist = S.ranking_distribution(ranks, positions)
    md += ["Share of each modality's rankings at each position (%), n = times ranked.", ""]
    md += table(["modality", "n"] + [f"rank {i + 1}" for i in range(positions)],
                [[L.modality(m), len(ranks[m])] + [f(v, 1) for v in dist[m]] for m in dist])
    figs = F.ranking_distribution(dist, {m: len(v) for m, v in ranks.items()}, ctx.fig("ranking_distribution"),
                                  ctx.lang, ctx.formats)
    md += ctx.links("ranking distribution", figs)
    cats: Dict[str, List[int]] = {}
    for r in st.ranking:
        if r.reason_category:
            cats.setdefault(r.reason_category, [0] * positions)[r.rank - 1] += 1
    if cats:
        ordered = dict(sorted(cats.items(), key=lambda kv: (-sum(kv[1]), kv[0])))
        md += ["Reason categories by the rank they justified (counts), largest first.", ""]
        md += table(["category", "total"] + [f"rank {i + 1}" for i in range(positions)],
                    [[c, sum(v)] + v for c, v in ordered.items()])
        figs = F.reason_categories(ordered, ctx.fig("reason_categories"), ctx.lang, ctx.formats)
        md += ctx.links("reason categories", figs)
    return md


def _usage(ctx: _Ctx) -> List[str]:
    md = ["## Modality usage (Group 2)", ""]
    g2 = ctx.by_group[2]
    if not g2:
        return md + ["No Group 2 journals.", ""]
    u = U.usage_frequency(g2)
    md += ["Participants: share of Group 2 who used the modality at least once. Uses: share of all "
           "meta-modality uses (guidance, correction and fallback save counted as marks in submitted "
           "feedback; fallback load, demonstration as events; exploration and speed as changes).", ""]
    md += table(["modality", "participants (%)", "uses (%)", "uses"],
                [[L.modality(m), f(u.participants_pct[m], 2), f(u.interactions_pct[m], 2), u.uses[m]]
                 for m in R.USAGE_MODALITIES])
    figs = F.modality_usage(u.participants_pct, u.interactions_pct, u.uses, u.n_participants,
                            ctx.fig("modality_usage"), ctx.lang, ctx.formats)
    md += ctx.links("modality usage", figs)
    md += ["### Modality use and hits per trial (Spearman)", "",
           "All completed trials of Group 2 pooled; per trial, the uses of each modality (and the speed "
           "factor and exploration level in effect) against the number of hit movements (0..2). "
           "Trials of one participant are not independent, so the p-values are optimistic.", ""]
    md += table(["variable", "n", "rho", "p", "note"],
                [[L.modality(c.variable), c.n, f(c.rho, 4), p(c.p), c.note or "-"] for c in U.usage_correlations(g2)])
    return md


def write_report(data: Study, out_dir: Path, *, seed: int = 0, n_resamples: int = 100_000,
                 exact_limit: int = 200_000, sus_exclude: Sequence[str] = SUS_EXCLUDED_DEFAULT,
                 bootstrap_resamples: int = E.DEFAULT_RESAMPLES, lang: str = "en",
                 formats: Sequence[str] = F.FORMATS, progress: bool = False) -> Path:
    """Compute every measure, write the tables into ``out_dir/data``, draw the figures into
    ``out_dir/figures`` and write ``out_dir/report.md``; return the report's path.

    ``seed``: of every Monte Carlo permutation test and bootstrap; ``n_resamples``: Monte Carlo
    permutations when not exact (``exact_limit``); ``bootstrap_resamples``: per interval; ``lang``:
    en | de, the figures' labels; ``formats``: of the figures (png, pdf, svg); ``progress``: a bar on
    stderr.
    """
    L.text("trial", lang)                      # an unknown language or format fails before any work
    if not formats or any(x not in F.FORMATS for x in formats):
        raise ValueError(f"figure formats must be some of {list(F.FORMATS)}, got {list(formats)}")
    out_dir = Path(out_dir)
    fig_dir = out_dir / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    ps = sorted(data.participants, key=lambda q: (q.group, q.participant))
    ctx = _Ctx(data, out_dir, fig_dir, seed, n_resamples, exact_limit, bootstrap_resamples, lang,
               {g: [q for q in ps if q.group == g] for g in (1, 2)}, tuple(formats))
    T = ps[0].trials
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(_STEPS), desc="report", unit="section", file=sys.stderr)

    def step(name: str, fn: Callable[[], List[str]]) -> List[str]:
        if bar is not None:
            bar.set_postfix_str(name)
        out = fn()
        if bar is not None:
            bar.update(1)
        return out

    md: List[str] = ["# Study analysis", ""]
    md += [f"Journals: `{data.sources.get('journals')}`; " + "; ".join(
        f"{k}: `{v}`" for k, v in data.sources.items() if k != "journals"), ""]
    md += [f"Participants: {len(ctx.by_group[1])} in Group 1 (preference only), {len(ctx.by_group[2])} in "
           f"Group 2 (all meta-modalities); {T} trials of two movements each.", ""]
    md += _quality(ctx, ps)
    written = step("tables", lambda: write_tables(data, out_dir / "data") if data.executions is not None else [])
    if written:
        md += ["## Data tables", "",
               "One row per movement execution, per trial and per participant, for R, JASP, SPSS or pandas "
               "(columns and units in the codebook):", ""]
        md += [f"- [{x.name}]({x.relative_to(out_dir)})" for x in written] + [""]
    md += step("first hit and hits", lambda: _hits(ctx, ps, T))
    md += step("hits per trial", lambda: _hits_per_trial(ctx, T))
    md += step("learning progress", lambda: _progress(ctx, T) if data.trials is not None else [])
    md += step("decision time", lambda: _timing(ctx) if data.per_participant is not None else [])
    md += step("satisfaction", lambda: _satisfaction(ctx))
    md += step("SUS", lambda: _sus(ctx, ps, sus_exclude))
    md += step("ranking", lambda: _ranking(ctx))
    md += step("usage", lambda: _usage(ctx))
    if bar is not None:
        bar.close()
    path = out_dir / "report.md"
    path.write_text("\n".join(md), encoding="utf-8")
    return path

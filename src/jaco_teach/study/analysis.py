"""The study's measures and tests, as the paper's Results section reports them.

Pure functions over :class:`Participant` records (one per session journal, see
:func:`participant_from_journal`) and questionnaire rows (``study.questionnaire``). Every statistic
comes from ``scipy.stats``; the only procedure written here is Holm's step-down adjustment, which
SciPy 1.10 lacks (it is four lines and tested against a worked example).

Counting rules (docs/analysis.md states them for the report's reader):

- A movement is one execution of movement 1 or 2 of a trial, replays excluded; movement index
  ``m = 2 (trial - 1) + movement``, 1..2T for T trials (T = 40: 1..80). Trial index 1..T.
- A movement is a hit when the last ``hit_mark`` for (trial, movement) says so (the experimenter may
  correct a mark); an unmarked movement is a miss and is counted in the data-quality table. A journal
  with no ``hit_mark`` at all falls back to the ``outcome`` of its non-replay ``execution`` events.
- First hit: the index of the first hit movement (per movement) or trial with a hit (per trial). A
  participant who never hits is coded one past the last index: 2T + 1 per movement (81), T + 1 per
  trial (41).
- Modality uses (Group 2): guidance, correction and fallback save are the marks in submitted
  feedback (a toggled-then-cleared click never reached the learner); fallback load is a
  ``control load_fallback`` event; demonstration a completed ``demonstration`` event; exploration and
  speed a ``control`` event that changes the requested value. Controls journaled as GUI clicks
  (``"clicked": true``) are not uses: the command they lead to is.
"""
from __future__ import annotations

import json
import math
import warnings
from dataclasses import dataclass, field
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
from scipy import stats

__all__ = [
    "JOURNAL_VERSION", "USAGE_MODALITIES", "JournalError", "Participant", "participant_from_journal",
    "first_hit_movement", "first_hit_trial", "total_hits", "trials_with_hit", "percent_hitting_per_trial",
    "Summary", "describe", "GroupComparison", "compare_groups", "KruskalResult", "kruskal_groups",
    "sus_score", "FriedmanResult", "PairwiseResult", "friedman_with_posthoc", "holm",
    "ranking_distribution", "usage_frequency", "UsageFrequency", "CorrelationResult",
    "usage_correlations",
]

JOURNAL_VERSION = 1

EVENT_TYPES = ("session_started", "pair_proposed", "execution", "control", "feedback", "hit_mark",
               "demonstration", "learner_state", "session_paused", "session_resumed", "session_finished",
               "arm_status")

USAGE_MODALITIES: Tuple[str, ...] = ("guidance", "correction", "demonstration", "exploration", "speed",
                                     "fallback_save", "fallback_load")
"""The meta-modality uses counted from journals (the paper splits fallback into save and load)."""


# --------------------------------------------------------------------------------------------------
# Journals
# --------------------------------------------------------------------------------------------------

class JournalError(ValueError):
    """A journal is malformed; ``path``, ``line`` and ``column`` (1-based characters) say where."""

    def __init__(self, path: str, line: int, column: int, message: str):
        self.path, self.line, self.column = path, line, column
        where = path + (f", line {line}" if line else "") + (f", column {column}" if column else "")
        super().__init__(f"{where}: {message}")


@dataclass(eq=False)
class Participant:
    """One participant's session reduced to what the analysis needs.

    ``hits`` and ``marked``: bool arrays of shape (T, 2), row = trial 1..T, column = movement 1|2.
    ``usage``: modality -> int array (T,) of uses per trial (see the module docstring), or None when
    the source recorded only totals (simulate_study's summary); ``usage_totals``: modality -> uses.
    ``speed``: (T,) mean speed factor of the trial's non-replay executions (NaN if none).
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

    def __post_init__(self) -> None:
        for m, per_trial in self.usage.items():
            if m not in self.usage_totals:
                if per_trial is None:
                    raise ValueError(f"{self.path}: no per-trial uses and no total for {m!r}")
                self.usage_totals[m] = int(np.sum(per_trial))


def _col(line: str, key: str) -> int:
    """1-based column of ``"key"`` in a JSON line (1 if absent), to point errors at the field."""
    i = line.find(f'"{key}"')
    return i + 1 if i >= 0 else 1


class _Line:
    """One parsed event with the text it came from, for errors that point at a field."""

    def __init__(self, path: str, lineno: int, text: str, ev: dict):
        self.path, self.lineno, self.text, self.ev = path, lineno, text, ev

    def fail(self, key: str, message: str) -> JournalError:
        return JournalError(self.path, self.lineno, _col(self.text, key), message)

    def get(self, key: str, kind: str, *, choices: Sequence = (), lo: float | None = None,
            hi: float | None = None, optional: bool = False):
        if key not in self.ev:
            if optional:
                return None
            raise self.fail(key, f"{self.ev.get('type')} event lacks the field '{key}'")
        v = self.ev[key]
        if kind == "bool":
            ok = isinstance(v, bool)
        elif kind == "int":
            ok = isinstance(v, int) and not isinstance(v, bool)
        elif kind == "number":
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
        elif kind == "str":
            ok = isinstance(v, str)
        elif kind == "pair":           # [bool, bool], one flag per movement
            ok = isinstance(v, list) and len(v) == 2 and all(isinstance(b, bool) for b in v)
        else:
            ok = True
        if not ok:
            raise self.fail(key, f"'{key}' must be {kind.replace('pair', 'a pair of booleans')}, got {v!r}")
        if choices and v not in choices:
            raise self.fail(key, f"'{key}' must be one of {list(choices)}, got {v!r}")
        if (lo is not None and v < lo) or (hi is not None and v > hi):
            raise self.fail(key, f"'{key}' = {v!r} is out of range [{lo}, {hi}]")
        return v


def _parse_lines(text: str, path: str) -> Tuple[List[_Line], List[str]]:
    lines: List[_Line] = []
    notes: List[str] = []
    raw_lines = text.split("\n")
    torn_tail = not text.endswith("\n")
    for i, raw in enumerate(raw_lines, 1):
        if not raw.strip():
            if i < len(raw_lines):
                raise JournalError(path, i, 1, "empty line inside the journal")
            continue
        try:
            ev = json.loads(raw)
        except json.JSONDecodeError as exc:
            if i == len(raw_lines) and torn_tail:
                # The writer fsyncs each line before acknowledging it, so a torn last line is an event
                # that nobody was told had been recorded; the writer itself drops it on reopening.
                notes.append(f"line {i}: torn last line (crash mid-write) ignored")
                continue
            raise JournalError(path, i, exc.colno, f"not valid JSON: {exc.msg}") from None
        if not isinstance(ev, dict):
            raise JournalError(path, i, 1, f"each line must be a JSON object, got {type(ev).__name__}")
        ln = _Line(path, i, raw, ev)
        if ev.get("v") != JOURNAL_VERSION:
            raise ln.fail("v", f"journal version {ev.get('v')!r}; this reader knows version {JOURNAL_VERSION}")
        seq = ln.get("seq", "int")
        if seq != len(lines):
            raise ln.fail("seq", f"seq {seq} where {len(lines)} was expected (lines lost or duplicated)")
        ln.get("t", "number")
        ln.get("type", "str", choices=EVENT_TYPES)
        ln.get("trial", "int", lo=0)
        lines.append(ln)
    return lines, notes


def participant_from_journal(text: str, path: str = "<journal>", *, initial_exploration: int = 2,
                             initial_speed: float = 1.0) -> Participant:
    """Reduce one journal's text (JSON lines, docs/contracts.md "Journal") to a :class:`Participant`.

    ``initial_exploration``: level 0..4 in effect before any change (the design's middle level), and
    ``initial_speed``: speed factor before any change (dimensionless, 1 = generated speed), both used
    only when the journal's first ``learner_state`` (trial 0) does not state them.
    Raises :class:`JournalError` naming ``path``, line and column on malformed input.
    """
    lines, notes = _parse_lines(text, path)
    starts = [ln for ln in lines if ln.ev["type"] == "session_started"]
    if not starts:
        raise JournalError(path, 1, 1, "no session_started event: cannot tell participant and group")
    first = starts[0]
    pid = first.get("participant", "str")
    group = first.get("group", "int", choices=(1, 2))
    trials = first.get("trials", "int", lo=1)
    for ln in starts[1:]:
        for key, want in (("participant", pid), ("group", group), ("trials", trials)):
            if ln.ev.get(key) != want:
                raise ln.fail(key, f"session_started says {key}={ln.ev.get(key)!r}, line {first.lineno} "
                                   f"said {want!r}")

    hits = np.zeros((trials, 2), bool)
    marked = np.zeros((trials, 2), bool)
    out_hits = np.zeros((trials, 2), bool)
    out_marked = np.zeros((trials, 2), bool)
    usage = {m: np.zeros(trials, int) for m in USAGE_MODALITIES}
    speed_sum = np.zeros(trials)
    speed_n = np.zeros(trials, int)
    explo_at_pair: Dict[int, int] = {}
    explo_end: Dict[int, int] = {}     # level after the last event of each trial (number) seen
    # The session journals its settings with the learner state before the first trial; that beats
    # the caller's defaults, which only matter for journals without it.
    for ln in lines:
        if ln.ev["type"] == "learner_state" and ln.ev["trial"] == 0:
            e0 = ln.get("exploration", "number", lo=0, hi=4, optional=True)
            s0 = ln.get("speed", "number", lo=0.0, optional=True)
            initial_exploration = int(e0) if e0 is not None else initial_exploration
            initial_speed = float(s0) if s0 is not None else initial_speed
            break
    explo, speed = int(initial_exploration), float(initial_speed)
    feedback_trials = set()
    finished = False

    def trial_of(ln: _Line, before_first: bool = False) -> int:
        # ``before_first``: a control used before the first pair was proposed (trial 0) belongs to
        # trial 1, the first one it can affect.
        k = ln.ev["trial"]
        if before_first and k == 0:
            k = 1
        if not 1 <= k <= trials:
            raise ln.fail("trial", f"{ln.ev['type']} event in trial {k}; the session has trials 1..{trials}")
        return k - 1

    for ln in lines:
        ev, typ = ln.ev, ln.ev["type"]
        if typ == "hit_mark":
            k = trial_of(ln)
            m = ln.get("movement", "int", choices=(1, 2)) - 1
            hits[k, m] = ln.get("hit", "bool")
            marked[k, m] = True
        elif typ == "execution":
            k = trial_of(ln)
            m = ln.get("movement", "int", choices=(1, 2)) - 1
            replay = ln.get("replay", "bool")
            s = ln.get("speed", "number", lo=0.0)
            outcome = ev.get("outcome")
            if not replay and ev.get("ok", True) is not False:
                speed_sum[k] += s
                speed_n[k] += 1
                if outcome is not None:
                    if not isinstance(outcome, dict) or not isinstance(outcome.get("hit"), bool):
                        raise ln.fail("outcome", f"'outcome' must be an object with a boolean 'hit', got {outcome!r}")
                    out_hits[k, m] = outcome["hit"]
                    out_marked[k, m] = True
        elif typ == "feedback":
            k = trial_of(ln)
            feedback_trials.add(k)
            ln.get("preference", "str", choices=("none", "first", "second", "both"))
            for key, mod in (("guidance", "guidance"), ("correction", "correction"),
                             ("save_fallback", "fallback_save")):
                flags = ln.get(key, "pair", optional=True) or [False, False]
                usage[mod][k] += int(flags[0]) + int(flags[1])
        elif typ == "demonstration":
            usage["demonstration"][trial_of(ln, True)] += 1
        elif typ == "pair_proposed":
            if ev["trial"] >= 1:
                explo_at_pair[trial_of(ln)] = explo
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
        elif typ == "session_finished":
            finished = True
        explo_end[ev["trial"]] = explo           # keyed by the trial number, 0 = before the first

    exploration = np.empty(trials)
    level = float(explo_end.get(0, int(initial_exploration)))
    for k in range(trials):
        exploration[k] = explo_at_pair.get(k, level)
        level = explo_end.get(k + 1, level)

    if marked.any():
        source = "hit_mark"
    elif out_marked.any():
        source, hits, marked = "execution outcome", out_hits, out_marked
    else:
        source = "none"
    n_fb = len(feedback_trials)
    if not finished:
        notes.append(f"session not finished ({n_fb} of {trials} trials with feedback)")
    unmarked = int((~marked[:n_fb]).sum()) if n_fb else 0
    if unmarked:
        notes.append(f"{unmarked} movement(s) of the completed trials without a hit mark (counted as misses)")
    with np.errstate(invalid="ignore", divide="ignore"):
        spd = np.where(speed_n > 0, speed_sum / np.maximum(speed_n, 1), np.nan)
    return Participant(pid, group, path, trials, hits, marked, n_fb, finished, usage, spd, exploration,
                       source, notes)


# --------------------------------------------------------------------------------------------------
# Hits
# --------------------------------------------------------------------------------------------------

def first_hit_movement(p: Participant) -> int:
    """Index 1..2T of the first hit movement (m = 2 (trial-1) + movement); 2T + 1 if it never hit."""
    flat = p.hits.reshape(-1)
    idx = np.flatnonzero(flat)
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


@dataclass(frozen=True)
class Summary:
    """n, mean, sample SD (ddof = 1; NaN for n < 2), median, min, max of a sample."""
    n: int
    mean: float
    sd: float
    median: float
    min: float
    max: float


def describe(values: Sequence[float]) -> Summary:
    """:class:`Summary` of ``values`` (NaN fields for an empty sample)."""
    a = np.asarray(values, float)
    if a.size == 0:
        return Summary(0, *(math.nan,) * 5)
    sd = float(np.std(a, ddof=1)) if a.size > 1 else math.nan
    return Summary(int(a.size), float(a.mean()), sd, float(np.median(a)), float(a.min()), float(a.max()))


# --------------------------------------------------------------------------------------------------
# Two groups: Wilcoxon-Mann-Whitney
# --------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class GroupComparison:
    """Wilcoxon-Mann-Whitney comparison of x (group 1) and y (group 2), two-sided.

    ``u``: U statistic of x (scipy's). ``z``: normal score with tie correction, no continuity
    correction, > 0 when x tends to be larger. ``p_asymptotic``: its p-value.
    ``p_scipy_exact``: scipy's exact p (method='exact'), which treats the data as if untied.
    ``p_permutation``: permutation test of the same U (scipy.stats.permutation_test), which handles
    ties; ``permutation_exact`` says whether every relabelling was enumerated (otherwise
    ``n_resamples`` random ones, seeded, with a 99 % Clopper-Pearson interval ``p_permutation_ci``).
    """
    n_x: int
    n_y: int
    u: float
    z: float
    p_asymptotic: float
    p_scipy_exact: float
    ties: bool
    p_permutation: float
    permutation_exact: bool
    n_resamples: int
    p_permutation_ci: Tuple[float, float]


def _mann_whitney_u(x: np.ndarray, y: np.ndarray, axis: int = -1) -> np.ndarray:
    # U of the first sample by its definition, #(x > y) + #(x == y) / 2 over all pairs: the statistic
    # scipy.stats.mannwhitneyu returns (the tests check they agree), computed for a whole batch of
    # resamples at once; scipy 1.10's rankdata(axis=...) loops in Python and would take 10 s per test.
    x, y = np.moveaxis(x, axis, -1)[..., :, None], np.moveaxis(y, axis, -1)[..., None, :]
    return (x > y).sum(axis=(-2, -1)) + 0.5 * (x == y).sum(axis=(-2, -1))


def compare_groups(x: Sequence[float], y: Sequence[float], *, exact_limit: int = 200_000,
                   n_resamples: int = 100_000, seed: int = 0) -> GroupComparison:
    """Compare samples ``x`` and ``y`` (two-sided) by Mann-Whitney U three ways (see the class).

    ``exact_limit``: enumerate all C(n_x + n_y, n_x) relabellings when there are at most this many,
    else draw ``n_resamples`` random ones with ``seed``.
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size < 1 or y.size < 1:
        raise ValueError("each group needs at least one value")
    mw_exact = stats.mannwhitneyu(x, y, alternative="two-sided", method="exact")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)     # all values tied: Z and its p are NaN
        mw_asym = stats.mannwhitneyu(x, y, alternative="two-sided", method="asymptotic", use_continuity=False)
    u = float(mw_exact.statistic)
    centre = x.size * y.size / 2.0
    p_asym = float(mw_asym.pvalue)
    z = float(np.sign(u - centre) * stats.norm.isf(p_asym / 2.0)) if p_asym == p_asym else math.nan
    ties = np.unique(np.concatenate([x, y])).size < x.size + y.size
    n_total = math.comb(x.size + y.size, x.size)
    exact = n_total <= exact_limit
    res = stats.permutation_test((x, y), _mann_whitney_u, permutation_type="independent", vectorized=True,
                                 n_resamples=np.inf if exact else n_resamples, batch=10_000,
                                 alternative="two-sided", random_state=seed)
    p = float(res.pvalue)
    if exact:
        ci = (p, p)
    else:
        # scipy's two-sided p is 2 (k + 1) / (n + 1), k = resamples at least as extreme on the rarer
        # side; the interval is that of the Monte Carlo error on k / n, doubled like the p-value.
        k = max(int(round(min(p, 1.0) / 2.0 * (n_resamples + 1))) - 1, 0)
        lo, hi = stats.binomtest(min(k, n_resamples), n_resamples).proportion_ci(0.99, method="exact")
        ci = (float(min(1.0, 2 * lo)), float(min(1.0, 2 * hi)))
    return GroupComparison(int(x.size), int(y.size), u, z, p_asym, float(mw_exact.pvalue), bool(ties), p,
                           exact, int(n_total if exact else n_resamples), ci)


@dataclass(frozen=True)
class KruskalResult:
    """Kruskal-Wallis H (chi-square with ``df`` degrees of freedom, tie-corrected) over ``n`` values."""
    h: float
    df: int
    n: int
    p: float


def kruskal_groups(groups: Mapping[int, Sequence[float]]) -> KruskalResult:
    """Asymptotic Kruskal-Wallis test across ``groups`` (group -> values), scipy.stats.kruskal."""
    samples = [np.asarray(v, float) for _, v in sorted(groups.items()) if len(v)]
    if len(samples) < 2:
        raise ValueError("Kruskal-Wallis needs at least two non-empty groups")
    n = int(sum(s.size for s in samples))
    if np.unique(np.concatenate(samples)).size == 1:
        return KruskalResult(math.nan, len(samples) - 1, n, math.nan)     # all answers equal: no test
    r = stats.kruskal(*samples)
    return KruskalResult(float(r.statistic), len(samples) - 1, n, float(r.pvalue))


# --------------------------------------------------------------------------------------------------
# SUS
# --------------------------------------------------------------------------------------------------

def sus_score(items: Sequence[int]) -> float:
    """Brooke's SUS score 0..100 from the ten raw answers 1..5 (item order of the questionnaire).

    Odd items contribute answer - 1, even items 5 - answer; the sum (0..40) times 2.5.
    """
    a = [int(v) for v in items]
    if len(a) != 10 or any(not 1 <= v <= 5 for v in a):
        raise ValueError(f"SUS needs ten answers 1..5, got {list(items)!r}")
    return 2.5 * sum((v - 1) if i % 2 == 0 else (5 - v) for i, v in enumerate(a))


def holm(pvalues: Sequence[float]) -> np.ndarray:
    """Holm's step-down adjusted p-values (same order as given), capped at 1."""
    p = np.asarray(pvalues, float)
    order = np.argsort(p, kind="stable")
    m = p.size
    adj = np.maximum.accumulate((m - np.arange(m)) * p[order])
    out = np.empty(m)
    out[order] = np.minimum(adj, 1.0)
    return out


@dataclass(frozen=True)
class PairwiseResult:
    """Wilcoxon signed-rank comparison of modalities a and b over ``n`` participants.

    ``n_nonzero``: pairs with a non-zero difference (zeros are discarded, Wilcoxon's rule).
    ``w``: scipy's W = min(R+, R-). ``p``: exact sign-flip permutation test of R+
    (scipy.stats.permutation_test, all 2^n_nonzero flips; handles ties), ``p_holm`` Holm-adjusted over
    all pairs. ``median_diff``: median of a - b.
    """
    a: str
    b: str
    n: int
    n_nonzero: int
    w: float
    median_diff: float
    p: float
    p_holm: float


@dataclass(frozen=True)
class FriedmanResult:
    """Friedman chi-square over ``k`` modalities and ``n`` complete participants, plus post-hoc pairs."""
    modalities: Tuple[str, ...]
    chi2: float
    df: int
    n: int
    p: float
    pairs: Tuple[PairwiseResult, ...]


def friedman_with_posthoc(scores: Mapping[str, Mapping[str, float]], modalities: Sequence[str], *,
                          exact_limit: int = 2 ** 20, n_resamples: int = 100_000,
                          seed: int = 0) -> FriedmanResult:
    """Friedman test of ``scores`` (participant -> modality -> score) across ``modalities``, using the
    participants who scored all of them, then Wilcoxon signed-rank for every pair with Holm's
    correction. Needs at least three modalities and two complete participants.

    The signed-rank p-values enumerate all 2^n sign flips when 2^n <= ``exact_limit`` (n <= 20 by
    default, which covers the paper's 18), else ``n_resamples`` seeded random flips.
    """
    mods = tuple(modalities)
    if len(mods) < 3:
        raise ValueError("the Friedman test needs at least three modalities")
    complete = sorted(p for p, s in scores.items() if all(m in s for m in mods))
    if len(complete) < 2:
        raise ValueError(f"the Friedman test needs at least two participants who scored all of {list(mods)}")
    table = np.array([[scores[p][m] for m in mods] for p in complete], float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        fr = stats.friedmanchisquare(*table.T)
    raw = []
    for i in range(len(mods)):
        for j in range(i + 1, len(mods)):
            d = table[:, i] - table[:, j]
            nz = d[d != 0]
            if nz.size == 0:
                raw.append((mods[i], mods[j], 0, math.nan, 1.0))
                continue
            w = float(stats.wilcoxon(nz).statistic)
            # A sign flip keeps every |d| in its place, so the ranks of |d| are those of the data and
            # only the signs vary: R+ = sum of ranks where d > 0.
            ranks = stats.rankdata(np.abs(nz))

            def r_plus(d: np.ndarray, axis: int = -1, ranks: np.ndarray = ranks) -> np.ndarray:
                return np.sum(ranks * (np.moveaxis(d, axis, -1) > 0), axis=-1)

            exact = 2 ** nz.size <= exact_limit
            perm = stats.permutation_test((nz,), r_plus, permutation_type="samples", vectorized=True,
                                          n_resamples=np.inf if exact else n_resamples, batch=65_536,
                                          alternative="two-sided", random_state=seed)
            raw.append((mods[i], mods[j], int(nz.size), w, float(perm.pvalue)))
    adj = holm([r[4] for r in raw])
    pairs = []
    for (a, b, nn, w, p), pa in zip(raw, adj):
        i, j = mods.index(a), mods.index(b)
        pairs.append(PairwiseResult(a, b, len(complete), nn, w, float(np.median(table[:, i] - table[:, j])),
                                    p, float(pa)))
    return FriedmanResult(mods, float(fr.statistic), len(mods) - 1, len(complete), float(fr.pvalue), tuple(pairs))


# --------------------------------------------------------------------------------------------------
# Ranking and usage
# --------------------------------------------------------------------------------------------------

def ranking_distribution(ranks: Mapping[str, Sequence[int]], positions: int) -> Dict[str, np.ndarray]:
    """modality -> (positions,) percentage of its rankings at position 1..``positions`` (each row sums
    to 100, or is all zero for a modality nobody ranked). ``ranks``: modality -> list of ranks given."""
    out = {}
    for m, rs in ranks.items():
        counts = np.bincount(np.asarray(rs, int) - 1, minlength=positions)[:positions].astype(float)
        out[m] = 100.0 * counts / counts.sum() if counts.sum() else counts
    return out


@dataclass(frozen=True)
class UsageFrequency:
    """Modality usage over participants: ``participants_pct`` (used at least once, % of participants),
    ``interactions_pct`` (% of all meta-modality uses), ``uses`` (total count), ``n_participants``."""
    participants_pct: Dict[str, float]
    interactions_pct: Dict[str, float]
    uses: Dict[str, int]
    n_participants: int


def usage_frequency(ps: Sequence[Participant], modalities: Sequence[str] = USAGE_MODALITIES) -> UsageFrequency:
    """Both of the paper's usage measures over ``ps`` (normally Group 2)."""
    uses = {m: int(sum(p.usage_totals[m] for p in ps)) for m in modalities}
    total = sum(uses.values())
    n = len(ps)
    part = {m: (100.0 * sum(1 for p in ps if p.usage_totals[m] > 0) / n if n else math.nan) for m in modalities}
    inter = {m: (100.0 * uses[m] / total if total else math.nan) for m in modalities}
    return UsageFrequency(part, inter, uses, n)


@dataclass(frozen=True)
class CorrelationResult:
    """Spearman's rho between ``variable`` per trial and hits per trial (0..2), over ``n`` trials;
    ``note`` says why rho is NaN when it is."""
    variable: str
    n: int
    rho: float
    p: float
    note: str = ""


def usage_correlations(ps: Sequence[Participant], modalities: Sequence[str] = USAGE_MODALITIES
                       ) -> List[CorrelationResult]:
    """Spearman correlations over all completed trials of ``ps`` pooled: uses of each modality in the
    trial, and the speed factor and exploration level in effect, against the trial's hit movements.

    Trials of one participant are not independent, so the p-values are optimistic (as in the paper).
    A constant variable gives rho = p = NaN.
    """
    rows_hits: List[float] = []
    cols: Dict[str, Optional[List[float]]] = {m: [] for m in modalities}
    cols["speed factor"], cols["exploration level"] = [], []
    for p in ps:
        k = p.feedback_trials
        rows_hits.extend(p.hits[:k].sum(axis=1).tolist())
        for m in modalities:
            if p.usage[m] is None or cols[m] is None:
                cols[m] = None                  # one participant without per-trial uses spoils the pool
            else:
                cols[m].extend(p.usage[m][:k].tolist())
        cols["speed factor"].extend(p.speed[:k].tolist())
        cols["exploration level"].extend(p.exploration[:k].tolist())
    y = np.asarray(rows_hits, float)
    out = []
    for name, xs in cols.items():
        if xs is None:
            out.append(CorrelationResult(name, 0, math.nan, math.nan, "per-trial uses not recorded"))
            continue
        x = np.asarray(xs, float)
        ok = np.isfinite(x)
        if ok.sum() < 3:
            out.append(CorrelationResult(name, int(ok.sum()), math.nan, math.nan, "fewer than 3 trials"))
            continue
        if np.ptp(x[ok]) == 0 or np.ptp(y[ok]) == 0:
            out.append(CorrelationResult(name, int(ok.sum()), math.nan, math.nan, "no variation (variable or hits)"))
            continue
        r = stats.spearmanr(x[ok], y[ok])
        out.append(CorrelationResult(name, int(ok.sum()), float(r.correlation), float(r.pvalue)))
    return out

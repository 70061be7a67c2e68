"""The study's tests, as the paper's Results section reports them (effect sizes: ``analysis.effects``).

Pure functions over numbers, :class:`~jaco_teach.analysis.records.Participant` records and
questionnaire rows. Every statistic comes from ``scipy.stats``; the only procedure written here is
Holm's step-down adjustment, which SciPy 1.10 lacks (it is four lines and tested against a worked
example).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
from scipy import stats

from .records import USAGE_MODALITIES, Participant

__all__ = [
    "Summary", "describe", "GroupComparison", "compare_groups", "KruskalResult", "kruskal_groups",
    "sus_score", "FriedmanResult", "PairwiseResult", "friedman_with_posthoc", "holm",
    "ranking_distribution", "usage_frequency", "UsageFrequency", "CorrelationResult",
    "usage_correlations",
]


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
        # the speed in effect (the arm runs slower than asked where the joints' limits require it)
        cols["speed factor"].extend((p.speed if p.speed_effective is None else p.speed_effective)[:k].tolist())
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

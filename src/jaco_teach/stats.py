"""Sample statistics and the tests the study reports: one module for the simulated study
(``task.simulate``), the analysis and the power analysis (effect sizes: ``analysis.effects``).

Pure functions over numbers; numpy and scipy only, nothing else of the package, so that every layer may
use it. Every test statistic comes from ``scipy.stats``; the only procedure written here is Holm's
step-down adjustment, which SciPy 1.10 lacks (it is four lines and tested against a worked example).

One rule for undefined figures: a statistic that a sample cannot give is NaN, never a number that
looks measured: the SD of one value (:func:`sample_sd`), the normal score Z of two groups whose values
are all tied (:func:`compare_groups`), Kruskal-Wallis over equal answers.

First-hit coding (design.md, "Counting as the paper counts"): index 1..2T of the first movement that
sank the ball (movement m of trial k is 2(k-1)+m); a participant who never hits is coded 2T+1 (81 for
40 trials). Per trial: 1..T, never = T+1 (41).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import asdict, dataclass
from typing import Dict, Mapping, Sequence, Tuple

import numpy as np
from scipy import stats

__all__ = [
    "sample_sd", "Summary", "describe", "first_hit", "GroupComparison", "compare_groups", "compare",
    "KruskalResult", "kruskal_groups", "sus_score", "FriedmanResult", "PairwiseResult",
    "friedman_with_posthoc", "holm", "ranking_distribution", "summary_dict",
]


def sample_sd(values: Sequence[float]) -> float:
    """Sample standard deviation (ddof = 1, Bessel's correction) of ``values``, in their unit.

    NaN for fewer than two values: the sample SD divides by n - 1, so one value gives no estimate of
    the spread at all, and 0.0 would claim that the values agree perfectly (a report would print
    "SD 0.00" as if it had been measured). NaN prints as "nan" and stays NaN through any arithmetic, so
    the gap cannot turn into a figure unnoticed.
    """
    a = np.asarray(values, float)
    return float(np.std(a, ddof=1)) if a.size > 1 else math.nan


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
    return Summary(int(a.size), float(a.mean()), sample_sd(a), float(np.median(a)), float(a.min()), float(a.max()))


def first_hit(hits: Sequence[bool], never: int) -> int:
    """1-based index of the first True in ``hits``, or ``never`` when there is none."""
    idx = np.flatnonzero(np.asarray(hits, dtype=bool))
    return int(idx[0]) + 1 if idx.size else int(never)


# --------------------------------------------------------------------------------------------------
# Two groups: Wilcoxon-Mann-Whitney
# --------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class GroupComparison:
    """Wilcoxon-Mann-Whitney comparison of x (group 1) and y (group 2), two-sided.

    ``u``: U statistic of x (scipy's). ``z``: normal score with tie correction, no continuity
    correction, > 0 when x tends to be larger (NaN when every value is tied: the normal approximation
    then has no variance). ``p_asymptotic``: its p-value.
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


def _z_score(u: float, x: np.ndarray, y: np.ndarray) -> float:
    # (U - n1 n2 / 2) / sd(U) with the tie-corrected variance, the Z a paper reports; computed from U
    # itself rather than back from the p-value, which loses digits where p is tiny.
    n1, n2 = x.size, y.size
    n = n1 + n2
    _, counts = np.unique(np.concatenate([x, y]), return_counts=True)
    var = n1 * n2 / 12.0 * ((n + 1) - np.sum(counts ** 3 - counts) / (n * (n - 1))) if n > 1 else 0.0
    return float((u - n1 * n2 / 2.0) / np.sqrt(var)) if var > 0 else math.nan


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
    p_asym = float(mw_asym.pvalue)
    z = _z_score(u, x, y)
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
        with warnings.catch_warnings():
            # scipy's Clopper-Pearson root search evaluates the binomial pdf at p = 0 on its way and
            # warns "divide by zero" for any k >= 1; the interval it returns is right (tests/test_analysis_stats.py).
            warnings.simplefilter("ignore", RuntimeWarning)
            lo, hi = stats.binomtest(min(k, n_resamples), n_resamples).proportion_ci(0.99, method="exact")
        ci = (float(min(1.0, 2 * lo)), float(min(1.0, 2 * hi)))
    return GroupComparison(int(x.size), int(y.size), u, z, p_asym, float(mw_exact.pvalue), bool(ties), p,
                           exact, int(n_total if exact else n_resamples), ci)


def compare(x: Sequence[float], y: Sequence[float], *, n_resamples: int = 20000, seed: int = 0) -> dict:
    """:func:`compare_groups` of x against y as the simulated study's summary.json records it: ``U``,
    ``Z``, ``p_exact_mwu`` (scipy's exact, ties ignored), ``p_asymptotic_tie_corrected``,
    ``p_permutation`` (exact when there are at most ``n_resamples`` relabellings, else Monte Carlo with
    ``n_resamples`` seeded ones) and ``p_permutation_method`` saying which."""
    r = compare_groups(x, y, exact_limit=n_resamples, n_resamples=n_resamples, seed=seed)
    method = "exact" if r.permutation_exact else f"monte carlo ({n_resamples} resamples, seed {seed})"
    return {"U": r.u, "Z": r.z, "p_exact_mwu": r.p_scipy_exact, "p_asymptotic_tie_corrected": r.p_asymptotic,
            "p_permutation": r.p_permutation, "p_permutation_method": method}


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


def summary_dict(values: Sequence[float]) -> dict:
    """:func:`describe` as a plain dict (n, mean, sd, median, min, max), for JSON records."""
    return asdict(describe(values))

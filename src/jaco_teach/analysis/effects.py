"""Effect sizes and confidence intervals, all from ``scipy.stats.bootstrap``.

- Two groups: Cliff's delta, ``delta = P(X > Y) - P(X < Y)`` over all pairs (ties count half each
  way), in [-1, 1]; > 0 when x tends to be larger. For two independent samples it equals the
  rank-biserial correlation ``r = 2 U / (n_x n_y) - 1`` of the Mann-Whitney U of x, so the report
  names it once as "Cliff's delta (= rank-biserial r)".
- Paired samples (the SUS pairs): the matched-pairs rank-biserial correlation
  ``r = (R+ - R-) / (R+ + R-)`` of the Wilcoxon signed-rank test, zero differences discarded.
- One sample: the mean and the median.

Intervals are bootstrap intervals (``scipy.stats.bootstrap``; the groups resampled independently,
the pairs together), BCa by default. BCa is undefined when the resampled statistic is degenerate (all
values equal, or every pair ordered the same way), and scipy then returns NaN; the interval then falls
back to the percentile method and :attr:`Interval.method` says so. Every interval is seeded.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Callable, Sequence, Tuple

import numpy as np
from scipy import stats

__all__ = ["Interval", "cliffs_delta", "cliffs_delta_ci", "paired_rank_biserial",
           "paired_rank_biserial_ci", "mean_ci", "median_ci", "DEFAULT_RESAMPLES"]

DEFAULT_RESAMPLES = 9999
"""Bootstrap resamples per interval (odd, so percentile ends fall on a resample)."""


@dataclass(frozen=True)
class Interval:
    """An estimate with its confidence interval [low, high] at ``confidence`` (0.95 = 95 %).

    ``method``: 'BCa', 'percentile' (BCa degenerate, see the module docstring), or 'none' (too few
    values for a bootstrap: low = high = NaN). ``n``: values (or pairs) it is computed from.
    """
    estimate: float
    low: float
    high: float
    confidence: float
    method: str
    n: int
    n_resamples: int


def cliffs_delta(x: np.ndarray, y: np.ndarray, axis: int = -1) -> np.ndarray:
    """Cliff's delta of x against y along ``axis`` (vectorised over the other axes):
    ``mean(sign(x_i - y_j))`` over all pairs, in [-1, 1]."""
    x = np.moveaxis(np.asarray(x, float), axis, -1)[..., :, None]
    y = np.moveaxis(np.asarray(y, float), axis, -1)[..., None, :]
    return np.mean(np.sign(x - y), axis=(-2, -1))


def _bootstrap(data: Tuple[np.ndarray, ...], statistic: Callable, estimate: float, *, paired: bool,
               confidence: float, n_resamples: int, seed: int, n: int) -> Interval:
    def run(method: str):
        with warnings.catch_warnings():
            # scipy warns (DegenerateDataWarning, RuntimeWarning) exactly when BCa is undefined; the
            # NaN it returns is handled below.
            warnings.simplefilter("ignore")
            return stats.bootstrap(data, statistic, vectorized=True, paired=paired, confidence_level=confidence,
                                   n_resamples=n_resamples, method=method, random_state=seed,
                                   batch=max(1, 2_000_000 // max(1, np.prod([d.size for d in data]))))
    res, method = run("BCa"), "BCa"
    lo, hi = res.confidence_interval
    if not (math.isfinite(lo) and math.isfinite(hi)):
        res, method = run("percentile"), "percentile"
        lo, hi = res.confidence_interval
    return Interval(float(estimate), float(lo), float(hi), confidence, method, n, n_resamples)


def _none(estimate: float, confidence: float, n: int) -> Interval:
    return Interval(float(estimate), math.nan, math.nan, confidence, "none", n, 0)


def cliffs_delta_ci(x: Sequence[float], y: Sequence[float], *, confidence: float = 0.95,
                    n_resamples: int = DEFAULT_RESAMPLES, seed: int = 0) -> Interval:
    """Cliff's delta of ``x`` against ``y`` with a bootstrap interval (each group resampled on its
    own). Needs at least two values per group for an interval (else method 'none')."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size < 1 or y.size < 1:
        raise ValueError("each group needs at least one value")
    est = float(cliffs_delta(x, y))
    if x.size < 2 or y.size < 2:
        return _none(est, confidence, x.size + y.size)
    return _bootstrap((x, y), cliffs_delta, est, paired=False, confidence=confidence,
                      n_resamples=n_resamples, seed=seed, n=x.size + y.size)


def paired_rank_biserial(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
    """Matched-pairs rank-biserial correlation of a - b along ``axis``: (R+ - R-) / (R+ + R-) over the
    ranks of |a - b| (zero differences dropped); 0 when every difference is zero."""
    d = np.moveaxis(np.asarray(a, float) - np.asarray(b, float), axis, -1)
    ad = np.abs(d)
    nz = ad > 0
    # Midranks of |d| among the non-zero differences by counting (rank = #smaller + (#equal + 1) / 2),
    # vectorised over resamples: scipy 1.10's rankdata(axis=...) loops in Python, 1 s per interval.
    a_i, a_j = ad[..., :, None], ad[..., None, :]
    other = nz[..., None, :]
    smaller = ((a_j < a_i) & other).sum(axis=-1)
    equal = ((a_j == a_i) & other).sum(axis=-1)
    ranks = np.where(nz, smaller + (equal + 1) / 2.0, 0.0)
    total = ranks.sum(axis=-1)
    signed = (ranks * np.sign(d)).sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, signed / np.where(total > 0, total, 1.0), 0.0)


def paired_rank_biserial_ci(a: Sequence[float], b: Sequence[float], *, confidence: float = 0.95,
                            n_resamples: int = DEFAULT_RESAMPLES, seed: int = 0) -> Interval:
    """:func:`paired_rank_biserial` of pairs (a_i, b_i) with a bootstrap interval over the pairs."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape or a.ndim != 1:
        raise ValueError(f"paired samples need equal 1-d shapes, got {a.shape} and {b.shape}")
    est = float(paired_rank_biserial(a, b))
    if a.size < 2:
        return _none(est, confidence, a.size)
    return _bootstrap((a, b), paired_rank_biserial, est, paired=True, confidence=confidence,
                      n_resamples=n_resamples, seed=seed, n=a.size)


def _one_sample(values: Sequence[float], fn: Callable, confidence: float, n_resamples: int,
                seed: int) -> Interval:
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return _none(math.nan, confidence, 0)
    est = float(fn(v, axis=-1))
    if v.size < 2:
        return _none(est, confidence, 1)
    return _bootstrap((v,), fn, est, paired=False, confidence=confidence, n_resamples=n_resamples,
                      seed=seed, n=v.size)


def mean_ci(values: Sequence[float], *, confidence: float = 0.95, n_resamples: int = DEFAULT_RESAMPLES,
            seed: int = 0) -> Interval:
    """Mean of the finite ``values`` with a bootstrap interval (NaNs are left out and not counted)."""
    return _one_sample(values, np.mean, confidence, n_resamples, seed)


def median_ci(values: Sequence[float], *, confidence: float = 0.95, n_resamples: int = DEFAULT_RESAMPLES,
              seed: int = 0) -> Interval:
    """Median of the finite ``values`` with a bootstrap interval (NaNs are left out and not counted)."""
    return _one_sample(values, np.median, confidence, n_resamples, seed)

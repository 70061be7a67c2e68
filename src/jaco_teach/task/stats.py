"""Group comparisons as the paper makes them, and first-hit counting (design.md, "Counting as the
paper counts").

First hit per movement: index 1..2T of the first movement that sank the ball (movement m of trial k is
2(k-1)+m); a participant who never hits is coded 2T+1 (81 for 40 trials). Per trial: 1..T, never = T+1
(41). Tests: scipy's exact Mann-Whitney U (which ignores ties) and a permutation test of the same U
statistic (scipy.stats.permutation_test, which handles ties), both two-sided.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
from scipy import stats


def first_hit(hits: Sequence[bool], never: int) -> int:
    """1-based index of the first True in ``hits``, or ``never`` when there is none."""
    idx = np.flatnonzero(np.asarray(hits, dtype=bool))
    return int(idx[0]) + 1 if idx.size else int(never)


def describe(x: Sequence[float]) -> dict:
    """Mean, SD (ddof 1), median, min, max of ``x``."""
    a = np.asarray(x, dtype=float)
    return {"n": int(a.size), "mean": float(a.mean()), "sd": float(a.std(ddof=1)) if a.size > 1 else 0.0,
            "median": float(np.median(a)), "min": float(a.min()), "max": float(a.max())}


def _u(x, y, axis=-1):
    # Mann-Whitney U of x against y, vectorised over resamples (ranks with ties averaged).
    xy = np.concatenate([x, y], axis=axis)
    r = stats.rankdata(xy, axis=axis)
    n1 = x.shape[axis]
    return np.sum(np.take(r, np.arange(n1), axis=axis), axis=axis) - n1 * (n1 + 1) / 2.0


def compare(x: Sequence[float], y: Sequence[float], *, n_resamples: int = 20000, seed: int = 0) -> dict:
    """Two-sided tests of x against y: exact Mann-Whitney (scipy, ties ignored), its normal
    approximation with tie correction (the Z a paper reports), and a permutation test of U.

    The permutation test is exact when the number of distinct splits is at most ``n_resamples``,
    else Monte Carlo with ``n_resamples`` seeded resamples (``p_permutation_method`` says which).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    exact = stats.mannwhitneyu(x, y, alternative="two-sided", method="exact")
    asym = stats.mannwhitneyu(x, y, alternative="two-sided", method="asymptotic", use_continuity=False)
    n1, n2 = x.size, y.size
    allr = stats.rankdata(np.concatenate([x, y]))
    _, counts = np.unique(allr, return_counts=True)
    n = n1 + n2
    var = n1 * n2 / 12.0 * ((n + 1) - np.sum(counts ** 3 - counts) / (n * (n - 1)))
    z = float((exact.statistic - n1 * n2 / 2.0) / np.sqrt(var)) if var > 0 else 0.0
    perm = stats.permutation_test((x, y), _u, permutation_type="independent", alternative="two-sided",
                                  n_resamples=n_resamples, vectorized=True, random_state=seed)
    from math import comb
    method = "exact" if comb(n, n1) <= n_resamples else f"monte carlo ({n_resamples} resamples, seed {seed})"
    return {"U": float(exact.statistic), "Z": z, "p_exact_mwu": float(exact.pvalue),
            "p_asymptotic_tie_corrected": float(asym.pvalue), "p_permutation": float(perm.pvalue),
            "p_permutation_method": method}

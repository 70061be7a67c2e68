"""Textbook cases for jaco_teach.stats: every expected value is worked by hand or by an exhaustive
enumeration written here, never by calling the function under test."""
import itertools
import math

import numpy as np
import pytest

from jaco_teach import stats as A


# ---------------------------------------------------------------------------------------- SUS

def test_sus_extremes_and_neutral():
    # Brooke's rule: odd items contribute answer-1, even items 5-answer; sum x 2.5.
    assert A.sus_score([5, 1] * 5) == 100.0          # best answer everywhere: 10 x 4 x 2.5
    assert A.sus_score([1, 5] * 5) == 0.0
    assert A.sus_score([3] * 10) == 50.0             # 10 x 2 x 2.5


def test_sus_worked_example():
    # answers        4 1 4 2 5 1 4 2 4 2
    # contributions  3 4 3 3 4 4 3 3 3 3  -> 33 x 2.5 = 82.5
    assert A.sus_score([4, 1, 4, 2, 5, 1, 4, 2, 4, 2]) == 82.5
    # all "agree" (4): odd 3 each = 15, even 1 each = 5 -> 20 x 2.5 = 50: agreeing with everything is neutral
    assert A.sus_score([4] * 10) == 50.0


@pytest.mark.parametrize("bad", [[3] * 9, [3] * 11, [0] + [3] * 9, [6] + [3] * 9])
def test_sus_refuses_bad_answers(bad):
    with pytest.raises(ValueError):
        A.sus_score(bad)


# ------------------------------------------------------------------------- Mann-Whitney / permutation

def _midranks(values):
    s = sorted(values)
    return {v: (s.index(v) + 1 + len(s) - s[::-1].index(v)) / 2 for v in s}


def _enumerated_two_sided(x, y):
    """Exact conditional p of U (two-sided = 2 min(P(U<=u), P(U>=u)), as scipy defines it), by
    enumerating every split of the pooled data."""
    pooled = list(x) + list(y)
    r = _midranks(pooled)
    n1 = len(x)
    u_obs = sum(r[v] for v in x) - n1 * (n1 + 1) / 2
    us = []
    for idx in itertools.combinations(range(len(pooled)), n1):
        us.append(sum(r[pooled[i]] for i in idx) - n1 * (n1 + 1) / 2)
    us = np.array(us)
    lo = np.mean(us <= u_obs + 1e-9)
    hi = np.mean(us >= u_obs - 1e-9)
    return u_obs, min(1.0, 2 * min(lo, hi))


def test_mwu_without_ties_matches_the_table():
    # x entirely below y (3 vs 3): U = 0; one split in C(6,3) = 20 is as extreme on each side -> p = 0.1
    r = A.compare_groups([1, 2, 3], [4, 5, 6])
    assert r.u == 0.0
    assert r.p_scipy_exact == pytest.approx(0.1)
    assert r.p_permutation == pytest.approx(0.1)
    assert r.permutation_exact and not r.ties
    assert r.z < 0


def test_mwu_with_ties_worked_by_hand():
    # pooled 2,0,1 | 4,1,1 -> midranks 0:1, 1:3, 2:5, 4:6; R(x) = 9, U = 3.
    # Rank sums of all 20 triples: 7 (3x), 9 (4x), 10 (3x), 11 (3x), 12 (4x), 14 (3x):
    # P(R <= 9) = 7/20, P(R >= 9) = 17/20 -> p = 0.70.
    r = A.compare_groups([2, 0, 1], [4, 1, 1])
    assert r.u == 3.0 and r.ties
    assert r.p_permutation == pytest.approx(0.70)


def test_permutation_equals_enumeration_where_scipy_exact_is_wrong():
    # Heavy ties (never-hit codes, zero hits): scipy's exact p treats the data as untied.
    x = [9, 9, 9, 6, 9, 3]
    y = [2, 9, 5, 4, 3, 2, 8]
    u, p = _enumerated_two_sided(x, y)
    r = A.compare_groups(x, y)
    assert r.u == u
    assert r.permutation_exact and r.n_resamples == math.comb(13, 6)
    assert r.p_permutation == pytest.approx(p, abs=1e-12)
    assert abs(r.p_scipy_exact - p) > 1e-3      # the reason for the permutation test


def test_monte_carlo_path_is_seeded_and_brackets_the_exact_value():
    x = [9, 9, 9, 6, 9, 3]
    y = [2, 9, 5, 4, 3, 2, 8]
    _, p = _enumerated_two_sided(x, y)
    a = A.compare_groups(x, y, exact_limit=100, n_resamples=20_000, seed=3)
    b = A.compare_groups(x, y, exact_limit=100, n_resamples=20_000, seed=3)
    assert not a.permutation_exact and a.n_resamples == 20_000
    assert a.p_permutation == b.p_permutation
    assert a.p_permutation_ci[0] <= p <= a.p_permutation_ci[1]


def test_monte_carlo_interval_is_clopper_pearson_and_warns_nothing():
    # Groups apart, so few resamples are as extreme (k >= 1, small): scipy's exact interval warned
    # "divide by zero" on every such study of simulate_study. The interval must still be the
    # Clopper-Pearson one, here from the beta quantiles, doubled like the p-value.
    import warnings
    from scipy.stats import beta
    x = [1, 2, 3, 4, 5, 6, 7, 3, 4, 5]
    y = [v + 3.5 for v in x]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = A.compare_groups(x, y, exact_limit=100, n_resamples=20_000, seed=1)
    n = r.n_resamples
    k = max(int(round(r.p_permutation / 2.0 * (n + 1))) - 1, 0)
    assert k >= 1
    lo = beta.ppf(0.005, k, n - k + 1)
    hi = beta.ppf(0.995, k + 1, n - k)
    assert r.p_permutation_ci == pytest.approx((2 * lo, 2 * hi), rel=1e-6)


def test_z_sign_and_tie_corrected_value():
    # x = 5..8 above y = 1..4: U(x) = 16 = n1 n2, Z > 0. Without ties the normal score
    # is (U - n1 n2 / 2) / sqrt(n1 n2 (N+1) / 12) = 8 / sqrt(16 * 9 / 12) = 8 / sqrt(12).
    r = A.compare_groups([5, 6, 7, 8], [1, 2, 3, 4])
    assert r.u == 16.0
    assert r.z == pytest.approx(8 / math.sqrt(12))


# ---------------------------------------------------------------------------- Kruskal-Wallis

def test_kruskal_without_ties():
    # H = 12 / (N (N+1)) sum R_i^2 / n_i - 3 (N+1) = 12/42 (36/3 + 225/3) - 21 = 3.857142...
    r = A.kruskal_groups({1: [1, 2, 3], 2: [4, 5, 6]})
    assert r.h == pytest.approx(27 / 7)
    assert r.df == 1 and r.n == 6
    assert r.p == pytest.approx(math.erfc(math.sqrt(r.h / 2)))   # chi2(1) survival function


def test_kruskal_with_ties_is_corrected():
    # pooled 3,2,4 | 5,4,4: ranks 2->1, 3->2, 4->4 (x3), 5->6; R1 = 7, R2 = 14
    # H = 12/42 (49/3 + 196/3) - 21 = 7/3; tie correction 1 - (27-3)/(216-6) = 31/35 -> H = 7/3 * 35/31
    r = A.kruskal_groups({1: [3, 2, 4], 2: [5, 4, 4]})
    assert r.h == pytest.approx(7 / 3 * 35 / 31)


# ------------------------------------------------------------------------------- Friedman, Holm

def test_holm_worked_example():
    # sorted 0.005, 0.01, 0.03, 0.04 -> x4, x3, x2, x1 = 0.02, 0.03, 0.06, 0.04 -> monotone 0.02 0.03 0.06 0.06
    assert A.holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert A.holm([0.5, 0.6]) == pytest.approx([1.0, 1.0])        # capped at 1


def test_friedman_by_hand():
    # Within-participant ranks of a, b, c: p1 1 2 3, p2 1 2 3, p3 1 3 2, p4 1 2 3 -> R = 4, 9, 11
    # chi2 = 12 / (n k (k+1)) sum R^2 - 3 n (k+1) = 12/48 (16 + 81 + 121) - 48 = 6.5
    scores = {"p1": {"a": 10, "b": 20, "c": 30}, "p2": {"a": 5, "b": 6, "c": 7},
              "p3": {"a": 1, "b": 9, "c": 8}, "p4": {"a": 0, "b": 50, "c": 60},
              "p5": {"a": 1, "b": 2}}                                     # incomplete: left out
    r = A.friedman_with_posthoc(scores, ["a", "b", "c"])
    assert r.n == 4 and r.df == 2
    assert r.chi2 == pytest.approx(6.5)
    assert r.p == pytest.approx(math.exp(-6.5 / 2))                      # chi2(2) survival: e^(-x/2)
    ab = next(q for q in r.pairs if (q.a, q.b) == ("a", "b"))
    # a - b all negative with distinct |d| (10, 1, 8, 50): R+ = 0; P(R+ <= 0) = 1/16 -> p = 2/16
    assert ab.p == pytest.approx(0.125) and ab.n_nonzero == 4
    assert [q.p_holm for q in r.pairs] == pytest.approx(list(A.holm([q.p for q in r.pairs])))


def test_signed_rank_with_zeros_and_ties_by_enumeration():
    # differences a - b: 0 (dropped), 2, 2, -1, 3 -> |d| ranks 1 (the 1), 2.5, 2.5, 4; R+ = 9
    scores = {f"p{i}": {"a": a, "b": b, "c": 0} for i, (a, b) in enumerate([(5, 5), (4, 2), (6, 4), (1, 2), (7, 4)])}
    r = A.friedman_with_posthoc(scores, ["a", "b", "c"])
    ab = next(q for q in r.pairs if (q.a, q.b) == ("a", "b"))
    ranks, signs = [2.5, 2.5, 1.0, 4.0], [1, 1, 0, 1]
    obs = sum(rk for rk, s in zip(ranks, signs) if s)
    dist = [sum(rk for rk, s in zip(ranks, flips) if s) for flips in itertools.product([0, 1], repeat=4)]
    p = min(1.0, 2 * min(np.mean(np.array(dist) <= obs), np.mean(np.array(dist) >= obs)))
    assert ab.n_nonzero == 4
    assert ab.p == pytest.approx(p)


def test_friedman_needs_three_modalities_and_two_people():
    with pytest.raises(ValueError):
        A.friedman_with_posthoc({"p": {"a": 1, "b": 2}}, ["a", "b"])
    with pytest.raises(ValueError):
        A.friedman_with_posthoc({"p": {"a": 1, "b": 2, "c": 3}}, ["a", "b", "c"])


# ---------------------------------------------------------------------------- ranking, describe

def test_ranking_distribution_rows_sum_to_100():
    d = A.ranking_distribution({"guidance": [1, 1, 2], "speed": [3]}, 3)
    assert d["guidance"] == pytest.approx([200 / 3, 100 / 3, 0])
    assert d["speed"] == pytest.approx([0, 0, 100])


def test_describe_uses_the_sample_sd():
    s = A.describe([6, 9, 3])
    assert (s.n, s.mean, s.sd, s.median) == (3, 6.0, 3.0, 6.0)
    assert math.isnan(A.describe([4]).sd)


def test_batched_u_is_scipys_u():
    from scipy import stats
    rng = np.random.default_rng(5)
    x = rng.integers(0, 6, size=(50, 7)).astype(float)       # many ties
    y = rng.integers(0, 6, size=(50, 9)).astype(float)
    ours = A._mann_whitney_u(x, y, axis=-1)
    assert ours == pytest.approx([stats.mannwhitneyu(a, b).statistic for a, b in zip(x, y)])


def test_all_values_equal_gives_no_test_instead_of_a_crash():
    r = A.compare_groups([81, 81, 81], [81, 81])            # nobody ever hit
    assert r.p_permutation == 1.0 and math.isnan(r.z)
    k = A.kruskal_groups({1: [3, 3], 2: [3, 3]})
    assert math.isnan(k.h) and math.isnan(k.p) and k.n == 4

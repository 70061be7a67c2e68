"""PIBB^2 rules re-derived by hand (docs/learner.md, "PIBB^2, exactly as implemented")."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from jaco_teach.learning import pibb
from jaco_teach.learning.errors import FeedbackError
from jaco_teach.learning.feedback import Feedback, Kind, Preference, pair_rewards, validate_feedback
from jaco_teach.learning.settings import PibbConfig

CFG = PibbConfig()
PAPER = PibbConfig(spare_latest_guidance=True)
P, G, C, D = int(Kind.PREFERENCE), int(Kind.GUIDANCE), int(Kind.CORRECTION), int(Kind.DEMONSTRATION)


def rewards_of(pref, **marks):
    r, k = pair_rewards(validate_feedback(Feedback(pref, **marks)), CFG)
    return r.tolist(), k.tolist()


def test_four_way_preference_rewards():
    assert rewards_of(Preference.BOTH)[0] == [100, 100]
    assert rewards_of(Preference.FIRST)[0] == [100, -100]
    assert rewards_of(Preference.SECOND)[0] == [-100, 100]
    assert rewards_of(Preference.NONE)[0] == [-100, -100]
    assert rewards_of("second")[0] == [-100, 100]


def test_marks_change_rewards_and_kinds():
    assert rewards_of(Preference.FIRST, guidance=(True, False), correction=(False, True)) == \
        ([150, -150], [G, C])
    assert rewards_of(Preference.BOTH, save_fallback=(False, True)) == ([100, 150], [P, G])
    assert rewards_of(Preference.NONE, correction=(True, True)) == ([-150, -150], [C, C])


@pytest.mark.parametrize("pref,marks,match", [
    (Preference.SECOND, {"guidance": (True, False)}, "guidance on movement 1"),
    (Preference.NONE, {"guidance": (False, True)}, "guidance on movement 2"),
    (Preference.FIRST, {"correction": (True, False)}, "correction on movement 1"),
    (Preference.BOTH, {"correction": (False, True)}, "correction on movement 2"),
    (Preference.SECOND, {"save_fallback": (True, False)}, "fallback"),
    (Preference.FIRST, {"guidance": (1, 0)}, "booleans"),
    (Preference.FIRST, {"guidance": (True,)}, "pair"),
    ("sideways", {}, "unknown preference"),
    (None, {}, "unknown preference"),
])
def test_contradicting_or_malformed_marks_are_refused(pref, marks, match):
    with pytest.raises(FeedbackError, match=match):
        validate_feedback(Feedback(pref, **marks))


def test_worked_guidance_update_to_1e12():
    # Past pair: first preferred -> rewards [100, -100]. New pair: first preferred and marked as
    # guidance -> [150, -100]. The new guidance decays every past non-correction reward by 0.9 * 0.5:
    # [45, -45]. Kept rewards [45, -45, 150, -100]: min -100, range 250; eliteness [10, 10, 13, 10]:
    # r_n = [-10 * (1 - 145/250), -10 * (1 - 55/250), -13 * 0, -10 * 1] = [-4.2, -7.8, 0, -10].
    past = pibb.decay_past_rewards(np.array([100.0, -100.0]), np.array([P, P]), np.array([G, P]), CFG)
    assert past.tolist() == pytest.approx([45.0, -45.0], abs=1e-12)
    R = np.concatenate([past, [150.0, -100.0]])
    K = np.array([P, P, G, P])
    rn = pibb.normalise_rewards(R, pibb.eliteness(K, CFG))
    np.testing.assert_allclose(rn, [-4.2, -7.8, 0.0, -10.0], rtol=0, atol=1e-12)
    e = [math.exp(-4.2), math.exp(-7.8), 1.0, math.exp(-10.0)]
    expected = [x / sum(e) for x in e]
    W = np.array([[1.0, 0.0], [0.0, 1.0], [2.0, 2.0], [-1.0, 3.0]])
    w, mean = pibb.update(W, R, K, CFG)
    np.testing.assert_allclose(w, expected, rtol=0, atol=1e-12)
    hand = [expected[0] * 1 + expected[2] * 2 - expected[3], expected[1] + expected[2] * 2 + 3 * expected[3]]
    np.testing.assert_allclose(mean, hand, rtol=0, atol=1e-12)


def test_correction_and_latest_guidance_are_exempt_from_decay():
    # The paper's rule (spare_latest_guidance, config/learner_paper.yaml).
    # Kinds: old guidance, correction, preference, latest guidance. New pair without guidance.
    r = np.array([150.0, -150.0, 100.0, 150.0])
    k = np.array([G, C, P, G])
    out = pibb.decay_past_rewards(r, k, np.array([P, P]), PAPER)
    assert out.tolist() == pytest.approx([135.0, -150.0, 90.0, 150.0], abs=1e-12)


def test_shipped_rule_spares_only_corrections():
    # Shipped (spare_latest_guidance: false): the latest guidance sample decays like the rest.
    assert CFG.spare_latest_guidance is False
    r = np.array([150.0, -150.0, 100.0, 150.0])
    k = np.array([G, C, P, G])
    out = pibb.decay_past_rewards(r, k, np.array([P, P]), CFG)
    assert out.tolist() == pytest.approx([135.0, -150.0, 90.0, 135.0], abs=1e-12)


def test_new_guidance_ends_the_previous_exemption_and_halves_the_past():
    r = np.array([150.0, -150.0, 100.0, -100.0])
    k = np.array([G, C, P, P])
    # guidance and preference samples: * 0.9 * 0.5; correction untouched (under either rule)
    for cfg in (PAPER, CFG):
        out = pibb.decay_past_rewards(r, k, np.array([P, G]), cfg)
        assert out.tolist() == pytest.approx([67.5, -150.0, 45.0, -45.0], abs=1e-12)


def test_demonstration_sample_decays_like_a_preference():
    out = pibb.decay_past_rewards(np.array([100.0]), np.array([D]), np.array([P, P]), CFG)
    assert out.tolist() == pytest.approx([90.0])


def test_equal_rewards_give_equal_weights():
    rn = pibb.normalise_rewards(np.array([5.0, 5.0, 5.0]), np.array([10.0, 13.0, 10.0]))
    assert rn.tolist() == [0.0, 0.0, 0.0]
    assert pibb.sample_weights(rn).tolist() == pytest.approx([1 / 3] * 3)


kinds_st = st.sampled_from([P, G, C, D])


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.floats(-1e4, 1e4, allow_nan=False), kinds_st), min_size=1, max_size=60),
       st.integers(1, 8), st.randoms(use_true_random=False))
def test_weights_sum_to_one_and_mean_stays_in_the_hull(rows, dim, rnd):
    R = np.array([r for r, _ in rows])
    K = np.array([k for _, k in rows])
    W = np.array([[rnd.uniform(-5, 5) for _ in range(dim)] for _ in rows])
    w, mean = pibb.update(W, R, K, CFG)
    assert np.all(np.isfinite(w)) and np.all(np.isfinite(mean))
    assert np.all(w >= 0)
    assert w.sum() == pytest.approx(1.0, abs=1e-12)
    assert np.all(mean >= W.min(axis=0) - 1e-9) and np.all(mean <= W.max(axis=0) + 1e-9)
    # among samples of equal eliteness, a higher reward never gets a smaller weight
    h = pibb.eliteness(K, CFG)
    for i in range(len(R)):
        same = (h == h[i]) & (R < R[i])
        assert np.all(w[same] <= w[i] + 1e-15)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.floats(-1e4, 1e4, allow_nan=False), kinds_st), min_size=0, max_size=40),
       st.lists(kinds_st, min_size=2, max_size=2))
def test_decay_never_grows_a_reward(rows, new):
    R = np.array([r for r, _ in rows], dtype=float)
    K = np.array([k for _, k in rows], dtype=int)
    for cfg in (CFG, PAPER):
        out = pibb.decay_past_rewards(R, K, np.array(new), cfg)
        assert np.all(np.abs(out) <= np.abs(R) + 1e-12)
        assert np.all(out[K == C] == R[K == C])

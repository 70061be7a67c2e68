"""The bounded history (pibb.history; not in the paper, whose rule keeps every sample: 'all')."""
from dataclasses import replace

import numpy as np
import pytest

from jaco_teach.config import ConfigError
from jaco_teach.learning import pibb
from jaco_teach.task.learner_factory import default_parts
from jaco_teach.learning.feedback import Feedback, Kind, Preference
from jaco_teach.learning.learner import Learner
from jaco_teach.learning.settings import LearnerConfig, PibbConfig


def _history(n=30, seed=0):
    rng = np.random.default_rng(seed)
    W = rng.standard_normal((n, 4))
    R = rng.choice([100.0, -100.0, 150.0, -150.0], n) * 0.9 ** np.arange(n)[::-1]
    K = np.where(R > 120, Kind.GUIDANCE, np.where(R < -120, Kind.CORRECTION, Kind.PREFERENCE)).astype(np.int64)
    return W, R, K


def test_all_is_the_papers_update():
    W, R, K = _history()
    cfg = PibbConfig()
    assert cfg.history == "all"
    w2, R2, K2, weights, mean = pibb.bounded_update(W, R, K, cfg)
    ref_w, ref_mean = pibb.update(W, R, K, cfg)
    np.testing.assert_array_equal(weights, ref_w)
    np.testing.assert_array_equal(mean, ref_mean)
    assert w2.shape == W.shape


def test_count_keeps_the_newest_samples_only():
    W, R, K = _history()
    cfg = PibbConfig(history="count", history_size=8)
    w2, R2, K2, weights, mean = pibb.bounded_update(W, R, K, cfg)
    np.testing.assert_array_equal(w2, W[-8:])
    np.testing.assert_array_equal(R2, R[-8:])
    ref_w, ref_mean = pibb.update(W[-8:], R[-8:], K[-8:], cfg)
    np.testing.assert_array_equal(mean, ref_mean)
    assert weights.sum() == pytest.approx(1.0)


def test_share_drops_samples_without_weight_but_keeps_corrections_and_the_new_pair():
    W, R, K = _history(40, seed=3)
    cfg = PibbConfig(history="share", history_min_share=1e-3)
    full_w, _ = pibb.update(W, R, K, cfg)
    w2, R2, K2, weights, mean = pibb.bounded_update(W, R, K, cfg)
    keep = (full_w >= 1e-3) | (K == Kind.CORRECTION)
    keep[-2:] = True
    assert not keep.all()                      # the case is not trivial
    np.testing.assert_array_equal(w2, W[keep])
    np.testing.assert_array_equal(K2, K[keep])
    ref_w, ref_mean = pibb.update(W[keep], R[keep], K[keep], cfg)
    np.testing.assert_array_equal(weights, ref_w)
    np.testing.assert_array_equal(mean, ref_mean)


@pytest.mark.parametrize("mode", ["count", "share"])
def test_a_learner_with_a_bounded_history_stays_bounded_and_resumes(mode):
    parts = default_parts()
    cfg = replace(parts.config, pibb=replace(parts.config.pibb, history=mode, history_size=10))
    lr = Learner(cfg, parts.model, parts.checker, 9, initial_mean=parts.initial_mean.copy())
    rng = np.random.default_rng(1)
    for _ in range(30):
        p = lr.propose_pair()
        pref = [Preference.FIRST, Preference.SECOND, Preference.BOTH, Preference.NONE][rng.integers(4)]
        res = lr.give_feedback(p.pair_id, Feedback(pref))
        assert res.n_samples == lr.rewards.size == lr.samples.shape[0] == lr.kinds.size
        assert res.weights.sum() == pytest.approx(1.0)
        if mode == "count":
            assert lr.rewards.size <= 10
    assert lr.rewards.size < 60
    again = Learner.from_json(lr.to_json(), parts.model, parts.checker)
    assert again.to_json() == lr.to_json() and again.cfg.pibb.history == mode


@pytest.mark.parametrize("d,match", [
    ({"pibb": {"history": "recent"}}, "history"),
    ({"pibb": {"history_size": 1}}, "history_size"),
    ({"pibb": {"history_min_share": 0.0}}, "history_min_share"),
])
def test_bad_history_settings_are_refused(d, match):
    with pytest.raises(ConfigError, match=match):
        LearnerConfig.from_dict(d)

"""The adapted exploration shape (learning/shape.py), re-derived by hand and inside the learner."""
import json
import math
from dataclasses import replace

import numpy as np
import pytest

from jaco_teach.learning import shape
from jaco_teach.learning.errors import StateError
from jaco_teach.task.learner_factory import default_parts
from jaco_teach.learning.feedback import Feedback, Preference
from jaco_teach.learning.learner import Learner


@pytest.fixture(scope="module")
def parts():
    return default_parts()


def _learner(parts, seed, shape_rate=None):
    cfg = parts.config
    if shape_rate is not None:
        cfg = replace(cfg, exploration=replace(cfg.exploration, shape_rate=shape_rate))
    return Learner(cfg, parts.model, parts.checker, seed, initial_mean=parts.initial_mean.copy())


def test_path_and_shape_worked_by_hand():
    # c_path = 0.1: sqrt(0.1 * 1.9) = sqrt(0.19); scale 0.25 -> step / 0.5.
    p = shape.advance_path(np.array([1.0, 0.0]), np.array([0.0, 0.5]), 0.25, 0.1)
    np.testing.assert_allclose(p, [0.9, math.sqrt(0.19)], rtol=0, atol=1e-15)
    # (1 - 0.2) diag(1, 3) + 0.2 p p^T, then rescaled to Sigma0's trace 4 (Sigma0 = diag(2, 2)).
    sigma0 = np.diag([2.0, 2.0])
    s = shape.adapt_shape(np.diag([1.0, 3.0]), np.array([1.0, 2.0]), 0.2, sigma0, 0.0)
    raw = np.array([[0.8 + 0.2, 0.4], [0.4, 2.4 + 0.8]])
    np.testing.assert_allclose(s, raw * (4.0 / 4.2), rtol=0, atol=1e-15)
    assert np.trace(s) == pytest.approx(4.0, rel=1e-15)
    # With a floor of 0.1: 0.9 of that plus 0.1 Sigma0, still at trace 4.
    s = shape.adapt_shape(np.diag([1.0, 3.0]), np.array([1.0, 2.0]), 0.2, sigma0, 0.1)
    np.testing.assert_allclose(s, 0.9 * raw * (4.0 / 4.2) + 0.1 * sigma0, rtol=0, atol=1e-15)
    assert np.trace(s) == pytest.approx(4.0, rel=1e-15)
    # No step and no memory: the shape only shrinks towards its old self, at the same trace.
    s2, p2 = shape.shape_update(np.diag([1.0, 3.0]), np.zeros(2), np.zeros(2), 1.0, 0.2, 0.1, sigma0, 0.0)
    np.testing.assert_allclose(s2, np.diag([1.0, 3.0]), rtol=0, atol=1e-15)
    assert not p2.any()


def test_the_floor_keeps_a_long_session_positive_definite():
    # A path far longer than the shape's spread, every update, squeezes every other direction by
    # (1 - c) trace / (c |p|^2) per update: without the floor the shape turns singular within a few
    # dozen updates (a session would then refuse every feedback); with it, no eigenvalue falls below
    # floor * Sigma0's smallest, however long the session.
    rng = np.random.default_rng(3)
    a = rng.standard_normal((6, 6))
    sigma0 = a @ a.T + 0.1 * np.eye(6)
    lam0 = np.linalg.eigvalsh(sigma0)[0]
    path = 1e3 * np.sqrt(np.trace(sigma0)) * np.eye(6)[0]
    bare, floored = sigma0.copy(), sigma0.copy()
    for _ in range(200):
        bare = shape.adapt_shape(bare, path, 0.2, sigma0, 0.0)
        floored = shape.adapt_shape(floored, path, 0.2, sigma0, 0.01)
    assert np.linalg.eigvalsh(bare)[0] < 1e-12 * lam0              # the failure the floor is for
    assert np.linalg.eigvalsh(floored)[0] >= 0.01 * lam0 * (1 - 1e-9)
    np.linalg.cholesky(floored)
    assert np.trace(floored) == pytest.approx(np.trace(sigma0), rel=1e-12)


def test_one_update_adapts_the_shape_to_the_mean_step(parts):
    lr = _learner(parts, 12)
    ex = parts.config.exploration
    assert lr.shape is None and ex.shape_rate > 0            # shipped: adapts, starting from Sigma0
    sigma0 = lr.chol0 @ lr.chol0.T
    before, scale = lr.mean.copy(), lr.exploration_scale()
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, Feedback(Preference.FIRST))
    step = lr.mean - before
    path = math.sqrt(ex.path_rate * (2 - ex.path_rate)) * step / math.sqrt(scale)
    sym = 0.5 * (sigma0 + sigma0.T)
    want = (1 - ex.shape_rate) * sym + ex.shape_rate * np.outer(path, path)
    want *= np.trace(sigma0) / np.trace(want)
    want = (1 - ex.shape_floor) * want + ex.shape_floor * sym
    np.testing.assert_allclose(lr.path, path, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(lr.shape, want, rtol=1e-10, atol=1e-15)
    assert np.array_equal(lr.shape, lr.shape.T)
    # The size is still the paper's: the draws' total variance is levels * 0.973^n * trace(Sigma0).
    c = lr.draw_chol()
    assert np.sum(c * c) == pytest.approx(lr.exploration_scale() * np.trace(sigma0), rel=1e-10)
    # Along the step the draws now spread more than Sigma0 would, at the same total.
    u = step / np.linalg.norm(step)
    assert u @ lr.shape @ u > u @ sigma0 @ u
    # And the next draws come from it.
    rng = np.random.Generator(np.random.PCG64())
    rng.bit_generator.state = lr.rng.bit_generator.state
    e = rng.standard_normal(parts.model.n_weights)
    mean = lr.mean.copy()
    nxt = lr.propose_pair()
    if nxt.redraws == (0, 0):
        np.testing.assert_allclose(nxt.weights[0], mean + c @ e, rtol=0, atol=1e-12)


def test_the_total_spread_still_decreases_at_every_update(parts):
    lr = _learner(parts, 5)
    totals = []
    for pref in (Preference.FIRST, Preference.SECOND, Preference.FIRST, Preference.BOTH, Preference.NONE):
        c = lr.draw_chol()
        totals.append(float(np.sum(c * c)))
        p = lr.propose_pair()
        lr.give_feedback(p.pair_id, Feedback(pref))
    assert all(b < a for a, b in zip(totals, totals[1:]))


def test_shape_rate_zero_is_the_papers_fixed_shape(parts):
    lr = _learner(parts, 5, shape_rate=0.0)
    for pref in (Preference.FIRST, Preference.SECOND, Preference.FIRST):
        p = lr.propose_pair()
        lr.give_feedback(p.pair_id, Feedback(pref))
        assert lr.shape is None
        np.testing.assert_array_equal(lr.draw_chol(), lr.chol0 * math.sqrt(lr.exploration_scale()))


def test_a_demonstration_and_a_fallback_load_forget_the_shape(parts):
    lr = _learner(parts, 6)
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, Feedback(Preference.FIRST, save_fallback=(True, False)))
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, Feedback(Preference.SECOND))
    assert lr.shape is not None and lr.path.any()
    lr.load_fallback()
    assert lr.shape is None and not lr.path.any()
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, Feedback(Preference.FIRST))
    assert lr.shape is not None
    t, q, _ = parts.model.trajectory(parts.initial_mean)
    lr.demonstrate(t, q)
    assert lr.shape is None and not lr.path.any()


def test_an_adapted_state_round_trips_and_resumes_bit_for_bit(parts):
    lr = _learner(parts, 9)
    for pref in (Preference.FIRST, Preference.SECOND, Preference.FIRST):
        p = lr.propose_pair()
        lr.give_feedback(p.pair_id, Feedback(pref))
    back = Learner.from_json(lr.to_json(), parts.model, parts.checker)
    assert back.to_json() == lr.to_json()
    np.testing.assert_array_equal(back.draw_chol(), lr.draw_chol())
    a, b = lr.propose_pair(), back.propose_pair()
    np.testing.assert_array_equal(a.weights, b.weights)


@pytest.mark.parametrize("damage, words", [
    (lambda d: d.__setitem__("shape", [[1.0]]), "shape"),
    (lambda d: d["shape"][0].__setitem__(1, d["shape"][0][1] + 1e-3), "symmetric"),
    (lambda d: d.__setitem__("shape", (-np.eye(60)).tolist()), "positive definite"),
    (lambda d: d.__setitem__("path", [0.0] * 3), "path"),
    (lambda d: d.__setitem__("path", [float("nan")] * 60), "path"),
])
def test_a_damaged_shape_is_refused_by_name(parts, damage, words):
    lr = _learner(parts, 9)
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, Feedback(Preference.FIRST))
    d = json.loads(lr.to_json())
    damage(d)
    s = json.dumps(d)
    with pytest.raises(StateError, match=words):
        Learner.from_json(s, parts.model, parts.checker)


def test_the_shape_update_uses_the_scale_the_pair_was_drawn_at(parts):
    """A participant who moves the exploration slider while a pair awaits feedback changes the next
    draws, not how this pair's step is read: the step is normalised by the scale it was drawn at
    (shape.advance_path). Found by running the simulated study on the real Session (issue 14)."""
    a, b = _learner(parts, 21), _learner(parts, 21)
    for pref in (Preference.FIRST, Preference.SECOND, Preference.FIRST):
        pa, pb = a.propose_pair(), b.propose_pair()
        np.testing.assert_array_equal(pa.weights, pb.weights)
        b.set_exploration(4 if b.exploration != 4 else 0)  # moved before the feedback
        b.set_exploration(a.exploration)                  # and back: the draws stay the same
        b.set_exploration(0)
        a.give_feedback(pa.pair_id, Feedback(pref))
        b.give_feedback(pb.pair_id, Feedback(pref))
        np.testing.assert_array_equal(a.mean, b.mean)
        np.testing.assert_array_equal(a.shape, b.shape)
        b.set_exploration(a.exploration)


def test_a_pending_pair_keeps_its_scale_through_a_restart(parts):
    lr = _learner(parts, 22)
    p = lr.propose_pair()
    lr.set_exploration(0)
    back = Learner.from_json(lr.to_json(), parts.model, parts.checker)
    lr.give_feedback(p.pair_id, Feedback(Preference.FIRST))
    back.give_feedback(p.pair_id, Feedback(Preference.FIRST))
    assert back.to_json() == lr.to_json()
    d = json.loads(lr.to_json())
    d2 = json.loads(Learner.from_json(lr.to_json(), parts.model, parts.checker).to_json())
    assert d == d2


def test_a_bad_pending_scale_is_refused(parts):
    lr = _learner(parts, 23)
    lr.propose_pair()
    d = json.loads(lr.to_json())
    d["pending"]["scale"] = -1.0
    with pytest.raises(StateError, match="pending.scale"):
        Learner.from_json(json.dumps(d), parts.model, parts.checker)

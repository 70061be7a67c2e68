"""The Learner: worked updates through the real model, refusals that change nothing, demonstration and
fallback forgetting the past, exploration, speed, and lossless JSON round trips."""
import json
import math
from dataclasses import replace

import numpy as np
import pytest

from jaco_teach.learning.errors import FeedbackError, StateError
from jaco_teach.task.learner_factory import default_parts, make_learner, make_parts
from jaco_teach.learning.feedback import Feedback, Kind, Preference
from jaco_teach.learning.learner import Learner


@pytest.fixture(scope="module")
def parts():
    return default_parts()


@pytest.fixture
def learner(parts):
    return make_learner(7, parts)


def fb(pref, **kw):
    return Feedback(pref, **kw)


def test_proposed_pair_is_checked_and_stable_while_pending(learner, parts):
    p = learner.propose_pair()
    assert p.weights.shape == (2, parts.model.n_weights)
    for tr in p.trajectories:
        assert tr.q.shape == (parts.config.promp.n_steps, 6) and tr.qd.shape == tr.q.shape
        assert parts.checker.check(tr).ok
    again = learner.propose_pair()
    assert again.pair_id == p.pair_id and np.array_equal(again.weights, p.weights)
    for a, b in zip(again.trajectories, p.trajectories):
        assert np.array_equal(a.q, b.q) and np.array_equal(a.t, b.t)


@pytest.mark.parametrize("spare", [True, False])
def test_worked_updates_through_the_learner(parts, spare):
    # spare = the paper's rule (the latest guidance sample is spared from the decay); False is shipped.
    cfg = replace(parts.config, pibb=replace(parts.config.pibb, spare_latest_guidance=spare))
    learner = Learner(cfg, parts.model, parts.checker, seed=7, initial_mean=parts.initial_mean.copy())
    # Update 1: first preferred with guidance: rewards [150, -100], eliteness [13, 10] ->
    # r_n = [0, -10]; mean = (w1 + e^-10 w2) / (1 + e^-10).
    p1 = learner.propose_pair()
    res = learner.give_feedback(p1.pair_id, fb(Preference.FIRST, guidance=(True, False)))
    a = 1.0 / (1.0 + math.exp(-10.0))
    np.testing.assert_allclose(res.weights, [a, 1 - a], rtol=0, atol=1e-12)
    np.testing.assert_allclose(learner.mean, a * p1.weights[0] + (1 - a) * p1.weights[1], rtol=0, atol=1e-12)
    # Update 2: second preferred, first corrected: [-150, 100]. No new guidance. The other past sample
    # decays: -100 * 0.9 = -90. Spared, the guidance sample keeps 150: kept [150, -90, -150, 100], range
    # 300, eliteness [13, 10, 13, 10]: r_n = [0, -8, -13, -10/6]. Not spared it decays too, 135: range
    # 285, r_n = [0, -10 * 225/285, -13, -10 * 35/285].
    p2 = learner.propose_pair()
    res = learner.give_feedback(p2.pair_id, fb(Preference.SECOND, correction=(True, False)))
    g = 150 if spare else 135
    np.testing.assert_allclose(learner.rewards, [g, -90, -150, 100], rtol=0, atol=1e-12)
    assert learner.kinds.tolist() == [Kind.GUIDANCE, Kind.PREFERENCE, Kind.CORRECTION, Kind.PREFERENCE]
    rn = [0.0, -8.0, -13.0, -10.0 / 6.0] if spare else [0.0, -10.0 * 225 / 285, -13.0, -10.0 * 35 / 285]
    e = np.exp(rn)
    w = e / e.sum()
    np.testing.assert_allclose(res.weights, w, rtol=0, atol=1e-12)
    W = np.vstack([p1.weights, p2.weights])
    np.testing.assert_allclose(learner.mean, w @ W, rtol=0, atol=1e-12)
    assert learner.cov_scale == pytest.approx(0.973 ** 2, abs=1e-15)


def snapshot(learner):
    return learner.to_json()


def test_bad_calls_are_refused_and_change_nothing(learner):
    p = learner.propose_pair()
    before = snapshot(learner)
    bad = [
        (lambda: learner.give_feedback(p.pair_id + 1, fb(Preference.FIRST)), "not the pair"),
        (lambda: learner.give_feedback(True, fb(Preference.FIRST)), "integer"),
        (lambda: learner.give_feedback(p.pair_id, fb(Preference.SECOND, guidance=(True, False))), "contradicts"),
        (lambda: learner.give_feedback(p.pair_id, fb(Preference.FIRST, correction=(True, False))), "contradicts"),
        (lambda: learner.give_feedback(p.pair_id, fb("maybe")), "unknown preference"),
        (lambda: learner.give_feedback(p.pair_id, "first"), "Feedback"),
        (lambda: learner.set_exploration(5), "0..4"),
        (lambda: learner.set_exploration(-1), "0..4"),
        (lambda: learner.set_exploration(True), "0..4"),
        (lambda: learner.set_exploration(2.0), "0..4"),
        (lambda: learner.set_speed(float("nan")), "speed factor"),
        (lambda: learner.set_speed(3.0), "speed factor"),
        (lambda: learner.set_speed("fast"), "speed factor"),
        (lambda: learner.load_fallback(), "no fallback"),
        (lambda: learner.save_fallback(p.pair_id, 3), "1 or 2"),
        (lambda: learner.demonstrate(np.linspace(0, 1, 20), np.full((20, 6), np.nan)), "NaN"),
        (lambda: learner.demonstrate(np.linspace(0, 1, 20), np.zeros((20, 5))), "q \\(M, 6\\)"),
        (lambda: learner.demonstrate(np.zeros(20), np.zeros((20, 6))), "increasing"),
    ]
    for call, match in bad:
        with pytest.raises(FeedbackError, match=match):
            call()
        assert snapshot(learner) == before, match
    # A saved-fallback mark on the pending pair that the feedback then contradicts: refused too.
    learner.save_fallback(p.pair_id, 2)
    marked = snapshot(learner)
    with pytest.raises(FeedbackError, match="fallback"):
        learner.give_feedback(p.pair_id, fb(Preference.FIRST))
    assert snapshot(learner) == marked
    # Feedback for a pair that was already answered.
    learner.give_feedback(p.pair_id, fb(Preference.SECOND))
    after = snapshot(learner)
    with pytest.raises(FeedbackError, match="no pair is awaiting"):
        learner.give_feedback(p.pair_id, fb(Preference.SECOND))
    assert snapshot(learner) == after


def test_demonstration_fits_and_forgets_the_past(learner, parts):
    for _ in range(3):
        p = learner.propose_pair()
        learner.give_feedback(p.pair_id, fb(Preference.FIRST))
    assert learner.samples.shape[0] == 6
    # The path of the first movement shown, at an even pace (the movement as run may be slowed where a
    # joint meets its limit: a local time warp, not part of the path).
    ts, qs, _ = parts.model.trajectory(learner.propose_pair().weights[0])
    t = np.linspace(0.0, 4.0, 200)       # a slower human recording of the same path
    q = np.stack([np.interp(t, ts * 4.0 / ts[-1], qs[:, j]) for j in range(6)], axis=1)
    w = learner.demonstrate(t, q)
    assert np.array_equal(learner.mean, w)
    assert learner.pending_pair_id is None
    assert learner.samples.shape == (1, parts.model.n_weights) and learner.kinds.tolist() == [Kind.DEMONSTRATION]
    # The fit reproduces the demonstrated path.
    _, qf, _ = parts.model.trajectory(w)
    assert np.max(np.abs(qf - qs)) < 0.01
    # The paper's literal rule (config): nothing kept at all.
    cfg = replace(parts.config, pibb=replace(parts.config.pibb, keep_demonstration_sample=False))
    lit = Learner(cfg, parts.model, parts.checker, 1, initial_mean=parts.initial_mean.copy())
    p = lit.propose_pair()
    lit.give_feedback(p.pair_id, fb(Preference.BOTH))
    lit.demonstrate(t, q)
    assert lit.samples.shape[0] == 0 and lit.rewards.size == 0


def test_demonstration_that_is_unsafe_is_refused(learner, parts):
    shown = learner.propose_pair().trajectories[0]
    q = shown.q.copy()
    q[:, 1] = parts.arm.upper[1] + 0.2      # joint 2 beyond its limit all along
    before = snapshot(learner)
    with pytest.raises(FeedbackError, match="joint 2"):
        learner.demonstrate(shown.t, q)
    assert snapshot(learner) == before


def test_fallback_save_counts_as_guidance_and_load_acts_as_demonstration(learner):
    p = learner.propose_pair()
    res = learner.give_feedback(p.pair_id, fb(Preference.BOTH, save_fallback=(False, True)))
    assert res.saved_fallbacks == (0,) and learner.n_fallbacks() == 1
    assert learner.kinds[-1] == Kind.GUIDANCE and learner.rewards[-1] == 150.0
    p2 = learner.propose_pair()
    learner.save_fallback(p2.pair_id, 1)          # the API call, applied with the feedback
    learner.give_feedback(p2.pair_id, fb(Preference.FIRST))
    assert learner.n_fallbacks() == 2 and learner.kinds[-2] == Kind.GUIDANCE
    learner.propose_pair()
    w = learner.load_fallback(0)
    assert np.array_equal(w, p.weights[1]) and np.array_equal(learner.mean, p.weights[1])
    assert learner.samples.shape[0] == 1 and learner.pending_pair_id is None
    assert np.array_equal(learner.load_fallback(), p2.weights[0])
    with pytest.raises(FeedbackError, match="out of range"):
        learner.load_fallback(2)


@pytest.mark.parametrize("level", range(5))
def test_exploration_decreases_over_time_at_every_level(parts, level):
    # The paper's fixed shape Sigma0 (shape adaptation has its own tests in test_learning_shape.py) and
    # its fixed size (few rejected draws, so most pairs are the first draw).
    # The aim posterior off too: it centres and narrows the draws (test_learning_aim.py).
    cfg = replace(parts.config, exploration=replace(parts.config.exploration, shape_rate=0.0, spread="joint"),
                  aim=replace(parts.config.aim, enabled=False))
    lr = Learner(cfg, parts.model, parts.checker, 3, initial_mean=parts.initial_mean.copy())
    lr.set_exploration(level)
    scales, checked = [], 0
    for _ in range(10):
        rng = np.random.Generator(np.random.PCG64())
        rng.bit_generator.state = lr.rng.bit_generator.state
        mean = lr.mean.copy()
        p = lr.propose_pair()
        scales.append(lr.exploration_scale())
        if sum(p.redraws) <= parts.config.proposal.max_redraws:
            # proposal.mirrored with redraw: pair (the shipped defaults): every rejected candidate cost one
            # draw of a whole pair, so the pair shown is mean +- the (redraws + 1)-th draw, and the draws
            # really come from levels[level] * 0.973^n * Sigma0.
            for _ in range(sum(p.redraws) + 1):
                e = rng.standard_normal((1, parts.model.n_weights))
            expected = mean + np.vstack([e, -e]) @ (lr.chol0 * math.sqrt(scales[-1])).T
            np.testing.assert_allclose(p.weights, expected, rtol=0, atol=1e-12)
            checked += 1
        lr.give_feedback(p.pair_id, fb(Preference.NONE))
    assert checked >= 8
    assert all(b < a for a, b in zip(scales, scales[1:]))
    assert scales[-1] == pytest.approx(parts.config.exploration.levels[level] * 0.973 ** 9)
    # Draws themselves: the covariance that makes them shrinks at every step (checked on the factor).
    c0 = lr.chol0 * math.sqrt(scales[0])
    c5 = lr.chol0 * math.sqrt(scales[-1])
    assert np.linalg.norm(c5) < np.linalg.norm(c0)


def test_levels_order_the_spread(parts):
    spread = []
    for level in range(5):
        lr = make_learner(11, parts)
        lr.set_exploration(level)
        # same seed, same eps: the draws' distance to the mean scales with sqrt(level multiplier)
        eps = np.random.default_rng(0).standard_normal((50, parts.model.n_weights))
        chol = lr.chol0 * math.sqrt(lr.exploration_scale())
        spread.append(np.abs(eps @ chol.T).mean())
    assert all(b > a for a, b in zip(spread, spread[1:]))


def test_speed_factor_retimes_after_generation_and_clamps(parts):
    cfg = replace(parts.config, speed=replace(parts.config.speed, limit_policy="clamp"))
    learner = Learner(cfg, parts.model, parts.checker, 5, initial_mean=parts.initial_mean.copy())
    p = learner.propose_pair()
    base = p.trajectories[0]
    r = learner.set_speed(1.2)
    fast = learner.trajectories_for(p.weights)[0]
    # Applied after generation: time divided and velocities multiplied by the applied factor (1.2, or
    # less when that movement's joints cannot take 1.2, which the note then says).
    assert fast.requested_speed == 1.2 and fast.speed <= 1.2
    assert (fast.speed == 1.2) == (fast.note == "")
    np.testing.assert_allclose(fast.t * fast.speed, base.t * base.speed, rtol=1e-12)
    np.testing.assert_allclose(fast.qd / fast.speed, base.qd / base.speed, rtol=1e-12)
    assert r.requested == 1.2 and r.factor <= 1.2
    assert np.array_equal(fast.q, base.q)           # same path, only timing changes
    r = learner.set_speed(2.0)
    assert r.requested == 2.0 and r.factor < 2.0 and "limited to" in r.note and "velocity limit" in r.note
    for tr in learner.trajectories_for(p.weights):
        assert parts.checker.check(tr).ok
        assert np.all(np.abs(tr.qd) <= parts.checker.vmax + 1e-12)


def test_refuse_policy_refuses_a_speed_the_pending_pair_cannot_take(parts):
    # The fixed sigma: the refuse policy redraws until a draw keeps the limits at 1.3, which the shipped
    # world's task-space spread (1.5 x as wide there) seldom gives.
    cfg = replace(parts.config, speed=replace(parts.config.speed, limit_policy="refuse"),
                  exploration=replace(parts.config.exploration, spread="joint"))
    lr = Learner(cfg, parts.model, parts.checker, 5, initial_mean=parts.initial_mean.copy())
    p = lr.propose_pair()
    before = lr.to_json()
    with pytest.raises(FeedbackError, match="velocity"):
        lr.set_speed(2.0)
    assert lr.to_json() == before
    lr.give_feedback(p.pair_id, fb(Preference.FIRST))
    lr.set_speed(1.3)                    # no pending pair: accepted; later draws are redrawn until safe
    pair = lr.propose_pair()
    for tr in pair.trajectories:
        assert tr.speed == 1.3 and parts.checker.check(tr).ok


def run_sequence(lr):
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, fb(Preference.FIRST, guidance=(True, False), save_fallback=(True, False)))
    lr.set_exploration(4)
    lr.set_speed(1.1)
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, fb(Preference.NONE, correction=(False, True)))
    lr.load_fallback()
    p = lr.propose_pair()
    lr.save_fallback(p.pair_id, 2)
    return p


def test_json_round_trip_is_lossless(parts):
    lr = make_learner(21, parts)
    p = run_sequence(lr)
    s = lr.to_json()
    back = Learner.from_json(s, parts.model, parts.checker)
    assert back.to_json() == s
    # Resume bit for bit: same pending pair, then the same future.
    q1, q2 = lr.propose_pair(), back.propose_pair()
    assert q1.pair_id == q2.pair_id == p.pair_id and np.array_equal(q1.weights, q2.weights)
    for a, b in ((lr, q1), (back, q2)):
        a.give_feedback(b.pair_id, fb(Preference.SECOND))
    n1, n2 = lr.propose_pair(), back.propose_pair()
    assert np.array_equal(n1.weights, n2.weights)
    assert np.array_equal(lr.mean, back.mean) and lr.n_fallbacks() == back.n_fallbacks() == 2
    assert lr.to_json() == back.to_json()


def test_bad_states_are_refused(parts):
    lr = make_learner(2, parts)
    s = json.loads(lr.to_json())
    cases = [("not json", "valid JSON"), (json.dumps(dict(s, version=99)), "version"),
             (json.dumps({k: v for k, v in s.items() if k != "mean"}), "missing"),
             (json.dumps(dict(s, mean=s["mean"][:-1])), "shape"),
             (json.dumps(dict(s, exploration=9)), "exploration"),
             (json.dumps(dict(s, kinds=[7], rewards=[1.0], samples=[s["mean"]])), "kinds"),
             (json.dumps(dict(s, rng={"bit_generator": "PCG64"})), "random")]
    for text, match in cases:
        with pytest.raises(StateError, match=match):
            Learner.from_json(text, parts.model, parts.checker)


def test_a_model_of_other_parameters_is_refused(parts):
    other = make_parts(replace(parts.config, promp=replace(parts.config.promp, n_basis=8)), parts.task, parts.arm)
    with pytest.raises(StateError, match="basis"):
        Learner.from_json(make_learner(1, parts).to_json(), other.model, other.checker)
    with pytest.raises(ValueError, match="ProMP parameters"):
        Learner(parts.config, other.model, parts.checker, 1, initial_mean=other.initial_mean)

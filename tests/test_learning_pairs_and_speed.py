"""Mirrored pairs and the local speed limit (docs/learner.md, "Better than the paper"), each against
the first version's behaviour, which stays one setting away."""
import json
from dataclasses import replace

import numpy as np
import pytest

from jaco_teach.config import ConfigError
from jaco_teach.task.learner_factory import default_parts
from jaco_teach.learning.feedback import Feedback, Preference
from jaco_teach.learning.learner import Learner
from jaco_teach.learning.promp import retime, retime_within_limits, streamed_accelerations
from jaco_teach.learning.settings import LearnerConfig


@pytest.fixture(scope="module")
def parts():
    return default_parts()


def _learner(parts, seed, **changes):
    # The fixed sigma (spread: joint) and no aim posterior (it centres and narrows the pairs,
    # test_learning_aim.py): these tests are about pairs and timing, not the spread's size or centre.
    cfg = replace(parts.config, exploration=replace(parts.config.exploration, spread="joint"),
                  aim=replace(parts.config.aim, enabled=False))
    if "mirrored" in changes:
        cfg = replace(cfg, proposal=replace(cfg.proposal, mirrored=changes["mirrored"]))
    if "policy" in changes:
        cfg = replace(cfg, speed=replace(cfg.speed, limit_policy=changes["policy"]))
    return Learner(cfg, parts.model, parts.checker, seed, initial_mean=parts.initial_mean.copy())


def _clone_rng(lr):
    rng = np.random.Generator(np.random.PCG64())
    rng.bit_generator.state = lr.rng.bit_generator.state
    return rng


# ----------------------------------------------------------------------------- mirrored pairs
def test_shipped_config_draws_mirrored_pairs_and_keeps_the_local_policy(parts):
    assert parts.config.proposal.mirrored is True
    assert parts.config.speed.limit_policy == "local"


@pytest.mark.parametrize("mirrored", [True, False])
def test_pairs_are_mirrored_about_the_mean_or_two_independent_draws(parts, mirrored):
    lr = _learner(parts, 21, mirrored=mirrored)
    checked = 0
    for _ in range(16):
        rng = _clone_rng(lr)
        if mirrored:                       # one draw e: mean + e and mean - e
            e = rng.standard_normal((1, parts.model.n_weights))
            eps = np.vstack([e, -e])
        else:                              # two draws
            eps = rng.standard_normal((2, parts.model.n_weights))
        mean, chol = lr.mean.copy(), lr.draw_chol()
        p = lr.propose_pair()
        if p.redraws == (0, 0):
            np.testing.assert_allclose(p.weights, mean + eps @ chol.T, rtol=0, atol=1e-12)
            centred = np.allclose(p.weights.mean(axis=0), mean, rtol=0, atol=1e-12)
            assert centred == mirrored
            checked += 1
        lr.give_feedback(p.pair_id, Feedback(Preference.FIRST))
    assert checked >= 3


def test_a_redrawn_slot_of_a_mirrored_pair_still_passes_the_check(parts):
    # A high exploration level makes rejections common; every shown movement must still be safe.
    lr = _learner(parts, 4, mirrored=True)
    lr.set_exploration(4)
    redrawn = 0
    for _ in range(10):
        p = lr.propose_pair()
        redrawn += sum(p.redraws)
        for tr in p.trajectories:
            assert parts.checker.check(tr).ok
        lr.give_feedback(p.pair_id, Feedback(Preference.NONE))
    assert redrawn > 0


# ----------------------------------------------------------------------------- local speed limit
def _one_peak(n=201, duration=2.0):
    # Joint 1 has one sharp velocity peak; the other joints move slowly all the time.
    t = np.linspace(0.0, duration, n)
    s = t / duration
    q = np.zeros((n, 6))
    q[:, 0] = 0.2 * (s + 0.05 * np.sin(2 * np.pi * s) / (2 * np.pi)) + 0.3 * (np.tanh((s - 0.5) / 0.03) + 1)
    q[:, 1] = 0.1 * s
    qd = np.gradient(q, t, axis=0)
    return t, q, qd


def test_local_retiming_below_every_limit_is_the_uniform_retiming():
    t, q, qd = _one_peak()
    vmax = np.full(6, 100.0)
    a, b = retime_within_limits(t, q, qd, 1.7, vmax), retime(t, q, qd, 1.7)
    np.testing.assert_allclose(a.t, b.t, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(a.qd, b.qd, rtol=1e-12)
    assert a.speed == pytest.approx(1.7, rel=1e-12) and a.requested_speed == 1.7
    assert a.note == "" and a.slowest == pytest.approx(1.7)


def test_local_retiming_slows_only_at_the_peak_and_keeps_every_limit():
    t, q, qd = _one_peak()
    vmax = np.full(6, 2.0)
    peak = np.abs(qd[:, 0]).max()
    uniform_max = 2.0 / peak                     # what the clamp policy would run the whole movement at
    assert uniform_max < 0.5
    tr = retime_within_limits(t, q, qd, 2.0, vmax)
    assert np.array_equal(tr.q, q)                                  # same path
    assert np.all(np.diff(tr.t) > 0)
    assert np.all(np.abs(tr.qd) <= vmax)                            # samples
    seg = np.abs(np.diff(tr.q, axis=0)) / np.diff(tr.t)[:, None]
    assert np.all(seg <= vmax * (1 + 1e-9))                         # straight lines between samples
    # Away from the peak the asked factor holds exactly (a sample runs at the slower of its two
    # segments, so the peak's stretch reaches one sample further); at the peak the joint is at its limit.
    under = np.abs(qd[:, 0]) * 2.0 < 2.0 * 0.99
    free = under.copy()
    free[1:-1] = under[:-2] & under[1:-1] & under[2:]
    assert free.mean() > 0.5
    np.testing.assert_allclose(tr.qd[free], qd[free] * 2.0, rtol=1e-12)
    assert np.abs(tr.qd[:, 0]).max() == pytest.approx(2.0, rel=1e-6)
    # Effective factor: between the slowest local factor and the asked one, far above the uniform clamp.
    assert tr.slowest == pytest.approx(uniform_max, rel=1e-6)
    assert tr.slowest < tr.speed < 2.0 and tr.speed > 3 * uniform_max
    assert tr.speed == pytest.approx((t[-1] - t[0]) / (tr.t[-1] - tr.t[0]))
    assert "joint 1" in tr.note and "slowed" in tr.note


def test_learner_local_policy_runs_the_asked_factor_where_it_can(parts):
    lr = _learner(parts, 8, policy="local")
    p = lr.propose_pair()
    r = lr.set_speed(2.0)
    assert r.requested == 2.0
    trajs = lr.trajectories_for(p.weights)
    assert r.factor == pytest.approx(min(tr.speed for tr in trajs))
    clamp = _learner(parts, 8, policy="clamp")
    clamp.set_speed(2.0)
    for tr, tc in zip(trajs, clamp.trajectories_for(p.weights)):
        assert parts.checker.check(tr).ok
        assert tr.requested_speed == 2.0 and tr.speed <= 2.0
        assert np.array_equal(tr.q, tc.q)
        # Slowing only where needed is never slower than slowing everything.
        assert tr.duration <= tc.duration * (1 + 1e-9)
    assert "slowed at the" in r.note and "limits" in r.note


def test_local_policy_refuses_a_movement_that_would_crawl_below_the_minimum(parts):
    lr = _learner(parts, 8, policy="local")
    _, q, qd = parts.model.trajectory(parts.initial_mean)
    crawl = lr._check(retime_within_limits(parts.model.t, q, qd * 40.0, 1.0, parts.checker.vmax))
    assert not crawl.ok and "below the minimum" in crawl.reason


def test_checker_refuses_segments_faster_than_the_arm_and_times_that_do_not_increase(parts):
    t, q, qd = parts.model.trajectory(parts.initial_mean)
    ok = retime(t, q, qd, 1.0)
    assert parts.checker.check(ok).ok
    # Same samples and sample velocities, but the middle squeezed into a tenth of the time.
    tt = t.copy()
    mid = slice(60, 91)
    tt[mid] = tt[60] + (tt[mid] - tt[60]) * 0.1
    tt[91:] -= tt[91] - tt[90] - (t[91] - t[90])
    bad = replace(ok, t=tt)
    res = parts.checker.check(bad)
    assert not res.ok and "between t=" in res.reason
    tt2 = t.copy()
    tt2[10] = tt2[9]
    res = parts.checker.check(replace(ok, t=tt2))
    assert not res.ok and "strictly increasing" in res.reason


# ----------------------------------------------------------------------------- configuration and state
def test_config_rejects_an_unknown_policy_and_a_non_boolean_mirror():
    d = LearnerConfig().to_dict()
    d["speed"]["limit_policy"] = "fast"
    with pytest.raises(ConfigError, match="limit_policy"):
        LearnerConfig.from_dict(d)
    d = LearnerConfig().to_dict()
    d["proposal"]["mirrored"] = "yes"
    with pytest.raises(ConfigError, match="mirrored"):
        LearnerConfig.from_dict(d)


def test_a_version_1_state_resumes_as_it_drew(parts):
    lr = _learner(parts, 3)
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, Feedback(Preference.SECOND))
    d = json.loads(lr.to_json())
    assert d["version"] == 6
    d["version"] = 1
    del d["aim"], d["config"]["aim"]        # version 6 added the aim posterior
    del d["spread_scale"]
    for sec, key in (("exploration", "spread"), ("exploration", "heading_sd_deg"), ("exploration", "speed_sd"),
                     ("pibb", "history"), ("pibb", "history_size"), ("pibb", "history_min_share")):
        del d["config"][sec][key]
    del d["config"]["proposal"]["mirrored"]
    for sec, key in (("pibb", "spare_latest_guidance"), ("proposal", "redraw"), ("exploration", "shape_floor"),
                     ("exploration", "shape_rate"), ("exploration", "path_rate")):
        del d["config"][sec][key]
    del d["shape"], d["path"]
    d["config"]["speed"]["limit_policy"] = "clamp"       # version 1 always wrote its policy
    old = Learner.from_json(json.dumps(d), parts.model, parts.checker)
    assert old.cfg.proposal.mirrored is False and old.cfg.speed.limit_policy == "clamp"
    assert old.cfg.exploration.shape_rate == 0.0 and old.cfg.pibb.spare_latest_guidance is True
    np.testing.assert_array_equal(old.mean, lr.mean)
    # A current (version-6) state reads back exactly, the new settings included.
    again = Learner.from_json(lr.to_json(), parts.model, parts.checker)
    assert again.to_json() == lr.to_json() and again.cfg.proposal.mirrored is True


def test_a_version_2_state_resumes_as_it_drew(parts):
    # Version 2 (before the pair redraw, the shape's floor and the decaying guidance sample) wrote its
    # config without those keys; it reads back with the rules it ran under.
    lr = _learner(parts, 5)
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, Feedback(Preference.FIRST, guidance=(True, False)))
    d = json.loads(lr.to_json())
    d["version"] = 2
    del d["aim"], d["config"]["aim"]        # version 6 added the aim posterior
    del d["spread_scale"]
    for sec, key in (("exploration", "spread"), ("exploration", "heading_sd_deg"), ("exploration", "speed_sd"),
                     ("pibb", "history"), ("pibb", "history_size"), ("pibb", "history_min_share")):
        del d["config"][sec][key]
    del d["config"]["pibb"]["spare_latest_guidance"], d["config"]["proposal"]["redraw"]
    del d["config"]["exploration"]["shape_floor"]
    old = Learner.from_json(json.dumps(d), parts.model, parts.checker)
    assert old.cfg.pibb.spare_latest_guidance is True
    assert old.cfg.proposal.redraw == "movement" and old.cfg.exploration.shape_floor == 0.0
    assert old.cfg.proposal.mirrored is True and old.cfg.exploration.shape_rate == lr.cfg.exploration.shape_rate
    np.testing.assert_array_equal(old.mean, lr.mean)
    np.testing.assert_array_equal(old.shape, lr.shape)
    # Written again, it is a current state that says what it does.
    assert json.loads(old.to_json())["config"]["pibb"]["spare_latest_guidance"] is True


# ----------------------------------------------------------------------------- acceleration limit
def _wiggle(n=301, duration=3.0):
    # Slow on average but with a quick small wiggle of joint 4: fine for the velocity limit at 2x, too
    # hard for the acceleration limit there.
    t = np.linspace(0.0, duration, n)
    q = np.zeros((n, 6))
    q[:, 3] = 0.3 * t / duration + 0.004 * np.sin(2 * np.pi * 4.0 * t)
    return t, q, np.gradient(q, t, axis=0)


def test_streamed_accelerations_of_a_parabola_are_its_second_derivative():
    t = np.sort(np.random.default_rng(3).uniform(0.0, 2.0, 50))
    q = np.zeros((50, 6))
    q[:, 2] = 0.7 * t ** 2
    a = streamed_accelerations(t, q)
    assert a.shape == (48, 6)
    np.testing.assert_allclose(a[:, 2], 1.4, rtol=1e-9)
    assert not a[:, [0, 1, 3, 4, 5]].any()


def test_local_retiming_keeps_the_acceleration_limit_by_lowering_its_cap():
    t, q, qd = _wiggle()
    vmax, amax = np.full(6, 10.0), np.full(6, 3.0)
    free = retime_within_limits(t, q, qd, 2.0, vmax)
    assert np.abs(streamed_accelerations(free.t, free.q)).max() > 3.0     # what it would ask without
    tr = retime_within_limits(t, q, qd, 2.0, vmax, amax)
    peak = np.abs(streamed_accelerations(tr.t, tr.q)).max()
    assert peak <= 3.0 and peak > 3.0 * (1 - 1e-2)                        # the largest cap that fits
    assert tr.speed < 2.0 and "acceleration limits" in tr.note and "joint 4" in tr.note
    # A generous limit changes nothing.
    same = retime_within_limits(t, q, qd, 2.0, vmax, np.full(6, 1e6))
    np.testing.assert_array_equal(same.t, free.t)


def test_checker_refuses_an_acceleration_beyond_the_limit_and_the_clamp_says_which_limit(parts):
    t, q, qd = parts.model.trajectory(parts.initial_mean)
    ok = retime(t, q, qd, 1.0)
    assert parts.checker.check(ok).ok
    sa, j = parts.checker.max_speed_for_acceleration(t, q)
    assert 1.0 < sa < 10.0
    acc = np.abs(streamed_accelerations(t / sa, q))
    assert acc.max() <= parts.checker.amax.max() and acc.max() > parts.checker.amax.max() * (1 - 1e-6)
    wig_t, wig_q, wig_qd = _wiggle()
    wig_q = wig_q + q[0]                                  # a pose the arm can hold, far from the table
    res = parts.checker.check(retime(wig_t, wig_q, wig_qd, 3.0))
    assert not res.ok and "accelerates at" in res.reason and "joint 4" in res.reason
    # The clamp policy on the learner's own timing grid (151 samples over 3 s, as the wiggle's even rows).
    lr = _learner(parts, 8, policy="clamp")
    qq = wig_q[::2]
    assert qq.shape[0] == parts.model.t.size
    slow = lr._timed(qq, np.gradient(qq, parts.model.t, axis=0), 2.0)
    assert slow.speed < 2.0 and "acceleration limit" in slow.note and "joint 4" in slow.note


def test_the_time_optimal_rate_runs_flat_out_on_a_straight_path_and_brakes_before_a_slow_stretch():
    # The version-3 local policy (kept for resumed version-3 states) is built on it.
    from jaco_teach.learning.timing_v3 import _time_optimal_rate
    t = np.linspace(0.0, 3.0, 151)
    qd = np.zeros((151, 6))
    qd[:, 0] = 0.2                                            # constant speed: nothing accelerates
    amax = np.full(6, 1.0)
    np.testing.assert_allclose(_time_optimal_rate(t, qd, np.full(151, 4.0), amax), 2.0)
    ceiling = np.full(151, 4.0)
    ceiling[70:80] = 1.0                                      # the rate must come down to 1 there
    r = _time_optimal_rate(t, qd, ceiling, amax)
    assert np.all(r <= np.sqrt(ceiling) + 1e-12) and r[75] == pytest.approx(1.0)
    # Braking into the slow stretch keeps the joint's acceleration q' d(r^2)/ds / 2 within the limit.
    acc = 0.2 * np.diff(r ** 2) / (2 * np.diff(t))
    assert np.abs(acc).max() <= 1.0 + 1e-9
    assert r[0] == pytest.approx(2.0) and r[-1] == pytest.approx(2.0)
    assert r[60] < 2.0                                        # it starts braking before the stretch

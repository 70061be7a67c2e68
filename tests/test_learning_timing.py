"""The local speed policy (learning/timing.py): a higher asked factor is never slower anywhere on the
path, every factor keeps every limit, and a refusal names the limit that binds (issue 16)."""
import json

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from jaco_teach import kinova_kdl_ext as ext
from jaco_teach.task.learner_factory import default_parts
from jaco_teach.learning.feedback import Feedback, Preference
from jaco_teach.learning.learner import Learner
from jaco_teach.learning.timing import ACCELERATION, VELOCITY, rate_ceiling, retime, retime_within_limits

import reference_kernels as ref


@pytest.fixture(scope="module")
def parts():
    return default_parts()


def _draws(parts, seed, n, level=4):
    # Movements as the learner draws them, at a wide level so that the limits bind often; only those whose
    # path passes (the timing is what is tested here).
    lr = Learner(parts.config, parts.model, parts.checker, seed, initial_mean=parts.initial_mean.copy())
    lr.set_exploration(level)
    rng = np.random.default_rng(seed)
    _, qs, qds = parts.model.sample(lr.mean, lr.draw_chol(), rng.standard_normal((n, parts.model.n_weights)))
    return [(qs[k], qds[k]) for k in range(n) if parts.checker.check_path(parts.model.t, qs[k]).ok]


def test_the_kernel_equals_its_reference(parts):
    ck = parts.checker
    rng = np.random.default_rng(7)
    cases = _draws(parts, 11, 40, level=3)
    t = parts.model.t
    assert len(cases) >= 5
    for q, qd in cases:
        for s_max, amax in ((2.0, ck.amax), (1.3, ck.amax * 0.5), (2.0, None)):
            got = ext.rate_ceiling(t, q, qd, ck.vmax, ck.vmax_segment, amax, s_max)
            want = ref.rate_ceiling(t, q, qd, ck.vmax, ck.vmax_segment, amax, s_max)
            np.testing.assert_allclose(got[0], want[0], rtol=1e-12, atol=0)
            np.testing.assert_array_equal(got[1], want[1])
            np.testing.assert_array_equal(got[2], want[2])
            assert got[4] is True
    # Uneven sample times too (the formulas take each segment's own duration).
    tt = np.cumsum(rng.uniform(0.01, 0.03, t.size))
    q, qd = cases[0]
    got = ext.rate_ceiling(tt, q, qd, ck.vmax, ck.vmax_segment, ck.amax, 2.0)
    want = ref.rate_ceiling(tt, q, qd, ck.vmax, ck.vmax_segment, ck.amax, 2.0)
    np.testing.assert_allclose(got[0], want[0], rtol=1e-12, atol=0)


def test_the_kernel_refuses_bad_input(parts):
    t, q, qd = parts.model.trajectory(parts.initial_mean)
    ck = parts.checker
    with pytest.raises(ValueError, match="qd"):
        ext.rate_ceiling(t, q, qd[:, :5], ck.vmax, ck.vmax_segment, ck.amax, 2.0)
    bad = q.copy()
    bad[3, 2] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        ext.rate_ceiling(t, bad, qd, ck.vmax, ck.vmax_segment, ck.amax, 2.0)
    with pytest.raises(ValueError, match="strictly increasing"):
        ext.rate_ceiling(t[::-1].copy(), q, qd, ck.vmax, ck.vmax_segment, ck.amax, 2.0)
    with pytest.raises(ValueError, match="s_max"):
        ext.rate_ceiling(t, q, qd, ck.vmax, ck.vmax_segment, ck.amax, 0.0)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 10 ** 6), f1=st.floats(0.5, 2.0), f2=st.floats(0.5, 2.0))
def test_a_higher_factor_is_never_slower_at_any_point_and_every_factor_keeps_the_limits(parts, seed, f1, f2):
    lo, hi = sorted((f1, f2))
    lr = Learner(parts.config, parts.model, parts.checker, seed, initial_mean=parts.initial_mean.copy())
    cases = _draws(parts, seed, 12, level=3)
    # a seed whose 12 wide draws all fail the path check has nothing to time (seed 114758 is one)
    assume(cases)
    for q, qd in cases:
        a, b = lr._timed(q, qd, lo), lr._timed(q, qd, hi)
        # Segment by segment (the driver streams straight lines between the samples).
        assert np.all(np.diff(b.t) <= np.diff(a.t) * (1 + 1e-12))
        assert np.all(np.abs(b.qd) >= np.abs(a.qd) * (1 - 1e-12))
        assert b.speed >= a.speed * (1 - 1e-12)
        for tr in (a, b):
            assert parts.checker.check_timing(tr).ok
            assert tr.speed <= tr.requested_speed * (1 + 1e-12)
        # The refusal below the slowest factor does not depend on the asked factor.
        assert lr._check(a, path_checked=True).ok == lr._check(b, path_checked=True).ok


def test_the_learner_speed_never_drops_when_the_slider_goes_up(parts):
    lr = Learner(parts.config, parts.model, parts.checker, 23, initial_mean=parts.initial_mean.copy())
    for _ in range(6):
        p = lr.propose_pair()
        factors = []
        for f in np.linspace(0.5, 2.0, 16):
            factors.append(lr.set_speed(float(f)).factor)
        assert np.all(np.diff(factors) >= -1e-12), factors
        lr.give_feedback(p.pair_id, Feedback(Preference.FIRST))


def test_below_every_limit_the_asked_factor_runs_exactly():
    t = np.linspace(0.0, 3.0, 151)
    q = np.zeros((151, 6))
    q[:, 1] = 0.2 * np.sin(np.pi * t / 3.0)
    qd = np.gradient(q, t, axis=0)
    tr = retime_within_limits(t, q, qd, 1.7, np.full(6, 10.0), np.full(6, 10.0), s_max=2.0)
    uni = retime(t, q, qd, 1.7)
    np.testing.assert_allclose(tr.t, uni.t, rtol=1e-12, atol=1e-15)
    assert tr.note == "" and tr.limit == "" and tr.speed == pytest.approx(1.7)


def test_the_ceiling_brakes_before_a_slow_stretch_within_the_acceleration_limit():
    # Joint 1 at constant speed except a stretch where joint 2 moves fast (its velocity limit binds).
    t = np.linspace(0.0, 3.0, 151)
    q = np.zeros((151, 6))
    q[:, 0] = 0.2 * t
    bump = np.clip(t - 1.0, 0.0, 1.0)
    q[:, 1] = 0.6 * (bump - np.sin(2 * np.pi * bump) / (2 * np.pi))
    qd = np.gradient(q, t, axis=0)
    vmax, amax = np.full(6, 1.0), np.full(6, 2.0)
    c = rate_ceiling(t, q, qd, vmax, amax, 2.0)
    assert c.rate.max() == pytest.approx(2.0) and c.rate.min() < 1.0
    assert (c.cause == VELOCITY).any() and (c.cause == ACCELERATION).any()
    first_slow = int(np.argmax(c.cause == VELOCITY))
    assert c.rate[first_slow - 10] < 1.5          # braking starts well before the slow stretch
    tr = retime_within_limits(t, q, qd, 2.0, vmax, amax, ceiling=c)
    from jaco_teach.learning.timing import streamed_accelerations
    acc = np.abs(streamed_accelerations(tr.t, tr.q))
    assert acc.max() <= 2.0 and acc.max() > 2.0 * 0.95
    assert "velocity and acceleration limits" in tr.note and "joint 2" in tr.note


def test_a_refusal_names_the_limit_that_binds(parts):
    lr = Learner(parts.config, parts.model, parts.checker, 8, initial_mean=parts.initial_mean.copy())
    t, q, qd = parts.model.trajectory(parts.initial_mean)
    # Velocity: the same path forty times as fast is held back to a crawl by the velocity limits.
    crawl = lr._check(lr._timed(q, qd * 40.0, 1.0))
    assert not crawl.ok and "below the minimum" in crawl.reason and "velocity limit" in crawl.reason
    # Acceleration: a quick wiggle of joint 4 that the velocity limits allow, the acceleration limit not.
    wig = q.copy()
    wig[:, 3] += 0.02 * np.sin(2 * np.pi * 6.0 * t)
    wqd = np.gradient(wig, t, axis=0)
    assert np.abs(wqd).max(axis=0)[3] * 0.5 < parts.checker.vmax[3]
    res = lr._check(lr._timed(wig, wqd, 1.0))
    assert not res.ok and "joint 4 acceleration limit" in res.reason, res.reason
    # And the same verdict at every factor.
    for f in (0.5, 1.0, 2.0):
        assert lr._check(lr._timed(wig, wqd, f)).reason.split(" at t=")[0] == res.reason.split(" at t=")[0]


def test_a_version_3_state_keeps_its_timing_spread_and_history(parts):
    lr = Learner(parts.config, parts.model, parts.checker, 5, initial_mean=parts.initial_mean.copy())
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, Feedback(Preference.FIRST))
    d = json.loads(lr.to_json())
    d["version"] = 3
    del d["aim"], d["config"]["aim"]        # version 6 added the aim posterior
    del d["spread_scale"]
    for sec, key in (("exploration", "spread"), ("exploration", "heading_sd_deg"), ("exploration", "speed_sd"),
                     ("pibb", "history"), ("pibb", "history_size"), ("pibb", "history_min_share")):
        del d["config"][sec][key]
    d["config"]["speed"]["limit_policy"] = "local"
    old = Learner.from_json(json.dumps(d), parts.model, parts.checker)
    assert old.cfg.speed.limit_policy == "local_v3"
    assert old.cfg.exploration.spread == "joint" and old.spread_scale == 1.0 and old.cfg.pibb.history == "all"
    from jaco_teach.learning.timing_v3 import retime_within_limits_v3
    _, q, qd = parts.model.trajectory(old.mean)
    a = old._timed(q, qd, 1.8)
    b = retime_within_limits_v3(parts.model.t, q, qd, 1.8, parts.checker.vmax, parts.checker.amax)
    np.testing.assert_array_equal(a.t, b.t)
    # Written again it is a version-6 state that says so, and it reads back bit for bit.
    again = json.loads(old.to_json())
    assert again["version"] == 6 and again["config"]["speed"]["limit_policy"] == "local_v3"
    assert Learner.from_json(old.to_json(), parts.model, parts.checker).to_json() == old.to_json()


def test_a_version_4_state_resumes_without_the_contact_rule(parts):
    # Version 4 came before checker.contact_reach: a resumed version-4 session must not start redrawing
    # the draws that miss the ball, or it would draw differently from the session it continues.
    lr = Learner(parts.config, parts.model, parts.checker, 5, initial_mean=parts.initial_mean.copy())
    assert lr.cfg.checker.contact_reach == 0.8
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, Feedback(Preference.FIRST))
    d = json.loads(lr.to_json())
    assert d["version"] == 6 and d["config"]["checker"]["contact_reach"] == 0.8
    d["version"] = 4
    del d["aim"], d["config"]["aim"]        # version 6 added the aim posterior
    del d["config"]["checker"]["contact_reach"]
    old = Learner.from_json(json.dumps(d), parts.model, parts.checker)
    assert old.cfg.checker.contact_reach == 0.0
    again = json.loads(old.to_json())
    assert again["version"] == 6 and again["config"]["checker"]["contact_reach"] == 0.0
    assert Learner.from_json(old.to_json(), parts.model, parts.checker).to_json() == old.to_json()
    # And it draws as a version-4 learner did: misses are shown, not redrawn (exploration raised so the
    # first pairs hold some).
    from jaco_teach.task.execution import judge
    old.set_exploration(4)
    shown = []
    for _ in range(8):
        p = old.propose_pair()
        shown += [judge(tr.t, tr.q, parts.arm, parts.task).contact for tr in p.trajectories]
        assert not any("from the ball's centre" in r for r in p.rejections)
        old.give_feedback(p.pair_id, Feedback(Preference.FIRST))
    assert not all(shown)

"""The aim posterior (learning/aim.py, issue 16): its pure functions against independent references, and
the learner that uses it (centring, evidence, state), on the shipped world."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from jaco_teach.learning import aim
from jaco_teach.learning.errors import StateError
from jaco_teach.learning.feedback import Feedback
from jaco_teach.learning.learner import Learner
from jaco_teach.learning.settings import LearnerConfig, load_learner_config
from jaco_teach.task.learner_factory import default_parts, make_learner, make_parts
from jaco_teach.task.minigolf import simulate_putt

MODEL = aim.AimModel()


# ------------------------------------------------------------------ pure functions
def test_launch_is_the_velocity_of_the_first_segment_within_the_radius():
    t = np.linspace(0.0, 1.0, 101)
    head = np.stack([np.linspace(-0.5, 0.5, 101), np.zeros(101), np.zeros(101)], axis=1)
    head[60:, 0] += np.linspace(0.0, 0.3, 41)              # faster after the ball: not the launch
    v = aim.launch(t, head, np.array([0.0, 0.01, 0.0]), 0.04)
    assert v == pytest.approx([1.0, 0.0])
    # A head passing 5 cm beside a ball of contact radius 4 cm does not touch it.
    assert aim.launch(t, head, np.array([0.0, 0.05, 0.0]), 0.04) is None
    # A segment whose samples lie outside the radius but which crosses it counts (coarse sampling).
    t2, head2 = np.array([0.0, 1.0]), np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    assert aim.launch(t2, head2, np.zeros(3), 0.04) == pytest.approx([2.0, 0.0])


def test_coords_are_heading_and_twice_the_log_speed_ratio():
    v0 = np.array([0.0, -0.8])
    v = 1.6 * np.array([math.sin(math.radians(10.0)), -math.cos(math.radians(10.0))])
    h, s = aim.coords(v, v0)
    assert h == pytest.approx(math.radians(10.0))             # counter-clockwise seen from above
    assert s == pytest.approx(2.0 * math.log(2.0))
    assert aim.coords(v0, v0) == pytest.approx([0.0, 0.0])


def _miss_by_rolling(x, target, n=20001):
    # Independent: roll the ball point by point in the hole-distance frame (hole at (1, 0)).
    rho = math.exp(x[1] - target[1])
    d = x[0] - target[0]
    s = np.linspace(0.0, rho, n)
    pts = np.stack([s * math.cos(d), s * math.sin(d)], axis=1)
    dist = np.hypot(pts[:, 0] - 1.0, pts[:, 1])
    return 0.5 * (dist.min() + dist[-1])


def test_miss_matches_a_ball_rolled_point_by_point():
    rng = np.random.default_rng(4)
    for _ in range(200):
        x = np.array([rng.uniform(-0.6, 0.6), rng.uniform(-1.5, 2.5)])
        tgt = np.array([rng.uniform(-0.4, 0.4), rng.uniform(-1.5, 2.5)])
        got = aim.miss(np.array([tgt[0]]), np.array([tgt[1]]), x)[0]
        assert got == pytest.approx(_miss_by_rolling(x, tgt), abs=2e-4)
    # On target: no miss; half as far at the right heading: half the distance short.
    assert aim.miss(np.zeros(1), np.zeros(1), np.zeros(2))[0] == pytest.approx(0.0)
    assert aim.miss(np.zeros(1), np.zeros(1), np.array([0.0, 2 * math.log(math.sqrt(0.5))]))[0] \
        == pytest.approx(0.5)


def test_miss_over_cells_is_the_plain_miss_to_the_bit():
    # miss_at computes what depends on the heading or the speed alone once per distinct value; the
    # numbers must be the plain form's exactly (a resumed learner sums the same posterior).
    rng = np.random.default_rng(8)
    grid = MODEL.grid()
    assert grid.size == MODEL.n ** 2
    assert np.array_equal(grid.gh[:3], [-MODEL.heading_range] * 3)           # heading-major
    x = rng.uniform([-0.6, -1.5], [0.6, 2.5], size=(40, 2))
    assert np.array_equal(aim.miss_at(grid, x), aim.miss(grid.gh, grid.gs, x))
    assert np.array_equal(aim.miss_at(grid, x[0]), aim.miss(grid.gh, grid.gs, x[0]))
    gh, gs = rng.choice([-0.2, 0.0, 0.1], 300), rng.uniform(-1.0, 2.0, 300)
    cells = aim.Cells.of(gh, gs)
    assert np.array_equal(cells.gh, gh) and np.array_equal(cells.gs, gs) and cells.h.size == 3
    assert np.array_equal(aim.miss_at(cells, x), aim.miss(gh, gs, x))
    sub = cells.take(np.array([5, 5, 0]))
    assert np.array_equal(sub.gh, gh[[5, 5, 0]]) and np.array_equal(sub.gs, gs[[5, 5, 0]])


def test_answer_probability_is_a_probability_of_one_of_two():
    grid = MODEL.grid()
    gh, gs = grid.gh, grid.gs
    a, b = np.array([0.05, 0.3]), np.array([-0.1, 0.9])
    p = aim.answer_probability(MODEL, grid, a, b)
    q = aim.answer_probability(MODEL, grid, b, a)
    assert np.allclose(p + q, 1.0)
    assert np.all((p >= MODEL.lapse - 1e-12) & (p <= 1 - MODEL.lapse + 1e-12))
    assert np.allclose(aim.answer_probability(MODEL, grid, a, a), 0.5)
    # Where the target is at a, a's ball is judged the closer one with the highest probability there is.
    at_a = np.argmin(np.hypot(gh - a[0], gs - a[1]))
    assert p[at_a] > 0.85


def test_narrowing_narrows_to_the_wanted_covariance_and_never_widens():
    rng = np.random.default_rng(5)
    for _ in range(100):
        L = rng.normal(size=(2, 2))
        C = L @ L.T + 0.1 * np.eye(2)
        M = rng.normal(size=(2, 2))
        want = M @ M.T + 0.01 * np.eye(2)
        T = aim.narrowing(C, want)
        out = T @ C @ T.T
        assert np.linalg.eigvalsh(C - out).min() > -1e-9            # never wider than C
        assert np.linalg.eigvalsh(want - out).min() > -1e-9 or np.linalg.eigvalsh(C - out).min() > -1e-9
    C = np.diag([4.0, 1.0])
    assert aim.narrowing(C, np.diag([1.0, 0.25])) @ C @ aim.narrowing(C, np.diag([1.0, 0.25])).T \
        == pytest.approx(np.diag([1.0, 0.25]))
    assert aim.narrowing(C, np.diag([9.0, 4.0])) == pytest.approx(np.eye(2))
    T = aim.narrowing(C, np.diag([1.0, 4.0]))                      # narrower in one direction only
    assert T @ C @ T.T == pytest.approx(np.diag([1.0, 1.0]))


def test_information_favours_the_pair_that_splits_the_posterior():
    gh = np.concatenate([np.full(50, -0.1), np.full(50, 0.1)])    # the target is left or right
    cells = aim.Cells.of(gh, np.zeros(100))
    split = aim.information(MODEL, cells, np.array([[-0.1, 0.0]]), np.array([[0.1, 0.0]]))[0]
    same_side = aim.information(MODEL, cells, np.array([[0.3, 0.0]]), np.array([[0.5, 0.0]]))[0]
    assert split > 0.2 > same_side >= 0.0
    assert aim.information(MODEL, cells, np.array([[0.1, 0.2]]), np.array([[0.1, 0.2]]))[0] \
        == pytest.approx(0.0, abs=1e-12)


def test_the_posterior_finds_a_target_from_answers_alone():
    grid = MODEL.grid()
    gh = grid.gh
    target = np.array([math.radians(-7.0), 1.1])
    rng = np.random.default_rng(6)
    ll = np.zeros(gh.size)
    for _ in range(80):
        a = target + rng.normal(0.0, [0.15, 0.5])
        b = target + rng.normal(0.0, [0.15, 0.5])
        ma, mb = (aim.miss(np.array([target[0]]), np.array([target[1]]), x)[0] for x in (a, b))
        better, worse = (a, b) if ma < mb else (b, a)
        ll += aim.answer_loglik(MODEL, grid, better, worse)
    m, P = aim.posterior_moments(ll, grid)
    assert abs(m[0] - target[0]) < math.radians(1.5) and abs(m[1] - target[1]) < 0.1
    assert math.sqrt(P[0, 0]) < math.radians(3.0)
    # The representative cells stand for the same posterior, and are the same every time.
    rep = aim.representative_cells(ll, grid, n=256)
    assert rep.size == 256
    assert np.mean(rep.gh) == pytest.approx(m[0], abs=math.radians(0.5))
    assert np.mean(rep.gs) == pytest.approx(m[1], abs=0.03)
    assert np.array_equal(rep.ih, aim.representative_cells(ll, grid, n=256).ih)


# ------------------------------------------------------------------ the learner
@pytest.fixture(scope="module")
def parts():
    return default_parts()


def _judged(parts, pair):
    return [simulate_putt(tr.t, parts.checker.head_positions(tr.q), parts.task) for tr in pair.trajectories]


def test_the_pending_pair_keeps_the_launches_the_judge_sees(parts):
    lr = make_learner(3, parts)
    assert lr.cfg.aim.enabled and lr.aim_loglik is not None
    v0 = lr.aim_v0
    for _ in range(5):
        pair = lr.propose_pair()
        launches = lr._pending.launches
        assert launches is not None
        for out, x in zip(_judged(parts, pair), launches):
            assert out.contact
            lv = np.array(out.launch_velocity)            # restitution x the head's velocity at contact
            assert aim.coords(lv, v0)[0] == pytest.approx(x[0], abs=1e-9)
            assert aim.coords(lv, v0)[1] - x[1] == pytest.approx(2 * math.log(parts.task.restitution), abs=1e-9)
        lr.give_feedback(pair.pair_id, Feedback("first"))


def test_answers_become_evidence_and_only_answers_that_say_something(parts):
    lr = make_learner(4, parts)
    for pref, grows in (("first", 1), ("both", 0), ("none", 0), ("second", 1)):
        n = len(lr.aim_evidence)
        pair = lr.propose_pair()
        better = lr._pending.launches[0 if pref != "second" else 1]
        lr.give_feedback(pair.pair_id, Feedback(pref))
        assert len(lr.aim_evidence) == n + grows
        if grows:
            assert lr.aim_evidence[-1][0] == 0 and lr.aim_evidence[-1][1:3] == pytest.approx(better)


def test_pairs_follow_the_heading_the_answers_point_to(parts):
    # A participant who always prefers the ball further to the left (larger heading): the pairs' centre
    # turns left trial after trial, much further than one draw's spread.
    # (Far from where this world's ball should go, the table rejects many draws; a pair whose redraws
    # ran out may show a movement that misses the ball, and "both" says nothing of it.)
    lr = make_learner(5, parts)
    centres = []
    for _ in range(12):
        pair = lr.propose_pair()
        if lr._pending.launches is None:
            lr.give_feedback(pair.pair_id, Feedback("both"))
            continue
        (h1, _), (h2, _) = lr._pending.launches
        centres.append(0.5 * (h1 + h2))
        lr.give_feedback(pair.pair_id, Feedback("first" if h1 > h2 else "second"))
    assert len(centres) >= 8
    assert centres[-1] - centres[0] > math.radians(8.0)
    assert lr.aim_posterior()[0][0] > math.radians(8.0)


def test_a_demonstration_or_a_loaded_fallback_is_evidence_of_where_to_aim(parts):
    lr = make_learner(6, parts)
    pair = lr.propose_pair()
    lr.give_feedback(pair.pair_id, Feedback("first", save_fallback=(True, False)))
    n = len(lr.aim_evidence)
    lr.load_fallback()
    assert len(lr.aim_evidence) == n + 1 and lr.aim_evidence[-1][0] == 1
    assert lr.aim_evidence[-1][1:3] == pytest.approx(pair_launch(lr, pair.weights[0]))
    assert lr.aim_evidence[-1][3] == lr.cfg.aim.restart_sd


def pair_launch(lr, w):
    _, q, qd = lr.model.trajectory(w)
    tr = lr._timed(q, qd, lr.speed)
    return aim.coords(lr._launch(tr.t, tr.q), lr.aim_v0)


def test_state_round_trip_keeps_the_posterior_bit_for_bit_and_draws_alike(parts):
    lr = make_learner(7, parts)
    for k in range(6):
        pair = lr.propose_pair()
        lr.give_feedback(pair.pair_id, Feedback("first" if k % 2 else "second"))
    lr.propose_pair()                                   # a pending pair with its launches
    again = Learner.from_json(lr.to_json(), parts.model, parts.checker)
    assert np.array_equal(again.aim_loglik, lr.aim_loglik)
    assert again._pending.launches == lr._pending.launches
    assert again.to_json() == lr.to_json()
    for a in (lr, again):
        a.give_feedback(a.pending_pair_id, Feedback("first"))
    assert np.array_equal(lr.propose_pair().weights, again.propose_pair().weights)


def test_bad_aim_state_is_refused_with_what_is_wrong(parts):
    lr = make_learner(8, parts)
    pair = lr.propose_pair()
    lr.give_feedback(pair.pair_id, Feedback("first"))
    d = json.loads(lr.to_json())
    cases = [
        (lambda s: s["aim"].update(evidence=[[0, 1.0, float("nan"), 0.0, 0.0]]), "non-finite|valid JSON"),
        (lambda s: s["aim"].update(evidence=[[2, 0.0, 0.0]]), r"evidence\[0\]"),
        (lambda s: s["aim"].update(evidence=[[0, 0.0, 0.0]]), r"evidence\[0\]"),
        (lambda s: s["aim"].update(evidence=[[1, 0.0, 0.0, 0.0]]), r"evidence\[0\]"),
        (lambda s: s["aim"].pop("jac"), "exactly"),
        (lambda s: s["aim"].update(v0=[0.0, 0.0]), "non-zero"),
        (lambda s: s["config"]["aim"].update(enabled=False), "aim.enabled false"),
    ]
    for change, msg in cases:
        s = json.loads(json.dumps(d))
        change(s)
        with pytest.raises(StateError, match=msg):
            Learner.from_json(json.dumps(s), parts.model, parts.checker)


def test_a_version_5_state_resumes_without_the_aim(parts):
    lr = make_learner(9, parts)
    pair = lr.propose_pair()
    lr.give_feedback(pair.pair_id, Feedback("first"))
    d = json.loads(lr.to_json())
    d["version"] = 5
    del d["aim"]
    del d["config"]["aim"]
    d["pending"] = None
    old = Learner.from_json(json.dumps(d), parts.model, parts.checker)
    assert old.aim_loglik is None and not old.cfg.aim.enabled
    pair = old.propose_pair()
    assert old._pending.launches is None
    again = json.loads(old.to_json())
    assert again["version"] == 6 and again["aim"] is None and again["config"]["aim"]["enabled"] is False


def test_paper_mode_and_aim_off_have_no_posterior(parts):
    assert not load_learner_config("config/learner_paper.yaml").aim.enabled
    cfg = LearnerConfig.from_dict({**LearnerConfig().to_dict(), "aim": {"enabled": False}})
    lr = make_learner(10, make_parts(cfg, parts.task, parts.arm))
    assert lr.aim_loglik is None and lr.aim_posterior() is None
    pair = lr.propose_pair()
    assert lr._pending.launches is None and json.loads(lr.to_json())["aim"] is None
    lr.give_feedback(pair.pair_id, Feedback("first"))
    assert lr.aim_evidence == []


def test_a_mean_that_fails_the_check_falls_back_to_the_best_kept_sample(parts):
    # The mean is a weighted average of safe movements and need not be safe itself. When it fails, a slot
    # whose redraws ran out shows the kept sample of the highest weight that passes, and the session goes
    # on; only when nothing passes is the proposal refused.
    lr = make_learner(11, parts)
    for _ in range(3):
        pair = lr.propose_pair()
        lr.give_feedback(pair.pair_id, Feedback("first"))
    d = json.loads(lr.to_json())
    bad = np.array(d["mean"])
    bad[parts.model.n_basis: 2 * parts.model.n_basis] += 0.8   # the shoulder 0.8 rad lower: into the table
    d["mean"] = bad.tolist()
    d["config"]["proposal"]["max_redraws"] = 0
    d["config"]["aim"]["enabled"] = False
    d["aim"] = None
    broken = Learner.from_json(json.dumps(d), parts.model, parts.checker)
    _, q, qd = parts.model.trajectory(broken.mean)
    assert not broken._check(broken._timed(q, qd, broken.speed)).ok
    pair = broken.propose_pair()
    assert all(pair.from_mean)
    kept = {tuple(w) for w in broken.samples}
    assert all(tuple(w) in kept for w in pair.weights)
    for tr in pair.trajectories:
        assert parts.checker.check(tr).ok


def _with_aim(parts, **changes):
    d = LearnerConfig().to_dict()
    d["aim"].update(changes)
    return make_parts(LearnerConfig.from_dict(d), parts.task, parts.arm)


def test_a_guidance_mark_holds_the_centre_on_the_marked_movement(parts):
    # What the participant marked is theirs: the share of PIBB^2's weight on it is the share of the
    # centre that stays at PIBB^2's mean instead of moving to the posterior's heading.
    offsets = {}
    for respect in (True, False):
        lr = make_learner(12, _with_aim(parts, respect_marks=respect))
        for k in range(4):
            pair = lr.propose_pair()
            lr.give_feedback(pair.pair_id, Feedback("first", guidance=(k == 3, False)))
        assert lr._shown_share() > 0.5
        # The centre itself (a pair whose redraws ran out is two draws redrawn apart, whose mean is not it).
        offsets[respect] = np.linalg.norm(lr._aim_draw(lr.draw_chol()).centre - lr.mean)
    assert offsets[True] < 0.5 * offsets[False]


def test_marks_are_answers_against_the_last_marked_launch(parts):
    lr = make_learner(13, _with_aim(parts, marks=True))
    pair = lr.propose_pair()
    while lr._pending.launches is None:                  # a pair with a movement that misses: no answer
        lr.give_feedback(pair.pair_id, Feedback("none"))
        pair = lr.propose_pair()
    first = lr._pending.launches[0]
    lr.give_feedback(pair.pair_id, Feedback("first", guidance=(True, False)))
    assert lr.aim_best == pytest.approx(first) and len(lr.aim_evidence) == 1    # the answer alone
    pair = lr.propose_pair()
    while lr._pending.launches is None:
        lr.give_feedback(pair.pair_id, Feedback("none"))
        pair = lr.propose_pair()
    second, rejected = lr._pending.launches
    lr.give_feedback(pair.pair_id, Feedback("first", guidance=(True, False), correction=(False, True)))
    kinds = [e[1:] for e in lr.aim_evidence[1:]]
    assert kinds[0] == pytest.approx((*second, *rejected))            # the preference
    assert kinds[1] == pytest.approx((*first, *rejected))             # the correction: worse than the best
    assert kinds[2] == pytest.approx((*second, *first))               # the mark: better than the best
    assert lr.aim_best == pytest.approx(second)
    again = Learner.from_json(lr.to_json(), parts.model, parts.checker)
    assert again.aim_best == lr.aim_best and np.array_equal(again.aim_loglik, lr.aim_loglik)

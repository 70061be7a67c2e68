"""The trajectory check and the bounded redraw."""
from dataclasses import replace

import numpy as np
import pytest

from jaco_teach.learning.checker import CheckResult, TrajectoryChecker
from jaco_teach.learning.errors import ProposalError
from jaco_teach.task.learner_factory import default_parts
from jaco_teach.learning.learner import Learner
from jaco_teach.learning.promp import Trajectory, retime


@pytest.fixture(scope="module")
def parts():
    return default_parts()


@pytest.fixture(scope="module")
def mean_traj(parts):
    t, q, qd = parts.model.trajectory(parts.initial_mean)
    return retime(t, q, qd, 1.0)


def test_initial_swing_passes(parts, mean_traj):
    assert parts.checker.check(mean_traj) == CheckResult(True, "")


def test_joint_limit(parts, mean_traj):
    q = mean_traj.q.copy()
    q[40, 2] = parts.arm.lower[2] - 0.01
    r = parts.checker.check(Trajectory(mean_traj.t, q, mean_traj.qd))
    assert not r.ok and "joint 3" in r.reason and "lower limit" in r.reason


def test_velocity_limit_after_the_speed_factor(parts, mean_traj):
    smax, j = parts.checker.max_speed(mean_traj.qd)
    ok = retime(mean_traj.t, mean_traj.q, mean_traj.qd, smax * 0.999)
    assert parts.checker.check(ok).ok
    bad = retime(mean_traj.t, mean_traj.q, mean_traj.qd, smax * 1.01)
    r = parts.checker.check(bad)
    assert not r.ok and f"joint {j + 1} velocity" in r.reason


def test_club_head_clearance_except_near_the_ball(parts, mean_traj):
    chk = parts.checker
    head = chk.head_positions(mean_traj.q)
    # The swing strikes the ball at ball-centre height (0.021 m): with a 0.025 m clearance it is low
    # only near the ball, which is allowed ...
    assert (head[:, 2] - chk.table_z).min() < 0.025
    strict = replace(chk.cfg, head_clearance=0.025)
    mk = lambda cfg, dz=0.0: TrajectoryChecker(chk.arm, cfg, chk.table_z + dz, tuple(chk.ball), tuple(chk.club_head))
    assert mk(strict).check(mean_traj).ok
    # ... and refused once there is no allowance around the ball.
    r = mk(replace(strict, near_ball_radius=0.0)).check(mean_traj)
    assert not r.ok and "club head" in r.reason and "away from the ball" in r.reason
    # Near the ball the head may not go below the floor clearance: lift the table by 2 cm.
    r = mk(chk.cfg, dz=0.02).check(mean_traj)
    assert not r.ok and "club head" in r.reason


def test_contact_rule_redraws_a_head_that_passes_the_ball(parts, mean_traj):
    chk, task = parts.checker, parts.task
    head = chk.head_positions(mean_traj.q)
    centre = np.array([task.ball[0], task.ball[1], task.table_z + task.ball_radius])
    # The path's distance is that of its segments: here from 200 points on each one.
    u = np.linspace(0.0, 1.0, 200)[:, None, None]
    dense = (head[:-1] + u * (head[1:] - head[:-1])).reshape(-1, 3)
    assert chk.passes_ball(mean_traj.q) == pytest.approx(np.linalg.norm(dense - centre, axis=1).min(), abs=1e-6)
    assert chk.passes_ball(mean_traj.q) < task.contact_radius          # the initial swing meets the ball

    def mk(reach, shift):
        cfg = replace(chk.cfg, contact_reach=reach)
        return TrajectoryChecker(chk.arm, cfg, chk.table_z, (task.ball[0] + shift, task.ball[1]),
                                 tuple(chk.club_head), task.ball_radius, task.contact_radius)
    assert mk(0.8, 0.0).check_contact(mean_traj.q).ok
    # The ball 0.2 m along x: the same swing passes it by.
    far = mk(0.8, 0.2)
    d = far.passes_ball(mean_traj.q)
    r = far.check_contact(mean_traj.q)
    assert d > 0.8 * task.contact_radius and not r.ok and "passes" in r.reason and f"{d:.3f}" in r.reason
    assert far.check(mean_traj).ok                      # not a safety rule: a demonstration may miss
    assert mk(0.0, 0.2).check_contact(mean_traj.q).ok   # off: the paper's rule
    # A checker told nothing of the ball's size cannot apply the rule.
    bare = TrajectoryChecker(chk.arm, replace(chk.cfg, contact_reach=0.8), chk.table_z,
                             (task.ball[0] + 0.2, task.ball[1]), tuple(chk.club_head))
    assert bare.passes_ball(mean_traj.q) is None and bare.check_contact(mean_traj.q).ok


def test_the_learner_redraws_proposals_that_would_miss_the_ball(parts):
    # With the rule on, no proposed movement misses the ball (the judge's own contact test) and the
    # redraws name the rule; with it off, the same seed proposes misses.
    from jaco_teach.task.execution import judge
    from jaco_teach.learning.feedback import Feedback, Preference

    def run(reach):
        cfg = replace(parts.config, checker=replace(parts.config.checker, contact_reach=reach))
        chk = TrajectoryChecker.from_config(parts.arm, cfg.checker, parts.task)
        lr = Learner(cfg, parts.model, chk, 11, initial_mean=parts.initial_mean.copy())
        lr.set_exploration(3)
        misses, late, reasons = 0, 0, []
        for _ in range(16):
            p = lr.propose_pair()
            reasons += list(p.rejections)
            miss = sum(not judge(tr.t, tr.q, parts.arm, parts.task).contact for tr in p.trajectories)
            # Within the pair budget the pair was found whole, under the rule; past it, safety only.
            if len(p.rejections) <= cfg.proposal.max_redraws:
                misses += miss
            else:
                late += miss
            lr.give_feedback(p.pair_id, Feedback(Preference.FIRST))
        return misses, late, reasons
    off, off_late, _ = run(0.0)
    on, _, reasons = run(0.8)
    assert off > 0 and on == 0           # the same seed: within the budget, misses only without the rule
    assert any("from the ball's centre" in r for r in reasons)


def test_nan_is_rejected(parts, mean_traj):
    q = mean_traj.q.copy()
    q[3, 0] = np.nan
    assert "NaN" in parts.checker.check(Trajectory(mean_traj.t, q, mean_traj.qd)).reason


class RejectFirst(TrajectoryChecker):
    """The real checker, but rejecting the first ``n`` candidates it is shown (and with ``then_accept``
    accepting every later one, so that counts are exact). The learner checks every candidate's path
    once (``check_path`` first, or within ``check``), so that is where a candidate is counted."""

    def __init__(self, base, n, then_accept=False):
        super().__init__(base.arm, base.cfg, base.table_z, tuple(base.ball), tuple(base.club_head))
        self.left, self.then_accept = n, then_accept
        self.paths = 0

    def check_path(self, t, q, contact_reach=0.0):
        self.paths += 1
        if self.left > 0:
            self.left -= 1
            return CheckResult(False, "rejected for the test")
        return CheckResult(True, "") if self.then_accept else super().check_path(t, q, contact_reach)

    def check_timing(self, traj):
        return CheckResult(True, "") if self.then_accept else super().check_timing(traj)

    def check(self, traj):
        res = self.check_path(traj.t, traj.q)
        return self.check_timing(traj) if res.ok else res


def test_rejected_candidates_are_redrawn_and_reported(parts):
    lr = Learner(parts.config, parts.model, RejectFirst(parts.checker, 3), 4, initial_mean=parts.initial_mean.copy())
    p = lr.propose_pair()
    assert sum(p.redraws) >= 3
    assert sum("rejected for the test" in r for r in p.rejections) == 3
    assert not any(p.from_mean)


def _by_movement(parts):
    return replace(parts.config, proposal=replace(parts.config.proposal, redraw="movement"))


def test_budget_exhausted_falls_back_to_the_mean_then_refuses(parts):
    # Movement by movement (redraw: movement, or after the pair budget): max_redraws redraws, then the mean.
    cfg = _by_movement(parts)
    n = cfg.proposal.max_redraws + 1
    lr = Learner(cfg, parts.model, RejectFirst(parts.checker, n), 4, initial_mean=parts.initial_mean.copy())
    p = lr.propose_pair()
    assert p.from_mean[0] and np.array_equal(p.weights[0], lr.mean)
    assert p.redraws[0] == cfg.proposal.max_redraws
    never = Learner(cfg, parts.model, RejectFirst(parts.checker, 10 ** 9), 4, initial_mean=parts.initial_mean.copy())
    before = never.to_json()
    with pytest.raises(ProposalError) as e:
        never.propose_pair()
    assert len(e.value.reasons) == cfg.proposal.max_redraws + 2
    assert never.to_json() == before          # random generator rewound, no pair pending


def test_pair_redraw_keeps_the_pair_mirrored(parts):
    # The shipped redraw: a rejected candidate redraws the pair, so what is shown is still mean +- e.
    assert parts.config.proposal.redraw == "pair" and parts.config.proposal.mirrored
    for rejected in (1, 2, 5):
        lr = Learner(parts.config, parts.model, RejectFirst(parts.checker, rejected, True), 4,
                     initial_mean=parts.initial_mean.copy())
        p = lr.propose_pair()
        assert p.redraws == (rejected, 0) and not any(p.from_mean)
        np.testing.assert_allclose(p.weights[0] + p.weights[1], 2 * lr.mean, atol=1e-12)
        assert not np.allclose(p.weights[0], p.weights[1])
    # Redrawn movement by movement, the same rejection leaves two unrelated movements.
    lr = Learner(_by_movement(parts), parts.model, RejectFirst(parts.checker, 1, True), 4,
                 initial_mean=parts.initial_mean.copy())
    p = lr.propose_pair()
    assert p.redraws == (1, 0)
    assert not np.allclose(p.weights[0] + p.weights[1], 2 * lr.mean, atol=1e-6)


class RejectSecondSlot(RejectFirst):
    """Accepting everything but every second candidate it is shown (movement 2 of each pair), ``n`` times."""

    def __init__(self, base, n):
        super().__init__(base, 0, then_accept=True)
        self.seen, self.left_second = 0, n

    def check_path(self, t, q, contact_reach=0.0):
        self.seen += 1
        if self.seen % 2 == 0 and self.left_second > 0:
            self.left_second -= 1
            return CheckResult(False, "second rejected for the test")
        return CheckResult(True, "")


def test_pair_redraw_when_only_the_mirror_image_is_rejected(parts):
    lr = Learner(parts.config, parts.model, RejectSecondSlot(parts.checker, 3), 4, initial_mean=parts.initial_mean.copy())
    p = lr.propose_pair()
    assert p.redraws == (0, 3)
    assert sum("second rejected" in r for r in p.rejections) == 3
    np.testing.assert_allclose(p.weights[0] + p.weights[1], 2 * lr.mean, atol=1e-12)


def test_pair_budget_exhausted_goes_on_movement_by_movement(parts):
    m = parts.config.proposal.max_redraws
    lr = Learner(parts.config, parts.model, RejectFirst(parts.checker, m + 1, True), 4,
                 initial_mean=parts.initial_mean.copy())
    p = lr.propose_pair()             # every pair's first movement was rejected; the next draw passes
    assert p.redraws == (m + 1, 0) and not any(p.from_mean)
    never = Learner(parts.config, parts.model, RejectFirst(parts.checker, 10 ** 9), 4,
                    initial_mean=parts.initial_mean.copy())
    before = never.to_json()
    with pytest.raises(ProposalError) as e:
        never.propose_pair()
    # m + 1 pairs, then m + 1 candidates of movement 1 and the mean.
    assert len(e.value.reasons) == (m + 1) + (m + 2)
    assert never.to_json() == before


def test_clamped_factor_always_passes(parts):
    # Many random movements clamped at their own limit: none may fail the check by rounding.
    rng = np.random.default_rng(1)
    lr_chol = parts.model.base_chol(parts.config.promp.initial_std)
    w, q, qd = parts.model.sample(parts.initial_mean, lr_chol, rng.standard_normal((200, parts.model.n_weights)))
    for k in range(200):
        s, j = parts.checker.max_speed(qd[k])
        tr = retime(parts.model.t, q[k], qd[k], s)
        assert np.all(np.abs(tr.qd) <= parts.checker.vmax)
        assert np.max(np.abs(tr.qd[:, j])) > parts.checker.vmax[j] * (1 - 1e-8)


def test_path_and_timing_checks_together_are_the_whole_check(parts):
    # The learner rejects on the path before timing a candidate; that may only make rejections
    # cheaper, never change which movements pass.
    lr = Learner(parts.config, parts.model, parts.checker, 11, initial_mean=parts.initial_mean.copy())
    rng = np.random.default_rng(5)
    chk = parts.checker
    verdicts = set()
    for speed in (0.8, 1.4, 2.0):
        lr.speed = speed
        w, q, qd = parts.model.sample(lr.mean, 2.0 * lr.draw_chol(), rng.standard_normal((40, parts.model.n_weights)))
        for k in range(40):
            traj = lr.trajectories_for(w[k])[0]
            assert np.array_equal(traj.q, q[k])                 # a speed factor only retimes the samples
            whole = chk.check(traj)
            split = chk.check_path(parts.model.t, q[k]).ok and chk.check_timing(traj).ok
            assert whole.ok == split
            verdicts.add(whole.ok)
    assert verdicts == {True, False}                           # both outcomes were exercised

"""Simulated participants follow their stated rules."""

import numpy as np
import pytest

from jaco_teach.task.minigolf import Outcome
from jaco_teach.task.participants import DEFAULTS, SimulatedParticipant, participant_params
from jaco_teach.task.settings import load_task_config
from jaco_teach.config import ConfigError


def outcome(closest, rest_distance=None, hit=False, contact=True, rest=(0.5, -0.4)):
    rd = closest if rest_distance is None else rest_distance
    return Outcome(hit=hit, distance=0.0 if hit else closest, rest=rest, contact=contact,
                   contact_time=1.0 if contact else None, launch_velocity=(0.5, 0.3), rest_distance=rd)


@pytest.fixture
def quiet():
    # No perception noise, every modality always used when its rule fires.
    return dict(DEFAULTS, noise_abs=0.0, noise_rel=0.0, propensity_min=1.0, demo_probability=0.0)


def test_group1_prefers_the_closer_ball_and_uses_nothing_else(quiet):
    p = SimulatedParticipant(1, 0, load_task_config(), quiet)
    ans, _ = p.answer((outcome(0.5), outcome(0.2)), 1, False)
    assert ans.preference == "second"
    assert ans.guidance == ans.correction == ans.save_fallback == (False, False)
    assert ans.speed is None and ans.exploration is None and not ans.load_fallback
    ans, _ = p.answer((outcome(0.0, hit=True), outcome(0.0, hit=True)), 2, False)
    assert ans.preference == "both"
    ans, _ = p.answer((outcome(1.0, contact=False), outcome(1.0, contact=False)), 3, False)
    assert ans.preference == "none"


def test_group2_marks_by_rule(quiet):
    task = load_task_config()
    p = SimulatedParticipant(2, 0, task, quiet)
    # First pair: a new best is preferred, guided and saved; a miss of the ball is corrected.
    ans, _ = p.answer((outcome(0.3), outcome(1.0, contact=False)), 1, False)
    assert ans.preference == "first" and ans.guidance == (True, False)
    assert ans.save_fallback == (True, False) and ans.correction == (False, True)
    # Ball stopped short: rest (0.5, -0.4) lies 0.512 m before the hole along ball->hole, so the
    # slider goes up by 0.5 x 0.512 = 0.256 (within the 0.1..0.3 step bounds).
    d = np.subtract(task.hole, task.ball) / task.hole_distance
    short = float(np.subtract((0.5, -0.4), task.hole) @ d)
    assert short == pytest.approx(-0.512, abs=1e-3)
    assert ans.speed == pytest.approx(1.0 + 0.5 * abs(short))
    # Worse than the best: no guidance, no save.
    ans, _ = p.answer((outcome(0.5), outcome(0.45)), 2, True)
    assert ans.preference == "second" and ans.guidance == (False, False) and ans.save_fallback == (False, False)


def test_group2_loads_the_fallback_after_patience(quiet):
    task = load_task_config()
    p = SimulatedParticipant(2, 0, task, dict(quiet, load_patience=2))
    p.answer((outcome(0.1), outcome(0.3)), 1, False)
    loads = [p.answer((outcome(0.6), outcome(0.7)), k, True)[0].load_fallback for k in (2, 3)]
    assert loads == [False, True]


def test_perception_noise_is_seeded():
    task = load_task_config()
    a = SimulatedParticipant(1, 5, task).perceive(outcome(0.3))
    b = SimulatedParticipant(1, 5, task).perceive(outcome(0.3))
    assert a == b and a.score != 0.3


def test_demonstration_is_a_noisy_recording_of_the_movement():
    p = SimulatedParticipant(2, 1, load_task_config(), dict(DEFAULTS))
    t = np.linspace(0, 3, 151)
    q = np.tile(np.linspace(0, 1, 151)[:, None], (1, 6))
    tt, qq = p.demonstration(t, q)
    assert qq.shape == (tt.size, 6) and np.all(np.diff(tt) > 0)
    assert 0.0 < np.max(np.abs(qq[:, 0] - np.interp(tt / (tt[-1] / 3.0), t, q[:, 0]))) < 0.05


def test_bad_participant_constants_are_refused():
    with pytest.raises(ConfigError, match="unknown"):
        participant_params({"courage": 1})
    # (issue 14: the one reader names file, key, value and range; was "probabilities must lie in [0, 1]")
    with pytest.raises(ConfigError, match=r"^config/task.yaml:participants.demo_probability: got 2.0; "
                                          r"expected a finite number in 0\.\.1$"):
        participant_params({"demo_probability": 2.0})


def _long(task, by):
    # a rest point ``by`` m past the hole along ball -> hole
    d = np.subtract(task.hole, task.ball) / task.hole_distance
    return tuple(np.asarray(task.hole) + by * d)


def test_group2_marks_news_not_every_hit(quiet):
    p = SimulatedParticipant(2, 0, load_task_config(), quiet)
    hit = outcome(0.0, hit=True)
    ans, _ = p.answer((hit, outcome(0.4)), 1, False)
    assert ans.guidance == (True, False) and ans.save_fallback == (True, False)      # the first hit
    ans, _ = p.answer((hit, outcome(0.4)), 2, True)
    assert ans.guidance == (False, False) and ans.save_fallback == (False, False)    # the same again
    ans, _ = p.answer((outcome(0.3), outcome(0.4)), 3, True)
    assert ans.guidance == (False, False) and ans.correction == (False, True)        # 0.4 > 0 + 0.25
    ans, _ = p.answer((outcome(0.4), hit), 4, True)
    assert ans.guidance == (False, True) and ans.save_fallback == (False, False)     # found again; a hit is saved


def test_group2_saves_the_better_of_two_liked(quiet):
    p = SimulatedParticipant(2, 0, load_task_config(), dict(quiet, indifference=0.05))
    ans, _ = p.answer((outcome(0.32), outcome(0.30)), 1, False)
    assert ans.preference == "both" and ans.save_fallback == (False, True)


def test_group2_speed_follows_what_the_ball_and_the_speed_note_show(quiet):
    task = load_task_config()
    far = outcome(0.3, rest=_long(task, 0.3))
    p = SimulatedParticipant(2, 0, task, quiet)
    p.speed = 1.8
    # Long, and the GUI said the movement ran at 1.2 (joint limits): down from 1.2, not from 1.8.
    ans, _ = p.answer((far, outcome(0.9)), 1, False, applied=(1.2, 1.8))
    assert ans.preference == "first" and ans.speed == pytest.approx(1.2 - 0.15)
    # One ball short, the other long, both liked: the speed is not the problem.
    p = SimulatedParticipant(2, 0, task, dict(quiet, indifference=0.1))
    ans, _ = p.answer((far, outcome(0.3)), 1, False)
    assert ans.preference == "both" and ans.speed is None
    # Neither liked (both no better than the best so far), one short, one long: no change either.
    ans, _ = p.answer((far, outcome(0.3)), 2, False)
    assert ans.preference == "none" and ans.speed is None
    # Short although limited: the slider still goes up (the next movements have their own limits).
    p = SimulatedParticipant(2, 0, task, quiet)
    ans, _ = p.answer((outcome(0.5), outcome(0.9)), 1, False, applied=(0.9, 0.9))
    assert ans.speed == pytest.approx(1.0 + 0.256, abs=1e-3)


def test_group2_exploration_rules(quiet):
    task = load_task_config()
    p = SimulatedParticipant(2, 0, task, dict(quiet, explore_patience=2))
    levels = [p.answer((outcome(0.0, hit=True), outcome(0.5)), k, True)[0].exploration for k in range(1, 6)]
    assert levels == [1, 0, None, None, None]          # down after hits; hitting is never "no progress"
    p = SimulatedParticipant(2, 0, task, dict(quiet, explore_patience=2))
    p.answer((outcome(0.3), outcome(0.4)), 1, False)
    ups = [p.answer((outcome(0.5), outcome(0.6)), k, False)[0].exploration for k in (2, 3, 4, 5)]
    assert ups == [None, 3, None, 4]                   # up after two trials without a new best
    ans, _ = p.answer((outcome(0.5), outcome(1.0, contact=False)), 6, False)
    assert ans.exploration == 3                        # raised, and the robot swung past the ball: down


def test_group2_load_keeps_a_low_exploration(quiet):
    task = load_task_config()
    p = SimulatedParticipant(2, 0, task, dict(quiet, load_patience=1))
    p.answer((outcome(0.0, hit=True), outcome(0.3)), 1, False)          # saved; exploration 2 -> 1
    ans, _ = p.answer((outcome(0.6), outcome(0.7)), 2, True)
    assert ans.load_fallback and ans.exploration is None and p.exploration == 1

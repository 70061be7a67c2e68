"""Exploration sized in task space (learning/spread.py): the middle level's draws spread the club head's
launch heading and speed at the ball by the stated amounts, in any world, from the model alone."""
import json
import math
from dataclasses import replace

import numpy as np
import pytest

from jaco_teach.config import ConfigError
from jaco_teach.robot.model import ArmModel
from jaco_teach.task.learner_factory import default_parts
from jaco_teach.learning.learner import Learner
from jaco_teach.learning.settings import LearnerConfig, load_learner_config
from jaco_teach.learning.spread import contact_gradient, damped_shape, head_velocity, size_spread
from jaco_teach.config import config_dir
from jaco_teach.task.worlds import parse_world, world, world_parts


def _task_cfg(cfg, heading=3.0, speed=0.06, level=2):
    return replace(cfg, exploration=replace(cfg.exploration, spread="task", heading_sd_deg=heading, speed_sd=speed,
                                            default_level=level))


def _ball(parts):
    ck = parts.checker
    return (ck.ball[0], ck.ball[1], ck.table_z)


def test_head_velocity_is_the_time_derivative_of_the_head_position():
    parts = default_parts()
    t, q, qd = parts.model.trajectory(parts.initial_mean)
    club = np.asarray(parts.task.club_head)
    head = np.asarray(parts.arm.point_batch(q, club))
    i = 75
    fd = (head[i + 1] - head[i - 1]) / (t[i + 1] - t[i - 1])
    np.testing.assert_allclose(head_velocity(parts.arm, q[i], qd[i], club), fd, rtol=2e-3, atol=2e-4)


def test_the_gradient_predicts_the_head_velocity_of_a_nearby_movement():
    parts = default_parts()
    club = np.asarray(parts.task.club_head)
    i, v0, grad, pos = contact_gradient(parts.model, parts.arm, parts.initial_mean, club, _ball(parts))
    dw = np.random.default_rng(2).standard_normal(parts.model.n_weights) * 1e-3
    _, q, qd = parts.model.trajectory(parts.initial_mean + dw)
    v1 = head_velocity(parts.arm, q[i], qd[i], club)[:2]
    np.testing.assert_allclose(v1 - v0, grad @ dw, rtol=0.02, atol=1e-6)
    # The head's height and its offset across the swing at that sample, likewise.
    h0 = np.asarray(parts.arm.point_batch(parts.model.trajectory(parts.initial_mean)[1][i:i + 1], club))[0]
    h1 = np.asarray(parts.arm.point_batch(q[i:i + 1], club))[0]
    across = np.array([-v0[1], v0[0], 0.0]) / np.hypot(*v0)
    np.testing.assert_allclose([h1[2] - h0[2], (h1 - h0) @ across], pos @ dw, rtol=0.02, atol=1e-7)


@pytest.mark.parametrize("spec", [None, "development:3", "development:7"])
def test_the_sized_spread_meets_its_targets_in_every_world(spec):
    arm = ArmModel.default()
    parts = default_parts() if spec is None else world_parts(world(*parse_world(spec)), load_learner_config(), arm)
    chol = parts.model.base_chol(parts.config.promp.initial_std)
    sp = size_spread(parts.model, arm, parts.initial_mean, chol, parts.checker.club_head, _ball(parts), 3.0, 0.06)
    # Linearised at the new scale: one target met exactly, the other not exceeded.
    h, s = sp.heading_sd * sp.scale, sp.speed_sd * sp.scale
    assert h <= math.radians(3.0) * (1 + 1e-9) and s <= 0.06 * sp.speed * (1 + 1e-9)
    assert max(h / math.radians(3.0), s / (0.06 * sp.speed)) == pytest.approx(1.0)
    # And so for real draws (the heading of the head's velocity at the ball; kinematics not linear).
    rng = np.random.default_rng(5)
    _, q, qd = parts.model.sample(parts.initial_mean, chol * sp.scale, rng.standard_normal((400, parts.model.n_weights)))
    v = np.array([head_velocity(arm, q[k, sp.index], qd[k, sp.index], parts.checker.club_head)[:2] for k in range(400)])
    heading = np.arctan2(v[:, 1], v[:, 0])
    assert np.std(heading) == pytest.approx(h, rel=0.15)
    assert np.std(np.hypot(v[:, 0], v[:, 1])) == pytest.approx(s, rel=0.15)


def test_a_task_spread_learner_stores_its_scale_and_resumes_with_it():
    parts = default_parts()
    cfg = _task_cfg(parts.config)
    lr = Learner(cfg, parts.model, parts.checker, 3, initial_mean=parts.initial_mean.copy())
    base = parts.model.base_chol(cfg.promp.initial_std)
    assert 0 < lr.spread_scale != 1.0 and lr.spread.scale == lr.spread_scale
    np.testing.assert_array_equal(lr.chol0, base * lr.spread_scale)
    again = Learner.from_json(lr.to_json(), parts.model, parts.checker)
    assert again.spread_scale == lr.spread_scale and again.to_json() == lr.to_json()
    np.testing.assert_array_equal(again.draw_chol(), lr.draw_chol())
    # The scale refers to the default level: a learner starting at another level gets the same draws there.
    other = Learner(_task_cfg(parts.config, level=3), parts.model, parts.checker, 3,
                    initial_mean=parts.initial_mean.copy())
    lvl = parts.config.exploration.levels
    assert other.spread_scale * math.sqrt(lvl[3]) == pytest.approx(lr.spread_scale * math.sqrt(lvl[2]))
    # A state whose scale is not a positive number is refused.
    d = json.loads(lr.to_json())
    for bad in (0.0, -1.0, "x", None):
        d["spread_scale"] = bad
        with pytest.raises(Exception, match="spread_scale"):
            Learner.from_json(json.dumps(d), parts.model, parts.checker)


def test_the_paper_mode_keeps_the_fixed_sigma():
    parts = default_parts()
    paper = load_learner_config(str(config_dir() / "learner_paper.yaml"))
    assert paper.exploration.spread == "joint"
    cfg = replace(parts.config, exploration=replace(parts.config.exploration, spread="joint"))
    lr = Learner(cfg, parts.model, parts.checker, 3, initial_mean=parts.initial_mean.copy())
    assert lr.spread_scale == 1.0 and lr.spread is None
    np.testing.assert_array_equal(lr.chol0, parts.model.base_chol(cfg.promp.initial_std))


@pytest.mark.parametrize("d,match", [
    ({"exploration": {"spread": "world"}}, "spread"),
    ({"exploration": {"heading_sd_deg": 0}}, "heading_sd_deg"),
    ({"exploration": {"speed_sd": 1.5}}, "speed_sd"),
])
def test_bad_spread_settings_are_refused(d, match):
    with pytest.raises(ConfigError, match=match):
        LearnerConfig.from_dict(d)


def test_damping_the_contact_directions_keeps_the_head_on_the_ball():
    parts = default_parts()
    arm, ck = parts.arm, parts.checker
    chol = parts.model.base_chol(parts.config.promp.initial_std)
    sp = size_spread(parts.model, arm, parts.initial_mean, chol, ck.club_head, _ball(parts), 9.0, 0.18, 0.05)
    assert sp.damped.shape == (2, parts.model.n_weights)
    L = damped_shape(chol, sp.damped, 0.05)
    S, S2 = chol @ chol.T, L @ L.T
    # The damped directions keep 5 % of their variance; the heading and speed spread are what was asked.
    for g in sp.damped:
        assert g @ S2 @ g == pytest.approx(0.05 * (g @ S @ g), rel=1e-6)
    assert max(sp.heading_sd * sp.scale / math.radians(9.0), sp.speed_sd * sp.scale / (0.18 * sp.speed)) \
        == pytest.approx(1.0)
    # Real draws: the head passes the ball at almost the same height and line.
    rng = np.random.default_rng(4)
    club = ck.club_head
    h0 = np.asarray(arm.point_batch(parts.model.trajectory(parts.initial_mean)[1][sp.index:sp.index + 1], club))[0]
    spread = {}
    for name, f in (("plain", chol), ("damped", L)):
        _, q, _ = parts.model.sample(parts.initial_mean, f * sp.scale, rng.standard_normal((200, parts.model.n_weights)))
        h = np.asarray(arm.point_batch(np.ascontiguousarray(q[:, sp.index]), club))
        spread[name] = np.std(h[:, 2] - h0[2])
    assert spread["damped"] < 0.35 * spread["plain"]
    # Keeping everything is the plain shape; a learner in this mode resumes with the same factor.
    assert damped_shape(chol, sp.damped, 1.0) is chol
    cfg = replace(_task_cfg(parts.config, 9.0, 0.18), exploration=replace(_task_cfg(parts.config, 9.0, 0.18).exploration,
                                                                          contact_keep=0.05))
    lr = Learner(cfg, parts.model, ck, 1, initial_mean=parts.initial_mean.copy())
    again = Learner.from_json(lr.to_json(), parts.model, ck)
    np.testing.assert_array_equal(again.chol0, lr.chol0)
    assert again.to_json() == lr.to_json()

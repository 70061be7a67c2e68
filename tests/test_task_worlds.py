"""The family of worlds (config/worlds.yaml, task/worlds.py) and the stroke every world's swing is built
from (task/swing.py)."""
import math
from dataclasses import replace

import numpy as np
import pytest

from jaco_teach.config import ConfigError, config_dir, read_yaml
from jaco_teach.robot.model import ArmModel
from jaco_teach.learning.promp import retime
from jaco_teach.learning.settings import load_learner_config
from jaco_teach.task.execution import judge
from jaco_teach.task.settings import load_task_config
from jaco_teach.task.swing import StrokeDesign, SwingError, shaft_at_ball, stroke_waypoints
from jaco_teach.task.worlds import (build_world, load_worlds_config, parse_world, world, world_parts,
                                    worlds_config_from_dict)


@pytest.fixture(scope="module")
def arm():
    return ArmModel.default()


@pytest.fixture(scope="module")
def cfg():
    return load_worlds_config()


# ----------------------------------------------------------------------------- the stroke
def test_the_stroke_runs_the_head_along_its_line_through_the_ball(arm):
    ball = np.array([0.05, -0.62, 0.02135])
    heading, length, shaft, design = math.radians(25.0), 0.5, 0.4, StrokeDesign()
    times, joints = stroke_waypoints(arm, ball, shaft, heading, length, 2.0, design)
    assert times.shape == (design.n_waypoints,) and joints.shape == (design.n_waypoints, 6)
    head = np.asarray(arm.point_batch(np.ascontiguousarray(joints), np.array([0.0, 0.0, shaft])))
    u = np.array([math.cos(heading), math.sin(heading)])
    rel = head[:, :2] - ball[:2]
    s = rel @ u
    across = rel @ np.array([-u[1], u[0]])
    assert np.abs(across).max() < 1e-6                                   # on the line
    np.testing.assert_allclose(head[:, 2], ball[2] + design.arc * s ** 2, atol=1e-6)   # on the arc
    assert s[0] == pytest.approx(-length / 2, abs=1e-6) and s[-1] == pytest.approx(length / 2, abs=1e-6)
    mid = design.n_waypoints // 2
    assert abs(s[mid]) < 1e-6                                            # at the ball half-way through
    # The shaft leans as designed at the ball, hands towards the base.
    R = np.asarray(arm.fk(joints[mid]))[:3, :3]
    np.testing.assert_allclose(R[:, 2], shaft_at_ball(ball, heading, design), atol=1e-6)
    assert R[:, 2][:2] @ ball[:2] > 0                                    # head further out than the hands


def test_a_stroke_out_of_reach_is_refused(arm):
    with pytest.raises(SwingError):
        stroke_waypoints(arm, np.array([0.0, -1.6, 0.02]), 0.4, 0.0, 0.5, 2.0)


# ----------------------------------------------------------------------------- the configuration
def test_the_shipped_family_has_the_issues_ranges(cfg):
    r = cfg.ranges
    assert r["hole_distance"] == (0.8, 1.6) and r["aim_error"] == (2.0, 12.0)
    assert r["speed_fraction"] == (0.4, 0.8) and r["deceleration"] == (0.4, 0.7)
    assert r["restitution"] == (1.3, 1.7) and r["shaft"] == (0.35, 0.5) and r["duration"] == (1.5, 3.0)
    assert cfg.people["perception_sd"] == (0.0, 0.2) and cfg.people["propensity_min"] == (0.6, 1.0)
    assert set(cfg.sets) == {"development", "held_out"}
    assert cfg.sets["held_out"][1] >= 20


@pytest.mark.parametrize("change,match", [
    (lambda d: d["ranges"].update(shaft=[0.5, 0.35]), "shaft"),
    (lambda d: d["ranges"].update(shaft=[0.35]), "2 entries"),
    (lambda d: d["ranges"].update(shaft_length=[0.3, 0.4]), "unknown key"),
    (lambda d: d["sets"]["held_out"].update(seed=d["sets"]["development"]["seed"]), "own seed"),
    (lambda d: d["sets"].update(odd=[1, 2]), "mapping"),
    (lambda d: d.pop("swing"), "swing"),
    (lambda d: d["participants"].update(perception_sd=[0.0, float("nan")]), "perception_sd"),
])
def test_bad_world_configs_are_refused_with_the_key(change, match):
    d = read_yaml(config_dir() / "worlds.yaml")
    change(d)
    with pytest.raises(ConfigError, match=match):
        worlds_config_from_dict(d)


def test_world_specs_parse():
    assert parse_world("development:3") == ("development", 3)
    assert parse_world("held_out/07") == ("held_out", 7)
    for bad in ("development", "development:x", ""):
        with pytest.raises(ValueError, match="SET:INDEX"):
            parse_world(bad)
    with pytest.raises(ValueError, match="no world set"):
        world("training", 0)
    with pytest.raises(ValueError, match="0..11"):
        world("development", 12)


# ----------------------------------------------------------------------------- the worlds
def test_a_world_is_the_same_every_time_it_is_built(cfg, arm):
    a = build_world(cfg, "development", 2, load_task_config(), load_learner_config(), arm)
    b = world("development", 2)
    assert a.params == b.params and a.task == b.task and a.attempts == b.attempts


@pytest.mark.parametrize("index", [0, 5])
def test_a_development_world_is_a_fair_task_within_its_ranges(cfg, arm, index):
    w = world("development", index)
    p, r = w.params, cfg.ranges
    for k, (lo, hi) in r.items():
        assert lo <= p[k] <= hi, k
    assert w.task.hole_distance == pytest.approx(p["hole_distance"])
    assert w.task.club_head == (0.0, 0.0, p["shaft"]) and w.duration == p["duration"]
    # What the swing measurably does is what was drawn (calibrated on the minigolf model).
    assert abs(abs(w.initial["aim_error_deg"]) - p["aim_error"]) <= 0.25
    assert w.initial["speed_fraction"] == pytest.approx(p["speed_fraction"], rel=0.03)
    # The learner's parts for this world: its duration, its swing, which runs within the limits.
    parts = world_parts(w, load_learner_config(), arm)
    assert parts.model.cfg.duration == w.duration
    t, q, qd = parts.model.trajectory(parts.initial_mean)
    assert t[-1] == pytest.approx(w.duration)
    assert parts.checker.check(retime(t, q, qd, 1.0)).ok
    o = judge(t, q, arm, w.task)
    assert o.contact and not o.hit
    assert o.rest_distance == pytest.approx(w.initial["rest_distance"], abs=1e-9)
    # Participants: their constants follow the world's draw.
    pp = w.task.participants
    assert pp["noise_abs"] + 0.5 * pp["noise_rel"] == pytest.approx(p["perception_sd"])
    assert pp["propensity_min"] == pytest.approx(p["propensity_min"])
    assert pp["explore_patience"] >= 1 and isinstance(pp["explore_patience"], int)


def test_development_and_held_out_worlds_differ(cfg):
    dev = {world("development", i).params["hole_distance"] for i in range(3)}
    held = {world("held_out", i).params["hole_distance"] for i in range(3)}
    assert not dev & held


def test_an_impossible_family_gives_up_with_the_reasons(cfg, arm):
    # Holes so far that no swing within the arm's limits reaches them.
    bad = replace(cfg, ranges={**cfg.ranges, "hole_distance": (2.9, 3.0), "deceleration": (4.9, 5.0)},
                  max_attempts=3)
    with pytest.raises(ValueError, match="no fair world in 3 draws"):
        build_world(bad, "development", 0, load_task_config(), load_learner_config(), arm)

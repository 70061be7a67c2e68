"""Minigolf physics against results worked by hand (docs/learner.md, "The minigolf world")."""
import math
from dataclasses import replace

import numpy as np
import pytest

from jaco_teach.config import ConfigError
from jaco_teach.task.minigolf import first_contact, roll, simulate_putt, stop_distance
from jaco_teach.task.settings import TaskConfig, load_task_config


@pytest.fixture(scope="module")
def task():
    # A straight course along +x: ball at the origin, hole 1.0 m ahead.
    return replace(load_task_config(), ball=(0.0, 0.0), hole=(1.0, 0.0), table_extent=(-1.0, 5.0, -1.0, 1.0),
                   deceleration=0.5, restitution=1.5, capture_speed=1.2, hole_radius=0.054, table_z=0.0)


def test_stop_distance_is_v2_over_2a():
    assert stop_distance(1.0, 0.5) == pytest.approx(1.0)
    assert stop_distance(0.6, 0.4) == pytest.approx(0.36 / 0.8)


def test_short_putt_stops_at_v2_over_2a(task):
    # v = 0.8 m/s, a = 0.5 -> 0.64 m, stops short of a hole 1 m away.
    r = roll(np.zeros(2), np.array([0.8, 0.0]), task)
    assert not r.hit
    assert r.rest == pytest.approx((0.64, 0.0))
    assert r.closest == pytest.approx(1.0 - 0.64)
    assert r.entry_speed is None


def test_ball_reaching_the_hole_slowly_drops(task):
    # Reaches the rim (0.946 m) with v^2 = 1.1^2 - 2*0.5*0.946 = 0.264 -> 0.514 m/s < 1.2: a hit.
    r = roll(np.zeros(2), np.array([1.1, 0.0]), task)
    assert r.hit
    assert r.entry_speed == pytest.approx(math.sqrt(1.21 - 0.946))
    assert r.rest == (1.0, 0.0)
    assert r.closest == 0.0


def test_too_fast_ball_passes_the_hole(task):
    # v0 = 2.0: over the rim at sqrt(4 - 0.946) = 1.748 m/s > 1.2, rolls on to 4 m.
    r = roll(np.zeros(2), np.array([2.0, 0.0]), task)
    assert not r.hit
    assert r.entry_speed == pytest.approx(math.sqrt(4.0 - 0.946))
    assert r.rest == pytest.approx((4.0, 0.0))
    assert r.closest == pytest.approx(0.0, abs=1e-12)


def test_ball_beside_the_hole_misses(task):
    # Heading so that the path passes 0.06 m from the hole centre (> 0.054 radius).
    ang = math.asin(0.06 / 1.0)
    r = roll(np.zeros(2), 1.1 * np.array([math.cos(ang), math.sin(ang)]), task)
    assert not r.hit
    assert r.closest == pytest.approx(0.06, abs=1e-9)


def test_ball_rolls_off_the_table(task):
    t2 = replace(task, table_extent=(-1.0, 0.5, -1.0, 1.0))
    r = roll(np.zeros(2), np.array([1.0, 0.0]), t2)
    assert r.off_table and r.rest == pytest.approx((0.5, 0.0))


def test_first_contact_finds_the_crossing_and_velocity():
    # Head moves along x at 0.5 m/s, 0.1 s steps, ball centre at x = 0.3, radius 0.04:
    # the head reaches x = 0.26 at t = 0.52 s.
    t = np.arange(0.0, 1.01, 0.1)
    head = np.stack([0.5 * t, np.zeros_like(t), np.zeros_like(t)], axis=1)
    tc, v = first_contact(t, head, np.array([0.3, 0.0, 0.0]), 0.04)
    assert tc == pytest.approx(0.52)
    assert v == pytest.approx([0.5, 0.0, 0.0])
    assert first_contact(t, head + [0, 0.05, 0], np.array([0.3, 0.0, 0.0]), 0.04) is None


def test_first_contact_does_not_tunnel_through_the_ball():
    # One long step jumps over the ball; the segment test still sees it.
    t = np.array([0.0, 1.0])
    head = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    tc, v = first_contact(t, head, np.zeros(3), 0.04)
    assert tc == pytest.approx(0.48) and v[0] == pytest.approx(2.0)


def test_simulate_putt_end_to_end(task):
    # Head at ball height moving +x at 0.7 m/s: ball leaves at 1.05 m/s, restitution 1.5.
    z = task.table_z + task.ball_radius
    t = np.linspace(0.0, 1.0, 101)
    head = np.stack([-0.35 + 0.7 * t, np.zeros_like(t), np.full_like(t, z)], axis=1)
    o = simulate_putt(t, head, task)
    assert o.contact and o.launch_velocity == pytest.approx((1.05, 0.0))
    # rim at 0.946 m: v^2 = 1.1025 - 0.946 > 0 -> reaches, slow -> hit
    assert o.hit and o.rest == (1.0, 0.0)
    # Deterministic: same input, same outcome.
    assert simulate_putt(t, head, task) == o
    # Missing the ball: it stays, distance = ball to hole.
    o2 = simulate_putt(t, head + [0, 0.2, 0], task)
    assert not o2.contact and o2.rest == (0.0, 0.0) and o2.closest == pytest.approx(1.0)


def test_shipped_task_is_honest():
    t = load_task_config()
    assert t.hole_radius == pytest.approx(0.054)
    assert t.capture_speed <= 1.3
    assert 0.4 <= t.deceleration <= 0.7
    assert t.restitution <= 1.7
    assert t.hole_distance >= 1.0


def test_task_config_refuses_bad_values():
    base = {"table_z": 0.0, "table_extent": [-1, 1, -1, 1], "ball": [0, 0], "ball_radius": 0.02,
            "hole": [0.5, 0], "hole_radius": 0.054, "capture_speed": 1.2, "deceleration": 0.5,
            "restitution": 1.5, "contact_radius": 0.04, "club_head": [0, 0, 0.3],
            "initial_swing": {"times": [0, 1], "joints": [[0] * 6, [0] * 6]}}
    TaskConfig.from_dict(base)
    for key, bad, msg in [("deceleration", -1.0, "deceleration"), ("hole", [5.0, 0.0], "outside"),
                          ("ball_radius", float("nan"), "finite"), ("colour", "red", "unknown")]:
        d = dict(base, **{key: bad})
        with pytest.raises(ConfigError, match=msg):
            TaskConfig.from_dict(d)
    d = dict(base, initial_swing={"times": [1, 0], "joints": [[0] * 6, [0] * 6]})
    with pytest.raises(ConfigError, match="increasing"):
        TaskConfig.from_dict(d)

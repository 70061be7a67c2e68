"""The shipped initial swing: it reaches the ball but does not sink it, and speed matters."""
import numpy as np
import pytest

from jaco_teach.task.learner_factory import default_parts
from jaco_teach.learning.promp import retime
from jaco_teach.task.execution import judge


@pytest.fixture(scope="module")
def parts():
    return default_parts()


def test_fit_reproduces_the_waypoints(parts):
    t, q, _ = parts.model.trajectory(parts.initial_mean)
    wp_t = np.asarray(parts.task.swing_times)
    wp_q = np.asarray(parts.task.swing_joints)
    at = np.stack([np.interp(wp_t, t, q[:, j]) for j in range(6)], axis=1)
    assert np.max(np.abs(at - wp_q)) < 0.01     # rad


def test_initial_swing_reaches_the_ball_but_does_not_sink_it(parts):
    t, q, qd = parts.model.trajectory(parts.initial_mean)
    tr = retime(t, q, qd, 1.0)
    assert parts.checker.check(tr).ok
    o = judge(tr.t, tr.q, parts.arm, parts.task)
    assert o.contact and not o.hit
    assert o.rest_distance >= 0.4
    assert parts.task.hole_distance >= 1.0


def test_speed_alone_reaches_the_hole_only_near_the_joint_limits(parts):
    t, q, qd = parts.model.trajectory(parts.initial_mean)
    smax, _ = parts.checker.max_speed(qd)
    hole = np.asarray(parts.task.hole)
    ball = np.asarray(parts.task.ball)
    d = (hole - ball) / np.linalg.norm(hole - ball)
    def reach(s):
        o = judge(t / s, q, parts.arm, parts.task)
        return float((np.asarray(o.rest) - ball) @ d)
    assert reach(1.0) < parts.task.hole_distance - 0.4
    assert 1.2 < smax < 2.0                       # the swing has head-room, but not much
    assert reach(smax) > parts.task.hole_distance - parts.task.hole_radius

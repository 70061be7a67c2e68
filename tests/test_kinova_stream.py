"""The driver's pure position stream (kinova/stream.py): the trajectory clock and the limiter, driven
cycle by cycle with hand-picked times (no thread, no link, no clock)."""
import numpy as np
import pytest

from jaco_teach.kinova.stream import Limiter, TrajectoryClock
from jaco_teach.kinova.trajectory import JointTrajectory, min_jerk_move

PERIOD = 0.01
ACC = np.deg2rad(200.0)           # rad/s^2, the shipped resume_acceleration
VMAX = np.full(6, np.deg2rad(40.0))


def _ramp(speed=0.5, duration=2.0):
    """Joint 1 at a constant ``speed`` rad/s for ``duration`` s (linear, no velocities given)."""
    t = np.array([0.0, duration])
    q = np.zeros((2, 6))
    q[1, 0] = speed * duration
    return JointTrajectory(t, q)


def test_on_time_cycles_follow_the_drivers_clock():
    c = TrajectoryClock(PERIOD, ACC)
    traj = _ramp()
    assert c.advance(traj, 5.0) == 0.0 and c.t0 == 5.0        # the first cycle starts the clock
    for k in range(1, 101):
        c.advance(traj, 5.0 + k * PERIOD)
    assert c.t_traj == pytest.approx(1.0, abs=1e-9) and c.rate == 1.0
    assert c.held_back == pytest.approx(0.0, abs=1e-9)


def test_a_late_cycle_does_not_jump_ahead_and_the_rate_recovers_gently():
    traj = _ramp(speed=0.5)
    c = TrajectoryClock(PERIOD, ACC)
    now = 0.0
    c.advance(traj, now)
    for _ in range(10):
        now += PERIOD
        c.advance(traj, now)
    before = c.t_traj
    now += 0.3                                                 # the host stalled for 30 periods
    c.advance(traj, now)
    assert c.t_traj - before <= 1.5 * PERIOD + 1e-12          # at most 1.5 periods of the trajectory
    assert c.rate < 1.0
    assert c.held_back == pytest.approx(now - c.t_traj, abs=1e-9) and c.held_back > 0.28
    # afterwards the commanded speed (0.5 rad/s x rate) grows by at most resume_acceleration per second
    speeds = []
    last = c.t_traj
    for _ in range(100):
        now += PERIOD
        c.advance(traj, now)
        speeds.append(0.5 * (c.t_traj - last) / PERIOD)
        last = c.t_traj
    assert max(np.diff(speeds)) <= ACC * PERIOD + 1e-9
    assert max(speeds) <= 0.5 + 1e-9                           # never faster than the trajectory asks
    assert c.rate == 1.0 and speeds[-1] == pytest.approx(0.5)


def test_a_slow_trajectory_recovers_at_once_and_backward_time_is_no_cycle():
    # the rate's acceleration is relative to the joints' speed: after a stall a trajectory at rest
    # drops to rate 0 and is back at 1 within the cycle (the cycle's 1.5 periods at the mean rate 0.5)
    rest = JointTrajectory(np.array([0.0, 1.0]), np.zeros((2, 6)))
    c = TrajectoryClock(PERIOD, ACC)
    c.advance(rest, 0.0)
    c.advance(rest, 0.5)
    assert c.rate == 1.0 and c.t_traj == pytest.approx(0.75 * PERIOD)
    c.advance(rest, 0.4)                                       # a clock that went back: no time passes
    assert c.t_traj == pytest.approx(0.75 * PERIOD) and c.last_now == 0.4


def test_held_back_is_zero_before_the_first_cycle():
    assert TrajectoryClock(PERIOD, ACC).held_back == 0.0


def test_the_limiter_bounds_each_step_by_the_speed_limit():
    lim = Limiter(np.full(6, -3.0), np.full(6, 3.0), 0.01, VMAX, PERIOD)
    lim.prev_cmd, lim.prev_t = np.zeros(6), 1.0
    target = np.array([1.0, -1.0, 0.0001, 0.0, 0.0, 0.0])
    q = lim.limit(target, 1.0 + PERIOD)
    step = VMAX[0] * PERIOD
    assert q[0] == pytest.approx(step) and q[1] == pytest.approx(-step) and q[2] == pytest.approx(0.0001)
    assert lim.prev_cmd is q and lim.prev_t == 1.0 + PERIOD
    # a long gap allows only two periods' step; a clock that went back allows none
    q2 = lim.limit(target, 5.0)
    assert q2[0] == pytest.approx(3 * step)
    q3 = lim.limit(target, 4.0)
    assert np.array_equal(q3, q2)


def test_the_limiter_keeps_the_margin_inside_finite_limits_only():
    lower = np.array([-1.0, -1.0, -np.inf, -1.0, -1.0, -1.0])
    upper = np.array([1.0, 1.0, np.inf, 1.0, 1.0, 1.0])
    lim = Limiter(lower, upper, 0.05, np.full(6, 1e6), PERIOD)
    assert lim.clip(np.full(6, 10.0))[0] == pytest.approx(0.95)
    assert lim.clip(np.full(6, 10.0))[2] == 10.0             # a continuous joint stays unclamped
    lim.prev_cmd, lim.prev_t = np.zeros(6), 0.0
    q = lim.limit(np.full(6, -10.0), PERIOD)
    assert q[0] == pytest.approx(-0.95) and q[2] == pytest.approx(-10.0)


def test_clock_and_limiter_together_stream_a_move_within_its_limits():
    # the stream as the driver runs it, a stall halfway: the commands never exceed the speed limit and
    # end exactly on the goal
    q0, q1 = np.zeros(6), np.deg2rad([30.0, -20.0, 10.0, 0.0, 5.0, 0.0])
    traj = min_jerk_move(q0, q1, VMAX, rate_hz=100.0)
    c = TrajectoryClock(PERIOD, ACC)
    lim = Limiter(np.full(6, -3.0), np.full(6, 3.0), 0.01, VMAX, PERIOD)
    lim.prev_cmd, lim.prev_t = q0.copy(), 0.0
    now, cmds, times = 0.0, [], []
    while c.t_traj < traj.duration + 0.05:
        now += 0.2 if len(cmds) == 60 else PERIOD
        cmds.append(lim.limit(traj.sample(c.advance(traj, now)), now).copy())
        times.append(now)
    speed = np.abs(np.diff(cmds, axis=0)) / np.diff(times)[:, None]
    assert np.all(speed <= VMAX + 1e-9)
    assert np.allclose(cmds[-1], q1) and c.held_back > 0.15

"""TorqueMode on its own, through its explicit interface (the readings it is given, no driver, no link):
the per-cycle command, the speed check and the recording. The handshakes over a bus are covered with
the fake arm in tests/test_kinova_driver.py."""
import threading

import numpy as np
import pytest

from jaco_teach.kinova import protocol as p
from jaco_teach.kinova.bus import Readings
from jaco_teach.kinova.settings import DriverConfig
from jaco_teach.kinova.torque_mode import TorqueMode

D2R = np.pi / 180.0
LOWER = np.full(6, -2.0)
UPPER = np.full(6, 2.0)
VMAX = np.full(6, 1.0)               # rad/s
TAU_MAX = np.array([40.0, 80.0, 40.0, 20.0, 20.0, 20.0])


class _Model:
    def gravity(self, q):
        return np.array([0.0, 30.0, -10.0, 1.0, 0.0, 0.0])


class _NoClock:
    def __call__(self):
        raise AssertionError("commands and the speed check must not read the clock")


def _mode(scale=1.0):
    cfg = DriverConfig().torque
    r = Readings(threading.RLock())
    tm = TorqueMode(cfg, 0.01, _Model(), LOWER, UPPER, VMAX, TAU_MAX, bus=None, readings=r, clock=_NoClock())
    tm.gravity_scale = scale
    return tm, r, cfg


def _torques(cmds):
    return np.array([p.decode_torque_command(cmds[j]).torque for j in range(6)])


def test_the_command_is_our_gravity_at_rest_away_from_the_stops():
    tm, r, cfg = _mode()
    cmds = tm.commands()
    assert sorted(cmds) == list(range(6)) and all(m.destination == p.JOINT_ADDRESSES[j] for j, m in cmds.items())
    assert _torques(cmds) == pytest.approx([0.0, 30.0, -10.0, 1.0, 0.0, 0.0], abs=1e-5)
    r.q[1] = 0.5
    assert p.decode_torque_command(tm.commands()[1]).position == pytest.approx(0.5 / D2R, rel=1e-6)
    tm.gravity_scale = 0.0
    assert _torques(tm.commands()) == pytest.approx(np.zeros(6), abs=1e-6)


def test_springs_near_the_stops_a_brake_above_the_speed_and_the_torque_limit():
    tm, r, cfg = _mode(scale=0.0)
    r.q[0] = UPPER[0] - cfg.limit_margin + 0.1             # 0.1 rad into the margin: pushed back
    r.qd[3] = -(cfg.brake_speed_fraction * VMAX[3] + 0.2)  # 0.2 rad/s too fast: braked against its motion
    r.q[2] = LOWER[2] - 10.0                               # far past the stop: the spring is clipped
    tau = _torques(tm.commands())
    assert tau[0] == pytest.approx(-cfg.limit_stiffness * 0.1, rel=1e-5)
    assert tau[3] == pytest.approx(cfg.brake_gain * 0.2, rel=1e-5)
    assert tau[2] == pytest.approx(TAU_MAX[2], rel=1e-6)


def test_too_fast_names_the_first_joint_beyond_the_exit_speed():
    tm, r, cfg = _mode()
    assert tm.too_fast() == ""
    r.qd[4] = cfg.exit_speed_fraction * VMAX[4] * 1.01
    r.qd[5] = -2.0
    why = tm.too_fast()
    assert why.startswith("joint 5 moved at") and "demonstration ended" in why


def test_the_recording_is_kept_until_it_is_taken_once():
    tm, r, _ = _mode()
    assert tm.take_recording() is None
    from jaco_teach.kinova.driver_types import _Demo
    tm.demo = _Demo(10.0)
    for k in range(3):
        r.q[:] = k
        tm.record(10.0 + 0.01 * k)
    tm.store_recording("stopped by request")
    assert tm.demo is None
    rec = tm.take_recording()
    assert rec.t == pytest.approx([0.0, 0.01, 0.02]) and rec.q.shape == (3, 6) and rec.q[2, 0] == 2.0
    assert rec.message == "stopped by request" and tm.take_recording() is None
    tm.store_recording("nothing running")                  # no demonstration: nothing is kept
    assert tm.recording is None


def test_the_validation_poll_visits_every_actuator_in_turn():
    tm, _, _ = _mode()
    seen = [tm.poll_request().destination for _ in range(12)]
    assert sorted(seen[:6]) == sorted(p.JOINT_ADDRESSES) and seen[:6] == seen[6:]

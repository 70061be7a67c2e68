"""Fault requests on the fake arm (what ~fake_arm/inject does), and its one-instant report."""
from __future__ import annotations

import numpy as np
import pytest

from jaco_teach.kinova.fault_requests import FAULTS, apply_fault
from jaco_teach.kinova.settings import FakeArmConfig
from jaco_teach.kinova.sim import SimArm
from jaco_teach.robot.model import ArmModel

MODEL = ArmModel.default()


@pytest.fixture
def sim():
    s = SimArm("test_fault_requests", FakeArmConfig(), driver_model=MODEL)
    yield s
    s.close()


def test_each_fault_is_set_and_clear_undoes_them(sim):
    f = sim.fake
    wd0 = f.cfg.watchdog_timeout
    apply_fault(f, "drop_rate", 0.2)
    apply_fault(f, "corrupt_rate", 0.05)
    apply_fault(f, "latency", 0.01)
    apply_fault(f, "silent", 1)
    apply_fault(f, "torque_sensor_offset", values=[0.5] * 6)
    apply_fault(f, "external_torque", values=[1, 0, 0, 0, 0, 0.5])
    apply_fault(f, "watchdog_timeout", 0.004)
    assert (f.faults.drop_rate, f.faults.corrupt_rate, f.faults.latency, f.faults.silent) == (0.2, 0.05, 0.01, True)
    assert f.faults.torque_sensor_offset == (0.5,) * 6 and f.cfg.watchdog_timeout == 0.004
    assert np.allclose(f.plant.tau_ext, [1, 0, 0, 0, 0, 0.5])
    apply_fault(f, "clear")
    assert (f.faults.drop_rate, f.faults.silent, f.faults.torque_sensor_offset) == (0.0, False, (0.0,) * 6)
    assert f.cfg.watchdog_timeout == wd0 and not np.any(f.plant.tau_ext)


@pytest.mark.parametrize("fault,kw,pattern", [
    ("drop_rate", {"value": 1.5}, "drop_rate must be within 0..1"),
    ("latency", {"value": -0.1}, "latency must be within 0..1 s"),
    ("watchdog_timeout", {"value": 0.0}, "watchdog timeout must be within 0.001..5 s"),
    ("external_torque", {"values": [1.0, 2.0]}, "6 finite values"),
    ("external_torque", {"values": [float("nan")] * 6}, "6 finite values"),
    ("torque_sensor_offset", {"values": [0.1] * 5}, "needs 6 values"),
    ("hardware_error", {"joint": 7}, "joint index must be 0..5"),
    ("hardware_error", {"kind": "MELTED"}, "unknown error kind 'MELTED'"),
    ("gremlins", {}, "unknown fault 'gremlins'"),
])
def test_a_bad_request_is_refused_and_changes_nothing(sim, fault, kw, pattern):
    f = sim.fake
    before = (f.faults, f.cfg, f.plant.tau_ext.copy(), [a.fault for a in f.actuators])
    from dataclasses import replace
    before = (replace(before[0]),) + before[1:]
    with pytest.raises(ValueError, match=pattern):
        apply_fault(f, fault, **kw)
    assert f.faults == before[0] and f.cfg == before[1]
    assert np.array_equal(f.plant.tau_ext, before[2]) and [a.fault for a in f.actuators] == before[3]


def test_a_hardware_error_faults_that_actuator(sim):
    apply_fault(sim.fake, "hardware_error", joint=2, kind="TEMPERATURE")
    assert sim.fake.report().fault[2] == "TEMPERATURE"
    assert [n for i, n in enumerate(sim.fake.report().fault) if i != 2] == ["NONE"] * 5


def test_every_listed_fault_is_known():
    for fault in FAULTS:
        assert fault in apply_fault.__doc__


def test_the_report_is_a_copy_of_one_instant(sim):
    sim.clock.sleep(0.05)
    r = sim.fake.report()
    assert r.time == pytest.approx(sim.fake.time) and r.position.shape == (6,)
    q = r.position.copy()
    sim.clock.sleep(0.05)
    assert np.array_equal(r.position, q)  # not a view of the moving plant
    assert sim.fake.report().time > r.time

"""Shared rig of the driver tests: a lockstep fake arm and a started driver on one simulated clock."""
from __future__ import annotations

import itertools

from jaco_teach.kinova.driver import Driver
from jaco_teach.robot.model import ArmModel
from jaco_teach.kinova.settings import DriverConfig, FakeArmConfig
from jaco_teach.kinova.sim import SimArm

MODEL = ArmModel.default()
_ids = itertools.count()


def make_rig(fake_cfg: FakeArmConfig | None = None, drv_cfg: DriverConfig | None = None):
    """(SimArm, Driver) connected and started; close the driver, then the rig."""
    sim = SimArm(f"test_rig_{next(_ids)}", fake_cfg or FakeArmConfig(), driver_model=MODEL)
    drv = Driver(sim.host_link(), MODEL, drv_cfg or DriverConfig(), clock=sim.clock)
    drv.connect()
    drv.start()
    return sim, drv

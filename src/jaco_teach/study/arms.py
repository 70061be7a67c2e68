"""Arms for the session built on the real driver: ``DriverArm`` wraps a ROS-free ``kinova.driver.Driver``;
``SimRig`` puts the fake arm and a driver on one python-can ``virtual`` bus in this process (the
virtual interface does not cross processes), speaking the real protocol bytes.
"""
from __future__ import annotations

import itertools
from typing import Any, Optional, Tuple

import numpy as np

from .ports import Arm, ArmError, Followed

_channels = itertools.count()


class DriverArm(Arm):
    """The session's Arm over a running Driver (connected and started by its owner).

    ``execute`` approaches the trajectory's start first (at the driver's home speed; that move is not
    part of the followed trajectory handed to the judge). Driver refusals become ArmError or a failed
    Followed with the driver's reason.
    """

    def __init__(self, driver: Any, approach_fraction: Optional[float] = None) -> None:
        self.driver = driver
        self.approach_fraction = approach_fraction

    def prepare(self, trajectory: Any) -> None:
        """Minimum-jerk move to the trajectory's first pose at ``approach_fraction`` of the speed limits
        (None: the driver's home speed; faster approaches trip the driver's tracking check on big moves)."""
        from jaco_teach.kinova.driver import DriverError
        from jaco_teach.kinova.trajectory import TrajectoryError
        import time
        end = time.monotonic() + 1.5
        while time.monotonic() < end and float(np.max(np.abs(self.driver.joint_state().qd))) > 0.02:
            time.sleep(0.02)        # let the arm settle after a fast swing before the approach
        q0 = np.asarray(trajectory.q, float)[0]
        if np.max(np.abs(q0 - self.driver.joint_state().q)) < 1e-3:
            return
        try:
            res = self.driver.move_to(q0, speed_fraction=self.approach_fraction)
        except (DriverError, TrajectoryError) as exc:
            raise ArmError(f"cannot reach the movement's start: {exc}") from exc
        if not res.ok:
            raise ArmError(f"cannot reach the movement's start: {res.error}")

    def execute(self, trajectory: Any) -> Followed:
        from jaco_teach.kinova.driver import DriverError
        from jaco_teach.kinova.trajectory import TrajectoryError
        try:
            res = self.driver.execute(trajectory, approach=True)
        except (DriverError, TrajectoryError) as exc:
            return Followed(False, np.zeros(0), np.zeros((0, 6)), error=str(exc))
        t = np.asarray(res.t, float)
        q = np.asarray(res.q, float)
        if t.size:
            t = t - t[0]
        return Followed(bool(res.ok), t, q, error=res.error, cancelled=bool(res.cancelled),
                        held_back=float(res.held_back))

    def cancel(self) -> None:
        self.driver.cancel()

    def stop(self) -> None:
        self.driver.stop()

    def start_demonstration(self) -> None:
        from jaco_teach.kinova.driver import DriverError
        try:
            self.driver.start_demonstration()
        except DriverError as exc:
            raise ArmError(str(exc)) from exc

    def stop_demonstration(self) -> Tuple[np.ndarray, np.ndarray]:
        from jaco_teach.kinova.driver import DriverError
        try:
            rec = self.driver.stop_demonstration()
        except DriverError as exc:
            raise ArmError(str(exc)) from exc
        t = np.asarray(rec.t, float)
        return (t - t[0] if t.size else t), np.asarray(rec.q, float)


class SimRig:
    """Fake arm + driver on a private virtual CAN bus, both running; ``arm`` is the session's DriverArm.

    ``driver_config``/``fake_config``: DriverConfig / FakeArmConfig (config/driver.yaml and
    config/fake_arm.yaml when present, else the defaults). ``tracking_tolerance`` (rad) overrides the
    driver's: the fake arm is a Python plant whose timing suffers when the machine is busy, so a
    simulation may widen the check that a real arm needs tight.
    """

    def __init__(self, driver_config: Any = None, fake_config: Any = None, model: Any = None,
                 tracking_tolerance: Optional[float] = None) -> None:
        import dataclasses

        import can
        from jaco_teach.kinova import protocol as p
        from jaco_teach.kinova import settings as ks
        from jaco_teach.kinova.driver import Driver
        from jaco_teach.kinova.fake_arm import make_fake_arm
        from jaco_teach.kinova.link import CanLink
        from jaco_teach.kinova.model import ArmModel
        if driver_config is None:
            try:
                driver_config = ks.load_driver_config()
            except Exception:      # no config/driver.yaml yet: the dataclass defaults
                driver_config = ks.DriverConfig()
        if tracking_tolerance is not None:
            driver_config = dataclasses.replace(driver_config, tracking_tolerance=float(tracking_tolerance))
        if fake_config is None:
            try:
                fake_config = ks.load_fake_arm_config()
            except Exception:
                fake_config = ks.FakeArmConfig()
        self.model = model or ArmModel.default()
        ch = f"jaco_teach_sim_{id(self)}_{next(_channels)}"
        self._buses = [can.Bus(interface="virtual", channel=ch, fd=True) for _ in range(2)]
        self.host_link = CanLink(self._buses[0], accept=[p.HOST])
        self.fake_link = CanLink(self._buses[1], accept=p.JOINT_ADDRESSES)
        self.fake = make_fake_arm(self.fake_link, fake_config, driver_model=self.model)
        self.fake.start()
        self.driver = Driver(self.host_link, self.model, driver_config)
        self.driver.connect()
        self.driver.start()
        self.arm = DriverArm(self.driver)

    def close(self) -> None:
        self.driver.close()
        self.fake.stop()
        for link in (self.host_link, self.fake_link):
            link.close()
        for bus in self._buses:
            try:
                bus.shutdown()
            except Exception:
                pass


class CanRig:
    """The driver on a real python-can bus (lab): ``interface`` e.g. socketcan, ``channel`` e.g. can0."""

    def __init__(self, interface: str, channel: str, driver_config: Any = None, model: Any = None) -> None:
        from jaco_teach.kinova import protocol as p
        from jaco_teach.kinova import settings as ks
        from jaco_teach.kinova.driver import Driver
        from jaco_teach.kinova.link import CanLink, open_can_bus
        from jaco_teach.kinova.model import ArmModel
        if driver_config is None:
            try:
                driver_config = ks.load_driver_config()
            except Exception:
                driver_config = ks.DriverConfig()
        self.model = model or ArmModel.default()
        self.link = CanLink(open_can_bus(interface, channel), accept=[p.HOST], owns_bus=True)
        self.driver = Driver(self.link, self.model, driver_config)
        self.driver.connect()
        self.driver.start()
        self.arm = DriverArm(self.driver)

    def close(self) -> None:
        self.driver.close()
        self.link.close()

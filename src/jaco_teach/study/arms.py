"""Arms for the session built on the real driver: ``DriverArm`` wraps a ROS-free ``kinova.driver.Driver``;
``SimRig`` puts the fake arm and a driver on one in-process CAN bus (``kinova.sim.SimBus``, a python-can
bus that does not cross processes), speaking the real protocol bytes.
"""
from __future__ import annotations

import itertools
from typing import Any, Callable, Optional, Tuple

import numpy as np

from .ports import Arm, ArmError, Followed

_channels = itertools.count()


class DriverArm(Arm):
    """The session's Arm over a running Driver (connected and started by its owner).

    ``execute`` approaches the trajectory's start first (at the driver's home speed; that move is not
    part of the followed trajectory handed to the judge). Driver refusals become ArmError or a failed
    Followed with the driver's reason.
    """

    def __init__(self, driver: Any, approach_fraction: Optional[float] = None,
                 truth: Optional[Callable[[np.ndarray], np.ndarray]] = None) -> None:
        self.driver = driver
        self.approach_fraction = approach_fraction
        self.truth = truth  # simulation only: clock times (M,) s -> true joints (M, 6) rad

    def prepare(self, trajectory: Any) -> None:
        """Minimum-jerk move to the trajectory's first pose at ``approach_fraction`` of the speed limits
        (None: the driver's home speed; faster approaches trip the driver's tracking check on big moves).
        The driver first lets an arm still moving after a fast swing come to rest (on its own clock)."""
        from jaco_teach.kinova.driver import DriverError
        from jaco_teach.kinova.trajectory import TrajectoryError
        q0 = np.asarray(trajectory.q, float)[0]
        if np.max(np.abs(q0 - self.driver.joint_state().q)) < 1e-3:
            return
        try:
            res = self.driver.move_to(q0, speed_fraction=self.approach_fraction)
        except (DriverError, TrajectoryError) as exc:
            raise ArmError(f"cannot reach the movement's start: {exc}") from exc
        if not res.ok:
            raise ArmError(f"cannot reach the movement's start: {res.error}")

    def ready(self) -> Tuple[bool, str]:
        """Ready when the driver holds with a live link and no fault."""
        from jaco_teach.kinova.driver import Mode
        st = self.driver.status()
        if st.mode == Mode.HOLD and st.link_ok and not st.fault:
            return True, ""
        return False, f"driver in {st.mode.value} mode: {st.message}"

    def execute(self, trajectory: Any) -> Followed:
        from jaco_teach.kinova.driver import DriverError
        from jaco_teach.kinova.trajectory import TrajectoryError
        try:
            res = self.driver.execute(trajectory, approach=True)
        except (DriverError, TrajectoryError) as exc:
            return Followed(False, np.zeros(0), np.zeros((0, 6)), error=str(exc))
        t = np.asarray(res.t, float)
        q = np.asarray(res.q, float)
        q_true = self.truth(res.t_start + t) if self.truth is not None and t.size else None
        if t.size:
            t = t - t[0]
        return Followed(bool(res.ok), t, q, error=res.error, cancelled=bool(res.cancelled),
                        held_back=float(res.held_back), q_true=q_true)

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
    """The lockstep simulation rig for a session: fake arm + driver on a private in-process CAN bus, stepped
    by the driver's loop on one :class:`~jaco_teach.clock.SimClock` (``clock``); ``arm`` is the
    session's DriverArm.

    ``driver_config``/``fake_config``: DriverConfig / FakeArmConfig (config/driver.yaml and
    config/fake_arm.yaml by default). ``tracking_tolerance`` (rad) overrides the driver's.
    ``clock``: the SimClock to run on (default: a new one starting at the current unix time, so journal
    stamps read as dates); ``real_time`` paces it against the wall clock (a person takes part).
    """

    def __init__(self, driver_config: Any = None, fake_config: Any = None, model: Any = None,
                 tracking_tolerance: Optional[float] = None, clock: Any = None, real_time: bool = False) -> None:
        import dataclasses
        import time

        from jaco_teach.clock import SimClock
        from jaco_teach.kinova import settings as ks
        from jaco_teach.kinova.driver import Driver
        from jaco_teach.robot.model import ArmModel
        from jaco_teach.kinova.sim import SimArm
        driver_config = driver_config if driver_config is not None else ks.load_driver_config()
        if tracking_tolerance is not None:
            driver_config = dataclasses.replace(driver_config, tracking_tolerance=float(tracking_tolerance))
        fake_config = fake_config if fake_config is not None else ks.load_fake_arm_config()
        self.model = model or ArmModel.default()
        self.clock = clock if clock is not None else SimClock(time.time(), real_time=real_time)
        self.sim = SimArm(f"jaco_teach_sim_{id(self)}_{next(_channels)}", fake_config, driver_model=self.model,
                          clock=self.clock)
        self.fake = self.sim.fake
        self.driver = Driver(self.sim.host_link(), self.model, driver_config, clock=self.clock)
        self.driver.connect()
        self.driver.start()
        self.arm = DriverArm(self.driver, truth=self.sim.true_positions)

    def close(self) -> None:
        self.driver.close()
        self.sim.close()


class CanRig:
    """The driver on a real python-can bus (lab): ``interface`` e.g. socketcan, ``channel`` e.g. can0."""

    def __init__(self, interface: str, channel: str, driver_config: Any = None, model: Any = None) -> None:
        from jaco_teach.kinova import protocol as p
        from jaco_teach.kinova import settings as ks
        from jaco_teach.kinova.driver import Driver
        from jaco_teach.kinova.link import CanLink, open_can_bus
        from jaco_teach.robot.model import ArmModel
        driver_config = driver_config if driver_config is not None else ks.load_driver_config()
        self.model = model or ArmModel.default()
        self.link = CanLink(open_can_bus(interface, channel), accept=[p.HOST], owns_bus=True)
        self.driver = Driver(self.link, self.model, driver_config)
        self.driver.connect()
        self.driver.start()
        self.arm = DriverArm(self.driver)

    def close(self) -> None:
        self.driver.close()
        self.link.close()

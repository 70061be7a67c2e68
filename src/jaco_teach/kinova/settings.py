"""Typed, validated settings of the driver (``config/driver.yaml``) and the fake arm (``config/fake_arm.yaml``).

Angles in the YAML are degrees (as an operator reads them off the arm); the dataclasses hold SI units
(rad, rad/s, N m, s). Each field declares its file key, unit and range (read by
:mod:`jaco_teach.config.reader`, which converts the degrees once); a bad value is refused at load time
with the file and key in the message. Defaults are written once, in SI units.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Mapping, Optional, Tuple

import numpy as np

from ..config import D2R, check_value, read_section, read_settings, setting

_HOME_DEG = (275.0, 175.0, 78.0, 243.0, 83.0, 75.0)  # Kinova's home pose of the j2n6s300
_FRACTION = dict(lo=0, hi=1, lo_open=True)  # (0, 1]


def _deg(default_deg: float, key: str, lo: float, hi: float, unit: str = "deg") -> Any:
    """A field held in rad (rad/s, rad/s^2) and written in the file in degrees under ``key``."""
    return setting(default_deg * D2R, key=key, unit=unit, to=unit.replace("deg", "rad"), lo=lo, hi=hi)


@dataclass(frozen=True)
class TorqueSettings:
    """Torque-mode parameters sent during the handshake and in every 0x200 command."""

    kp: Tuple[int, ...] = setting((1000, 1500, 1000, 1750, 1750, 1750), length=6, lo=0, hi=0xFFFF)
    damping: int = setting(20, lo=0, hi=255)
    control_mode: int = setting(1, lo=0, hi=255)
    max_torque: Tuple[float, ...] = setting((40.0, 80.0, 40.0, 20.0, 20.0, 20.0), length=6, lo=0, lo_open=True,
                                            unit="N m")
    safety_factor: float = setting(1.0, **_FRACTION)  # 1 = off
    gravity_scale: float = setting(1.0, lo=0, hi=1.5)  # 1 = our model's gravity; 0 switches compensation off
    limit_margin: float = _deg(10.0, "limit_margin_deg", 0, 45)  # a virtual spring pushes back this far from a stop
    limit_stiffness: float = setting(60.0, lo=0, hi=1000, unit="N m/rad")
    handshake_timeout: float = setting(0.02, lo=0.001, hi=2.0, unit="s")  # per handshake step
    max_duration: float = setting(600.0, lo=1.0, hi=3600.0, unit="s")  # then the driver ends a demonstration
    brake_speed_fraction: float = setting(0.7, lo=0.1, hi=1.0)  # of a joint's speed limit: above it, braking
    brake_gain: float = setting(40.0, lo=0.0, hi=1000.0, unit="N m s/rad")  # per rad/s above that speed
    exit_speed_fraction: float = setting(0.95, lo=0.1, hi=1.0)  # of the limit: faster ends the demonstration

    def validate(self) -> None:
        """Braking starts below the speed that ends a demonstration."""
        if self.exit_speed_fraction <= self.brake_speed_fraction:
            raise ValueError(f"'exit_speed_fraction' ({self.exit_speed_fraction}) must be above "
                             f"'brake_speed_fraction' ({self.brake_speed_fraction}): braking starts first")


@dataclass(frozen=True)
class DriverConfig:
    """Driver parameters in SI units; see ``config/driver.yaml`` for meaning and defaults."""

    rate_hz: float = setting(100.0, lo=1.0, hi=333.0, unit="Hz")
    retries: int = setting(2, lo=0, hi=5)
    silent_cycles: int = setting(3, lo=1, hi=100)
    reconnect_cycles: int = setting(3, lo=1, hi=100)
    joint_limit_margin: float = _deg(1.0, "joint_limit_margin_deg", 0, 20)
    speed_fraction: float = setting(1.0, **_FRACTION)
    tracking_tolerance: float = _deg(5.0, "tracking_tolerance_deg", 0.1, 90)
    goal_tolerance: float = _deg(1.0, "goal_tolerance_deg", 0.01, 20)
    settle_timeout: float = setting(1.5, lo=0.0, hi=30, unit="s")
    start_tolerance: float = _deg(2.0, "start_tolerance_deg", 0.01, 90)
    home: Tuple[float, ...] = setting(tuple(np.deg2rad(_HOME_DEG)), key="home_deg", unit="deg", to="rad",
                                    length=6)
    home_speed_fraction: float = setting(0.5, **_FRACTION)
    # how fast a stalled trajectory picks up again
    resume_acceleration: float = _deg(200.0, "resume_acceleration_deg", 1, 5000, unit="deg/s^2")
    connect_timeout: float = setting(0.5, lo=0.01, hi=30, unit="s")
    max_trajectory_duration: float = setting(120.0, lo=1, hi=3600, unit="s")
    max_trajectory_points: int = setting(20000, lo=2, hi=1_000_000)
    settle_wait: float = setting(1.5, lo=0.0, hi=30.0, unit="s")  # before a point-to-point move, at most
    still_speed: float = setting(0.02, key="still_speed_deg", unit="deg/s", to="rad/s", lo=0.01, hi=90.0)
    start_settle_tolerance: float = _deg(0.05, "start_settle_tolerance_deg", 0.001, 10.0)  # approached start
    start_hold: float = setting(0.2, lo=0.0, hi=10.0, unit="s")  # then held this long before the movement
    realtime_priority: int = setting(0, lo=0, hi=99)  # SCHED_FIFO priority of the loop thread, 0 = normal
    torque: TorqueSettings = field(default_factory=TorqueSettings)

    @property
    def period(self) -> float:
        """Control period (s)."""
        return 1.0 / self.rate_hz

    def with_rate(self, rate_hz: float) -> "DriverConfig":
        """Copy with another control rate (Hz), checked against ``rate_hz``'s declared range."""
        return replace(self, rate_hz=check_value(DriverConfig, "rate_hz", rate_hz, "driver rate"))


def driver_config_from_dict(cfg: Mapping[str, Any], where: str = "config/driver.yaml") -> DriverConfig:
    """Validate a driver mapping (the YAML's content) into a :class:`DriverConfig`."""
    return read_section(DriverConfig, cfg, where)


def load_driver_config(path=None) -> DriverConfig:
    """``config/driver.yaml`` (or ``path``) as a :class:`DriverConfig`."""
    return read_settings(DriverConfig, "driver", path)


def _six(default: Tuple[float, ...], lo: float, hi: float, unit: Optional[str] = None) -> Any:
    return setting(default, length=6, lo=lo, hi=hi, unit=unit)


@dataclass(frozen=True)
class FakeArmConfig:
    """The fake arm's own body and actuator behaviour, SI units; see ``config/fake_arm.yaml``."""

    mass_scales: Tuple[float, ...] = _six((1.04, 0.97, 1.03, 0.96, 1.05, 0.97), 0.5, 2.0)
    urdf_tensor_masses: Tuple[Optional[float], ...] = setting((None, None, None, 0.1785, 0.1785, 0.727),
                                                              length=6, lo=0, lo_open=True, unit="kg")
    """kg per moving link: the mass the URDF's inertia tensor was computed with (None = its declared mass);
    the plant rescales those tensors to the declared masses (docs/driver.md, "The plant")."""
    dt: float = setting(1e-3, lo=1e-4, hi=1e-3, unit="s")
    model_rate_hz: float = setting(1000.0, lo=10, hi=10000, unit="Hz")
    static_friction: Tuple[float, ...] = _six((1.2, 1.5, 1.2, 0.6, 0.6, 0.6), 0, 50, "N m")
    coulomb_friction: Tuple[float, ...] = _six((0.9, 1.2, 0.9, 0.4, 0.4, 0.4), 0, 50, "N m")
    viscous_friction: Tuple[float, ...] = _six((2.0, 2.5, 2.0, 0.6, 0.6, 0.6), 0, 100, "N m s/rad")
    position_gain: float = setting(50.0, lo=1, hi=500)
    max_acceleration: float = _deg(200.0, "max_acceleration_deg", 1, 10000, unit="deg/s^2")
    initial_position: Tuple[float, ...] = setting(tuple(np.deg2rad(_HOME_DEG)), key="initial_position_deg",
                                                  unit="deg", to="rad", length=6)
    noise_position: float = _deg(0.005, "noise_position_deg", 0, 1)
    noise_velocity: float = _deg(0.05, "noise_velocity_deg", 0, 10, unit="deg/s")
    noise_torque: float = setting(0.05, lo=0, hi=5, unit="N m")
    seed: int = setting(0, lo=0)
    watchdog_timeout: float = setting(0.2, lo=0.001, hi=5, unit="s")
    zero_torque_threshold: float = setting(0.5, lo=0, hi=10, unit="N m")
    zero_check_validity: float = setting(1.0, lo=0.01, hi=60, unit="s")
    switch_max_speed: float = _deg(5.0, "switch_max_speed_deg", 0, 100, unit="deg/s")
    reply_all_values: bool = True
    temperature: float = setting(35.0, lo=-20, hi=120, unit="degC")


def fake_arm_config_from_dict(cfg: Mapping[str, Any], where: str = "config/fake_arm.yaml") -> FakeArmConfig:
    """Validate a fake-arm mapping into a :class:`FakeArmConfig`."""
    return read_section(FakeArmConfig, cfg, where)


def load_fake_arm_config(path=None) -> FakeArmConfig:
    """``config/fake_arm.yaml`` (or ``path``) as a :class:`FakeArmConfig`."""
    return read_settings(FakeArmConfig, "fake_arm", path)

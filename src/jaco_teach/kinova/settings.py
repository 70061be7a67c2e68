"""Typed, validated settings of the driver (``config/driver.yaml``) and the fake arm (``config/fake_arm.yaml``).

Angles in the YAML are degrees (as an operator reads them off the arm); the dataclasses hold SI units
(rad, rad/s, N m, s). Every key is checked once at load time, with the file and key in the message.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Mapping

import numpy as np

from ..config import ConfigError, load_config, reject_unknown, require_number, require_vector

D2R = math.pi / 180.0


def _bool(cfg: Mapping[str, Any], key: str, default: bool, where: str) -> bool:
    v = cfg.get(key, default)
    if not isinstance(v, bool):
        raise ConfigError(f"{where}: '{key}' must be true or false, got {v!r}")
    return v


def _section(cfg: Mapping[str, Any], key: str, where: str) -> dict:
    v = cfg.get(key, {})
    if not isinstance(v, dict):
        raise ConfigError(f"{where}: '{key}' must be a mapping, got {v!r}")
    return v


@dataclass(frozen=True)
class TorqueSettings:
    """Torque-mode parameters sent during the handshake and in every 0x200 command."""

    kp: tuple[int, ...] = (1000, 1500, 1000, 1750, 1750, 1750)
    damping: int = 20
    control_mode: int = 1
    max_torque: tuple[float, ...] = (40.0, 80.0, 40.0, 20.0, 20.0, 20.0)  # N m
    safety_factor: float = 1.0  # 1 = off
    gravity_scale: float = 1.0  # 1 = our model's gravity; 0 switches compensation off (tests)
    limit_margin: float = 10 * D2R  # rad: a virtual spring pushes back this far from a hard stop
    limit_stiffness: float = 60.0  # N m / rad
    handshake_timeout: float = 0.02  # s per handshake step
    max_duration: float = 600.0  # s of recording before the driver ends a demonstration itself
    brake_speed_fraction: float = 0.7  # of a joint's speed limit: above it the driver brakes the joint
    brake_gain: float = 40.0  # N m s/rad of braking torque per rad/s above that speed
    exit_speed_fraction: float = 0.95  # of the speed limit: a joint faster than this ends the demonstration


@dataclass(frozen=True)
class DriverConfig:
    """Driver parameters in SI units; see ``config/driver.yaml`` for meaning and defaults."""

    rate_hz: float = 100.0
    retries: int = 2
    silent_cycles: int = 3
    reconnect_cycles: int = 3
    joint_limit_margin: float = 1.0 * D2R
    speed_fraction: float = 1.0
    tracking_tolerance: float = 5.0 * D2R
    goal_tolerance: float = 1.0 * D2R
    settle_timeout: float = 1.5
    start_tolerance: float = 2.0 * D2R
    home: tuple[float, ...] = tuple(np.deg2rad([275.0, 175.0, 78.0, 243.0, 83.0, 75.0]))
    home_speed_fraction: float = 0.5
    resume_acceleration: float = 200.0 * D2R  # rad/s^2: how fast a stalled trajectory picks up again
    connect_timeout: float = 0.5
    max_trajectory_duration: float = 120.0
    max_trajectory_points: int = 20000
    settle_wait: float = 1.5  # s: before a point-to-point move, wait this long at most for the arm to be still
    still_speed: float = 0.02  # rad/s: every joint slower than this counts as still
    start_settle_tolerance: float = 0.05 * D2R  # rad: an approached start is reached within this
    start_hold: float = 0.2  # s: then held this long before the movement starts
    realtime_priority: int = 0  # SCHED_FIFO priority of the loop thread, 0 = normal scheduling
    torque: TorqueSettings = field(default_factory=TorqueSettings)

    @property
    def period(self) -> float:
        """Control period (s)."""
        return 1.0 / self.rate_hz

    def with_rate(self, rate_hz: float) -> "DriverConfig":
        """Copy with another control rate (validated)."""
        if not (isinstance(rate_hz, (int, float)) and math.isfinite(rate_hz) and 1.0 <= rate_hz <= 333.0):
            raise ConfigError(f"driver rate must be within 1..333 Hz, got {rate_hz!r}")
        return replace(self, rate_hz=float(rate_hz))


DRIVER_KEYS = ("rate_hz", "retries", "silent_cycles", "reconnect_cycles", "joint_limit_margin_deg",
               "speed_fraction", "tracking_tolerance_deg", "goal_tolerance_deg", "settle_timeout",
               "start_tolerance_deg", "home_deg", "home_speed_fraction", "resume_acceleration_deg", "connect_timeout",
               "max_trajectory_duration", "max_trajectory_points", "settle_wait", "still_speed_deg",
               "start_settle_tolerance_deg", "start_hold",
               "realtime_priority", "torque")
TORQUE_KEYS = ("kp", "damping", "control_mode", "max_torque", "safety_factor", "gravity_scale",
               "limit_margin_deg", "limit_stiffness", "handshake_timeout", "max_duration", "brake_speed_fraction",
               "brake_gain", "exit_speed_fraction")


def driver_config_from_dict(cfg: Mapping[str, Any], where: str = "driver.yaml") -> DriverConfig:
    """Validate a driver mapping (the YAML's content) into a :class:`DriverConfig`."""
    reject_unknown(cfg, DRIVER_KEYS, where=where)
    d = DriverConfig()
    t = _section(cfg, "torque", where)
    tw = f"{where}: torque"
    reject_unknown(t, TORQUE_KEYS, where=tw)
    kp = require_vector(t, "kp", where=tw, length=6, default=d.torque.kp)
    for i, k in enumerate(kp):
        if k != int(k) or not 0 <= k <= 0xFFFF:
            raise ConfigError(f"{tw}: 'kp[{i}]' must be a whole number in 0..65535, got {k!r}")
    max_torque = require_vector(t, "max_torque", where=tw, length=6, default=d.torque.max_torque)
    if any(m <= 0 for m in max_torque):
        raise ConfigError(f"{tw}: 'max_torque' entries must be positive N m, got {max_torque}")
    torque = TorqueSettings(
        kp=tuple(int(k) for k in kp),
        damping=int(require_number(t, "damping", where=tw, lo=0, hi=255, integer=True, default=d.torque.damping)),
        control_mode=int(require_number(t, "control_mode", where=tw, lo=0, hi=255, integer=True,
                                        default=d.torque.control_mode)),
        max_torque=tuple(max_torque),
        safety_factor=require_number(t, "safety_factor", where=tw, lo=0, hi=1, lo_open=True,
                                     default=d.torque.safety_factor),
        gravity_scale=require_number(t, "gravity_scale", where=tw, lo=0, hi=1.5, default=d.torque.gravity_scale),
        limit_margin=require_number(t, "limit_margin_deg", where=tw, lo=0, hi=45, default=10.0) * D2R,
        limit_stiffness=require_number(t, "limit_stiffness", where=tw, lo=0, hi=1000,
                                       default=d.torque.limit_stiffness),
        handshake_timeout=require_number(t, "handshake_timeout", where=tw, lo=0.001, hi=2.0,
                                         default=d.torque.handshake_timeout),
        max_duration=require_number(t, "max_duration", where=tw, lo=1.0, hi=3600.0, default=d.torque.max_duration),
        brake_speed_fraction=require_number(t, "brake_speed_fraction", where=tw, lo=0.1, hi=1.0,
                                            default=d.torque.brake_speed_fraction),
        brake_gain=require_number(t, "brake_gain", where=tw, lo=0.0, hi=1000.0, default=d.torque.brake_gain),
        exit_speed_fraction=require_number(t, "exit_speed_fraction", where=tw, lo=0.1, hi=1.0,
                                           default=d.torque.exit_speed_fraction),
    )
    if torque.exit_speed_fraction <= torque.brake_speed_fraction:
        raise ConfigError(f"{tw}: 'exit_speed_fraction' ({torque.exit_speed_fraction}) must be above "
                          f"'brake_speed_fraction' ({torque.brake_speed_fraction}): braking starts first")
    home = require_vector(cfg, "home_deg", where=where, length=6, default=np.rad2deg(d.home))
    return DriverConfig(
        rate_hz=require_number(cfg, "rate_hz", where=where, lo=1.0, hi=333.0, default=d.rate_hz),
        retries=int(require_number(cfg, "retries", where=where, lo=0, hi=5, integer=True, default=d.retries)),
        silent_cycles=int(require_number(cfg, "silent_cycles", where=where, lo=1, hi=100, integer=True,
                                         default=d.silent_cycles)),
        reconnect_cycles=int(require_number(cfg, "reconnect_cycles", where=where, lo=1, hi=100, integer=True,
                                            default=d.reconnect_cycles)),
        joint_limit_margin=require_number(cfg, "joint_limit_margin_deg", where=where, lo=0, hi=20, default=1.0) * D2R,
        speed_fraction=require_number(cfg, "speed_fraction", where=where, lo=0, hi=1, lo_open=True,
                                      default=d.speed_fraction),
        tracking_tolerance=require_number(cfg, "tracking_tolerance_deg", where=where, lo=0.1, hi=90,
                                          default=5.0) * D2R,
        goal_tolerance=require_number(cfg, "goal_tolerance_deg", where=where, lo=0.01, hi=20, default=1.0) * D2R,
        settle_timeout=require_number(cfg, "settle_timeout", where=where, lo=0.0, hi=30, default=d.settle_timeout),
        start_tolerance=require_number(cfg, "start_tolerance_deg", where=where, lo=0.01, hi=90, default=2.0) * D2R,
        home=tuple(float(x) * D2R for x in home),
        home_speed_fraction=require_number(cfg, "home_speed_fraction", where=where, lo=0, hi=1, lo_open=True,
                                           default=d.home_speed_fraction),
        resume_acceleration=require_number(cfg, "resume_acceleration_deg", where=where, lo=1, hi=5000,
                                           default=200.0) * D2R,
        connect_timeout=require_number(cfg, "connect_timeout", where=where, lo=0.01, hi=30,
                                       default=d.connect_timeout),
        max_trajectory_duration=require_number(cfg, "max_trajectory_duration", where=where, lo=1, hi=3600,
                                               default=d.max_trajectory_duration),
        max_trajectory_points=int(require_number(cfg, "max_trajectory_points", where=where, lo=2, hi=1_000_000,
                                                 integer=True, default=d.max_trajectory_points)),
        settle_wait=require_number(cfg, "settle_wait", where=where, lo=0.0, hi=30.0, default=d.settle_wait),
        still_speed=require_number(cfg, "still_speed_deg", where=where, lo=0.01, hi=90.0,
                                   default=math.degrees(d.still_speed)) * D2R,
        start_settle_tolerance=require_number(cfg, "start_settle_tolerance_deg", where=where, lo=0.001, hi=10.0,
                                              default=0.05) * D2R,
        start_hold=require_number(cfg, "start_hold", where=where, lo=0.0, hi=10.0, default=d.start_hold),
        realtime_priority=int(require_number(cfg, "realtime_priority", where=where, lo=0, hi=99, integer=True,
                                             default=d.realtime_priority)),
        torque=torque,
    )


def load_driver_config(path=None) -> DriverConfig:
    """``config/driver.yaml`` (or ``path``) as a :class:`DriverConfig`."""
    return driver_config_from_dict(load_config("driver", path), where=str(path or "driver.yaml"))


@dataclass(frozen=True)
class FakeArmConfig:
    """The fake arm's own body and actuator behaviour, SI units; see ``config/fake_arm.yaml``."""

    mass_scales: tuple[float, ...] = (1.04, 0.97, 1.03, 0.96, 1.05, 0.97)
    urdf_tensor_masses: tuple = (None, None, None, 0.1785, 0.1785, 0.727)
    """kg per moving link: the mass the URDF's inertia tensor was computed with (None = its declared mass);
    the plant rescales those tensors to the declared masses (docs/driver.md, "The plant")."""
    dt: float = 1e-3
    model_rate_hz: float = 1000.0
    static_friction: tuple[float, ...] = (1.2, 1.5, 1.2, 0.6, 0.6, 0.6)
    coulomb_friction: tuple[float, ...] = (0.9, 1.2, 0.9, 0.4, 0.4, 0.4)
    viscous_friction: tuple[float, ...] = (2.0, 2.5, 2.0, 0.6, 0.6, 0.6)
    position_gain: float = 50.0
    max_acceleration: float = 200.0 * D2R
    initial_position: tuple[float, ...] = tuple(np.deg2rad([275.0, 175.0, 78.0, 243.0, 83.0, 75.0]))
    noise_position: float = 0.005 * D2R
    noise_velocity: float = 0.05 * D2R
    noise_torque: float = 0.05
    seed: int = 0
    watchdog_timeout: float = 0.2
    zero_torque_threshold: float = 0.5
    zero_check_validity: float = 1.0
    switch_max_speed: float = 5.0 * D2R
    reply_all_values: bool = True
    temperature: float = 35.0


FAKE_KEYS = ("mass_scales", "urdf_tensor_masses", "dt", "model_rate_hz", "static_friction", "coulomb_friction", "viscous_friction",
             "position_gain", "max_acceleration_deg", "initial_position_deg", "noise_position_deg",
             "noise_velocity_deg", "noise_torque", "seed", "watchdog_timeout", "zero_torque_threshold",
             "zero_check_validity", "switch_max_speed_deg", "reply_all_values", "temperature")


def fake_arm_config_from_dict(cfg: Mapping[str, Any], where: str = "fake_arm.yaml") -> FakeArmConfig:
    """Validate a fake-arm mapping into a :class:`FakeArmConfig`."""
    reject_unknown(cfg, FAKE_KEYS, where=where)
    d = FakeArmConfig()

    def vec(key, default, lo=0.0, hi=math.inf):
        v = require_vector(cfg, key, where=where, length=6, default=default)
        if any(x < lo or x > hi for x in v):
            raise ConfigError(f"{where}: '{key}' entries must be within [{lo}, {hi}], got {v}")
        return tuple(v)

    tensor_masses = cfg.get("urdf_tensor_masses", list(d.urdf_tensor_masses))
    if not isinstance(tensor_masses, (list, tuple)) or len(tensor_masses) != 6 or not all(
            m is None or (isinstance(m, (int, float)) and not isinstance(m, bool) and math.isfinite(m) and m > 0)
            for m in tensor_masses):
        raise ConfigError(f"{where}: 'urdf_tensor_masses' must be 6 entries, each a positive mass in kg or null, "
                          f"got {tensor_masses!r}")
    return FakeArmConfig(
        mass_scales=vec("mass_scales", d.mass_scales, 0.5, 2.0),
        urdf_tensor_masses=tuple(None if m is None else float(m) for m in tensor_masses),
        dt=require_number(cfg, "dt", where=where, lo=1e-4, hi=1e-3, default=d.dt),
        model_rate_hz=require_number(cfg, "model_rate_hz", where=where, lo=10, hi=10000, default=d.model_rate_hz),
        static_friction=vec("static_friction", d.static_friction, 0, 50),
        coulomb_friction=vec("coulomb_friction", d.coulomb_friction, 0, 50),
        viscous_friction=vec("viscous_friction", d.viscous_friction, 0, 100),
        position_gain=require_number(cfg, "position_gain", where=where, lo=1, hi=500, default=d.position_gain),
        max_acceleration=require_number(cfg, "max_acceleration_deg", where=where, lo=1, hi=10000,
                                        default=200.0) * D2R,
        initial_position=tuple(x * D2R for x in require_vector(cfg, "initial_position_deg", where=where, length=6,
                                                               default=np.rad2deg(d.initial_position))),
        noise_position=require_number(cfg, "noise_position_deg", where=where, lo=0, hi=1, default=0.005) * D2R,
        noise_velocity=require_number(cfg, "noise_velocity_deg", where=where, lo=0, hi=10, default=0.05) * D2R,
        noise_torque=require_number(cfg, "noise_torque", where=where, lo=0, hi=5, default=d.noise_torque),
        seed=int(require_number(cfg, "seed", where=where, lo=0, integer=True, default=d.seed)),
        watchdog_timeout=require_number(cfg, "watchdog_timeout", where=where, lo=0.001, hi=5,
                                        default=d.watchdog_timeout),
        zero_torque_threshold=require_number(cfg, "zero_torque_threshold", where=where, lo=0, hi=10,
                                             default=d.zero_torque_threshold),
        zero_check_validity=require_number(cfg, "zero_check_validity", where=where, lo=0.01, hi=60,
                                           default=d.zero_check_validity),
        switch_max_speed=require_number(cfg, "switch_max_speed_deg", where=where, lo=0, hi=100, default=5.0) * D2R,
        reply_all_values=_bool(cfg, "reply_all_values", d.reply_all_values, where),
        temperature=require_number(cfg, "temperature", where=where, lo=-20, hi=120, default=d.temperature),
    )


def load_fake_arm_config(path=None) -> FakeArmConfig:
    """``config/fake_arm.yaml`` (or ``path``) as a :class:`FakeArmConfig`."""
    return fake_arm_config_from_dict(load_config("fake_arm", path), where=str(path or "fake_arm.yaml"))

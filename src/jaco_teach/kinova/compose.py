"""The driver node's parts, wired without ROS: parameters -> :class:`DriverParams` -> :func:`compose_driver`.

The node reads its parameters through any ``get(name, default)`` (rospy.get_param there, a dict in tests),
gets the model, configuration, link, driver and (with ``link: fake``) the simulated arm and its clock back,
and only then creates topics and services. The driver is handed its link; it never builds one.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Optional

from jaco_teach.clock import SimClock
from jaco_teach.robot.model import ArmModel, load_urdf_spec

from .driver import Driver
from .link_factory import OpenedLink, open_link, resolve_kind
from .settings import DriverConfig, load_driver_config


@dataclass(frozen=True)
class DriverParams:
    """What the driver node is told, checked."""

    link: str              # fake | can | sdk (kinova.link_factory's registry; sim = fake)
    interface: str         # can: python-can interface ("" = socketcan)
    channel: Optional[str]  # can: channel ("" = can0); fake: the in-process bus's name (None = jaco_sim)
    config: str            # sdk: YAML path ("" = config/sdk_link.yaml)
    transport: str         # sdk: usb | ethernet ("" = the YAML's)
    library: str           # sdk: path of Kinova's .so ("" = the YAML's)
    rate: float            # [Hz] control rate; 0 = driver.yaml's
    driver_config: str     # YAML path ("" = config/driver.yaml)
    fake_arm_config: str   # YAML path ("" = config/fake_arm.yaml)
    payload: float         # [kg] at the end effector
    gravity_scale: float   # of the model's gravity torques in demonstration; -1 = driver.yaml's
    status_rate: float     # [Hz] of ~status
    publish_fingers: bool  # finger joints at 0 on /joint_states, for the URDF
    real_time: bool        # fake: pace the simulated clock at wall-clock speed

    @classmethod
    def read(cls, get: Callable[[str, Any], Any]) -> "DriverParams":
        """Parameters from ``get(name, default)``; ValueError (ConfigError for the link kind) names the bad one."""
        link = resolve_kind(str(get("link", "fake")))  # "sim" is the older name of "fake"
        rate = float(get("rate", 0.0))
        if rate < 0:
            raise ValueError(f"~rate must be 0 (driver.yaml's) or a rate in Hz, got {rate}")
        payload = float(get("payload", 0.0))
        if not 0.0 <= payload <= 2.6:
            raise ValueError(f"~payload must be within 0..2.6 kg (Kinova's mid-range payload of the Jaco2), got {payload}")
        status_rate = float(get("status_rate", 10.0))
        if status_rate <= 0:
            raise ValueError(f"~status_rate must be above 0 Hz, got {status_rate}")
        channel = get("channel", None)
        return cls(link=link, interface=str(get("interface", "")), channel=None if channel is None else str(channel),
                   config=str(get("config", "")), transport=str(get("transport", "")),
                   library=str(get("library", "")), rate=rate, driver_config=str(get("driver_config", "")),
                   fake_arm_config=str(get("fake_arm_config", "")), payload=payload,
                   gravity_scale=float(get("gravity_scale", -1.0)), status_rate=status_rate,
                   publish_fingers=bool(get("publish_fingers", True)), real_time=bool(get("real_time", False)))


@dataclass
class DriverParts:
    """What :func:`compose_driver` wired. ``opened``: the link and, for link fake, the in-process fake arm
    rig beside it; ``clock``: the rig's simulated clock (the node publishes it on /clock) or None."""

    cfg: DriverConfig
    model: ArmModel
    opened: OpenedLink
    driver: Driver
    clock: Optional[SimClock]

    @property
    def link(self) -> Any:
        """The host's link the driver was handed."""
        return self.opened.link

    @property
    def sim(self) -> Any:
        """The fake arm rig (``kinova.sim.SimArm``) of link fake, else None."""
        return self.opened.sim

    def close(self) -> None:
        """Leave torque mode, stop the loop, then close the link and the fake arm behind it."""
        self.driver.close()
        self.opened.close()


def compose_driver(p: DriverParams, *, sim_start: float = 0.0) -> DriverParts:
    """Model, configuration, link and driver for ``p`` (not connected yet: ``parts.driver.connect()``).

    ``sim_start``: the simulated clock's start (unix s), link fake. Start-up warnings of the link are
    records of the kinova module loggers. Raises ConfigError, LinkError or ValueError with a sentence; nothing is left open then.
    """
    cfg = load_driver_config(p.driver_config or None)
    if p.rate:
        cfg = cfg.with_rate(p.rate)
    model = ArmModel(load_urdf_spec(), payload=p.payload)
    clock = SimClock(sim_start, real_time=p.real_time) if p.link == "fake" else None
    opened = open_link(p.link, {"interface": p.interface, "channel": p.channel or "", "config": p.config,
                                "transport": p.transport, "library": p.library,
                                "fake_arm_config": p.fake_arm_config},
                       model=model, clock=clock)
    try:
        driver = Driver(opened.link, model, cfg, clock=clock)
        if p.gravity_scale >= 0:
            driver.set_gravity_scale(p.gravity_scale)
    except Exception:
        opened.close()
        raise
    return DriverParts(cfg, model, opened, driver, clock)

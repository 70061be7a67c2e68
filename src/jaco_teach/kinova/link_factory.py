"""One registry of the host's link kinds: ``fake``, ``can``, ``sdk``; :func:`open_link` builds any of them.

The driver node asks for a link by name (``~link``) and hands the result to the Driver, which never
builds one.

- ``fake``: the fake arm in this process, on a simulated in-process bus, stepped in lockstep with the
  driver on one :class:`~jaco_teach.clock.SimClock` (:class:`~jaco_teach.kinova.sim.SimArm`). ``sim`` is
  another name for it (``arm:=sim`` in config/study.yaml and sim.launch names the same fake arm), kept so
  older launch lines and parameters work.
- ``can``: a python-can bus to the arm.
- ``sdk``: Kinova's communication-layer library (:class:`~jaco_teach.kinova.sdk.link.SdkLink`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Mapping

from ..config import ConfigError
from . import protocol as p
from .link import CanLink, Link, open_can_bus


@dataclass
class OpenedLink:
    """A host-side link (listening to address 0x00) and what must live beside it.

    ``sim``: the :class:`~jaco_teach.kinova.sim.SimArm` of a ``fake`` link (its fake arm, clock and true
    positions), None for a real transport. :meth:`close` closes both.
    """

    kind: str
    link: Link
    sim: Any = None

    def close(self) -> None:
        """Close the link, then the fake arm behind it (if any)."""
        self.link.close()
        if self.sim is not None:
            self.sim.close()


Opener = Callable[[Mapping[str, Any], "_Context"], OpenedLink]


@dataclass(frozen=True)
class LinkKind:
    """One entry of :data:`KINDS`: its name, what it reaches, the parameters it reads, and its opener."""

    name: str
    summary: str
    params: tuple[str, ...]
    open: Opener


@dataclass(frozen=True)
class _Context:
    model: Any
    clock: Any


def _open_fake(params: Mapping[str, Any], ctx: _Context) -> OpenedLink:
    from .settings import load_fake_arm_config
    from .sim import SimArm

    cfg = load_fake_arm_config(params.get("fake_arm_config") or None)
    sim = SimArm(params.get("channel") or "jaco_sim", cfg, driver_model=ctx.model, clock=ctx.clock)
    return OpenedLink("fake", sim.host_link(), sim)


def _open_can(params: Mapping[str, Any], ctx: _Context) -> OpenedLink:
    bus = open_can_bus(params.get("interface") or "socketcan", params.get("channel") or "can0")
    return OpenedLink("can", CanLink(bus, accept=[p.HOST], owns_bus=True))


def _open_sdk(params: Mapping[str, Any], ctx: _Context) -> OpenedLink:
    from .sdk.link import SdkLink
    from .sdk.settings import load_sdk_link_config

    cfg = load_sdk_link_config(params.get("config") or None, transport=params.get("transport") or None,
                               library=params.get("library") or None)
    return OpenedLink("sdk", SdkLink.open(cfg))


KINDS: dict[str, LinkKind] = {k.name: k for k in (
    LinkKind("fake", "the fake arm in this process, in lockstep on a simulated clock",
             ("fake_arm_config", "channel"), _open_fake),
    LinkKind("can", "a python-can bus to the arm", ("interface", "channel"), _open_can),
    LinkKind("sdk", "Kinova's communication-layer library (RS-485 pass-through)",
             ("config", "transport", "library"), _open_sdk),
)}
"""Every link kind the host can open, by name."""

ALIASES = {"sim": "fake"}
"""Older names of a kind: ``sim`` (the study's ``arm:=sim``) is the ``fake`` link."""


def resolve_kind(kind: str) -> str:
    """The registry's name for ``kind`` (an alias resolved); ConfigError naming the kinds for anything else."""
    name = ALIASES.get(kind, kind)
    if name not in KINDS:
        names = ", ".join(f"'{k}'" for k in KINDS)
        aliases = ", ".join(f"'{a}' = '{k}'" for a, k in ALIASES.items())
        raise ConfigError(f"link kind must be one of {names} (also {aliases}), got {kind!r}")
    return name


def open_link(kind: str, params: Mapping[str, Any] | None = None, *, model: Any = None,
              clock: Any = None) -> OpenedLink:
    """Open a host-side link of ``kind`` (see :data:`KINDS`; aliases in :data:`ALIASES`).

    ``params`` (strings as ROS parameters give them; empty = the default):
    ``fake``: ``fake_arm_config`` (YAML path, default ``config/fake_arm.yaml``), ``channel`` (jaco_sim);
    ``model`` is the driver's :class:`~jaco_teach.robot.model.ArmModel` (the fake arm's body is built
    around it) and ``clock`` the :class:`~jaco_teach.clock.SimClock` to run on (None = a new one at 0 s).
    ``can``: ``interface`` (python-can interface, default socketcan) and ``channel`` (can0).
    ``sdk``: ``config`` (YAML path, None = ``config/sdk_link.yaml``) and overrides ``transport`` (usb |
    ethernet) and ``library`` (path of the .so); empty strings keep the YAML's.
    Start-up warnings (the sdk link's) are records of the kinova module loggers (``jaco_teach.kinova...``).
    Raises ConfigError for an unknown kind or a bad parameter, LinkError (with the reason) when the
    transport cannot be opened.
    """
    k = KINDS[resolve_kind(kind)]
    return k.open(dict(params or {}), _Context(model=model, clock=clock))


def make_link(kind: str, params: Mapping[str, Any] | None = None) -> Link:
    """Just the link of :func:`open_link` (same kinds and parameters).

    For ``fake`` this is the host's end only: the fake arm answers on it, but whoever needs the fake
    arm itself (its true positions, closing it) uses :func:`open_link`, which returns it beside the link.
    """
    return open_link(kind, params).link

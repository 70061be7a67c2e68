"""Build the host's :class:`~jaco_teach.kinova.link.Link` to a real arm from a kind and parameters.

The driver node asks for a link by name (``~link``) and hands the result to the Driver, which never
builds one. ``fake`` (the fake arm in the node's own process) is not made here: it needs the
:class:`~jaco_teach.kinova.sim.SimArm` kept beside the link, which the node owns.
"""
from __future__ import annotations

from typing import Any, Callable, Mapping

from ..config import ConfigError
from . import protocol as p
from .link import CanLink, Link, open_can_bus

KINDS = ("can", "sdk")


def make_link(kind: str, params: Mapping[str, Any] | None = None, *,
              logger: Callable[[str], Any] | None = None) -> Link:
    """A host-side link (listening to address 0x00) of ``kind``.

    ``can``: ``params`` ``interface`` (python-can interface, default socketcan) and ``channel`` (can0).
    ``sdk``: Kinova's library through :class:`~jaco_teach.kinova.sdk_link.SdkLink`; ``params``
    ``config`` (YAML path, None = ``config/sdk_link.yaml``) and optional overrides ``transport``
    (usb | ethernet) and ``library`` (path of the .so); empty strings mean "keep the YAML's".
    ``logger(text)`` gets start-up warnings (the node passes ``rospy.logwarn``).
    Raises ConfigError for an unknown kind or bad parameter, LinkError (with the reason) when the
    transport cannot be opened.
    """
    params = dict(params or {})
    if kind == "can":
        bus = open_can_bus(params.get("interface") or "socketcan", params.get("channel") or "can0")
        return CanLink(bus, accept=[p.HOST], owns_bus=True)
    if kind == "sdk":
        from .sdk_link import SdkLink, load_sdk_link_config

        cfg = load_sdk_link_config(params.get("config") or None,
                                   transport=params.get("transport") or None,
                                   library=params.get("library") or None)
        return SdkLink.open(cfg, logger=logger)
    raise ConfigError(f"link kind must be one of {list(KINDS)} (or 'fake', which the driver node builds itself), "
                      f"got {kind!r}")

"""Settings of the link through Kinova's library (``config/sdk_link.yaml``), on the one config reader."""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Mapping, Tuple

from ...config import read_section, read_settings, setting
from .abi import RS485_MESSAGE_MAX_COUNT, EthernetCommConfig, inet_addr


def _ipv4(v: str) -> str:
    try:
        inet_addr(v)
    except ValueError:
        raise ValueError("a dotted IPv4 address (a.b.c.d)") from None
    return v


def _folders(v: Tuple[str, ...]) -> Tuple[str, ...]:
    if not all(v):
        raise ValueError("a list of folder paths (none empty)")
    return tuple(os.path.expanduser(x) for x in v)


_PORT = dict(lo=1, hi=65535)


@dataclass(frozen=True)
class EthernetSettings:
    """Addresses of the PC and the arm for the Ethernet library (dotted IPv4 strings, ports, ms)."""

    local_ip: str = setting("192.168.100.10", check=_ipv4)
    subnet_mask: str = setting("255.255.255.0", check=_ipv4)
    robot_ip: str = setting("192.168.100.11", check=_ipv4)
    local_cmd_port: int = setting(25015, **_PORT)
    local_bcast_port: int = setting(25025, **_PORT)
    robot_port: int = setting(55000, **_PORT)
    rx_timeout_ms: int = setting(1000, lo=1, hi=60000)  # ms, handed to the library as it is

    def to_struct(self) -> EthernetCommConfig:
        """The C structure (addresses as ``inet_addr`` gives them)."""
        return EthernetCommConfig(inet_addr(self.local_ip), inet_addr(self.subnet_mask), inet_addr(self.robot_ip),
                                  self.local_cmd_port, self.local_bcast_port, self.robot_port, self.rx_timeout_ms)


@dataclass(frozen=True)
class SdkLinkConfig:
    """Settings of the SDK link, SI units (s); see ``config/sdk_link.yaml``."""

    transport: str = setting("usb", choices=("usb", "ethernet"))
    library: str = ""
    search_dirs: Tuple[str, ...] = setting(("/opt/JACO2SDK/API", "/opt/kinova/API", "/usr/local/lib/kinova",
                                            "/usr/local/lib", "/usr/lib"), check=_folders)
    ethernet: EthernetSettings = field(default_factory=EthernetSettings)
    read_delay: float = setting(0.00125, key="read_delay_ms", unit="ms", to="s", lo=0, hi=50)
    poll_interval: float = setting(0.0005, key="poll_interval_ms", unit="ms", to="s", lo=0.05, hi=20)
    read_batch: int = setting(RS485_MESSAGE_MAX_COUNT, lo=1, hi=64)
    max_reads_per_poll: int = setting(64, lo=1, hi=1000)
    activation_settle: float = setting(0.2, lo=0, hi=5, unit="s")


def sdk_link_config_from_dict(cfg: Mapping[str, Any], where: str = "config/sdk_link.yaml") -> SdkLinkConfig:
    """Validate a mapping (the YAML's content) into a :class:`SdkLinkConfig`; ConfigError names the key."""
    return read_section(SdkLinkConfig, cfg, where)


def load_sdk_link_config(path=None, **overrides) -> SdkLinkConfig:
    """``config/sdk_link.yaml`` (or ``path``) as a :class:`SdkLinkConfig`; ``overrides`` replace top-level
    keys before validation (e.g. ``transport='ethernet'`` from a launch argument; None = keep the file's)."""
    return read_settings(SdkLinkConfig, "sdk_link", path, overrides=overrides)

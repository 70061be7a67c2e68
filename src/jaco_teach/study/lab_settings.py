"""config/lab_network.yaml, validated, as frozen dataclasses (the one config reader): the GUI heartbeat
and its watch (study/gui_watch.py), and the limits of scripts/lab_check (study/lab_checks.py)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional, Tuple

from jaco_teach.config import read_settings, setting

ROLES = ("participant", "experimenter")


def _roles(v: Tuple[str, ...]) -> None:
    bad = [r for r in v if r not in ROLES]
    if bad:
        raise ValueError(f"roles must be among {list(ROLES)}, got {bad}")


@dataclass(frozen=True)
class HeartbeatSettings:
    """The ``heartbeat`` section (units in the file)."""

    rate: float = setting(5.0, lo=0.5, hi=100.0, unit="Hz")
    timeout: float = setting(2.0, lo=0.1, hi=600.0, unit="s")
    poll_period: float = setting(0.1, lo=0.01, hi=600.0, unit="s")
    watch_roles: Tuple[str, ...] = setting(("participant",), check=_roles)
    resume_on_return: bool = setting(True)

    def validate(self) -> None:
        if self.timeout * self.rate < 2.0:
            raise ValueError(f"heartbeat.timeout = {self.timeout} s is less than two heartbeats at {self.rate} Hz; "
                             f"one late heartbeat would pause the session (make it at least {2.0 / self.rate:.2f} s)")
        if self.poll_period > self.timeout:
            raise ValueError(f"heartbeat.poll_period = {self.poll_period} s is longer than heartbeat.timeout")


@dataclass(frozen=True)
class LabCheckSettings:
    """The ``lab_check`` section (units in the file)."""

    max_clock_offset_ms: float = setting(10.0, lo=0, lo_open=True, hi=10000, unit="ms")
    clock_samples: int = setting(9, lo=1, hi=1000)
    connect_timeout: float = setting(2.0, lo=0, lo_open=True, hi=60, unit="s")


@dataclass(frozen=True)
class LabNetworkSettings:
    """config/lab_network.yaml."""

    heartbeat: HeartbeatSettings = field(default_factory=HeartbeatSettings)
    lab_check: LabCheckSettings = field(default_factory=LabCheckSettings)


def load_lab_settings(path: Optional[str] = None) -> LabNetworkSettings:
    """config/lab_network.yaml (or ``path``), validated; ConfigError naming the key otherwise."""
    return read_settings(LabNetworkSettings, "lab_network", path)

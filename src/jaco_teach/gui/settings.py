"""The GUI's settings (``config/gui.yaml``): sizes readable at lab distance, the speed slider's step."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from jaco_teach.config import read_section, read_settings, setting


@dataclass(frozen=True)
class GuiSettings:
    """Checked GUI settings; see ``config/gui.yaml`` for units and meaning."""

    font_pt: int = setting(20, lo=6, hi=96, unit="pt")
    heading_pt: int = setting(28, lo=6, hi=144, unit="pt")
    button_min_height: int = setting(64, lo=16, hi=400, unit="px")
    window_width: int = setting(1400, lo=320, hi=10000, unit="px")
    window_height: int = setting(900, lo=240, hi=10000, unit="px")
    speed_step: float = setting(0.1, lo=0, hi=1, lo_open=True)
    slider_settle_ms: int = setting(300, lo=0, hi=5000)


def settings_from_mapping(cfg: Mapping[str, Any], where: str = "config/gui.yaml") -> GuiSettings:
    """Validate a mapping as in ``config/gui.yaml``; raise ConfigError naming the bad key."""
    return read_section(GuiSettings, cfg, where)


def load_settings() -> GuiSettings:
    """Read and check ``config/gui.yaml`` (once per process)."""
    return read_settings(GuiSettings, "gui")

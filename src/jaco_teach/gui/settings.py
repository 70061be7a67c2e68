"""The GUI's settings (``config/gui.yaml``): sizes readable at lab distance, the speed slider's step."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from jaco_teach.config import load_config, reject_unknown, require_number

_KEYS = ("font_pt", "heading_pt", "button_min_height", "window_width", "window_height", "speed_step",
         "slider_settle_ms")


@dataclass(frozen=True)
class GuiSettings:
    """Checked GUI settings; see ``config/gui.yaml`` for units and meaning."""

    font_pt: int = 20
    heading_pt: int = 28
    button_min_height: int = 64
    window_width: int = 1400
    window_height: int = 900
    speed_step: float = 0.1
    slider_settle_ms: int = 300


def settings_from_mapping(cfg: Mapping[str, Any], where: str = "gui.yaml") -> GuiSettings:
    """Validate a mapping as in ``config/gui.yaml``; raise ConfigError naming the bad key."""
    reject_unknown(cfg, _KEYS, where=where)
    d = GuiSettings()

    def num(key: str, lo: float, hi: float, integer: bool = True, lo_open: bool = False):
        return require_number(cfg, key, where=where, lo=lo, hi=hi, integer=integer,
                              lo_open=lo_open, default=getattr(d, key))

    return GuiSettings(
        font_pt=num("font_pt", 6, 96),
        heading_pt=num("heading_pt", 6, 144),
        button_min_height=num("button_min_height", 16, 400),
        window_width=num("window_width", 320, 10000),
        window_height=num("window_height", 240, 10000),
        speed_step=num("speed_step", 0, 1, integer=False, lo_open=True),
        slider_settle_ms=num("slider_settle_ms", 0, 5000),
    )


def load_settings() -> GuiSettings:
    """Read and check ``config/gui.yaml`` (once per process)."""
    return settings_from_mapping(load_config("gui"), where="config/gui.yaml")

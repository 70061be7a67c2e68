"""Loading and validating the package's YAML configuration (``config/*.yaml``).

Each file is read once per process and cached. The settings modules declare their keys as dataclasses
and read them with :func:`~jaco_teach.config.reader.read_section` (one reader: units, ranges, unknown keys,
null, ``file:key`` messages); a bad value raises :class:`ConfigError` naming the file and the key, so a typo
in the lab's YAML fails at start-up with a sentence instead of deep inside a control loop. The
``require_*``/``reject_unknown`` helpers below are the older per-key checks: no module of this package uses
them any more (every file goes through the reader); they stay for code written against them elsewhere.

This package is the bottom of the layer order: it imports nothing else from jaco_teach.
"""
from __future__ import annotations

import math
import os
from functools import lru_cache
from pathlib import Path
from typing import Any, Mapping, Sequence

import yaml

from .reader import D2R, ConfigError, check_value, param_number, read_section, setting  # noqa: F401  (the package's API)

PACKAGE_ROOT = Path(__file__).resolve().parents[3]
"""The catkin package's root folder (holds ``config/``, ``urdf/``, ``launch/``)."""


def _find_root() -> Path:
    # The devel space's __init__ merges this folder with the checkout, so the source tree is the
    # root unless JACO_TEACH_ROOT says otherwise (an installed package).
    env = os.environ.get("JACO_TEACH_ROOT")
    return Path(env) if env else PACKAGE_ROOT


def config_dir() -> Path:
    """Folder holding the shipped YAML files."""
    return _find_root() / "config"


def package_path(*parts: str) -> Path:
    """Absolute path of a file shipped with the package, e.g. ``package_path('urdf', 'j2n6s300.urdf')``."""
    return _find_root().joinpath(*parts)



def read_yaml(path: os.PathLike | str) -> dict:
    """Read one YAML mapping from ``path``; raise :class:`ConfigError` if it is not a mapping."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"{p}: cannot read configuration: {exc.strerror}") from exc
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"{p}: not valid YAML: {exc}") from exc
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{p}: expected a mapping at the top level, got {type(data).__name__}")
    return data


@lru_cache(maxsize=None)
def _load_cached(path: str) -> dict:
    return read_yaml(path)


def read_settings(cls: type, name: str, path: os.PathLike | str | None = None, *,
                  overrides: Mapping[str, Any] | None = None) -> Any:
    """``config/<name>.yaml`` (or ``path``) read into the settings dataclass ``cls``.

    ``overrides`` replace top-level keys before the check (None values are ignored). Messages name the
    file as ``path`` was given, as ``config/<name>.yaml`` for this checkout's own file, else by its full path
    (an installed package, ``JACO_TEACH_ROOT``).
    """
    raw = load_config(name, path)
    raw.update({k: v for k, v in (overrides or {}).items() if v is not None})
    if path is not None:
        where = str(path)
    elif config_dir().resolve() == (PACKAGE_ROOT / "config").resolve():
        where = f"config/{name}.yaml"
    else:
        where = str(config_dir() / f"{name}.yaml")
    return read_section(cls, raw, where)


def load_config(name: str, path: os.PathLike | str | None = None) -> dict:
    """Return the mapping in ``config/<name>.yaml`` (or ``path``), read once per process.

    The returned dict is a fresh shallow copy, so callers may not corrupt the cache by mutating it.
    """
    p = Path(path) if path is not None else config_dir() / f"{name}.yaml"
    return dict(_load_cached(str(p.resolve())))


def require_number(cfg: Mapping[str, Any], key: str, *, where: str, lo: float | None = None,
                   hi: float | None = None, default: float | None = None,
                   lo_open: bool = False, integer: bool = False) -> float:
    """Read a finite number ``cfg[key]`` within ``[lo, hi]`` (``(lo, hi]`` when ``lo_open``).

    ``where`` names the file or section in the error message.
    """
    if key not in cfg:
        if default is None:
            raise ConfigError(f"{where}: missing required key '{key}'")
        return default
    v = cfg[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(f"{where}: '{key}' must be a number, got {v!r}")
    if integer and int(v) != v:
        raise ConfigError(f"{where}: '{key}' must be a whole number, got {v!r}")
    if not math.isfinite(v):
        raise ConfigError(f"{where}: '{key}' must be finite, got {v!r}")
    if lo is not None and (v < lo or (lo_open and v == lo)):
        raise ConfigError(f"{where}: '{key}' = {v!r} is below its range (must be {'>' if lo_open else '>='} {lo})")
    if hi is not None and v > hi:
        raise ConfigError(f"{where}: '{key}' = {v!r} is above its range (must be <= {hi})")
    return int(v) if integer else float(v)


def require_vector(cfg: Mapping[str, Any], key: str, *, where: str, length: int | None = None,
                   default: Sequence[float] | None = None) -> list[float]:
    """Read a list of finite numbers ``cfg[key]``, of ``length`` entries when given."""
    if key not in cfg:
        if default is None:
            raise ConfigError(f"{where}: missing required key '{key}'")
        return [float(x) for x in default]
    v = cfg[key]
    if not isinstance(v, (list, tuple)):
        raise ConfigError(f"{where}: '{key}' must be a list of numbers, got {v!r}")
    out = []
    for i, x in enumerate(v):
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise ConfigError(f"{where}: '{key}[{i}]' must be a finite number, got {x!r}")
        out.append(float(x))
    if length is not None and len(out) != length:
        raise ConfigError(f"{where}: '{key}' must have {length} entries, got {len(out)}")
    return out


def require_choice(cfg: Mapping[str, Any], key: str, choices: Sequence[str], *, where: str,
                   default: str | None = None) -> str:
    """Read a string ``cfg[key]`` that must be one of ``choices``."""
    if key not in cfg:
        if default is None:
            raise ConfigError(f"{where}: missing required key '{key}'")
        return default
    v = cfg[key]
    if v not in choices:
        raise ConfigError(f"{where}: '{key}' must be one of {list(choices)}, got {v!r}")
    return str(v)


def reject_unknown(cfg: Mapping[str, Any], known: Sequence[str], *, where: str) -> None:
    """Refuse keys that no reader knows: a misspelt key must not silently fall back to a default."""
    unknown = sorted(set(cfg) - set(known))
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {unknown}; known keys are {sorted(known)}")

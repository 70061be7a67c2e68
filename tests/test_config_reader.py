"""The one settings reader (jaco_teach.config.reader): unknown keys, types, ranges, units, sections, null."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, Optional, Tuple

import pytest

from jaco_teach.config import ConfigError, read_settings
from jaco_teach.config.reader import check_value, read_section, setting

W = "lab/arm.yaml"


@dataclass(frozen=True)
class Inner:
    gain: float = setting(2.0, lo=0, hi=10, lo_open=True)
    mode: str = setting("usb", choices=("usb", "ethernet"))
    on: bool = True

    def validate(self) -> None:
        if self.mode == "ethernet" and self.gain > 5:
            raise ValueError("'gain' above 5 needs usb")


@dataclass(frozen=True)
class Outer:
    rate: float = setting(100.0, lo=1, hi=333, unit="Hz")
    retries: int = setting(2, lo=0, hi=5)
    margin: float = setting(1.0 * math.pi / 180, key="margin_deg", unit="deg", to="rad", lo=0, hi=20)
    delay: float = setting(0.00125, key="delay_ms", unit="ms", to="s", lo=0, hi=50)
    home: Tuple[float, ...] = setting((0.0, 0.0), key="home_deg", unit="deg", to="rad", length=2)
    masses: Tuple[Optional[float], ...] = setting((None, 1.0), length=2, lo=0, lo_open=True)
    seed: Optional[int] = setting(None, lo=0)
    trials: int = setting(40, key="session.n_trials", lo=1)
    lang: str = setting("de", key="session.lang", choices=("de", "en"))
    inner: Inner = field(default_factory=Inner)
    raw: Any = None


@dataclass(frozen=True)
class Needs:
    z: float = setting(lo=-2, hi=2, unit="m")
    pair: Tuple[float, float] = setting((0.0, 0.0))


def err(data, cls=Outer) -> str:
    with pytest.raises(ConfigError) as ei:
        read_section(cls, data, W)
    return str(ei.value)


def test_empty_and_null_give_the_defaults():
    assert read_section(Outer, {}, W) == Outer()
    assert read_section(Outer, None, W) == Outer()


def test_unknown_key_is_refused_with_a_close_match():
    msg = err({"retires": 3})
    assert msg.startswith("lab/arm.yaml:retires: ")
    assert "unknown key (did you mean 'retries'?)" in msg and "known keys here:" in msg
    assert "did you mean 'gain'" in err({"inner": {"gian": 1}})
    assert err({"inner": {"gian": 1}}).startswith("lab/arm.yaml:inner.gian: unknown key")
    assert err({"session": {"n_trial": 3}}).startswith("lab/arm.yaml:session.n_trial: unknown key "
                                                        "(did you mean 'n_trials'?)")
    assert "did you mean" not in err({"zzzz": 1})
    # every unknown key of the section is named, each with its own hint
    assert err({"retires": 3, "rat": 5, "zzzz": 1}).startswith(
        "lab/arm.yaml:retires: unknown key (did you mean 'retries'?); also unknown: rat (did you mean 'rate'?); "
        "also unknown: zzzz; known keys here: ")


def test_wrong_types_name_file_key_value_and_expectation():
    assert err({"retries": 1.5}) == "lab/arm.yaml:retries: got 1.5; expected a whole number in 0..5"
    assert err({"rate": "fast"}) == "lab/arm.yaml:rate: got 'fast'; expected a finite number in 1..333 (Hz)"
    assert err({"rate": True}).startswith("lab/arm.yaml:rate: got true; expected a finite number")
    assert err({"rate": float("nan")}).startswith("lab/arm.yaml:rate: got nan; expected a finite number")
    assert err({"inner": {"on": "yes"}}) == "lab/arm.yaml:inner.on: got 'yes'; expected true or false"
    assert err({"inner": {"mode": "serial"}}) == \
        "lab/arm.yaml:inner.mode: got 'serial'; expected 'usb' or 'ethernet'"
    assert err({"home_deg": [1, "x"]}) == "lab/arm.yaml:home_deg[1]: got 'x'; expected a finite number (deg)"
    assert err({"inner": 3}) == "lab/arm.yaml:inner: got 3; expected a mapping (section)"
    assert err({"session": [1]}) == "lab/arm.yaml:session: got [1]; expected a mapping (section)"


def test_out_of_range_and_wrong_length():
    assert err({"rate": 500}) == "lab/arm.yaml:rate: got 500; expected a finite number in 1..333 (Hz)"
    assert err({"inner": {"gain": 0}}) == "lab/arm.yaml:inner.gain: got 0; expected a finite number > 0 and <= 10"
    assert err({"margin_deg": 25}).endswith("expected a finite number in 0..20 (deg)")
    assert err({"home_deg": [1, 2, 3]}) == \
        "lab/arm.yaml:home_deg: got [1, 2, 3]; expected a list of 2 entries, each a finite number (deg)"
    assert err({"seed": -1}) == "lab/arm.yaml:seed: got -1; expected a whole number >= 0 or null"
    assert err({"z": 0, "pair": [1]}, Needs) == \
        "lab/arm.yaml:pair: got [1]; expected a list of 2 entries, each a finite number"


def test_units_are_converted_once_on_reading():
    c = read_section(Outer, {"margin_deg": 10, "delay_ms": 2.5, "home_deg": [90, 180]}, W)
    assert c.margin == 10 * (math.pi / 180.0) and c.delay == 2.5 / 1e3
    assert c.home == (math.pi / 2, math.pi)
    assert isinstance(c.rate, float) and isinstance(c.retries, int)
    assert read_section(Outer, {"rate": 50}, W).rate == 50.0
    # a default is in the field's own unit: not converted again
    assert read_section(Outer, {}, W).margin == Outer().margin
    # a unit without ``to`` is a label: the value stays as written
    @dataclass(frozen=True)
    class KeepsDegrees:
        heading_sd_deg: float = setting(9.0, unit="deg", lo=0, hi=45)
    assert read_section(KeepsDegrees, {"heading_sd_deg": 20}, W).heading_sd_deg == 20.0
    with pytest.raises(ValueError, match="no conversion from 'deg' to 'm'"):
        setting(1.0, unit="deg", to="m")


def test_nested_sections_and_dotted_keys():
    c = read_section(Outer, {"inner": {"gain": 3, "mode": "ethernet"}, "session": {"n_trials": 7}}, W)
    assert c.inner == Inner(gain=3.0, mode="ethernet") and c.trials == 7 and c.lang == "de"
    assert err({"inner": {"gain": 6, "mode": "ethernet"}}) == "lab/arm.yaml:inner: 'gain' above 5 needs usb"


def test_one_null_rule():
    # a section given as null is an empty section
    assert read_section(Outer, {"inner": None, "session": None}, W) == Outer()
    # a value may be null only where its type admits None
    assert read_section(Outer, {"seed": None}, W).seed is None
    assert read_section(Outer, {"masses": [None, 2]}, W).masses == (None, 2.0)
    assert err({"rate": None}) == "lab/arm.yaml:rate: got null; expected a finite number in 1..333 (Hz)"
    assert err({"inner": {"mode": None}}) == "lab/arm.yaml:inner.mode: got null; expected 'usb' or 'ethernet'"
    assert err({"masses": [None, 0]}).startswith("lab/arm.yaml:masses[1]: got 0; expected a finite number > 0")
    # Any passes the raw value through, null included
    assert read_section(Outer, {"raw": {"x": [1]}}, W).raw == {"x": [1]}


def test_required_keys():
    assert err({}, Needs) == "lab/arm.yaml:z: missing; expected a finite number in -2..2 (m)"
    assert read_section(Needs, {"z": 1}, W) == Needs(z=1.0)


def test_coerce_and_check_hooks():
    @dataclass(frozen=True)
    class Hooks:
        waits: str = setting("auto", choices=("auto", "true", "false"),
                             coerce=lambda v: ("true" if v else "false") if isinstance(v, bool) else v)
        dirs: Tuple[str, ...] = setting(("/a",), check=lambda v: _nonempty(v))

    def _nonempty(v):
        if not all(v):
            raise ValueError("a list of folder paths")
        return tuple(x.upper() for x in v)

    assert read_section(Hooks, {"waits": False}, W).waits == "false"
    assert read_section(Hooks, {"dirs": ["/x"]}, W).dirs == ("/X",)
    assert str(pytest.raises(ConfigError, read_section, Hooks, {"dirs": ["", "/y"]}, W).value) == \
        "lab/arm.yaml:dirs: got ['', '/y']; expected a list of folder paths"


def test_check_value_uses_the_fields_declaration():
    assert check_value(Outer, "margin", 10, "launch arg") == 10 * (math.pi / 180.0)
    with pytest.raises(ConfigError, match=r"^launch arg:rate: got 0; expected a finite number in 1..333"):
        check_value(Outer, "rate", 0, "launch arg")


def test_read_settings_names_the_file(tmp_path):
    p = tmp_path / "arm.yaml"
    p.write_text("rate: 100\ninner:\n  gain: 11\n", encoding="utf-8")
    with pytest.raises(ConfigError) as ei:
        read_settings(Outer, "arm", p)
    assert str(ei.value) == f"{p}:inner.gain: got 11; expected a finite number > 0 and <= 10"
    good = tmp_path / "good.yaml"
    good.write_text("rate: 100\nretries: 1\n", encoding="utf-8")
    c = read_settings(Outer, "good", good, overrides={"rate": 50, "retries": None})
    assert (c.rate, c.retries) == (50.0, 1)
    bad = tmp_path / "bad.yaml"
    bad.write_text("rate: [1\n", encoding="utf-8")
    with pytest.raises(ConfigError, match="not valid YAML"):
        read_settings(Outer, "bad", bad)


def test_a_bad_driver_yaml_stops_the_simulation_rig_with_file_and_key(tmp_path, monkeypatch):
    """study/arms.py: no fallback to the defaults when config/driver.yaml is wrong (issue 14)."""
    import shutil

    from jaco_teach.config import config_dir
    from jaco_teach.study.arms import SimRig

    root = tmp_path / "pkg"
    shutil.copytree(config_dir(), root / "config")
    text = (root / "config" / "driver.yaml").read_text(encoding="utf-8")
    (root / "config" / "driver.yaml").write_text(text.replace("retries: 2", "retries: 2.5"), encoding="utf-8")
    monkeypatch.setenv("JACO_TEACH_ROOT", str(root))
    with pytest.raises(ConfigError) as ei:
        SimRig()
    assert str(ei.value) == f"{root / 'config' / 'driver.yaml'}:retries: got 2.5; expected a whole number in 0..5"
    (root / "config" / "driver.yaml").write_text(text.replace("torque:", "torqe:"), encoding="utf-8")
    shutil.move(root / "config", root / "config2")  # a new path: load_config caches by file
    monkeypatch.setenv("JACO_TEACH_ROOT", str(tmp_path / "other"))
    shutil.copytree(root / "config2", tmp_path / "other" / "config")
    with pytest.raises(ConfigError, match=r"driver.yaml:torqe: unknown key \(did you mean 'torque'\?\)"):
        SimRig()


def test_declared_keys_expand_sections_and_dotted_keys():
    from jaco_teach.config.reader import declared_keys
    assert declared_keys(Outer) == ["rate", "retries", "margin_deg", "delay_ms", "home_deg", "masses", "seed",
                                    "session.n_trials", "session.lang", "inner.gain", "inner.mode", "inner.on",
                                    "raw"]


@dataclass(frozen=True)
class Entry:
    seed: int = setting(lo=0)
    count: int = setting(1, lo=1)


@dataclass(frozen=True)
class Sets:
    sets: Dict[str, Entry] = setting(default_factory=dict)


def test_a_section_of_named_entries():
    assert read_section(Sets, {"sets": {"dev": {"seed": 3}, "held": {"seed": 4, "count": 2}}}, W).sets == \
        {"dev": Entry(3, 1), "held": Entry(4, 2)}
    assert err({"sets": {"dev": {"seed": -1}}}, Sets) == \
        "lab/arm.yaml:sets.dev.seed: got -1; expected a whole number >= 0"
    assert err({"sets": {"dev": {"sed": 1}}}, Sets).startswith(
        "lab/arm.yaml:sets.dev.sed: unknown key (did you mean 'seed'?)")
    assert err({"sets": [1]}, Sets) == "lab/arm.yaml:sets: got [1]; expected a mapping of names to a mapping (section)"

"""The study's configuration (``config/study.yaml``), validated, as frozen dataclasses."""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Optional

from jaco_teach.config import (ConfigError, load_config, reject_unknown, require_choice, require_number)


@dataclass(frozen=True)
class StudySettings:
    n_trials: int = 40
    group: int = 2
    lang: str = "de"
    seed: Optional[int] = None
    journal_dir: str = "jaco_teach/journals"
    export_on_finish: bool = True
    arm_recovery_timeout: float = 30.0
    submit_waits_for_marks: str = "auto"
    snapshot_every: int = 10
    snapshot_growth: float = 0.25
    arm: str = "sim"
    kinematic_time_scale: float = 1.0
    sim_tracking_tolerance_deg: float = 5.0
    real_time: bool = False
    driver_ns: str = "/driver"
    driver_timeout: float = 5.0
    judge: str = "sim"
    demo_participant: str = "DEMO01"
    demo_group: int = 2
    demo_n_trials: int = 40
    demo_seed: int = 1
    demo_call_timeout: float = 30.0
    demo_trial_timeout: float = 120.0

    def journal_root(self) -> Path:
        """``journal_dir`` made absolute (relative to ROS_HOME, default ~/.ros)."""
        p = Path(os.path.expanduser(self.journal_dir))
        if p.is_absolute():
            return p
        home = os.environ.get("ROS_HOME") or os.path.expanduser("~/.ros")
        return Path(home) / p


def _section(d: Mapping[str, Any], key: str, where: str) -> Mapping[str, Any]:
    v = d.get(key, {}) or {}
    if not isinstance(v, dict):
        raise ConfigError(f"{where}: '{key}' must be a mapping")
    return v


def study_settings_from_dict(d: Mapping[str, Any], where: str = "config/study.yaml") -> StudySettings:
    """Validate the file's mapping; ConfigError naming the key on a bad value."""
    reject_unknown(d, ("session", "execution", "demo"), where=where)
    s = _section(d, "session", where)
    e = _section(d, "execution", where)
    m = _section(d, "demo", where)
    reject_unknown(s, ("n_trials", "group", "lang", "seed", "journal_dir", "export_on_finish", "arm_recovery_timeout",
                       "submit_waits_for_marks", "snapshot_every", "snapshot_growth"),
                   where=f"{where}: session")
    reject_unknown(e, ("arm", "kinematic_time_scale", "sim_tracking_tolerance_deg", "real_time", "driver_ns",
                       "driver_timeout", "judge"), where=f"{where}: execution")
    reject_unknown(m, ("participant", "group", "n_trials", "seed", "call_timeout", "trial_timeout"), where=f"{where}: demo")
    ws, we, wm = f"{where}: session", f"{where}: execution", f"{where}: demo"
    seed = s.get("seed")
    if seed is not None:
        seed = int(require_number(s, "seed", where=ws, lo=0, integer=True))
    for sec, key, w in ((s, "journal_dir", ws), (e, "driver_ns", we), (m, "participant", wm)):
        if key in sec and not isinstance(sec[key], str):
            raise ConfigError(f"{w}: '{key}' must be a string, got {sec[key]!r}")
    if "export_on_finish" in s and not isinstance(s["export_on_finish"], bool):
        raise ConfigError(f"{ws}: 'export_on_finish' must be true or false")
    if "real_time" in e and not isinstance(e["real_time"], bool):
        raise ConfigError(f"{we}: 'real_time' must be true or false")
    return StudySettings(
        n_trials=int(require_number(s, "n_trials", where=ws, lo=1, hi=10000, integer=True, default=40)),
        group=int(require_number(s, "group", where=ws, lo=1, hi=2, integer=True, default=2)),
        lang=require_choice(s, "lang", ("de", "en"), where=ws, default="de"),
        seed=seed,
        journal_dir=s.get("journal_dir", "jaco_teach/journals"),
        export_on_finish=s.get("export_on_finish", True),
        arm_recovery_timeout=require_number(s, "arm_recovery_timeout", where=ws, lo=0, hi=3600, default=30.0),
        submit_waits_for_marks=_waits(s, ws),
        snapshot_every=int(require_number(s, "snapshot_every", where=ws, lo=1, hi=100000, integer=True, default=10)),
        snapshot_growth=require_number(s, "snapshot_growth", where=ws, lo=0, hi=100, default=0.25),
        arm=require_choice(e, "arm", ("sim", "can", "driver", "kinematic"), where=we, default="sim"),
        kinematic_time_scale=require_number(e, "kinematic_time_scale", where=we, lo=0, hi=100, default=1.0),
        sim_tracking_tolerance_deg=require_number(e, "sim_tracking_tolerance_deg", where=we, lo=0.1, hi=90,
                                                  default=5.0),
        real_time=e.get("real_time", False),
        driver_ns=e.get("driver_ns", "/driver"),
        driver_timeout=require_number(e, "driver_timeout", where=we, lo=0, lo_open=True, default=5.0),
        judge=require_choice(e, "judge", ("sim", "none"), where=we, default="sim"),
        demo_participant=m.get("participant", "DEMO01"),
        demo_group=int(require_number(m, "group", where=wm, lo=1, hi=2, integer=True, default=2)),
        demo_n_trials=int(require_number(m, "n_trials", where=wm, lo=1, hi=10000, integer=True, default=40)),
        demo_seed=int(require_number(m, "seed", where=wm, lo=0, integer=True, default=1)),
        demo_call_timeout=require_number(m, "call_timeout", where=wm, lo=0, lo_open=True, default=30.0),
        demo_trial_timeout=require_number(m, "trial_timeout", where=wm, lo=0, lo_open=True, default=120.0),
    )


def _waits(s: Mapping[str, Any], where: str) -> str:
    v = s.get("submit_waits_for_marks", "auto")
    if v is True or v is False:
        return "true" if v else "false"
    if v not in ("auto", "true", "false"):
        raise ConfigError(f"{where}: 'submit_waits_for_marks' must be auto, true or false, got {v!r}")
    return str(v)


def submit_waits(setting: str, judged: bool) -> bool:
    """Whether Absenden waits for both hit marks: ``auto`` waits when no judge marks them (real arm)."""
    return setting == "true" or (setting == "auto" and not judged)


def load_study_settings(path: Optional[str] = None) -> StudySettings:
    """config/study.yaml (or ``path``), validated."""
    return study_settings_from_dict(load_config("study", path), where=path or "config/study.yaml")

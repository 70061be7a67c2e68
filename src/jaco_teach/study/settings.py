"""The study's configuration (``config/study.yaml``), validated, as frozen dataclasses."""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Optional

from jaco_teach.config import read_section, read_settings, setting


def _yes_no(v: Any) -> Any:
    # YAML reads an unquoted true/false as a boolean; the setting's values are strings
    return ("true" if v else "false") if isinstance(v, bool) else v


@dataclass(frozen=True)
class StudySettings:
    """config/study.yaml, flat: ``demo_*`` fields come from its ``demo`` section, the execution ones from
    ``execution``, the rest from ``session`` (the file keys are declared on the fields)."""

    n_trials: int = setting(40, key="session.n_trials", lo=1, hi=10000)
    group: int = setting(2, key="session.group", lo=1, hi=2)
    lang: str = setting("de", key="session.lang", choices=("de", "en"))
    seed: Optional[int] = setting(None, key="session.seed", lo=0)
    journal_dir: str = setting("jaco_teach/journals", key="session.journal_dir")
    export_on_finish: bool = setting(True, key="session.export_on_finish")
    arm_recovery_timeout: float = setting(30.0, key="session.arm_recovery_timeout", lo=0, hi=3600, unit="s")
    submit_waits_for_marks: str = setting("auto", key="session.submit_waits_for_marks",
                                          choices=("auto", "true", "false"), coerce=_yes_no)
    snapshot_every: int = setting(10, key="session.snapshot_every", lo=1, hi=100000)
    snapshot_growth: float = setting(0.25, key="session.snapshot_growth", lo=0, hi=100)
    # the real arm is "driver": the driver node's link:=can or link:=sdk
    arm: str = setting("sim", key="execution.arm", choices=("sim", "driver", "kinematic"))
    kinematic_time_scale: float = setting(1.0, key="execution.kinematic_time_scale", lo=0, hi=100)
    sim_tracking_tolerance_deg: float = setting(5.0, key="execution.sim_tracking_tolerance_deg", lo=0.1, hi=90,
                                                unit="deg")
    real_time: bool = setting(False, key="execution.real_time")
    driver_ns: str = setting("/driver", key="execution.driver_ns")
    driver_timeout: float = setting(5.0, key="execution.driver_timeout", lo=0, lo_open=True, unit="s")
    judge: str = setting("sim", key="execution.judge", choices=("sim", "none"))
    demo_participant: str = setting("DEMO01", key="demo.participant")
    demo_group: int = setting(2, key="demo.group", lo=1, hi=2)
    demo_n_trials: int = setting(40, key="demo.n_trials", lo=1, hi=10000)
    demo_seed: int = setting(1, key="demo.seed", lo=0)
    demo_call_timeout: float = setting(30.0, key="demo.call_timeout", lo=0, lo_open=True, unit="s")
    demo_trial_timeout: float = setting(120.0, key="demo.trial_timeout", lo=0, lo_open=True, unit="s")

    def journal_root(self) -> Path:
        """``journal_dir`` made absolute (relative to ROS_HOME, default ~/.ros)."""
        p = Path(os.path.expanduser(self.journal_dir))
        if p.is_absolute():
            return p
        home = os.environ.get("ROS_HOME") or os.path.expanduser("~/.ros")
        return Path(home) / p


def study_settings_from_dict(d: Mapping[str, Any], where: str = "config/study.yaml") -> StudySettings:
    """Validate the file's mapping; ConfigError naming the key on a bad value."""
    return read_section(StudySettings, d, where)


def submit_waits(setting: str, judged: bool) -> bool:
    """Whether Absenden waits for both hit marks: ``auto`` waits when no judge marks them (real arm)."""
    return setting == "true" or (setting == "auto" and not judged)


def load_study_settings(path: Optional[str] = None) -> StudySettings:
    """config/study.yaml (or ``path``), validated."""
    return read_settings(StudySettings, "study", path)

"""Every shipped YAML loads, and what the loaders make of it (and of an empty file) is exactly what the
loaders made of it before the one-reader refactoring (issue 14).

``tests/fixtures/config/loaded_values.json`` was written by this file's ``__main__`` against the hand-written
readers, in the commit before any of them was replaced; the test compares the current loaders with it,
value by value and type by type (a float that became an int, or a 1-ulp difference from converting degrees
another way, fails). Regenerate it only for a deliberate change of a shipped value, and say so in the commit.
"""
from __future__ import annotations

import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np

from jaco_teach.config import config_dir, package_path

FIXTURE = Path(__file__).resolve().parent / "fixtures" / "config" / "loaded_values.json"

SHIPPED = {"driver.yaml", "fake_arm.yaml", "gui.yaml", "learner.yaml", "learner_paper.yaml", "sdk_link.yaml",
           "study.yaml", "task.yaml", "worlds.yaml", "lab_network.yaml"}
# lab_network.yaml (issue 18) came after the one-reader refactoring: it has no pre-refactoring picture in the
# fixture; its keys are held to the file by test_every_declared_key_is_written_in_its_shipped_file.


def tagged(v):
    """A JSON-able picture of ``v`` that keeps each leaf's type (bool, int, float, str, null)."""
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        return {"@": type(v).__name__, **{f.name: tagged(getattr(v, f.name)) for f in dataclasses.fields(v)}}
    if isinstance(v, dict):
        return {"@": "dict", **{str(k): tagged(x) for k, x in v.items()}}
    if isinstance(v, (list, tuple)):
        return {"@": type(v).__name__, "items": [tagged(x) for x in v]}
    if isinstance(v, np.ndarray):
        return {"@": "ndarray", "items": [tagged(x) for x in v.tolist()]}
    if v is None or isinstance(v, (bool, str)):
        return v
    if isinstance(v, (int, np.integer)):
        return {"@": "int", "v": int(v)}
    if isinstance(v, (float, np.floating)):
        f = float(v)
        return {"@": "float", "v": f.hex() if math.isfinite(f) else repr(f)}
    raise TypeError(f"no picture for {type(v).__name__}")


def loaded_values() -> dict:
    """What every loader makes of the shipped files and of an empty mapping."""
    from jaco_teach.gui.settings import load_settings, settings_from_mapping
    from jaco_teach.kinova.sdk_link import load_sdk_link_config, sdk_link_config_from_dict
    from jaco_teach.kinova.settings import (driver_config_from_dict, fake_arm_config_from_dict, load_driver_config,
                                            load_fake_arm_config)
    from jaco_teach.learning.settings import LearnerConfig, load_learner_config
    from jaco_teach.study.settings import load_study_settings, study_settings_from_dict
    from jaco_teach.task.participants import participant_params
    from jaco_teach.task.settings import load_task_config
    from jaco_teach.task.worlds import load_worlds_config

    out = {
        "driver.yaml": load_driver_config(),
        "driver.yaml(path)": load_driver_config(str(config_dir() / "driver.yaml")),
        "driver{}": driver_config_from_dict({}),
        "rostest/wall_clock_driver.yaml": load_driver_config(
            str(Path(__file__).resolve().parent / "rostest" / "wall_clock_driver.yaml")),
        "fake_arm.yaml": load_fake_arm_config(),
        "fake_arm{}": fake_arm_config_from_dict({}),
        "gui.yaml": load_settings(),
        "gui{}": settings_from_mapping({}),
        "learner.yaml": load_learner_config(),
        "learner_paper.yaml": load_learner_config(str(package_path("config", "learner_paper.yaml"))),
        "learner{}": LearnerConfig.from_dict({}),
        "sdk_link.yaml": load_sdk_link_config(),
        "sdk_link.yaml(ethernet)": load_sdk_link_config(transport="ethernet", library="/x/libk.so"),
        "sdk_link{}": sdk_link_config_from_dict({}),
        "study.yaml": load_study_settings(),
        "study{}": study_settings_from_dict({}),
        "task.yaml": load_task_config(),
        "worlds.yaml": load_worlds_config(),
        "task.yaml:participants": participant_params(load_task_config().participants),
        "participants{}": participant_params({}),
    }
    return {k: tagged(v) for k, v in out.items()}


def test_every_shipped_yaml_is_covered():
    assert {p.name for p in config_dir().glob("*.yaml")} == SHIPPED


def test_every_declared_key_is_written_in_its_shipped_file():
    """A setting added to a dataclass is also written (with its unit comment) in the YAML people edit."""
    from jaco_teach.config import read_yaml
    from jaco_teach.config.reader import declared_keys
    from jaco_teach.gui.settings import GuiSettings
    from jaco_teach.kinova.sdk.settings import SdkLinkConfig
    from jaco_teach.kinova.settings import DriverConfig, FakeArmConfig
    from jaco_teach.learning.settings import LearnerConfig
    from jaco_teach.study.lab_settings import LabNetworkSettings
    from jaco_teach.study.settings import StudySettings
    from jaco_teach.task.settings import TaskConfig

    def written(d, key):
        for part in key.split("."):
            if not isinstance(d, dict) or part not in d:
                return False
            d = d[part]
        return True

    for cls, name in ((DriverConfig, "driver"), (FakeArmConfig, "fake_arm"), (SdkLinkConfig, "sdk_link"),
                      (LearnerConfig, "learner"), (StudySettings, "study"), (TaskConfig, "task"),
                      (GuiSettings, "gui"), (LabNetworkSettings, "lab_network")):
        keys = declared_keys(cls)
        assert len(keys) == len(set(keys)) and keys, name
        data = read_yaml(config_dir() / f"{name}.yaml")
        assert [k for k in keys if not written(data, k)] == [], name


def test_loaders_give_what_they_gave_before_the_refactoring():
    want = json.loads(FIXTURE.read_text(encoding="utf-8"))
    got = loaded_values()
    assert sorted(got) == sorted(want)
    for name in want:
        assert got[name] == want[name], name


if __name__ == "__main__":  # python tests/test_config_roundtrip.py: rewrite the fixture from today's loaders
    FIXTURE.parent.mkdir(parents=True, exist_ok=True)
    FIXTURE.write_text(json.dumps(loaded_values(), indent=1, sort_keys=True) + "\n", encoding="utf-8")
    print(f"wrote {FIXTURE}", file=sys.stderr)

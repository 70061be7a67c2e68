"""Building a learner from the shipped configuration (config/learner.yaml and config/task.yaml)."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Optional

import numpy as np

from .checker import TrajectoryChecker
from .learner import Learner
from .promp import MovementModel
from .settings import LearnerConfig, load_learner_config


@dataclass(frozen=True)
class Parts:
    """The shared, stateless pieces a learner is built from (safe to reuse across learners)."""

    config: LearnerConfig
    task: object              # jaco_teach.task.settings.TaskConfig
    arm: object               # jaco_teach.kinova.model.ArmModel
    model: MovementModel
    checker: TrajectoryChecker
    initial_mean: np.ndarray  # (D*K,) rad, the initial swing fitted into the model


@lru_cache(maxsize=None)
def default_parts() -> Parts:
    """Parts from the shipped configuration and arm model (built once per process)."""
    from jaco_teach.kinova.model import ArmModel
    from jaco_teach.task.settings import load_task_config
    return make_parts(load_learner_config(), load_task_config(), ArmModel.default())


def make_parts(config: LearnerConfig, task, arm) -> Parts:
    """Model, checker and initial mean for ``config``, ``task`` (TaskConfig) and ``arm`` (ArmModel)."""
    model = MovementModel(config.promp)
    checker = TrajectoryChecker.from_config(arm, config.checker, task)
    mean = model.fit_waypoints(task.swing_times, task.swing_joints)
    mean.setflags(write=False)
    return Parts(config, task, arm, model, checker, mean)


def make_learner(seed: int, parts: Optional[Parts] = None) -> Learner:
    """A fresh learner seeded with ``seed`` starting from the initial swing."""
    p = parts or default_parts()
    return Learner(p.config, p.model, p.checker, seed, initial_mean=p.initial_mean.copy())


def restore_learner(state: str, parts: Optional[Parts] = None) -> Learner:
    """A learner restored from ``Learner.to_json()`` output."""
    p = parts or default_parts()
    return Learner.from_json(state, p.model, p.checker)

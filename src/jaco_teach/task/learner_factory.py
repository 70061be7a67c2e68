"""Building the learner for this task from the shipped configuration (config/learner.yaml, config/task.yaml
and the arm model): the one place where the learner, the task and the robot model meet. It lives in the task
layer because the learner itself knows nothing of the task (docs/architecture.md)."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Optional

import numpy as np

from jaco_teach.learning.checker import TrajectoryChecker
from jaco_teach.learning.learner import Learner
from jaco_teach.learning.promp import MovementModel
from jaco_teach.learning.settings import LearnerConfig, load_learner_config
from jaco_teach.robot.model import ArmModel

from .settings import TaskConfig, load_task_config


@dataclass(frozen=True)
class Parts:
    """The shared, stateless pieces a learner is built from (safe to reuse across learners)."""

    config: LearnerConfig
    task: TaskConfig
    arm: ArmModel
    model: MovementModel
    checker: TrajectoryChecker
    initial_mean: np.ndarray  # (D*K,) rad, the initial swing fitted into the model


@lru_cache(maxsize=None)
def default_parts() -> Parts:
    """Parts from the shipped configuration and arm model (built once per process)."""
    return make_parts(load_learner_config(), load_task_config(), ArmModel.default())


def make_parts(config: LearnerConfig, task: TaskConfig, arm: ArmModel) -> Parts:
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

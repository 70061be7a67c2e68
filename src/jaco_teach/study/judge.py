"""The simulation's judge: the minigolf model applied to the joint trajectory the arm followed.

The followed joint positions go through forward kinematics (the extension, via ArmModel) to the club
head, and the task's one judge (``task.execution.judge``, over ``task.minigolf.simulate_putt``) says whether the ball dropped, how close it came and where it
stopped. Deterministic for a given followed trajectory.
"""
from __future__ import annotations

from typing import Any, Optional

import numpy as np

from jaco_teach.robot.model import ArmModel
from jaco_teach.task.execution import club_head_path, judge
from jaco_teach.task.settings import load_task_config

from .interface import Outcome


class MinigolfJudge:
    """Callable judge: ``judge(t (M,) s, q (M, 6) rad) -> Outcome`` (distance m, rest (x, y) m, base frame).

    ``task``: a TaskConfig (config/task.yaml by default); ``model``: an ArmModel (the URDF's by default).
    ``last``: the Outcome of the latest call (the same object it returned).
    """

    def __init__(self, task: Any = None, model: Any = None) -> None:
        if task is None:
            task = load_task_config()
        if model is None:
            model = ArmModel.default()
        self.task = task
        self.model = model
        self.last: Optional[Any] = None

    def head_path(self, q: np.ndarray) -> np.ndarray:
        """Club head positions (M, 3) m in the base frame for joint positions ``q`` (M, 6) rad."""
        return club_head_path(q, self.model, self.task)

    def __call__(self, t: np.ndarray, q: np.ndarray) -> Optional[Outcome]:
        t = np.asarray(t, float)
        q = np.asarray(q, float)
        if t.ndim != 1 or q.ndim != 2 or q.shape != (t.size, 6) or t.size < 2 or not np.all(np.isfinite(q)):
            return None
        out = judge(t, q, self.model, self.task)   # source "sim", with what the physics knows
        self.last = out
        return out

"""Kinematic execution: a trajectory is followed exactly, and the club head's path goes to the
minigolf model (no ROS, no dynamics)."""
from __future__ import annotations

import numpy as np

from .minigolf import PuttOutcome, simulate_putt
from .settings import TaskConfig


def judge(t: np.ndarray, q: np.ndarray, arm, task: TaskConfig) -> PuttOutcome:
    """Outcome of joint trajectory q (N, 6) rad at times t (N,) s with the club of ``task``, via the
    forward kinematics of ``arm`` (ArmModel)."""
    head = np.asarray(arm.point_batch(np.ascontiguousarray(q, dtype=float),
                                      np.asarray(task.club_head, dtype=float)))
    return simulate_putt(np.asarray(t, dtype=float), head, task)

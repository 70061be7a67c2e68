"""Kinematic execution: a trajectory is followed exactly, and the club head's path goes to the
minigolf model (no ROS, no dynamics)."""
from __future__ import annotations

import numpy as np

from .minigolf import Outcome, simulate_putt
from .settings import TaskConfig


def club_head_path(q: np.ndarray, arm, task: TaskConfig) -> np.ndarray:
    """Club head positions (N, 3) m in the base frame for joint positions ``q`` (N, 6) rad, via the
    forward kinematics of ``arm`` (ArmModel) and the club of ``task``."""
    return np.asarray(arm.point_batch(np.ascontiguousarray(q, dtype=float), np.asarray(task.club_head, dtype=float)))


def judge(t: np.ndarray, q: np.ndarray, arm, task: TaskConfig) -> Outcome:
    """Outcome of joint trajectory q (N, 6) rad at times t (N,) s with the club of ``task``: the one
    judge of a movement (the session's MinigolfJudge and the simulated study both use it)."""
    return simulate_putt(np.asarray(t, dtype=float), club_head_path(q, arm, task), task)

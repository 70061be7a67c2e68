"""The minigolf world's configuration (``config/task.yaml``), validated, as a frozen dataclass."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Tuple

import numpy as np

from jaco_teach.config import read_section, read_settings, setting

_M = dict(unit="m")


@dataclass(frozen=True)
class TaskConfig:
    """Table, ball, hole and club in the base frame (m, m/s, m/s^2), and the initial swing.

    ``swing_times`` (M,) s and ``swing_joints`` (M, 6) rad are the initial swing's waypoints (the file's
    ``initial_swing.times`` and ``initial_swing.joints``). ``participants`` is the raw section read (and
    checked) by ``task.participants``.
    """

    table_z: float = setting(lo=-2.0, hi=2.0, **_M)
    table_extent: Tuple[float, float, float, float] = setting(**_M, doc="[xmin, xmax, ymin, ymax]")
    ball: Tuple[float, float] = setting(**_M)
    ball_radius: float = setting(lo=0.0, lo_open=True, hi=0.2, **_M)
    hole: Tuple[float, float] = setting(**_M)
    hole_radius: float = setting(lo=0.0, lo_open=True, hi=1.0, **_M)
    capture_speed: float = setting(lo=0.0, lo_open=True, hi=10.0, unit="m/s")
    deceleration: float = setting(lo=0.0, lo_open=True, hi=20.0, unit="m/s^2")
    restitution: float = setting(lo=0.0, lo_open=True, hi=3.0)
    contact_radius: float = setting(lo=0.0, lo_open=True, hi=0.5, **_M)
    club_head: Tuple[float, float, float] = setting(**_M)
    swing_times: Tuple[float, ...] = setting(key="initial_swing.times", min_length=2, unit="s")
    swing_joints: Tuple[Tuple[float, ...], ...] = setting(key="initial_swing.joints", unit="rad")
    participants: Any = setting(default_factory=dict, coerce=lambda v: {} if v is None else v)

    def validate(self) -> None:
        """The ball and hole on the table, the hole wider than the ball, one swing row (6 joints) per time."""
        ext = self.table_extent
        if not (ext[0] < ext[1] and ext[2] < ext[3]):
            raise ValueError(f"'table_extent' must be [xmin, xmax, ymin, ymax] with min < max, got {list(ext)}")
        for name, p in (("ball", self.ball), ("hole", self.hole)):
            if not (ext[0] <= p[0] <= ext[1] and ext[2] <= p[1] <= ext[3]):
                raise ValueError(f"'{name}' {list(p)} lies outside the table_extent {list(ext)}")
        if not self.hole_radius > self.ball_radius:
            raise ValueError(f"'hole_radius' ({self.hole_radius}) must be above 'ball_radius' ({self.ball_radius})")
        t = self.swing_times
        if any(b <= a for a, b in zip(t, t[1:])):
            raise ValueError(f"'initial_swing.times' must be strictly increasing, got {list(t)}")
        if len(self.swing_joints) != len(t):
            raise ValueError(f"'initial_swing.joints' must be {len(t)} rows (one per time), "
                             f"got {len(self.swing_joints)}")
        for i, row in enumerate(self.swing_joints):
            if len(row) != 6:
                raise ValueError(f"'initial_swing.joints[{i}]' must have 6 entries (rad), got {len(row)}")

    @property
    def hole_distance(self) -> float:
        """Distance from the ball to the hole's centre, m."""
        return float(np.hypot(self.hole[0] - self.ball[0], self.hole[1] - self.ball[1]))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], where: str = "config/task.yaml") -> "TaskConfig":
        """Validated task from a mapping shaped like config/task.yaml."""
        return read_section(cls, d, where)


def load_task_config(path: str | None = None) -> TaskConfig:
    """The validated ``config/task.yaml`` (or ``path``)."""
    return read_settings(TaskConfig, "task", path)

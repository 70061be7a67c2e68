"""The minigolf world's configuration (``config/task.yaml``), validated, as a frozen dataclass."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Tuple

import numpy as np

from jaco_teach.config import ConfigError, load_config, reject_unknown, require_number, require_vector

_KEYS = ["table_z", "table_extent", "ball", "ball_radius", "hole", "hole_radius", "capture_speed",
         "deceleration", "restitution", "contact_radius", "club_head", "initial_swing", "participants"]


@dataclass(frozen=True)
class TaskConfig:
    """Table, ball, hole and club in the base frame (m, m/s, m/s^2), and the initial swing.

    ``swing_times`` (M,) s and ``swing_joints`` (M, 6) rad are the initial swing's waypoints.
    ``participants`` is the raw section read (and checked) by ``task.participants``.
    """

    table_z: float
    table_extent: Tuple[float, float, float, float]
    ball: Tuple[float, float]
    ball_radius: float
    hole: Tuple[float, float]
    hole_radius: float
    capture_speed: float
    deceleration: float
    restitution: float
    contact_radius: float
    club_head: Tuple[float, float, float]
    swing_times: Tuple[float, ...] = ()
    swing_joints: Tuple[Tuple[float, ...], ...] = ()
    participants: Any = None

    @property
    def hole_distance(self) -> float:
        """Distance from the ball to the hole's centre, m."""
        return float(np.hypot(self.hole[0] - self.ball[0], self.hole[1] - self.ball[1]))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], where: str = "config/task.yaml") -> "TaskConfig":
        """Validated task from a mapping shaped like config/task.yaml."""
        if not isinstance(d, Mapping):
            raise ConfigError(f"{where}: expected a mapping")
        reject_unknown(d, _KEYS, where=where)
        num = lambda k, **kw: require_number(d, k, where=where, **kw)  # noqa: E731
        ext = require_vector(d, "table_extent", where=where, length=4)
        if not (ext[0] < ext[1] and ext[2] < ext[3]):
            raise ConfigError(f"{where}: 'table_extent' must be [xmin, xmax, ymin, ymax] with min < max")
        ball = require_vector(d, "ball", where=where, length=2)
        hole = require_vector(d, "hole", where=where, length=2)
        for name, p in (("ball", ball), ("hole", hole)):
            if not (ext[0] <= p[0] <= ext[1] and ext[2] <= p[1] <= ext[3]):
                raise ConfigError(f"{where}: '{name}' {p} lies outside the table_extent {ext}")
        ball_r = num("ball_radius", lo=0.0, lo_open=True, hi=0.2)
        hole_r = num("hole_radius", lo=ball_r, lo_open=True, hi=1.0)
        times, joints = _swing(d.get("initial_swing"), f"{where}: initial_swing")
        return cls(table_z=num("table_z", lo=-2.0, hi=2.0), table_extent=tuple(ext), ball=tuple(ball),
                   ball_radius=ball_r, hole=tuple(hole), hole_radius=hole_r,
                   capture_speed=num("capture_speed", lo=0.0, lo_open=True, hi=10.0),
                   deceleration=num("deceleration", lo=0.0, lo_open=True, hi=20.0),
                   restitution=num("restitution", lo=0.0, lo_open=True, hi=3.0),
                   contact_radius=num("contact_radius", lo=0.0, lo_open=True, hi=0.5),
                   club_head=tuple(require_vector(d, "club_head", where=where, length=3)),
                   swing_times=times, swing_joints=joints,
                   participants=d.get("participants") or {})


def _swing(s: Any, where: str):
    if s is None:
        raise ConfigError(f"{where}: missing (times and joints of the initial swing)")
    if not isinstance(s, Mapping):
        raise ConfigError(f"{where}: must be a mapping with 'times' and 'joints'")
    reject_unknown(s, ["times", "joints"], where=where)
    times = require_vector(s, "times", where=where)
    if len(times) < 2 or any(b <= a for a, b in zip(times, times[1:])):
        raise ConfigError(f"{where}: 'times' must be at least two strictly increasing values, got {times}")
    rows = s.get("joints")
    if not isinstance(rows, list) or len(rows) != len(times):
        raise ConfigError(f"{where}: 'joints' must be a list of {len(times)} rows (one per time)")
    joints = tuple(tuple(require_vector({"row": r}, "row", where=f"{where}: joints[{i}]", length=6))
                   for i, r in enumerate(rows))
    return tuple(times), joints


def load_task_config(path: str | None = None) -> TaskConfig:
    """The validated ``config/task.yaml`` (or ``path``)."""
    return TaskConfig.from_dict(load_config("task", path), where=path or "config/task.yaml")

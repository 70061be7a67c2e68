"""The position stream of the driver, pure: the trajectory's own clock and the command limiter.

No threads, no link, no clock of its own: every call gets the time (s, the driver's clock) it is made
at, so the stream behaves the same on the wall clock and on a simulated one, and tests can drive it
cycle by cycle. :class:`~jaco_teach.kinova.driver.Driver` holds one :class:`Limiter` for its life and one
:class:`TrajectoryClock` per execution.

Units: rad, rad/s, s; joint arrays have shape (6,) in joint order 1..6 (any length n works).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from .trajectory import JointTrajectory

__all__ = ["TrajectoryClock", "Limiter"]


@dataclass
class TrajectoryClock:
    """The trajectory's own clock, which a late control cycle does not make jump ahead.

    A late cycle (a busy or paused host) must not make the stream jump ahead. On the wall clock the
    command would then run at the speed limit to catch up with a trajectory the arm has fallen behind:
    faster than the trajectory itself, with a tracking error that grows past the tolerance. So the clock
    moves at most 1.5 ``period`` per cycle, and at ``rate`` trajectory seconds per second. Whatever a
    cycle is late beyond that, the arm spent without new commands, braking; the rate drops as the arm's
    speed would, then picks up again so that no joint's commanded speed grows faster than
    ``resume_acceleration`` (rad/s^2). Without late cycles the rate stays 1 and the clock is the
    driver's. The command therefore never moves faster than the trajectory asks; a stall makes the
    execution last longer (:attr:`held_back`).

    ``t0``: driver time of the first cycle (None before it); ``t_traj``: s of the trajectory reached;
    ``last_now``: driver time of the previous cycle; ``rate``: 0..1.
    """
    period: float
    resume_acceleration: float
    t0: Optional[float] = None
    t_traj: float = 0.0
    last_now: float = 0.0
    rate: float = 1.0

    def advance(self, traj: JointTrajectory, now: float) -> float:
        """Move the clock on for the cycle at driver time ``now`` (s); returns :attr:`t_traj`."""
        if self.t0 is None:
            self.t0 = now
            self.last_now = now
            return self.t_traj
        period = self.period
        gap = max(now - self.last_now, 0.0)
        self.last_now = now
        dt = min(gap, 1.5 * period)
        if self.rate >= 1.0 and gap <= 1.5 * period:
            self.t_traj += dt  # the common cycle: no trajectory samples spent on the rate
            return self.t_traj
        v = np.abs(traj.sample(self.t_traj + period) - traj.sample(self.t_traj)) / period
        # clock acceleration (1/s^2) at which the fastest-moving joint accelerates at the limit
        rate_acc = self.resume_acceleration / max(float(v.max()), 1e-6)
        r0 = max(0.0, self.rate - (gap - dt) * rate_acc)
        r1 = min(1.0, r0 + dt * rate_acc)
        self.t_traj += dt * 0.5 * (r0 + r1)
        self.rate = r1
        return self.t_traj

    @property
    def held_back(self) -> float:
        """s by which the trajectory's clock fell behind the driver's since the first cycle (>= 0)."""
        return max(0.0, (self.last_now - self.t0) - self.t_traj) if self.t0 is not None else 0.0


class Limiter:
    """Every position command passes here: into the joint limits less ``margin`` (rad) and, relative to
    the previous command, no faster than ``vmax`` (rad/s, (n,)).

    ``lower``/``upper``: joint limits (rad, (n,); infinite for a continuous joint, which stays
    unclamped). ``period``: the control period (s); a gap longer than two periods since the previous
    command still allows only two periods' step, so a stalled loop does not jump on resuming.
    ``prev_cmd`` (rad) and ``prev_t`` (s) are the previous command and its time; the driver sets them
    when it holds somewhere new (a reading after a reconnect, a fault, the end of a demonstration).
    """

    def __init__(self, lower, upper, margin: float, vmax, period: float) -> None:
        lo = np.asarray(lower, float)
        hi = np.asarray(upper, float)
        self.lo = np.where(np.isfinite(lo), lo + margin, -np.inf)
        self.hi = np.where(np.isfinite(hi), hi - margin, np.inf)
        self.vmax = np.asarray(vmax, float)
        self.period = float(period)
        self.prev_cmd = np.zeros(self.lo.shape)
        self.prev_t = 0.0

    def clip(self, q) -> np.ndarray:
        """``q`` (rad) clamped into the commandable range (the joint limits less the margin); a new array."""
        return np.clip(q, self.lo, self.hi)

    def limit(self, target: np.ndarray, now: float) -> np.ndarray:
        """The command toward ``target`` (rad) at driver time ``now`` (s): clamped into the speed limits
        relative to the previous command, then into the joint range; it becomes the previous command."""
        dt = min(max(now - self.prev_t, 0.0), 2.0 * self.period)
        step = self.vmax * dt
        q = np.clip(target, self.prev_cmd - step, self.prev_cmd + step)
        q = np.clip(q, self.lo, self.hi)
        self.prev_cmd = q
        self.prev_t = now
        return q

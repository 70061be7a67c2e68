"""Pure helpers for the joint trajectories the driver streams: validation, sampling, point-to-point moves.

Angles in rad, velocities rad/s, times s (relative to the trajectory's start). A trajectory is any
object with ``t`` (N,) and ``q`` (N, 6), optionally ``qd`` (N, 6) (e.g. the learner's
``Trajectory``), or the arrays themselves.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jaco_teach.config.units import R2D


class TrajectoryError(ValueError):
    """A trajectory the driver refuses to send: malformed, non-finite, beyond limits or too fast."""


@dataclass(frozen=True)
class JointTrajectory:
    """A validated trajectory: ``t`` (N,) s from 0, ``q`` (N, 6) rad, ``qd`` (N, 6) rad/s or None."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray | None = None

    @property
    def duration(self) -> float:
        """Seconds from the first to the last point."""
        return float(self.t[-1])

    def sample(self, t: float) -> np.ndarray:
        """Position (6,) rad at time ``t`` s: cubic Hermite when ``qd`` is given, else linear; held at the ends."""
        ts = self.t
        if t <= 0.0:
            return self.q[0].copy()
        if t >= ts[-1]:
            return self.q[-1].copy()
        i = int(np.searchsorted(ts, t, side="right")) - 1
        h = ts[i + 1] - ts[i]
        s = (t - ts[i]) / h
        q0, q1 = self.q[i], self.q[i + 1]
        if self.qd is None:
            return q0 + s * (q1 - q0)
        m0, m1 = self.qd[i] * h, self.qd[i + 1] * h
        s2, s3 = s * s, s * s * s
        return ((2 * s3 - 3 * s2 + 1) * q0 + (s3 - 2 * s2 + s) * m0
                + (-2 * s3 + 3 * s2) * q1 + (s3 - s2) * m1)


def check_request_size(n_points: int, duration: float, *, max_points: int, max_duration: float) -> None:
    """Refuse (``TrajectoryError``) a request of ``n_points`` points lasting ``duration`` s before anything
    is converted: a huge request must cost its sender, not the control loop."""
    if n_points > max_points:
        raise TrajectoryError(f"trajectory has {n_points} points, more than the allowed {max_points}")
    if not np.isfinite(duration):
        raise TrajectoryError(f"trajectory duration is not finite: {duration!r}")
    if duration > max_duration:
        raise TrajectoryError(f"trajectory lasts {duration:.1f} s, more than the allowed {max_duration:.0f} s")


def validate_trajectory(traj, *, lower: np.ndarray, upper: np.ndarray, max_velocity: np.ndarray,
                        max_duration: float, velocity_tolerance: float = 0.02,
                        max_points: int | None = None) -> JointTrajectory:
    """Check ``traj`` and return it as a :class:`JointTrajectory` with time starting at 0.

    Refuses (``TrajectoryError``, saying which joint and point): wrong shapes, fewer than 2 points,
    NaN/inf, times not strictly increasing, a duration above ``max_duration`` s, any position
    outside ``[lower, upper]`` (rad, (6,)), and any segment faster than ``max_velocity`` (rad/s,
    (6,)) by more than ``velocity_tolerance`` (relative); more than ``max_points`` points when given.
    """
    if isinstance(traj, tuple) and len(traj) in (2, 3):
        t, q, qd = (tuple(traj) + (None,))[:3]
    else:
        t, q, qd = getattr(traj, "t", None), getattr(traj, "q", None), getattr(traj, "qd", None)
    if t is None or q is None:
        raise TrajectoryError("a trajectory needs times t (N,) and positions q (N, 6)")
    try:
        t = np.array(t, dtype=float)
        q = np.array(q, dtype=float)
        qd = None if qd is None else np.array(qd, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TrajectoryError(f"trajectory arrays are not numeric: {exc}") from None
    n = len(lower)
    if t.ndim != 1 or t.size < 2:
        raise TrajectoryError(f"t must have shape (N,) with N >= 2, got {t.shape}")
    if max_points is not None and t.size > max_points:
        raise TrajectoryError(f"trajectory has {t.size} points, more than the allowed {max_points}")
    if q.shape != (t.size, n):
        raise TrajectoryError(f"q must have shape ({t.size}, {n}) to match t, got {q.shape}")
    if qd is not None and qd.size == 0:
        qd = None
    if qd is not None and qd.shape != q.shape:
        raise TrajectoryError(f"qd must have the shape of q {q.shape}, got {qd.shape}")
    for name, a in (("t", t), ("q", q), ("qd", qd)):
        if a is not None and not np.all(np.isfinite(a)):
            idx = np.argwhere(~np.isfinite(a))[0]
            raise TrajectoryError(f"{name} holds NaN or infinity (first at index {tuple(int(i) for i in idx)})")
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.flatnonzero(dt <= 0)[0])
        raise TrajectoryError(f"times must increase strictly; t[{i + 1}] = {t[i + 1]} follows t[{i}] = {t[i]}")
    t = t - t[0]
    if t[-1] > max_duration:
        raise TrajectoryError(f"trajectory lasts {t[-1]:.1f} s, more than the allowed {max_duration:.0f} s")
    below = q < lower
    above = q > upper
    if below.any() or above.any():
        i, j = np.argwhere(below | above)[0]
        lim = lower[j] if below[i, j] else upper[j]
        raise TrajectoryError(f"point {i} puts joint {j + 1} at {q[i, j] * R2D:.2f} deg, beyond its limit "
                              f"{lim * R2D:.2f} deg")
    vel = np.abs(np.diff(q, axis=0)) / dt[:, None]
    if qd is not None:
        vel = np.vstack([vel, np.abs(qd)])
    over = vel > max_velocity * (1.0 + velocity_tolerance)
    if over.any():
        i, j = np.argwhere(over)[0]
        raise TrajectoryError(f"joint {j + 1} would move at {vel[i, j] * R2D:.1f} deg/s (segment {i}), above "
                              f"its limit of {max_velocity[j] * R2D:.1f} deg/s")
    return JointTrajectory(t, q, qd)


def min_jerk_move(q0: np.ndarray, q1: np.ndarray, max_velocity: np.ndarray, *, rate_hz: float = 100.0,
                  min_duration: float = 0.5) -> JointTrajectory:
    """A minimum-jerk point-to-point move from ``q0`` to ``q1`` (rad, (6,)) whose peak speed on every
    joint stays within ``max_velocity`` (rad/s, (6,)); sampled at ``rate_hz`` with velocities."""
    q0 = np.asarray(q0, float)
    q1 = np.asarray(q1, float)
    dist = np.abs(q1 - q0)
    # peak speed of a minimum-jerk profile is 1.875 * distance / duration
    duration = max(min_duration, float(np.max(1.875 * dist / max_velocity)) * 1.02)
    n = max(2, int(np.ceil(duration * rate_hz)) + 1)
    t = np.linspace(0.0, duration, n)
    s = t / duration
    shape = 10 * s**3 - 15 * s**4 + 6 * s**5
    dshape = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
    q = q0 + np.outer(shape, q1 - q0)
    qd = np.outer(dshape, q1 - q0)
    return JointTrajectory(t, q, qd)

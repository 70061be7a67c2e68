"""The safety check every proposed trajectory passes before anyone may execute it.

Checks, in this order: finite values; joint position limits (minus ``joint_margin``); joint velocity
limits (times ``velocity_margin``) after the speed factor at every sample, and the arm's own velocity
limits on the straight segments between samples (strictly increasing times) and their accelerations
within ``acceleration_limit``; the end-effector origin above the table by
``flange_clearance``; and the club head above the table by ``head_clearance``, except within
``near_ball_radius`` (horizontal) of the ball, where it may go down to ``near_ball_clearance`` to
strike. Positions come from the arm model's forward kinematics (the compiled extension).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from .timing import Trajectory, streamed_accelerations
from .settings import CheckerConfig


@dataclass(frozen=True)
class CheckResult:
    """``ok`` True when the trajectory may be executed; ``reason`` says what failed, '' otherwise."""

    ok: bool
    reason: str = ""


class TrajectoryChecker:
    """Checks joint trajectories of ``arm`` (a :class:`jaco_teach.robot.model.ArmModel`).

    ``table_z`` m, ``ball`` (x, y) m in the base frame; ``club_head`` (3,) m in the end-effector frame.
    """

    def __init__(self, arm, cfg: CheckerConfig, table_z: float, ball: Tuple[float, float],
                 club_head: Tuple[float, float, float], ball_radius: Optional[float] = None,
                 contact_radius: Optional[float] = None) -> None:
        self.arm = arm
        self.cfg = cfg
        self.table_z = float(table_z)
        self.ball = np.asarray(ball, dtype=float)
        # The contact rule (cfg.contact_reach > 0) needs where the ball's centre is and how near the head
        # must come to touch it; without them (a checker built by hand) it is off.
        self.ball_centre = None if ball_radius is None else np.array([ball[0], ball[1], table_z + ball_radius])
        self.contact_radius = None if contact_radius is None else float(contact_radius)
        self.club_head = np.asarray(club_head, dtype=float)
        self.lower = np.asarray(arm.lower, dtype=float) + cfg.joint_margin
        self.upper = np.asarray(arm.upper, dtype=float) - cfg.joint_margin
        self.vmax = np.asarray(arm.max_velocity, dtype=float) * cfg.velocity_margin
        self.vmax_segment = np.asarray(arm.max_velocity, dtype=float)
        self.amax = np.full(len(self.vmax), float(cfg.acceleration_limit))

    @classmethod
    def from_config(cls, arm, cfg: CheckerConfig, task) -> "TrajectoryChecker":
        """Checker for the table, ball and club of a :class:`jaco_teach.task.settings.TaskConfig`."""
        return cls(arm, cfg, task.table_z, task.ball, task.club_head, task.ball_radius, task.contact_radius)

    def max_speed(self, qd: np.ndarray) -> Tuple[float, int]:
        """Largest speed factor keeping ``qd`` (N, 6) rad/s (at speed 1.0) within the velocity limits,
        and the 0-based joint that sets it (inf, -1 for a movement that stands still).

        The factor is shaded by 1e-9 (relative) so that ``qd * factor`` passes :meth:`check` despite
        rounding; a clamped movement must never be rejected for the last bit.
        """
        peak = np.max(np.abs(qd), axis=0)
        with np.errstate(divide="ignore"):
            ratio = np.where(peak > 0, self.vmax / np.where(peak > 0, peak, 1.0), np.inf)
        j = int(np.argmin(ratio))
        if not np.isfinite(ratio[j]):
            return float("inf"), -1
        return float(ratio[j]) * (1.0 - 1e-9), j

    def max_speed_for_acceleration(self, t: np.ndarray, q: np.ndarray) -> Tuple[float, int]:
        """Largest uniform speed factor keeping the streamed accelerations of ``q`` (N, 6) rad at times
        ``t`` (N,) s (speed 1.0) within ``acceleration_limit`` (they scale with the factor squared), and
        the 0-based joint that sets it (inf, -1 for a movement that never accelerates). Shaded by 1e-9."""
        peak = np.max(np.abs(streamed_accelerations(t, q)), axis=0)
        with np.errstate(divide="ignore"):
            ratio = np.where(peak > 0, self.amax / np.where(peak > 0, peak, 1.0), np.inf)
        j = int(np.argmin(ratio))
        if not np.isfinite(ratio[j]):
            return float("inf"), -1
        return float(np.sqrt(ratio[j])) * (1.0 - 1e-9), j

    def head_positions(self, q: np.ndarray) -> np.ndarray:
        """Club head positions (N, 3) m in the base frame for joint angles q (N, 6) rad."""
        return np.asarray(self.arm.point_batch(np.ascontiguousarray(q, dtype=float), self.club_head))

    def check(self, traj: Trajectory) -> CheckResult:
        """Check ``traj`` (after its speed factor); see the module docstring for the rules."""
        for res in (self._joint_limits(traj.t, traj.q), self.check_timing(traj)):
            if not res.ok:
                return res
        return self._clearance(traj.t, traj.q)

    def check_timing(self, traj: Trajectory) -> CheckResult:
        """The rules that depend on the timing of ``traj``: finite values, joint velocities at the samples
        and on the streamed segments, strictly increasing times, streamed accelerations."""
        t, q, qd = traj.t, traj.q, traj.qd
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
            return CheckResult(False, "trajectory holds NaN or infinite values")
        over = np.abs(qd) > self.vmax
        if over.any():
            i, j = np.argwhere(over)[0]
            return CheckResult(False, f"joint {j + 1} velocity {abs(qd[i, j]):.3f} rad/s exceeds its limit "
                                      f"{self.vmax[j]:.3f} rad/s at t={t[i]:.2f} s")
        # The driver streams straight lines between samples: their velocity must be within the arm's
        # own limits too (the margin above is for the samples; a warped timing must not sneak past it).
        dt = np.diff(t)
        if np.any(dt <= 0):
            return CheckResult(False, "trajectory times are not strictly increasing")
        seg = np.abs(np.diff(q, axis=0)) / dt[:, None]
        over = seg > self.vmax_segment
        if over.any():
            i, j = np.argwhere(over)[0]
            return CheckResult(False, f"joint {j + 1} moves at {seg[i, j]:.3f} rad/s between t={t[i]:.2f} s "
                                      f"and t={t[i + 1]:.2f} s, beyond its limit {self.vmax_segment[j]:.3f} rad/s")
        acc = np.abs(streamed_accelerations(t, q))
        over = acc > self.amax
        if over.any():
            i, j = np.argwhere(over)[0]
            return CheckResult(False, f"joint {j + 1} accelerates at {acc[i, j]:.2f} rad/s^2 at t={t[i + 1]:.2f} s, "
                                      f"beyond its limit {self.amax[j]:.2f} rad/s^2")
        return CheckResult(True)

    def check_path(self, t: np.ndarray, q: np.ndarray, contact_reach: float = 0.0) -> CheckResult:
        """The rules that depend on the path alone, joint samples ``q`` (N, 6) rad at times ``t`` (N,) s (only
        for the messages): finite values, joint limits, end-effector and club-head clearance above the
        table (FK). A speed factor retimes the same samples, so a movement can be checked here before
        it is timed, which is the slow part. ``contact_reach`` > 0 also applies the contact rule
        (:meth:`check_contact`) on the head positions the clearance check computed."""
        res = self._joint_limits(t, q)
        return self._clearance(t, q, contact_reach) if res.ok else res

    def check_contact(self, q: np.ndarray, contact_reach: Optional[float] = None) -> CheckResult:
        """Whether the club head's path for joints ``q`` (N, 6) rad comes within ``contact_reach`` (default
        the checker config's) x the task's contact radius of the ball's centre (always ok when the rule is
        off or the checker knows no ball size). Not a safety rule: the learner redraws a proposal that
        would miss the ball, since a participant learns nothing from it, but a demonstration or the mean
        is never refused for it."""
        share = self.cfg.contact_reach if contact_reach is None else float(contact_reach)
        return self._contact(self.head_positions(q), share)

    def passes_ball(self, q: np.ndarray) -> Optional[float]:
        """Closest distance (m) of the club head's path (the segments between the samples of ``q`` (N, 6)
        rad) to the ball's centre; None when the checker does not know the ball's centre."""
        return None if self.ball_centre is None else self._ball_distance(self.head_positions(q))

    def _ball_distance(self, head: np.ndarray) -> float:
        a, b = head[:-1], head[1:]
        ab = b - a
        den = np.einsum("ij,ij->i", ab, ab)
        u = np.clip(np.einsum("ij,ij->i", self.ball_centre - a, ab) / np.where(den > 0, den, 1.0), 0.0, 1.0)
        d = a + u[:, None] * ab - self.ball_centre
        return float(np.sqrt(np.einsum("ij,ij->i", d, d).min()))

    def _contact(self, head: np.ndarray, share: float) -> CheckResult:
        if not share > 0 or self.contact_radius is None or self.ball_centre is None:
            return CheckResult(True)
        reach = share * self.contact_radius
        d = self._ball_distance(head)
        if d <= reach:
            return CheckResult(True)
        return CheckResult(False, f"club head passes {d:.3f} m from the ball's centre (it must come within "
                                  f"{reach:.3f} m to touch it)")

    def _joint_limits(self, t: np.ndarray, q: np.ndarray) -> CheckResult:
        q = np.asarray(q, dtype=float)
        if not np.all(np.isfinite(q)):
            return CheckResult(False, "trajectory holds NaN or infinite values")
        low = q < self.lower
        high = q > self.upper
        if low.any() or high.any():
            i, j = np.argwhere(low | high)[0]
            lim, side = (self.lower[j], "lower") if low[i, j] else (self.upper[j], "upper")
            return CheckResult(False, f"joint {j + 1} at {q[i, j]:.3f} rad passes its {side} limit "
                                      f"{lim:.3f} rad at t={t[i]:.2f} s")
        return CheckResult(True)

    def _clearance(self, t: np.ndarray, q: np.ndarray, contact_reach: float = 0.0) -> CheckResult:
        flange, _ = self.arm.fk_batch(np.ascontiguousarray(q, dtype=float))
        fz = np.asarray(flange)[:, 2] - self.table_z
        bad = fz < self.cfg.flange_clearance
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            return CheckResult(False, f"end effector {fz[i]:.3f} m above the table at t={t[i]:.2f} s "
                                      f"(needs {self.cfg.flange_clearance:.3f} m)")
        head = self.head_positions(q)
        hz = head[:, 2] - self.table_z
        near = np.hypot(head[:, 0] - self.ball[0], head[:, 1] - self.ball[1]) <= self.cfg.near_ball_radius
        need = np.where(near, self.cfg.near_ball_clearance, self.cfg.head_clearance)
        bad = hz < need
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            where = "near the ball" if near[i] else "away from the ball"
            return CheckResult(False, f"club head {hz[i]:.3f} m above the table {where} at t={t[i]:.2f} s "
                                      f"(needs {need[i]:.3f} m)")
        return self._contact(head, contact_reach)

"""Timing a joint path at a speed factor within the joints' limits (docs/learner.md, "Speed").

A movement's path (the joint samples ``q`` (N, 6) rad at the model's times ``t`` (N,) s, velocities
``qd`` (N, 6) rad/s at speed 1.0) is fixed once its weights are drawn; the speed factor changes only
the timing. :func:`retime` runs all of it ``speed`` times faster. :func:`retime_within_limits` (the
``local`` policy) runs each straight segment between samples at the phase rate min(speed, R_i), where
R (:func:`rate_ceiling`) is the fastest rate each segment may run at for *any* factor up to ``s_max``
such that every sample and segment velocity and every streamed acceleration stays within its limit.
Because R does not depend on the asked factor, a higher factor never makes any segment slower, and a
movement the limits refuse at one factor is refused at every factor (its ceiling dips below the
slowest accepted factor somewhere): the refusal names the limit that binds there.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from jaco_teach import kernels as ext

#: Codes of :attr:`RateCeiling.cause`.
CAP, VELOCITY, ACCELERATION = 0, 1, 2
_CAUSE_NAMES = {VELOCITY: "velocity", ACCELERATION: "acceleration"}


@dataclass(frozen=True)
class Trajectory:
    """A joint trajectory ready for the checker and the driver, after the speed factor.

    ``t`` (N,) s from the movement's start, ``q`` (N, 6) rad, ``qd`` (N, 6) rad/s. ``speed`` is the
    factor applied, ``requested_speed`` the factor asked for (they differ when it was clamped at a
    joint's velocity limit; ``note`` then says so). After a local time warp
    (:func:`retime_within_limits`) ``speed`` is the effective factor over the whole movement and
    ``slowest`` the lowest local factor; for a uniform factor ``slowest`` is None. ``limit`` names what
    sets the lowest local factor ("joint 2 acceleration limit at t=1.23 s"; '' when nothing slowed it).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    speed: float = 1.0
    requested_speed: float = 1.0
    note: str = ""
    slowest: Optional[float] = None
    limit: str = ""

    @property
    def duration(self) -> float:
        """Seconds from start to end."""
        return float(self.t[-1])


def retime(t: np.ndarray, q: np.ndarray, qd: np.ndarray, speed: float, requested: float | None = None,
           note: str = "") -> Trajectory:
    """The same path ``q`` (N, 6) rad run ``speed`` times faster: t (N,) s / speed, qd (N, 6) * speed."""
    return Trajectory(t=t / speed, q=q, qd=qd * speed, speed=float(speed),
                      requested_speed=float(speed if requested is None else requested), note=note)


def streamed_accelerations(t: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Joint accelerations (N-2, 6) rad/s^2 at the inner samples 1..N-2 of the straight segments the
    driver streams through ``q`` (N, 6) rad at times ``t`` (N,) s: the change of segment velocity at a
    sample over half the two segments' time.

    The ends are left out on purpose: a ProMP movement starts and ends with a small velocity (a few
    deg/s, the Gaussian basis does not vanish there), and counted over one 20 ms sample that step would
    read as an acceleration the arm's own position loop in fact spreads out."""
    t = np.asarray(t, dtype=float)
    q = np.asarray(q, dtype=float)
    dt = np.diff(t)
    v = np.diff(q, axis=0) / dt[:, None]
    return (v[1:] - v[:-1]) / (0.5 * (dt[1:] + dt[:-1]))[:, None]


@dataclass(frozen=True)
class RateCeiling:
    """The fastest phase rate ``rate`` (N-1,) of each segment (1 = as generated), why it is not faster
    (``cause`` (N-1,): :data:`CAP` = ``s_max``, :data:`VELOCITY`, :data:`ACCELERATION`) and the 0-based
    ``joint`` (N-1,) whose limit binds (-1 for the cap)."""

    rate: np.ndarray
    cause: np.ndarray
    joint: np.ndarray


def rate_ceiling(t: np.ndarray, q: np.ndarray, qd: np.ndarray, vmax: np.ndarray, amax: Optional[np.ndarray],
                 s_max: float, vmax_segment: Optional[np.ndarray] = None) -> RateCeiling:
    """Per-segment rate ceiling R of the path ``q`` (N, 6) rad at times ``t`` (N,) s with velocity ``qd``
    (N, 6) rad/s at rate 1, such that the timing min(f, R) keeps, for every factor f <= ``s_max``: the
    sample velocities ``qd * rate`` within ``vmax`` (6,) rad/s, the straight segments within
    ``vmax_segment`` (6,) rad/s (default ``vmax``), and the streamed accelerations at the inner samples
    (:func:`streamed_accelerations`) within ``amax`` (6,) rad/s^2 (None: not limited).

    The compiled kernel ``kinova_kdl_ext.rate_ceiling`` (held to ``tests/reference_kernels.py``): at each
    inner sample the acceleration is a function of the two segments' rates; the smaller rate is kept
    under the constant-rate bound, and forward (accelerating) and backward (braking) passes lower the
    larger one to the first rate at which any joint would pass its limit while the other holds,
    repeated until nothing changes. Then min(f, R) is a pair of rates this check covered for every f.
    """
    vseg = vmax if vmax_segment is None else vmax_segment
    rate, cause, joint, _, _ = ext.rate_ceiling(t, q, qd, np.asarray(vmax, dtype=float),
                                                np.asarray(vseg, dtype=float),
                                                None if amax is None else np.asarray(amax, dtype=float),
                                                float(s_max))
    return RateCeiling(np.asarray(rate), np.asarray(cause), np.asarray(joint))


def _note(speed: float, effective: float, seg: np.ndarray, slowed: np.ndarray, ceil: RateCeiling) -> str:
    # Share of the executed time spent slowed, the limits that did it, and the joint that set most of it.
    share = float(seg[slowed].sum() / seg.sum())
    causes = set(ceil.cause[slowed].tolist()) - {CAP}
    what = "velocity and acceleration" if causes == {VELOCITY, ACCELERATION} else \
        _CAUSE_NAMES.get(next(iter(causes), VELOCITY))
    joints = ceil.joint[slowed]
    ok = joints >= 0
    j = int(np.bincount(joints[ok], weights=seg[slowed][ok]).argmax()) if ok.any() else 0
    return (f"speed {speed:.2f} slowed at the {what} limits for {100.0 * share:.0f} % of the movement "
            f"(mostly joint {j + 1}): {effective:.2f} on average")


def retime_within_limits(t: np.ndarray, q: np.ndarray, qd: np.ndarray, speed: float, vmax: np.ndarray,
                         amax: Optional[np.ndarray] = None, *, s_max: Optional[float] = None,
                         vmax_segment: Optional[np.ndarray] = None,
                         ceiling: Optional[RateCeiling] = None) -> Trajectory:
    """The path ``q`` (N, 6) rad run ``speed`` times faster except where a joint's limits do not allow it.

    ``t`` (N,) s and ``qd`` (N, 6) rad/s describe the movement at speed 1.0; ``vmax`` (6,) rad/s the
    sample velocity limits, ``vmax_segment`` (6,) rad/s those of the straight segments (default
    ``vmax``), ``amax`` (6,) rad/s^2 the streamed acceleration limits (None: none). Segment i takes
    (t_{i+1} - t_i) / min(speed, R_i) with R = :func:`rate_ceiling` for factors up to ``s_max``
    (default ``speed``; pass the largest factor that may be asked, so that R is the same for every
    asked factor: then a higher factor is never slower on any segment); sample i's velocity is
    ``qd_i`` times the smaller rate of its two segments. A precomputed ``ceiling`` may be passed.

    The result's ``speed`` is the effective factor (duration at 1.0 / duration now), ``requested_speed``
    the asked one, ``slowest`` the lowest local factor, ``limit`` what sets it, and ``note`` says how much
    of the movement was slowed, at which limits and mostly by which joint ('' when nothing was).
    """
    t = np.asarray(t, dtype=float)
    q = np.asarray(q, dtype=float)
    qd = np.asarray(qd, dtype=float)
    speed = float(speed)
    if ceiling is None:
        ceiling = rate_ceiling(t, q, qd, vmax, amax, speed if s_max is None else max(float(s_max), speed),
                               vmax_segment)
    rho = np.minimum(speed, ceiling.rate)
    seg = np.diff(t) / rho
    tt = np.concatenate([[t[0]], t[0] + np.cumsum(seg)])
    r = np.concatenate([[rho[0]], np.minimum(rho[:-1], rho[1:]), [rho[-1]]])
    duration0 = float(t[-1] - t[0])
    effective = min(duration0 / float(tt[-1] - tt[0]), speed) if tt[-1] > tt[0] else speed
    slowed = rho < speed
    note, limit = "", ""
    if slowed.any():
        note = _note(speed, effective, seg, slowed, ceiling)
        k = int(np.argmin(ceiling.rate))
        what = _CAUSE_NAMES.get(int(ceiling.cause[k]), "velocity")
        limit = f"joint {int(ceiling.joint[k]) + 1} {what} limit at t={tt[k]:.2f} s"
    return Trajectory(t=tt, q=q, qd=qd * r[:, None], speed=effective, requested_speed=speed, note=note,
                      slowest=float(r.min()), limit=limit)

"""The ``local`` speed policy of learner state version 3, kept so that a resumed version-3 session
times its movements exactly as it did (``speed.limit_policy: local_v3``; docs/learner.md, "Speed").

Not monotone in the asked factor: the cap search and the choice between a capped and a time-optimal
profile can make a higher factor run part of the path slower (issue 16). New sessions use
:func:`timing.retime_within_limits`.
"""
from __future__ import annotations

from typing import Optional, Tuple

import numpy as np

from .timing import Trajectory, streamed_accelerations


def _timed_by_rate(t: np.ndarray, rate: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    # Segment durations and times for a phase rate per sample; each segment at the slower of its ends.
    seg = np.diff(t) / np.minimum(rate[:-1], rate[1:])
    return seg, np.concatenate([[t[0]], t[0] + np.cumsum(seg)])


def _warp(t: np.ndarray, lim: np.ndarray, cap: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    # Phase rate per sample, segment durations and the warped times for a cap on the rate.
    rate = np.minimum(cap, lim)
    return (rate,) + _timed_by_rate(t, rate)


def _time_optimal_rate(t: np.ndarray, qd: np.ndarray, xmax: np.ndarray, amax: np.ndarray) -> np.ndarray:
    """Phase rate (N,) that is fastest under a rate ceiling sqrt(``xmax``) (N,) and joint accelerations
    within ``amax`` (6,) rad/s^2, by reachability over x = rate^2 (TOPP-RA's backward and forward pass,
    each stage's constraints linear in (d rate^2 / d phase, x)). ``t`` (N,) s the nominal phase,
    ``qd`` (N, 6) rad/s the path's velocity at rate 1. Continuous-time model: the caller checks the
    streamed accelerations of the result and scales it (they scale with the rate squared)."""
    n = t.size
    h = 2.0 * np.diff(t)
    qdd = np.gradient(qd, t, axis=0)
    moving = np.abs(qd) > 1e-12
    qp = np.where(moving, qd, 1.0)
    # Joint j at stage i: lo_j + sl_j x <= u <= hi_j + sl_j x (u = d x / d phase / 2), for moving joints.
    lo = np.where(moving, np.where(qp > 0, -amax / qp, amax / qp), -np.inf)
    hi = np.where(moving, np.where(qp > 0, amax / qp, -amax / qp), np.inf)
    sl = np.where(moving, -qdd / qp, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        # A joint standing still at the stage still accelerates by qdd x.
        still = np.where(~moving & (np.abs(qdd) > 0), amax / np.where(np.abs(qdd) > 0, np.abs(qdd), 1.0), np.inf)
        # Some u must exist: lo_a + sl_a x <= hi_b + sl_b x for every pair of moving joints.
        coef = sl[:, :, None] - sl[:, None, :]
        gap = hi[:, None, :] - lo[:, :, None]
        pair = np.where((coef > 0) & np.isfinite(gap), gap / np.where(coef > 0, coef, 1.0), np.inf)
    x_top = np.maximum(np.minimum(np.minimum(xmax, still.min(axis=1)), pair.reshape(n, -1).min(axis=1)), 0.0)
    lo_l, sl_l, hi_l, h_l, top = lo.tolist(), sl.tolist(), hi.tolist(), h.tolist(), x_top.tolist()
    # Backward: the largest x at each stage from which the rest can still be followed.
    k = [0.0] * n
    k[-1] = top[-1]
    for i in range(n - 2, -1, -1):
        bound = top[i]
        for a in range(len(lo_l[i])):
            c = 1.0 + h_l[i] * sl_l[i][a]
            if lo_l[i][a] != -np.inf and c > 0:
                bound = min(bound, (k[i + 1] - h_l[i] * lo_l[i][a]) / c)
        k[i] = max(bound, 0.0)
    # Forward: accelerate as hard as allowed without leaving what the backward pass found reachable.
    x = [0.0] * n
    x[0] = k[0]
    for i in range(n - 1):
        u = (k[i + 1] - x[i]) / h_l[i]
        for b in range(len(hi_l[i])):
            if hi_l[i][b] != np.inf:
                u = min(u, hi_l[i][b] + sl_l[i][b] * x[i])
        x[i + 1] = min(max(x[i] + h_l[i] * u, 0.0), k[i + 1])
    return np.sqrt(np.asarray(x))


def retime_within_limits_v3(t: np.ndarray, q: np.ndarray, qd: np.ndarray, speed: float, vmax: np.ndarray,
                         amax: Optional[np.ndarray] = None) -> Trajectory:
    """The path ``q`` (N, 6) rad run ``speed`` times faster except where a joint would pass its velocity
    limit ``vmax`` (6,) rad/s: there the movement slows just enough (a local time warp of the phase).

    ``t`` (N,) s and ``qd`` (N, 6) rad/s describe the movement at speed 1.0. The phase advances at the
    rate r_i = min(c, min_j vmax_j / |qd_ij|) at sample i, so every sample's velocity qd_i * r_i is
    within the limits; each segment takes (t_{i+1} - t_i) / min(r_i, r_{i+1}), so the straight-line
    velocity between samples (what the driver streams) stays within them as well. The cap c is
    ``speed``, unless the streamed accelerations (:func:`streamed_accelerations`) would then pass
    ``amax`` (6,) rad/s^2: then c is the largest cap (bisection, to 0.1 % of ``speed``) that keeps them
    within it, or, when faster, the rate follows the time-optimal profile under both limits
    (:func:`_time_optimal_rate`) scaled so the streamed accelerations keep ``amax`` exactly. The path and the order of the samples are unchanged; only the timing is. The result's
    ``speed`` is the effective factor (duration at 1.0 / duration now), ``requested_speed`` the asked
    one, ``slowest`` the lowest local factor, and ``note`` says how much of the movement was slowed, at
    which limits and mostly by which joint ('' when nothing was).
    """
    t = np.asarray(t, dtype=float)
    q = np.asarray(q, dtype=float)
    qd = np.asarray(qd, dtype=float)
    vmax = np.asarray(vmax, dtype=float)
    speed = float(speed)
    mag = np.abs(qd)
    with np.errstate(divide="ignore"):
        # Shaded by 1e-9 like TrajectoryChecker.max_speed, so a slowed sample never fails on rounding.
        ratio = np.where(mag > 0, vmax * (1.0 - 1e-9) / np.where(mag > 0, mag, 1.0), np.inf)
    lim = ratio.min(axis=1)
    rate, seg, tt = _warp(t, lim, speed)
    cap, acc_joint = speed, None
    if amax is not None:
        amax = np.asarray(amax, dtype=float)
        over = lambda times: np.abs(streamed_accelerations(times, q)) / amax  # noqa: E731
        peak = over(tt)
        if peak.max() > 1.0:
            acc_joint = int(np.unravel_index(np.argmax(peak), peak.shape)[1])
            # A uniform factor within both limits is always feasible (accelerations scale with its
            # square), so the search never ends below what slowing the whole movement would give.
            a1 = np.abs(streamed_accelerations(t, q)).max(axis=0)
            with np.errstate(divide="ignore"):
                uniform = float(np.sqrt(np.min(np.where(a1 > 0, amax / np.where(a1 > 0, a1, 1.0), np.inf))))
            lo, hi = min(speed, float(lim.min()), uniform * (1.0 - 1e-9)), speed
            while hi - lo > 1e-3 * speed:      # 0.1 %: finer costs time and changes nothing one sees
                mid = 0.5 * (lo + hi)
                if over(_warp(t, lim, mid)[2]).max() <= 1.0:
                    lo = mid
                else:
                    hi = mid
            cap = lo
            rate, seg, tt = _warp(t, lim, cap)
            # The time-optimal profile slows only around the acceleration peaks; its continuous model
            # differs from the streamed samples by a few %, which one exact scaling removes. Whichever
            # of the two is faster is used (both keep every limit).
            topp = np.minimum(_time_optimal_rate(t, qd, np.minimum(lim, speed) ** 2, amax), np.minimum(lim, speed))
            if topp.min() > 0:
                seg2, tt2 = _timed_by_rate(t, topp)
                worst = over(tt2).max()
                if worst > 1.0:
                    topp = topp * ((1.0 - 1e-9) / np.sqrt(worst))
                    seg2, tt2 = _timed_by_rate(t, topp)
                if seg2.sum() < seg.sum() and over(tt2).max() <= 1.0:
                    rate, seg, tt = topp, seg2, tt2
                    cap = float(rate.max())
    duration0 = float(t[-1] - t[0])
    effective = min(duration0 / float(tt[-1] - tt[0]), speed) if tt[-1] > tt[0] else speed
    slowed = rate < speed
    note = ""
    if slowed.any():
        # Share of the executed time spent slowed, and the joint that set the limit most often.
        share = float(seg[slowed[:-1] | slowed[1:]].sum() / seg.sum())
        at_v = lim < speed
        if acc_joint is not None:
            what, j = ("velocity and acceleration" if (lim < cap).any() else "acceleration"), acc_joint
        else:
            what = "velocity"
            j = int(np.bincount(np.argmin(ratio[at_v], axis=1), minlength=qd.shape[1]).argmax())
        note = (f"speed {speed:.2f} slowed at the {what} limits for {100.0 * share:.0f} % of the movement "
                f"(mostly joint {j + 1}): {effective:.2f} on average")
    return Trajectory(t=tt, q=q, qd=qd * rate[:, None], speed=effective, requested_speed=speed,
                      note=note, slowest=float(rate.min()))

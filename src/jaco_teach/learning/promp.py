"""ProMP movement model over the six arm joints, evaluated by the compiled kernels.

Weights: shape (D*K,), joint-major (``w.reshape(D, K)[d, k]``), radians. A movement lasts
``duration`` seconds at speed 1.0 and is sampled at ``n_steps`` points; the speed factor is applied
afterwards (:func:`retime`), so it is not part of what is learned.
"""
from __future__ import annotations

from typing import Sequence, Tuple

import numpy as np
from scipy.interpolate import CubicSpline

from jaco_teach import kernels as ext

from .errors import FeedbackError
from .settings import N_JOINTS, PrompConfig
# The timing of a path lives in .timing; re-exported here, where it used to be.
from .timing import Trajectory, retime, retime_within_limits, streamed_accelerations  # noqa: F401


class MovementModel:
    """ProMP over ``n_dof`` joints with the parameters of ``config.promp`` (see :class:`PrompConfig`)."""

    def __init__(self, cfg: PrompConfig, n_dof: int = N_JOINTS) -> None:
        self.cfg = cfg
        self.n_dof = int(n_dof)
        self.n_basis = int(cfg.n_basis)
        self.n_weights = self.n_dof * self.n_basis
        self.t = np.linspace(0.0, cfg.duration, cfg.n_steps)
        # The compiled kernel of this size: its basis is made once, so a call is the arithmetic alone.
        self._kernel = ext.Promp(self.n_dof, self.n_basis, cfg.n_steps, cfg.duration, cfg.basis_width)
        self._kernel_t = self._kernel.t
        self._kernel_t.setflags(write=False)

    def trajectory(self, w: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mean trajectory of weights ``w`` (D*K,) at speed 1.0: t (N,) s, q (N, D) rad, qd (N, D) rad/s.

        ``t`` is shared between calls and read-only."""
        q, qd = self._kernel.mean(w)
        return self._kernel_t, q, qd

    def sample(self, mean: np.ndarray, chol: np.ndarray,
               eps: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Weights ``mean + chol @ eps`` for eps (S, D*K) and their trajectories at speed 1.0:
        (w (S, D*K), q (S, N, D) rad, qd (S, N, D) rad/s). Only the lower triangle of ``chol`` is read."""
        return self._kernel.sample(mean, chol, np.atleast_2d(eps))

    def fit(self, t: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Ridge fit of weights (D*K,) to a recording t (M,) s strictly increasing, q (M, D) rad.

        Time is normalised to the phase 0..1, so the fitted movement lasts ``duration`` at speed 1.0
        whatever the recording's length. Raises FeedbackError on malformed input.
        """
        t = np.asarray(t, dtype=float)
        q = np.asarray(q, dtype=float)
        if t.ndim != 1 or q.ndim != 2 or q.shape != (t.size, self.n_dof):
            raise FeedbackError(f"a recording needs t (M,) and q (M, {self.n_dof}); got t {t.shape}, q {q.shape}")
        if t.size < 3:
            raise FeedbackError(f"a recording needs at least 3 samples, got {t.size}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(q))):
            raise FeedbackError("the recording holds NaN or infinite values")
        if np.any(np.diff(t) <= 0):
            raise FeedbackError("the recording's times must be strictly increasing")
        w = ext.promp_fit(t, np.ascontiguousarray(q), self.n_basis, self.cfg.basis_width, self.cfg.ridge)
        w = np.asarray(w, dtype=float).reshape(-1)
        if not np.all(np.isfinite(w)):
            raise FeedbackError("the recording could not be fitted (non-finite weights)")
        return w

    def fit_waypoints(self, times: Sequence[float], joints: Sequence[Sequence[float]],
                      n_samples: int = 301) -> np.ndarray:
        """Weights (D*K,) of a movement through joint waypoints (M, D) rad at ``times`` (M,) s.

        The waypoints are joined by a cubic spline at rest at both ends (zero velocity), sampled at
        ``n_samples`` points and fitted like a recording.
        """
        times = np.asarray(times, dtype=float)
        joints = np.asarray(joints, dtype=float)
        spline = CubicSpline(times, joints, axis=0, bc_type="clamped")
        ts = np.linspace(times[0], times[-1], n_samples)
        return self.fit(ts, spline(ts))

    def base_chol(self, joint_std: Sequence[float]) -> np.ndarray:
        """Lower Cholesky factor (D*K, D*K) of the initial covariance: block-diagonal over joints, and
        within a joint std_d^2 * exp(-(i-k)^2 / (2 l^2)) between basis functions i and k, with
        l = ``correlation_length`` basis functions. Correlated neighbours give smooth draws: independent
        weights make jerky movements whose velocity peaks, not their shape, decide the speed limits."""
        k = np.arange(self.n_basis)
        ell = self.cfg.correlation_length
        corr = np.exp(-0.5 * ((k[:, None] - k[None, :]) / ell) ** 2) if ell > 0 else np.eye(self.n_basis)
        lc = np.linalg.cholesky(corr + 1e-9 * np.eye(self.n_basis))
        out = np.zeros((self.n_weights, self.n_weights))
        for d, s in enumerate(np.asarray(joint_std, dtype=float)):
            out[d * self.n_basis:(d + 1) * self.n_basis, d * self.n_basis:(d + 1) * self.n_basis] = s * lc
        return out


"""Sizing the exploration in task space: the spread of the club head's velocity where it meets the ball.

A fixed spread in radians (the paper's sigma, ``promp.initial_std``) moves the club head by very
different amounts in different worlds: a longer shaft, a shorter movement or another posture at the
ball turn the same joint spread into a wider spread of where the ball goes. What the task cares about
is the head's horizontal velocity at contact: its heading (where the ball goes) and its speed (how far).
Two things are set from the initial movement, linearised at the sample where its head passes closest
to the ball, once, when the learner starts (the paper's fixed sigma is neither):

- The shape: directions of the weights that move the head's point of passage at the ball (its height,
  and its offset across the line of the swing) decide only *whether* the head meets the ball, not where
  the ball goes, and a draw along them that misses shows the participant nothing. Their share of the
  shape S of ``initial_std`` is damped to ``contact_keep``: S' = P S P^T + keep S, with P the projection
  (in S's metric) that removes the linear change of those two coordinates. With keep = 1, S' = S.
- The size: Sigma0 = c^2 S', with c such that the middle level's draws spread the launch heading by at
  most ``heading_sd_deg`` and the speed by at most ``speed_sd`` times the head's speed there (the
  smaller of the two factors, so neither spread is exceeded).

Frames and units: the robot's base frame, metres, seconds, radians. ``club_head`` (3,) m is the head's
reference point in the end-effector frame; ``ball`` (3,) m its centre in the base frame.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np


@dataclass(frozen=True)
class ContactSpread:
    """Where the initial movement meets the ball and how the draws spread there.

    ``index`` the sample (0-based) where the head passes closest to the ball; ``velocity`` (2,) m/s the
    head's horizontal velocity there; ``heading_sd`` (rad) and ``speed_sd`` (m/s) the linearised SDs of
    its heading and speed for draws of covariance S (scale 1); ``scale`` the factor c on S's Cholesky
    factor that meets the targets (1.0 when the head hardly moves at the ball: nothing to size by);
    ``damped`` (2, D*K) the gradients (m per rad of weight) of the head's height and cross offset there,
    whose directions the shape damps (None: not damped)."""

    index: int
    velocity: np.ndarray
    heading_sd: float
    speed_sd: float
    scale: float
    damped: Optional[np.ndarray] = None

    @property
    def speed(self) -> float:
        """Head speed at the ball, m/s (horizontal)."""
        return float(np.hypot(*self.velocity))


def head_velocity(arm, q: np.ndarray, qd: np.ndarray, club_head: np.ndarray) -> np.ndarray:
    """Base-frame velocity (3,) m/s of the point ``club_head`` (3,) m of the end-effector frame for joints
    ``q`` (6,) rad moving at ``qd`` (6,) rad/s: v_ee + w x (R club_head) from the geometric Jacobian."""
    J = np.asarray(arm.jacobian(q))
    rot = np.asarray(arm.fk(q))[:3, :3]
    tw = J @ qd
    return tw[:3] + np.cross(tw[3:], rot @ club_head)


def contact_gradient(model, arm, mean: np.ndarray, club_head, ball, step: float = 1e-5):
    """Sample index, horizontal head velocity (2,) m/s, its derivative (2, D*K) (m/s per rad of weight)
    and the derivative (2, D*K) (m per rad) of the head's height and of its offset across the velocity,
    at the sample of the movement of ``mean`` (D*K,) rad where the head passes closest to the point
    ``ball`` (3,) m; central differences of ``step`` rad on each weight (the trajectory is linear in the
    weights, the kinematics are not)."""
    club_head = np.asarray(club_head, dtype=float)
    _, q, qd = model.trajectory(mean)
    head = np.asarray(arm.point_batch(np.ascontiguousarray(q), club_head))
    i = int(np.argmin(np.linalg.norm(head - np.asarray(ball, dtype=float), axis=1)))
    n = model.n_weights
    eye = np.eye(n)
    _, qs, qds = model.sample(mean, step * eye, np.vstack([eye, -eye]))
    v0 = head_velocity(arm, q[i], qd[i], club_head)[:2]
    grad = np.empty((2, n))
    for k in range(n):
        vp = head_velocity(arm, qs[k, i], qds[k, i], club_head)[:2]
        vm = head_velocity(arm, qs[n + k, i], qds[n + k, i], club_head)[:2]
        grad[:, k] = (vp - vm) / (2.0 * step)
    hp = np.asarray(arm.point_batch(np.ascontiguousarray(qs[:, i]), club_head))
    dpos = (hp[:n] - hp[n:]) / (2.0 * step)                 # (D*K, 3)
    sp = float(np.hypot(*v0))
    across = np.array([-v0[1], v0[0], 0.0]) / sp if sp > 0 else np.array([0.0, 1.0, 0.0])
    pos_grad = np.stack([dpos[:, 2], dpos @ across])
    return i, v0, grad, pos_grad


def damped_shape(shape_chol: np.ndarray, damped: Optional[np.ndarray], keep: float) -> np.ndarray:
    """Cholesky factor (D*K, D*K) of S' = P S P^T + ``keep`` S, S = ``shape_chol`` shape_chol^T (rad^2),
    P = I - S G^T (G S G^T)^-1 G the S-orthogonal projection removing the linear change along the rows
    of ``damped`` G (2, D*K); ``shape_chol`` itself when G is None or ``keep`` is 1."""
    if damped is None or keep >= 1.0:
        return shape_chol
    S = shape_chol @ shape_chol.T
    G = np.asarray(damped, dtype=float)
    GSG = G @ S @ G.T
    if not np.linalg.cond(GSG) < 1e12:      # the head's passage does not move (or along one line only)
        return shape_chol
    K = S @ G.T @ np.linalg.inv(GSG)
    P = np.eye(S.shape[0]) - K @ G
    out = P @ S @ P.T + keep * S
    return np.linalg.cholesky(0.5 * (out + out.T))


def size_spread(model, arm, mean: np.ndarray, chol_shape: np.ndarray, club_head, ball,
                heading_sd_deg: float, speed_sd: float, contact_keep: float = 1.0) -> ContactSpread:
    """The factor c on the (damped, ``contact_keep`` < 1) shape of ``chol_shape`` (D*K, D*K) rad (S's
    Cholesky factor) that spreads the launch heading by ``heading_sd_deg`` (deg) or the head speed by
    ``speed_sd`` (fraction of its speed at the ball), whichever is reached first, for the movement of
    ``mean`` (D*K,) rad; see the module doc. The shape to scale is
    ``damped_shape(chol_shape, result.damped, contact_keep)``."""
    i, v, grad, pos_grad = contact_gradient(model, arm, mean, club_head, ball)
    speed = float(np.hypot(*v))
    if not speed > 1e-3:
        return ContactSpread(i, v, float("nan"), float("nan"), 1.0)
    damped = pos_grad if contact_keep < 1.0 else None
    chol_shape = damped_shape(chol_shape, damped, contact_keep)
    u = v / speed
    g_speed = u @ grad                                   # d|v| / dw, m/s per rad
    g_heading = np.array([-u[1], u[0]]) @ grad / speed   # d heading / dw, rad per rad
    sd_speed = float(np.linalg.norm(g_speed @ chol_shape))
    sd_heading = float(np.linalg.norm(g_heading @ chol_shape))
    factors = []
    if sd_heading > 0:
        factors.append(math.radians(heading_sd_deg) / sd_heading)
    if sd_speed > 0:
        factors.append(speed_sd * speed / sd_speed)
    scale = min(factors) if factors else 1.0
    return ContactSpread(i, v, sd_heading, sd_speed, float(scale), damped)

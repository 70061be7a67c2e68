"""Adapting the shape of the exploration covariance from the learner's own steps (not in the paper).

PIBB^2 draws around its mean with a fixed shape Sigma0 whose size decays. Re-aiming a putt in joint
space takes a coordinated change of several joints (turn the swing about the ball, not away from it);
drawing along the direction the mean has been moving finds such changes sooner. This is the rank-one
update of CMA-ES with its evolution path, with the size left to the paper's rules: the shape is
rescaled to Sigma0's trace after every update, so ``levels[level] * cov_scale`` still sets how much the
draws spread in total, and exploration still decreases over time at every level.

A floor keeps a share ``floor`` of Sigma0 in the shape: S <- (1 - floor) S + floor Sigma0 after each
update. Without it, directions the mean never moved along shrink by (1 - shape_rate) per update, more
when the path is long, until the shape is numerically singular (the Cholesky factor fails) in a long
session; with it, the smallest eigenvalue of S stays at least ``floor`` times Sigma0's. (Both terms have
Sigma0's trace, so the size is unchanged.)

Arrays: ``shape`` (n, n) rad^2, symmetric positive definite; ``path`` (n,) rad; ``step`` (n,) rad, the
change of the mean in one update; n = D*K ProMP weights. Pure functions; the learner owns the state.
"""
from __future__ import annotations

import math
from typing import Tuple

import numpy as np


def advance_path(path: np.ndarray, step: np.ndarray, scale: float, path_rate: float) -> np.ndarray:
    """Evolution path (n,) rad after a mean step ``step`` (n,) rad drawn at covariance multiplier
    ``scale`` (> 0): (1 - c) path + sqrt(c (2 - c)) step / sqrt(scale), with c = ``path_rate``."""
    c = float(path_rate)
    return (1.0 - c) * np.asarray(path, dtype=float) + math.sqrt(c * (2.0 - c)) * np.asarray(step, dtype=float) \
        / math.sqrt(float(scale))


def adapt_shape(shape: np.ndarray, path: np.ndarray, shape_rate: float, sigma0: np.ndarray,
                floor: float) -> np.ndarray:
    """(1 - f) N((1 - c) shape + c path path^T) + f sigma0, (n, n) rad^2: N rescales to the trace of
    ``sigma0`` (n, n) rad^2, c = ``shape_rate``, f = ``floor``."""
    c, f = float(shape_rate), float(floor)
    p = np.asarray(path, dtype=float)
    s0 = np.asarray(sigma0, dtype=float)
    s = (1.0 - c) * np.asarray(shape, dtype=float) + c * np.outer(p, p)
    s *= float(np.trace(s0)) / float(np.trace(s))
    return s if f == 0.0 else (1.0 - f) * s + f * s0


def shape_update(shape: np.ndarray, path: np.ndarray, step: np.ndarray, scale: float, shape_rate: float,
                 path_rate: float, sigma0: np.ndarray, floor: float) -> Tuple[np.ndarray, np.ndarray]:
    """The new (shape (n, n), path (n,)) after one update whose mean moved by ``step`` (n,) rad."""
    p = advance_path(path, step, scale, path_rate)
    return adapt_shape(shape, p, shape_rate, sigma0, floor), p

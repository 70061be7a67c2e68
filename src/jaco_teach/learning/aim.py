"""Where the preferences say the ball should go: a posterior over the launch that would reach the hole.

PIBB^2 learns the aim only through its mean, which moves to the preferred draw: with a mirrored pair
mean +- e the aim wanders by about the draw's own spread, and the preference's information is spent in
one step. Each answer says more than that: "A's ball came closer than B's". In task coordinates of a
launch, x = (heading, 2 ln speed), both relative to the initial movement's launch, a ball rolling
straight from the ball's place stops exp(x_s - s*) times as far as the target launch x* = (h*, s*)
would roll it, at an angle x_h - h* off the line to the hole, so how far it misses, in units of the
hole's distance, is a function of x - x* alone (:func:`miss`); the hole's distance, the rolling
friction and the restitution drop out. A grid over x* keeps the log-likelihood of every answer so far
(a probit of the difference of the two misses, with a lapse rate for answers that are simply wrong);
``learner.Learner`` centres its pairs' heading on the posterior's, narrows their launch spread towards
the posterior's, and among a few draws shows the pair whose answer is expected to say the most
(:func:`information`).

What a launch is, in the learner's model: the club head's horizontal velocity on the segment of its
path where it first comes within the contact radius of the ball's centre (:func:`launch`), the
direction the ball leaves in and its speed up to a constant factor. The learner knows the arm, the
ball's place and the contact radius (its safety and contact checks use them too), nothing of the hole.

Frames and units: the robot's base frame, metres, seconds; headings in radians, counter-clockwise
positive seen from above; speeds as 2 ln of the ratio to the initial launch's speed (so 0.1 is 5 %
faster, and a ball rolls about 10 % further).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np
from scipy.special import ndtr


@dataclass(frozen=True)
class AimModel:
    """The grid over the target and the answer model.

    ``heading_range`` (rad) and ``speed_range`` (2 ln of the speed ratio) bound the target relative to the
    initial launch, ``n`` cells per axis (a uniform prior over them). An answer "A closer than B" is
    right with probability ``lapse`` + (1 - 2 ``lapse``) Phi((miss_B - miss_A) / sd), sd = ``noise_abs`` +
    ``noise_rel`` x the two misses' mean (misses in units of the hole's distance)."""

    heading_range: float = math.radians(25.0)
    speed_range: Tuple[float, float] = (-1.5, 2.5)
    n: int = 61
    lapse: float = 0.05
    noise_abs: float = 0.03
    noise_rel: float = 0.2

    def grid(self) -> "Cells":
        """The n*n cells over the target (a uniform prior over them), heading-major."""
        h = np.linspace(-self.heading_range, self.heading_range, self.n)
        s = np.linspace(self.speed_range[0], self.speed_range[1], self.n)
        ih, js = np.meshgrid(np.arange(self.n), np.arange(self.n), indexing="ij")
        return Cells(h, s, ih.reshape(-1), js.reshape(-1))


@dataclass(frozen=True)
class Cells:
    """Cells over the target launch: cell k is at heading ``h[ih[k]]`` rad and 2 ln speed ratio
    ``s[js[k]]``. The target grid takes n headings and n speeds to n*n cells, so what depends on the
    heading or on the speed alone (a cosine, an exponential) is computed n times, not n*n times.

    ``h`` (a,) rad, ``s`` (b,), ``ih`` and ``js`` (N,) indices into them."""

    h: np.ndarray
    s: np.ndarray
    ih: np.ndarray
    js: np.ndarray

    @classmethod
    def of(cls, gh: np.ndarray, gs: np.ndarray) -> "Cells":
        """The cells at headings ``gh`` (N,) rad and 2 ln speed ratios ``gs`` (N,)."""
        h, ih = np.unique(np.asarray(gh, dtype=float), return_inverse=True)
        s, js = np.unique(np.asarray(gs, dtype=float), return_inverse=True)
        return cls(h, s, ih.reshape(-1), js.reshape(-1))

    @property
    def gh(self) -> np.ndarray:
        """Heading (N,) rad of each cell."""
        return self.h[self.ih]

    @property
    def gs(self) -> np.ndarray:
        """2 ln speed ratio (N,) of each cell."""
        return self.s[self.js]

    @property
    def size(self) -> int:
        """Number of cells N."""
        return int(self.ih.size)

    def take(self, idx: np.ndarray) -> "Cells":
        """The cells ``idx`` (M,) of these, in that order (repeats allowed)."""
        return Cells(self.h, self.s, self.ih[idx], self.js[idx])


def launch(t: np.ndarray, head: np.ndarray, centre: np.ndarray, radius: float) -> Optional[np.ndarray]:
    """Horizontal head velocity (2,) m/s on the first segment of the path ``head`` (N, 3) m at times ``t``
    (N,) s (linear between samples) that comes within ``radius`` m of ``centre`` (3,) m; None when no
    segment does (the head misses the ball) or that segment takes no time."""
    a = head[:-1] - centre
    d = head[1:] - head[:-1]
    aa = np.einsum("ij,ij->i", a, a)
    dd = np.einsum("ij,ij->i", d, d)
    # Only a segment that starts within the radius plus its own length can come within the radius.
    near = np.flatnonzero(aa <= radius * radius + 2.0 * radius * np.sqrt(dd) + dd)
    if near.size == 0:
        return None
    an, dn, ddn = a[near], d[near], dd[near]
    ad = np.einsum("ij,ij->i", an, dn)
    tau = np.minimum(np.maximum(-ad / np.where(ddn > 0, ddn, 1.0), 0.0), 1.0)
    hit = np.flatnonzero(aa[near] + 2 * tau * ad + tau * tau * ddn <= radius * radius)
    if hit.size == 0:
        return None
    i = int(near[hit[0]])
    dt = float(t[i + 1] - t[i])
    return d[i, :2] / dt if dt > 0 else None


def coords(v: np.ndarray, v0: np.ndarray) -> np.ndarray:
    """Task coordinates (2,) of the launch velocity ``v`` (2,) m/s relative to ``v0`` (2,) m/s: the heading
    difference (rad, in (-pi, pi], counter-clockwise positive) and 2 ln(|v| / |v0|)."""
    dh = math.atan2(v0[0] * v[1] - v0[1] * v[0], v0[0] * v[0] + v0[1] * v[1])
    return np.array([dh, 2.0 * math.log(max(float(np.hypot(*v)), 1e-9) / float(np.hypot(*v0)))])


def miss(gh: np.ndarray, gs: np.ndarray, x: np.ndarray) -> np.ndarray:
    """How far the ball of launch ``x`` (..., 2) misses the hole, for a target at each of the cells
    (``gh``, ``gs``) (N,): the mean of its closest approach to the hole and its rest distance, in units of
    the hole's distance, shape (..., N). It rolls straight from the ball to exp(x_s - s*) times the
    target's rolling distance, at x_h - h* off the line to the hole. (The plain form; the learner uses
    :func:`miss_at`, which gives the same numbers over :class:`Cells`.)"""
    x = np.asarray(x, dtype=float)
    rho = np.exp(x[..., 1, None] - gs)
    dh = x[..., 0, None] - gh
    c = np.cos(dh)
    rest = np.sqrt(np.maximum(rho * rho - 2.0 * rho * c + 1.0, 0.0))
    # Rolling away from the hole it was closest at the start; past the foot of the hole on its line, as
    # close as the hole's distance from that line; short of it, where it stopped.
    closest = np.where(c <= 0.0, 1.0, np.where(rho >= c, np.abs(np.sin(dh)), rest))
    return 0.5 * (closest + rest)


def miss_at(cells: Cells, x: np.ndarray) -> np.ndarray:
    """:func:`miss` (..., N) for the target at each of ``cells`` (N) and launches ``x`` (..., 2), the same
    numbers computed per distinct heading and speed of the cells."""
    x = np.asarray(x, dtype=float)
    rho = np.exp(x[..., 1, None] - cells.s)[..., cells.js]
    dh = x[..., 0, None] - cells.h
    c = np.cos(dh)[..., cells.ih]
    sn = np.abs(np.sin(dh))[..., cells.ih]
    rest = np.sqrt(np.maximum(rho * rho - 2.0 * rho * c + 1.0, 0.0))
    closest = np.where(c <= 0.0, 1.0, np.where(rho >= c, sn, rest))
    return 0.5 * (closest + rest)


def answer_probability(model: AimModel, cells: Cells, first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """P (..., N) that the ball of launch ``first`` (..., 2) is judged closer to the hole than that of
    ``second`` (..., 2), for a target at each of ``cells`` (N)."""
    da = miss_at(cells, first)
    db = miss_at(cells, second)
    sd = model.noise_abs + model.noise_rel * 0.5 * (da + db)
    return model.lapse + (1.0 - 2.0 * model.lapse) * ndtr((db - da) / sd)


def answer_loglik(model: AimModel, cells: Cells, better: np.ndarray, worse: np.ndarray) -> np.ndarray:
    """Log-likelihood (N,) at ``cells`` (N) of "the ball of launch ``better`` (2,) came closer to the hole
    than that of ``worse`` (2,)"."""
    return np.log(answer_probability(model, cells, better, worse))


def shown_loglik(cells: Cells, x: np.ndarray, sd: float) -> np.ndarray:
    """Log-likelihood (N,) at ``cells`` (N) of "the target is near the launch ``x`` (2,)": a Gaussian of
    SD ``sd`` in task coordinates (a demonstration, or a fallback the participant loads)."""
    return -0.5 * ((cells.gh - x[0]) ** 2 + (cells.gs - x[1]) ** 2) / (sd * sd)


def entropy(p):
    """Entropy (nats) of a yes/no answer that is yes with probability ``p`` (scalar or array)."""
    q = np.minimum(np.maximum(p, 1e-12), 1.0 - 1e-12)
    return -(q * np.log(q) + (1.0 - q) * np.log1p(-q))


def posterior_moments(loglik: np.ndarray, cells: Cells) -> Tuple[np.ndarray, np.ndarray]:
    """Mean (2,) and covariance (2, 2) of the target launch (heading rad, 2 ln speed ratio) under the
    log-posterior ``loglik`` (N,) at ``cells`` (N)."""
    w = np.exp(loglik - loglik.max())
    w /= w.sum()
    X = np.stack([cells.gh, cells.gs])
    m = X @ w
    d = X - m[:, None]
    return m, (d * w) @ d.T


def representative_cells(loglik: np.ndarray, cells: Cells, n: int = 256) -> Cells:
    """``n`` of ``cells`` (N), each standing for 1/n of the posterior ``loglik`` (N,), by systematic
    resampling: deterministic, so a resumed learner ranks as it ranked."""
    w = np.exp(loglik - loglik.max())
    c = np.cumsum(w)
    idx = np.minimum(np.searchsorted(c, (np.arange(n) + 0.5) * (c[-1] / n)), w.size - 1)
    return cells.take(idx)


def information(model: AimModel, cells: Cells, first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Expected information (nats) (k,) of the answer to each of k pairs ``first`` / ``second`` (k, 2)
    about the target, over equally weighted posterior ``cells`` (N): the entropy of the predicted answer
    less its mean entropy given the target (as in CMA-ES-IG's query selection)."""
    q = answer_probability(model, cells, first, second)
    return entropy(q.mean(axis=-1)) - entropy(q).mean(axis=-1)


def narrowing(C: np.ndarray, want: np.ndarray) -> np.ndarray:
    """T (2, 2) such that draws of launch covariance ``C`` (2, 2), mapped by T, have the covariance ``want``
    (2, 2) along the directions where that is narrower than C, and C's where it is not: T = C^1/2 M^1/2
    C^-1/2, M = C^-1/2 want C^-1/2 with its eigenvalues clipped at 1 (narrowed, never widened)."""
    ev, V = np.linalg.eigh(C)
    ch = V @ np.diag(np.sqrt(ev)) @ V.T
    cih = V @ np.diag(1.0 / np.sqrt(ev)) @ V.T
    M = cih @ want @ cih
    mv, U = np.linalg.eigh(0.5 * (M + M.T))
    mh = U @ np.diag(np.sqrt(np.minimum(np.maximum(mv, 0.0), 1.0))) @ U.T
    return ch @ mh @ cih

"""PIBB^2's weighting and decay rules as pure numpy functions (docs/learner.md, "PIBB^2, exactly as implemented").

Arrays: ``rewards`` (n,) of the kept samples, ``kinds`` (n,) ints of :class:`feedback.Kind`,
``samples`` (n, D*K) ProMP weights (rad). Nothing here keeps state; :class:`learner.Learner` owns it.
"""
from __future__ import annotations

import numpy as np

from .feedback import Kind
from .settings import PibbConfig


def decay_past_rewards(rewards: np.ndarray, kinds: np.ndarray, new_kinds: np.ndarray,
                       cfg: PibbConfig) -> np.ndarray:
    """Past rewards (n,) after the decay that precedes appending a new pair with kinds ``new_kinds`` (2,).

    Every past reward is multiplied by ``reward_decay`` (0.9) except correction samples and, with
    ``spare_latest_guidance`` (the paper's rule), the most recent guidance sample counting the new pair:
    if the new pair carries a guidance mark, no past guidance sample is exempt any more. If the new pair
    carries a guidance mark, every past non-correction reward is multiplied by ``guidance_decay`` (0.5)
    as well.
    """
    rewards = np.asarray(rewards, dtype=float)
    kinds = np.asarray(kinds)
    out = rewards.copy()
    if out.size == 0:
        return out
    new_guidance = bool(np.any(np.asarray(new_kinds) == Kind.GUIDANCE))
    decayed = kinds != Kind.CORRECTION
    if cfg.spare_latest_guidance and not new_guidance:
        g = np.flatnonzero(kinds == Kind.GUIDANCE)
        if g.size:
            decayed[g[-1]] = False
    out[decayed] *= cfg.reward_decay
    if new_guidance:
        out[kinds != Kind.CORRECTION] *= cfg.guidance_decay
    return out


def eliteness(kinds: np.ndarray, cfg: PibbConfig) -> np.ndarray:
    """Per-sample eliteness h_i (n,): ``gain * h`` for guidance and correction samples, ``h`` otherwise."""
    kinds = np.asarray(kinds)
    marked = (kinds == Kind.GUIDANCE) | (kinds == Kind.CORRECTION)
    return np.where(marked, cfg.mark_eliteness_gain * cfg.eliteness, cfg.eliteness)


def normalise_rewards(rewards: np.ndarray, h: np.ndarray) -> np.ndarray:
    """r_n = -h_i (1 - (r - min r) / (max r - min r)), shape (n,); all zeros when every reward is equal."""
    r = np.asarray(rewards, dtype=float)
    span = r.max() - r.min()
    if not span > 0.0:
        return np.zeros_like(r)
    return -np.asarray(h, dtype=float) * (1.0 - (r - r.min()) / span)


def sample_weights(normalised: np.ndarray) -> np.ndarray:
    """exp(r_n) / sum exp(r_n), shape (n,). r_n <= 0 and its maximum is 0, so no overflow can occur."""
    e = np.exp(np.asarray(normalised, dtype=float))
    return e / e.sum()


def weighted_mean(samples: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Weighted average of the kept samples' ProMP weights: (n, D*K), (n,) -> (D*K,)."""
    return np.asarray(weights, dtype=float) @ np.asarray(samples, dtype=float)


def kept_weights(rewards: np.ndarray, kinds: np.ndarray, cfg: PibbConfig) -> np.ndarray:
    """Weights (n,) of the kept samples from their rewards (n,) and kinds (n,): eliteness, normalisation,
    exponentiated and normalised."""
    return sample_weights(normalise_rewards(rewards, eliteness(kinds, cfg)))


def update(samples: np.ndarray, rewards: np.ndarray, kinds: np.ndarray, cfg: PibbConfig) -> tuple:
    """Weights (n,) and new mean (D*K,) of the kept samples (rewards already decayed and appended)."""
    w = kept_weights(rewards, kinds, cfg)
    return w, weighted_mean(samples, w)


def bounded_update(samples: np.ndarray, rewards: np.ndarray, kinds: np.ndarray, cfg: PibbConfig) -> tuple:
    """:func:`update` with the history bound of ``cfg.history`` (not in the paper; ``all`` is its rule).

    ``count``: only the newest ``history_size`` samples take part (and are kept). ``share``: after the
    weights are computed, samples holding less than ``history_min_share`` of the total weight are
    dropped, except correction samples (they never decay, and keep the low end of the normalisation)
    and the newest pair; the weights and mean are then computed over the rest. Returns (samples (m,
    D*K), rewards (m,), kinds (m,), weights (m,), mean (D*K,)) of the m samples kept."""
    samples = np.asarray(samples, dtype=float)
    rewards = np.asarray(rewards, dtype=float)
    kinds = np.asarray(kinds)
    if cfg.history == "count" and rewards.size > cfg.history_size:
        samples, rewards, kinds = samples[-cfg.history_size:], rewards[-cfg.history_size:], kinds[-cfg.history_size:]
    w, mean = update(samples, rewards, kinds, cfg)
    if cfg.history == "share":
        keep = (w >= cfg.history_min_share) | (kinds == Kind.CORRECTION)
        keep[-2:] = True
        if not keep.all():
            samples, rewards, kinds = samples[keep], rewards[keep], kinds[keep]
            w, mean = update(samples, rewards, kinds, cfg)
    return samples, rewards, kinds, w, mean

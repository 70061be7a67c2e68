"""Small stand-ins for the session's collaborators, for ROS-free tests (not for studies).

``FakeLearner`` keeps the learner's contract where the session relies on it: seeded proposals that
a JSON round trip reproduces exactly, refusal of marks that contradict the preference and of
feedback for a pair that is not the current one, fallbacks, exploration levels and a speed clamp.
Its "learning" is a plain move of the mean towards the preferred movement.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from .ports import LearnerFactory, LearnerPort, Pair

_LIKED = {"none": (False, False), "first": (True, False), "second": (False, True), "both": (True, True)}


@dataclass
class FakeTrajectory:
    """``t`` (N,) s, ``q`` (N, 6) rad, ``qd`` (N, 6) rad/s; ``speed`` the factor it runs at (after the cap)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    speed: float = 1.0


class FakeLearner(LearnerPort):
    """Seeded toy learner over ``dim`` weights; trajectories are a line in joint space (6 joints)."""

    def __init__(self, seed: int = 0, dim: int = 12, speed_cap: float = 1.5) -> None:
        self.mean = np.zeros(dim)
        self.rng = np.random.default_rng(seed)
        self.level = 2
        self.speed = 1.0
        self.speed_cap = speed_cap
        self.next_id = 0
        self.pending: Optional[Tuple[int, list]] = None
        self.fallbacks: list = []
        self.updates = 0

    def _traj(self, w: np.ndarray) -> FakeTrajectory:
        n = 11
        duration = 3.0 / self.speed
        t = np.linspace(0.0, duration, n)
        end = np.resize(w, 6)
        q = np.outer(t / duration, end)
        qd = np.tile(end / duration, (n, 1))
        return FakeTrajectory(t, q, qd, float(self.speed))

    def propose(self) -> Pair:
        scale = 0.1 * (0.5, 0.75, 1.0, 1.5, 2.0)[self.level] * (0.973 ** self.updates)
        w = self.mean + scale * self.rng.standard_normal((2, self.mean.size))
        pid = self.next_id
        self.next_id += 1
        self.pending = (pid, w.tolist())
        return Pair(pid, w, [self._traj(w[0]), self._traj(w[1])])

    def feedback(self, pair_id, preference, guidance, correction, save_fallback) -> None:
        if self.pending is None or self.pending[0] != pair_id:
            raise ValueError(f"pair {pair_id} was not proposed (pending: {self.pending and self.pending[0]})")
        liked = _LIKED[preference]
        for i in range(2):
            if (guidance[i] or save_fallback[i]) and not liked[i]:
                raise ValueError(f"guidance on movement {i + 1} contradicts preference {preference!r}")
            if correction[i] and liked[i]:
                raise ValueError(f"correction on movement {i + 1} contradicts preference {preference!r}")
        w = np.asarray(self.pending[1])
        for i in range(2):
            if save_fallback[i]:
                self.fallbacks.append(w[i].tolist())
        if any(liked):
            self.mean = 0.5 * self.mean + 0.5 * w[[i for i in range(2) if liked[i]]].mean(axis=0)
        self.pending = None
        self.updates += 1

    def demonstrate(self, t, q) -> None:
        t = np.asarray(t, float)
        q = np.asarray(q, float)
        if t.ndim != 1 or q.shape != (t.size, 6) or t.size < 2 or not np.all(np.isfinite(q)):
            raise ValueError(f"a demonstration needs t (M,) and q (M, 6), M >= 2, finite; got {t.shape}, {q.shape}")
        self.mean = np.resize(q[-1], self.mean.size).astype(float)
        self.pending = None

    def load_fallback(self) -> None:
        if not self.fallbacks:
            raise ValueError("no fallback saved")
        self.mean = np.asarray(self.fallbacks[-1], float)
        self.pending = None

    def set_exploration(self, level: int) -> None:
        if level not in range(5):
            raise ValueError(f"unknown exploration level {level!r}")
        self.level = int(level)

    def set_speed(self, factor: float) -> Tuple[float, str]:
        if factor > self.speed_cap:
            self.speed = self.speed_cap
            return self.speed, f"speed {factor:g} limited to {self.speed_cap:g}: joint velocity limit"
        self.speed = float(factor)
        return self.speed, ""

    def retime(self, pair: Pair) -> Pair:
        return Pair(pair.pair_id, pair.weights, [self._traj(pair.weights[0]), self._traj(pair.weights[1])])

    def n_fallbacks(self) -> int:
        return len(self.fallbacks)

    def to_json(self) -> str:
        return json.dumps({"mean": self.mean.tolist(), "rng": self.rng.bit_generator.state, "level": self.level,
                           "speed": self.speed, "cap": self.speed_cap, "next_id": self.next_id,
                           "pending": self.pending, "fallbacks": self.fallbacks, "updates": self.updates})

    @classmethod
    def from_json(cls, s: str) -> "FakeLearner":
        d = json.loads(s)
        obj = cls(dim=len(d["mean"]), speed_cap=d["cap"])
        obj.mean = np.asarray(d["mean"], float)
        obj.rng.bit_generator.state = d["rng"]
        obj.level, obj.speed, obj.next_id = d["level"], d["speed"], d["next_id"]
        obj.pending = tuple(d["pending"]) if d["pending"] else None
        obj.fallbacks, obj.updates = d["fallbacks"], d["updates"]
        return obj


class FakeLearnerFactory(LearnerFactory):
    def __init__(self, **kwargs) -> None:
        self.kwargs = kwargs

    def new(self, seed: int) -> FakeLearner:
        return FakeLearner(seed=seed, **self.kwargs)

    def from_json(self, state: str) -> FakeLearner:
        return FakeLearner.from_json(state)

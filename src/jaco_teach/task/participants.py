"""Simulated participants: how a person of Group 1 or Group 2 answers a pair, each by a stated rule.

A participant sees where each ball went, with noisy perception, and remembers the best result seen so
far. Every rule below has its constants in config/task.yaml (section ``participants``); every random
choice comes from the participant's own seeded generator.

Perception: a movement that missed the ball is seen for what it is; a hit is seen as a hit; otherwise
the participant perceives a score = mean of the closest approach and the rest distance to the hole (m),
plus Gaussian noise of sd ``noise_abs + noise_rel * score``, and whether the ball stopped short or long
(the component of rest - hole along the ball -> hole line, with the same noise).

Group 1 (preference only):
  both hit -> both; one hit -> that one; neither touched the ball -> none; otherwise the lower perceived
  score is preferred, unless the two are within ``indifference`` m: then both if both beat the best
  score so far, else none.
Group 2 (all modalities), in addition, each used only with the participant's own propensity (drawn once
from [propensity_min, 1]) when its rule fires:
  guidance   on a preferred movement that is a hit or beats the best score so far by ``guidance_margin``.
  save       a preferred movement that is a hit or beats the saved fallback's score by ``save_margin``
             (saving counts as guidance in the learner).
  correction on a rejected movement that missed the ball or is worse than the best so far by
             ``correction_margin``.
  speed      after the feedback: the preferred (else the better) ball stopped short (long) by more than
             ``speed_deadband`` m -> speed up (down) by ``speed_gain`` x the shortfall (per m), at least
             ``speed_step`` and at most ``speed_step_max``; the slider stays within the learner's speed range.
  exploration after a hit or a score under ``explore_close`` m: one level lower; after
             ``explore_patience`` trials without a new best: one level higher.
  load       when a fallback exists and for ``load_patience`` trials no movement came within
             ``load_margin`` of the saved fallback's score: load it (exploration back to the middle).
  demonstration at most once, from trial ``demo_after`` on, with probability ``demo_probability`` per
             trial while no hit has happened: the participant guides the arm through the best movement
             seen so far, with hand tremor (smooth noise of sd ``demo_tremor`` rad) and their own timing.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Optional, Tuple

import numpy as np

from jaco_teach.config import ConfigError, reject_unknown, require_number

from .minigolf import PuttOutcome

DEFAULTS = {
    "noise_abs": 0.03, "noise_rel": 0.15, "indifference": 0.03, "propensity_min": 0.5,
    "guidance_margin": 0.02, "save_margin": 0.05, "correction_margin": 0.25,
    "speed_deadband": 0.12, "speed_step": 0.1, "speed_gain": 0.5, "speed_step_max": 0.3, "explore_close": 0.12, "explore_patience": 6,
    "load_patience": 5, "load_margin": 0.15, "demo_after": 10, "demo_probability": 0.05,
    "demo_tremor": 0.01,
}


def participant_params(section: Optional[Mapping[str, Any]]) -> dict:
    """Validated participant constants (``config/task.yaml: participants``) with defaults."""
    s = dict(section or {})
    where = "config/task.yaml: participants"
    reject_unknown(s, list(DEFAULTS), where=where)
    out = {}
    for k, v in DEFAULTS.items():
        integer = k in ("explore_patience", "load_patience", "demo_after")
        out[k] = require_number(s, k, where=where, lo=0.0, default=v, integer=integer)
    if out["demo_probability"] > 1 or out["propensity_min"] > 1:
        raise ConfigError(f"{where}: probabilities must lie in [0, 1]")
    return out


@dataclass
class Seen:
    """What the participant perceived of one movement."""

    contact: bool
    hit: bool
    score: float        # perceived distance measure, m (0 for a hit)
    short: float        # perceived signed overshoot along ball->hole, m (negative = short)


@dataclass
class Answer:
    """Everything the participant does after one pair (feedback plus the controls used)."""

    preference: str
    guidance: Tuple[bool, bool] = (False, False)
    correction: Tuple[bool, bool] = (False, False)
    save_fallback: Tuple[bool, bool] = (False, False)
    speed: Optional[float] = None          # new speed factor, None = unchanged
    exploration: Optional[int] = None      # new level, None = unchanged
    load_fallback: bool = False
    demonstrate_best: bool = False         # guide the arm through the best movement seen so far


class SimulatedParticipant:
    """One seeded participant of ``group`` (1 or 2); ``task`` is the TaskConfig (hole and ball)."""

    def __init__(self, group: int, seed: int, task, params: Optional[dict] = None,
                 speed_range: Tuple[float, float] = (0.5, 2.0)) -> None:
        if group not in (1, 2):
            raise ValueError(f"group must be 1 or 2, got {group!r}")
        self.group = group
        self.p = participant_params(params)
        self.rng = np.random.default_rng(seed)
        self.task = task
        lo = self.p["propensity_min"]
        self.propensity = {m: float(self.rng.uniform(lo, 1.0)) for m in
                           ("guidance", "save", "correction", "speed", "exploration", "load")}
        self.best = np.inf          # best perceived score so far
        self.saved_score = np.inf   # perceived score of the latest saved fallback
        self.speed = 1.0
        self.speed_range = (float(speed_range[0]), float(speed_range[1]))
        self.exploration = 2
        self.since_best = 0
        self.since_saved_close = 0
        self.demonstrated = False
        self.any_hit = False
        hole = np.asarray(task.hole, float)
        ball = np.asarray(task.ball, float)
        self._dir = (hole - ball) / np.linalg.norm(hole - ball)

    def perceive(self, o: PuttOutcome) -> Seen:
        """Noisy perception of outcome ``o``."""
        if o.hit:
            return Seen(True, True, 0.0, 0.0)
        if not o.contact:
            return Seen(False, False, float(o.rest_distance) + 1.0, -self.task.hole_distance)
        true = 0.5 * (o.closest + o.rest_distance)
        sd = self.p["noise_abs"] + self.p["noise_rel"] * true
        score = max(true + self.rng.normal(0.0, sd), 0.0)
        along = float((np.asarray(o.rest) - np.asarray(self.task.hole)) @ self._dir)
        return Seen(True, False, score, along + self.rng.normal(0.0, sd))

    def _use(self, modality: str) -> bool:
        return bool(self.rng.random() < self.propensity[modality])

    def answer(self, outcomes: Tuple[PuttOutcome, PuttOutcome], trial: int,
               has_fallback: bool) -> Tuple[Answer, Tuple[Seen, Seen]]:
        """The participant's answer to a pair whose movements had ``outcomes`` in trial ``trial`` (1-based)."""
        s = (self.perceive(outcomes[0]), self.perceive(outcomes[1]))
        pref = self._preference(s)
        ans = Answer(pref)
        liked = {"none": (False, False), "first": (True, False), "second": (False, True),
                 "both": (True, True)}[pref]
        best_before = self.best
        if self.group == 2:
            g, c, sv = [False, False], [False, False], [False, False]
            for i in range(2):
                if liked[i]:
                    if (s[i].hit or s[i].score < best_before - self.p["guidance_margin"]) and self._use("guidance"):
                        g[i] = True
                    if (s[i].hit or s[i].score < self.saved_score - self.p["save_margin"]) and self._use("save"):
                        sv[i] = True
                elif (not s[i].contact or s[i].score > best_before + self.p["correction_margin"]) \
                        and self._use("correction"):
                    c[i] = True
            ans.guidance, ans.correction, ans.save_fallback = tuple(g), tuple(c), tuple(sv)
            saved = [s[i].score for i in range(2) if sv[i]]
            if saved:
                self.saved_score = min(saved)   # the learner's latest fallback is what "load" restores
        trial_best = min(x.score for x in s)
        improved = trial_best < self.best
        self.best = min(self.best, trial_best)
        self.any_hit = self.any_hit or any(x.hit for x in s)
        self.since_best = 0 if improved else self.since_best + 1
        if self.group == 2:
            self._controls(ans, s, liked, trial, has_fallback or any(ans.save_fallback))
        return ans, s

    def _preference(self, s: Tuple[Seen, Seen]) -> str:
        a, b = s
        if a.hit and b.hit:
            return "both"
        if a.hit or b.hit:
            return "first" if a.hit else "second"
        if not a.contact and not b.contact:
            return "none"
        if abs(a.score - b.score) < self.p["indifference"]:
            return "both" if max(a.score, b.score) < self.best else "none"
        return "first" if a.score < b.score else "second"

    def _controls(self, ans: Answer, s, liked, trial: int, has_fallback: bool) -> None:
        p = self.p
        # Speed: judge the movement they liked (else the better one) for length.
        idx = [i for i in range(2) if liked[i]] or [int(np.argmin([x.score for x in s]))]
        ref = s[idx[0]]
        if ref.contact and not ref.hit and abs(ref.short) > p["speed_deadband"] and self._use("speed"):
            step = min(max(p["speed_gain"] * abs(ref.short), p["speed_step"]), p["speed_step_max"])
            self.speed = float(np.clip(self.speed - np.sign(ref.short) * step, *self.speed_range))
            ans.speed = round(self.speed, 6)
        # Exploration.
        close = any(x.hit for x in s) or min(x.score for x in s) < p["explore_close"]
        if close and self.exploration > 0 and self._use("exploration"):
            self.exploration -= 1
            ans.exploration = self.exploration
        elif self.since_best >= p["explore_patience"] and self.exploration < 4 and self._use("exploration"):
            self.exploration += 1
            self.since_best = 0
            ans.exploration = self.exploration
        # Fallback load.
        near_saved = min(x.score for x in s) <= self.saved_score + p["load_margin"]
        self.since_saved_close = 0 if near_saved else self.since_saved_close + 1
        if has_fallback and self.since_saved_close >= p["load_patience"] and self._use("load"):
            ans.load_fallback = True
            self.since_saved_close = 0
            if self.exploration != 2:
                self.exploration = 2
                ans.exploration = 2
            return
        # Demonstration.
        if not self.demonstrated and not self.any_hit and trial >= p["demo_after"] \
                and self.rng.random() < p["demo_probability"]:
            self.demonstrated = True
            ans.demonstrate_best = True

    def demonstration(self, t: np.ndarray, q: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """A kinesthetic recording of the movement (t (N,) s, q (N, 6) rad) as this participant would
        guide it: their own pace (0.8..1.25 x), 100 Hz, and smooth hand tremor of sd ``demo_tremor``."""
        pace = float(self.rng.uniform(0.8, 1.25))
        tt = np.arange(0.0, t[-1] * pace, 0.01)
        qq = np.stack([np.interp(tt / pace, t, q[:, j]) for j in range(q.shape[1])], axis=1)
        knots = np.linspace(0.0, tt[-1], 8)
        tremor = self.rng.normal(0.0, self.p["demo_tremor"], (knots.size, q.shape[1]))
        qq = qq + np.stack([np.interp(tt, knots, tremor[:, j]) for j in range(q.shape[1])], axis=1)
        return tt, qq

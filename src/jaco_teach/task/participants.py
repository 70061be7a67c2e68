"""Simulated participants: how a person of Group 1 or Group 2 answers a pair, each by a stated rule.

A participant sees where each ball went, with noisy perception, remembers the best result seen so far
and what they saved as a fallback, and reads the GUI's speed note; nothing else (not the learner's
state, not the hole's position beyond where the balls stopped relative to it). Every rule below has its
constants in config/task.yaml (section ``participants``); every random choice comes from the
participant's own seeded generator. docs/learner.md ("Simulated participants") says which of the
paper's observations each Group-2 rule follows.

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
  guidance   on a preferred movement that is news: a result beating the best so far by
             ``guidance_margin``, the first hit, or a hit after a trial without one (the robot found it
             again). A hit like the one before is not marked again.
  save       the better preferred movement, when it beats the saved fallback: a hit beats a saved miss,
             a miss must be ``save_margin`` closer than the saved one; a second hit is not saved again.
             (Saving counts as guidance in the learner.)
  correction on a rejected movement that missed the ball or is worse than the best so far by
             ``correction_margin``.
  speed      after the feedback, from the preferred balls (none preferred: both; else the better one):
             all short (long) by more than ``speed_deadband`` m -> slider up (down) by ``speed_gain`` x
             the distance of the ball nearest the hole (per m), at least ``speed_step`` and at most
             ``speed_step_max``, within the learner's speed range. Up from the slider's value (each
             movement has its own joint limit, so a higher slider still lets later movements run
             faster); down from the speed the movement actually ran at (the GUI notes when joint limits
             slowed it below the slider). Balls on both sides of the hole: no change.
  exploration one level lower after a hit or a score under ``explore_close`` m, and from a raised level
             (above the middle) when a movement swung past the ball; one level higher after
             ``explore_patience`` trials without a new best or a hit.
  load       when a fallback exists and for ``load_patience`` trials no movement came within
             ``load_margin`` of the saved fallback's score: load it (and a raised exploration back to
             the middle, to stay near the good movement).
  demonstration at most once, from trial ``demo_after`` on, with probability ``demo_probability`` per
             trial while no hit has happened: the participant guides the arm through the best movement
             seen so far, with hand tremor (smooth noise of sd ``demo_tremor`` rad) and their own timing.
A load or a demonstration takes the place of nothing: the participant gives feedback on the pair first,
then uses the controls, which act on the next pair.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Mapping, Optional, Tuple

import numpy as np

from jaco_teach.config import read_section, setting
from jaco_teach.config.defaults import SPEED_RANGE

from .minigolf import Outcome

_NONNEG = dict(lo=0.0)
_SHARE = dict(lo=0.0, hi=1.0)


@dataclass(frozen=True)
class ParticipantConstants:
    """``config/task.yaml: participants`` (m, trials, shares; see the module docstring for each rule)."""

    noise_abs: float = setting(0.03, unit="m", **_NONNEG)
    noise_rel: float = setting(0.15, unit="per m", **_NONNEG)
    indifference: float = setting(0.03, unit="m", **_NONNEG)
    propensity_min: float = setting(0.5, **_SHARE)
    guidance_margin: float = setting(0.02, unit="m", **_NONNEG)
    save_margin: float = setting(0.05, unit="m", **_NONNEG)
    correction_margin: float = setting(0.25, unit="m", **_NONNEG)
    speed_deadband: float = setting(0.12, unit="m", **_NONNEG)
    speed_step: float = setting(0.1, **_NONNEG)
    speed_gain: float = setting(0.5, unit="1/m", **_NONNEG)
    speed_step_max: float = setting(0.3, **_NONNEG)
    explore_close: float = setting(0.12, unit="m", **_NONNEG)
    explore_patience: int = setting(6, lo=0, unit="trials")
    load_patience: int = setting(3, lo=0, unit="trials")
    load_margin: float = setting(0.15, unit="m", **_NONNEG)
    demo_after: int = setting(10, lo=0, unit="trial")
    demo_probability: float = setting(0.05, **_SHARE)
    demo_tremor: float = setting(0.01, unit="rad", **_NONNEG)


DEFAULTS = dataclasses.asdict(ParticipantConstants())
"""The constants' defaults as the plain dict :func:`participant_params` returns."""


def participant_params(section: Optional[Mapping[str, Any]]) -> dict:
    """Validated participant constants (``config/task.yaml: participants``) with defaults, as a plain dict."""
    return dataclasses.asdict(read_section(ParticipantConstants, section, "config/task.yaml", prefix="participants"))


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
                 speed_range: Tuple[float, float] = SPEED_RANGE) -> None:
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
        self.saved_hit = False      # the latest saved fallback was a hit
        self.hit_last_trial = False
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

    def perceive(self, o: Outcome) -> Seen:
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

    def answer(self, outcomes: Tuple[Outcome, Outcome], trial: int, has_fallback: bool,
               applied: Optional[Tuple[float, float]] = None) -> Tuple[Answer, Tuple[Seen, Seen]]:
        """The participant's answer to a pair whose movements had ``outcomes`` in trial ``trial`` (1-based).

        ``has_fallback``: a fallback is saved (the GUI's load button is enabled). ``applied``: the speed
        factor each movement actually ran at (the GUI's speed note; default: the slider's value).
        Returns the answer and what was perceived of each movement.
        """
        s = (self.perceive(outcomes[0]), self.perceive(outcomes[1]))
        pref = self._preference(s)
        ans = Answer(pref)
        liked = {"none": (False, False), "first": (True, False), "second": (False, True),
                 "both": (True, True)}[pref]
        best_before = self.best
        hit_now = any(x.hit for x in s)
        if self.group == 2:
            g, c, sv = [False, False], [False, False], [False, False]
            for i in range(2):
                if liked[i]:
                    # A hit is news the first time, and again when the robot finds it after losing it.
                    news = (not self.hit_last_trial) if s[i].hit else \
                        s[i].score < best_before - self.p["guidance_margin"]
                    if news and self._use("guidance"):
                        g[i] = True
                elif (not s[i].contact or s[i].score > best_before + self.p["correction_margin"]) \
                        and self._use("correction"):
                    c[i] = True
            # Save the better liked movement if it beats what is saved (a hit beats a saved miss).
            cand = [i for i in range(2) if liked[i]]
            if cand:
                i = min(cand, key=lambda j: s[j].score)
                better = (not self.saved_hit) if s[i].hit else s[i].score < self.saved_score - self.p["save_margin"]
                if better and self._use("save"):
                    sv[i] = True
                    self.saved_score, self.saved_hit = s[i].score, s[i].hit
            ans.guidance, ans.correction, ans.save_fallback = tuple(g), tuple(c), tuple(sv)
        trial_best = min(x.score for x in s)
        improved = trial_best < self.best
        self.best = min(self.best, trial_best)
        self.any_hit = self.any_hit or hit_now
        # A hit is as good as it gets: it is progress, not a reason to explore more.
        self.since_best = 0 if (improved or hit_now) else self.since_best + 1
        if self.group == 2:
            self._controls(ans, s, liked, trial, has_fallback or any(ans.save_fallback), applied)
        self.hit_last_trial = hit_now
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

    def _controls(self, ans: Answer, s, liked, trial: int, has_fallback: bool,
                  applied: Optional[Tuple[float, float]] = None) -> None:
        p = self.p
        # Speed: judge the movements they liked (else the better one) for length. Short: slider up
        # (each movement has its own joint limit, so a higher slider lets the next ones run faster even
        # when this one was limited). Long: down from the speed it actually ran at (the GUI notes when
        # joint limits slowed a movement below the slider; lowering only the slider would change nothing
        # that the participant sees). Balls on both sides of the hole: the speed is not the problem.
        idx = [k for k in range(2) if liked[k]] or [int(np.argmin([x.score for x in s]))]
        if len(idx) == 1 and not liked[idx[0]] and s[1 - idx[0]].contact and not s[1 - idx[0]].hit:
            idx = [0, 1]                         # neither liked: both balls tell the length
        refs = [s[k] for k in idx if s[k].contact and not s[k].hit]
        ran = min([self.speed] + ([float(applied[k]) for k in idx] if applied is not None else []))
        sides = {bool(r.short < 0) for r in refs if abs(r.short) > p["speed_deadband"]}
        if refs and len(sides) == 1 and all(abs(r.short) > p["speed_deadband"] for r in refs) \
                and self._use("speed"):
            short = min((r.short for r in refs), key=abs)     # the ball nearest the hole sets the step
            step = min(max(p["speed_gain"] * abs(short), p["speed_step"]), p["speed_step_max"])
            new = float(np.clip((self.speed + step) if short < 0 else (ran - step), *self.speed_range))
            if abs(new - self.speed) > 1e-9:
                self.speed = new
                ans.speed = round(self.speed, 6)
        # Exploration: down after a hit or a close result; down from a raised level when the robot
        # swung past the ball (too wild); up after explore_patience trials without progress.
        close = any(x.hit for x in s) or min(x.score for x in s) < p["explore_close"]
        wild = self.exploration > 2 and not all(x.contact for x in s)
        if (close or wild) and self.exploration > 0 and self._use("exploration"):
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
            if self.exploration > 2:     # back to a good movement: stay near it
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

"""Feedback on one proposed pair, and its mapping to PIBB^2 rewards (pure functions).

The four-way preference gives the reward pair of the paper; a guidance mark raises a preferred
movement's reward, a correction mark lowers a rejected one's, and saving a movement as a fallback
counts as a guidance mark on it. A mark that contradicts the preference is refused.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from typing import Any, Tuple

import numpy as np

from .errors import FeedbackError
from .settings import PibbConfig


class Preference(str, Enum):
    """Which movements of the pair the participant liked. Values are the wire strings."""

    NONE = "none"
    FIRST = "first"
    SECOND = "second"
    BOTH = "both"

    @classmethod
    def parse(cls, value: Any) -> "Preference":
        """Preference from an enum member or its wire string; FeedbackError otherwise."""
        if isinstance(value, Preference):
            return value
        try:
            return cls(value)
        except (ValueError, TypeError):
            raise FeedbackError(f"unknown preference {value!r}; expected one of "
                                f"{[p.value for p in cls]}") from None

    def liked(self) -> Tuple[bool, bool]:
        """(movement 1 preferred, movement 2 preferred)."""
        return {Preference.NONE: (False, False), Preference.FIRST: (True, False),
                Preference.SECOND: (False, True), Preference.BOTH: (True, True)}[self]


class Kind(int, Enum):
    """What a kept sample is, for decay and eliteness. Stored as its int in the learner's JSON."""

    PREFERENCE = 0      # an ordinary preferred or rejected movement
    GUIDANCE = 1        # preferred and marked as guidance (or saved as fallback)
    CORRECTION = 2      # rejected and marked as correction
    DEMONSTRATION = 3   # weights fitted to a demonstration (or a loaded fallback)


def _pair(value: Any, name: str) -> Tuple[bool, bool]:
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        raise FeedbackError(f"{name} must be a pair of booleans (movement 1, movement 2), got {value!r}")
    out = []
    for v in value:
        if isinstance(v, (bool, np.bool_)):
            out.append(bool(v))
        else:
            raise FeedbackError(f"{name} must be a pair of booleans, got {value!r}")
    return out[0], out[1]


@dataclass(frozen=True)
class Feedback:
    """The participant's answer for one pair.

    ``preference``: which movements were liked. ``guidance``/``correction``/``save_fallback``: per
    movement (1, 2) marks. Validation happens in :func:`validate_feedback` (the constructor accepts
    anything, so a malformed answer can be refused with a sentence instead of a TypeError).
    """

    preference: Any
    guidance: Any = (False, False)
    correction: Any = (False, False)
    save_fallback: Any = (False, False)


@dataclass(frozen=True)
class CheckedFeedback:
    """A validated :class:`Feedback`: parsed preference and three boolean pairs."""

    preference: Preference
    guidance: Tuple[bool, bool]
    correction: Tuple[bool, bool]
    save_fallback: Tuple[bool, bool]


def validate_feedback(fb: Any) -> CheckedFeedback:
    """Parse and check ``fb``; raise FeedbackError naming the contradiction.

    Rules: guidance only on a preferred movement; saving a fallback counts as guidance, so also only on a
    preferred movement; correction only on a movement that was not preferred.
    """
    if not isinstance(fb, (Feedback, CheckedFeedback)):
        raise FeedbackError(f"feedback must be a Feedback, got {type(fb).__name__}")
    pref = Preference.parse(fb.preference)
    g = _pair(fb.guidance, "guidance")
    c = _pair(fb.correction, "correction")
    s = _pair(fb.save_fallback, "save_fallback")
    liked = pref.liked()
    for i in range(2):
        m = i + 1
        if g[i] and not liked[i]:
            raise FeedbackError(f"guidance on movement {m} contradicts the preference '{pref.value}': "
                                f"only a preferred movement can be marked as guidance")
        if s[i] and not liked[i]:
            raise FeedbackError(f"saving movement {m} as a fallback counts as guidance and contradicts the "
                                f"preference '{pref.value}': only a preferred movement can be saved")
        if c[i] and liked[i]:
            raise FeedbackError(f"correction on movement {m} contradicts the preference '{pref.value}': "
                                f"only a movement that was not preferred can be corrected")
    return CheckedFeedback(pref, g, c, s)


def pair_rewards(fb: CheckedFeedback, cfg: PibbConfig) -> Tuple[np.ndarray, np.ndarray]:
    """Rewards (2,) and kinds (2,) of the pair's movements under validated feedback ``fb``.

    both (+100, +100), first (+100, -100), second (-100, +100), none (-100, -100); guidance (or a saved
    fallback) on a preferred movement gives +150, correction on a rejected one -150.
    """
    liked = fb.preference.liked()
    rewards = np.empty(2)
    kinds = np.empty(2, dtype=np.int64)
    for i in range(2):
        if liked[i]:
            marked = fb.guidance[i] or fb.save_fallback[i]
            rewards[i] = cfg.reward_guidance if marked else cfg.reward_preferred
            kinds[i] = Kind.GUIDANCE if marked else Kind.PREFERENCE
        else:
            rewards[i] = cfg.reward_correction if fb.correction[i] else cfg.reward_rejected
            kinds[i] = Kind.CORRECTION if fb.correction[i] else Kind.PREFERENCE
    assert all(math.isfinite(r) for r in rewards)
    return rewards, kinds

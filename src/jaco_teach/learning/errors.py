"""Errors the learner raises. Every refusal leaves the learner's state exactly as it was."""
from __future__ import annotations


class LearnerError(ValueError):
    """Base class of the learner's refusals (a ValueError, so callers may catch either)."""


class FeedbackError(LearnerError):
    """A call that is malformed or inconsistent: a mark contradicting the preference, feedback for a
    pair that was not proposed, NaN, an unknown exploration level, a speed out of range, ..."""


class StateError(LearnerError):
    """A serialised learner state that cannot be read (wrong version, shape, or content)."""


class ProposalError(LearnerError):
    """No trajectory passing the safety check could be drawn within the redraw budget; ``reasons``
    lists why the candidates were rejected."""

    def __init__(self, message: str, reasons: list[str] | None = None) -> None:
        super().__init__(message)
        self.reasons = list(reasons or [])

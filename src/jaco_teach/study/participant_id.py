"""The participant-id rule: a pseudonym of ASCII letters, digits, '-' and '_' (docs/session.md).

The id names the journal file (``<journal_dir>/<id>.jsonl``) and appears in every export, so it must
be a plain file name on every system: it starts with a letter or a digit (never '-', which a shell
reads as an option), holds nothing else than ASCII letters, digits, '-' and '_' (no spaces, no
newline, no non-ASCII digits such as '٠٧'), and is at most :data:`MAX_LENGTH` characters long.
"""
from __future__ import annotations

import re

MAX_LENGTH = 32
"""Longest accepted id, characters."""

_RULE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]*")


class ParticipantIdError(ValueError):
    """The id breaks the rule; the message says which part."""


def participant_id_problem(pid: object) -> str:
    """Why ``pid`` is not a valid participant id ('' when it is one). Pure; English sentence."""
    if not isinstance(pid, str):
        return f"participant id must be text, got {type(pid).__name__}"
    if not pid:
        return "participant id is empty"
    if len(pid) > MAX_LENGTH:
        return f"participant id {pid!r} is longer than {MAX_LENGTH} characters"
    if not ("a" <= pid[0].lower() <= "z" or "0" <= pid[0] <= "9"):
        return f"participant id {pid!r} must start with an ASCII letter or digit"
    if _RULE.fullmatch(pid) is None:
        return f"participant id {pid!r} may hold only ASCII letters, digits, '-' and '_'"
    return ""


def check_participant_id(pid: object) -> str:
    """``pid`` when it follows the rule, else :class:`ParticipantIdError` saying why."""
    why = participant_id_problem(pid)
    if why:
        raise ParticipantIdError(why)
    return pid  # type: ignore[return-value]

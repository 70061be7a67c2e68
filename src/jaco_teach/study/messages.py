"""What the session says, as codes with parameters: one English template per code.

The session answers every command with a :class:`~jaco_teach.study.interface.Reply` whose ``message``
is the English text of a code in :data:`CATALOGUE` (logs and journals stay English and greppable);
``Reply.code``/``Reply.params`` carry the code itself in-process. Over ROS only the text travels, so
:func:`parse` recovers (code, params) from it: the GUI translates codes, never English sentences.

Parameters named ``reason`` hold another message (a learner's or the arm's sentence); :func:`parse`
reads them again (``parse_nested``), so a known inner reason is translated too and an unknown one is
kept aside as technical detail. Pure functions, no Qt.
"""
from __future__ import annotations

import re
from functools import lru_cache
from typing import Any, Dict, Optional, Tuple

CATALOGUE: Dict[str, str] = {
    # phase and group rules
    "not_in_phase": "{control} is not possible in phase {phase}",
    "group1_only": "{control} is not available to group 1 (preference only)",
    "no_fallback_saved": "no fallback movement has been saved yet",
    "arm_not_back": ("the arm has not reported back yet ({reason}); the session can resume once it has, "
                     "or after {seconds} s"),
    "marks_pending": "waiting for the experimenter's hit marks of trial {trial} (movement {movements})",
    # session
    "session_started": "session started",
    "session_resumed": "session resumed",
    "session_paused": "session paused",
    "session_stopped": "session stopped",
    "arm_stopped": "arm stopped",
    "estop_paused": "emergency stop: arm stopped, session paused",
    "resumed_from_journal": ("resumed from journal at trial {trial} (last event: {event}); "
                             "press start to continue"),
    "arm_back": "the arm is back; press start to show the movement again",
    "arm_not_back_timeout": ("the arm did not report back within {seconds} s ({reason}); check it, then press "
                             "start to try again"),
    "movement_not_completed": "movement {movement} not completed: {reason}",
    "internal_error": "internal error: {reason}",
    "no_safe_pair": "no safe movement pair could be drawn: {reason}",
    "journal_write": "{path}: cannot write the journal: {reason}",
    "journal_refused": "not recorded, nothing changed: {reason}. Free space for the journal, then try again",
    # participant commands
    "feedback_accepted": "feedback accepted",
    "feedback_accepted_finished": "feedback accepted; session finished",
    "feedback_refused": "feedback refused: {reason}",
    "replaying": "replaying movement {movement}",
    "exploration_set": "exploration level {level}",
    "exploration_refused": "exploration refused: {reason}",
    "speed_set": "speed {speed}",
    "speed_set_slowed": "speed {speed}, in effect {effective}",
    "speed_refused": "speed refused: {reason}",
    "demonstration_started": "demonstration started: move the arm, then press stop",
    "demonstration_refused_arm": "demonstration refused by the arm: {reason}",
    "demonstration_lost": "demonstration lost: {reason}",
    "demonstration_not_used": "demonstration stopped but not used: {reason}",
    "demonstration_taken": "demonstration of {seconds} s taken; new movements follow",
    "fallback_refused": "fallback refused: {reason}",
    "fallback_loaded": "fallback loaded; new movements follow",
    "stale_pair": "{command} is about pair {asked}, but pair {current} of trial {trial} is shown",
    "recorded": "recorded",
    "no_click_in_phase": "no click is recorded in phase {phase}",
    # hit marks
    "marked": "trial {trial}, movement {movement} marked {verdict}",
    "corrected": "trial {trial}, movement {movement} corrected to {verdict} (was {previous})",
    "mark_not_run": "movement {movement} of trial {trial} has not run yet",
    "mark_running": "movement {movement} of trial {trial} is still running",
    "mark_no_trial": "trial {trial} has not started yet (the session is at trial {current})",
    "mark_bad_trial": "trial must be a whole number 1..{n}, got {value}",
    "mark_bad_hit": "hit must be true or false, got {value}",
    "mark_unchanged": "trial {trial}, movement {movement} is already marked {verdict}",
    # argument checks (interface)
    "bad_movement": "movement must be 1 or 2, got {value}",
    "speed_out_of_range": "speed {speed} is outside the allowed range {lo}..{hi}",
    # inner reasons the learner and the arm give (parsed when nested)
    "guidance_contradicts": ("guidance on movement {movement} contradicts the preference '{preference}': "
                             "{detail}"),
    "correction_contradicts": ("correction on movement {movement} contradicts the preference "
                               "'{preference}': {detail}"),
    "fallback_contradicts": ("saving movement {movement} as a fallback counts as guidance and contradicts "
                             "the preference '{preference}'{detail}"),
    "fallback_none": "no fallback has been saved yet",
    "recording_too_short": "a recording needs at least {need} samples, got {got}",
    "recording_not_finite": "the recording holds NaN or infinite values",
    "recording_not_increasing": "the recording's times must be strictly increasing",
    "demonstration_unsafe": "demonstration refused: the fitted movement is not safe to replay: {detail}",
    "no_recording": "this arm has no demonstration recording to play back",
    "no_demonstration": "no demonstration is running",
    # clients
    "node_unreachable": "teach node not reachable ({service}): {detail}",
    "call_failed": "call {service} failed: {detail}",
}
"""code -> English template; ``{name}`` are the parameters (str.format)."""

NESTED = ("reason",)
"""Parameters that hold another message, parsed again by :func:`parse_nested`."""


def text(code: str, **params: Any) -> str:
    """The English message of ``code`` with ``params`` (KeyError for an unknown code or parameter)."""
    return CATALOGUE[code].format(**params)


@lru_cache(maxsize=None)
def _pattern(code: str) -> "re.Pattern[str]":
    tpl = CATALOGUE[code]
    out, pos = [], 0
    for m in re.finditer(r"\{(\w+)\}", tpl):
        out.append(re.escape(tpl[pos:m.start()]))
        # 'reason' and 'detail' may hold anything (another sentence); the others are single values
        out.append(f"(?P<{m.group(1)}>.*)" if m.group(1) in ("reason", "detail") else f"(?P<{m.group(1)}>.+?)")
        pos = m.end()
    out.append(re.escape(tpl[pos:]))
    return re.compile("".join(out), re.DOTALL)


def parse(message: str) -> Optional[Tuple[str, Dict[str, str]]]:
    """(code, params as strings) of an English ``message`` from the catalogue, or None.

    When several templates match, the one with the most literal text wins (the most specific).
    """
    if not isinstance(message, str) or not message:
        return None
    best: Optional[Tuple[str, Dict[str, str]]] = None
    best_len = -1
    for code in CATALOGUE:
        m = _pattern(code).fullmatch(message)
        if m:
            literal = len(re.sub(r"\{\w+\}", "", CATALOGUE[code]))
            if literal > best_len:
                best, best_len = (code, dict(m.groupdict())), literal
    return best


def parse_nested(message: str) -> Optional[Tuple[str, Dict[str, Any]]]:
    """Like :func:`parse`, with every ``reason`` parameter parsed again into a (code, params) tuple,
    or left a plain string when it is not from the catalogue."""
    got = parse(message)
    if got is None:
        return None
    code, params = got
    out: Dict[str, Any] = dict(params)
    for key in NESTED:
        if key in out:
            inner = parse_nested(out[key])
            out[key] = inner if inner is not None else out[key]
    return code, out

"""Checking a session's start before anything is launched: the id's rule and what its journal says.

The start dialog asks for a participant id and a group. The same id with an existing journal is
either the same participant coming back (an unfinished session of the same group: offer to resume
it) or a mistake (a finished session, another group, a journal that cannot be read: refuse and say
why). Pure function over the journal folder; codes with parameters, so the dialog says it in its
language.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Optional

from .journal import JournalError, journal_path, read_events
from .participant_id import participant_id_problem


@dataclass(frozen=True)
class StartCheck:
    """What starting ``participant`` in ``group`` would do.

    ``ok``: it may start (``resume`` True: it continues the existing journal at ``trial``);
    otherwise ``code`` says why not: bad_id, finished, other_group, unreadable (``params`` hold the
    details: ``reason``, ``group``, ``trial``). ``journal``: the journal's path ('' for a bad id).
    """

    ok: bool
    code: str = ""
    resume: bool = False
    trial: int = 0
    journal: str = ""
    params: Dict[str, str] = field(default_factory=dict)


def check_start(journal_dir: Path | str, participant: str, group: int) -> StartCheck:
    """Whether ``participant`` (a pseudonym) may start or resume in ``group`` (1|2) in ``journal_dir``."""
    why = participant_id_problem(participant)
    if why:
        return StartCheck(False, "bad_id", params={"reason": why})
    path = journal_path(journal_dir, participant)
    if not path.exists():
        return StartCheck(True, "new", journal=str(path))
    try:
        events = read_events(path, repair=False)
    except (JournalError, OSError, UnicodeDecodeError) as exc:
        return StartCheck(False, "unreadable", journal=str(path), params={"reason": str(exc)})
    if not events:
        return StartCheck(True, "new", journal=str(path))
    first = events[0]
    if first.get("type") != "session_started" or first.get("participant") != participant:
        return StartCheck(False, "unreadable", journal=str(path),
                          params={"reason": "the journal does not start with this participant's session"})
    trial = max(int(e.get("trial", 0)) for e in events)
    if int(first.get("group", 0)) != int(group):
        return StartCheck(False, "other_group", trial=trial, journal=str(path),
                          params={"group": str(first.get("group"))})
    if any(e.get("type") == "session_finished" for e in events):
        return StartCheck(False, "finished", trial=trial, journal=str(path))
    return StartCheck(True, "resume", resume=True, trial=trial, journal=str(path))


def journal_group(journal_dir: Path | str, participant: str) -> Optional[int]:
    """The group of ``participant``'s existing journal, or None (no journal, unreadable, bad id)."""
    if participant_id_problem(participant):
        return None
    path = journal_path(journal_dir, participant)
    try:
        events = read_events(path, repair=False) if path.exists() else []
    except (JournalError, OSError, UnicodeDecodeError):
        return None
    return int(events[0].get("group", 0)) or None if events else None

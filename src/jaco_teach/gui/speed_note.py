"""Reading the learner's speed notes, so the participant window can say them in its own language.

The learner writes its notes in English (``learning.promp.retime_within_limits`` for the local policy,
``Learner._timed`` for the clamp policy, ``Learner.set_speed`` joining one per movement with "; ").
This pure parser turns such a note into numbers; a note it does not know comes back as None and is
shown as it is. Factors are speed multipliers (1.0 = the generated timing), ``share`` a percentage of
the movement's executed time, joints 1-based.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import List, Optional

_NUM = r"([0-9]+(?:\.[0-9]+)?)"
_SLOWED = re.compile(rf"speed {_NUM} slowed at the (?:velocity|acceleration|velocity and acceleration) limits "
                     rf"for {_NUM} % of the movement \(mostly joint ([0-9]+)\): {_NUM} on average")
_LIMITED = re.compile(rf"speed {_NUM} limited to {_NUM}: joint (?:([0-9]+) )?(?:velocity|acceleration) limit")
_MOVEMENT = re.compile(r"movement ([0-9]+): (.*)")


@dataclass(frozen=True)
class SpeedNotePart:
    """One movement's note: ``kind`` "slowed" (local policy: ``factor`` is the effective factor and
    ``share`` the % of the movement slowed) or "limited" (clamp: ``factor`` is the factor it ran at);
    ``requested`` the slider's factor; ``movement`` 1 or 2 (None when the note names none); ``joint``
    the limiting joint (None when not named)."""

    kind: str
    requested: float
    factor: float
    joint: Optional[int] = None
    share: Optional[float] = None
    movement: Optional[int] = None


def parse_speed_note(note: str) -> Optional[List[SpeedNotePart]]:
    """The parts of ``note`` in order, or None when any part is not a note this module knows."""
    if not note or not note.strip():
        return None
    parts: List[SpeedNotePart] = []
    for piece in note.split("; "):
        movement = None
        m = _MOVEMENT.fullmatch(piece)
        if m:
            movement, piece = int(m.group(1)), m.group(2)
        s = _SLOWED.fullmatch(piece)
        if s:
            parts.append(SpeedNotePart("slowed", float(s.group(1)), float(s.group(4)), int(s.group(3)),
                                       float(s.group(2)), movement))
            continue
        c = _LIMITED.fullmatch(piece)
        if c:
            joint = int(c.group(3)) if c.group(3) else None
            parts.append(SpeedNotePart("limited", float(c.group(1)), float(c.group(2)), joint, None, movement))
            continue
        return None
    return parts

"""What the participant window says in its notices: the speed sentence and the blue notices.

Short sentences a naive participant understands: the speed note (the learner's numbers are the
experimenter's), a pause, Absenden waiting for the experimenter's hit marks, a demonstration the
learner did not take. Pure functions of the state (and of the code of the last reply); Qt only for
the translation (context "Notices").
"""
from __future__ import annotations

from typing import Optional, Tuple

from PyQt5.QtCore import QCoreApplication

from jaco_teach.study.interface import Phase, SessionState

from .speed_note import parse_speed_note

_translate = QCoreApplication.translate

NOT_USED = ("demonstration_not_used", "demonstration_lost")
"""Reply codes after which the participant is told the demonstration was not used."""


def phase_text(st: Optional[SessionState]) -> str:
    """The status line: what is happening now and what the participant may do."""
    if st is None:
        return _translate("Notices", "Verbinde mit dem Roboter …")
    p = st.phase
    if p == Phase.IDLE:
        return _translate("Notices", "Bitte warten: die Sitzung hat noch nicht begonnen.")
    if p == Phase.PROPOSING:
        return _translate("Notices", "Der Roboter bereitet zwei neue Bewegungen vor …")
    if p == Phase.EXECUTING_1:
        return _translate("Notices", "Bewegung 1 wird gezeigt. Bitte zuschauen.")
    if p == Phase.EXECUTING_2:
        return _translate("Notices", "Bewegung 2 wird gezeigt. Bitte zuschauen.")
    if p == Phase.AWAITING_FEEDBACK:
        return _translate("Notices", "Keine, eine oder beide Bewegungen mit ♥ markieren, dann „Absenden“.")
    if p == Phase.UPDATING:
        return _translate("Notices", "Der Roboter lernt aus Ihrer Rückmeldung …")
    if p == Phase.DEMONSTRATING:
        return _translate("Notices", "Führen Sie den Arm mit der Hand. Danach „Demonstration beenden“ drücken.")
    if p == Phase.PAUSED:
        return _translate("Notices", "Pause. Bitte warten.")
    return _translate("Notices", "Die Sitzung ist zu Ende.")      # the end page says the rest


def speed_sentence(note: str) -> str:
    """The speed note as one short sentence for the participant ('' for no note)."""
    if not note:
        return ""
    parts = parse_speed_note(note)
    if parts is not None and parts and all(p.kind == "limited" for p in parts):
        return _translate("Notices", "Der Roboter fährt langsamer als gewünscht: schneller geht es bei diesen "
                                     "Bewegungen nicht.")
    return _translate("Notices", "Der Roboter fährt an manchen Stellen langsamer als gewünscht.")


def speed_note_in_force(st: Optional[SessionState]) -> str:
    """The state's speed note while the pair it applies to is shown or judged, else ''."""
    if st is None or st.pair_id < 0 or st.phase not in (Phase.EXECUTING_1, Phase.EXECUTING_2,
                                                         Phase.AWAITING_FEEDBACK):
        return ""
    return st.speed_note


def marks_wait_text() -> str:
    """What the participant reads while Absenden waits for the experimenter's marks."""
    return _translate("Notices", "Einen Moment bitte: die Versuchsleitung trägt noch ein, ob der Ball eingelocht "
                                 "wurde. Danach können Sie absenden.")


def info_text(st: Optional[SessionState], last_code: str) -> str:
    """The blue notice for ``st`` after a reply with code ``last_code`` ('' for none)."""
    if st is None:
        return ""
    if st.phase == Phase.PAUSED:
        if st.waiting_for_arm:
            return _translate("Notices", "Der Roboter wird gerade geprüft. Es geht gleich weiter.")
        return _translate("Notices", "Kurze Pause: die Versuchsleitung macht gleich weiter.")
    if st.phase == Phase.AWAITING_FEEDBACK and st.marks_missing:
        return marks_wait_text()
    if last_code in NOT_USED:
        return _translate("Notices", "Ihre Vorführung wurde nicht übernommen. Sie können es noch einmal versuchen "
                                     "oder die beiden Bewegungen bewerten.")
    return ""


def longest_notices(refusal: str) -> Tuple[str, str, str]:
    """(refusal, speed sentence, info) with the longest texts, for fitting the window's worst case."""
    return (refusal, speed_sentence("speed 2.00 limited to 1.50: joint 4 velocity limit"), marks_wait_text())

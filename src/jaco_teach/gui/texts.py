"""The session's messages in the window's language: catalogue codes (``study.messages``) to sentences.

German is the source language of the GUI, so every sentence here is German and goes through Qt's
translator like any other string of the windows (context "Messages" in the .ts). A reply or a
``last_error`` arrives as the session's English text; :func:`say` reads its code and parameters
(``study.messages.parse_nested``) and builds the sentence with the parameters translated too (control
and phase names, verdicts) and numbers in the language's format (0,184). A text the catalogue does not
know is never shown raw in a window: the sentence says "(no reason given)"-like words and the English
original is returned apart as ``detail`` (the windows put it in a tooltip and in the ROS log).
"""
from __future__ import annotations

import re
from typing import Any, Dict, Optional, Tuple

from PyQt5.QtCore import QCoreApplication, QLocale

from jaco_teach.study.messages import parse_nested

_translate = QCoreApplication.translate


def number(value: Any, decimals: int = 2) -> str:
    """``value`` in the current language's number format ("0,18" in German); text that is no number
    is returned as it is."""
    try:
        return QLocale().toString(float(value), "f", decimals)
    except (TypeError, ValueError):
        return str(value)


def _decimals(raw: str) -> int:
    m = re.fullmatch(r"-?[0-9]+(?:\.([0-9]+))?", str(raw).strip())
    return len(m.group(1)) if m and m.group(1) else 0


def _num(raw: Any) -> str:
    """A number from the English message, in the window's format with the digits it had."""
    s = str(raw).strip()
    if re.fullmatch(r"-?[0-9]+(?:\.[0-9]+)?", s):
        return number(float(s), _decimals(s))
    return s


def control_name(name: str) -> str:
    """A control's wire name as the windows call it."""
    names = {
        "feedback": _translate("Messages", "Absenden"),
        "guidance": _translate("Messages", "Führung"),
        "correction": _translate("Messages", "Korrektur"),
        "save_fallback": _translate("Messages", "Als Fallback speichern"),
        "replay": _translate("Messages", "Wiederholen"),
        "exploration": _translate("Messages", "Erkundung"),
        "speed": _translate("Messages", "Geschwindigkeit"),
        "start_demonstration": _translate("Messages", "Demonstration starten"),
        "stop_demonstration": _translate("Messages", "Demonstration beenden"),
        "load_fallback": _translate("Messages", "Fallback laden"),
        "mark_hit": _translate("Messages", "Treffer markieren"),
        "start_session": _translate("Messages", "Start"),
        "pause_session": _translate("Messages", "Pause"),
        "stop_session": _translate("Messages", "Sitzung beenden"),
        "emergency_stop": _translate("Messages", "NOT-HALT"),
        "record_control": _translate("Messages", "Klick protokollieren"),
        "submit_feedback": _translate("Messages", "Absenden"),
    }
    return names.get(name, name)


def phase_name(phase: str) -> str:
    """A phase's wire name in words."""
    names = {
        "idle": _translate("Messages", "nicht gestartet"),
        "proposing": _translate("Messages", "neues Paar wird erzeugt"),
        "executing_1": _translate("Messages", "Bewegung 1 läuft"),
        "executing_2": _translate("Messages", "Bewegung 2 läuft"),
        "awaiting_feedback": _translate("Messages", "wartet auf Rückmeldung"),
        "updating": _translate("Messages", "Lernschritt"),
        "demonstrating": _translate("Messages", "Demonstration läuft"),
        "paused": _translate("Messages", "pausiert"),
        "finished": _translate("Messages", "beendet"),
    }
    return names.get(phase, phase)


def verdict(word: str) -> str:
    """hit | miss | unmarked in words."""
    return {"hit": _translate("Messages", "Treffer"), "miss": _translate("Messages", "daneben"),
            "unmarked": _translate("Messages", "nicht markiert")}.get(word, word)


def _movements(raw: str) -> str:
    parts = [p.strip() for p in str(raw).split(" and ")]
    return _translate("Messages", " und ").join(parts)


def _templates() -> Dict[str, str]:
    return {
        "not_in_phase": _translate("Messages", "„{control}“ ist jetzt nicht möglich (Phase: {phase})"),
        "group1_only": _translate("Messages", "„{control}“ gibt es in Gruppe 1 nicht (nur Präferenz)"),
        "no_fallback_saved": _translate("Messages", "Es ist noch keine Fallback-Bewegung gespeichert"),
        "arm_not_back": _translate("Messages", "Der Arm hat sich noch nicht zurückgemeldet ({reason}); Fortsetzen ist "
                                      "möglich, sobald er es tut, spätestens nach {seconds} s"),
        "marks_pending": _translate("Messages", "Wartet auf die Treffer-Markierung der Versuchsleitung "
                                       "(Durchgang {trial}, Bewegung {movements})"),
        "session_started": _translate("Messages", "Sitzung gestartet"),
        "session_resumed": _translate("Messages", "Sitzung fortgesetzt"),
        "session_paused": _translate("Messages", "Sitzung pausiert"),
        "session_stopped": _translate("Messages", "Sitzung beendet"),
        "arm_stopped": _translate("Messages", "Arm angehalten"),
        "estop_paused": _translate("Messages", "Arm angehalten, Sitzung pausiert"),
        "resumed_from_journal": _translate("Messages", "Aus dem Journal wiederhergestellt bei Durchgang {trial}; zum "
                                              "Weitermachen „Start“ drücken"),
        "arm_back": _translate("Messages", "Der Arm ist wieder bereit; „Start“ zeigt die Bewegung noch einmal"),
        "arm_not_back_timeout": _translate("Messages", "Der Arm hat sich nicht innerhalb von {seconds} s "
                                                       "zurückgemeldet "
                                              "({reason}); bitte prüfen, dann „Start“ drücken"),
        "movement_not_completed": _translate("Messages", "Bewegung {movement} wurde nicht zu Ende ausgeführt "
                                                         "({reason})"),
        "internal_error": _translate("Messages", "Interner Fehler ({reason})"),
        "no_safe_pair": _translate("Messages", "Es ließ sich kein sicheres Bewegungspaar erzeugen ({reason})"),
        "journal_write": _translate("Messages", "Das Journal konnte nicht geschrieben werden ({reason})"),
        "journal_refused": _translate("Messages", "Nicht gespeichert, nichts geändert: das Journal ließ sich nicht "
                                                  "schreiben ({reason}). Bitte Speicherplatz freigeben und erneut "
                                                  "versuchen."),
        "feedback_accepted": _translate("Messages", "Rückmeldung angenommen"),
        "feedback_accepted_finished": _translate("Messages", "Rückmeldung angenommen; Sitzung beendet"),
        "feedback_refused": _translate("Messages", "Rückmeldung abgelehnt ({reason})"),
        "replaying": _translate("Messages", "Bewegung {movement} wird wiederholt"),
        "exploration_set": _translate("Messages", "Erkundung auf Stufe {level}"),
        "exploration_refused": _translate("Messages", "Erkundung abgelehnt ({reason})"),
        "speed_set": _translate("Messages", "Geschwindigkeit {speed} ×"),
        "speed_set_slowed": _translate("Messages", "Geschwindigkeit {speed} × gewünscht, "
                                                   "tatsächlich {effective} ×"),
        "speed_refused": _translate("Messages", "Geschwindigkeit abgelehnt ({reason})"),
        "demonstration_started": _translate("Messages", "Demonstration läuft: Arm führen, dann „Demonstration "
                                                        "beenden“"),
        "demonstration_refused_arm": _translate("Messages", "Der Arm hat die Demonstration abgelehnt ({reason})"),
        "demonstration_lost": _translate("Messages", "Die Demonstration ging verloren ({reason})"),
        "demonstration_not_used": _translate("Messages", "Demonstration beendet, aber nicht übernommen ({reason})"),
        "demonstration_taken": _translate("Messages", "Demonstration von {seconds} s übernommen; neue Bewegungen "
                                                      "folgen"),
        "fallback_refused": _translate("Messages", "Fallback abgelehnt ({reason})"),
        "fallback_loaded": _translate("Messages", "Fallback geladen; neue Bewegungen folgen"),
        "stale_pair": _translate("Messages", "„{command}“ galt einem früheren Bewegungspaar; jetzt wird Durchgang "
                                             "{trial} gezeigt"),
        "recorded": _translate("Messages", "protokolliert"),
        "no_click_in_phase": _translate("Messages", "In der Phase „{phase}“ wird kein Klick protokolliert"),
        "marked": _translate("Messages", "Durchgang {trial}, Bewegung {movement}: {verdict} markiert"),
        "corrected": _translate("Messages", "Durchgang {trial}, Bewegung {movement}: korrigiert auf {verdict} "
                                   "(vorher {previous})"),
        "mark_not_run": _translate("Messages", "Bewegung {movement} von Durchgang {trial} ist noch nicht gelaufen"),
        "mark_running": _translate("Messages", "Bewegung {movement} von Durchgang {trial} läuft noch"),
        "mark_no_trial": _translate("Messages", "Durchgang {trial} hat noch nicht begonnen (die Sitzung ist bei "
                                       "Durchgang {current})"),
        "mark_bad_trial": _translate("Messages", "Der Durchgang muss eine ganze Zahl von 1 bis {n} sein"),
        "mark_bad_hit": _translate("Messages", "Treffer muss ja oder nein sein"),
        "mark_unchanged": _translate("Messages", "Durchgang {trial}, Bewegung {movement} ist schon als {verdict} "
                                                 "markiert"),
        "bad_movement": _translate("Messages", "Die Bewegung muss 1 oder 2 sein"),
        "speed_out_of_range": _translate("Messages", "Geschwindigkeit {speed} liegt außerhalb von {lo} bis {hi}"),
        "guidance_contradicts": _translate("Messages", "Führung bei Bewegung {movement} passt nicht zur Auswahl der "
                                                       "Herzen"),
        "correction_contradicts": _translate("Messages", "Korrektur bei Bewegung {movement} passt nicht zur "
                                                         "Auswahl der "
                                                "Herzen"),
        "fallback_contradicts": _translate("Messages", "Fallback bei Bewegung {movement} braucht ein Herz"),
        "fallback_none": _translate("Messages", "Es ist noch kein Fallback gespeichert"),
        "recording_too_short": _translate("Messages", "Die Aufzeichnung ist zu kurz ({got} von mindestens {need} "
                                             "Messpunkten)"),
        "recording_not_finite": _translate("Messages", "Die Aufzeichnung enthält ungültige Werte"),
        "recording_not_increasing": _translate("Messages", "Die Zeitstempel der Aufzeichnung sind nicht aufsteigend"),
        "demonstration_unsafe": _translate("Messages", "Die vorgeführte Bewegung ist nicht sicher nachzufahren"),
        "no_recording": _translate("Messages", "Dieser Arm kann keine Demonstration aufzeichnen"),
        "no_demonstration": _translate("Messages", "Es läuft keine Demonstration"),
        "node_unreachable": _translate("Messages", "Der Lehrknoten ist nicht erreichbar ({service})"),
        "call_failed": _translate("Messages", "Der Aufruf {service} ist fehlgeschlagen"),
    }


_NUMERIC = ("seconds", "speed", "effective", "lo", "hi", "level", "trial", "current", "movement", "n", "need",
            "got", "asked")


def _render(code: str, params: Dict[str, Any], details: list) -> Optional[str]:
    tpl = _templates().get(code)
    if tpl is None:
        return None
    vals: Dict[str, str] = {}
    for key, raw in params.items():
        if key == "reason":
            if isinstance(raw, tuple):
                inner = _render(raw[0], raw[1], details)
                vals[key] = inner if inner is not None else _translate("Messages", "Einzelheiten im Protokoll")
            else:
                details.append(str(raw))
                vals[key] = _translate("Messages", "Einzelheiten im Protokoll")
        elif key == "detail":
            details.append(str(raw))
            vals[key] = ""
        elif key in ("control", "command"):
            vals[key] = control_name(str(raw))
        elif key == "phase":
            vals[key] = phase_name(str(raw))
        elif key in ("verdict", "previous"):
            vals[key] = verdict(str(raw))
        elif key == "movements":
            vals[key] = _movements(str(raw))
        elif key == "event":
            vals[key] = str(raw)
        elif key in _NUMERIC:
            vals[key] = _num(raw)
        else:
            vals[key] = str(raw)
    try:
        return tpl.format(**vals)
    except (KeyError, IndexError, ValueError):
        return None


def say(message: str) -> Tuple[str, str]:
    """(sentence in the current language, English technical detail or '') for a session message.

    A message the catalogue does not know gives a general sentence and the whole text as detail.
    """
    if not message:
        return "", ""
    details: list = []
    got = parse_nested(message)
    text = _render(got[0], got[1], details) if got is not None else None
    if text is None:
        return _translate("Messages", "Meldung des Lehrsystems (Einzelheiten im Protokoll)"), message
    return text, "; ".join(d for d in details if d)


def code_of(message: str) -> str:
    """The catalogue code of ``message`` ('' when it is not from the catalogue)."""
    got = parse_nested(message) if message else None
    return got[0] if got is not None else ""

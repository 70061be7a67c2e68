"""Readable labels for the report's tables and figures, in English and German.

The German terms are the participant GUI's (Führung, Korrektur, Erkundung, ...), so a figure in a
German thesis uses the words the participants saw. Raw names (``fallback_save``) never reach a
reader: :func:`modality` maps every name the analysis uses.
"""
from __future__ import annotations

from typing import Dict

__all__ = ["LANGUAGES", "modality", "text", "group"]

LANGUAGES = ("en", "de")

_MODALITY: Dict[str, Dict[str, str]] = {
    "en": {"guidance": "guidance", "correction": "correction", "demonstration": "demonstration",
           "exploration": "exploration", "speed": "speed", "fallback": "fallback",
           "fallback_save": "fallback (save)", "fallback_load": "fallback (load)",
           "speed factor": "speed factor", "exploration level": "exploration level"},
    "de": {"guidance": "Führung", "correction": "Korrektur", "demonstration": "Demonstration",
           "exploration": "Erkundung", "speed": "Geschwindigkeit", "fallback": "Fallback",
           "fallback_save": "Fallback speichern", "fallback_load": "Fallback laden",
           "speed factor": "Geschwindigkeitsfaktor", "exploration level": "Erkundungsstufe"},
}

_TEXT: Dict[str, Dict[str, str]] = {
    "en": {
        "group": "Group {g}", "group_n": "Group {g} (n = {n})", "trial": "trial", "movement": "movement",
        "hits_title": "Participants hitting in each trial", "hits_y": "participants hitting (%)",
        "progress_title": "Learning progress: ball-to-hole distance (median and IQR)",
        "progress_y": "best distance of the trial's two movements (m)",
        "progress_none": "no ball-to-hole distances recorded",
        "ranking_title": "Ranking of the meta-modalities", "ranking_y": "share of rankings (%)",
        "rank_k": "rank {k}", "reasons_title": "Reasons for the rankings, by category",
        "reasons_x": "reasons given", "usage_title": "Modality usage (Group 2, n = {n})",
        "usage_participants": "participants who used it (%)", "usage_share": "share of all uses (%)",
        "sus_title": "SUS per meta-modality (dots: participants, diamond: mean)", "sus_y": "SUS score",
        "decision_title": "Decision time per participant (median over trials)",
        "decision_y": "decision time (s)", "length_title": "Session length", "length_y": "session length (min)",
        "n_suffix": "{label}\n(n = {n})", "uses_suffix": "{label}\n(uses: {n})", "none_recorded": "not recorded",
    },
    "de": {
        "group": "Gruppe {g}", "group_n": "Gruppe {g} (n = {n})", "trial": "Durchgang", "movement": "Bewegung",
        "hits_title": "Teilnehmende mit Treffer je Durchgang", "hits_y": "Teilnehmende mit Treffer (%)",
        "progress_title": "Lernfortschritt: Abstand Ball-Loch (Median und IQR)",
        "progress_y": "bester Abstand der zwei Bewegungen (m)",
        "progress_none": "keine Abstände Ball-Loch aufgezeichnet",
        "ranking_title": "Rangfolge der Meta-Modalitäten", "ranking_y": "Anteil der Rangplätze (%)",
        "rank_k": "Rang {k}", "reasons_title": "Begründungen der Rangfolge nach Kategorie",
        "reasons_x": "genannte Begründungen", "usage_title": "Nutzung der Modalitäten (Gruppe 2, n = {n})",
        "usage_participants": "Teilnehmende, die sie nutzten (%)", "usage_share": "Anteil an allen Nutzungen (%)",
        "sus_title": "SUS je Meta-Modalität (Punkte: Teilnehmende, Raute: Mittelwert)", "sus_y": "SUS-Wert",
        "decision_title": "Entscheidungszeit je Teilnehmende:r (Median über die Durchgänge)",
        "decision_y": "Entscheidungszeit (s)", "length_title": "Sitzungsdauer", "length_y": "Sitzungsdauer (min)",
        "n_suffix": "{label}\n(n = {n})", "uses_suffix": "{label}\n(Nutzungen: {n})",
        "none_recorded": "nicht aufgezeichnet",
    },
}


def _lang(lang: str) -> str:
    if lang not in LANGUAGES:
        raise ValueError(f"unknown language {lang!r}; expected one of {list(LANGUAGES)}")
    return lang


def modality(name: str, lang: str = "en") -> str:
    """Readable label of a modality or per-trial variable name (unknown names: underscores to spaces)."""
    return _MODALITY[_lang(lang)].get(name, name.replace("_", " "))


def text(key: str, lang: str = "en", **fmt: object) -> str:
    """The label ``key`` in ``lang``, formatted with ``fmt``."""
    return _TEXT[_lang(lang)][key].format(**fmt)


def group(g: int, lang: str = "en", n: int | None = None) -> str:
    """'Group 1' / 'Gruppe 1', with '(n = k)' when ``n`` is given."""
    return text("group" if n is None else "group_n", lang, g=g, n=n)

"""One movement's panel in the participant window: "Bewegung 1" or "Bewegung 2".

Group 1 sees a replay button and a heart; Group 2 also the marks guidance, correction and "save as
fallback". The marks are kept consistent with the heart, because the learner refuses a mark that
contradicts the preference: guidance and "save as fallback" (which counts as guidance) need the
heart, correction needs it off. Unhearting therefore clears guidance and fallback, hearting clears
correction; each such change is a toggle like any other and is journaled as one.
"""
from __future__ import annotations

from PyQt5.QtCore import QEvent, Qt, pyqtSignal
from PyQt5.QtWidgets import QCheckBox, QFrame, QLabel, QPushButton, QVBoxLayout, QWidget

from . import keys
from .style import HEART_EMPTY, HEART_FULL, PLAY

MARKS = ("guidance", "correction", "save_fallback")
"""The per-movement marks of Group 2, by their wire names (Feedback fields)."""


class MovementPanel(QFrame):
    """Panel of movement ``movement`` (1 or 2); ``meta`` adds Group 2's marks.

    Signals: ``replay_requested(movement)``, ``heart_toggled(movement, on)``,
    ``mark_toggled(movement, mark, on)`` with ``mark`` in :data:`MARKS`.
    """

    replay_requested = pyqtSignal(int)
    heart_toggled = pyqtSignal(int, bool)
    mark_toggled = pyqtSignal(int, str, bool)

    def __init__(self, movement: int, meta: bool, parent: QWidget | None = None):
        super().__init__(parent)
        self.movement = movement
        self.meta = meta
        self.setObjectName("movement")
        self.setProperty("playing", False)
        lay = QVBoxLayout(self)
        lay.setContentsMargins(20, 12, 20, 12)
        lay.setSpacing(10)

        self.title = QLabel(self)
        self.title.setObjectName("heading")
        self.title.setAlignment(Qt.AlignCenter)
        self.playing_label = QLabel(self)
        self.playing_label.setObjectName("playing")
        self.playing_label.setAlignment(Qt.AlignCenter)
        self.replay = QPushButton(self)
        self.replay.setObjectName(f"replay{movement}")
        keys.bind(self.replay, f"Ctrl+{movement}")
        self.heart = QPushButton(self)
        self.heart.setObjectName("heart")
        self.heart.setCheckable(True)
        keys.bind(self.heart, str(movement))
        for w in (self.title, self.playing_label, self.replay, self.heart):
            lay.addWidget(w)

        self.marks: dict[str, QCheckBox] = {}
        self.hint: QLabel | None = None
        if meta:
            for name in MARKS:
                cb = QCheckBox(self)
                cb.setObjectName(f"{name}{movement}")
                self.marks[name] = cb
                lay.addWidget(cb)
                cb.toggled.connect(lambda on, n=name: self._mark(n, on))
            # Why a box is grey, on screen (a touch screen has no tooltips).
            self.hint = QLabel(self)
            self.hint.setObjectName("hint")
            self.hint.setWordWrap(True)
            lay.addWidget(self.hint)
        lay.addStretch(1)

        self.replay.clicked.connect(lambda: self.replay_requested.emit(self.movement))
        self.heart.toggled.connect(self._heart)
        self._allowed = {"feedback": False, "replay": False, **{m: False for m in MARKS}}
        self.retranslate()
        self.apply_allowed(self._allowed)

    # -- state --------------------------------------------------------------------------------
    @property
    def hearted(self) -> bool:
        """True when the participant prefers this movement."""
        return self.heart.isChecked()

    def mark(self, name: str) -> bool:
        """Whether mark ``name`` (in MARKS) is set; always False in Group 1."""
        cb = self.marks.get(name)
        return bool(cb is not None and cb.isChecked())

    def reset(self) -> None:
        """Clear heart and marks for a new pair (no signals: nothing was clicked)."""
        for w in (self.heart, *self.marks.values()):
            w.blockSignals(True)
            w.setChecked(False)
            w.blockSignals(False)
        self._update_heart_text()
        self.apply_allowed(self._allowed)

    def set_playing(self, playing: bool) -> None:
        """Frame the panel and say so while the arm shows this movement."""
        if bool(self.property("playing")) != playing:
            self.setProperty("playing", playing)
            self.style().unpolish(self)
            self.style().polish(self)
        self.playing_label.setText(self.tr("{play} wird gezeigt").format(play=PLAY) if playing else "")

    def apply_allowed(self, allowed: dict[str, bool]) -> None:
        """Enable controls from ``allowed`` (keys feedback, replay and the MARKS) and the heart."""
        self._allowed = dict(allowed)
        self.replay.setEnabled(allowed.get("replay", False))
        self.heart.setEnabled(allowed.get("feedback", False))
        fb = allowed.get("feedback", False)
        for name, cb in self.marks.items():
            needs_heart = name != "correction"
            ok = fb and allowed.get(name, False) and (self.hearted == needs_heart)
            cb.setEnabled(ok)

    # -- internals ----------------------------------------------------------------------------
    def _heart(self, on: bool) -> None:
        self._update_heart_text()
        self.heart_toggled.emit(self.movement, on)
        # Keep marks consistent with the preference (see module docstring).
        for name, cb in self.marks.items():
            if cb.isChecked() and (name == "correction") == on:
                cb.setChecked(False)
        self.apply_allowed(self._allowed)

    def _mark(self, name: str, on: bool) -> None:
        self.mark_toggled.emit(self.movement, name, on)

    def _update_heart_text(self) -> None:
        if self.heart.isChecked():
            self.heart.setText(self.tr("{heart} Gefällt mir").format(heart=HEART_FULL))
        else:
            self.heart.setText(self.tr("{heart} Gefällt mir").format(heart=HEART_EMPTY))

    def retranslate(self) -> None:
        """Set every text in the current language."""
        n = self.movement
        self.title.setText(self.tr("Bewegung {n}").format(n=n))
        self.replay.setText(self.tr("{play} Wiederholen").format(play=PLAY))
        self.replay.setToolTip(self.tr("Bewegung {n} noch einmal zeigen (Strg+{n})").format(n=n))
        self.heart.setToolTip(self.tr("Bewegung {n} gefällt mir (Taste {n})").format(n=n))
        self.heart.setAccessibleName(self.tr("Bewegung {n} gefällt mir").format(n=n))
        self._update_heart_text()
        texts = {
            "guidance": (self.tr("Führung: so weitermachen"),
                         self.tr("Diese Bewegung soll stark bevorzugt werden (nur mit ♥)")),
            "correction": (self.tr("Korrektur: so nicht"),
                           self.tr("Diese Bewegung soll stark vermieden werden (nur ohne ♥)")),
            "save_fallback": (self.tr("Als Fallback speichern"),
                              self.tr("Diese Bewegung merken, um später zu ihr zurückzukehren (nur mit ♥)")),
        }
        for name, cb in self.marks.items():
            cb.setText(texts[name][0])
            cb.setToolTip(texts[name][1])
        if self.hint is not None:
            self.hint.setText(self.tr("Führung und Fallback erst nach ♥, Korrektur nur ohne ♥."))
        self.set_playing(bool(self.property("playing")))

    def changeEvent(self, event: QEvent) -> None:  # noqa: N802 (Qt naming)
        if event.type() == QEvent.LanguageChange:
            self.retranslate()
        super().changeEvent(event)

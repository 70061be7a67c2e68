"""The participant window's pages around the trials: the instructions before the session starts and
the end screen.

The instructions say, in the participant's language, what every control of their group means (the
hearts, that none, one or both may be liked, the marks and the sliders of Group 2), because the
windows' tooltips do not exist on a touch screen. The end screen fills the window, so nobody mistakes
a greyed-out trial screen for a pause.
"""
from __future__ import annotations

from PyQt5.QtCore import QEvent, Qt
from PyQt5.QtWidgets import QFrame, QLabel, QVBoxLayout, QWidget

from .style import HEART_FULL


class InstructionPage(QFrame):
    """What the participant of ``meta`` (Group 2) or Group 1 sees before the first trial."""

    def __init__(self, meta: bool, parent: QWidget | None = None):
        super().__init__(parent)
        self.meta = meta
        self.n_trials = 40
        self.setObjectName("page")
        lay = QVBoxLayout(self)
        lay.setContentsMargins(24, 12, 24, 12)
        self.title = QLabel(self)
        self.title.setObjectName("heading")
        self.body = QLabel(self)
        self.body.setObjectName("instructions")
        self.body.setWordWrap(True)
        self.body.setTextFormat(Qt.RichText)
        self.body.setAlignment(Qt.AlignLeft | Qt.AlignTop)
        lay.addWidget(self.title)
        lay.addWidget(self.body, 1)
        self.retranslate()

    def set_trials(self, n: int) -> None:
        """The number of trials the session has (said in the text)."""
        if n != self.n_trials:
            self.n_trials = n
            self.retranslate()

    def retranslate(self) -> None:
        """Set every text in the current language."""
        self.title.setText(self.tr("So geht es"))
        items = [
            self.tr("Der Roboter zeigt Ihnen in jedem Durchgang zwei Schläge: Bewegung 1 und Bewegung 2."),
            self.tr("Mit {heart} „Gefällt mir“ sagen Sie, welche Bewegung Ihnen gefällt: keine, eine oder "
                    "beide. Alles ist erlaubt.").format(heart=HEART_FULL),
            self.tr("„Wiederholen“ zeigt eine Bewegung noch einmal."),
        ]
        if self.meta:
            items += [
                self.tr("„Führung: so weitermachen“ heißt: diese Bewegung stark bevorzugen (nur mit {heart})."
                        ).format(heart=HEART_FULL),
                self.tr("„Korrektur: so nicht“ heißt: diese Bewegung stark vermeiden (nur ohne {heart})."
                        ).format(heart=HEART_FULL),
                self.tr("„Als Fallback speichern“ merkt sich eine Bewegung; „Fallback laden“ kehrt später zu "
                        "ihr zurück."),
                self.tr("Der Regler „Erkundung“ bestimmt, wie verschieden die nächsten Bewegungen sind; "
                        "„Geschwindigkeit“, wie schnell der Arm sie ausführt."),
                self.tr("Mit „Demonstration starten“ führen Sie den Arm selbst und machen die Bewegung vor."),
            ]
        items.append(self.tr("„Absenden“ schickt Ihre Auswahl. Dann lernt der Roboter daraus und zeigt zwei "
                             "neue Bewegungen. Es gibt {n} Durchgänge.").format(n=self.n_trials))
        items.append(self.tr("Die Versuchsleitung startet gleich."))
        self.body.setText("<ul>" + "".join(f"<li>{t}</li>" for t in items) + "</ul>")

    def changeEvent(self, event: QEvent) -> None:  # noqa: N802
        if event.type() == QEvent.LanguageChange:
            self.retranslate()
        super().changeEvent(event)


class EndPage(QFrame):
    """The end screen: thanks, and what to do now."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self.setObjectName("page")
        lay = QVBoxLayout(self)
        lay.addStretch(1)
        self.title = QLabel(self)
        self.title.setObjectName("endtitle")
        self.title.setAlignment(Qt.AlignCenter)
        self.title.setWordWrap(True)
        self.body = QLabel(self)
        self.body.setAlignment(Qt.AlignCenter)
        self.body.setWordWrap(True)
        lay.addWidget(self.title)
        lay.addWidget(self.body)
        lay.addStretch(1)
        self.retranslate()

    def retranslate(self) -> None:
        """Set every text in the current language."""
        self.title.setText(self.tr("Geschafft! Vielen Dank für Ihre Teilnahme."))
        self.body.setText(self.tr("Der Versuch ist zu Ende. Bitte wenden Sie sich an die Versuchsleitung."))

    def changeEvent(self, event: QEvent) -> None:  # noqa: N802
        if event.type() == QEvent.LanguageChange:
            self.retranslate()
        super().changeEvent(event)

"""The experimenter's start dialog (in the manner of PsychoPy's): who, which group, which language,
which screens, before anything is launched.

The participant id is checked as it is typed (the pseudonym rule of ``study.participant_id``); an id
with a journal is looked up (``study.start_check``): an unfinished session of the same group is
offered for resuming (the experimenter must tick it), a finished one, another group's or an
unreadable journal is refused with the reason. OK stays disabled until the entries are valid.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from PyQt5.QtCore import QEvent
from PyQt5.QtWidgets import (QApplication, QCheckBox, QComboBox, QDialog, QDialogButtonBox, QFormLayout,
                             QLabel, QLineEdit, QVBoxLayout, QWidget)

from jaco_teach.study.participant_id import MAX_LENGTH
from jaco_teach.study.start_check import StartCheck, check_start, journal_group

from .settings import GuiSettings, load_settings
from .style import stylesheet


@dataclass(frozen=True)
class StartChoice:
    """What the experimenter chose: ``participant`` id, ``group`` 1|2, ``lang`` de|en (the
    participant's), ``participant_screen`` / ``experimenter_screen`` (screen numbers), ``fullscreen``
    (the participant window as a kiosk), ``resume`` (continue the existing journal), ``sim`` (fake arm
    with the minigolf judge instead of the real arm)."""

    participant: str
    group: int
    lang: str
    participant_screen: int
    experimenter_screen: int
    fullscreen: bool
    resume: bool
    sim: bool


class StartDialog(QDialog):
    """The dialog; ``journal_dir`` is where the teach node keeps the journals."""

    def __init__(self, journal_dir: Path | str, settings: Optional[GuiSettings] = None,
                 sim: bool = False, parent: QWidget | None = None):
        super().__init__(parent)
        self.journal_dir = Path(journal_dir)
        self.setObjectName("startdialog")
        self.setStyleSheet(stylesheet(settings or load_settings(), 0.8))
        self.check: Optional[StartCheck] = None
        lay = QVBoxLayout(self)
        self.title = QLabel(self)
        self.title.setObjectName("heading")
        lay.addWidget(self.title)
        form = QFormLayout()
        self.pid = QLineEdit(self)
        self.pid.setObjectName("participant")
        self.pid.setMaxLength(MAX_LENGTH + 1)      # one more, so that too long is said, not cut
        self.group = QComboBox(self)
        self.lang = QComboBox(self)
        self.arm = QComboBox(self)
        self.participant_screen = QComboBox(self)
        self.experimenter_screen = QComboBox(self)
        self.fullscreen = QCheckBox(self)
        self.resume = QCheckBox(self)
        self.labels = [QLabel(self) for _ in range(6)]
        for label, field in zip(self.labels, (self.pid, self.group, self.lang, self.arm, self.participant_screen,
                                              self.experimenter_screen)):
            form.addRow(label, field)
        lay.addLayout(form)
        lay.addWidget(self.fullscreen)
        self.status = QLabel(self)
        self.status.setObjectName("error")
        self.status.setWordWrap(True)
        self.info = QLabel(self)
        self.info.setObjectName("info")
        self.info.setWordWrap(True)
        lay.addWidget(self.info)
        lay.addWidget(self.resume)
        lay.addWidget(self.status)
        self.buttons = QDialogButtonBox(QDialogButtonBox.Ok | QDialogButtonBox.Cancel, self)
        lay.addWidget(self.buttons)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        self._sim = sim
        self.retranslate()
        n = len(QApplication.screens())
        self.participant_screen.setCurrentIndex(0)
        self.experimenter_screen.setCurrentIndex(1 if n > 1 else 0)
        self.fullscreen.setChecked(n > 1)
        for sig in (self.pid.textChanged, self.group.currentIndexChanged, self.resume.toggled):
            sig.connect(self.validate)
        self.validate()

    # -- texts ----------------------------------------------------------------------------------
    def retranslate(self) -> None:
        """Set every text in the current language."""
        self.setWindowTitle(self.tr("Roboter-Minigolf: neue Sitzung"))
        self.title.setText(self.tr("Neue Sitzung"))
        for label, text in zip(self.labels, (self.tr("Teilnehmer-ID:"), self.tr("Gruppe:"),
                                             self.tr("Sprache der Teilnehmenden:"), self.tr("Arm:"),
                                             self.tr("Bildschirm Teilnehmende:"),
                                             self.tr("Bildschirm Versuchsleitung:"))):
            label.setText(text)
        self.pid.setPlaceholderText(self.tr("z. B. P07 (nur Buchstaben, Ziffern, - und _)"))
        keep = [c.currentIndex() for c in (self.group, self.lang, self.arm, self.participant_screen,
                                           self.experimenter_screen)]
        for combo, items in ((self.group, [self.tr("1: nur Präferenz"), self.tr("2: alle Meta-Modalitäten")]),
                             (self.lang, [self.tr("Deutsch"), self.tr("Englisch")]),
                             (self.arm, [self.tr("echter Arm (Treffer von Hand)"),
                                         self.tr("simuliert (Minigolf-Modell)")]),
                             (self.participant_screen, self._screen_names()),
                             (self.experimenter_screen, self._screen_names())):
            combo.blockSignals(True)
            combo.clear()
            combo.addItems(items)
            combo.blockSignals(False)
        for combo, k in zip((self.group, self.lang, self.arm, self.participant_screen, self.experimenter_screen),
                            keep):
            combo.setCurrentIndex(max(0, k))
        if keep[2] < 0:
            self.arm.setCurrentIndex(1 if self._sim else 0)
        self.fullscreen.setText(self.tr("Teilnehmer-Fenster im Vollbild (Kiosk)"))
        self.resume.setText(self.tr("Ja, diese Sitzung fortsetzen"))
        self.buttons.button(QDialogButtonBox.Ok).setText(self.tr("Starten"))
        self.buttons.button(QDialogButtonBox.Cancel).setText(self.tr("Abbrechen"))
        if hasattr(self, "_sim"):
            self.validate()

    def _screen_names(self) -> list:
        out = []
        for i, s in enumerate(QApplication.screens()):
            g = s.geometry()
            out.append(self.tr("{k}: {name} ({w}×{h})").format(k=i + 1, name=s.name() or "–", w=g.width(),
                                                                 h=g.height()))
        return out or [self.tr("1: Hauptbildschirm")]

    def changeEvent(self, event: QEvent) -> None:  # noqa: N802
        if event.type() == QEvent.LanguageChange:
            self.retranslate()
        super().changeEvent(event)

    # -- checking -------------------------------------------------------------------------------
    def validate(self) -> bool:
        """Check the entries now; enable OK only when they may start. Returns that."""
        pid = self.pid.text()
        group = self.group.currentIndex() + 1
        # An existing journal fixes the group: resuming must not mix conditions.
        known = journal_group(self.journal_dir, pid) if pid else None
        if known in (1, 2) and known != group:
            self.group.blockSignals(True)
            self.group.setCurrentIndex(known - 1)
            self.group.blockSignals(False)
            group = known
        self.check = check_start(self.journal_dir, pid, group) if pid else None
        c = self.check
        error, info, resume = "", "", False
        if c is None:
            error = self.tr("Bitte eine Teilnehmer-ID eingeben.")
        elif c.code == "bad_id":
            error = self.tr("Die ID darf nur Buchstaben (A–Z, ohne Umlaute), Ziffern, - und _ enthalten, muss mit "
                            "einem Buchstaben oder einer Ziffer beginnen und höchstens {n} Zeichen lang sein."
                            ).format(n=MAX_LENGTH)
        elif c.code == "finished":
            error = self.tr("{pid} hat die Sitzung schon abgeschlossen. Bitte eine neue ID vergeben.").format(pid=pid)
        elif c.code == "other_group":
            error = self.tr("{pid} gehört zu Gruppe {g}; die Gruppe lässt sich nicht wechseln.").format(
                pid=pid, g=c.params.get("group", "?"))
        elif c.code == "unreadable":
            error = self.tr("Das Journal von {pid} ist nicht lesbar. Bitte prüfen (Einzelheiten im Tooltip).").format(
                pid=pid)
        elif c.resume:
            resume = True
            info = self.tr("Für {pid} gibt es eine unterbrochene Sitzung (bis Durchgang {k}). Sie wird "
                           "fortgesetzt, wenn Sie das bestätigen.").format(pid=pid, k=c.trial)
            if not self.resume.isChecked():
                error = self.tr("Bitte bestätigen, dass die Sitzung fortgesetzt werden soll.")
        self.status.setText(error)
        self.status.setToolTip(c.params.get("reason", "") if c is not None else "")
        self.status.setVisible(bool(error))
        self.info.setText(info)
        self.info.setVisible(bool(info))
        self.resume.setVisible(resume)
        self.group.setEnabled(not resume)
        ok = not error and c is not None and c.ok
        self.buttons.button(QDialogButtonBox.Ok).setEnabled(ok)
        # a longer or shorter message: the dialog takes the height it needs (never squeezes the form)
        self.layout().activate()
        self.resize(self.width(), max(self.height(), self.layout().totalHeightForWidth(self.width())))
        return ok

    def accept(self) -> None:  # noqa: D102 (Qt)
        if self.validate():
            super().accept()

    def choice(self) -> StartChoice:
        """The entries (valid once the dialog was accepted)."""
        return StartChoice(participant=self.pid.text(), group=self.group.currentIndex() + 1,
                           lang=("de", "en")[self.lang.currentIndex()],
                           participant_screen=self.participant_screen.currentIndex(),
                           experimenter_screen=self.experimenter_screen.currentIndex(),
                           fullscreen=self.fullscreen.isChecked(),
                           resume=bool(self.check is not None and self.check.resume),
                           sim=self.arm.currentIndex() == 1)


def launch_args(choice: StartChoice) -> list:
    """``roslaunch jaco_teach study.launch`` arguments for ``choice``."""
    return [f"participant:={choice.participant}", f"group:={choice.group}", f"lang:={choice.lang}",
            f"sim:={'true' if choice.sim else 'false'}", f"participant_screen:={choice.participant_screen}",
            f"experimenter_screen:={choice.experimenter_screen}",
            f"fullscreen:={'true' if choice.fullscreen else 'false'}"]

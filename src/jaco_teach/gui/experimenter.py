"""The experimenter panel: who is taking part, start / pause / stop, hit marks, emergency stop.

Participant id, group and language are fixed when the study is launched (``study.launch`` args), so
the panel shows them rather than editing them. With the real arm the experimenter marks each
movement hit or missed; in simulation the minigolf judge does and the panel shows its verdict (a
mark by hand still overrides it). The emergency stop has its own worker thread, so it is sent at
once even while another call (a replay) is still waiting for its answer, and it is never disabled.
"""
from __future__ import annotations

import time
from typing import Any, Callable, Optional

from PyQt5.QtCore import QEvent, Qt, pyqtSignal
from PyQt5.QtWidgets import (QFormLayout, QGridLayout, QGroupBox, QHBoxLayout, QLabel, QMessageBox,
                             QPlainTextEdit, QProgressBar, QPushButton, QVBoxLayout, QWidget)

from jaco_teach.study.interface import Outcome, Phase, Reply, SessionState, TeachClient

from .calls import CallRunner
from .settings import GuiSettings, load_settings
from .state_bridge import StateBridge
from . import keys
from .style import stylesheet


class ExperimenterPanel(QWidget):
    """Control panel for the experimenter, talking to ``client``.

    ``confirm(question) -> bool`` asks before stopping the session (a QMessageBox by default; tests
    replace it). ``reply_shown(text, ok)`` is emitted for every answer shown in the log.
    """

    reply_shown = pyqtSignal(str, bool)

    def __init__(self, client: TeachClient, settings: Optional[GuiSettings] = None,
                 confirm: Optional[Callable[[str], bool]] = None, parent: QWidget | None = None):
        super().__init__(parent)
        self.client = client
        self.settings = settings or load_settings()
        self.confirm = confirm or self._ask
        self.setObjectName("experimenter")
        self.setStyleSheet(stylesheet(self.settings))
        self.runner = CallRunner(self)
        self.estop_runner = CallRunner(self)   # never queued behind another call
        self._state: Optional[SessionState] = None
        self._build()
        self.retranslate()
        self.bridge = StateBridge(client, self)
        self.bridge.state_changed.connect(self._apply_state)
        self.bridge.start()

    # -- layout ---------------------------------------------------------------------------------
    def _build(self) -> None:
        root = QVBoxLayout(self)
        root.setContentsMargins(20, 16, 20, 16)
        root.setSpacing(12)

        self.who_box = QGroupBox(self)
        form = QFormLayout(self.who_box)
        self.participant_label, self.participant_value = QLabel(self), QLabel(self)
        self.group_label, self.group_value = QLabel(self), QLabel(self)
        self.mode_label, self.mode_value = QLabel(self), QLabel(self)
        self.journal_label, self.journal_value = QLabel(self), QLabel(self)
        self.participant_value.setObjectName("heading")
        self.journal_value.setTextInteractionFlags(Qt.TextSelectableByMouse)
        self.journal_value.setWordWrap(True)
        for a, b in ((self.participant_label, self.participant_value), (self.group_label, self.group_value),
                     (self.mode_label, self.mode_value), (self.journal_label, self.journal_value)):
            form.addRow(a, b)
        root.addWidget(self.who_box)

        self.progress_box = QGroupBox(self)
        pl = QVBoxLayout(self.progress_box)
        self.phase_value = QLabel(self)
        self.phase_value.setObjectName("trial")
        self.progress = QProgressBar(self)
        self.progress.setObjectName("progress")
        self.hits_value = QLabel(self)
        for w in (self.phase_value, self.progress, self.hits_value):
            pl.addWidget(w)
        root.addWidget(self.progress_box)

        session = QHBoxLayout()
        self.start = QPushButton(self)
        self.start.setObjectName("start")
        keys.bind(self.start, "Ctrl+S")
        self.pause = QPushButton(self)
        self.pause.setObjectName("pause")
        keys.bind(self.pause, "Ctrl+P")
        self.stop = QPushButton(self)
        self.stop.setObjectName("stop")
        keys.bind(self.stop, "Ctrl+Q")
        for w in (self.start, self.pause, self.stop):
            session.addWidget(w)
        root.addLayout(session)

        self.marks_box = QGroupBox(self)
        grid = QGridLayout(self.marks_box)
        grid.setHorizontalSpacing(18)
        self.movement_labels: list[QLabel] = []
        self.outcome_labels: list[QLabel] = []
        self.hit_buttons: list[QPushButton] = []
        self.miss_buttons: list[QPushButton] = []
        for i in range(2):
            name, outcome = QLabel(self), QLabel(self)
            hit, miss = QPushButton(self), QPushButton(self)
            hit.setObjectName("hit")
            miss.setObjectName("miss")
            keys.bind(hit, f"Ctrl+{i + 1}")
            keys.bind(miss, f"Alt+{i + 1}")
            hit.clicked.connect(lambda _=False, m=i + 1: self._mark(m, True))
            miss.clicked.connect(lambda _=False, m=i + 1: self._mark(m, False))
            grid.addWidget(name, i, 0)
            grid.addWidget(outcome, i, 1)
            grid.addWidget(hit, i, 2)
            grid.addWidget(miss, i, 3)
            grid.setColumnStretch(1, 1)
            self.movement_labels.append(name)
            self.outcome_labels.append(outcome)
            self.hit_buttons.append(hit)
            self.miss_buttons.append(miss)
        root.addWidget(self.marks_box)

        self.error_label = QLabel(self)
        self.error_label.setObjectName("error")
        self.error_label.setWordWrap(True)
        self.error_label.setTextInteractionFlags(Qt.TextSelectableByMouse)
        root.addWidget(self.error_label)

        self.estop = QPushButton(self)
        self.estop.setObjectName("estop")
        keys.bind(self.estop, "Esc", immediate=True)   # no 100 ms click animation
        root.addWidget(self.estop)

        self.log = QPlainTextEdit(self)
        self.log.setReadOnly(True)
        self.log.setMaximumBlockCount(500)
        self.log.setMinimumHeight(120)
        root.addWidget(self.log, 1)

        self.start.clicked.connect(lambda: self._call("start_session", self.client.start_session))
        self.pause.clicked.connect(lambda: self._call("pause_session", self.client.pause_session))
        self.stop.clicked.connect(self._stop_clicked)
        self.estop.clicked.connect(self._estop_clicked)
        chain = [self.estop, self.start, self.pause, self.stop]
        for h, m in zip(self.hit_buttons, self.miss_buttons):
            chain += [h, m]
        for a, b in zip(chain, chain[1:]):
            QWidget.setTabOrder(a, b)
        self.focus_chain = chain

    # -- texts ----------------------------------------------------------------------------------
    def retranslate(self) -> None:
        """Set every text in the current language (also on QEvent.LanguageChange)."""
        self.setWindowTitle(self.tr("Versuchsleitung: Roboter-Minigolf"))
        self.who_box.setTitle(self.tr("Sitzung"))
        self.participant_label.setText(self.tr("Teilnehmer-ID:"))
        self.group_label.setText(self.tr("Gruppe:"))
        self.mode_label.setText(self.tr("Arm:"))
        self.journal_label.setText(self.tr("Journal:"))
        self.progress_box.setTitle(self.tr("Fortschritt"))
        self.pause.setText(self.tr("Pause"))
        self.pause.setToolTip(self.tr("Laufende Bewegung abbrechen und pausieren (Strg+P)"))
        self.stop.setText(self.tr("Sitzung beenden"))
        self.stop.setToolTip(self.tr("Sitzung vorzeitig beenden; das Journal bleibt erhalten (Strg+Q)"))
        self.marks_box.setTitle(self.tr("Treffer markieren (aktuelles Paar)"))
        for i in range(2):
            self.movement_labels[i].setText(self.tr("Bewegung {n}:").format(n=i + 1))
            self.hit_buttons[i].setText(self.tr("Treffer"))
            self.hit_buttons[i].setToolTip(self.tr("Bewegung {n} hat eingelocht (Strg+{n})").format(n=i + 1))
            self.miss_buttons[i].setText(self.tr("Daneben"))
            self.miss_buttons[i].setToolTip(self.tr("Bewegung {n} hat nicht eingelocht (Alt+{n})")
                                            .format(n=i + 1))
        self.estop.setText(self.tr("NOT-HALT (Esc)"))
        self.estop.setToolTip(self.tr("Arm sofort anhalten und Sitzung pausieren"))
        self._apply_state(self._state)

    def _phase_name(self, phase: Phase) -> str:
        names = {
            Phase.IDLE: self.tr("nicht gestartet"),
            Phase.PROPOSING: self.tr("neues Paar wird erzeugt"),
            Phase.EXECUTING_1: self.tr("Bewegung 1 läuft"),
            Phase.EXECUTING_2: self.tr("Bewegung 2 läuft"),
            Phase.AWAITING_FEEDBACK: self.tr("wartet auf Rückmeldung"),
            Phase.UPDATING: self.tr("Lernschritt"),
            Phase.DEMONSTRATING: self.tr("Demonstration läuft"),
            Phase.PAUSED: self.tr("pausiert"),
            Phase.FINISHED: self.tr("beendet"),
        }
        return names.get(phase, phase.value)

    def _outcome_text(self, o: Optional[Outcome]) -> str:
        if o is None:
            return self.tr("noch kein Ergebnis")
        verdict = self.tr("Treffer") if o.hit else self.tr("daneben")
        source = self.tr("Simulation") if o.source == "sim" else self.tr("von Hand")
        if o.distance is not None:
            return self.tr("{verdict} ({source}, {d} m vom Loch)").format(
                verdict=verdict, source=source, d=f"{o.distance:.3f}")
        return self.tr("{verdict} ({source})").format(verdict=verdict, source=source)

    def changeEvent(self, event: QEvent) -> None:  # noqa: N802
        if event.type() == QEvent.LanguageChange:
            self.retranslate()
        super().changeEvent(event)

    # -- state ----------------------------------------------------------------------------------
    def _apply_state(self, st: Optional[SessionState]) -> None:
        self._state = st
        if st is None:
            dash = "–"
            for w in (self.participant_value, self.group_value, self.mode_value, self.journal_value):
                w.setText(dash)
            self.phase_value.setText(self.tr("Warte auf den Lehrknoten …"))
            self.progress.setRange(0, 40)
            self.progress.setValue(0)
            self.hits_value.setText("")
            for w in (self.start, self.pause, self.stop, *self.hit_buttons, *self.miss_buttons):
                w.setEnabled(False)
            self.start.setText(self.tr("Start"))
            self.error_label.setVisible(bool(self.error_label.text()))
            return
        self.participant_value.setText(st.participant or self.tr("(keine ID)"))
        self.group_value.setText(self.tr("{g} (nur Präferenz)").format(g=1) if int(st.group) == 1
                                 else self.tr("{g} (alle Meta-Modalitäten)").format(g=2))
        self.mode_value.setText(self.tr("simuliert (Minigolf-Modell bewertet)") if st.simulated
                                else self.tr("echter Arm (Treffer von Hand markieren)"))
        self.journal_value.setText(st.journal_path or self.tr("(unbekannt)"))
        k = min(max(st.trial, 0), st.n_trials)
        self.phase_value.setText(self.tr("Durchgang {k} von {n}: {phase}").format(
            k=k, n=st.n_trials, phase=self._phase_name(st.phase)))
        self.progress.setRange(0, st.n_trials)
        # Trial k is complete only once its feedback is in: at the regular end (k = n, finished);
        # a session stopped early in trial k completed k - 1.
        done = k if (st.phase == Phase.FINISHED and k == st.n_trials) else max(k - 1, 0)
        self.progress.setValue(done)
        self.progress.setFormat(self.tr("{done} von {n} Durchgängen abgeschlossen").format(done=done, n=st.n_trials))
        self.hits_value.setText(self.tr("Treffer bisher: {h}").format(h=st.hits))
        c = st.controls
        self.start.setText(self.tr("Fortsetzen") if st.phase == Phase.PAUSED else self.tr("Start"))
        self.start.setToolTip(self.tr("Sitzung starten oder fortsetzen (Strg+S)"))
        self.start.setEnabled(c.start_session)
        self.pause.setEnabled(c.pause_session)
        self.stop.setEnabled(c.stop_session)
        for i in range(2):
            self.hit_buttons[i].setEnabled(c.mark_hit)
            self.miss_buttons[i].setEnabled(c.mark_hit)
            self.outcome_labels[i].setText(self._outcome_text(st.outcomes[i]))
        err = st.last_error
        self.error_label.setText(self.tr("Letzter Fehler: {e}").format(e=err) if err else "")
        self.error_label.setVisible(bool(err))

    @property
    def state(self) -> Optional[SessionState]:
        """The last state received from the session."""
        return self._state

    # -- commands -------------------------------------------------------------------------------
    def _log(self, text: str) -> None:
        self.log.appendPlainText(f"{time.strftime('%H:%M:%S')}  {text}")

    def _show_reply(self, name: str, result: Any, error: Any) -> None:
        if error is not None:
            text, ok = self.tr("{call}: keine Antwort: {error}").format(call=name, error=error), False
        elif not isinstance(result, Reply):
            text, ok = self.tr("{call}: unerwartete Antwort {r}").format(call=name, r=repr(result)), False
        elif not result.ok:
            text, ok = self.tr("{call} abgelehnt: {reason}").format(call=name, reason=result.message), False
        else:
            text, ok = f"{name}: {result.message}", True
        self._log(text)
        if not ok:
            self.error_label.setText(text)
            self.error_label.setVisible(True)
        self.reply_shown.emit(text, ok)

    def _call(self, name: str, fn: Callable[[], Reply]) -> None:
        self.runner.call(name, fn, lambda r, e: self._show_reply(name, r, e))

    def _mark(self, movement: int, hit: bool) -> None:
        client = self.client
        self._call("mark_hit", lambda: client.mark_hit(movement, hit))

    def _stop_clicked(self) -> None:
        if self.confirm(self.tr("Sitzung wirklich beenden? Die restlichen Durchgänge entfallen.")):
            self._call("stop_session", self.client.stop_session)

    def _estop_clicked(self) -> None:
        self._log(self.tr("NOT-HALT ausgelöst"))
        self.estop_runner.call("emergency_stop", self.client.emergency_stop,
                               lambda r, e: self._show_reply("emergency_stop", r, e))

    def _ask(self, question: str) -> bool:
        answer = QMessageBox.question(self, self.windowTitle(), question,
                                      QMessageBox.Yes | QMessageBox.No, QMessageBox.No)
        return answer == QMessageBox.Yes

    def closeEvent(self, event) -> None:  # noqa: N802
        self.bridge.stop()
        self.runner.wait(3000)
        self.estop_runner.wait(3000)
        super().closeEvent(event)

"""The experimenter panel: who is taking part, start / pause / stop, hit marks, emergency stop.

Participant id, group and language are fixed when the study is launched (the start dialog or the
``study.launch`` args), so the panel shows them rather than editing them. With the real arm the
experimenter marks each movement hit or missed; in simulation the minigolf judge does and the panel
shows its verdict (a mark by hand still overrides it). Every mark names its trial: the two rows of the
current trial are bound to the trial they show and are enabled only for a movement that has been
shown; the table of earlier trials corrects a past mark (journaled as a correction).

NOT-HALT sits above the scrolling part, so it is on screen whatever the screen's size, has its own
worker thread (sent at once even while another call is still waiting for its answer) and is never
disabled. Every message is shown in the panel's language (``gui.texts``).
"""
from __future__ import annotations

import time
from typing import Any, Callable, Optional

from PyQt5.QtCore import QEvent, QSize, Qt, pyqtSignal
from PyQt5.QtWidgets import (QFormLayout, QFrame, QGridLayout, QGroupBox, QHBoxLayout, QLabel, QMessageBox,
                             QPlainTextEdit, QProgressBar, QPushButton, QScrollArea, QVBoxLayout, QWidget)

from jaco_teach.study.interface import Outcome, Phase, Reply, SessionState, TeachClient

from . import keys
from .calls import CallRunner
from .fit import fit_scale, layout_problems
from .past_marks import PastMarks
from .settings import GuiSettings, load_settings
from .speed_note import parse_speed_note
from .state_bridge import StateBridge
from .style import stylesheet
from .texts import control_name, number, phase_name, say


class ExperimenterPanel(QWidget):
    """Control panel for the experimenter, talking to ``client``.

    ``confirm(question) -> bool`` asks before stopping the session (a German/English QMessageBox by
    default; tests replace it). ``reply_shown(text, ok)`` is emitted for every answer shown in the log.
    """

    reply_shown = pyqtSignal(str, bool)

    def __init__(self, client: TeachClient, settings: Optional[GuiSettings] = None,
                 confirm: Optional[Callable[[str], bool]] = None, parent: QWidget | None = None):
        super().__init__(parent)
        self.client = client
        self.settings = settings or load_settings()
        self.confirm = confirm or self._ask
        self.setObjectName("experimenter")
        self.scale = 1.0
        self.setStyleSheet(stylesheet(self.settings))
        self.runner = CallRunner(self)
        self.estop_runner = CallRunner(self)   # never queued behind another call
        self._state: Optional[SessionState] = None
        self._marks_trial = 0                  # the trial the two mark rows are bound to
        self._build()
        self.retranslate()
        self.bridge = StateBridge(client, self)
        self.bridge.state_changed.connect(self._apply_state)
        self.bridge.start()

    # -- layout ---------------------------------------------------------------------------------
    def _build(self) -> None:
        root = QVBoxLayout(self)
        root.setContentsMargins(16, 12, 16, 12)
        root.setSpacing(8)

        # Always on screen: the emergency stop and where the session is.
        self.estop = QPushButton(self)
        self.estop.setObjectName("estop")
        keys.bind(self.estop, "Esc", immediate=True)   # no 100 ms click animation
        root.addWidget(self.estop)
        self.phase_value = QLabel(self)
        self.phase_value.setObjectName("trial")
        self.phase_value.setWordWrap(True)
        root.addWidget(self.phase_value)
        self.error_label = QLabel(self)
        self.error_label.setObjectName("error")
        self.error_label.setWordWrap(True)
        self.error_label.setTextInteractionFlags(Qt.TextSelectableByMouse)
        root.addWidget(self.error_label)

        body = QWidget()
        body.setObjectName("experimenterbody")
        bl = QVBoxLayout(body)
        bl.setContentsMargins(0, 0, 0, 0)
        bl.setSpacing(8)
        self.scroll = QScrollArea(self)
        self.scroll.setWidgetResizable(True)
        self.scroll.setFrameShape(QFrame.NoFrame)
        self.scroll.setWidget(body)
        root.addWidget(self.scroll, 1)

        session = QHBoxLayout()
        self.start = QPushButton(body)
        self.start.setObjectName("start")
        keys.bind(self.start, "Ctrl+S", window=self)
        self.pause = QPushButton(body)
        self.pause.setObjectName("pause")
        keys.bind(self.pause, "Ctrl+P", window=self)
        self.stop = QPushButton(body)
        self.stop.setObjectName("stop")
        keys.bind(self.stop, "Ctrl+Q", window=self)
        for w in (self.start, self.pause, self.stop):
            session.addWidget(w)
        bl.addLayout(session)

        self.marks_box = QGroupBox(body)
        grid = QGridLayout(self.marks_box)
        grid.setHorizontalSpacing(14)
        self.movement_labels: list[QLabel] = []
        self.outcome_labels: list[QLabel] = []
        self.hit_buttons: list[QPushButton] = []
        self.miss_buttons: list[QPushButton] = []
        for i in range(2):
            name, outcome = QLabel(self.marks_box), QLabel(self.marks_box)
            outcome.setWordWrap(True)
            hit, miss = QPushButton(self.marks_box), QPushButton(self.marks_box)
            hit.setObjectName("hit")
            miss.setObjectName("miss")
            keys.bind(hit, f"Ctrl+{i + 1}", window=self)
            keys.bind(miss, f"Alt+{i + 1}", window=self)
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
        self.marks_wait = QLabel(self.marks_box)       # the participant's submit waits for these marks
        self.marks_wait.setObjectName("notice")
        self.marks_wait.setWordWrap(True)
        grid.addWidget(self.marks_wait, 2, 0, 1, 4)
        bl.addWidget(self.marks_box)

        self.speed_label = QLabel(body)                # the speed note with its numbers
        self.speed_label.setObjectName("notice")
        self.speed_label.setWordWrap(True)
        bl.addWidget(self.speed_label)

        self.past_box = PastMarks(body)
        self.past_box.correct.connect(self._correct)
        # the table and its buttons by their old names (tests, focus chain)
        self.past, self.fix_hit, self.fix_miss, self.fix_label = (self.past_box.table, self.past_box.hit,
                                                                  self.past_box.miss, self.past_box.label)
        bl.addWidget(self.past_box)

        self.progress_box = QGroupBox(body)
        prl = QVBoxLayout(self.progress_box)
        self.progress = QProgressBar(self.progress_box)
        self.progress.setObjectName("progress")
        self.hits_value = QLabel(self.progress_box)
        prl.addWidget(self.progress)
        prl.addWidget(self.hits_value)
        bl.addWidget(self.progress_box)

        self.who_box = QGroupBox(body)
        form = QFormLayout(self.who_box)
        self.participant_label, self.participant_value = QLabel(self.who_box), QLabel(self.who_box)
        self.group_label, self.group_value = QLabel(self.who_box), QLabel(self.who_box)
        self.mode_label, self.mode_value = QLabel(self.who_box), QLabel(self.who_box)
        self.journal_label, self.journal_value = QLabel(self.who_box), QLabel(self.who_box)
        self.participant_value.setObjectName("heading")
        self.journal_value.setTextInteractionFlags(Qt.TextSelectableByMouse)
        self.journal_value.setWordWrap(True)
        self.mode_value.setWordWrap(True)
        for a, b in ((self.participant_label, self.participant_value), (self.group_label, self.group_value),
                     (self.mode_label, self.mode_value), (self.journal_label, self.journal_value)):
            form.addRow(a, b)
        bl.addWidget(self.who_box)

        self.log = QPlainTextEdit(body)
        self.log.setReadOnly(True)
        self.log.setMaximumBlockCount(500)
        self.log.setMinimumHeight(100)
        bl.addWidget(self.log, 1)

        self.start.clicked.connect(lambda: self._call("start_session", self.client.start_session))
        self.pause.clicked.connect(lambda: self._call("pause_session", self.client.pause_session))
        self.stop.clicked.connect(self._stop_clicked)
        self.estop.clicked.connect(self._estop_clicked)
        chain = [self.estop, self.start, self.pause, self.stop]
        for h, m in zip(self.hit_buttons, self.miss_buttons):
            chain += [h, m]
        chain += [self.past, self.fix_hit, self.fix_miss]
        for a, b in zip(chain, chain[1:]):
            QWidget.setTabOrder(a, b)
        self.focus_chain = chain

    # -- fitting the screen ---------------------------------------------------------------------
    def apply_scale(self, scale: float) -> None:
        """Text and control sizes ``scale`` times those of config/gui.yaml."""
        self.scale = float(scale)
        self.setStyleSheet(stylesheet(self.settings, self.scale))

    def fit_to(self, size: QSize) -> float:
        """Scale the text so that the panel fits ``size`` (px) where it can; the rest scrolls, NOT-HALT
        stays on screen. Returns the scale chosen."""
        must = [self.estop, self.start, self.pause, self.stop, *self.hit_buttons, *self.miss_buttons]
        return fit_scale(self.apply_scale, self, size,
                         ok=lambda: not layout_problems(self, scroll_ok=True, must_see=must))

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

    def _outcome_text(self, o: Optional[Outcome], shown: bool) -> str:
        if o is None:
            return self.tr("noch kein Ergebnis") if shown else self.tr("noch nicht gezeigt")
        verdict = self.tr("Treffer") if o.hit else self.tr("daneben")
        source = self.tr("Simulation") if o.source == "sim" else self.tr("von Hand")
        if o.distance is not None:
            return self.tr("{verdict} ({source}, {d} m vom Loch)").format(
                verdict=verdict, source=source, d=number(o.distance, 3))
        return self.tr("{verdict} ({source})").format(verdict=verdict, source=source)

    def speed_note_text(self, note: str) -> str:
        """The learner's speed note with its numbers, in the panel's language ('' for none)."""
        if not note:
            return ""
        parts = parse_speed_note(note)
        if parts is None:
            return self.tr("Geschwindigkeit angepasst (Einzelheiten im Protokoll)")
        out = []
        for p in parts:
            if p.kind == "slowed":
                text = self.tr("{a} × gewünscht, für {p} % der Bewegung an den Gelenkgrenzen langsamer "
                               "(vor allem Gelenk {j}), im Mittel {e} ×").format(
                    a=number(p.requested), p=number(p.share, 0), j=p.joint, e=number(p.factor))
            elif p.joint is not None:
                text = self.tr("{a} × gewünscht, wegen Gelenk {j} auf {b} × begrenzt").format(
                    a=number(p.requested), j=p.joint, b=number(p.factor))
            else:
                text = self.tr("{a} × gewünscht, wegen der Gelenkgrenzen auf {b} × begrenzt").format(
                    a=number(p.requested), b=number(p.factor))
            out.append(self.tr("Bewegung {k}: {text}").format(k=p.movement, text=text)
                       if p.movement is not None else text)
        return self.tr("Geschwindigkeit angepasst: {note}").format(note="; ".join(out))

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
            for w in (self.start, self.pause, self.stop, *self.hit_buttons, *self.miss_buttons,
                      self.fix_hit, self.fix_miss):
                w.setEnabled(False)
            self.start.setText(self.tr("Start"))
            self.marks_box.setTitle(self.tr("Treffer markieren"))
            self.marks_wait.setVisible(False)
            self.speed_label.setVisible(False)
            self.error_label.setVisible(bool(self.error_label.text()))
            self.past_box.fill((), False)
            return
        self.participant_value.setText(st.participant or self.tr("(keine ID)"))
        self.group_value.setText(self.tr("{g} (nur Präferenz)").format(g=1) if int(st.group) == 1
                                 else self.tr("{g} (alle Meta-Modalitäten)").format(g=2))
        self.mode_value.setText(self.tr("simuliert (Minigolf-Modell bewertet)") if st.simulated
                                else self.tr("echter Arm (Treffer von Hand markieren)"))
        self.journal_value.setText(st.journal_path or self.tr("(unbekannt)"))
        k = min(max(st.trial, 0), st.n_trials)
        self.phase_value.setText(self.tr("Durchgang {k} von {n}: {phase}").format(
            k=k, n=st.n_trials, phase=phase_name(st.phase.value)))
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
        # The two rows are bound to the trial they show: a click sends that trial's number.
        self._marks_trial = st.trial
        self.marks_box.setTitle(self.tr("Treffer markieren: Durchgang {k}").format(k=st.trial) if st.trial > 0
                                else self.tr("Treffer markieren"))
        for i in range(2):
            shown = bool(st.shown[i]) if len(st.shown) > i else False
            self.hit_buttons[i].setEnabled(c.mark_hit and st.trial > 0 and shown)
            self.miss_buttons[i].setEnabled(c.mark_hit and st.trial > 0 and shown)
            self.outcome_labels[i].setText(self._outcome_text(st.outcomes[i], shown))
        missing = tuple(st.marks_missing)
        self.marks_wait.setText(self.tr("„Absenden“ wartet auf die Markierung von Bewegung {m}.").format(
            m=self.tr(" und ").join(str(m) for m in missing)) if missing and st.phase == Phase.AWAITING_FEEDBACK
            else "")
        self.marks_wait.setVisible(bool(self.marks_wait.text()))
        speed = self.speed_note_text(st.speed_note) if st.pair_id >= 0 and st.phase != Phase.FINISHED else ""
        self.speed_label.setText(speed)
        self.speed_label.setToolTip(st.speed_note)
        self.speed_label.setVisible(bool(speed))
        self.past_box.fill(st.marks[:-1] if st.phase != Phase.FINISHED else st.marks, c.mark_hit)
        err = st.last_error
        text, detail = say(err)
        self.error_label.setText(self.tr("Letzter Fehler: {e}").format(e=text) if err else "")
        self.error_label.setToolTip(detail)
        self.error_label.setVisible(bool(err))

    def select_past(self, trial: int, movement: int) -> None:
        """Choose trial ``trial``'s movement ``movement`` in the table of earlier trials (tests, keys)."""
        self.past_box.select(trial, movement)

    @property
    def state(self) -> Optional[SessionState]:
        """The last state received from the session."""
        return self._state

    # -- commands -------------------------------------------------------------------------------
    def _log(self, text: str) -> None:
        self.log.appendPlainText(f"{time.strftime('%H:%M:%S')}  {text}")

    def _show_reply(self, name: str, result: Any, error: Any) -> None:
        call = control_name(name)
        detail = ""
        if error is not None:
            text, ok = self.tr("{call}: keine Antwort vom Lehrknoten").format(call=call), False
            detail = str(error)
        elif not isinstance(result, Reply):
            text, ok = self.tr("{call}: unerwartete Antwort").format(call=call), False
            detail = repr(result)
        elif not result.ok:
            reason, detail = say(result.message)
            text, ok = self.tr("{call} abgelehnt: {reason}").format(call=call, reason=reason), False
        else:
            said, detail = say(result.message)
            text, ok = self.tr("{call}: {message}").format(call=call, message=said), True
        self._log(text)
        if not ok:
            self.error_label.setText(text)
            self.error_label.setToolTip(detail)
            self.error_label.setVisible(True)
        self.reply_shown.emit(text, ok)

    def _call(self, name: str, fn: Callable[[], Reply]) -> None:
        self.runner.call(name, fn, lambda r, e: self._show_reply(name, r, e))

    def _mark(self, movement: int, hit: bool) -> None:
        client, trial = self.client, self._marks_trial
        self._call("mark_hit", lambda: client.mark_hit(movement, hit, trial))

    def _correct(self, trial: int, movement: int, hit: bool) -> None:
        client = self.client
        self._call("mark_hit", lambda: client.mark_hit(movement, hit, trial))

    def _stop_clicked(self) -> None:
        if self.confirm(self.tr("Sitzung wirklich beenden? Die restlichen Durchgänge entfallen.")):
            self._call("stop_session", self.client.stop_session)

    def _estop_clicked(self) -> None:
        self._log(self.tr("NOT-HALT ausgelöst"))
        self.estop_runner.call("emergency_stop", self.client.emergency_stop,
                               lambda r, e: self._show_reply("emergency_stop", r, e))

    def _ask(self, question: str) -> bool:
        box = QMessageBox(QMessageBox.Question, self.windowTitle(), question, QMessageBox.NoButton, self)
        yes = box.addButton(self.tr("Ja, beenden"), QMessageBox.YesRole)
        no = box.addButton(self.tr("Nein, weiter"), QMessageBox.NoRole)
        box.setDefaultButton(no)
        box.setEscapeButton(no)
        self.confirm_box = box          # reachable for tests while it is open
        box.exec_()
        return box.clickedButton() is yes

    def closeEvent(self, event) -> None:  # noqa: N802
        self.bridge.stop()
        self.runner.wait(3000)
        self.estop_runner.wait(3000)
        super().closeEvent(event)

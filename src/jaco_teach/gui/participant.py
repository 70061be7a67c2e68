"""The participant window, in the study's two configurations (paper, Procedure).

Group 1: "Bewegung 1" and "Bewegung 2", each with a replay button and a heart, and a submit button
at the bottom. Group 2 adds per movement guidance, correction and "save as fallback", central
sliders for exploration and speed, the demonstration button at the bottom centre and "load
fallback" at the bottom right. Group 1's window does not contain the meta-modality widgets at all.

The window is a view of the session: every enable/disable follows ``SessionState.controls``
(nothing can be pressed while the arm moves), the panel being shown is framed, and every command
goes to the :class:`TeachClient` on a worker thread; a refusal is shown with the node's reason in
the window's language (``gui.texts``). Before the session starts the window shows the instructions,
after its end a full end screen. The trial screen scrolls where a small screen needs it, and
:meth:`ParticipantWindow.fit_to` scales its text to the screen. Esc stops the arm from here too.
"""
from __future__ import annotations

from typing import Any, Optional

from PyQt5.QtCore import QEvent, QSize, Qt, pyqtSignal
from PyQt5.QtGui import QKeySequence
from PyQt5.QtWidgets import (QFrame, QGridLayout, QHBoxLayout, QLabel, QPushButton, QScrollArea, QShortcut,
                             QSizePolicy, QStackedWidget, QVBoxLayout, QWidget)

from jaco_teach.study.interface import Group, Phase, Reply, SessionState, TeachClient

from .calls import CallRunner
from .central_panel import CentralPanel
from .fit import fit_scale
from .movement_panel import MARKS, MovementPanel
from .pages import EndPage, InstructionPage
from .settings import GuiSettings, load_settings
from .notices import info_text, longest_notices, phase_text, speed_note_in_force, speed_sentence
from .state_bridge import StateBridge
from . import keys
from .style import stylesheet
from .texts import code_of, say


def preference_of(first: bool, second: bool) -> str:
    """Wire preference for the two hearts: none, first, second or both."""
    return {(False, False): "none", (True, False): "first", (False, True): "second",
            (True, True): "both"}[(bool(first), bool(second))]


class ParticipantWindow(QWidget):
    """Participant window for ``group`` talking to ``client``.

    ``reply_shown(text, ok)`` is emitted whenever a command's answer is shown (for tests and logs).
    """

    reply_shown = pyqtSignal(str, bool)

    def __init__(self, client: TeachClient, group: Group | int, settings: Optional[GuiSettings] = None,
                 parent: QWidget | None = None):
        super().__init__(parent)
        self.client = client
        self.group = Group.parse(group)
        self.meta = self.group == Group.META_MODALITIES
        self.settings = settings or load_settings()
        self.setObjectName("participant")
        self.scale = 1.0
        self.setStyleSheet(stylesheet(self.settings))
        self.runner = CallRunner(self)
        self.estop_runner = CallRunner(self)   # never queued behind another call
        self._commands_pending = 0
        self._state: Optional[SessionState] = None
        self._pair_key: Any = None
        self._error_text = ""
        self._error_detail = ""
        self._info_code = ""                   # a participant notice from the last reply (demonstration)
        self._build()
        self.retranslate()
        self._apply_state(None)
        self.resize(self.settings.window_width, self.settings.window_height)
        self.bridge = StateBridge(client, self)
        self.bridge.state_changed.connect(self._on_state)
        self.bridge.start()

    # -- layout ---------------------------------------------------------------------------------
    def _build(self) -> None:
        root = QVBoxLayout(self)
        root.setContentsMargins(20, 14, 20, 14)
        root.setSpacing(10)

        top = QHBoxLayout()
        self.trial_label = QLabel(self)
        self.trial_label.setObjectName("trial")
        self.status_label = QLabel(self)
        self.status_label.setObjectName("status")
        self.status_label.setWordWrap(True)
        self.status_label.setAlignment(Qt.AlignRight | Qt.AlignVCenter)
        top.addWidget(self.trial_label)
        top.addWidget(self.status_label, 1)
        root.addLayout(top)

        self.error_label = QLabel(self)
        self.error_label.setObjectName("error")
        self.error_label.setWordWrap(True)
        self.error_label.setTextInteractionFlags(Qt.TextSelectableByMouse)
        self.notice_label = QLabel(self)      # the speed note, one short sentence
        self.notice_label.setObjectName("notice")
        self.notice_label.setWordWrap(True)
        self.info_label = QLabel(self)        # demonstration not used, waiting for the marks, pause
        self.info_label.setObjectName("info")
        self.info_label.setWordWrap(True)
        for w in (self.error_label, self.notice_label, self.info_label):
            root.addWidget(w)

        # Pages: instructions (before the start), the trial screen, the end screen.
        self.pages = QStackedWidget(self)
        self.instructions = InstructionPage(self.meta)
        self.end_page = EndPage()
        trial_page = QWidget()
        trial_page.setObjectName("trialpage")
        tl = QVBoxLayout(trial_page)
        tl.setContentsMargins(0, 0, 0, 0)
        self.panels = [MovementPanel(1, self.meta, trial_page), MovementPanel(2, self.meta, trial_page)]
        middle = QHBoxLayout()
        middle.setSpacing(18)
        middle.addWidget(self.panels[0], 3)
        self.central: Optional[CentralPanel] = None
        if self.meta:
            self.central = CentralPanel(self.settings, trial_page)
            middle.addWidget(self.central, 2)
        middle.addWidget(self.panels[1], 3)
        tl.addLayout(middle, 1)
        self.scroll_areas = []
        for page in (self.instructions, trial_page, self.end_page):
            area = QScrollArea(self.pages)
            area.setWidgetResizable(True)
            area.setFrameShape(QFrame.NoFrame)
            area.setWidget(page)
            self.pages.addWidget(area)
            self.scroll_areas.append(area)
        root.addWidget(self.pages, 1)

        self.submit = QPushButton(self)
        self.submit.setObjectName("submit")
        keys.bind(self.submit, "Ctrl+Return")
        self.submit.setSizePolicy(QSizePolicy.Preferred, QSizePolicy.Fixed)
        keys.bind(self.submit, "Ctrl+Enter")   # keypad Enter
        bottom = QGridLayout()
        bottom.setColumnStretch(0, 1)
        bottom.setColumnStretch(1, 1)
        bottom.setColumnStretch(2, 1)
        self.demonstration: Optional[QPushButton] = None
        self.load_fallback: Optional[QPushButton] = None
        if self.meta:
            # one row: demonstration, submit, load fallback (left to right as in the study's GUI)
            self.demonstration = QPushButton(self)
            self.demonstration.setObjectName("demonstration")
            keys.bind(self.demonstration, "Ctrl+D")
            self.load_fallback = QPushButton(self)
            self.load_fallback.setObjectName("load_fallback")
            keys.bind(self.load_fallback, "Ctrl+L")
            bottom.addWidget(self.demonstration, 0, 0)
            bottom.addWidget(self.submit, 0, 1)
            bottom.addWidget(self.load_fallback, 0, 2)
            self.demonstration.clicked.connect(self._demonstration_clicked)
            self.load_fallback.clicked.connect(self._load_fallback_clicked)
        else:
            bottom.addWidget(self.submit, 0, 1)
        self.bottom_bar = QWidget(self)
        self.bottom_bar.setLayout(bottom)
        bottom.setContentsMargins(0, 0, 0, 0)
        root.addWidget(self.bottom_bar)

        # Emergency stop from this window too (the experimenter's panel may not have the focus).
        self.estop_shortcut = QShortcut(QKeySequence("Esc"), self)
        self.estop_shortcut.setContext(Qt.WindowShortcut)
        self.estop_shortcut.activated.connect(self.emergency_stop)

        for p in self.panels:
            p.replay_requested.connect(self._replay)
            p.heart_toggled.connect(lambda _m, _on: self._record(
                "heart", [q.hearted for q in self.panels]))
            p.mark_toggled.connect(lambda _m, name, _on: self._record(
                name, [q.mark(name) for q in self.panels]))
        self.submit.clicked.connect(self._submit)
        if self.central is not None:
            self.central.exploration_chosen.connect(self._set_exploration)
            self.central.speed_chosen.connect(self._set_speed)
        self._set_focus_order()

    # -- fitting the screen ---------------------------------------------------------------------
    def apply_scale(self, scale: float) -> None:
        """Text and control sizes ``scale`` times those of config/gui.yaml."""
        self.scale = float(scale)
        self.setStyleSheet(stylesheet(self.settings, self.scale))

    def fit_to(self, size: QSize) -> float:
        """Scale the text so that the trial screen fits ``size`` (px) without scrolling where it can;
        returns the scale chosen (see ``gui.fit``)."""
        # Fit the worst case: every notice shown with its longest text, so that none appearing later
        # makes the screen scroll.
        labels = (self.error_label, self.notice_label, self.info_label)
        saved = [(w.text(), w.isVisibleTo(self)) for w in labels]
        worst = longest_notices(self.tr("Nicht möglich: {reason}").format(reason=say(
            "load_fallback is not possible in phase awaiting_feedback")[0]))
        for w, t in zip(labels, worst):
            w.setText(t)
            w.setVisible(True)
        shown, bar = self.pages.currentIndex(), self.bottom_bar.isVisibleTo(self)
        self.pages.setCurrentIndex(1)        # the trial screen is the largest page
        self.bottom_bar.setVisible(True)
        try:
            return fit_scale(self.apply_scale, self, size)
        finally:
            self.pages.setCurrentIndex(shown)
            self.bottom_bar.setVisible(bar)
            for w, (t, vis) in zip(labels, saved):
                w.setText(t)
                w.setVisible(vis)

    def _set_focus_order(self) -> None:
        chain: list[QWidget] = []
        for p in self.panels:
            chain += [p.replay, p.heart] + [p.marks[m] for m in MARKS if m in p.marks]
        if self.central is not None:
            # movement 1, sliders, movement 2 reads left to right as on screen
            n1 = 2 + len(self.panels[0].marks)
            chain = chain[:n1] + [self.central.exploration, self.central.speed] + chain[n1:]
        chain.append(self.submit)
        if self.meta:
            chain += [self.demonstration, self.load_fallback]
        for a, b in zip(chain, chain[1:]):
            QWidget.setTabOrder(a, b)
        self.focus_chain = chain

    # -- texts ----------------------------------------------------------------------------------
    def retranslate(self) -> None:
        """Set every text in the current language (also called on QEvent.LanguageChange)."""
        self.setWindowTitle(self.tr("Roboter-Minigolf: Bewertung der Bewegungen"))
        self.submit.setText(self.tr("Absenden"))
        self.submit.setToolTip(self.tr("Rückmeldung abschicken (Strg+Eingabe)"))
        if self.load_fallback is not None:
            self.load_fallback.setText(self.tr("Fallback laden"))
            self.load_fallback.setToolTip(self.tr("Zur gespeicherten Fallback-Bewegung zurückkehren (Strg+L)"))
        self._apply_state(self._state)

    def changeEvent(self, event: QEvent) -> None:  # noqa: N802
        if event.type() == QEvent.LanguageChange:
            self.retranslate()
        super().changeEvent(event)

    # -- state ----------------------------------------------------------------------------------
    def _on_state(self, st: SessionState) -> None:
        # Sliders follow the node only when it reports something new, so that a value the
        # participant just chose is not pulled back while its call is in flight.
        if self.central is not None and not self.central.dragging:
            self._sync_sliders(st)
        self._apply_state(st)

    def _sync_sliders(self, st: Optional[SessionState]) -> None:
        if self.central is None or st is None:
            return
        self.central.set_speed_range(st.speed_min, st.speed_max)
        self.central.set_speed(st.speed)
        self.central.set_exploration(st.exploration)

    def _apply_state(self, st: Optional[SessionState]) -> None:
        self._state = st
        if st is not None:
            key = (st.trial, st.pair_id)
            if key != self._pair_key:
                if self._pair_key is not None:
                    self._error_text = ""     # a refusal about the previous pair is stale now
                    self._info_code = ""
                self._pair_key = key
                for p in self.panels:
                    p.reset()
            self.instructions.set_trials(st.n_trials)
        page = 0 if st is None or st.phase == Phase.IDLE else (2 if st.phase == Phase.FINISHED else 1)
        self.pages.setCurrentIndex(page)
        self.bottom_bar.setVisible(page == 1)
        if st is None or st.trial <= 0:
            self.trial_label.setText(self.tr("Noch kein Durchgang"))
        else:
            self.trial_label.setText(self.tr("Durchgang {k} von {n}").format(
                k=min(st.trial, st.n_trials), n=st.n_trials))
        self.status_label.setText(phase_text(st))
        playing = 0
        if st is not None:
            playing = st.playing or {Phase.EXECUTING_1: 1, Phase.EXECUTING_2: 2}.get(st.phase, 0)
        for p in self.panels:
            p.set_playing(playing == p.movement)

        c = st.controls if st is not None else None
        free = self._commands_pending == 0

        def allowed(name: str) -> bool:
            return bool(c is not None and getattr(c, name))

        for p in self.panels:
            p.apply_allowed({"feedback": allowed("feedback"), "replay": allowed("replay") and free,
                             **{m: allowed(m) for m in MARKS}})
        waiting = bool(st is not None and st.marks_missing)
        self.submit.setEnabled(allowed("feedback") and free and not waiting)
        if self.central is not None:
            self.central.exploration.setEnabled(allowed("exploration"))
            self.central.speed.setEnabled(allowed("speed"))
            self.central.set_effective(st.speed_effective if st is not None else 0.0)
        if self.demonstration is not None:
            demonstrating = st is not None and st.phase == Phase.DEMONSTRATING
            self.demonstration.setText(self.tr("Demonstration beenden") if demonstrating
                                       else self.tr("Demonstration starten"))
            self.demonstration.setToolTip(self.tr("Den Arm selbst führen und die Bewegung vormachen (Strg+D)"))
            self.demonstration.setEnabled(free and (allowed("stop_demonstration") if demonstrating
                                                    else allowed("start_demonstration")))
        if self.load_fallback is not None:
            self.load_fallback.setEnabled(allowed("load_fallback") and free)

        # The speed note belongs to the pair being shown or judged; not before, not on the end screen.
        note = speed_note_in_force(st)
        self.notice_label.setText(speed_sentence(note))
        self.notice_label.setToolTip(note)
        self.notice_label.setVisible(bool(note))
        info = info_text(st, self._info_code)
        self.info_label.setText(info)
        self.info_label.setVisible(bool(info))
        mismatch = ""
        if st is not None and st.group != self.group:
            mismatch = self.tr("Diese Oberfläche ist für Gruppe {a}, die Sitzung läuft aber mit Gruppe {b}. "
                               "Bitte die Versuchsleitung rufen.").format(a=int(self.group), b=int(st.group))
        text = "\n".join(t for t in (mismatch, self._error_text) if t)
        self.error_label.setText(text)
        self.error_label.setToolTip(self._error_detail)
        self.error_label.setVisible(bool(text))

    @property
    def state(self) -> Optional[SessionState]:
        """The last state received from the session."""
        return self._state

    # -- commands -------------------------------------------------------------------------------
    def _command(self, name: str, fn) -> None:
        self._commands_pending += 1
        self._apply_state(self._state)

        def then(result: Any, error: Any) -> None:
            self._commands_pending -= 1
            self._show_reply(name, result, error)
        self.runner.call(name, fn, then)

    def _show_reply(self, name: str, result: Any, error: Any) -> None:
        if error is not None:
            self._error_text = self.tr("Keine Antwort vom Lehrsystem. Bitte die Versuchsleitung rufen.")
            self._error_detail = f"{name}: {error}"
            self.reply_shown.emit(self._error_text, False)
        elif not isinstance(result, Reply):
            self._error_text = self.tr("Unerwartete Antwort vom Lehrsystem. Bitte die Versuchsleitung rufen.")
            self._error_detail = f"{name}: {result!r}"
            self.reply_shown.emit(self._error_text, False)
        elif not result.ok:
            reason, self._error_detail = say(result.message)
            self._error_text = self.tr("Nicht möglich: {reason}").format(
                reason=reason or self.tr("(kein Grund angegeben)"))
            self.reply_shown.emit(self._error_text, False)
        else:
            self._error_text, self._error_detail = "", ""
            if name != "record_control":
                self._info_code = code_of(result.message)
            self.reply_shown.emit(result.message, True)
        if self._error_text and name in ("set_speed", "set_exploration"):
            self._sync_sliders(self._state)   # back to what is in force
        self._apply_state(self._state)

    def _record(self, name: str, value: Any) -> None:
        # Journaled click (not a command): does not block the other controls while in flight.
        client = self.client
        self.runner.call("record_control", lambda: client.record_control(name, value),
                         lambda r, e: self._show_reply("record_control", r, e) if (e or not r) else None)

    def _submit(self) -> None:
        if self.central is not None:
            self.central.flush()      # a speed still settling goes to the node before the feedback
        p1, p2 = self.panels
        pref = preference_of(p1.hearted, p2.hearted)
        flags = {m: (p1.mark(m), p2.mark(m)) for m in MARKS}
        client = self.client
        pair = self._state.pair_id if self._state is not None else -1   # the pair on screen
        self._command("submit_feedback",
                      lambda: client.submit_feedback(pref, flags["guidance"], flags["correction"],
                                                     flags["save_fallback"], pair))

    def _replay(self, movement: int) -> None:
        client = self.client
        pair = self._state.pair_id if self._state is not None else -1
        self._command("replay", lambda: client.replay(movement, pair))

    def _set_exploration(self, level: int) -> None:
        client = self.client
        self._command("set_exploration", lambda: client.set_exploration(level))

    def _set_speed(self, factor: float) -> None:
        client = self.client
        self._command("set_speed", lambda: client.set_speed(factor))

    def _demonstration_clicked(self) -> None:
        client = self.client
        if self._state is not None and self._state.phase == Phase.DEMONSTRATING:
            self._command("stop_demonstration", client.stop_demonstration)
        else:
            self._command("start_demonstration", client.start_demonstration)

    def _load_fallback_clicked(self) -> None:
        self._command("load_fallback", self.client.load_fallback)

    def emergency_stop(self) -> None:
        """Stop the arm now (Esc in this window); on a runner of its own, never behind another call."""
        self.estop_runner.call("emergency_stop", self.client.emergency_stop,
                               lambda r, e: self._show_reply("emergency_stop", r, e) if (e or not r) else None)

    # -- lifetime -------------------------------------------------------------------------------
    def closeEvent(self, event) -> None:  # noqa: N802
        self.bridge.stop()
        self.runner.wait(3000)
        self.estop_runner.wait(3000)
        super().closeEvent(event)

"""Every visible string of the German windows is German: it comes from the German catalogue (the
source texts of the .ts, placeholders filled) or is data (the id, the journal's path, a number), and
holds no English fragment and no decimal point. Walked over the participant window in every state
(both groups), the experimenter panel with its log after a real session's refusals and replies, the
stop question and the start dialog."""
import re
import xml.etree.ElementTree as ET

import pytest
from PyQt5.QtCore import QTimer
from PyQt5.QtWidgets import (QAbstractButton, QApplication, QComboBox, QGroupBox, QLabel, QLineEdit,
                             QMessageBox, QPlainTextEdit, QProgressBar, QTableWidget, QWidget)

from jaco_teach.gui.experimenter import ExperimenterPanel
from jaco_teach.gui.i18n import TS_DIR
from jaco_teach.gui.participant import ParticipantWindow
from jaco_teach.gui.screenshots import _participant_state, participant_desk, settle_window, states_of
from jaco_teach.gui.start_dialog import StartDialog
from jaco_teach.study.desk import real_learners
from jaco_teach.study.interface import Outcome, Phase

DATA = {"P07", "P12", "–", "", "offscreen"}
ENGLISH = re.compile(r"\b(the|is|not|movement|trial|session|refused|started|stopped|marked|missed|miss|hit|"
                     r"speed|phase|possible|available|feedback|of|and|to|has|been|yet|limited|slowed|waiting|"
                     r"accepted|cancelled|error|recorded|replaying|arm|with|no)\b|\b(Yes|No|The|Movement|Trial|"
                     r"Session|Speed|Submit|Replay|Cancel)\b")
DECIMAL_POINT = re.compile(r"\d\.\d")


def catalogue():
    """Regexes of the German source texts in the .ts ({placeholders} match any text)."""
    pats = []
    for m in ET.parse(TS_DIR / "jaco_teach_en.ts").getroot().iter("message"):
        src = m.find("source").text or ""
        parts = re.split(r"\{\w+\}", src)
        pats.append(re.compile("(?s)" + "(.+?)".join(re.escape(p) for p in parts)))
    return pats


CATALOGUE = catalogue()


def strings(win: QWidget):
    """Every visible string of ``win`` (one per line of text)."""
    out = [win.windowTitle()]
    for w in [win] + win.findChildren(QWidget):
        if not w.isVisibleTo(win) and w is not win:
            continue
        if isinstance(w, QGroupBox):
            out.append(w.title())
        if isinstance(w, QLabel):
            t = w.text()
            if "<li>" in t:
                out += [re.sub(r"<[^>]+>", "", x) for x in re.findall(r"<li>(.*?)</li>", t)]
            else:
                out.append(t)
        elif isinstance(w, QAbstractButton):
            out.append(w.text())
        elif isinstance(w, QProgressBar):
            out.append(w.text())
        elif isinstance(w, QLineEdit):
            out.append(w.placeholderText())     # what was typed is the user's, not the program's
        elif isinstance(w, QComboBox):
            out += [w.itemText(i) for i in range(w.count())]
        elif isinstance(w, QTableWidget):
            out += [w.horizontalHeaderItem(c).text() for c in range(w.columnCount())]
            out += [w.item(r, c).text() for r in range(w.rowCount()) for c in range(w.columnCount())
                    if w.item(r, c) is not None]
        elif isinstance(w, QPlainTextEdit):
            out += [re.sub(r"^\d\d:\d\d:\d\d  ", "", ln) for ln in w.toPlainText().splitlines()]
    return [line for s in out for line in s.split("\n")]


def german_problems(texts, data=()):
    bad = []
    for t in texts:
        t = t.strip()
        if t in DATA or t in data or re.fullmatch(r"[0-9 ]+", t):
            continue
        if ENGLISH.search(t) or DECIMAL_POINT.search(t):
            bad.append(f"English in {t!r}")
        elif not any(p.fullmatch(t) for p in CATALOGUE):
            bad.append(f"not from the German catalogue: {t!r}")
    return bad


def test_the_checker_finds_english_and_foreign_text():
    assert german_problems(["Nicht möglich: demonstration refused by the arm: joint 3 moving"])
    assert german_problems(["Treffer (Simulation, 0.184 m vom Loch)"])           # decimal point
    assert german_problems(["Ein Satz, den es im Katalog nicht gibt"])
    assert german_problems(["Yes"]) and german_problems(["start_session: session started"])
    assert german_problems(["Treffer (Simulation, 0,184 m vom Loch)", "Durchgang 3 von 40"]) == []


@pytest.mark.parametrize("group", [1, 2])
def test_participant_window_in_every_state(qtbot, settings, group, tmp_path):
    """Each state as the screenshots drive a real session (the real learner) into it."""
    seen = []
    for state in states_of(group):
        desk = participant_desk(tmp_path / state, group, state)
        try:
            w = ParticipantWindow(desk.client, group, settings=settings)
            qtbot.addWidget(w)
            w.show()
            settle_window(w, desk)
            _participant_state(desk, w, state, group)
            qtbot.waitUntil(lambda: w.runner.pending == 0)
            texts = strings(w)
            seen += texts
            assert german_problems(texts) == [], state
            w.close()
        finally:
            desk.close()
    assert any(t.startswith("Nicht möglich: ") for t in seen)       # a refusal was among them
    assert ("Ihre Vorführung wurde nicht übernommen." in " ".join(seen)) == (group == 2)


def test_experimenter_panel_and_a_real_session_in_german(qtbot, settings, desks):
    """A real session's replies and refusals, as the German panel and window show and log them."""
    desk = desks(participant="P12", group=1, n_trials=2, seed=4, start=False,
                 judge=lambda t, q: Outcome(hit=False, distance=0.184, rest=(1.0, 0.0)))
    s = desk.session
    client = desk.client
    p = ExperimenterPanel(client, settings=settings, confirm=lambda q: False)
    w = ParticipantWindow(client, 1, settings=settings)
    for x in (p, w):
        qtbot.addWidget(x)
        x.show()
    p._mark(1, True)                                   # refused: idle
    p._call("start_session", client.start_session)
    qtbot.waitUntil(lambda: p.state is not None and p.state.phase == Phase.AWAITING_FEEDBACK, timeout=10000)
    p._mark(2, True)
    p._call("mark_hit", lambda: client.mark_hit(1, True, 2))          # refused: a trial not started
    w._set_speed(1.2)                                                   # refused: group 1
    w._load_fallback_clicked()                                          # refused: group 1
    p._call("pause_session", client.pause_session)
    p._call("start_session", client.start_session)
    qtbot.waitUntil(lambda: p.runner.pending == 0, timeout=10000)
    p._estop_clicked()
    qtbot.waitUntil(lambda: p.runner.pending == 0 and p.estop_runner.pending == 0 and w.runner.pending == 0,
                    timeout=10000)
    qtbot.waitUntil(lambda: "NOT-HALT: Arm angehalten, Sitzung pausiert" in p.log.toPlainText(), timeout=10000)
    log = p.log.toPlainText()
    assert "abgelehnt" in log and "korrigiert" not in log
    assert "Treffer markieren: Durchgang 1, Bewegung 2: Treffer markiert" in log
    assert "daneben (Simulation, 0,184 m vom Loch)" in p.outcome_labels[0].text()
    for x in (p, w):
        assert german_problems(strings(x), data=[str(s.journal.path)]) == []


def test_experimenter_panel_with_an_arm_error_and_the_stop_question(qtbot, settings, desks):
    # the real learner slows the pairs at the joints' limits (speed 1.8 from the start): a speed note
    desk = desks(participant="P07", group=2, learners=real_learners(), speed_default=1.8)
    desk.to_trial(9, marks=lambda k: (True, None))
    desk.arm.fail_next = "tracking error 6.1 deg on joint 2"
    assert desk.session.replay(1).ok                  # the arm faults: the session pauses and says why
    desk.wait(lambda st: st.phase == Phase.PAUSED)
    fake = desk.client
    p = ExperimenterPanel(fake, settings=settings)
    qtbot.addWidget(p)
    p.show()
    settle_window(p, desk)
    assert p.state.marks[:8] == ((True, None),) * 8 and p.state.speed_note
    p.select_past(3, 2)
    assert german_problems(strings(p), data=[str(desk.session.journal.path)]) == []
    assert p.error_label.text() == ("Letzter Fehler: Bewegung 1 wurde nicht zu Ende ausgeführt "
                                    "(Einzelheiten im Protokoll)")
    assert "tracking error" in p.error_label.toolTip()      # the English detail, off the screen
    seen = []

    def answer():
        box = QApplication.activeModalWidget()
        if not isinstance(box, QMessageBox):
            QTimer.singleShot(20, answer)
            return
        seen.extend(strings(box))
        [b for b in box.buttons() if b.text() == "Nein, weiter"][0].click()
    QTimer.singleShot(20, answer)
    p._stop_clicked()
    assert "Ja, beenden" in seen and "Nein, weiter" in seen
    assert german_problems(seen) == []


def test_start_dialog_in_german(qtbot, settings, tmp_path):
    d = StartDialog(tmp_path, settings=settings)
    qtbot.addWidget(d)
    d.show()
    for pid in ("", "-rf", "P07"):
        d.pid.setText(pid)
        assert german_problems(strings(d)) == [], pid

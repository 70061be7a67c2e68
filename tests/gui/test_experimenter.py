"""The experimenter panel against a real session (study/desk.py)."""
from PyQt5.QtCore import Qt

from jaco_teach.gui.experimenter import ExperimenterPanel
from jaco_teach.study.desk import ScriptedJudge
from jaco_teach.study.interface import Outcome, Phase


def make_panel(qtbot, client, answer=True):
    asked = []

    def confirm(question):
        asked.append(question)
        return answer
    p = ExperimenterPanel(client, confirm=confirm)
    qtbot.addWidget(p)
    p.show()
    qtbot.waitExposed(p)
    if client.state() is not None:
        qtbot.waitUntil(lambda: p.state is not None)         # the first state has arrived
    return p, asked


def names(client):
    return client.names()


def test_session_controls_progress_and_journal(qtbot, desks):
    desk = desks(participant="P07", group=2, n_trials=40, start=False)
    fake = desk.client
    p, asked = make_panel(qtbot, fake)
    assert p.participant_value.text() == "P07"
    assert p.group_value.text() == "2 (alle Meta-Modalitäten)"
    assert p.journal_value.text() == str(desk.session.journal.path)
    assert p.phase_value.text() == "Durchgang 0 von 40: nicht gestartet"
    assert p.start.isEnabled() and not p.pause.isEnabled() and not p.hit_buttons[0].isEnabled()

    qtbot.mouseClick(p.start, Qt.LeftButton)
    qtbot.waitUntil(lambda: p.state.phase == Phase.AWAITING_FEEDBACK)
    assert p.phase_value.text() == "Durchgang 1 von 40: wartet auf Rückmeldung"
    assert p.progress.maximum() == 40 and p.progress.value() == 0

    # Hit / miss per movement.
    qtbot.mouseClick(p.hit_buttons[0], Qt.LeftButton)
    qtbot.mouseClick(p.miss_buttons[1], Qt.LeftButton)
    qtbot.waitUntil(lambda: p.state.outcomes[1] is not None)
    # each mark names the trial its row shows
    assert [a for n, a in fake.calls if n == "mark_hit"] == [(1, True, 1), (2, False, 1)]
    assert p.marks_box.title() == "Treffer markieren: Durchgang 1"
    assert p.outcome_labels[0].text() == "Treffer (von Hand)"
    assert p.outcome_labels[1].text() == "daneben (von Hand)"

    # Pause, then resume through the same start button.
    qtbot.mouseClick(p.pause, Qt.LeftButton)
    qtbot.waitUntil(lambda: p.state.phase == Phase.PAUSED)
    assert p.start.text() == "Fortsetzen" and not p.pause.isEnabled()
    qtbot.mouseClick(p.start, Qt.LeftButton)
    qtbot.waitUntil(lambda: p.state.phase == Phase.AWAITING_FEEDBACK)

    # Stop asks first.
    qtbot.mouseClick(p.stop, Qt.LeftButton)
    qtbot.waitUntil(lambda: p.state.phase == Phase.FINISHED)
    assert len(asked) == 1 and "beenden" in asked[0]
    assert names(fake) == ["start_session", "mark_hit", "mark_hit", "pause_session", "start_session",
                           "stop_session"]
    assert "beendet" in p.phase_value.text()


def test_stop_not_confirmed_sends_nothing(qtbot, desks):
    fake = desks(group=1).client
    p, asked = make_panel(qtbot, fake, answer=False)
    qtbot.mouseClick(p.stop, Qt.LeftButton)
    assert asked and "stop_session" not in names(fake)


def test_simulated_outcome_and_hits_are_shown(qtbot, desks):
    miss, hit = Outcome(False, 0.3, (1.0, 0.2), "sim"), Outcome(True, 0.021, (1.2, 0.1), "sim")
    # trials 1..4 with two hits, then trial 5: movement 1 a hit, movement 2 one the judge cannot tell
    judge = ScriptedJudge([hit, miss, miss, miss, miss, hit, miss, miss, hit, None])
    desk = desks(group=2, judge=judge)
    desk.to_trial(5)
    fake = desk.client
    p, _ = make_panel(qtbot, fake)
    assert p.outcome_labels[0].text() == "Treffer (Simulation, 0,021 m vom Loch)"   # German decimal comma
    assert p.outcome_labels[1].text() == "noch kein Ergebnis"
    assert p.hits_value.text() == "Treffer bisher: 3"
    assert p.progress.value() == 4
    assert p.mode_value.text() == "simuliert (Minigolf-Modell bewertet)"


def test_refusal_is_logged_and_shown(qtbot, desks):
    fake = desks(group=1, start=False).client
    p, _ = make_panel(qtbot, fake)
    p._mark(1, True)     # not allowed before the session starts
    qtbot.waitUntil(lambda: p.error_label.isVisible())
    want = "Treffer markieren abgelehnt: „Treffer markieren“ ist jetzt nicht möglich (Phase: nicht gestartet)"
    qtbot.waitUntil(lambda: want in p.log.toPlainText())
    # The label says it as the reply ("... abgelehnt: ...") or, when the session's state with its
    # last_error arrives after the reply, as "Letzter Fehler: ..." (the two travel apart, as over ROS).
    assert p.error_label.text() in (want, "Letzter Fehler: „Treffer markieren“ ist jetzt nicht möglich "
                                          "(Phase: nicht gestartet)")


def test_emergency_stop_is_not_queued_behind_a_hanging_call(qtbot, desks):
    fake = desks(group=2).client
    gate = fake.hold("mark_hit")        # a node stuck in a service call until released
    p, _ = make_panel(qtbot, fake)
    qtbot.mouseClick(p.hit_buttons[0], Qt.LeftButton)
    qtbot.waitUntil(gate.entered.is_set)
    assert p.estop.isEnabled()
    p.estop.setFocus()
    qtbot.keyClick(p.estop, Qt.Key_Space)
    qtbot.waitUntil(lambda: "emergency_stop" in names(fake))
    qtbot.waitUntil(lambda: p.state.phase == Phase.PAUSED)
    assert p.runner.pending == 1          # the mark is still waiting
    gate.release.set()
    qtbot.waitUntil(lambda: p.runner.pending == 0)


def test_emergency_stop_enabled_before_any_state(qtbot, desks):
    fake = desks(group=1, start=False, silent=True).client     # a node that has not published yet
    p, _ = make_panel(qtbot, fake)
    assert p.state is None and p.estop.isEnabled() and not p.start.isEnabled()
    qtbot.mouseClick(p.estop, Qt.LeftButton)
    qtbot.waitUntil(lambda: "emergency_stop" in names(fake))


def test_escape_triggers_the_emergency_stop(qtbot, desks):
    fake = desks(group=2).client
    p, _ = make_panel(qtbot, fake)
    with qtbot.waitActive(p):
        p.activateWindow()
    qtbot.keyClick(p, Qt.Key_Escape)
    qtbot.waitUntil(lambda: "emergency_stop" in names(fake))
    qtbot.waitUntil(lambda: p.state.phase == Phase.PAUSED)
    assert "NOT-HALT ausgelöst" in p.log.toPlainText()


def test_mark_rows_only_for_movements_that_were_shown(qtbot, desks):
    desk = desks(group=2, start=False)
    desk.arm.hold()                     # the arm moves until the test lets each movement go
    desk.start(wait=False)
    desk.playing(1)
    p, _ = make_panel(qtbot, desk.client)
    assert p.state.phase == Phase.EXECUTING_1 and p.state.shown == (False, False)
    assert not p.hit_buttons[0].isEnabled() and not p.hit_buttons[1].isEnabled()
    assert p.outcome_labels[1].text() == "noch nicht gezeigt"
    desk.arm.release()                  # movement 1 has been shown; movement 2 is moving
    desk.playing(2)
    qtbot.waitUntil(lambda: p.hit_buttons[0].isEnabled())
    assert not p.hit_buttons[1].isEnabled()


def test_a_past_trial_is_corrected_from_the_table(qtbot, desks):
    desk = desks(group=2)
    desk.to_trial(3, marks=lambda k: {1: (True, False), 2: (False, None)}[k])
    fake = desk.client
    p, _ = make_panel(qtbot, fake)
    assert p.past.rowCount() == 2                            # trials 1 and 2; 3 is the current one
    assert [p.past.item(0, c).text() for c in range(3)] == ["2", "Daneben", "–"]
    assert not p.fix_hit.isEnabled()
    p.select_past(1, 2)
    assert p.fix_label.text() == "Durchgang 1, Bewegung 2" and p.fix_hit.isEnabled()
    with qtbot.waitSignal(p.reply_shown, timeout=5000) as sig:
        qtbot.mouseClick(p.fix_hit, Qt.LeftButton)
    assert [a for n, a in fake.calls if n == "mark_hit"] == [(2, True, 1)]
    assert sig.args == ["Treffer markieren: Durchgang 1, Bewegung 2: korrigiert auf Treffer (vorher daneben)", True]
    qtbot.waitUntil(lambda: p.past.item(1, 2).text() == "Treffer")


def test_the_stop_question_is_german_with_german_buttons(qtbot, desks):
    from PyQt5.QtCore import QTimer
    from PyQt5.QtWidgets import QApplication, QMessageBox
    fake = desks(group=1).client
    p = ExperimenterPanel(fake)
    qtbot.addWidget(p)
    p.show()
    seen = []

    def answer():
        box = QApplication.activeModalWidget()
        if not isinstance(box, QMessageBox):
            QTimer.singleShot(20, answer)
            return
        seen.extend(b.text() for b in box.buttons())
        seen.append(box.text())
        box.buttons()[[b.text() for b in box.buttons()].index("Nein, weiter")].click()
    QTimer.singleShot(20, answer)
    p._stop_clicked()
    assert seen[:2] == ["Ja, beenden", "Nein, weiter"] and "wirklich beenden" in seen[2]
    assert "stop_session" not in names(fake)

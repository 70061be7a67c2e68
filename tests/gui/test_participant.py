"""The participant window clicked through against a real session (study/desk.py; pytest-qt, offscreen)."""
import threading

import pytest
from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QCheckBox, QPushButton, QSlider

from jaco_teach.gui.participant import preference_of
from jaco_teach.study.desk import FullDisk
from jaco_teach.study.fakes import FakeLearnerFactory
from jaco_teach.study.interface import Group, Phase


def calls_named(client, name):
    return client.named(name)


def click(qtbot, button):
    assert button.isEnabled(), f"{button.objectName()} ({button.text()}) is disabled"
    qtbot.mouseClick(button, Qt.LeftButton)


def wait_idle(qtbot, w):
    qtbot.waitUntil(lambda: w.runner.pending == 0, timeout=5000)


def wait_shown(qtbot, w):
    """Until the session (having shown a movement again) awaits feedback and the window knows it."""
    qtbot.waitUntil(lambda: w.state.phase == Phase.AWAITING_FEEDBACK and w.submit.isEnabled(), timeout=5000)


def test_preference_of_covers_all_four():
    assert [preference_of(a, b) for a, b in ((0, 0), (1, 0), (0, 1), (1, 1))] == \
        ["none", "first", "second", "both"]


def test_group1_full_trial(qtbot, desks, participant):
    desk = desks(group=1, start=False)
    fake = desk.client
    w = participant(fake, Group.PREFERENCE_ONLY)
    p1, p2 = w.panels
    desk.arm.hold()                   # each movement waits on the arm until the test lets it go
    desk.start(wait=False)

    # The arm shows movement 1: nothing can be pressed, panel 1 says it is playing.
    desk.playing(1)
    qtbot.waitUntil(lambda: w.state.phase == Phase.EXECUTING_1)
    assert w.trial_label.text() == "Durchgang 1 von 40"
    assert p1.title.text() == "Bewegung 1" and p2.title.text() == "Bewegung 2"
    assert not any(b.isEnabled() for b in (p1.replay, p1.heart, p2.replay, p2.heart, w.submit))
    assert p1.property("playing") is True and p2.property("playing") is False
    assert "wird gezeigt" in p1.playing_label.text() and p2.playing_label.text() == ""
    desk.arm.release()
    qtbot.waitUntil(lambda: p2.property("playing") is True)
    assert p1.property("playing") is False
    desk.arm.hold(False)
    qtbot.waitUntil(lambda: w.submit.isEnabled())

    # Replay movement 2, heart both (either or both may be hearted), then submit.
    click(qtbot, p2.replay)
    wait_idle(qtbot, w)
    assert calls_named(fake, "replay") == [(2,)]
    wait_shown(qtbot, w)                 # the arm showed movement 2 again
    click(qtbot, p1.heart)
    click(qtbot, p2.heart)
    assert p1.hearted and p2.hearted and p1.heart.text().startswith("\u2665")
    click(qtbot, w.submit)
    wait_idle(qtbot, w)
    assert calls_named(fake, "submit_feedback") == [("both", (False, False), (False, False), (False, False))]
    # Hearts were journaled as they were clicked.
    assert [a for a in calls_named(fake, "record_control")] == [("heart", [True, False]), ("heart", [True, True])]
    # Next pair: trial 2, hearts cleared, no error shown.
    qtbot.waitUntil(lambda: w.trial_label.text() == "Durchgang 2 von 40")
    assert not p1.hearted and not p2.hearted
    assert w.error_label.isHidden()


def test_group1_shows_no_meta_modality_control(qtbot, desks, participant):
    w = participant(desks(group=1).client, Group.PREFERENCE_ONLY)
    assert w.findChildren(QSlider) == []
    assert w.findChildren(QCheckBox) == []
    names = {b.objectName() for b in w.findChildren(QPushButton)}
    assert names == {"replay1", "heart", "replay2", "submit"}
    assert w.central is None and w.demonstration is None and w.load_fallback is None
    texts = " ".join(b.text() for b in w.findChildren(QPushButton))
    for word in ("Fallback", "Demonstration", "Führung", "Korrektur"):
        assert word not in texts


def test_group2_full_trial(qtbot, desks, participant):
    fake = desks(group=2).client
    w = participant(fake, Group.META_MODALITIES)
    p1, p2 = w.panels
    c = w.central
    assert w.load_fallback is not None and not w.load_fallback.isEnabled()   # nothing saved yet

    # Exploration one level up by keyboard, speed one step down.
    c.exploration.setFocus()
    qtbot.keyClick(c.exploration, Qt.Key_Right)
    qtbot.waitUntil(lambda: calls_named(fake, "set_exploration") == [(3,)])   # once the key rests
    wait_idle(qtbot, w)
    assert fake.state().exploration == 3 and "Stufe 4 von 5" in c.exploration_value.text()
    c.speed.setFocus()
    qtbot.keyClick(c.speed, Qt.Key_Left)
    qtbot.waitUntil(lambda: len(calls_named(fake, "set_speed")) == 1)
    wait_idle(qtbot, w)
    assert calls_named(fake, "set_speed") == [(pytest.approx(0.9),)]
    assert fake.state().speed == pytest.approx(0.9)

    # Marks follow the heart: guidance and fallback need it, correction needs it off.
    g1, f1, c2 = p1.marks["guidance"], p1.marks["save_fallback"], p2.marks["correction"]
    assert not g1.isEnabled() and not f1.isEnabled() and c2.isEnabled()
    click(qtbot, p1.heart)
    assert g1.isEnabled() and f1.isEnabled() and not p1.marks["correction"].isEnabled()
    g1.click()
    f1.click()
    c2.click()
    click(qtbot, w.submit)
    wait_idle(qtbot, w)
    assert calls_named(fake, "submit_feedback") == [("first", (True, False), (False, True), (True, False))]
    qtbot.waitUntil(lambda: fake.state().trial == 2)
    qtbot.waitUntil(lambda: w.load_fallback.isEnabled())     # a fallback exists now
    assert not g1.isChecked() and not c2.isChecked()

    # Demonstration: start, then stop (same button), then load the fallback. The session replaces the
    # pair of the current trial with one drawn from the demonstration (then from the fallback): the
    # trial stays 2, with a new pair each time.
    shown = fake.state().pair_id
    click(qtbot, w.demonstration)
    qtbot.waitUntil(lambda: w.state.phase == Phase.DEMONSTRATING)
    assert w.demonstration.text() == "Demonstration beenden"
    assert not w.submit.isEnabled() and not p1.heart.isEnabled() and not c.speed.isEnabled()
    qtbot.waitUntil(lambda: w.demonstration.isEnabled())
    click(qtbot, w.demonstration)
    qtbot.waitUntil(lambda: w.state.phase == Phase.AWAITING_FEEDBACK and w.state.pair_id != shown)
    assert w.demonstration.text() == "Demonstration starten"
    assert w.trial_label.text() == "Durchgang 2 von 40"
    shown = w.state.pair_id
    qtbot.waitUntil(lambda: w.load_fallback.isEnabled())
    click(qtbot, w.load_fallback)
    wait_idle(qtbot, w)
    assert [n for n, _ in fake.calls if n not in ("record_control",)][-3:] == \
        ["start_demonstration", "stop_demonstration", "load_fallback"]
    qtbot.waitUntil(lambda: w.state.phase == Phase.AWAITING_FEEDBACK and w.state.pair_id != shown)
    assert w.trial_label.text() == "Durchgang 2 von 40"


def test_unhearting_clears_guidance_and_it_is_recorded(qtbot, desks, participant):
    fake = desks(group=2).client
    w = participant(fake, 2)
    p1 = w.panels[0]
    click(qtbot, p1.heart)
    p1.marks["guidance"].click()
    click(qtbot, p1.heart)            # heart off again
    wait_idle(qtbot, w)
    assert not p1.marks["guidance"].isChecked() and not p1.marks["guidance"].isEnabled()
    rec = calls_named(fake, "record_control")
    assert rec == [("heart", [True, False]), ("guidance", [True, False]), ("heart", [False, False]),
                   ("guidance", [False, False])]


def test_refused_call_shows_its_message(qtbot, desks, participant):
    """The session refuses the feedback because its journal's disk is full (the feedback's line)."""
    disk = FullDisk(only=b'"type":"feedback"')
    desk = desks(group=2, disk=disk)
    disk.full = True
    fake = desk.client
    w = participant(fake, 2)
    click(qtbot, w.panels[1].heart)
    with qtbot.waitSignal(w.reply_shown, timeout=5000,
                          check_params_cb=lambda text, ok: not ok and "Journal" in text):
        click(qtbot, w.submit)
    assert w.error_label.isVisible()
    # In German, the technical detail (English, from the OS) in the tooltip only
    assert w.error_label.text() == ("Nicht möglich: Nicht gespeichert, nichts geändert: das Journal ließ sich "
                                    "nicht schreiben (Einzelheiten im Protokoll). Bitte Speicherplatz freigeben "
                                    "und erneut versuchen.")
    assert "No space left on device" in w.error_label.toolTip()
    # Nothing changed: still trial 1, the heart is kept so the participant can try again.
    assert w.trial_label.text() == "Durchgang 1 von 40" and w.panels[1].hearted
    assert not [e for e in desk.session.journal.events if e["type"] == "feedback"]
    # The next accepted command clears the message.
    click(qtbot, w.panels[0].replay)
    qtbot.waitUntil(lambda: w.error_label.isHidden())


def test_phase_refusal_from_the_real_rules_is_shown(qtbot, desks, participant):
    """A command the session refuses by its own rules reaches the screen (no fallback saved yet)."""
    fake = desks(group=2).client
    w = participant(fake, 2)
    assert fake.state().n_fallbacks == 0
    w._load_fallback_clicked()       # the button is disabled; call the handler as a stale click would
    qtbot.waitUntil(lambda: w.error_label.isVisible())
    assert w.error_label.text() == "Nicht möglich: Es ist noch keine Fallback-Bewegung gespeichert"


def test_exception_in_a_call_is_shown_not_swallowed(qtbot, desks, participant):
    client = desks(group=1).client
    client.fail("replay", ConnectionError("service /teach/replay is not available"))   # the node is gone
    w = participant(client, 1)
    click(qtbot, w.panels[0].replay)
    qtbot.waitUntil(lambda: w.error_label.isVisible())
    assert w.error_label.text() == "Keine Antwort vom Lehrsystem. Bitte die Versuchsleitung rufen."
    assert "ConnectionError" in w.error_label.toolTip() and "/teach/replay" in w.error_label.toolTip()
    assert w.runner.pending == 0 and w.submit.isEnabled()


def test_clamped_speed_shows_a_note_and_the_speed_in_force(qtbot, desks, participant):
    # the learner clamps speeds above 1.42 (as the real one does at a joint velocity limit)
    fake = desks(group=2, learners=FakeLearnerFactory(speed_cap=1.42)).client
    w = participant(fake, 2)
    s = w.central.speed
    assert w.notice_label.isHidden()
    s.setFocus()
    for _ in range(6):                  # 1.0 -> 1.6 in six arrow steps
        qtbot.keyClick(s, Qt.Key_Right)
    qtbot.waitUntil(lambda: w.notice_label.isVisible())
    # Six quick presses are one request, sent when the keys rest (not six journaled ones).
    assert calls_named(fake, "set_speed") == [(pytest.approx(1.6),)]
    # One short sentence for the participant (the learner's English note is the experimenter's).
    assert w.notice_label.text() == ("Der Roboter fährt langsamer als gewünscht: schneller geht es bei diesen "
                                     "Bewegungen nicht.")
    # The slider keeps the speed asked for; beside it the speed in force (German number format).
    assert w.central.speed_value.text() == "1,60 × Normaltempo"
    assert w.central.speed_effective.text() == "tatsächlich etwa 1,42 ×"
    # Back below the limit: the note goes away; six notches down from 1.6 is 1.0.
    for _ in range(6):
        qtbot.keyClick(s, Qt.Key_Left)
    qtbot.waitUntil(lambda: w.notice_label.isHidden())
    assert w.central.speed_value.text() == "1,00 × Normaltempo"
    assert fake.state().speed == pytest.approx(1.0)


def test_a_settling_speed_is_sent_before_the_feedback(qtbot, desks, participant):
    fake = desks(group=2).client
    w = participant(fake, 2)
    w.central.speed.setFocus()
    qtbot.keyClick(w.central.speed, Qt.Key_Right)
    click(qtbot, w.submit)                     # at once, before the slider's value was sent
    wait_idle(qtbot, w)
    qtbot.waitUntil(lambda: any(n == "submit_feedback" for n, _ in fake.calls))
    order = [n for n, _ in fake.calls if n in ("set_speed", "submit_feedback")]
    assert order == ["set_speed", "submit_feedback"]


def test_a_refused_speed_puts_the_slider_back(qtbot, desks, participant):
    fake = desks(group=2, speed_max=1.5).client     # the node accepts less than the window may offer
    w = participant(fake, 2)
    w._set_speed(1.8)
    qtbot.waitUntil(lambda: w.error_label.isVisible())
    assert w.error_label.text() == "Nicht möglich: Geschwindigkeit 1,8 liegt außerhalb von 0,5 bis 1,5"
    assert w.central.speed_value.text() == "1,00 × Normaltempo"


def test_a_slow_call_does_not_block_the_event_loop(qtbot, desks, participant):
    fake = desks(group=1).client
    gate = fake.hold("submit_feedback")      # a node busy writing its journal: the call waits
    w = participant(fake, 1)
    click(qtbot, w.submit)
    qtbot.waitUntil(gate.entered.is_set, timeout=5000)
    # While the call hangs, the GUI keeps processing events and refuses a second submit.
    assert not w.submit.isEnabled()
    click(qtbot, w.panels[0].heart)
    assert w.panels[0].hearted
    gate.release.set()
    qtbot.waitUntil(lambda: w.runner.pending == 0, timeout=5000)
    assert len(calls_named(fake, "submit_feedback")) == 1
    qtbot.waitUntil(lambda: w.trial_label.text() == "Durchgang 2 von 40")


def test_state_from_another_thread_reaches_the_widgets(qtbot, desks, participant):
    desk = desks(group=1)
    w = participant(desk.client, 1)
    t = threading.Thread(target=desk.session.pause_session)    # the experimenter's pause, from its thread
    t.start()
    t.join()
    qtbot.waitUntil(lambda: w.status_label.text() == "Pause. Bitte warten.")
    assert not w.submit.isEnabled()


def test_group_mismatch_is_shown(qtbot, desks, participant):
    w = participant(desks(group=2).client, 1)
    assert w.error_label.isVisible() and "Gruppe 1" in w.error_label.text() and "Gruppe 2" in w.error_label.text()


def test_finished_session(qtbot, desks, participant):
    fake = desks(group=1, n_trials=1).client
    w = participant(fake, 1)
    click(qtbot, w.submit)
    qtbot.waitUntil(lambda: w.state.phase == Phase.FINISHED)
    assert w.status_label.text() == "Die Sitzung ist zu Ende."
    assert w.trial_label.text() == "Durchgang 1 von 1"
    # the end screen fills the window: no greyed-out trial screen behind a small line
    assert w.pages.currentWidget().widget() is w.end_page and w.end_page.isVisible()
    assert w.end_page.title.text() == "Geschafft! Vielen Dank für Ihre Teilnahme."
    assert not w.submit.isVisible()

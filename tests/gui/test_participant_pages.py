"""The participant window around the trials: instructions, end screen, the notices a participant
reads (demonstration not used, waiting for the marks, pause) and the emergency stop from this window."""
import numpy as np
from PyQt5.QtCore import Qt

from jaco_teach.study.interface import Phase


def test_instructions_before_the_start_say_what_the_group_has(qtbot, desks, participant):
    for group, has_marks in ((1, False), (2, True)):
        fake = desks(participant="P07", group=group, start=False).client
        w = participant(fake, group)
        assert w.pages.currentWidget().widget() is w.instructions and w.instructions.isVisible()
        body = w.instructions.body.text()
        assert "keine, eine oder beide" in body          # none and both are valid, said on screen
        assert ("Führung" in body) == has_marks and ("Erkundung" in body) == has_marks
        assert "40 Durchgänge" in body
        assert not w.submit.isVisible()
        fake.start_session()
        qtbot.waitUntil(lambda: w.pages.currentIndex() == 1)
        assert w.submit.isVisible()


def test_submit_waits_for_the_marks_and_says_so(qtbot, desks, participant):
    # with the real arm the experimenter marks by hand: the submit waits for both marks
    desk = desks(group=1, submit_waits_for_marks=True)
    fake = desk.client
    w = participant(fake, 1)
    assert fake.state().marks_missing == (1, 2)
    qtbot.waitUntil(lambda: w.info_label.isVisible())
    assert "Versuchsleitung trägt noch ein" in w.info_label.text()
    assert not w.submit.isEnabled() and w.panels[0].heart.isEnabled()   # hearts may be set meanwhile
    assert desk.session.mark_hit(1, True).ok and desk.session.mark_hit(2, False).ok
    qtbot.waitUntil(lambda: w.submit.isEnabled())
    assert w.info_label.isHidden()


def test_pause_is_said_to_the_participant(qtbot, desks, participant):
    fake = desks(group=2).client
    w = participant(fake, 2)
    fake.pause_session()
    qtbot.waitUntil(lambda: w.info_label.isVisible())
    assert w.info_label.text() == "Kurze Pause: die Versuchsleitung macht gleich weiter."


def test_a_demonstration_not_used_is_told_to_the_participant(qtbot, desks, participant):
    """A real session whose learner declines the recording (too short): the participant reads it."""
    short = (np.array([0.0]), np.zeros((1, 6)))     # one sample: the learner needs two or more
    desk = desks(participant="P11", group=2, n_trials=3, seed=2, demo_recording=short, start=False)
    client = desk.client
    w = participant(client, 2)
    desk.start()
    qtbot.waitUntil(lambda: w.state is not None and w.state.phase == Phase.AWAITING_FEEDBACK, timeout=10000)
    qtbot.mouseClick(w.demonstration, Qt.LeftButton)
    qtbot.waitUntil(lambda: w.state.phase == Phase.DEMONSTRATING, timeout=10000)
    qtbot.waitUntil(lambda: w.demonstration.isEnabled(), timeout=10000)
    qtbot.mouseClick(w.demonstration, Qt.LeftButton)
    qtbot.waitUntil(lambda: w.info_label.isVisible(), timeout=10000)
    assert w.info_label.text().startswith("Ihre Vorführung wurde nicht übernommen.")
    assert w.state.phase == Phase.AWAITING_FEEDBACK
    # the next accepted command (a replay) takes the notice away
    qtbot.mouseClick(w.panels[0].replay, Qt.LeftButton)
    qtbot.waitUntil(lambda: w.info_label.isHidden(), timeout=10000)


def test_escape_in_the_participant_window_stops_the_arm(qtbot, desks, participant):
    fake = desks(group=1).client
    w = participant(fake, 1)
    with qtbot.waitActive(w):
        w.activateWindow()
    qtbot.keyClick(w, Qt.Key_Escape)
    qtbot.waitUntil(lambda: any(n == "emergency_stop" for n, _ in fake.calls))
    qtbot.waitUntil(lambda: w.state.phase == Phase.PAUSED)

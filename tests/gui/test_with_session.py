"""A participant's trial on screen lands in the real session's journal (study/desk.py: the FakeLearner,
the kinematic arm on a simulated clock), started from the experimenter panel as in the lab."""
import pytest
from PyQt5.QtCore import Qt

from jaco_teach.gui.experimenter import ExperimenterPanel
from jaco_teach.study.interface import Group, Outcome, Phase
from jaco_teach.study.journal import read_events


def toy_judge(t, q):
    end = float(q[-1, 0])
    return Outcome(hit=end > 0, distance=abs(end), rest=(end, 0.0))


@pytest.fixture
def session_client(desks):
    def make(group):
        d = desks(participant="P09", group=group, n_trials=3, seed=3, judge=toy_judge, start=False)
        return d.session, d.client
    return make


def awaiting(w, trial):
    return lambda: w.state is not None and w.state.phase == Phase.AWAITING_FEEDBACK and w.state.trial == trial


def start(qtbot, client):
    panel = ExperimenterPanel(client, confirm=lambda q: True)
    qtbot.addWidget(panel)
    panel.show()
    qtbot.waitUntil(lambda: panel.start.isEnabled())
    qtbot.mouseClick(panel.start, Qt.LeftButton)
    return panel


def test_group2_trial_lands_in_the_journal(qtbot, session_client, participant):
    session, client = session_client(2)
    w = participant(client, Group.META_MODALITIES)
    panel = start(qtbot, client)
    qtbot.waitUntil(awaiting(w, 1), timeout=10000)
    # The judge's verdict is shown. The panel is a subscriber of its own: its copy of the state may come
    # after the participant window's, so wait for it rather than assume it.
    qtbot.waitUntil(lambda: panel.outcome_labels[0].text().endswith("m vom Loch)"), timeout=10000)
    p1, p2 = w.panels
    qtbot.mouseClick(p1.heart, Qt.LeftButton)
    p1.marks["guidance"].click()
    p2.marks["correction"].click()
    # Ask for 1.8x: the learner caps at 1.5 and the window says so.
    w.central.speed.setFocus()
    for _ in range(8):
        qtbot.keyClick(w.central.speed, Qt.Key_Right)
    qtbot.waitUntil(lambda: w.runner.pending == 0, timeout=10000)
    qtbot.waitUntil(lambda: w.notice_label.isVisible(), timeout=10000)
    # One short sentence for the participant; the numbers are on the experimenter's panel.
    assert w.notice_label.text() == ("Der Roboter fährt langsamer als gewünscht: schneller geht es bei "
                                     "diesen Bewegungen nicht.")
    qtbot.waitUntil(lambda: panel.speed_label.isVisible(), timeout=10000)
    assert "auf 1,50 × begrenzt" in panel.speed_label.text()
    # The slider shows the speed asked for, and beside it the speed in effect.
    shown = f"{session.state().speed:.2f}".replace(".", ",") + " × Normaltempo"
    assert w.central.speed_value.text() == shown
    assert w.central.speed_effective.text() == "tatsächlich etwa 1,50 ×"
    qtbot.mouseClick(w.submit, Qt.LeftButton)
    qtbot.waitUntil(awaiting(w, 2), timeout=10000)
    assert not p1.hearted and not p1.mark("guidance")
    ev = read_events(session.journal.path)
    fb = [e for e in ev if e["type"] == "feedback"]
    assert len(fb) == 1 and fb[0]["preference"] == "first"
    assert fb[0]["guidance"] == [True, False] and fb[0]["correction"] == [False, True]
    clicks = [(e["name"], e["value"]) for e in ev if e["type"] == "control" and e.get("clicked")]
    assert clicks[:3] == [("heart", [True, False]), ("guidance", [True, False]), ("correction", [False, True])]
    assert any(e["type"] == "control" and e["name"] == "speed" for e in ev)


def test_group1_trial_and_a_refusal_from_the_session(qtbot, session_client, participant):
    session, client = session_client(1)
    w = participant(client, Group.PREFERENCE_ONLY)
    start(qtbot, client)
    qtbot.waitUntil(awaiting(w, 1), timeout=10000)
    # Group 1 prefers movement 2; then a speed request, which Group 1 may not make, is refused.
    qtbot.mouseClick(w.panels[1].heart, Qt.LeftButton)
    qtbot.mouseClick(w.submit, Qt.LeftButton)
    qtbot.waitUntil(lambda: w.runner.pending == 0, timeout=10000)
    with qtbot.waitSignal(w.reply_shown, timeout=10000, check_params_cb=lambda text, ok: not ok) as sig:
        w._set_speed(1.2)  # Group 1 has no slider; the session must refuse a speed anyway
    assert sig.args[0] == "Nicht möglich: „Geschwindigkeit“ gibt es in Gruppe 1 nicht (nur Präferenz)"
    qtbot.waitUntil(awaiting(w, 2), timeout=10000)
    ev = read_events(session.journal.path)
    assert [e["preference"] for e in ev if e["type"] == "feedback"] == ["second"]
    assert [(e["name"], e["value"]) for e in ev if e["type"] == "control" and e.get("clicked")] == \
        [("heart", [False, True])]

"""Keyboard operation: shortcuts and the focus order, no mouse."""
from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QApplication

from jaco_teach.study.interface import Group


def activate(qtbot, w):
    with qtbot.waitActive(w):
        w.activateWindow()


def test_group1_trial_by_keyboard_shortcuts(qtbot, desks, participant):
    fake = desks(group=1).client
    w = participant(fake, Group.PREFERENCE_ONLY)
    activate(qtbot, w)
    qtbot.keyClick(w, Qt.Key_2)                          # heart movement 2 (animated click)
    qtbot.waitUntil(lambda: w.panels[1].hearted)
    assert not w.panels[0].hearted
    qtbot.keyClick(w, Qt.Key_1, Qt.ControlModifier)      # replay movement 1
    qtbot.waitUntil(lambda: ("replay", (1,)) in fake.calls)
    qtbot.waitUntil(lambda: w.runner.pending == 0)
    qtbot.waitUntil(lambda: w.submit.isEnabled())         # movement 1 has been shown again
    qtbot.keyClick(w, Qt.Key_Return, Qt.ControlModifier)  # submit
    qtbot.waitUntil(lambda: any(n == "submit_feedback" for n, _ in fake.calls))
    assert [a for n, a in fake.calls if n == "submit_feedback"][0][0] == "second"


def test_tab_order_follows_the_screen(qtbot, desks, participant):
    w = participant(desks(group=2).client, Group.META_MODALITIES)
    names = [x.objectName() for x in w.focus_chain]
    assert names == ["replay1", "heart", "guidance1", "correction1", "save_fallback1",
                     "exploration", "speed",
                     "replay2", "heart", "guidance2", "correction2", "save_fallback2",
                     "submit", "demonstration", "load_fallback"]
    activate(qtbot, w)
    w.panels[0].replay.setFocus()
    seen = [QApplication.focusWidget()]
    for _ in range(4):
        qtbot.keyClick(QApplication.focusWidget(), Qt.Key_Tab)
        seen.append(QApplication.focusWidget())
    # Disabled widgets (guidance and fallback without a heart) are skipped by Tab.
    assert [x.objectName() for x in seen] == ["replay1", "heart", "correction1", "exploration", "speed"]


def test_space_toggles_the_focused_heart_and_mark(qtbot, desks, participant):
    fake = desks(group=2).client
    w = participant(fake, Group.META_MODALITIES)
    activate(qtbot, w)
    p1 = w.panels[0]
    p1.heart.setFocus()
    qtbot.keyClick(p1.heart, Qt.Key_Space)
    assert p1.hearted
    p1.marks["guidance"].setFocus()
    qtbot.keyClick(p1.marks["guidance"], Qt.Key_Space)
    assert p1.mark("guidance")


def test_shortcut_of_a_disabled_control_does_nothing(qtbot, desks, participant):
    from jaco_teach.study.interface import Phase
    desk = desks(group=1)
    fake = desk.client
    w = participant(fake, 1)
    desk.arm.hold()                        # the arm shows movement 1 again and stays on it
    assert desk.session.replay(1).ok
    desk.playing(1)
    qtbot.waitUntil(lambda: w.state.phase == Phase.EXECUTING_1 and not w.submit.isEnabled())
    activate(qtbot, w)
    qtbot.keyClick(w, Qt.Key_1)
    qtbot.keyClick(w, Qt.Key_Return, Qt.ControlModifier)
    qtbot.wait(300)     # longer than a shortcut's animated click (100 ms)
    assert not w.panels[0].hearted
    assert not any(n == "submit_feedback" for n, _ in fake.calls)

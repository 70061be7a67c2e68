"""Both windows at 1024x600, 1366x768 and 1920x1080, both groups, both languages, every notice shown:
measured on the real widgets' geometry, no two visible controls overlap, each fits in the window and
is not squeezed below its size; only the 1024x600 screen may scroll (vertically), and NOT-HALT, the
experimenter's session buttons and the participant's Absenden are always on screen."""
import pytest
from PyQt5.QtCore import QRect, QSize
from PyQt5.QtWidgets import QPushButton, QWidget

from jaco_teach.gui.experimenter import ExperimenterPanel
from jaco_teach.gui.fit import layout_problems, rect_in, settle
from jaco_teach.gui.participant import ParticipantWindow
from jaco_teach.gui.app import set_language
from jaco_teach.gui.screenshots import settle_window
from jaco_teach.study.desk import real_learners
from jaco_teach.study.interface import Phase

SIZES = [QSize(1024, 600), QSize(1366, 768), QSize(1920, 1080)]


def drive(desk, name):
    """Bring the real session ``desk`` (started at 2.0x, so the real learner's speed notes are long,
    both movements slowed; the submit waits for hand marks) into the state ``name``, one after the other:
    trial 7 from "playing" on."""
    s = desk.session
    if name == "playing":
        desk.start()
        desk.to_trial(6, marks=lambda k: (True, False))
        s.mark_hit(1, True)
        s.mark_hit(2, True)
        desk.arm.hold()                        # the arm shows movement 1 of trial 7
        assert s.submit_feedback("none").ok
        desk.playing(1)
    elif name == "every notice":
        desk.arm.hold(False)
        desk.awaiting(7)
        assert s.mark_hit(1, False).ok         # the submit waits for the mark of movement 2
    elif name == "paused":
        with desk.freeze_time():               # the arm does not come back while the window is checked
            desk.arm.not_ready = "the link to the arm was lost"
            desk.arm.fail_next = "tracking error 6.1 deg on joint 2"
            assert s.replay(1).ok
            desk.wait(lambda st: st.waiting_for_arm)
            yield
            return
    elif name == "end":
        assert s.stop_session().ok
    yield


PARTICIPANT_STATES = [
    # (name, phase, refusal shown, participant notice code) to check the window in
    ("instructions", Phase.IDLE, "", ""),
    ("playing", Phase.EXECUTING_1, "", ""),
    ("every notice", Phase.AWAITING_FEEDBACK, "load_fallback is not possible in phase awaiting_feedback", ""),
    ("demonstration not used", Phase.AWAITING_FEEDBACK, "speed is not available to group 1 (preference only)",
     "demonstration_not_used"),
    ("paused", Phase.PAUSED, "", ""),
    ("end", Phase.FINISHED, "", ""),
]


@pytest.fixture(params=["de", "en"])
def lang(request, qapp):
    set_language(qapp, request.param)
    yield request.param
    set_language(qapp, "de")


@pytest.mark.parametrize("group", [1, 2])
@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s.width()}x{s.height()}")
def test_participant_window_fits(qtbot, settings, lang, group, size, desks):
    desk = desks(participant="P07", group=group, start=False, learners=real_learners(), speed_default=2.0,
                 submit_waits_for_marks=True)
    w = ParticipantWindow(desk.client, group, settings=settings)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    settle_window(w, desk)
    scale = w.fit_to(size)
    assert w.size() == size
    if size.width() >= 1920:
        assert scale == 1.0                      # the big screen gets the sizes of config/gui.yaml
    scroll_ok = size.height() < 700
    for name, phase, refusal, info in PARTICIPANT_STATES:
        for _ in drive(desk, name):
            settle_window(w, desk)
            assert w.state.phase == phase, name
            w._error_text = f"Nicht möglich: {refusal}" if refusal else ""
            w._info_code = info
            w._apply_state(w.state)
            settle(w)
            if name == "every notice":
                assert w.error_label.isVisible() and w.notice_label.isVisible() and w.info_label.isVisible()
            if name == "paused":
                assert w.state.waiting_for_arm
            found = layout_problems(w, scroll_ok=scroll_ok, must_see=[w.submit])
            assert found == [], f"{lang} group {group} {size.width()}x{size.height()} '{name}' (scale {scale}): {found}"


@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s.width()}x{s.height()}")
def test_experimenter_panel_fits_and_keeps_the_emergency_stop_on_screen(qtbot, settings, lang, size, desks):
    # trial 12 awaiting feedback, its marks missing, a long speed note, the last refusal (a stale click:
    # no fallback saved). (An arm error pauses the session, and the marks wait only while it awaits the
    # feedback: the real session never shows both; the arm error is pictured with the paused window.)
    desk = desks(participant="P07", group=2, learners=real_learners(), speed_default=2.0,
                 submit_waits_for_marks=True)
    desk.to_trial(12, marks=lambda k: (True, False))
    assert not desk.session.load_fallback().ok
    p = ExperimenterPanel(desk.client, settings=settings, confirm=lambda q: False)
    qtbot.addWidget(p)
    p.show()
    qtbot.waitExposed(p)
    settle_window(p, desk)
    assert p.state.last_error and p.state.marks_missing == (1, 2)
    p.fit_to(size)
    must = [p.estop, p.start, p.pause, p.stop, *p.hit_buttons, *p.miss_buttons]
    for w in (p.error_label, p.marks_wait, p.speed_label):
        assert w.isVisible()
    assert layout_problems(p, scroll_ok=True, must_see=must) == []
    # NOT-HALT lies outside the scrolling part: on screen whatever is scrolled
    p.scroll.verticalScrollBar().setValue(p.scroll.verticalScrollBar().maximum())
    settle(p)
    assert p.rect().contains(rect_in(p, p.estop)) and p.estop.isVisible()
    assert p.scroll.isAncestorOf(p.start) and not p.scroll.isAncestorOf(p.estop)
    # then the arm faults on a replay: the session pauses, the panel shows the arm's error
    p.scroll.verticalScrollBar().setValue(0)
    desk.arm.fail_next = "tracking error 6.1 deg on joint 2"
    assert desk.session.replay(1).ok
    desk.wait(lambda st: st.phase == Phase.PAUSED)
    settle_window(p, desk)
    assert p.state.last_error.startswith("movement 1 not completed")
    assert p.error_label.isVisible() and p.speed_label.isVisible()
    assert layout_problems(p, scroll_ok=True, must_see=must) == []


def test_the_checker_sees_an_overlap_and_a_squeezed_button(qtbot):
    """The geometry check itself: two buttons placed on top of each other, one squeezed."""
    win = QWidget()
    qtbot.addWidget(win)
    win.resize(400, 300)
    a, b = QPushButton("Wiederholen", win), QPushButton("Gefällt mir", win)
    win.show()
    a.setGeometry(QRect(10, 10, 200, 60))
    b.setGeometry(QRect(100, 40, 200, 60))
    found = layout_problems(win)
    assert any("overlaps" in f for f in found)
    b.setGeometry(QRect(10, 200, 20, 10))      # far too small for its text
    found = layout_problems(win)
    assert not any("overlaps" in f for f in found) and any("needs" in f for f in found)
    b.setGeometry(QRect(350, 250, 200, 60))    # half outside the window
    assert any("outside the window" in f for f in layout_problems(win))


def test_a_squeezed_layout_is_found(qtbot, settings, desks):
    """Group 2 forced below its size without the fitting: the checker reports it."""
    desk = desks(participant="P07", group=2)
    w = ParticipantWindow(desk.client, 2, settings=settings)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    settle_window(w, desk)
    w.apply_scale(1.0)
    w.resize(QSize(1024, 600))
    settle(w)
    assert layout_problems(w) != []             # at full size the trial screen cannot fit 1024x600


def test_place_opens_on_the_chosen_screen_fullscreen_and_refuses_a_missing_one(qtbot, settings, desks):
    from PyQt5.QtWidgets import QApplication
    from jaco_teach.gui.fit import place
    # The offscreen platform has one 800x600 screen: Group 1's window fits it (Group 2's needs 1024 px).
    desk = desks(participant="P07", group=1)
    w = ParticipantWindow(desk.client, 1, settings=settings)
    qtbot.addWidget(w)
    w.show()
    settle_window(w, desk)
    screen = QApplication.screens()[0]
    place(w, 0, fullscreen=True, fit=w.fit_to)
    qtbot.waitExposed(w)
    assert w.isFullScreen() and w.windowHandle().screen() is screen
    assert w.size() == screen.geometry().size()
    settle(w)
    assert layout_problems(w, scroll_ok=screen.geometry().height() < 700, must_see=[w.submit]) == []
    with pytest.raises(ValueError, match="there is no screen 7"):
        place(w, 7)

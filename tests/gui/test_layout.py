"""Both windows at 1024x600, 1366x768 and 1920x1080, both groups, both languages, every notice shown:
measured on the real widgets' geometry, no two visible controls overlap, each fits in the window and
is not squeezed below its size; only the 1024x600 screen may scroll (vertically), and NOT-HALT, the
experimenter's session buttons and the participant's Absenden are always on screen."""
import pytest
from PyQt5.QtCore import QRect, QSize
from PyQt5.QtWidgets import QPushButton, QWidget

from jaco_teach.gui.experimenter import ExperimenterPanel
from jaco_teach.gui.fit import layout_problems, rect_in
from jaco_teach.gui.participant import ParticipantWindow
from jaco_teach.gui.app import set_language
from jaco_teach.study.interface import FakeTeachClient, Outcome, Phase

SIZES = [QSize(1024, 600), QSize(1366, 768), QSize(1920, 1080)]
NOTE = ("movement 1: speed 2.00 slowed at the velocity limits for 100 % of the movement (mostly joint 4): 1.52 on "
        "average; movement 2: speed 2.00 limited to 1.42: joint 5 velocity limit")


def participant_states(group):
    """(name, state changes, refusal shown, participant notice code) to check the window in."""
    return [
        ("instructions", dict(phase=Phase.IDLE, trial=0, pair_id=-1), "", ""),
        ("playing", dict(phase=Phase.EXECUTING_1, playing=1, speed=2.0, speed_note=NOTE, speed_effective=1.42), "", ""),
        ("every notice", dict(phase=Phase.AWAITING_FEEDBACK, speed=2.0, speed_note=NOTE, speed_effective=1.42,
                              marks_missing=(2,)),
         "load_fallback is not possible in phase awaiting_feedback", ""),
        ("demonstration not used", dict(phase=Phase.AWAITING_FEEDBACK, speed_note=NOTE),
         "speed is not available to group 1 (preference only)", "demonstration_not_used"),
        ("paused", dict(phase=Phase.PAUSED, waiting_for_arm=True), "", ""),
        ("end", dict(phase=Phase.FINISHED, trial=40), "", ""),
    ]


@pytest.fixture(params=["de", "en"])
def lang(request, qapp):
    set_language(qapp, request.param)
    yield request.param
    set_language(qapp, "de")


@pytest.mark.parametrize("group", [1, 2])
@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s.width()}x{s.height()}")
def test_participant_window_fits(qtbot, settings, lang, group, size):
    fake = FakeTeachClient(participant="P07", group=group)
    fake.start_session()
    fake.set_state(trial=7, pair_id=6)
    w = ParticipantWindow(fake, group, settings=settings)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    scale = w.fit_to(size)
    assert w.size() == size
    if size.width() >= 1920:
        assert scale == 1.0                      # the big screen gets the sizes of config/gui.yaml
    scroll_ok = size.height() < 700
    for name, changes, refusal, info in participant_states(group):
        fake.set_state(**{"trial": 7, "pair_id": 6, **changes})
        qtbot.waitUntil(lambda: w.state.phase == changes["phase"])
        w._error_text = f"Nicht möglich: {refusal}" if refusal else ""
        w._info_code = info
        w._apply_state(w.state)
        qtbot.wait(1)
        if name == "every notice":
            assert w.error_label.isVisible() and w.notice_label.isVisible() and w.info_label.isVisible()
        found = layout_problems(w, scroll_ok=scroll_ok, must_see=[w.submit])
        assert found == [], f"{lang} group {group} {size.width()}x{size.height()} '{name}' (scale {scale}): {found}"


@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s.width()}x{s.height()}")
def test_experimenter_panel_fits_and_keeps_the_emergency_stop_on_screen(qtbot, settings, lang, size):
    fake = FakeTeachClient(participant="P07", group=2)
    fake.start_session()
    fake.set_state(trial=12, pair_id=11, phase=Phase.AWAITING_FEEDBACK, speed_note=NOTE, marks_missing=(1, 2),
                   marks=((True, False),) * 12, outcomes=(Outcome(False, 0.184, (1.3, 0.1), "sim"), None),
                   last_error="movement 1 not completed: tracking error 6.1 deg on joint 2",
                   journal_path="/home/lab/.ros/jaco_teach/journals/P07.jsonl")
    p = ExperimenterPanel(fake, settings=settings, confirm=lambda q: False)
    qtbot.addWidget(p)
    p.show()
    qtbot.waitExposed(p)
    p.fit_to(size)
    must = [p.estop, p.start, p.pause, p.stop, *p.hit_buttons, *p.miss_buttons]
    for w in (p.error_label, p.marks_wait, p.speed_label):
        assert w.isVisible()
    assert layout_problems(p, scroll_ok=True, must_see=must) == []
    # NOT-HALT lies outside the scrolling part: on screen whatever is scrolled
    p.scroll.verticalScrollBar().setValue(p.scroll.verticalScrollBar().maximum())
    qtbot.wait(1)
    assert p.rect().contains(rect_in(p, p.estop)) and p.estop.isVisible()
    assert p.scroll.isAncestorOf(p.start) and not p.scroll.isAncestorOf(p.estop)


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


def test_a_squeezed_layout_is_found(qtbot, settings):
    """Group 2 forced below its size without the fitting: the checker reports it."""
    fake = FakeTeachClient(participant="P07", group=2)
    fake.start_session()
    w = ParticipantWindow(fake, 2, settings=settings)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    w.apply_scale(1.0)
    w.resize(QSize(1024, 600))
    qtbot.wait(1)
    assert layout_problems(w) != []             # at full size the trial screen cannot fit 1024x600


def test_place_opens_on_the_chosen_screen_fullscreen_and_refuses_a_missing_one(qtbot, settings):
    from PyQt5.QtWidgets import QApplication
    from jaco_teach.gui.fit import place
    # The offscreen platform has one 800x600 screen: Group 1's window fits it (Group 2's needs 1024 px).
    fake = FakeTeachClient(participant="P07", group=1)
    fake.start_session()
    w = ParticipantWindow(fake, 1, settings=settings)
    qtbot.addWidget(w)
    screen = QApplication.screens()[0]
    place(w, 0, fullscreen=True, fit=w.fit_to)
    qtbot.waitExposed(w)
    assert w.isFullScreen() and w.windowHandle().screen() is screen
    assert w.size() == screen.geometry().size()
    assert layout_problems(w, scroll_ok=screen.geometry().height() < 700, must_see=[w.submit]) == []
    with pytest.raises(ValueError, match="there is no screen 7"):
        place(w, 7)

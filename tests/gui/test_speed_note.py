"""The learner's speed notes, said in the window's language (gui/speed_note.py and the window)."""
import threading
from dataclasses import replace

import pytest

from jaco_teach.gui.app import set_language
from jaco_teach.gui.speed_note import SpeedNotePart, parse_speed_note
from jaco_teach.task.learner_factory import default_parts
from jaco_teach.learning.learner import Learner
from jaco_teach.study.desk import real_learners
from jaco_teach.study.fakes import FakeLearnerFactory
from jaco_teach.study.interface import Group, Phase


def _note(policy: str) -> str:
    # A real note: the learner's own wording for a pending pair asked to run at 2.0.
    parts = default_parts()
    cfg = replace(parts.config, speed=replace(parts.config.speed, limit_policy=policy))
    lr = Learner(cfg, parts.model, parts.checker, 8, initial_mean=parts.initial_mean.copy())
    lr.propose_pair()
    return lr.set_speed(2.0).note


def test_the_local_policys_note_parses_into_its_numbers():
    note = _note("local")
    parts = parse_speed_note(note)
    assert parts is not None and [p.movement for p in parts] == [1, 2][:len(parts)]
    for p in parts:
        assert p.kind == "slowed" and p.requested == 2.0 and 0 < p.factor < 2.0
        assert 0 < p.share <= 100 and 1 <= p.joint <= 6


def test_the_clamp_policys_note_and_the_fake_learners_parse():
    parts = parse_speed_note(_note("clamp"))
    assert parts is not None and all(p.kind == "limited" and p.requested == 2.0 and p.factor < 2.0
                                     and 1 <= p.joint <= 6 for p in parts)
    lr = FakeLearnerFactory().new(1)
    factor, note = lr.set_speed(lr.speed_cap + 0.4)
    assert parse_speed_note(note) == [SpeedNotePart("limited", round(lr.speed_cap + 0.4, 6), factor, None, None, None)]


def test_the_acceleration_wordings_parse_too():
    assert parse_speed_note("speed 2.00 slowed at the velocity and acceleration limits for 100 % of the "
                            "movement (mostly joint 5): 1.41 on average") == [
        SpeedNotePart("slowed", 2.0, 1.41, 5, 100.0, None)]
    assert parse_speed_note("movement 2: speed 2.00 limited to 1.04: joint 6 acceleration limit") == [
        SpeedNotePart("limited", 2.0, 1.04, 6, None, 2)]


@pytest.mark.parametrize("note", ["", "   ", "speed 2.00 is too fast", "movement 1: speed 1.80 limited to 1.42: "
                                  "joint 2 velocity limit; movement 2: something else"])
def test_a_note_it_does_not_know_is_none(note):
    assert parse_speed_note(note) is None


def _said(part, lang):
    """What the experimenter panel says of one parsed part of the note (the translations under test)."""
    de, en = lang == "de", lang == "en"
    num = (lambda x: f"{x:.2f}".replace(".", ",")) if de else (lambda x: f"{x:.2f}")
    head = (f"Bewegung {part.movement}: {num(part.requested)} × gewünscht, " if de
            else f"Movement {part.movement}: {num(part.requested)} × asked, ")
    if part.kind == "slowed":
        return head + (f"für {part.share:.0f} % der Bewegung an den Gelenkgrenzen langsamer (vor allem Gelenk "
                       f"{part.joint}), im Mittel {num(part.factor)} ×" if de else
                       f"slower at the joint limits for {part.share:.0f} % of the movement (mostly joint "
                       f"{part.joint}), {num(part.factor)} × on average")
    return head + (f"wegen Gelenk {part.joint} auf {num(part.factor)} × begrenzt" if de
                   else f"limited to {num(part.factor)} × by joint {part.joint}")


SAID = {"local": ("Der Roboter fährt an manchen Stellen langsamer als gewünscht.",
                   "The robot moves slower than asked in places."),
        "clamp": ("Der Roboter fährt langsamer als gewünscht: schneller geht es bei diesen Bewegungen nicht.",
                  "The robot moves slower than asked: these movements cannot go faster.")}


@pytest.mark.parametrize("policy, kind", [("local", "slowed"), ("clamp", "limited")])
def test_the_windows_say_the_note_in_german_and_in_english(qtbot, qapp, desks, participant, policy, kind):
    """The participant reads one short sentence; the experimenter the numbers, both in their language.
    The note is the real learner's (each limit policy), for the pair shown asked to run at 2.0."""
    from jaco_teach.gui.experimenter import ExperimenterPanel
    from jaco_teach.learning.settings import load_learner_config
    from jaco_teach.study.ports import RealLearnerFactory
    if policy == "local":
        learners = real_learners()
    else:
        cfg = load_learner_config()
        learners = RealLearnerFactory(replace(cfg, speed=replace(cfg.speed, limit_policy=policy)))
    desk = desks(group=2, learners=learners)
    fake = desk.client
    w = participant(fake, Group.META_MODALITIES)
    panel = ExperimenterPanel(fake, confirm=lambda q: False)
    qtbot.addWidget(panel)
    assert fake.set_speed(2.0).ok
    st = fake.state()
    parts = parse_speed_note(st.speed_note)
    assert parts and [p.movement for p in parts] == [1, 2] and all(p.kind == kind for p in parts)
    effective = f"{st.speed_effective:.2f}"
    # the window's copy of the state at 2.0 (the pair at 1.0 may already carry the same short sentence)
    qtbot.waitUntil(lambda: w.state == st and w.notice_label.text() == SAID[policy][0])
    assert w.central.speed_effective.text() == f"tatsächlich etwa {effective.replace('.', ',')} ×"
    want_de = "Geschwindigkeit angepasst: " + "; ".join(_said(p, "de") for p in parts)
    qtbot.waitUntil(lambda: panel.speed_label.text() == want_de)     # the panel's own copy of the state
    set_language(qapp, "en")
    qtbot.waitUntil(lambda: w.notice_label.text() == SAID[policy][1])
    want_en = "Speed adjusted: " + "; ".join(_said(p, "en") for p in parts)
    qtbot.waitUntil(lambda: panel.speed_label.text() == want_en)
    assert w.central.speed_effective.text() == f"actually about {effective} ×"


def test_a_note_the_panel_cannot_read_is_in_its_tooltip(qtbot, desks):
    """A learner's note in words the panel does not know: "adjusted", the note itself in the tooltip."""
    from jaco_teach.gui.experimenter import ExperimenterPanel

    class Worded(FakeLearnerFactory):
        def new(self, seed):
            lr = super().new(seed)
            lr.set_speed = lambda factor: (factor, "a note from elsewhere")
            return lr
    fake = desks(group=2, learners=Worded()).client
    panel = ExperimenterPanel(fake, confirm=lambda q: False)
    qtbot.addWidget(panel)
    assert fake.set_speed(1.2).ok
    qtbot.waitUntil(lambda: panel.speed_label.text() == "Geschwindigkeit angepasst (Einzelheiten im Protokoll)")
    assert panel.speed_label.toolTip() == "a note from elsewhere"


def test_the_note_goes_when_it_no_longer_applies(qtbot, desks, participant):
    from jaco_teach.study.fakes import FakeLearner

    class Slow(FakeLearner):
        drawing = threading.Event()       # class attributes: shared by the session's forks
        go = threading.Event()

        def propose(self):
            Slow.drawing.set()
            assert Slow.go.wait(10), "the test did not let the learner draw"
            return super().propose()

    class SlowFactory(FakeLearnerFactory):
        def new(self, seed):
            return Slow(seed=seed)
    Slow.go.set()
    desk = desks(group=2, learners=SlowFactory())      # the FakeLearner caps the speed at 1.5
    fake = desk.client
    w = participant(fake, Group.META_MODALITIES)
    assert fake.set_speed(2.0).ok and fake.state().speed_note
    qtbot.waitUntil(lambda: w.notice_label.isVisible())
    Slow.go.clear()
    Slow.drawing.clear()
    assert desk.session.submit_feedback("none").ok    # the next pair is being drawn: no note yet
    qtbot.waitUntil(Slow.drawing.is_set)
    qtbot.waitUntil(lambda: w.state.phase == Phase.PROPOSING)
    assert w.state.speed_note                         # the session still holds the note; the window hides it
    qtbot.waitUntil(lambda: w.notice_label.isHidden())
    Slow.go.set()
    desk.awaiting(2)
    assert fake.stop_session().ok                     # never on the end screen
    qtbot.waitUntil(lambda: w.pages.currentIndex() == 2)
    assert w.notice_label.isHidden()

"""The learner's speed notes, said in the window's language (gui/speed_note.py and the window)."""
from dataclasses import replace

import pytest

from jaco_teach.gui.app import set_language
from jaco_teach.gui.speed_note import SpeedNotePart, parse_speed_note
from jaco_teach.task.learner_factory import default_parts
from jaco_teach.learning.learner import Learner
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


def test_the_windows_say_the_note_in_german_and_in_english(qtbot, qapp, fake_factory, participant):
    """The participant reads one short sentence; the experimenter the numbers, both in their language."""
    from jaco_teach.gui.experimenter import ExperimenterPanel
    note = ("movement 1: speed 1.80 slowed at the velocity limits for 31 % of the movement (mostly joint 2): "
            "1.52 on average; movement 2: speed 1.80 limited to 1.42: joint 5 velocity limit")
    fake = fake_factory(group=2)
    w = participant(fake, Group.META_MODALITIES)
    panel = ExperimenterPanel(fake, confirm=lambda q: False)
    qtbot.addWidget(panel)
    fake.set_state(speed=1.8, speed_note=note, speed_effective=1.42)
    qtbot.waitUntil(lambda: w.notice_label.text() == "Der Roboter fährt an manchen Stellen langsamer als gewünscht.")
    assert w.central.speed_effective.text() == "tatsächlich etwa 1,42 ×"
    want_de = ("Geschwindigkeit angepasst: Bewegung 1: 1,80 × gewünscht, für 31 % der Bewegung an den "
               "Gelenkgrenzen langsamer (vor allem Gelenk 2), im Mittel 1,52 ×; Bewegung 2: 1,80 × gewünscht, "
               "wegen Gelenk 5 auf 1,42 × begrenzt")
    assert panel.speed_label.text() == want_de
    set_language(qapp, "en")
    qtbot.waitUntil(lambda: w.notice_label.text() == "The robot moves slower than asked in places.")
    want_en = ("Speed adjusted: Movement 1: 1.80 × asked, slower at the joint limits for 31 % of the movement "
               "(mostly joint 2), 1.52 × on average; Movement 2: 1.80 × asked, limited to 1.42 × by joint 5")
    qtbot.waitUntil(lambda: panel.speed_label.text() == want_en)
    assert w.central.speed_effective.text() == "actually about 1.42 ×"
    fake.set_state(speed_note="a note from elsewhere")
    qtbot.waitUntil(lambda: panel.speed_label.text() == "Speed adjusted (details in the log)")
    assert panel.speed_label.toolTip() == "a note from elsewhere"


def test_the_note_goes_when_it_no_longer_applies(qtbot, fake_factory, participant):
    fake = fake_factory(group=2)
    w = participant(fake, Group.META_MODALITIES)
    fake.set_state(speed=2.0, speed_note="movement 1: speed 2.00 limited to 1.50: joint 4 velocity limit")
    qtbot.waitUntil(lambda: w.notice_label.isVisible())
    fake.set_state(phase=Phase.PROPOSING)             # the next pair is being drawn: no note yet
    qtbot.waitUntil(lambda: w.notice_label.isHidden())
    fake.set_state(phase=Phase.FINISHED)              # never on the end screen
    qtbot.waitUntil(lambda: w.pages.currentIndex() == 2)
    assert w.notice_label.isHidden()

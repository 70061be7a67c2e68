"""The GUI processes' composition without ROS: parameters into GuiParams, then the window they ask for."""
from __future__ import annotations

import pytest

from jaco_teach.config import ConfigError
from jaco_teach.gui.compose import GuiParams, compose_experimenter, compose_participant
from jaco_teach.study.desk import desk_session
from jaco_teach.study.interface import Group


def read(**values):
    return GuiParams.read(lambda name, default: values.get(name, default))


def test_defaults():
    p = read()
    assert (p.ns, p.group, p.lang, p.timeout, p.state_timeout, p.screen, p.fullscreen) == \
        ("/teach", 0, "de", 10.0, 30.0, -1, False)
    assert p.fixed_group is None and p.screen_number is None


def test_values_as_launch_files_and_command_lines_give_them():
    p = read(ns="/lab/teach/", group="2", lang="en", timeout="2.5", state_timeout=5, screen="1", fullscreen="true")
    assert (p.ns, p.fixed_group, p.lang, p.timeout, p.state_timeout, p.screen_number, p.fullscreen) == \
        ("/lab/teach", Group(2), "en", 2.5, 5.0, 1, True)
    assert read(group="").fixed_group is None and read(group=None).fixed_group is None
    assert read(fullscreen=0).fullscreen is False and read(fullscreen="False").fullscreen is False


@pytest.mark.parametrize("name,value,pattern", [
    ("lang", "fr", r"parameter ~lang.*got 'fr'; expected 'de' or 'en'"),
    ("group", 3, r"parameter ~group.*got 3; expected a whole number in 0\.\.2"),
    ("group", "two", r"parameter ~group.*got 'two'"),
    ("timeout", 0.0, r"parameter ~timeout.*got 0\.0; expected a finite number > 0"),
    ("timeout", float("nan"), r"parameter ~timeout.*got nan"),
    ("state_timeout", -1, r"parameter ~state_timeout.*got -1"),
    ("screen", -2, r"parameter ~screen.*got -2; expected a whole number in -1\.\.63"),
    ("screen", 1.5, r"parameter ~screen.*got 1\.5"),
    ("fullscreen", "yes", r"parameter ~fullscreen.*got 'yes'; expected true or false"),
    ("ns", "my teach", r"parameter ~ns.*got 'my teach'; expected a ROS namespace"),
])
def test_a_bad_parameter_is_refused_naming_it_and_its_value(name, value, pattern):
    with pytest.raises(ConfigError, match=pattern):
        read(**{name: value})


@pytest.fixture
def english_then_german(qapp):
    yield
    from jaco_teach.gui.app import set_language
    set_language(qapp, "de")


def test_participant_window_with_the_given_group(english_then_german, tmp_path):
    # A real Session at the desk (study/desk.py) behind the teach interface, as the GUI tests use.
    from jaco_teach.gui.participant import ParticipantWindow
    desk = desk_session(tmp_path, group=2)
    parts = compose_participant(read(group=1, lang="en"), desk.client)
    try:
        assert isinstance(parts.widget, ParticipantWindow) and parts.widget.group == Group(1)
        assert parts.translator is not None      # English installs a translator; German needs none
    finally:
        parts.close()
        desk.close()


def test_participant_window_takes_the_sessions_group_or_says_none_came(tmp_path):
    desk = desk_session(tmp_path / "a", group=1)
    parts = compose_participant(read(), desk.client)
    try:
        assert parts.widget.group == Group(1) and parts.translator is None
    finally:
        parts.close()
        desk.close()
    silent = desk_session(tmp_path / "b", group=1, silent=True)     # a teach node that publishes nothing
    try:
        with pytest.raises(RuntimeError, match="no session state arrived within 0.2 s"):
            compose_participant(read(state_timeout=0.2), silent.client)
    finally:
        silent.close()


def test_experimenter_panel(tmp_path):
    from jaco_teach.gui.experimenter import ExperimenterPanel
    desk = desk_session(tmp_path)
    parts = compose_experimenter(read(screen=0, fullscreen=True), desk.client)
    try:
        assert isinstance(parts.widget, ExperimenterPanel) and parts.params.screen_number == 0
        assert parts.run(should_quit=lambda: True) == 0     # the node's should_quit ends the event loop
    finally:
        parts.close()
        desk.close()

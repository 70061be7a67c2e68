"""config/gui.yaml: checked once, clear errors naming the key."""
import pytest

from jaco_teach.config import ConfigError
from jaco_teach.gui.app import wait_for_group
from jaco_teach.gui.settings import GuiSettings, load_settings, settings_from_mapping
from jaco_teach.study.interface import Group


def test_shipped_file_loads():
    s = load_settings()
    assert s.font_pt >= 16 and s.button_min_height >= 48 and 0 < s.speed_step <= 1


def test_defaults_when_empty():
    assert settings_from_mapping({}) == GuiSettings()


@pytest.mark.parametrize("cfg, match", [
    # (issue 14: one reader, messages "file:key: got X; expected Y")
    ({"font_pt": 2}, r"^config/gui.yaml:font_pt: got 2; expected a whole number in 6\.\.96 \(pt\)$"),
    ({"font_pt": 20.5}, "font_pt: got 20.5; expected a whole number"),
    ({"speed_step": 0}, "speed_step: got 0; expected a finite number > 0 and <= 1"),
    ({"speed_step": float("nan")}, "speed_step: got nan; expected a finite number"),
    ({"button_min_height": "big"}, "button_min_height: got 'big'; expected a whole number"),
    ({"fontsize": 20}, r"fontsize: unknown key \(did you mean 'font_pt'\?\)"),
])
def test_bad_values_are_refused_with_the_key(cfg, match):
    with pytest.raises(ConfigError, match=match):
        settings_from_mapping(cfg, where="config/gui.yaml")


def test_group_from_the_session_state(desks):
    fake = desks(group=1, start=False).client
    assert wait_for_group(fake, timeout=1.0) == Group.PREFERENCE_ONLY


def test_no_state_is_a_clear_error(desks):
    silent = desks(group=1, start=False, silent=True).client     # a node that has not published yet
    with pytest.raises(RuntimeError, match="no session state arrived"):
        wait_for_group(silent, timeout=0.1, poll=0.02)


def test_run_participant_takes_group_and_language_and_quits(qapp, desks):
    """The entry point used by participant_gui: group from the state, English, quits when told."""
    from PyQt5.QtWidgets import QApplication

    from jaco_teach.gui.app import run_participant, run_experimenter
    from jaco_teach.gui.participant import ParticipantWindow

    fake = desks(group=1, start=False).client
    seen = []

    def should_quit():
        seen.extend(w for w in QApplication.topLevelWidgets()
                    if isinstance(w, ParticipantWindow) and w.isVisible())
        return True
    assert run_participant(fake, None, "en", should_quit=should_quit) == 0
    assert seen and seen[0].group == Group.PREFERENCE_ONLY and seen[0].submit.text() == "Submit"
    assert run_experimenter(fake, "de", should_quit=lambda: True) == 0

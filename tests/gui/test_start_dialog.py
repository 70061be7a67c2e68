"""The experimenter's start dialog: the id rule as typed, an existing journal offered for resuming or
refused, and the roslaunch arguments it leads to."""
import pytest
from PyQt5.QtWidgets import QDialogButtonBox

from jaco_teach.gui.start_dialog import StartDialog, launch_args
from jaco_teach.study.fakes import FakeLearnerFactory
from jaco_teach.study.interface import Group, Phase
from jaco_teach.study.journal import Journal
from jaco_teach.study.ports import KinematicArm
from jaco_teach.study.session import Session, SessionConfig
from jaco_teach.study.start_check import check_start


def journal(tmp_path, pid, group, finish=False):
    cfg = SessionConfig(participant=pid, group=Group(group), n_trials=1, seed=1)
    s = Session(cfg, FakeLearnerFactory(), KinematicArm(), Journal(tmp_path / f"{pid}.jsonl"))
    s.start_session()
    s.wait_for(lambda st: st.phase == Phase.AWAITING_FEEDBACK, 10)
    if finish:
        assert s.submit_feedback("none").ok
    s.close()


@pytest.fixture
def dialog(qtbot, settings, tmp_path):
    d = StartDialog(tmp_path, settings=settings)
    qtbot.addWidget(d)
    d.show()
    return d


def ok_button(d):
    return d.buttons.button(QDialogButtonBox.Ok)


@pytest.mark.parametrize("pid", ["", "-rf", "P07\n", "P07 ", "P\u0660\u0667", "Pö7", "a/b", "x" * 33])
def test_ids_against_the_rule_cannot_start(dialog, pid):
    from jaco_teach.gui.fit import layout_problems, settle
    dialog.pid.setText(pid)
    assert not ok_button(dialog).isEnabled()
    assert dialog.status.isVisible() and dialog.status.text()
    settle(dialog)
    assert layout_problems(dialog) == []          # the longer message makes the dialog taller, not squeezed


def test_a_new_id_starts_with_what_was_chosen(dialog):
    dialog.pid.setText("P07")
    dialog.group.setCurrentIndex(0)
    dialog.lang.setCurrentIndex(1)
    dialog.arm.setCurrentIndex(1)
    dialog.fullscreen.setChecked(True)
    assert ok_button(dialog).isEnabled() and dialog.status.isHidden()
    c = dialog.choice()
    assert (c.participant, c.group, c.lang, c.sim, c.fullscreen, c.resume) == ("P07", 1, "en", True, True, False)
    args = launch_args(c)
    assert "participant:=P07" in args and "group:=1" in args and "lang:=en" in args and "sim:=true" in args
    assert "fullscreen:=true" in args and "participant_screen:=0" in args


def test_an_unfinished_journal_is_offered_for_resuming_in_its_group(tmp_path, dialog):
    journal(tmp_path, "P08", 2)
    dialog.group.setCurrentIndex(0)            # the experimenter picked group 1 by mistake
    dialog.pid.setText("P08")
    assert dialog.group.currentIndex() == 1 and not dialog.group.isEnabled()   # the journal's group
    assert dialog.info.isVisible() and "unterbrochene Sitzung" in dialog.info.text()
    assert not ok_button(dialog).isEnabled()   # must be confirmed
    dialog.resume.setChecked(True)
    assert ok_button(dialog).isEnabled()
    c = dialog.choice()
    assert c.resume and c.group == 2


def test_a_finished_session_is_refused(tmp_path, dialog):
    journal(tmp_path, "P09", 1, finish=True)
    dialog.pid.setText("P09")
    assert not ok_button(dialog).isEnabled()
    assert "schon abgeschlossen" in dialog.status.text()


def test_check_start_says_why(tmp_path):
    journal(tmp_path, "P10", 2)
    assert check_start(tmp_path, "P10", 1).code == "other_group"
    assert check_start(tmp_path, "P10", 2).resume
    assert check_start(tmp_path, "P11", 2).code == "new"
    (tmp_path / "P12.jsonl").write_text("not json\n{}\n")
    assert check_start(tmp_path, "P12", 2).code == "unreadable"
    assert check_start(tmp_path, "P 12", 2).code == "bad_id"


def test_start_study_prints_the_launch_command(tmp_path, monkeypatch, capsys, qapp):
    from jaco_teach.nodes import start_study

    def exec_(self):
        self.pid.setText("P21")
        self.group.setCurrentIndex(1)
        self.arm.setCurrentIndex(1)
        return self.Accepted if self.validate() else self.Rejected
    monkeypatch.setattr(StartDialog, "exec_", exec_)
    assert start_study.main(["--journal-dir", str(tmp_path), "--dry-run"]) == 0
    out = capsys.readouterr().out.strip()
    assert out.startswith("roslaunch jaco_teach study.launch participant:=P21 group:=2 lang:=de sim:=true")
    assert out.endswith(f"journal_dir:={tmp_path}")

    def cancel(self):
        return self.Rejected
    monkeypatch.setattr(StartDialog, "exec_", cancel)
    assert start_study.main(["--journal-dir", str(tmp_path), "--dry-run"]) == 1

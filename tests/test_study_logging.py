"""The core logs through Python logging: the Session's and the GUI watch's diagnostics reach a logging
handler (here pytest's caplog) as records of module loggers under "jaco_teach", with their level."""
from __future__ import annotations

import logging

from jaco_teach.study.fakes import FakeLearnerFactory
from jaco_teach.study.interface import Group
from jaco_teach.study.journal import Journal
from jaco_teach.study.ports import KinematicArm
from jaco_teach.study.session import Session, SessionConfig


class StopFails(KinematicArm):
    def stop(self) -> None:
        raise RuntimeError("the brake relay does not answer")


def session(tmp_path, arm=None):
    cfg = SessionConfig(participant="P01", group=Group(1), n_trials=3, seed=2)
    return Session(cfg, FakeLearnerFactory(), arm or KinematicArm(), Journal(tmp_path / "P01.jsonl"))


def records(caplog, name="jaco_teach.study.session"):
    return [(r.levelno, r.getMessage()) for r in caplog.records if r.name == name]


def test_a_refusal_is_a_warning_of_the_session_logger(tmp_path, caplog):
    caplog.set_level(logging.INFO, logger="jaco_teach")
    s = session(tmp_path)
    try:
        assert not s.submit_feedback("first").ok          # idle: no pair to judge yet
        assert not s.set_exploration(3).ok                # group 1 has no exploration control
    finally:
        s.close()
    got = records(caplog)
    assert len(got) == 2 and all(level == logging.WARNING and text.startswith("refused: ") for level, text in got)


def test_a_failed_emergency_stop_is_an_error_and_the_stop_still_stands(tmp_path, caplog):
    caplog.set_level(logging.INFO, logger="jaco_teach")
    s = session(tmp_path, StopFails())
    try:
        assert s.emergency_stop().ok
    finally:
        s.close()
    assert (logging.ERROR, "arm stop failed: the brake relay does not answer") in records(caplog)


def test_a_cut_journal_tail_is_a_warning_on_resume(tmp_path, caplog):
    s = session(tmp_path)
    assert s.start_session().ok
    s.close()
    with open(tmp_path / "P01.jsonl", "ab") as fh:
        fh.write(b'{"v": 2, "seq": 99, "type": "fee')        # a crash mid-line
    caplog.set_level(logging.WARNING, logger="jaco_teach")
    s = session(tmp_path)
    s.close()
    assert any(level == logging.WARNING and "cut" in text for level, text in records(caplog))

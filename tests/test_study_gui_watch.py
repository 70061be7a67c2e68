"""The GUI heartbeat watch (study/gui_watch.py) on an injected clock, ROS-free, with a real Session on
the kinematic arm: a silent GUI pauses, a GUI back resumes the same trial, nothing is counted twice."""
from __future__ import annotations

import logging

import pytest

from jaco_teach.config import ConfigError
from jaco_teach.study.fakes import FakeLearnerFactory
from jaco_teach.config import read_section
from jaco_teach.study.gui_watch import GuiWatch, HeartbeatSettings, load_heartbeat_settings
from jaco_teach.study.lab_settings import LabNetworkSettings
from jaco_teach.study.interface import Group, Phase, Reply
from jaco_teach.study.journal import Journal
from jaco_teach.study.ports import KinematicArm
from jaco_teach.study.session import Session, SessionConfig

AWAIT = lambda st: st.phase == Phase.AWAITING_FEEDBACK  # noqa: E731


class Clock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


class WatchLog:
    """The watch's log records as (level name, text), read from pytest's caplog as they come."""

    def __init__(self, caplog) -> None:
        caplog.set_level(logging.INFO, logger="jaco_teach.study.gui_watch")
        self.caplog = caplog

    def __iter__(self):
        return iter([(r.levelname, r.getMessage()) for r in self.caplog.records
                     if r.name == "jaco_teach.study.gui_watch"])


@pytest.fixture
def watch_log(caplog):
    return WatchLog(caplog)


def rig(tmp_path, logs=None, time_scale=0.0, **kw):
    cfg = SessionConfig(participant="P01", group=Group(2), n_trials=5, seed=3)
    s = Session(cfg, FakeLearnerFactory(), KinematicArm(time_scale=time_scale), Journal(tmp_path / "P01.jsonl"))
    clock = Clock()
    w = GuiWatch(HeartbeatSettings(**kw), clock, lambda: s.state().phase,
                 lambda why: s.pause_session(why), s.start_session)
    return s, w, clock, logs


def beat_for(w, clock, seconds, rate=5.0, instance="gui-a"):
    for _ in range(int(seconds * rate)):
        clock.t += 1.0 / rate
        w.beat("participant", instance)
        w.poll()


def test_no_gui_ever_seen_never_pauses(tmp_path):
    s, w, clock, _ = rig(tmp_path)
    s.start_session()
    s.wait_for(AWAIT, 10)
    clock.t += 3600
    w.poll()
    assert s.state().phase == Phase.AWAITING_FEEDBACK and w.pauses == 0
    s.close()


def test_silence_pauses_and_return_resumes_the_same_trial(tmp_path, watch_log):
    s, w, clock, logs = rig(tmp_path, watch_log, timeout=2.0)
    s.start_session()
    beat_for(w, clock, 1.0)
    st = s.wait_for(AWAIT, 10)
    assert s.submit_feedback("first", pair_id=st.pair_id).ok
    st2 = s.wait_for(lambda x: x.trial == 2 and AWAIT(x), 10)
    # the link drops: time passes without beats; just under the timeout nothing happens
    clock.t += 1.9
    w.poll()
    assert s.state().phase == Phase.AWAITING_FEEDBACK
    clock.t += 0.2
    w.poll()
    assert s.state().phase == Phase.PAUSED and w.pauses == 1
    paused = [e for e in s.journal.events if e["type"] == "session_paused"]
    assert paused and "participant window" in paused[-1]["reason"]
    w.poll()                                   # still silent: no second pause
    assert w.pauses == 1
    beat_for(w, clock, 0.4)                    # back (the same window)
    st3 = s.wait_for(AWAIT, 10)
    assert w.resumes == 1 and st3.trial == st2.trial == 2 and st3.pair_id == st2.pair_id
    assert sum(1 for e in s.journal.events if e["type"] == "feedback") == 1
    assert any("back" in t for _, t in logs)
    s.close()


def test_a_new_gui_instance_also_resumes(tmp_path, watch_log):
    s, w, clock, logs = rig(tmp_path, watch_log)
    s.start_session()
    beat_for(w, clock, 0.6, instance="old")
    s.wait_for(AWAIT, 10)
    clock.t += 10
    w.poll()
    assert s.state().phase == Phase.PAUSED
    beat_for(w, clock, 0.2, instance="new")
    assert s.wait_for(AWAIT, 10).trial == 1 and w.resumes == 1
    assert any("new participant window" in t for _, t in logs)
    s.close()


def test_a_pause_mid_movement_cancels_it_and_the_pair_is_shown_again(tmp_path):
    s, w, clock, _ = rig(tmp_path, time_scale=1.0)     # movements take wall seconds: one is running
    s.start_session()
    beat_for(w, clock, 0.4)
    s.wait_for(lambda x: x.phase == Phase.EXECUTING_1 and x.playing == 1, 10)
    clock.t += 5
    w.poll()
    assert s.state().phase == Phase.PAUSED and s.state().playing == 0
    ex = [e for e in s.journal.events if e["type"] == "execution"]
    beat_for(w, clock, 0.2)
    st = s.wait_for(lambda x: x.phase == Phase.EXECUTING_1 and x.playing == 1, 10)
    assert st.trial == 1
    assert all(not e["ok"] for e in ex)        # the cut movement is journaled as not completed
    s.close()


def test_two_windows_of_one_role_keep_it_alive_and_are_logged_once(tmp_path, watch_log):
    s, w, clock, logs = rig(tmp_path, watch_log)
    s.start_session()
    s.wait_for(AWAIT, 10)
    for _ in range(20):                        # two participant windows beating in turn
        clock.t += 0.2
        w.beat("participant", "a")
        clock.t += 0.2
        w.beat("participant", "b")
        w.poll()
    assert s.state().phase == Phase.AWAITING_FEEDBACK
    assert sum("new participant window" in t for _, t in logs) == 1
    clock.t += 2.5                              # both silent
    w.poll()
    assert s.state().phase == Phase.PAUSED
    s.close()


def test_a_person_pausing_meanwhile_keeps_it_paused(tmp_path, watch_log):
    s, w, clock, logs = rig(tmp_path, watch_log)
    s.start_session()
    beat_for(w, clock, 0.4)
    s.wait_for(AWAIT, 10)
    clock.t += 5
    w.poll()
    assert s.state().phase == Phase.PAUSED
    w.person_acted()                           # the experimenter pressed pause (or stop) too
    beat_for(w, clock, 0.4)
    assert s.state().phase == Phase.PAUSED and w.resumes == 0
    s.close()


def test_resume_on_return_off_leaves_the_resume_to_the_experimenter(tmp_path):
    s, w, clock, _ = rig(tmp_path, resume_on_return=False)
    s.start_session()
    beat_for(w, clock, 0.4)
    s.wait_for(AWAIT, 10)
    clock.t += 5
    w.poll()
    beat_for(w, clock, 0.4)
    assert s.state().phase == Phase.PAUSED and w.pauses == 1 and w.resumes == 0
    s.close()


def test_unwatched_roles_and_idle_sessions_are_left_alone(tmp_path):
    s, w, clock, _ = rig(tmp_path)
    w.beat("experimenter", "panel")
    clock.t += 100
    w.poll()
    assert w.silent_for("experimenter") is None and w.pauses == 0
    w.beat("participant", "gui")
    clock.t += 100
    w.poll()                                   # idle: nothing to pause
    assert s.state().phase == Phase.IDLE and w.pauses == 0
    s.close()


def test_a_refused_pause_is_logged_not_raised(watch_log):
    clock = Clock()
    w = GuiWatch(HeartbeatSettings(), clock, lambda: Phase.EXECUTING_1, lambda why: Reply.refuse("disk full"),
                 lambda: Reply.accept())
    w.beat("participant", "g")
    clock.t += 10
    w.poll()
    assert w.pauses == 0 and any(lv == "WARNING" and "pause refused: disk full" in t for lv, t in watch_log)


def test_settings_are_validated_with_the_key_named():
    assert load_heartbeat_settings() == HeartbeatSettings()     # the shipped file holds the defaults
    for bad, words in (({"rate": 0}, "rate"), ({"timeout": -1}, "timeout"), ({"rate": 5, "timeout": 0.2}, "two heartbeats"),
                       ({"watch_roles": ["robot"]}, "watch_roles"), ({"resume_on_return": "yes"}, "resume_on_return"),
                       ({"timout": 2}, "timout"), ({"rate": float("nan")}, "rate"),
                       ({"poll_period": 5.0}, "poll_period")):
        with pytest.raises(ConfigError, match=words):
            read_section(LabNetworkSettings, {"heartbeat": bad}, "lab_network.yaml")
    with pytest.raises(ConfigError, match="hearbeat"):
        read_section(LabNetworkSettings, {"hearbeat": {}}, "lab_network.yaml")

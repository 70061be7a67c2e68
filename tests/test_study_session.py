"""ROS-free tests of the study session state machine (fake learner, kinematic arm, toy judge)."""
from __future__ import annotations

import dataclasses
import json
import threading

import numpy as np
import pytest

from jaco_teach.study.fakes import FakeLearnerFactory
from jaco_teach.study.interface import Group, Outcome, Phase
from jaco_teach.study.journal import Journal, read_events
from jaco_teach.study.ports import KinematicArm
from jaco_teach.study.session import ResumeError, Session, SessionConfig

AWAIT = lambda st: st.phase == Phase.AWAITING_FEEDBACK  # noqa: E731
DONE = lambda st: st.phase == Phase.FINISHED  # noqa: E731
PAUSED = lambda st: st.phase == Phase.PAUSED  # noqa: E731


def toy_judge(t, q):
    """Hit when the last joint-1 angle is positive; distance = |q1 end| (a stand-in for minigolf)."""
    end = float(q[-1, 0])
    return Outcome(hit=end > 0, distance=abs(end), rest=(end, 0.0))


def make(tmp_path, group=2, n_trials=5, arm=None, participant="P01", judge=toy_judge, **kw):
    cfg = SessionConfig(participant=participant, group=Group(group), n_trials=n_trials, seed=7, **kw)
    journal = Journal(tmp_path / f"{participant}.jsonl")
    return Session(cfg, FakeLearnerFactory(), arm or KinematicArm(), journal, judge=judge)


def run_trial(s, pref="first", **flags):
    s.wait_for(AWAIT, 10)
    return s.submit_feedback(pref, **flags)


def test_five_trials_end_to_end(tmp_path):
    s = make(tmp_path)
    states = []
    s.subscribe(states.append)
    assert s.start_session().ok
    for k in range(5):
        st = s.wait_for(AWAIT, 10)
        assert st.trial == k + 1 and st.outcomes[0] is not None and st.outcomes[1] is not None
        assert s.submit_feedback(["first", "second", "both", "none", "first"][k]).ok
    st = s.wait_for(DONE, 10)
    assert st.trial == 5
    assert s.wait_journal_idle(10)
    types = [e["type"] for e in read_events(s.journal.path)]
    assert types[0] == "session_started" and types[-2:] == ["session_finished", "learner_state"]
    assert types.count("pair_proposed") == 5 and types.count("feedback") == 5
    assert types.count("execution") == 10 and types.count("hit_mark") == 10
    assert types.count("learner_state") == 2          # initial + at the end (one every 10 trials)
    # every execution belongs to the trial of the pair before it
    ev = read_events(s.journal.path)
    for e in ev:
        if e["type"] == "execution":
            assert e["ok"] and "outcome" in e and e["t_end"] >= e["t_start"]
    assert {p.value for p in (st.phase for st in states)} >= {"idle", "proposing", "executing_1",
                                                               "executing_2", "awaiting_feedback", "finished"}
    assert not s.start_session().ok                   # nothing after the end
    s.close()


def test_group1_cannot_use_meta_modalities_and_nothing_changes(tmp_path):
    s = make(tmp_path, group=1)
    s.start_session()
    s.wait_for(AWAIT, 10)
    before_events = len(s.journal.events)
    before_learner = s.learner.to_json()
    for reply in (s.submit_feedback("first", guidance=(True, False)),
                  s.submit_feedback("second", correction=(True, False)),
                  s.submit_feedback("first", save_fallback=(True, False)),
                  s.set_speed(1.2), s.set_exploration(3), s.start_demonstration(), s.load_fallback(),
                  s.record_control("guidance", [True, False])):
        assert not reply.ok and "group 1" in reply.message
    assert len(s.journal.events) == before_events
    assert s.learner.to_json() == before_learner
    assert s.state().last_error
    assert s.record_control("heart", [True, False]).ok
    assert s.submit_feedback("first").ok
    assert s.state().last_error == ""
    s.close()


def test_wrong_phase_and_bad_arguments_are_refused(tmp_path):
    s = make(tmp_path, arm=KinematicArm(time_scale=0.2))
    assert not s.submit_feedback("first").ok           # idle
    assert not s.replay(1).ok
    assert not s.stop_demonstration().ok
    assert not s.pause_session().ok
    s.start_session()
    s.wait_for(lambda st: st.phase == Phase.EXECUTING_1, 10)
    r = s.submit_feedback("first")
    assert not r.ok and "phase executing_" in r.message
    s.wait_for(AWAIT, 20)
    n = len(s.journal.events)
    snapshot = s.learner.to_json()
    bad = [s.submit_feedback("maybe"), s.submit_feedback(3), s.submit_feedback("first", guidance=(True,)),
           s.submit_feedback("first", guidance=(1, 0)), s.submit_feedback("second", guidance=(True, False)),
           s.submit_feedback("first", correction=(True, False)), s.replay(3), s.replay(0), s.replay("1"),
           s.set_speed(float("nan")), s.set_speed(float("inf")), s.set_speed(0.1), s.set_speed(9.0),
           s.set_speed("fast"), s.set_exploration(5), s.set_exploration(-1), s.set_exploration(2.5),
           s.set_exploration(float("nan")), s.mark_hit(1, "yes"), s.mark_hit(4, True),
           s.load_fallback(), s.record_control("launch_missiles", 1)]
    for r in bad:
        assert not r.ok and r.message, r
    assert len(s.journal.events) == n and s.learner.to_json() == snapshot
    assert s.state().phase == Phase.AWAITING_FEEDBACK
    assert s.submit_feedback("first").ok               # still serving
    s.close()


def test_speed_clamp_is_reported(tmp_path):
    s = make(tmp_path)
    s.start_session()
    s.wait_for(AWAIT, 10)
    r = s.set_speed(1.9)
    assert r.ok and r.code == "speed_set_slowed" and r.message == "speed 1.9, in effect 1.50"
    st = s.state()
    assert st.speed == pytest.approx(1.9) and "limited" in st.speed_note
    assert st.speed_effective == pytest.approx(1.5)        # what the arm runs at, beside the asked 1.9
    ev = s.journal.last("control")
    assert ev["name"] == "speed" and ev["value"] == 1.9 and ev["applied"] == 1.5
    # the replay runs at the new speed: duration 3 s / 1.5; the journal keeps asked and effective speed
    s.replay(2)
    s.wait_for(AWAIT, 10)
    assert s.arm.executed[-1].t[-1] == pytest.approx(2.0)
    ex = s.journal.last("execution")
    assert ex["speed"] == 1.9 and ex["applied_speed"] == pytest.approx(1.5)
    s.close()


def test_demonstration_and_fallback_replace_the_pair_of_the_trial(tmp_path):
    t = np.linspace(0, 2, 50)
    q = np.outer(t, np.ones(6)) * 0.1
    s = make(tmp_path, arm=KinematicArm(demo_recording=(t, q)))
    s.start_session()
    s.wait_for(AWAIT, 10)
    assert not s.load_fallback().ok                     # nothing saved yet
    assert s.submit_feedback("first", save_fallback=(True, False)).ok
    st = s.wait_for(AWAIT, 10)
    assert st.trial == 2 and st.n_fallbacks == 1 and st.controls.load_fallback
    pid = st.pair_id
    assert s.start_demonstration().ok
    assert s.state().phase == Phase.DEMONSTRATING
    assert not s.submit_feedback("first").ok
    assert s.stop_demonstration().ok
    st = s.wait_for(AWAIT, 10)
    assert st.trial == 2 and st.pair_id != pid          # same trial, new pair
    demo = s.journal.last("demonstration")
    assert demo["n_samples"] == 50 and demo["duration"] == pytest.approx(2.0)
    assert s.load_fallback().ok
    st = s.wait_for(AWAIT, 10)
    assert st.trial == 2
    names = [e.get("name") for e in s.journal.events if e["type"] == "control"]
    assert names == ["demonstration_start", "demonstration_stop", "load_fallback"]
    s.close()


def test_pause_cancels_execution_and_resume_shows_pair_again(tmp_path):
    s = make(tmp_path, arm=KinematicArm(time_scale=1.0))
    s.start_session()
    s.wait_for(lambda st: st.phase == Phase.EXECUTING_1, 10)
    assert s.pause_session().ok
    st = s.wait_for(PAUSED, 10)
    assert st.playing == 0 and not st.controls.feedback
    assert not s.submit_feedback("first").ok
    s.arm.time_scale = 0.0
    assert s.start_session().ok
    s.wait_for(AWAIT, 10)
    ex = [e for e in s.journal.events if e["type"] == "execution"]
    oks = [e["ok"] for e in ex]
    assert oks.count(False) == 1 and oks[-2:] == [True, True]   # cancelled, then 1 and 2 again
    assert [e["movement"] for e in ex][-2:] == [1, 2]
    s.close()


def test_emergency_stop_always_accepted(tmp_path):
    s = make(tmp_path, arm=KinematicArm(time_scale=1.0))
    assert s.emergency_stop().ok                          # idle
    s.start_session()
    s.wait_for(lambda st: st.phase == Phase.EXECUTING_1, 10)
    assert s.emergency_stop().ok
    assert s.state().phase == Phase.PAUSED
    assert s.emergency_stop().ok
    s.close()


def test_arm_fault_pauses_with_reason(tmp_path):
    arm = KinematicArm()
    arm.fail_next = "feedback silent for 3 cycles"
    s = make(tmp_path, arm=arm)
    s.start_session()
    st = s.wait_for(PAUSED, 10)
    assert "silent" in st.last_error
    assert s.start_session().ok
    s.wait_for(AWAIT, 10)
    s.close()


def test_a_movement_the_driver_held_back_is_journaled_as_such(tmp_path):
    class StalledSecond(KinematicArm):
        # the driver reports how much late cycles of its host lengthened a movement
        def execute(self, trajectory):
            res = super().execute(trajectory)
            if len(self.executed) == 2:
                res = dataclasses.replace(res, held_back=0.25)
            return res

    s = make(tmp_path, arm=StalledSecond(), n_trials=1)
    assert s.start_session().ok
    s.wait_for(AWAIT, 10)
    ex = [e for e in read_events(s.journal.path) if e["type"] == "execution"]
    assert [e["movement"] for e in ex] == [1, 2] and all(e["ok"] for e in ex)
    assert "held_back" not in ex[0] and ex[1]["held_back"] == 0.25
    s.close()


def _participant(s, k):
    """Deterministic Group 2 behaviour for trial k (uses controls whose effects the journal replays)."""
    if k == 2:
        s.set_exploration(1)
        s.set_speed(1.2)
        s.replay(1)
        s.wait_for(AWAIT, 10)
    return s.submit_feedback(["first", "second", "both", "none", "first", "second"][k % 6],
                             guidance=(k % 6 in (0, 4), False))


def test_resume_is_bit_for_bit(tmp_path):
    # Reference: an uninterrupted session.
    ref = make(tmp_path / "ref", n_trials=6)
    ref.start_session()
    for k in range(6):
        ref.wait_for(AWAIT, 10)
        assert _participant(ref, k).ok
    ref.wait_for(DONE, 10)
    ref_state = ref.learner.to_json()
    ref.close()
    # Interrupted in trial 3 after the controls, then resumed from the journal.
    s = make(tmp_path / "run", n_trials=6)
    s.start_session()
    for k in range(2):
        s.wait_for(AWAIT, 10)
        assert _participant(s, k).ok
    s.wait_for(AWAIT, 10)
    s.set_exploration(1)
    s.set_speed(1.2)
    s.replay(1)
    s.wait_for(AWAIT, 10)
    state_mid = s.learner.to_json()
    path = s.journal.path
    n_before = len(read_events(path))
    s.close()                                            # as if killed: nothing else is written
    with open(path, "ab") as fh:                         # and a torn line from the crash
        fh.write(b'{"v":1,"seq":99,"t":1.0,"ty')
    s2 = make(tmp_path / "run", n_trials=6)
    st = s2.state()
    assert st.phase == Phase.PAUSED and st.trial == 3 and st.resumed
    assert st.exploration == 1 and st.speed == pytest.approx(1.2)
    assert s2.learner.to_json() == state_mid
    assert len(s2.journal.events) == n_before
    assert s2.start_session().ok
    s2.wait_for(AWAIT, 10)
    assert s2.submit_feedback("both", guidance=(False, False)).ok
    for k in range(3, 6):
        s2.wait_for(AWAIT, 10)
        assert _participant(s2, k).ok
    s2.wait_for(DONE, 10)
    assert s2.learner.to_json() == ref_state
    ev = read_events(path)
    assert [e["seq"] for e in ev] == list(range(len(ev)))
    assert [e["type"] for e in ev].count("feedback") == 6
    s2.close()


def test_resume_refuses_other_group(tmp_path):
    s = make(tmp_path)
    s.start_session()
    s.wait_for(AWAIT, 10)
    s.close()
    with pytest.raises(ResumeError, match="group"):
        make(tmp_path, group=1)


def test_rapid_feedback_keeps_journal_consistent(tmp_path):
    s = make(tmp_path, n_trials=200, judge=None)
    s.start_session()
    # Start hammering once a pair awaits feedback, so that at least one call can be accepted however
    # slow the machine is; the calls then race the session's own proposing and executing.
    s.wait_for(AWAIT, 30)
    replies = []
    lock = threading.Lock()

    def hammer(pref):
        for _ in range(500):
            r = s.submit_feedback(pref)
            with lock:
                replies.append(r)

    threads = [threading.Thread(target=hammer, args=(p,)) for p in ("first", "second")]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    accepted = sum(r.ok for r in replies)
    assert len(replies) == 1000 and accepted >= 1
    s.close()
    ev = read_events(tmp_path / "P01.jsonl")
    assert [e["seq"] for e in ev] == list(range(len(ev)))
    fb = [e for e in ev if e["type"] == "feedback"]
    assert len(fb) == accepted
    # each feedback answers the pair proposed last, in the same trial, exactly once
    last_pair = None
    answered = set()
    for e in ev:
        if e["type"] == "pair_proposed":
            last_pair = (e["pair_id"], e["trial"])
        elif e["type"] == "feedback":
            assert (e["pair_id"], e["trial"]) == last_pair and e["pair_id"] not in answered
            answered.add(e["pair_id"])
    assert [e["trial"] for e in fb] == list(range(1, accepted + 1))


def test_state_dict_is_json(tmp_path):
    s = make(tmp_path)
    json.dumps(s.state().to_dict())
    s.close()


def test_demonstration_the_learner_declines_keeps_the_pair(tmp_path):
    s = make(tmp_path, arm=KinematicArm(demo_recording=(np.zeros(1), np.zeros((1, 6)))))
    s.start_session()
    st = s.wait_for(AWAIT, 10)
    snapshot = s.learner.to_json()
    assert s.start_demonstration().ok
    r = s.stop_demonstration()
    assert r.ok and "not used" in r.message
    st2 = s.state()
    assert st2.phase == Phase.AWAITING_FEEDBACK and st2.pair_id == st.pair_id and "not used" in st2.last_error
    assert s.learner.to_json() == snapshot
    assert s.journal.last("demonstration")["used"] is False
    assert s.submit_feedback("first").ok
    s.close()


def test_kinematic_arm_without_recording_refuses_demonstration(tmp_path):
    s = make(tmp_path)
    s.start_session()
    s.wait_for(AWAIT, 10)
    n = len(s.journal.events)
    r = s.start_demonstration()
    assert not r.ok and "refused by the arm" in r.message
    assert len(s.journal.events) == n and s.state().phase == Phase.AWAITING_FEEDBACK
    s.close()


def test_resume_after_kill_before_the_first_snapshot(tmp_path):
    j = Journal(tmp_path / "P01.jsonl")
    j.append("session_started", 0, participant="P01", group=2, lang="de", trials=5, config={"seed": 7})
    j.close()
    s = make(tmp_path)
    st = s.state()
    assert st.phase == Phase.PAUSED and st.resumed and st.trial == 0
    assert [e["type"] for e in s.journal.events] == ["session_started", "learner_state"]
    assert s.start_session().ok
    assert s.wait_for(AWAIT, 10).trial == 1
    s.close()
    # the same participant started fresh gives the same first pair
    ref = make(tmp_path / "ref")
    ref.start_session()
    ref.wait_for(AWAIT, 10)
    w = lambda sess: [e["weights"] for e in sess.journal.events if e["type"] == "pair_proposed"][0]  # noqa: E731
    assert w(ref) == w(s)
    ref.close()


def test_resume_ignores_gui_clicks_and_keeps_commands(tmp_path):
    s = make(tmp_path)
    s.start_session()
    s.wait_for(AWAIT, 10)
    assert s.set_exploration(1).ok
    assert s.record_control("exploration", 4).ok      # a slider dragged, not released: no command
    snapshot = s.learner.to_json()
    s.close()
    s2 = make(tmp_path)
    assert s2.state().exploration == 1 and s2.learner.to_json() == snapshot
    s2.close()

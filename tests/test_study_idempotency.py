"""Idempotent teach calls (study/idempotency.py through the Session), ROS-free: a retried request id
gets the same reply and changes nothing again, also after a restart from the journal."""
from __future__ import annotations

import threading

import pytest

from jaco_teach.study.fakes import FakeLearnerFactory
from jaco_teach.study.idempotency import (MAX_ID_LENGTH, ReplyMemory, RequestIds, call_with_retries,
                                          request_id_problem)
from jaco_teach.study.interface import Group, Phase, Reply
from jaco_teach.study.journal import Journal, read_events
from jaco_teach.study.ports import KinematicArm
from jaco_teach.study.session import Session, SessionConfig

AWAIT = lambda st: st.phase == Phase.AWAITING_FEEDBACK  # noqa: E731


def make(tmp_path, n_trials=4):
    cfg = SessionConfig(participant="P01", group=Group(2), n_trials=n_trials, seed=7)
    return Session(cfg, FakeLearnerFactory(), KinematicArm(), Journal(tmp_path / "P01.jsonl"))


def count(session, type_):
    return sum(1 for e in session.journal.events if e["type"] == type_)


def test_a_retried_feedback_counts_once_and_gets_the_same_reply(tmp_path):
    s = make(tmp_path)
    assert s.start_session(request_id="c-1").ok
    st = s.wait_for(AWAIT, 10)
    first = s.submit_feedback("first", pair_id=st.pair_id, request_id="c-2")
    assert first.ok
    s.wait_for(lambda x: x.trial == 2 and x.phase == Phase.AWAITING_FEEDBACK, 10)
    again = s.submit_feedback("first", pair_id=st.pair_id, request_id="c-2")
    assert again == first and again.message == first.message
    assert count(s, "feedback") == 1
    # the same arguments under a new id are a new call: about an old pair, so refused
    other = s.submit_feedback("first", pair_id=st.pair_id, request_id="c-3")
    assert not other.ok and count(s, "feedback") == 1
    # the feedback event carries its id; events of the worker (pair, executions) carry none
    fb = [e for e in s.journal.events if e["type"] == "feedback"][0]
    assert fb["request_id"] == "c-2"
    assert all("request_id" not in e for e in s.journal.events if e["type"] in ("pair_proposed", "execution"))
    s.close()


def test_without_an_id_a_repeat_is_a_new_call(tmp_path):
    s = make(tmp_path)
    s.start_session()
    s.wait_for(AWAIT, 10)
    assert s.set_exploration(3).ok and s.set_exploration(3).ok
    assert sum(1 for e in s.journal.events if e.get("name") == "exploration") == 2
    s.close()


def test_every_command_kind_is_deduplicated(tmp_path):
    s = make(tmp_path)
    s.start_session(request_id="a-1")
    st = s.wait_for(AWAIT, 10)
    calls = [("set_speed", (1.2,)), ("set_exploration", (1,)), ("record_control", ("heart", [True, False])),
             ("mark_hit", (1, True)), ("replay", (2, st.pair_id))]
    for n, (name, args) in enumerate(calls):
        before = len(s.journal.events)
        r1 = getattr(s, name)(*args, request_id=f"a-{n + 10}")
        assert r1.ok, (name, r1)
        s.wait_for(AWAIT, 10)
        grew = len(s.journal.events)
        r2 = getattr(s, name)(*args, request_id=f"a-{n + 10}")
        s.wait_for(AWAIT, 10)
        assert r2 == r1, name
        assert len(s.journal.events) == grew > before, name
    s.close()


def test_after_a_restart_the_journal_answers_the_retry(tmp_path):
    s = make(tmp_path)
    s.start_session(request_id="g-1")
    st = s.wait_for(AWAIT, 10)
    assert s.submit_feedback("second", pair_id=st.pair_id, request_id="g-2").ok
    s.wait_for(lambda x: x.trial == 2, 10)
    s.close()                                    # the node dies before the reply reached the GUI
    s2 = make(tmp_path)
    assert s2.state().phase == Phase.PAUSED and s2.state().trial == 2
    retry = s2.submit_feedback("second", pair_id=st.pair_id, request_id="g-2")
    assert retry.ok and "accepted before" in retry.message and "feedback" in retry.message
    assert count(s2, "feedback") == 1
    assert len(read_events(s2.journal.path)) == len(s2.journal.events)
    # a retried start of the old process is answered too, and the session still resumes on a new start
    assert s2.start_session(request_id="g-1").ok and s2.state().phase == Phase.PAUSED
    assert s2.start_session(request_id="g-3").ok
    s2.wait_for(AWAIT, 10)
    s2.close()


def test_a_refusal_is_remembered_as_the_same_refusal(tmp_path):
    s = make(tmp_path)
    r1 = s.submit_feedback("first", request_id="r-1")          # idle: refused
    assert not r1.ok
    s.start_session()
    s.wait_for(AWAIT, 10)
    r2 = s.submit_feedback("first", request_id="r-1")
    assert r2 == r1 and count(s, "feedback") == 0
    s.close()


def test_bad_request_ids_are_refused_with_a_reason(tmp_path):
    s = make(tmp_path)
    for rid, words in ((("x" * (MAX_ID_LENGTH + 1)), "at most"), ("a b", "printable"), (5, "text")):
        r = s.start_session(request_id=rid)
        assert not r.ok and words in r.message
    assert s.state().phase == Phase.IDLE and not s.journal.events
    s.close()


def test_concurrent_duplicates_run_once():
    mem = ReplyMemory()
    entered, release = threading.Event(), threading.Event()
    runs = []

    def slow():
        runs.append(1)
        entered.set()
        release.wait(10)
        return Reply.accept("done")
    out = []
    t1 = threading.Thread(target=lambda: out.append(mem.run("k-1", slow)))
    t1.start()
    assert entered.wait(10)
    t2 = threading.Thread(target=lambda: out.append(mem.run("k-1", slow)))
    t2.start()
    release.set()
    t1.join(10)
    t2.join(10)
    assert len(runs) == 1 and out == [Reply.accept("done")] * 2 and mem.repeats == 1


def test_memory_is_bounded_and_an_exception_remembers_nothing():
    mem = ReplyMemory(capacity=2)
    for k in range(3):
        mem.run(f"m-{k}", lambda: Reply.accept("ok"))
    assert len(mem) == 2 and mem.lookup("m-0") is None and mem.lookup("m-2") is not None

    def boom():
        raise RuntimeError("x")
    with pytest.raises(RuntimeError):
        mem.run("m-9", boom)
    assert mem.lookup("m-9") is None
    with pytest.raises(ValueError):
        ReplyMemory(capacity=0)


def test_request_ids_are_unique_per_client():
    a, b = RequestIds(), RequestIds()
    ids = {a.next() for _ in range(100)} | {b.next() for _ in range(100)}
    assert len(ids) == 200 and all(not request_id_problem(i) for i in ids)
    assert RequestIds("gui").next() == "gui-1"


def test_call_with_retries_retries_only_transient_errors():
    calls, sleeps, seen = [], [], []

    def flaky():
        calls.append(1)
        if len(calls) < 3:
            raise ConnectionError("reply lost")
        return "answer"
    assert call_with_retries(flaky, (ConnectionError,), attempts=4, pause=0.1, sleep=sleeps.append,
                             on_retry=lambda n, e: seen.append(n)) == "answer"
    assert len(calls) == 3 and sleeps == [0.1, 0.2] and seen == [1, 2]

    def always():
        raise ConnectionError("down")
    with pytest.raises(ConnectionError):
        call_with_retries(always, (ConnectionError,), attempts=2, sleep=lambda s: None)

    def wrong():
        raise KeyError("not transient")
    with pytest.raises(KeyError):
        call_with_retries(wrong, (ConnectionError,), sleep=lambda s: None)

"""Resume from events (issue 19): a journal cut anywhere (a kill leaves a prefix on disk) resumes to the
learner an uninterrupted session has, bit for bit, whatever the snapshot schedule; version-1 journals
of the code before still resume."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from jaco_teach.study.fakes import FakeLearnerFactory
from jaco_teach.study.interface import Group, Outcome, Phase
from jaco_teach.study.journal import Journal, read_events
from jaco_teach.study.ports import KinematicArm, RealLearnerFactory
from jaco_teach.study.resume import changes_learner, find_resume_point, states_after_feedback
from jaco_teach.study.session import Session, SessionConfig
from jaco_teach.study.snapshots import snapshot_due

AWAIT = lambda st: st.phase == Phase.AWAITING_FEEDBACK  # noqa: E731
DONE = lambda st: st.phase == Phase.FINISHED  # noqa: E731
N_TRIALS = 9
PREFS = ("first", "second", "both", "first", "none", "second", "first", "both", "second")
FIXTURE = Path(__file__).parent / "fixtures" / "journal" / "V1OLD.jsonl"


@pytest.fixture(scope="module")
def learners():
    return RealLearnerFactory()


def _controls_done(s, k):
    return {e["name"] for e in s.journal.events
            if e["type"] == "control" and e["trial"] == k and not e.get("clicked")}


def play(s, live_states=None):
    """A scripted participant from wherever ``s`` stands to the end; a trial's controls are given only
    when the journal does not hold them yet (a resumed trial is answered as it was begun)."""
    while True:
        st = s.wait_for(lambda st: st.phase in (Phase.AWAITING_FEEDBACK, Phase.FINISHED), 60)
        if st.phase == Phase.FINISHED:
            return
        k, done = st.trial, _controls_done(s, st.trial)
        if k == 2 and "exploration" not in done:
            assert s.set_exploration(3).ok
        if k == 4 and "speed" not in done:
            assert s.set_speed(1.2).ok
        if k == 6 and "load_fallback" not in done:
            assert s.load_fallback().ok
            continue
        pref = PREFS[k - 1]
        marks = {}
        if k == 3:
            marks = dict(guidance=(True, False), save_fallback=(True, False))
        if k == 7:
            marks = dict(correction=(False, True))
        r = s.submit_feedback(pref, **marks)
        assert r.ok, r.message
        if live_states is not None:
            live_states.append(s.learner.to_json())


def new_session(folder, learners, **kw):
    cfg = SessionConfig(participant="R01", group=Group(2), n_trials=N_TRIALS, seed=5, **kw)
    return Session(cfg, learners, KinematicArm(), Journal(Path(folder) / "R01.jsonl"))


SCHEDULES = {"every 2, growth 0.5": dict(snapshot_every=2, snapshot_growth=0.5),
             "every feedback (as version 1)": dict(snapshot_every=1, snapshot_growth=0.0),
             "only the first (pure replay)": dict(snapshot_every=1000, snapshot_growth=0.0)}


@pytest.mark.parametrize("schedule", sorted(SCHEDULES))
def test_a_journal_cut_anywhere_resumes_bit_for_bit(tmp_path, learners, schedule):
    kw = SCHEDULES[schedule]
    ref = new_session(tmp_path / "ref", learners, **kw)
    live = []
    assert ref.start_session().ok
    play(ref, live)
    ref.close()
    ref_final = ref.learner.to_json()
    events = read_events(tmp_path / "ref" / "R01.jsonl")
    assert len(live) == N_TRIALS
    assert states_after_feedback(events, learners) == live        # the journal re-derives every state
    lines = (tmp_path / "ref" / "R01.jsonl").read_bytes().splitlines(keepends=True)
    # cuts: after every learner-changing event, after every snapshot, and a few in between
    cuts = sorted({i + 1 for i, e in enumerate(events) if changes_learner(e) or e["type"] == "learner_state"}
                  | set(range(3, len(events), 7)))
    for n in cuts:
        d = tmp_path / f"cut{n}"
        d.mkdir()
        (d / "R01.jsonl").write_bytes(b"".join(lines[:n]))
        s = new_session(d, learners, **kw)
        if s.state().phase != Phase.FINISHED:
            assert s.state().phase == Phase.PAUSED and s.state().resumed
            assert s.start_session().ok, n
            play(s)
        s.close()
        assert s.learner.to_json() == ref_final, f"cut after {n} events"
        got = read_events(d / "R01.jsonl")
        assert got[:n] == events[:n]                                   # nothing accepted lost or changed
        assert states_after_feedback(got, learners) == live, f"cut after {n} events"


def test_snapshots_thin_out_and_stay_off_the_replies(tmp_path):
    s = Session(SessionConfig("S01", Group(2), n_trials=30, seed=3, snapshot_every=2, snapshot_growth=0.5),
                FakeLearnerFactory(), KinematicArm(), Journal(tmp_path / "S01.jsonl"))
    s.start_session()
    for _ in range(30):
        s.wait_for(AWAIT, 10)
        assert s.submit_feedback("first").ok
    s.wait_for(DONE, 10)
    s.close()
    ev = read_events(tmp_path / "S01.jsonl")
    snaps = [e for e in ev if e["type"] == "learner_state"]
    included = [sum(1 for x in ev[:e["after_seq"] + 1] if x["type"] == "feedback") for e in snaps]
    assert included == [0, 2, 4, 6, 9, 14, 21, 30]                # every 2, then 1.5x, and the end
    for e in snaps[1:]:
        assert ev[e["after_seq"]]["type"] == "feedback"            # each stands right after a feedback
    assert snapshot_due(10, 9, 1, 0.0) and not snapshot_due(10, 9, 2, 0.0) and not snapshot_due(12, 9, 2, 0.5)


def _v1_script(s, upto_interrupt: bool):
    """The participant of tests/fixtures/journal/make_v1_fixture.py (and its trials 5 and 6)."""
    prefs = ["first", "second", "both", "first", "none", "second"]
    s.start_session()
    for k in range(4):
        s.wait_for(AWAIT, 10)
        if k == 1:
            assert s.set_exploration(3).ok
        if k == 2:
            assert s.submit_feedback("first", save_fallback=(True, False)).ok
            continue
        if k == 3:
            assert s.load_fallback().ok
            s.wait_for(AWAIT, 10)
            assert s.set_speed(1.2).ok
        assert s.submit_feedback(prefs[k]).ok
    s.wait_for(AWAIT, 10)
    assert s.set_exploration(1).ok
    if upto_interrupt:
        return
    assert s.submit_feedback(prefs[4]).ok
    s.wait_for(AWAIT, 10)
    assert s.submit_feedback(prefs[5]).ok
    s.wait_for(DONE, 10)


def _v1_session(folder):
    cfg = SessionConfig(participant="V1OLD", group=Group(2), n_trials=6, seed=11)
    judge = lambda t, q: Outcome(hit=float(q[-1, 0]) > 0, distance=abs(float(q[-1, 0])),  # noqa: E731
                                 rest=(float(q[-1, 0]), 0.0))
    return Session(cfg, FakeLearnerFactory(), KinematicArm(), Journal(Path(folder) / "V1OLD.jsonl"), judge=judge)


def test_a_version_1_journal_of_the_code_before_still_resumes(tmp_path):
    # the same participant on today's code, uninterrupted: the state at the interruption and at the end
    ref = _v1_session(tmp_path / "ref")
    _v1_script(ref, upto_interrupt=True)
    at_interrupt = ref.learner.to_json()
    ref.close()
    ref = _v1_session(tmp_path / "ref_full")
    _v1_script(ref, upto_interrupt=False)
    final = ref.learner.to_json()
    ref.close()

    d = tmp_path / "old"
    d.mkdir()
    shutil.copy(FIXTURE, d / "V1OLD.jsonl")
    old = read_events(d / "V1OLD.jsonl")
    assert {e["v"] for e in old} == {1}
    point = find_resume_point(old, "V1OLD", 2)
    assert point.state_index == 38 and point.replay_from == 38       # a v1 snapshot stands for all before it
    s = _v1_session(d)
    st = s.state()
    assert st.resumed and st.phase == Phase.PAUSED and st.trial == 5 and st.exploration == 1
    assert st.speed == pytest.approx(1.2)
    assert s.learner.to_json() == at_interrupt
    assert s.start_session().ok
    s.wait_for(AWAIT, 10)
    assert s.submit_feedback("none").ok
    s.wait_for(AWAIT, 10)
    assert s.submit_feedback("second").ok
    s.wait_for(DONE, 10)
    s.close()
    assert s.learner.to_json() == final
    ev = read_events(d / "V1OLD.jsonl")                                # v1 lines, then v2 lines
    assert ev[:len(old)] == old and {e["v"] for e in ev[len(old):]} == {2}
    assert [e["trial"] for e in ev if e["type"] == "feedback"] == [1, 2, 3, 4, 5, 6]


def test_the_snapshot_text_is_the_learners_own_json(learners):
    from jaco_teach.study.snapshots import dumps_in_pieces
    lr = learners.new(9)
    for k in range(6):
        p = lr.propose()
        lr.feedback(p.pair_id, PREFS[k], (k == 2, False), (False, k == 4), (k == 2, False))
    lr.propose()                                    # a pending pair in the state too
    assert lr.snapshot_json() == lr.to_json()
    fork = lr.fork()
    assert fork.to_json() == lr.to_json() and fork.learner is not lr.learner
    fork.set_exploration(0)
    assert fork.to_json() != lr.to_json()           # independent
    value = {"a": [[1.5, float(1 / 3)], [], [2e-308]], "b": {"c": None, "d": [True, "x\u00e9"]}, "e": []}
    assert dumps_in_pieces(value) == __import__("json").dumps(value)
    with pytest.raises(ValueError):
        dumps_in_pieces([[float("nan")]])

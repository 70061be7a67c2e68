"""Hit marks bound to their trial and movement: late marks, marks before a movement ran, the submit
that waits for the marks, corrections of past trials (journal, resume and analysis), the id rule."""
from __future__ import annotations

import threading

import pytest

from jaco_teach.analysis.records import read_journal
from jaco_teach.study.fakes import FakeLearnerFactory
from jaco_teach.study.interface import Group, Outcome, Phase
from jaco_teach.study.journal import Journal, JournalError, journal_path, read_events
from jaco_teach.study.messages import parse
from jaco_teach.study.participant_id import ParticipantIdError, check_participant_id
from jaco_teach.study.ports import KinematicArm
from jaco_teach.study.session import Session, SessionConfig

AWAIT = lambda st: st.phase == Phase.AWAITING_FEEDBACK  # noqa: E731


class GatedArm(KinematicArm):
    """Kinematic arm whose executions wait until the test opens the gate (one movement at a time)."""

    def __init__(self) -> None:
        super().__init__()
        self.gate = threading.Semaphore(0)
        self.started = threading.Semaphore(0)

    def execute(self, trajectory):
        self.started.release()
        while not self.gate.acquire(timeout=0.05):
            if self._cancel.is_set():
                return super().execute(trajectory)
        return super().execute(trajectory)


def make(tmp_path, arm=None, judge=None, waits=False, n_trials=4, participant="P03"):
    cfg = SessionConfig(participant=participant, group=Group(2), n_trials=n_trials, seed=5,
                        submit_waits_for_marks=waits)
    return Session(cfg, FakeLearnerFactory(), arm or KinematicArm(), Journal(tmp_path / f"{participant}.jsonl"),
                   judge=judge)


def marks_in_journal(path):
    return [(e["type"], e["trial"], e.get("of_trial"), e["movement"], e["hit"])
            for e in read_events(path) if e["type"] in ("hit_mark", "hit_correction")]


def test_a_mark_made_just_after_submitting_stays_with_its_trial(tmp_path):
    """The issue's case: real arm, the experimenter's mark of movement 2 arrives after Absenden."""
    arm = GatedArm()
    s = make(tmp_path, arm=arm)
    assert s.start_session().ok
    for _ in range(2):
        assert arm.started.acquire(timeout=10)
        arm.gate.release()
    s.wait_for(lambda st: AWAIT(st) and st.trial == 1, 10)
    r = s.mark_hit(1, False, trial=1)
    assert r.ok and r.message == "trial 1, movement 1 marked miss"
    assert s.submit_feedback("first").ok
    # trial 2's movement 1 is running now (the arm waits at the gate)
    assert arm.started.acquire(timeout=10)
    st = s.state()
    assert st.trial == 2 and st.phase == Phase.EXECUTING_1
    late = s.mark_hit(2, True, trial=1)
    assert late.ok, late.message
    assert "trial 1, movement 2" in late.message and late.code == "corrected"
    # a mark for the current trial's movement 2, which has not run, is refused and changes nothing
    early = s.mark_hit(2, True)
    assert not early.ok and early.message == "movement 2 of trial 2 has not run yet"
    running = s.mark_hit(1, True)
    assert not running.ok and running.message == "movement 1 of trial 2 is still running"
    arm.gate.release()
    assert arm.started.acquire(timeout=10)
    arm.gate.release()
    s.wait_for(lambda st: AWAIT(st) and st.trial == 2, 10)
    assert s.state().marks == ((False, True), (None, None))
    s.close()
    assert marks_in_journal(s.journal.path) == [("hit_mark", 1, None, 1, False),
                                                ("hit_correction", 2, 1, 2, True)]
    rec = read_journal(s.journal.path.read_text())
    assert rec.participant.hits[0].tolist() == [False, True]      # trial 1's movement 2 counts as a hit
    assert rec.participant.hits[1].tolist() == [False, False]
    assert not rec.participant.marked[1].any()                    # and trial 2 has no mark at all


def test_submit_waits_for_both_marks_when_configured(tmp_path):
    s = make(tmp_path, waits=True)
    s.start_session()
    s.wait_for(AWAIT, 10)
    assert s.state().marks_missing == (1, 2)
    r = s.submit_feedback("none")
    assert not r.ok and r.code == "marks_pending"
    assert r.message == "waiting for the experimenter's hit marks of trial 1 (movement 1 and 2)"
    assert s.mark_hit(1, True).ok
    assert s.state().marks_missing == (2,)
    assert not s.submit_feedback("none").ok
    assert s.mark_hit(2, False).ok and s.state().marks_missing == ()
    assert s.submit_feedback("none").ok
    s.wait_for(lambda st: AWAIT(st) and st.trial == 2, 10)
    assert s.state().marks_missing == (1, 2)
    s.close()
    assert [e["type"] for e in read_events(s.journal.path)].count("feedback") == 1


def test_with_the_judge_the_submit_need_not_wait(tmp_path):
    judge = lambda t, q: Outcome(hit=True, distance=0.01)  # noqa: E731
    s = make(tmp_path, judge=judge, waits=True)       # the judge's marks are marks too
    s.start_session()
    s.wait_for(AWAIT, 10)
    assert s.state().marks_missing == ()
    assert s.submit_feedback("both").ok
    s.close()


def test_correction_of_a_past_trial_is_journaled_resumed_and_counted(tmp_path):
    judge = lambda t, q: Outcome(hit=False, distance=0.3)  # noqa: E731
    s = make(tmp_path, judge=judge)
    s.start_session()
    for _ in range(2):
        s.wait_for(AWAIT, 10)
        assert s.submit_feedback("first").ok
    s.wait_for(lambda st: AWAIT(st) and st.trial == 3, 10)
    r = s.mark_hit(2, True, trial=1)
    assert r.ok and r.message == "trial 1, movement 2 corrected to hit (was miss)"
    assert s.state().marks[0] == (False, True) and s.state().hits == 1
    assert not s.mark_hit(1, True, trial=4).ok              # a trial that has not started
    bad = s.mark_hit(1, True, trial=-1)
    assert not bad.ok and bad.code == "mark_bad_trial"
    s.close()
    ev = read_events(s.journal.path)
    corr = [e for e in ev if e["type"] == "hit_correction"]
    assert len(corr) == 1 and corr[0]["of_trial"] == 1 and corr[0]["previous"] is False
    assert corr[0]["trial"] == 3                            # journaled in the trial it was made in
    exec_seqs = {e["seq"] for e in ev if e["type"] == "execution" and e["trial"] == 1 and e["movement"] == 2}
    assert corr[0]["execution"] in exec_seqs                # bound to the execution it is about
    # the original stays
    assert any(e["type"] == "hit_mark" and e["trial"] == 1 and e["movement"] == 2 and not e["hit"] for e in ev)
    assert read_journal(s.journal.path.read_text()).participant.hits[0].tolist() == [False, True]
    # resume: the corrected mark is in force
    s2 = make(tmp_path, judge=judge)
    assert s2.state().marks[0] == (False, True) and s2.state().hits == 1
    s2.close()


def test_an_old_journal_without_the_new_fields_resumes(tmp_path):
    """Journals written before marks named their trial (no ``execution`` on hit_mark, no
    ``applied_speed``) still resume, and their executions still count as shown."""
    s = make(tmp_path, judge=lambda t, q: Outcome(hit=True))
    s.start_session()
    s.wait_for(AWAIT, 10)
    s.close()
    import json
    lines = s.journal.path.read_text().splitlines()
    old = []
    for ln in lines:
        e = json.loads(ln)
        e.pop("applied_speed", None)
        e.pop("execution", None)
        old.append(json.dumps(e))
    s.journal.path.write_text("\n".join(old) + "\n")
    s2 = make(tmp_path, judge=lambda t, q: Outcome(hit=True))
    st = s2.state()
    assert st.trial == 1 and st.marks == ((True, True),)
    s2.close()


def test_mark_replies_and_refusals_are_catalogue_codes(tmp_path):
    s = make(tmp_path)
    replies = [s.mark_hit(1, True)]                         # idle
    s.start_session()
    s.wait_for(AWAIT, 10)
    replies += [s.mark_hit(1, "yes"), s.mark_hit(3, True), s.mark_hit(1, True), s.mark_hit(1, True, trial=2)]
    s.close()
    for r in replies:
        assert parse(r.message) is not None, r.message
        assert r.code, r.message


@pytest.mark.parametrize("pid", ["", "-rf", "P07\n", "P07 ", "P\u0660\u0667", "P/07", "..", "x" * 33, "Pé"])
def test_participant_id_rule_refuses(pid, tmp_path):
    with pytest.raises(ParticipantIdError):
        check_participant_id(pid)
    with pytest.raises(JournalError):
        journal_path(tmp_path, pid)
    with pytest.raises(ValueError):
        make(tmp_path, participant=pid)


@pytest.mark.parametrize("pid", ["P07", "p-07_b", "7", "VP2026_001"])
def test_participant_id_rule_accepts(pid, tmp_path):
    assert check_participant_id(pid) == pid
    assert journal_path(tmp_path, pid).name == f"{pid}.jsonl"


def test_the_csv_export_counts_the_corrected_mark(tmp_path):
    from jaco_teach.study.export import export_bag, trial_rows
    judge = lambda t, q: Outcome(hit=False, distance=0.3)  # noqa: E731
    s = make(tmp_path, judge=judge)
    s.start_session()
    s.wait_for(AWAIT, 10)
    assert s.submit_feedback("first").ok
    s.wait_for(lambda st: AWAIT(st) and st.trial == 2, 10)
    assert s.mark_hit(1, True, trial=1).ok
    s.close()
    rows = trial_rows(read_events(s.journal.path))
    assert rows[0]["trial"] == 1 and rows[0]["hit_1"] == 1 and rows[0]["hit_source_1"] == "correction"
    assert rows[0]["hit_2"] == 0
    counts = export_bag(s.journal.path, tmp_path / "P03.bag")
    assert counts["/teach/hit_mark"] == 5            # 2 + 2 judged, 1 corrected


def test_the_submit_wait_setting_is_checked():
    from jaco_teach.config import ConfigError
    from jaco_teach.study.settings import study_settings_from_dict, submit_waits
    assert study_settings_from_dict({}).submit_waits_for_marks == "auto"
    assert study_settings_from_dict({"session": {"submit_waits_for_marks": False}}).submit_waits_for_marks == "false"
    with pytest.raises(ConfigError, match="submit_waits_for_marks"):
        study_settings_from_dict({"session": {"submit_waits_for_marks": "sometimes"}})
    assert submit_waits("auto", judged=False) and not submit_waits("auto", judged=True)
    assert submit_waits("true", judged=True) and not submit_waits("false", judged=False)


def test_feedback_and_replay_name_their_pair(tmp_path):
    """A submit or replay meant for the pair that was on screen cannot act on a newer one."""
    s = make(tmp_path)
    s.start_session()
    st = s.wait_for(AWAIT, 10)
    first = st.pair_id
    assert s.submit_feedback("first", pair_id=first).ok
    st = s.wait_for(lambda x: AWAIT(x) and x.trial == 2, 10)
    again = s.submit_feedback("first", pair_id=first)         # a double click that arrives late
    assert not again.ok and again.code == "stale_pair"
    assert again.message == f"submit_feedback is about pair {first}, but pair {st.pair_id} of trial 2 is shown"
    assert not s.replay(1, pair_id=first).ok
    assert s.replay(1, pair_id=st.pair_id).ok
    s.close()
    assert [e["type"] for e in read_events(s.journal.path)].count("feedback") == 1


def test_marks_of_a_replaced_pair_do_not_carry_over(tmp_path):
    """A demonstration replaces the trial's pair: its movements must be shown (and marked) again."""
    import numpy as np
    rec = (np.linspace(0.0, 2.0, 21), np.zeros((21, 6)))
    s = Session(SessionConfig(participant="P04", group=Group(2), n_trials=3, seed=5, submit_waits_for_marks=True),
                FakeLearnerFactory(), KinematicArm(demo_recording=rec), Journal(tmp_path / "P04.jsonl"))
    s.start_session()
    s.wait_for(AWAIT, 10)
    assert s.mark_hit(1, True).ok and s.mark_hit(2, True).ok
    assert s.start_demonstration().ok
    assert s.stop_demonstration().ok
    st = s.wait_for(AWAIT, 10)
    assert st.trial == 1 and st.marks == ((None, None),) and st.marks_missing == (1, 2)
    assert not s.submit_feedback("none").ok               # the new pair's marks are not in yet
    assert s.mark_hit(1, False).ok and s.mark_hit(2, False).ok
    assert s.submit_feedback("none").ok
    s.close()
    rec_ = read_journal(s.journal.path.read_text())
    assert rec_.participant.hits[0].tolist() == [False, False] and rec_.participant.marked[0].all()
    s2 = make(tmp_path, participant="P04", waits=True)     # resume: the same marks in force
    assert s2.state().marks[0] == (False, False)
    s2.close()

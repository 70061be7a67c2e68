"""Reading session journals (docs/contracts.md "Journal") into analysis records, and refusing bad ones
with the file, line and column."""
import json
from pathlib import Path

import numpy as np
import pytest

from jaco_teach.analysis import journals as J
from jaco_teach.analysis import records as A
from jaco_teach.analysis import stats as S
from jaco_teach.analysis.tables import load_study

FIX = Path(__file__).parent / "fixtures" / "analysis"
JOURNALS = FIX / "journals"


def _load(name):
    p = JOURNALS / f"{name}.jsonl"
    return A.participant_from_journal(p.read_text(encoding="utf-8"), str(p))


def _lines(*events, trials=2):
    """Journal text from events given as (type, trial, fields); seq and t filled in."""
    evs = [("session_started", 0, dict(participant="X1", group=2, lang="en", trials=trials, config={}))]
    evs += list(events)
    return "".join(json.dumps({"v": 1, "seq": i, "t": 100.0 + i, "type": t, "trial": k, **f}) + "\n"
                   for i, (t, k, f) in enumerate(evs))


def test_fixture_hits_first_hits_and_corrected_mark():
    g1c = _load("G1C")
    # trial 1 movement 2 was marked hit, then corrected to a miss: the last mark counts
    assert g1c.hits.tolist() == [[False, False], [True, False], [False, False], [False, False]]
    assert (A.first_hit_movement(g1c), A.first_hit_trial(g1c), A.total_hits(g1c)) == (3, 2, 1)
    g1b = _load("G1B")
    assert (A.first_hit_movement(g1b), A.first_hit_trial(g1b)) == (9, 5)       # never: 2T+1, T+1
    g2a = _load("G2A")
    assert (A.first_hit_movement(g2a), A.first_hit_trial(g2a), A.total_hits(g2a), A.trials_with_hit(g2a)) == (2, 1, 4, 3)
    assert g2a.finished and g2a.feedback_trials == 4 and g2a.hit_source == "hit_mark" and not g2a.warnings


def test_fixture_usage_rules():
    b = _load("G2B")
    assert b.usage["exploration"].tolist() == [1, 0, 0, 0]     # 2 -> 3, then 3 -> 3 is no change
    assert b.usage["speed"].tolist() == [0, 1, 0, 0]
    assert b.usage["demonstration"].tolist() == [0, 0, 1, 0]
    assert b.usage["fallback_load"].tolist() == [0, 0, 0, 1]
    assert b.usage["fallback_save"].tolist() == [1, 0, 0, 0]
    assert b.usage["guidance"].tolist() == [0, 0, 1, 0]        # the clicked=True control is not a use
    assert b.exploration.tolist() == [2, 3, 3, 3]              # level when each trial's pair was drawn
    assert b.speed.tolist() == [1.0, 1.0, 1.5, 1.5]
    c = _load("G2C")
    assert c.usage["correction"].tolist() == [2, 0, 0, 0]      # both movements marked
    assert c.speed.tolist() == [1.0, 1.0, 1.0, 1.0]            # the replay at 0.5 does not count


def test_outcomes_are_the_fallback_when_nothing_is_marked():
    text = _lines(("pair_proposed", 1, dict(pair_id=1, weights=[])),
                  ("execution", 1, dict(movement=1, replay=False, t_start=0, t_end=1, speed=1.0,
                                        outcome={"hit": False, "distance": 0.3, "rest": [0, 0]})),
                  ("execution", 1, dict(movement=2, replay=False, t_start=0, t_end=1, speed=1.0,
                                        outcome={"hit": True, "distance": 0.0, "rest": [0, 0]})),
                  ("execution", 1, dict(movement=1, replay=True, t_start=0, t_end=1, speed=1.0,
                                        outcome={"hit": True, "distance": 0.0, "rest": [0, 0]})),
                  ("feedback", 1, dict(preference="second", guidance=[False, False],
                                       correction=[False, False], save_fallback=[False, False])))
    p = A.participant_from_journal(text, "x.jsonl")
    assert p.hit_source == "execution outcome"
    assert p.hits.tolist() == [[False, True], [False, False]]        # the replay's hit is not a movement
    assert not p.finished and any("not finished" in w for w in p.warnings)


def test_torn_last_line_is_dropped_with_a_remark():
    text = _lines(("pair_proposed", 1, dict(pair_id=1, weights=[]))) + '{"v":1,"seq":2,"t":1'
    p = A.participant_from_journal(text, "x.jsonl")
    assert any("torn" in w for w in p.warnings)


def _error(text, path="bad.jsonl"):
    with pytest.raises(J.JournalError) as ei:
        A.participant_from_journal(text, path)
    return ei.value


def test_invalid_json_names_line_and_column():
    good = _lines(("pair_proposed", 1, dict(pair_id=1, weights=[])))
    bad = '{"v": 1, "seq": 2, "t": 3.0, "type": "feedback" "trial": 1}'
    e = _error(good + bad + "\n")
    col = bad.index('"trial"') + 1             # where the missing comma should have been
    assert (e.path, e.line, e.column) == ("bad.jsonl", 3, col)
    assert f"bad.jsonl, line 3, column {col}: not valid JSON" in str(e)


@pytest.mark.parametrize("patch, key, message", [
    ({"v": 3}, "v", "version"),
    ({"seq": 5}, "seq", "seq 5 where 1"),
    ({"type": "banana"}, "type", "must be one of"),
    ({"trial": -1}, "trial", "out of range"),
    ({"hit": "yes"}, "hit", "must be bool"),
    ({"movement": 3}, "movement", "must be one of"),
    ({"trial": 7}, "trial", "trials 1..2"),
])
def test_bad_fields_name_line_and_column(patch, key, message):
    ev = {"v": 1, "seq": 1, "t": 101.0, "type": "hit_mark", "trial": 1, "movement": 1, "hit": True,
          "source": "experimenter", "distance": None}
    ev.update(patch)
    raw = json.dumps(ev)
    text = _lines() + raw + "\n"
    e = _error(text)
    assert e.line == 2
    assert e.column == raw.find(f'"{key}"') + 1
    assert message in str(e)


def test_missing_field_and_missing_start():
    e = _error(_lines(("hit_mark", 1, dict(movement=1))))
    assert e.line == 2 and "lacks the field 'hit'" in str(e)
    e = _error(json.dumps({"v": 1, "seq": 0, "t": 1.0, "type": "pair_proposed", "trial": 1}) + "\n")
    assert e.line == 1 and "session_started" in str(e)


def test_empty_line_inside_and_contradicting_restart():
    text = _lines(("pair_proposed", 1, dict(pair_id=1, weights=[])))
    lines = text.split("\n")
    e = _error(lines[0] + "\n\n" + lines[1] + "\n")
    assert e.line == 2 and "empty line" in str(e)
    e = _error(_lines(("session_started", 1, dict(participant="X1", group=1, lang="en", trials=2))))
    assert e.line == 2 and "group=1" in str(e)


def test_load_study_refuses_two_journals_of_one_participant(tmp_path):
    for name in ("a", "b"):
        (tmp_path / f"{name}.jsonl").write_text(_lines(), encoding="utf-8")
    with pytest.raises(J.JournalError, match="also has journal"):
        load_study(tmp_path)
    with pytest.raises(J.JournalError, match="no \\*.jsonl"):
        load_study(tmp_path / "nothing_here")


def test_a_journal_written_by_the_real_session_reads_back(tmp_path):
    """The seam with study.session/study.journal: run a short Group 2 session in-process (fake learner,
    ideal arm, a toy judge) and check the analysis counts what was done."""
    session_mod = pytest.importorskip("jaco_teach.study.session")
    from jaco_teach.study.fakes import FakeLearnerFactory
    from jaco_teach.study.interface import Group, Outcome, Phase
    from jaco_teach.study.journal import Journal
    from jaco_teach.study.ports import KinematicArm

    calls = []

    def judge(t, q):                       # movements alternate miss, hit, miss, hit, ...
        calls.append(1)
        return Outcome(hit=len(calls) % 2 == 0, distance=0.1, rest=(0.0, 0.0))

    cfg = session_mod.SessionConfig(participant="S01", group=Group(2), n_trials=3, seed=3)
    s = session_mod.Session(cfg, FakeLearnerFactory(), KinematicArm(), Journal(tmp_path / "S01.jsonl"), judge=judge)
    wait = lambda: s.wait_for(lambda st: st.phase == Phase.AWAITING_FEEDBACK, 10)  # noqa: E731
    try:
        assert s.start_session().ok
        wait()
        assert s.set_speed(1.2).ok and s.set_exploration(3).ok
        assert s.submit_feedback("second", guidance=(False, True)).ok
        wait()
        assert s.record_control("guidance", [True, False]).ok           # a click, not a use
        assert s.submit_feedback("first", correction=(False, True)).ok
        wait()
        assert s.submit_feedback("both").ok
        s.wait_for(lambda st: st.phase == Phase.FINISHED, 10)
    finally:
        s.close()
    p = A.participant_from_journal((tmp_path / "S01.jsonl").read_text(encoding="utf-8"), "S01.jsonl")
    assert (p.participant, p.group, p.trials, p.finished, p.feedback_trials) == ("S01", 2, 3, True, 3)
    assert p.hit_source == "hit_mark" and p.marked.all()
    assert p.hits.tolist() == [[False, True]] * 3
    assert A.first_hit_movement(p) == 2 and A.total_hits(p) == 3
    assert p.usage["speed"].tolist() == [1, 0, 0] and p.usage["exploration"].tolist() == [1, 0, 0]
    assert p.usage["guidance"].tolist() == [1, 0, 0] and p.usage["correction"].tolist() == [0, 1, 0]
    assert p.exploration.tolist() == [2, 3, 3]
    assert p.speed[1:].tolist() == [1.2, 1.2] and p.speed[0] == 1.0


def test_a_control_before_the_first_pair_belongs_to_trial_1():
    text = _lines(("control", 0, dict(name="exploration", value=4)),
                  ("pair_proposed", 1, dict(pair_id=1, weights=[])),
                  ("control", 1, dict(name="exploration", value=4)))
    p = A.participant_from_journal(text, "x.jsonl")
    assert p.usage["exploration"].tolist() == [1, 0]
    assert p.exploration.tolist() == [4, 4]
    e = _error(_lines(("hit_mark", 0, dict(movement=1, hit=True))))     # no movement before trial 1
    assert e.line == 2 and "trial 0" in str(e)


def test_simulate_study_summary_adapter():
    data = load_study(FIX / "sim")
    g1, g2 = sorted(data.participants, key=lambda p: p.group)
    assert (g1.participant, A.first_hit_movement(g1), A.first_hit_trial(g1)) == ("g1_01", 5, 3)
    assert (A.first_hit_movement(g2), A.first_hit_trial(g2), A.total_hits(g2)) == (4, 2, 1)
    assert g2.usage_totals["correction"] == 2 and g2.usage_totals["fallback_save"] == 1
    assert g2.usage["correction"] is None                      # only totals are in the summary
    assert g2.speed.tolist() == [1.0, 1.1]
    assert g2.exploration.tolist() == [2, 1]                   # a trial record holds the next pair's level
    u = S.usage_frequency([g2])
    assert u.participants_pct["correction"] == 100.0 and u.interactions_pct["correction"] == pytest.approx(100 * 2 / 6)
    corr = {c.variable: c for c in S.usage_correlations([g2])}
    assert corr["guidance"].note == "per-trial uses not recorded"


def test_simulate_study_output_reads_back(tmp_path):
    """The seam with scripts/simulate_study: its real output (one participant per group, 3 trials)."""
    sim = pytest.importorskip("jaco_teach.study.simulate")
    try:
        records = sim.run_study(1, 1, n_trials=3, seed=0, jobs=1, progress=False)
    except ImportError as exc:                                 # extension not built in this checkout
        pytest.skip(f"simulation unavailable: {exc}")
    sim.write_outputs(records, sim.summarise(records, 3), tmp_path)
    data = load_study(tmp_path)
    by_id = {p.participant: p for p in data.participants}
    for r in records:
        p = by_id[r["participant"]]
        assert A.first_hit_movement(p) == r["first_hit_movement"]
        assert A.first_hit_trial(p) == r["first_hit_trial"]
        assert A.total_hits(p) == r["hits"] and A.trials_with_hit(p) == r["trials_with_hit"]

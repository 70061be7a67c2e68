"""The simulated participant on the real Session (study/sim_session.py, study/sim_participant.py):
kinematic arm, simulated clock, minigolf judge, real learner, through the teach interface."""
from __future__ import annotations

import pytest

from jaco_teach.analysis import records as A
from jaco_teach.analysis.tables import load_study
from jaco_teach.study import simulate
from jaco_teach.study.journal import read_events
from jaco_teach.study.sim_session import run_session_participant

KEYS = ("first_hit_movement", "first_hit_trial", "hits", "trials_with_hit")


@pytest.mark.parametrize("seed", [1000, 1002])
def test_group1_on_the_session_gives_the_old_loops_figures(seed):
    # Group 1 uses no control, so the Session's phase rules cannot reorder the learner's calls: the
    # same seeds must give the same preferences and hits as study/simulate.py's own loop.
    old = simulate.run_participant(1, 1, seed, n_trials=8)
    new = run_session_participant(1, 1, seed, n_trials=8)
    assert [new[k] for k in KEYS] == [old[k] for k in KEYS]
    assert [t["preference"] for t in new["trials"]] == [t["preference"] for t in old["trials"]]
    assert [t["hit"] for t in new["trials"]] == [t["hit"] for t in old["trials"]]


def test_the_session_journal_of_a_group2_participant_is_read_by_the_analysis(tmp_path):
    rec = run_session_participant(2, 3, 5004, n_trials=6, journal_dir=tmp_path, t0=1.7e9)
    events = read_events(rec["journal"])
    assert events[0]["type"] == "session_started" and events[0]["config"]["simulated"] is True
    assert events[-1]["type"] in ("session_finished", "learner_state")
    ex = [e for e in events if e["type"] == "execution"]
    assert ex and all(e["t_end"] > e["t_start"] >= 1.7e9 for e in ex)   # simulated seconds from t0
    data = load_study(tmp_path)
    (p,) = data.participants
    assert p.participant == "g2_03" and p.finished and p.feedback_trials == 6
    assert A.first_hit_movement(p) == rec["first_hit_movement"] and A.first_hit_trial(p) == rec["first_hit_trial"]
    assert int(p.hits.sum()) == rec["hits"]

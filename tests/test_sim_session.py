"""The simulated participant on the real Session (study/sim_session.py, study/sim_participant.py):
kinematic arm, simulated clock, minigolf judge, real learner, through the teach interface."""
from __future__ import annotations

import pytest

from jaco_teach.analysis import records as A
from jaco_teach.analysis.tables import load_study
from jaco_teach.learning.feedback import Feedback
from jaco_teach.study import sim_session, simulate
from jaco_teach.study.journal import read_events
from jaco_teach.study.sim_session import run_participant
from jaco_teach.task.execution import judge
from jaco_teach.task.learner_factory import make_learner
from jaco_teach.task.participants import SimulatedParticipant, participant_params



def _group1_by_hand(seed: int, n_trials: int) -> dict:
    """Group 1 without any Session: the learner driven directly (propose, judge each movement, the
    simulated participant's preference, feedback). Group 1 uses no control, so this is the whole rule
    and an independent reference for what the Session must give on the same seeds."""
    parts = sim_session.parts_for()
    learner = make_learner(seed, parts)
    person = SimulatedParticipant(1, seed + 1, parts.task, participant_params(parts.task.participants),
                                  (parts.config.speed.min, parts.config.speed.max))
    prefs, hits = [], []
    for trial in range(1, n_trials + 1):
        pair = learner.propose_pair()
        outs = [judge(tr.t, tr.q, parts.arm, parts.task) for tr in pair.trajectories]
        ans, _ = person.answer((outs[0], outs[1]), trial, learner.n_fallbacks() > 0,
                               applied=(pair.trajectories[0].speed, pair.trajectories[1].speed))
        learner.give_feedback(pair.pair_id, Feedback(ans.preference, ans.guidance, ans.correction,
                                                     ans.save_fallback))
        prefs.append(ans.preference)
        hits.append(bool(outs[0].hit or outs[1].hit))
    return {"preferences": prefs, "hits": hits}


@pytest.mark.parametrize("seed", [1000, 1002])
def test_group1_on_the_session_gives_what_the_learner_gives_by_hand(seed):
    # The Session adds phases, journal and judge around the learner; for Group 1 (no controls) it must
    # change nothing the learner sees.
    ref = _group1_by_hand(seed, 8)
    new = run_participant(1, 1, seed, n_trials=8)
    assert [t["preference"] for t in new["trials"]] == ref["preferences"]
    assert [t["hit"] for t in new["trials"]] == ref["hits"]
    assert new["trials_with_hit"] == sum(ref["hits"])


def test_the_session_journal_of_a_group2_participant_is_read_by_the_analysis(tmp_path):
    rec = run_participant(2, 3, 5004, n_trials=6, journal_dir=tmp_path, t0=1.7e9)
    events = read_events(tmp_path / "g2_03.jsonl")
    assert events[0]["type"] == "session_started" and events[0]["config"]["simulated"] is True
    assert events[-1]["type"] in ("session_finished", "learner_state")
    ex = [e for e in events if e["type"] == "execution"]
    assert ex and all(e["t_end"] > e["t_start"] >= 1.7e9 for e in ex)   # simulated seconds from t0
    data = load_study(tmp_path)
    (p,) = data.participants
    assert p.participant == "g2_03" and p.finished and p.feedback_trials == 6
    assert A.first_hit_movement(p) == rec["first_hit_movement"] and A.first_hit_trial(p) == rec["first_hit_trial"]
    assert int(p.hits.sum()) == rec["hits"]


MODALITY = {"guidance": "guidance", "correction": "correction", "save_fallback": "fallback_save",
            "load_fallback": "fallback_load", "speed": "speed", "exploration": "exploration",
            "demonstration": "demonstration"}


def test_the_session_loop_study_records_what_its_journals_say(tmp_path):
    # simulate_study: the records (CSV/JSON) and the Session's own journals agree, as
    # the analysis reads them (hits, first hits, per-trial uses, the settings each pair ran at).
    n = 8
    recs = simulate.run_study(1, 3, n_trials=n, seed=3, jobs=2, progress=False, journal_dir=tmp_path / "j")
    simulate.write_outputs(recs, simulate.summarise(recs, n), tmp_path / "out")
    data = load_study(tmp_path / "j")
    by_id = {p.participant: p for p in data.participants}
    assert set(by_id) == {r["participant"] for r in recs}
    total = 0
    for r in recs:
        p = by_id[r["participant"]]
        assert p.finished and p.feedback_trials == n
        assert p.hits.tolist() == [[m["hit"] for m in r["movements"] if m["trial"] == k] for k in range(1, n + 1)]
        assert A.first_hit_movement(p) == r["first_hit_movement"] and A.first_hit_trial(p) == r["first_hit_trial"]
        for key, mod in MODALITY.items():
            per_trial = [t["uses"][key] for t in r["trials"]]
            assert p.usage[mod].tolist() == per_trial, (r["participant"], key)
            total += sum(per_trial)
        assert p.exploration.tolist() == [2] + [t["exploration"] for t in r["trials"][:-1]]
        assert p.speed.tolist() == pytest.approx([1.0] + [t["speed"] for t in r["trials"][:-1]])
        assert all(m["perceived"] is not None and m["speed"] > 0 for m in r["movements"])
    assert total > 0          # Group 2 did use meta-modalities

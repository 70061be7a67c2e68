"""simulate_study's session journals: the contracts.md format, read back by the journal's own reader and
by analyze_study, whose per-trial counts must be what the simulation did."""
import json
import re

import numpy as np
import pytest

from jaco_teach.analysis import labels as L
from jaco_teach.analysis import records as A
from jaco_teach.study.journal import Journal, JournalError, read_events
from jaco_teach.analysis.report import write_report
from jaco_teach.analysis.tables import load_study
from jaco_teach.study import sim_session, simulate

N_TRIALS = 5
# record key -> analysis modality (docs/analysis.md, "Modality uses")
MODALITY = {"guidance": "guidance", "correction": "correction", "save_fallback": "fallback_save",
            "load_fallback": "fallback_load", "speed": "speed", "exploration": "exploration",
            "demonstration": "demonstration"}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("sim")
    recs = simulate.run_study(2, 2, n_trials=N_TRIALS, seed=3, jobs=2, progress=False,
                              journal_dir=out / "journals")
    simulate.write_outputs(recs, simulate.summarise(recs, N_TRIALS), out)
    return out, recs


def test_one_journal_per_participant_in_the_contract_format(study):
    out, recs = study
    assert sorted(p.name for p in (out / "journals").glob("*.jsonl")) == \
        sorted(f"{r['participant']}.jsonl" for r in recs)
    for r in recs:
        ev = read_events(out / "journals" / f"{r['participant']}.jsonl")      # seq, version, types checked
        start = ev[0]
        assert start["type"] == "session_started" and start["trial"] == 0
        assert (start["participant"], start["group"], start["trials"]) == (r["participant"], r["group"], N_TRIALS)
        assert start["config"]["simulated"] is True and start["config"]["seed"] == r["seed"]
        assert ev[1]["type"] == "learner_state" and ev[1]["trial"] == 0
        # the Session snapshots the learner as the session finishes, after the finished event
        assert [e["type"] for e in ev[-2:]] == ["session_finished", "learner_state"]
        assert all(b["t"] >= a["t"] for a, b in zip(ev, ev[1:]))               # simulated clock runs forward
        for k in range(1, N_TRIALS + 1):
            tr = [e for e in ev if e["trial"] == k]
            # The pair answered is the trial's last one (a fallback load or a demonstration at the
            # trial's start replaces the pair shown): each movement executed and marked, then speed and
            # exploration while it awaits feedback, then the feedback.
            i = max(j for j, e in enumerate(tr) if e["type"] == "pair_proposed")
            assert [e["type"] for e in tr[i:i + 5]] == ["pair_proposed", "execution", "hit_mark", "execution",
                                                       "hit_mark"]
            (fb,) = [e for e in tr if e["type"] == "feedback"]
            f = tr.index(fb)
            assert f > i and all(e["type"] == "control" and e["name"] in ("speed", "exploration")
                                 for e in tr[i + 5:f])
            moves = [m for m in r["movements"] if m["trial"] == k]
            for e, m in zip((tr[i + 1], tr[i + 3]), moves):
                assert e["movement"] == m["movement"] and e["replay"] is False and e["ok"] is True
                assert e["outcome"]["hit"] == m["hit"] and e["outcome"]["distance"] == pytest.approx(m["closest"])
                assert e["applied_speed"] == pytest.approx(m["speed"]) and e["t_end"] > e["t_start"]
            assert fb["preference"] == r["trials"][k - 1]["preference"]
            controls = [e for e in tr if e["type"] == "control"]
            if r["group"] == 1:
                assert controls == [] and not any(any(fb[f]) for f in ("guidance", "correction", "save_fallback"))


def test_analysis_of_the_journals_matches_the_simulation(study, tmp_path):
    out, recs = study
    data = load_study(out / "journals")
    by_id = {p.participant: p for p in data.participants}
    assert set(by_id) == {r["participant"] for r in recs}
    total = {m: 0 for m in MODALITY}
    for r in recs:
        p = by_id[r["participant"]]
        assert p.hit_source == "hit_mark" and p.finished and p.feedback_trials == N_TRIALS
        assert p.hits.tolist() == [[m["hit"] for m in r["movements"] if m["trial"] == k]
                                   for k in range(1, N_TRIALS + 1)]
        assert A.first_hit_movement(p) == r["first_hit_movement"] and A.first_hit_trial(p) == r["first_hit_trial"]
        for key, mod in MODALITY.items():
            per_trial = [t["uses"][key] for t in r["trials"]]
            assert p.usage[mod].tolist() == per_trial, (r["participant"], key)
            total[key] += sum(per_trial)
        # settings in effect: the level when the pair was proposed, the slider during the executions
        levels = [2] + [t["exploration"] for t in r["trials"][:-1]]
        assert p.exploration.tolist() == levels
        assert p.speed.tolist() == pytest.approx([1.0] + [t["speed"] for t in r["trials"][:-1]])
        # the record's usage totals are the same counts (demonstrations split by the learner's verdict)
        u = r["usage"]
        assert [u[k] for k in ("guidance", "correction", "save_fallback", "load_fallback", "speed", "exploration")] \
            == [sum(t["uses"][k] for t in r["trials"]) for k in ("guidance", "correction", "save_fallback",
                                                                   "load_fallback", "speed", "exploration")]
        assert u["demonstration"] + u["demonstration_refused"] == sum(t["uses"]["demonstration"] for t in r["trials"])
    assert sum(total.values()) > 0 and total["speed"] > 0     # the tiny study did use meta-modalities

    report = write_report(data, tmp_path / "report", n_resamples=1000, bootstrap_resamples=999,
                          formats=("png",)).read_text()
    usage_rows = dict(re.findall(r"^\| ([\w ()]+) \| [\d.]+ \| [\d.na/]+ \| (\d+) \|$", report, re.M))
    g2 = {m: 0 for m in MODALITY}
    for r in recs:
        if r["group"] == 2:
            for k in MODALITY:
                g2[k] += sum(t["uses"][k] for t in r["trials"])
    label = {m: L.modality(MODALITY[m]) for m in MODALITY}      # the report's readable names
    assert {m: int(usage_rows[label[m]]) for m in MODALITY} == g2
    spearman = report[report.index("Modality use and hits per trial"):]
    assert "per-trial uses not recorded" not in spearman
    for m in label.values():
        assert re.search(rf"^\| {re.escape(m)} \| {2 * N_TRIALS} \|", spearman, re.M), m


def test_journal_dir_of_a_rerun_replaces_simulated_journals_only(tmp_path):
    jdir = tmp_path / "j"
    simulate.run_study(1, 1, n_trials=1, seed=0, jobs=1, progress=False, journal_dir=jdir)
    simulate.run_study(0, 1, n_trials=1, seed=0, jobs=1, progress=False, journal_dir=jdir)
    assert [p.name for p in jdir.glob("*.jsonl")] == ["g2_01.jsonl"]      # the stale g1_01 is gone
    real = Journal(jdir / "P07.jsonl", fsync=False)
    real.append("session_started", 0, participant="P07", group=2, lang="de", trials=40, config={"seed": 1})
    real.close()
    before = (jdir / "P07.jsonl").read_bytes()
    with pytest.raises(JournalError, match="P07.jsonl.*did not write"):
        simulate.run_study(0, 1, n_trials=1, seed=0, jobs=1, progress=False, journal_dir=jdir)
    assert (jdir / "P07.jsonl").read_bytes() == before and (jdir / "g2_01.jsonl").exists()


def test_main_writes_journals_unless_told_not_to(tmp_path, capsys):
    rc = simulate.main(["--n1", "1", "--n2", "1", "--trials", "2", "--jobs", "1", "--out", str(tmp_path / "a"),
                        "--no-progress"])
    assert rc == 0 and "analyze_study" in capsys.readouterr().out
    assert len(list((tmp_path / "a" / "journals").glob("*.jsonl"))) == 2
    assert json.load(open(tmp_path / "a" / "summary.json"))["participants"][0]["trials"][0]["uses"]
    rc = simulate.main(["--n1", "1", "--n2", "1", "--trials", "2", "--jobs", "1", "--out", str(tmp_path / "b"),
                        "--no-progress", "--no-journals"])
    assert rc == 0 and not (tmp_path / "b" / "journals").exists()
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "x.jsonl").write_text("not json\n")
    rc = simulate.main(["--n1", "1", "--n2", "0", "--trials", "1", "--jobs", "1", "--out", str(tmp_path / "o"),
                        "--journal-dir", str(tmp_path / "c"), "--no-progress"])
    assert rc == 2 and "x.jsonl" in capsys.readouterr().err


def test_fallback_loads_and_demonstrations_are_journaled(tmp_path, monkeypatch):
    # An eager participant: demonstrates from trial 1 (while nothing hit) and loads the fallback after
    # one trial with nothing near it, so the rare events show up within a few trials.
    orig = sim_session.participant_params
    monkeypatch.setattr(sim_session, "participant_params",
                        lambda sec: dict(orig(sec), demo_after=1, demo_probability=1.0, load_patience=1,
                                         load_margin=0.0, propensity_min=1.0))
    # Whether a load fires within 6 trials depends on the draws; the first of a few seeds where it does
    # is the one whose journal is checked.
    for seed in range(11, 31):
        rec = simulate.run_participant(2, 1, seed, n_trials=6, journal_dir=tmp_path, t0=1.7e9, all_states=True)
        uses = {k: sum(t["uses"][k] for t in rec["trials"]) for k in ("load_fallback", "demonstration")}
        if uses["load_fallback"] > 0:
            break
    assert uses["load_fallback"] > 0 and uses["demonstration"] == 1
    ev = read_events(tmp_path / "g2_01.jsonl")
    assert ev[0]["t"] == 1.7e9
    demo = [e for e in ev if e["type"] == "demonstration"]
    assert len(demo) == 1 and demo[0]["n_samples"] > 100 and demo[0]["duration"] > 1.0
    if demo[0]["used"]:
        assert np.asarray(demo[0]["q_rec"]).shape == (demo[0]["n_samples"], 6)
    names = [e["name"] for e in ev if e["type"] == "control"]
    assert names.count("demonstration_start") == names.count("demonstration_stop") == 1
    # with all_states, a learner state follows every feedback, load and accepted demonstration
    n_states = sum(e["type"] == "learner_state" for e in ev)
    assert n_states == 1 + 6 + uses["load_fallback"] + int(demo[0]["used"])
    p = A.participant_from_journal((tmp_path / "g2_01.jsonl").read_text(), "g2_01.jsonl")
    assert p.usage["fallback_load"].tolist() == [t["uses"]["load_fallback"] for t in rec["trials"]]
    assert p.usage["demonstration"].tolist() == [t["uses"]["demonstration"] for t in rec["trials"]]


def test_run_participant_never_overwrites_a_real_journal(tmp_path):
    real = Journal(tmp_path / "g2_01.jsonl", fsync=False)
    real.append("session_started", 0, participant="g2_01", group=2, lang="de", trials=40, config={})
    real.close()
    with pytest.raises(JournalError, match="did not write"):
        simulate.run_participant(2, 1, 0, n_trials=1, journal_dir=tmp_path)
    assert len(read_events(tmp_path / "g2_01.jsonl")) == 1


def test_a_failed_proposal_is_journaled_as_a_pause_and_a_speed_reset(tmp_path, monkeypatch):
    from jaco_teach.learning.errors import ProposalError
    # The learner port the Session calls (its forks included) fails once: trial 3's first attempt,
    # after the speed was raised.
    real, calls = sim_session._WatchedLearner.propose, []

    def propose(self):
        calls.append(1)
        if len(calls) == 3:
            raise ProposalError("no safe movement (test)", ["test"])
        return real(self)
    monkeypatch.setattr(sim_session._WatchedLearner, "propose", propose)
    rec = simulate.run_participant(2, 1, 5000, n_trials=4, journal_dir=tmp_path)
    assert rec["usage"]["proposal_failed"] == 1 and rec["trials"][1]["speed"] != 1.0   # a real reset
    ev = read_events(tmp_path / "g2_01.jsonl")
    kinds = [(e["type"], e["trial"]) for e in ev]
    i = kinds.index(("session_paused", 2))
    assert kinds[i + 1:i + 4] == [("control", 2), ("session_resumed", 2), ("pair_proposed", 3)]
    assert ev[i + 1]["name"] == "speed" and ev[i + 1]["value"] == 1.0
    p = A.participant_from_journal((tmp_path / "g2_01.jsonl").read_text(), "g2_01.jsonl")
    assert p.usage["speed"].tolist() == [t["uses"]["speed"] for t in rec["trials"]]
    assert rec["trials"][2]["speed"] <= 1.0 + 0.3          # trial 3 starts again from the reset slider


def test_a_new_journal_folder_is_private(tmp_path, caplog):
    # The Session notes a journal folder open to other users (participant data); simulate_study's own
    # new folder is made 0700, so a simulated study prints no such note per participant.
    jdir = tmp_path / "new" / "journals"
    simulate.clear_journal_dir(jdir)
    assert (jdir.stat().st_mode & 0o777) == 0o700
    with caplog.at_level("WARNING", logger="jaco_teach"):
        simulate.run_study(0, 1, n_trials=1, seed=0, jobs=1, progress=False, journal_dir=jdir)
    assert not [r for r in caplog.records if "open to other users" in r.getMessage()]

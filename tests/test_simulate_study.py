"""The simulated study end to end with a small N: real learner, minigolf, parallel workers, outputs."""
import csv
import json

import pytest

from jaco_teach.study import simulate
from jaco_teach.task.stats import compare, first_hit


def test_first_hit_coding():
    assert first_hit([False, True, True], never=4) == 2
    assert first_hit([False] * 3, never=4) == 4


def test_compare_handles_ties_with_the_permutation_test():
    # Heavy ties (many "never hit"): both tests run; the permutation p is exact for small groups.
    x = [41, 41, 41, 5, 7, 9]
    y = [41, 41, 41, 41, 41, 30]
    r = compare(x, y, n_resamples=10 ** 6)
    assert r["p_permutation_method"] == "exact"
    assert 0 < r["p_permutation"] <= 1 and 0 < r["p_exact_mwu"] <= 1
    # U by hand: each x = 41 ties five y = 41 (2.5) and beats y = 30 (1): 3 * 3.5 = 10.5; 5, 7, 9 add 0.
    assert r["U"] == pytest.approx(10.5)
    assert compare(x, x)["p_permutation"] == pytest.approx(1.0)


def test_run_participant_is_deterministic():
    a = simulate.run_participant(2, 1, 123, n_trials=4)
    b = simulate.run_participant(2, 1, 123, n_trials=4)
    assert a == b
    assert len(a["movements"]) == 8 and len(a["trials"]) == 4
    assert 1 <= a["first_hit_movement"] <= 9 and 1 <= a["first_hit_trial"] <= 5


def test_simulate_study_main_writes_csv_and_json(tmp_path, capsys):
    out = tmp_path / "sim"
    rc = simulate.main(["--n1", "2", "--n2", "2", "--trials", "3", "--jobs", "2", "--out", str(out),
                        "--no-progress"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "Group 1 (n=2)" in text and "Group 2 (n=2)" in text and "never hit coded as" in text
    rows = list(csv.DictReader(open(out / "participants.csv")))
    assert [r["group"] for r in rows] == ["1", "1", "2", "2"]
    moves = list(csv.DictReader(open(out / "movements.csv")))
    assert len(moves) == 4 * 3 * 2
    summary = json.load(open(out / "summary.json"))["summary"]
    for g in ("1", "2"):
        s = summary["groups"][g]
        assert set(s) >= {"first_hit_movement", "first_hit_trial", "hits", "share_hitting_per_trial"}
        assert len(s["share_hitting_per_trial"]) == 3
        assert s["first_hit_movement"]["max"] <= 7 and s["first_hit_trial"]["max"] <= 4
    assert set(summary["tests"]) >= {"hits", "first_hit_movement", "first_hit_trial"}
    # per-trial counts agree with per-movement hits
    recs = json.load(open(out / "summary.json"))["participants"]
    for r in recs:
        per_trial = [any(m["hit"] for m in r["movements"] if m["trial"] == k) for k in (1, 2, 3)]
        assert per_trial == [t["hit"] for t in r["trials"]]
        assert r["hits"] == sum(m["hit"] for m in r["movements"])


def test_bad_arguments_are_refused():
    with pytest.raises(SystemExit):
        simulate.main(["--trials", "0", "--no-progress"])


def test_replications_are_independent_studies_summarised_over_seeds(tmp_path, capsys):
    rc = simulate.main(["--n1", "2", "--n2", "3", "--trials", "3", "--jobs", "1", "--seed", "4",
                        "--replications", "3", "--out", str(tmp_path), "--no-progress"])
    assert rc == 0
    out = capsys.readouterr().out
    assert "3 studies of 2 + 3 participants x 3 trials (seeds 4..6)" in out
    rep = json.load(open(tmp_path / "replications.json"))
    assert [r["seed"] for r in rep["studies"]] == [4, 5, 6]
    assert not (tmp_path / "journals").exists()
    # Each study is the single study of that seed, and the over-studies figures are theirs.
    one = simulate.summarise(simulate.run_study(2, 3, 3, 5, 1, progress=False), 3, 5)
    assert rep["studies"][1]["g2_first_hit_trial"] == one["groups"]["2"]["first_hit_trial"]["mean"]
    g2 = [r["g2_first_hit_trial"] for r in rep["studies"]]
    assert rep["over_studies"]["g2_first_hit_trial"]["mean"] == pytest.approx(sum(g2) / 3)
    assert rep["share_g2_first_hit_within_10_trials"] == pytest.approx(sum(v <= 10 for v in g2) / 3)
    power = sum(r["g2_more_hits"] and r["hits_p"] < 0.05 for r in rep["studies"]) / 3
    assert rep["share_g2_more_hits_p_below_0_05"] == pytest.approx(power)
    with pytest.raises(SystemExit):
        simulate.main(["--replications", "0"])


def test_learner_config_runs_the_papers_learner_and_a_bad_file_is_refused(tmp_path, capsys):
    from jaco_teach.config import package_path
    paper = str(package_path("config", "learner_paper.yaml"))
    rc = simulate.main(["--n1", "0", "--n2", "1", "--trials", "2", "--jobs", "1", "--out", str(tmp_path / "p"),
                        "--no-progress", "--learner-config", paper])
    assert rc == 0
    summary = json.load(open(tmp_path / "p" / "summary.json"))["summary"]
    assert summary["learner_config"] == paper
    first = json.loads((tmp_path / "p" / "journals" / "g2_01.jsonl").read_text().splitlines()[1])
    state = json.loads(first["state"])
    assert first["type"] == "learner_state"
    assert state["config"]["proposal"]["mirrored"] is False and state["config"]["speed"]["limit_policy"] == "clamp"
    bad = tmp_path / "bad.yaml"
    bad.write_text("proposal:\n  mirrored: perhaps\n")
    rc = simulate.main(["--n1", "0", "--n2", "1", "--trials", "1", "--jobs", "1", "--out", str(tmp_path / "b"),
                        "--no-progress", "--learner-config", str(bad)])
    assert rc == 2 and "mirrored" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()


def test_a_world_of_the_family_runs_a_study_and_says_which(tmp_path, capsys):
    out = tmp_path / "w"
    rc = simulate.main(["--n1", "2", "--n2", "2", "--trials", "2", "--jobs", "1", "--out", str(out), "--no-progress",
                        "--world", "development:1", "--no-journals"])
    assert rc == 0
    summary = json.load(open(out / "summary.json"))
    assert summary["summary"]["world"] == "development:1"
    assert summary["participants"][0]["seed"] == 1000
    # The world's own task: its ball is not the shipped one.
    from jaco_teach.task.worlds import world
    parts = simulate.parts_for(None, "development:1")
    assert parts.task.ball == world("development", 1).task.ball != simulate.parts_for().task.ball
    assert simulate.main(["--world", "development:99", "--no-progress", "--out", str(out)]) == 2
    assert "development:99" in capsys.readouterr().err


def test_worlds_report_the_targets_per_world_and_over_the_set(tmp_path, capsys):
    out = tmp_path / "ws"
    rc = simulate.main(["--n1", "2", "--n2", "2", "--trials", "2", "--jobs", "1", "--out", str(out), "--no-progress",
                        "--worlds", "development", "--world-indices", "0,3", "--studies-per-world", "2"])
    assert rc == 0
    res = json.load(open(out / "worlds.json"))
    assert [r["world"]["name"] for r in res["worlds"]] == ["development/00", "development/03"]
    assert [r["seeds"] for r in res["worlds"]] == [[0, 1], [300, 301]]
    s = res["summary"]
    assert s["n_worlds"] == 2 and s["n_studies"] == 4
    g2 = [r["mean"]["g2_first_hit_trial"] for r in res["worlds"]]
    assert s["share_worlds_g2_within_10"] == pytest.approx(sum(x <= 10 for x in g2) / 2)
    assert set(s["targets"]) == {"g2_within_10_in_80pct_of_worlds", "g2_more_hits_p05_in_80pct_of_studies",
                                 "g1_within_25"}
    text = capsys.readouterr().out
    assert "development/03" in text and "target 80 %" in text
    assert simulate.main(["--worlds", "nowhere", "--no-progress", "--out", str(out)]) == 2

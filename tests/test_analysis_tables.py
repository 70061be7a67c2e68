"""The tidy tables of ``jaco_teach.analysis.load_study`` against the "known" fixture study, whose every
value is worked out by hand from its journals (tests/fixtures/analysis/known/make_fixture.py says what
each participant did), and their CSV and Parquet files."""
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from jaco_teach.analysis import load_study, write_tables
from jaco_teach.analysis.columns import EXECUTION_COLUMNS, PARTICIPANT_COLUMNS, TRIAL_COLUMNS
from jaco_teach.analysis.questionnaire import QuestionnaireError

K = Path(__file__).parent / "fixtures" / "analysis" / "known"
NA = None


@pytest.fixture(scope="module")
def study():
    return load_study(K / "journals", K / "satisfaction.csv", K / "sus.csv", K / "ranking.csv")


def _col(df, name):
    return [None if (v is pd.NA or (isinstance(v, float) and math.isnan(v))) else v for v in df[name].tolist()]


def test_columns_and_dtypes_follow_the_schema(study):
    for df, schema in ((study.executions, EXECUTION_COLUMNS), (study.trials, TRIAL_COLUMNS),
                       (study.per_participant, PARTICIPANT_COLUMNS)):
        assert list(df.columns) == list(schema)
        assert [str(t) for t in df.dtypes] == [d for d, _, _ in schema.values()]


def test_execution_rows(study):
    e = study.executions
    # K1A: 2 showings + 1 replay of m1 in trial 1, 2 showings in trial 2; K1B: 2 + a failed showing and
    # its repeat; K2A and K2B: 4 each
    assert _col(e, "participant") == ["K1A"] * 5 + ["K1B"] * 4 + ["K2A"] * 4 + ["K2B"] * 4
    assert _col(e, "movement_index") == [1, 2, 1, 3, 4, 1, 2, 3, 3, 1, 2, 3, 4, 1, 2, 3, 4]
    assert _col(e, "replay") == [False, False, True] + [False] * 14
    assert _col(e, "replay_number") == [0, 0, 1] + [0] * 14
    assert _col(e, "ok") == [True] * 7 + [False] + [True] * 9
    # the replay and the failed showing are not the movements the hits are about
    assert _col(e, "counted") == [True, True, False, True, True, True, True, False] + [True] * 9
    assert _col(e, "hit") == [False, False, NA, True, False, False, False, NA, False,
                              False, True, True, False, False, False, False, False]
    assert _col(e, "hit_source") == ["experimenter"] * 2 + [NA] + ["experimenter"] * 4 + [NA] + \
        ["experimenter"] * 5 + ["sim"] * 4
    assert _col(e, "distance_m") == [0.5, 0.4, NA, 0.0, 0.3, 0.8, 0.6, NA, 0.2, 0.25, 0.0, 0.0, 0.1,
                                     0.7, 0.5, 0.9, 0.35]
    assert _col(e, "duration_s") == [2.0] * 7 + [1.0, 2.0, 2.0, 2.0, 1.5, 1.5, 3.0, 3.0, 3.0, 3.0]
    # K2A asked 1.5 after trial 1 and got 1.3 (clamped); K2B's simulated journal says 0.9 applied
    assert _col(e, "speed_asked")[9:13] == [1.0, 1.0, 1.5, 1.5]
    assert _col(e, "speed_effective")[9:] == [1.0, 1.0, 1.3, 1.3, 0.9, 0.9, 0.9, 0.9]
    assert _col(e, "rest_x_m")[13:] == [0.1, 0.3, 0.0, 0.6] and _col(e, "rest_x_m")[0] is None
    assert _col(e, "contact")[13:] == [True, True, False, True]
    # decision time is the trial's: K1A 21 - 18 (after the replay) = 3, 30 - 28 = 2; K1B 112 - 108 = 4,
    # trial 2 unanswered; K2A 1012 - 1008 = 4, 1024 - 1018 = 6; K2B simulated: 0
    assert _col(e, "decision_time_s") == [3.0, 3.0, 3.0, 2.0, 2.0, 4.0, 4.0, NA, NA, 4.0, 4.0, 6.0, 6.0,
                                          0.0, 0.0, 0.0, 0.0]
    assert _col(e, "exploration_level")[9:13] == [2, 2, 3, 3]
    assert _col(e, "guidance")[9:13] == [False, True, False, False]
    assert _col(e, "fallback_save")[9:13] == [False, False, True, False]
    assert _col(e, "correction")[13:] == [False, False, True, False]
    assert _col(e, "trial_uses_speed")[9:13] == [1, 1, 0, 0]
    assert _col(e, "journal_line")[:3] == [4, 6, 9]          # the replay follows its control on line 8


def test_trial_rows(study):
    t = study.trials
    assert list(zip(_col(t, "participant"), _col(t, "trial"))) == [
        ("K1A", 1), ("K1A", 2), ("K1B", 1), ("K1B", 2), ("K2A", 1), ("K2A", 2), ("K2B", 1), ("K2B", 2)]
    assert _col(t, "completed") == [True, True, True, False, True, True, True, True]
    assert _col(t, "preference") == ["second", "first", "none", NA, "second", "first", "both", "second"]
    assert _col(t, "hits") == [0, 1, 0, 0, 1, 1, 0, 0]
    assert _col(t, "best_distance_m") == [0.4, 0.0, 0.6, 0.2, 0.0, 0.0, 0.5, 0.35]
    assert _col(t, "distance_2_m")[3] is None                 # K1B never showed movement 2 of trial 2
    assert _col(t, "decision_time_s") == [3.0, 2.0, 4.0, NA, 4.0, 6.0, 0.0, 0.0]
    assert _col(t, "replays_1") == [1, 0, 0, 0, 0, 0, 0, 0]
    assert _col(t, "speed_effective") == [1.0, 1.0, 1.0, 1.0, 1.0, 1.3, 0.9, 0.9]
    assert _col(t, "exploration_level") == [2, 2, 2, 2, 2, 3, 2, 2]
    assert _col(t, "guidance_2") == [False, False, False, NA, True, False, False, False]
    assert _col(t, "t_shown") == [9.0, 22.0, 102.0, 113.0, 1002.0, 1013.0, 2000.0, 2006.0]


def test_participant_rows(study):
    pp = study.per_participant
    assert _col(pp, "participant") == ["K1A", "K1B", "K2A", "K2B"]
    assert _col(pp, "finished") == [True, False, True, True]
    assert _col(pp, "trials_completed") == [2, 1, 2, 2]
    # never hit: 2T + 1 = 5 per movement, T + 1 = 3 per trial
    assert _col(pp, "first_hit_movement") == [3, 5, 2, 5]
    assert _col(pp, "first_hit_trial") == [2, 3, 1, 3]
    assert _col(pp, "never_hit") == [False, True, False, True]
    assert _col(pp, "hits") == [1, 0, 2, 0]
    assert _col(pp, "uses_total") == [0, 0, 4, 1]             # K2A: guidance, speed, exploration, save
    assert _col(pp, "replays") == [1, 0, 0, 0]
    assert _col(pp, "speed_asked_mean") == [1.0, 1.0, 1.25, 1.0]
    assert _col(pp, "decision_time_median_s") == [2.5, 4.0, 5.0, 0.0]
    # K1A 0..31 s; K1B 100..218.5 s of which 100 s paused; K2A 1000..1025; K2B 2000..2012
    assert _col(pp, "session_length_min") == pytest.approx([31 / 60, 118.5 / 60, 25 / 60, 12 / 60])
    assert _col(pp, "paused_min") == pytest.approx([0, 100 / 60, 0, 0])
    # satisfaction: K2A's row is misspelt K2-A, K1B has none; SUS and ranking only for K2A / K2B
    assert _col(pp, "satisfaction") == [2, NA, NA, 4]
    assert _col(pp, "sus_guidance") == [NA, NA, 100.0, NA]     # (5-1)*5 + (5-1)*5 = 40 -> 100
    assert _col(pp, "sus_correction") == [NA, NA, 50.0, NA]
    assert _col(pp, "rank_speed") == [NA, NA, 2, NA] and _col(pp, "rank_correction") == [NA, NA, NA, 1]


def test_cross_check_lists_both_ways_and_the_encoding_guess(study):
    by_kind = {c.kind: c for c in study.checks}
    sat = by_kind["satisfaction"]
    assert sat.missing == ["K1B", "K2A"]
    assert sat.unknown == {"K2-A": (3, ["K2A"]), "X9": (5, [])}
    assert "did you mean K2A?" in "\n".join(sat.lines())
    assert by_kind["sus"].missing == ["K2B"] and not by_kind["sus"].unknown
    assert by_kind["ranking"].ok
    assert [r.participant for r in study.satisfaction] == ["K1A", "K2B"]      # unknown ids not counted
    # ranking.csv is Windows-1252 (semicolons, CRLF, German quotes): read, with a note
    assert [r.reason for r in study.ranking] == ["Führung war schön", "Geschwindigkeit größer", "„so nicht“ hilft"]
    (note,) = study.notes
    assert "ranking.csv is not UTF-8" in note and "Windows-1252" in note and "ß ö ü" in note


def test_an_explicit_encoding_is_used_without_a_note(tmp_path):
    s = load_study(K / "journals", ranking=K / "ranking.csv", encoding="cp1252")
    assert s.notes == [] and s.ranking[0].reason == "Führung war schön"
    with pytest.raises(QuestionnaireError, match="line 2.*not utf-8"):
        load_study(K / "journals", ranking=K / "ranking.csv", encoding="utf-8")


def test_csv_and_parquet_round_trip(study, tmp_path):
    paths = write_tables(study, tmp_path)
    assert sorted(p.name for p in paths) == sorted(
        [f"{n}.{x}" for n in ("executions", "trials", "participants") for x in ("csv", "parquet")] + ["codebook.md"])
    for name, df in (("executions", study.executions), ("trials", study.trials),
                     ("participants", study.per_participant)):
        back = pd.read_parquet(tmp_path / f"{name}.parquet")
        pd.testing.assert_frame_equal(back, df)
        csv = pd.read_csv(tmp_path / f"{name}.csv")
        assert list(csv.columns) == list(df.columns) and len(csv) == len(df)
    csv = pd.read_csv(tmp_path / "executions.csv")
    assert csv["replay"].tolist()[:3] == [0, 0, 1]             # booleans as 1/0
    assert np.isnan(csv["hit"][2])                               # unknown is empty
    assert "| decision_time_s | float64 | s |" in (tmp_path / "codebook.md").read_text(encoding="utf-8")


def test_several_folders_and_a_participant_in_two(tmp_path):
    import shutil
    a, b = tmp_path / "day1", tmp_path / "day2"
    a.mkdir(), b.mkdir()
    for pid, d in (("K1A", a), ("K2A", a), ("K1B", b), ("K2B", b)):
        shutil.copy(K / "journals" / f"{pid}.jsonl", d)
    s = load_study([a, b])
    assert [p.participant for p in s.participants] == ["K1A", "K1B", "K2A", "K2B"]
    shutil.copy(K / "journals" / "K1A.jsonl", b / "K1A_copy.jsonl")
    with pytest.raises(Exception, match="also has journal"):
        load_study([a, b])

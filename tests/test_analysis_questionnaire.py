"""Questionnaire CSV schemas: good files parse, malformed ones name file, line and column."""
from pathlib import Path

import pytest

from jaco_teach.analysis import questionnaire as Q

FIX = Path(__file__).parent / "fixtures" / "analysis"


def test_fixture_files_parse():
    sat = Q.read_satisfaction(FIX / "satisfaction.csv")
    assert [(r.participant, r.group, r.satisfaction) for r in sat][:2] == [("G1A", 1, 3), ("G1B", 1, 2)]
    sus = Q.read_sus(FIX / "sus.csv")
    assert len(sus) == 16 and sus[0].items == (5, 2) * 5 and sus[0].modality == "guidance"
    rk = Q.read_ranking(FIX / "ranking.csv")
    assert len(rk) == 16
    assert rk[0].reason == "Man sagt direkt, was gut war"          # quoted comma and umlaut-free text
    multi = next(r for r in rk if r.participant == "G2B" and r.modality == "fallback")
    assert multi.reason == "gut als Sicherung\nwenn es schlechter wird" and multi.line == 9
    after = next(r for r in rk if r.participant == "G2B" and r.modality == "correction")
    assert after.line == 11                                            # the two-line row moved it down


def test_semicolons_bom_column_order_and_case():
    text = "\ufeffSatisfaction;Participant;Group\n4;P1;2\n\n"
    rows = Q.parse_satisfaction(text, "s.csv")
    assert rows == [Q.SatisfactionRow("P1", 2, 4, 2, 3)]
    # unnamed empty trailing columns of a spreadsheet export are harmless
    assert Q.parse_satisfaction("participant,group,satisfaction,,\nP1,1,3,,\n")[0].satisfaction == 3


def _err(parse, text, path="q.csv"):
    with pytest.raises(Q.QuestionnaireError) as ei:
        parse(text, path)
    return ei.value


@pytest.mark.parametrize("text, line, column, words", [
    ("participant,group,satisfaction\nP1,1,6\n", 2, 3, "out of range"),
    ("participant,group,satisfaction\nP1,1,3\nP2,x,3\n", 3, 2, "not a whole number"),
    ("participant,group,satisfaction\nP1,1,\n", 2, 3, "missing satisfaction"),
    ("participant,group,satisfaction\n,1,3\n", 2, 1, "missing participant"),
    ("participant,group,satisfaction\nP1,1,3\nP1,1,4\n", 3, 1, "already given on line 2"),
    ("participant,group,satisfaction\nP1,1\n", 2, 3, "2 fields"),
    ("participant,groop,satisfaction\n", 1, 2, "unknown column 'groop'"),
    ("participant,satisfaction\n", 1, 0, "lacks the column(s) ['group']"),
    ("participant,group,group,satisfaction\n", 1, 3, "appears twice"),
    ("", 1, 0, "empty file"),
    ("participant,group,satisfaction,,\nP1,1,3,,x\n", 2, 5, "column without a name"),
])
def test_satisfaction_errors(text, line, column, words):
    e = _err(Q.parse_satisfaction, text)
    assert (e.path, e.line, e.column) == ("q.csv", line, column)
    assert words in str(e)
    assert str(e).startswith(f"q.csv, line {line}")


SUS_HEAD = "participant,modality," + ",".join(f"q{i}" for i in range(1, 11)) + "\n"


def test_sus_errors():
    e = _err(Q.parse_sus, SUS_HEAD + "P1,guidance,5,1,5,1,5,1,5,1,5,0\n")
    assert (e.line, e.column, e.column_name) == (2, 12, "q10")
    assert "column 12 (q10)" in str(e) and "SUS item 10" in str(e)
    e = _err(Q.parse_sus, SUS_HEAD + "P1,teleport,5,1,5,1,5,1,5,1,5,1\n")
    assert (e.line, e.column) == (2, 2) and "unknown modality" in str(e)
    e = _err(Q.parse_sus, SUS_HEAD + "P1,Speed,5,1,5,1,5,1,5,1,5,1\nP1,speed,3,3,3,3,3,3,3,3,3,3\n")
    assert e.line == 3 and "already given on line 2" in str(e)


RANK_HEAD = "participant,modality,rank,reason,reason_category\n"


def test_ranking_errors():
    e = _err(Q.parse_ranking, RANK_HEAD + "P1,guidance,1,,\nP1,speed,1,,\n")
    assert (e.line, e.column) == (3, 3) and "rank 1 of 'P1' already given" in str(e)
    e = _err(Q.parse_ranking, RANK_HEAD + "P1,guidance,1,,\nP1,speed,3,,\n")
    assert (e.line, e.column) == (3, 3) and "without gaps" in str(e)
    e = _err(Q.parse_ranking, RANK_HEAD + "P1,guidance,7,,\n")
    assert "out of range" in str(e)
    e = _err(Q.parse_ranking, RANK_HEAD + 'P1,guidance,1,"never closed,\n')
    assert e.line == 2 and "not valid CSV" in str(e)


def test_file_errors(tmp_path):
    p = tmp_path / "s.csv"
    p.write_bytes(b"participant,group,satisfaction\nP\xfc1,1,3\n")
    with pytest.raises(Q.QuestionnaireError) as ei:
        Q.read_satisfaction(p, encoding="utf-8")          # told it is UTF-8: it is not
    assert ei.value.line == 2 and "not utf-8" in str(ei.value) and str(p) in str(ei.value)
    with pytest.raises(Q.QuestionnaireError, match="cannot read"):
        Q.read_sus(tmp_path / "missing.csv")

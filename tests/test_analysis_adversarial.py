"""Hostile and broken inputs: every one gives a clear error naming the file (and the line where there is
one), through the library and through ``analyze_study`` (exit code 2, no traceback), and allocates
nothing unreasonable."""
import json
import os
import shutil
from pathlib import Path

import pytest

from jaco_teach.analysis import JournalError, load_study
from jaco_teach.analysis.cli import main
from jaco_teach.study.journal_format import MAX_TRIALS
from jaco_teach.analysis.questionnaire import MAX_ERRORS, QuestionnaireError, parse_satisfaction, read_sus

FIX = Path(__file__).parent / "fixtures" / "analysis"


def _start(trials=2, **over):
    ev = {"v": 1, "seq": 0, "t": 1.0, "type": "session_started", "trial": 0, "participant": "X1", "group": 2,
          "lang": "de", "trials": trials, "config": {}}
    ev.update(over)
    return json.dumps(ev)


def _second(**fields):
    ev = {"v": 1, "seq": 1, "t": 2.0, "type": "pair_proposed", "trial": 1, "pair_id": 1, "weights": []}
    ev.update(fields)
    return json.dumps(ev)


JOURNALS = {
    # (file text, expected line, words in the message)
    "huge_trial_count": (_start(trials=10 ** 15) + "\n", 1, f"out of range [1, {MAX_TRIALS}]"),
    "huge_trial_number": (_start() + "\n" + _second(trial=10 ** 18) + "\n", 2, "trials 1..2"),
    "deeply_nested": (_start(config={}) + "\n" + _second().replace('"weights": []', '"weights": ' + "[" * 100_000 + "]" * 100_000) + "\n",
                      2, "nested too deeply"),
    "endless_integer": (_start() + "\n" + _second().replace('"pair_id": 1', '"pair_id": ' + "9" * 5000) + "\n",
                        2, "4300 digits"),
    "not_an_object": (_start() + "\n[1, 2, 3]\n", 2, "must be a JSON object"),
    "nan_time": (_start() + "\n" + _second().replace('"t": 2.0', '"t": NaN') + "\n", 2, "'t' must be number"),
    # NULs at the very end are a crash's unacknowledged tail (dropped with a note); inside, damage
    "nul_bytes": (_start() + "\n\x00\x00\x00\n" + _second() + "\n", 2, "not valid JSON"),
    "huge_value_in_error": (_start() + "\n" + _second(trial="x" * 100_000) + "\n", 2, "must be int"),
}


@pytest.mark.parametrize("name", sorted(JOURNALS))
def test_adversarial_journal_gives_file_and_line(name, tmp_path, capsys):
    text, line, words = JOURNALS[name]
    d = tmp_path / "j"
    d.mkdir()
    (d / f"{name}.jsonl").write_text(text, encoding="utf-8")
    with pytest.raises(JournalError) as ei:
        load_study(d)
    e = ei.value
    assert (Path(e.path).name, e.line) == (f"{name}.jsonl", line)
    assert f"{name}.jsonl, line {line}" in str(e) and words in str(e)
    assert len(str(e)) < 400                       # a hostile value is not copied into the message
    assert main([str(d), "-o", str(tmp_path / "out"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert f"{name}.jsonl, line {line}" in err and "Traceback" not in err


def test_a_folder_named_like_a_journal(tmp_path, capsys):
    d = tmp_path / "j"
    shutil.copytree(FIX / "journals", d)
    (d / "x.jsonl").mkdir()
    with pytest.raises(JournalError, match=r"x\.jsonl: is a folder, not a journal file"):
        load_study(d)
    assert main([str(d), "-o", str(tmp_path / "out"), "--no-progress"]) == 2
    assert "x.jsonl: is a folder" in capsys.readouterr().err


def test_a_fifo_and_a_symlink_loop(tmp_path):
    d = tmp_path / "j"
    d.mkdir()
    os.mkfifo(d / "pipe.jsonl")                     # reading it would block forever
    with pytest.raises(JournalError, match="not a regular file"):
        load_study(d)
    os.unlink(d / "pipe.jsonl")
    os.symlink(d / "loop.jsonl", d / "loop.jsonl")
    with pytest.raises(JournalError, match="loop.jsonl: cannot read"):
        load_study(d)


def test_a_journal_that_is_not_utf8(tmp_path):
    d = tmp_path / "j"
    d.mkdir()
    (d / "x.jsonl").write_bytes(_start().encode() + b"\n" + _second().encode().replace(b"pair_id", b"p\xe4ir_id") + b"\n")
    with pytest.raises(JournalError, match=r"x\.jsonl, line 2, column \d+: not UTF-8"):
        load_study(d)


def test_a_broken_summary_json(tmp_path):
    (tmp_path / "summary.json").write_text('{"summary": {"n_trials": 1000000000000}, "participants": []}')
    with pytest.raises(JournalError, match="summary.json.*n_trials"):
        load_study(tmp_path)


# --------------------------------------------------------------------------------------------------
# Questionnaires
# --------------------------------------------------------------------------------------------------

def test_all_errors_of_a_file_at_once():
    text = "participant,group,satisfaction\nP1,3,3\nP2,1,9\nP3,1,3\n,1,2\nP3,2,x\n"
    with pytest.raises(QuestionnaireError) as ei:
        parse_satisfaction(text, "s.csv")
    e = ei.value
    assert [(x.line, x.column) for x in e.errors] == [(2, 2), (3, 3), (5, 1), (6, 1), (6, 3)]
    lines = str(e).split("\n")
    assert lines[0] == "s.csv, line 2, column 2 (group): group 3 is out of range (expected 1..2)"
    assert lines[3] == "s.csv, line 6, column 1 (participant): participant 'P3' already given on line 4"
    assert len(lines) == 5 and (e.line, e.column) == (2, 2)


def test_errors_are_capped_with_a_count():
    text = "participant,group,satisfaction\n" + "".join(f"P{i},7,3\n" for i in range(MAX_ERRORS + 50))
    with pytest.raises(QuestionnaireError) as ei:
        parse_satisfaction(text, "s.csv")
    assert len(ei.value.errors) == MAX_ERRORS + 1 and str(ei.value).endswith("... and 50 more errors in this file")


@pytest.mark.parametrize("content, words", [
    (b"participant,modality,q1\n\x00\n", "line 2: contains NUL bytes, so it is binary data"),
    (b"PK\x03\x04\x14\x00\x06\x00\x08\x00\x00\x00!\x00", "an Excel workbook (.xlsx), not a CSV"),
    (b"participant,modality," + b",".join(b"q%d" % i for i in range(1, 11)) + b"\nP1,guidance,1,1,1,1,1,1,1,1,1,"
     + b"9" * 30 + b"\n", "is not a whole number"),
])
def test_adversarial_csv(content, words, tmp_path):
    p = tmp_path / "sus.csv"
    p.write_bytes(content)
    with pytest.raises(QuestionnaireError) as ei:
        read_sus(p)
    assert str(p) in str(ei.value) and words in str(ei.value) and len(str(ei.value)) < 2000


def test_a_folder_as_questionnaire_and_strict_mode(tmp_path, capsys):
    (tmp_path / "sus.csv").mkdir()
    with pytest.raises(QuestionnaireError, match="is a folder"):
        read_sus(tmp_path / "sus.csv")
    known = FIX / "known"
    args = [str(known / "journals"), "--satisfaction", str(known / "satisfaction.csv"), "-o", str(tmp_path / "o"),
            "--no-progress"]
    assert main(args + ["--strict"]) == 2
    err = capsys.readouterr().err
    assert "no row for 2 participant(s) with a journal: K1B, K2A" in err and "'K2-A' has no journal (did you mean K2A?)" in err

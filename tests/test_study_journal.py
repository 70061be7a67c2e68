"""The session journal: format, fsync'd appends, torn tails, malformed files; and its export."""
from __future__ import annotations

import json

import numpy as np
import pytest

from jaco_teach.study.journal import Journal, JournalError, journal_path, read_events


def test_append_format_and_round_trip(tmp_path):
    clock = iter([10.0, 11.5, 12.25])
    j = Journal(tmp_path / "P1.jsonl", clock=lambda: next(clock))
    j.append("session_started", 0, participant="P1", group=2, lang="de", trials=40, config={})
    j.append("pair_proposed", 1, pair_id=0, weights=np.arange(4.0).reshape(2, 2))
    j.append("execution", 1, movement=1, replay=False, t_start=1.0, t_end=2.0, speed=1.0,
             outcome={"hit": False, "distance": float("nan"), "rest": [0.1, 0.2]})
    j.close()
    lines = (tmp_path / "P1.jsonl").read_text().splitlines()
    first = json.loads(lines[0])
    assert first == {"v": 2, "seq": 0, "t": 10.0, "type": "session_started", "trial": 0,
                     "participant": "P1", "group": 2, "lang": "de", "trials": 40, "config": {}}
    ev = read_events(tmp_path / "P1.jsonl")
    assert ev[1]["weights"] == [[0.0, 1.0], [2.0, 3.0]]
    assert ev[2]["outcome"]["distance"] is None          # NaN has no JSON form: null
    j2 = Journal(tmp_path / "P1.jsonl")
    assert j2.next_seq == 3 and j2.append("session_paused", 1)["seq"] == 3
    j2.close()


def test_torn_tail_is_dropped_and_cut(tmp_path):
    p = tmp_path / "P2.jsonl"
    j = Journal(p)
    j.append("session_started", 0, participant="P2")
    j.close()
    good = p.read_bytes()
    p.write_bytes(good + b'{"v":1,"seq":1,"t":3.0,"type":"feed')
    assert len(read_events(p)) == 1
    j = Journal(p)
    assert p.read_bytes() == good
    assert j.append("session_paused", 0)["seq"] == 1
    j.close()
    assert [e["seq"] for e in read_events(p)] == [0, 1]


@pytest.mark.parametrize("content, match", [
    (b'{"v":1,"seq":0,"t":1,"type":"session_started","trial":0}\nnot json\n{"v":1}\n', "line 2, column 1: not valid JSON"),
    (b'{"v":3,"seq":0,"t":1,"type":"session_started","trial":0}\n', "version"),
    (b'{"v":2,"seq":0,"t":1,"type":"session_started","trial":0}\n{"v":1,"seq":1,"t":1,"type":"control","trial":0}\n',
     "version 1 after"),
    (b'{"v":1,"seq":1,"t":1,"type":"session_started","trial":0}\n', "seq"),
    (b'{"v":1,"seq":0,"t":1,"type":"party","trial":0}\n', "unknown event type"),
])
def test_malformed_journals_are_refused_with_the_line(tmp_path, content, match):
    p = tmp_path / "bad.jsonl"
    p.write_bytes(content)
    with pytest.raises(JournalError, match=match):
        read_events(p)
    with pytest.raises(JournalError):
        Journal(p)
    assert p.read_bytes() == content                      # never "repaired" away


def test_participant_ids_are_plain(tmp_path):
    assert journal_path(tmp_path, "P-01_a").name == "P-01_a.jsonl"
    for bad in ("", "../x", "a/b", "a b"):
        with pytest.raises(JournalError):
            journal_path(tmp_path, bad)


def test_unknown_type_and_reserved_fields_refused(tmp_path):
    j = Journal(tmp_path / "P3.jsonl")
    with pytest.raises(JournalError):
        j.append("gossip", 0)
    with pytest.raises(JournalError):
        j.append("control", 0, seq=5)
    assert j.next_seq == 0
    j.close()


def test_second_writer_is_refused(tmp_path):
    j = Journal(tmp_path / "P4.jsonl")
    with pytest.raises(JournalError, match="in use"):
        Journal(tmp_path / "P4.jsonl")
    j.close()
    Journal(tmp_path / "P4.jsonl").close()

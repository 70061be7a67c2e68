"""The journal under failure (issue 19): a write that fails leaves nothing behind and nothing in effect,
the session refuses every call alike and goes on once the disk has space; participant files are
private; unacknowledged tails are cut and reported, damage in the middle refused."""
from __future__ import annotations

import errno
import json
import logging
import os
import shutil
import stat
import subprocess

import numpy as np
import pytest

from jaco_teach.study.fakes import FakeLearnerFactory
from jaco_teach.study.interface import Group, Outcome, Phase
from jaco_teach.study.journal import (Journal, JournalError, JournalWriteError, read_events, scan,
                                      unacknowledged_tail)
from jaco_teach.study.ports import KinematicArm
from jaco_teach.study.session import Session, SessionConfig

AWAIT = lambda st: st.phase == Phase.AWAITING_FEEDBACK  # noqa: E731
DONE = lambda st: st.phase == Phase.FINISHED  # noqa: E731
PAUSED = lambda st: st.phase == Phase.PAUSED  # noqa: E731
ENOSPC = OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def toy_judge(t, q):
    end = float(q[-1, 0])
    return Outcome(hit=end > 0, distance=abs(end), rest=(end, 0.0))


class Disk:
    """The journal's os.write/os.fsync seam: ``full`` makes writes fail with ENOSPC after writing
    ``partial`` bytes of the line (a torn line as a real full disk leaves); ``only`` limits the
    failure to lines holding that text."""

    def __init__(self):
        self.full, self.partial, self.only, self.fsync_error = False, 0, None, None

    def write(self, fd, data):
        if self.full and (self.only is None or self.only in bytes(data)):
            if self.partial:
                os.write(fd, bytes(data[:self.partial]))
            raise ENOSPC
        return os.write(fd, data)

    def sync(self, fd):
        if self.fsync_error is not None:
            raise self.fsync_error
        os.fsync(fd)


def session(tmp_path, disk=None, n_trials=5, participant="P01", **kw):
    cfg = SessionConfig(participant=participant, group=Group(2), n_trials=n_trials, seed=7, **kw)
    io = dict(write=disk.write, sync=disk.sync) if disk is not None else {}
    return Session(cfg, FakeLearnerFactory(), KinematicArm(), Journal(tmp_path / f"{participant}.jsonl", **io),
                   judge=toy_judge)


# ---------------------------------------------------------------------------------------- the writer
def test_a_failed_write_leaves_the_file_as_it_was_and_nothing_is_written_later(tmp_path):
    disk = Disk()
    j = Journal(tmp_path / "P1.jsonl", write=disk.write, sync=disk.sync)
    j.append("session_started", 0, participant="P1")
    good = j.path.read_bytes()
    disk.full, disk.partial = True, 17                   # half a line reaches the file, then ENOSPC
    for _ in range(3):
        with pytest.raises(JournalWriteError, match="No space left on device"):
            j.append("feedback", 1, preference="first")
        assert j.path.read_bytes() == good and j.next_seq == 1
    disk.full = False
    assert j.append("session_paused", 1)["seq"] == 1
    j.close()
    ev = read_events(j.path)
    assert [e["type"] for e in ev] == ["session_started", "session_paused"]   # the refused ones never appear
    assert j.path.read_bytes().startswith(good)


def test_a_failed_fsync_is_cut_back_too(tmp_path):
    disk = Disk()
    j = Journal(tmp_path / "P1.jsonl", write=disk.write, sync=disk.sync)
    j.append("session_started", 0, participant="P1")
    good = j.path.read_bytes()
    disk.fsync_error = OSError(errno.EIO, os.strerror(errno.EIO))
    with pytest.raises(JournalWriteError, match="Input/output error"):
        j.append("feedback", 1, preference="first")
    disk.fsync_error = None
    assert j.path.read_bytes() == good
    j.append("feedback", 1, preference="second")
    j.close()
    assert [e.get("preference") for e in read_events(j.path)] == [None, "second"]


def test_remains_that_could_not_be_cut_are_cut_before_the_next_append(tmp_path, monkeypatch):
    disk = Disk()
    j = Journal(tmp_path / "P1.jsonl", write=disk.write, sync=disk.sync)
    j.append("session_started", 0, participant="P1")
    good = j.path.read_bytes()
    real = os.ftruncate
    monkeypatch.setattr(os, "ftruncate", lambda fd, n: (_ for _ in ()).throw(OSError(errno.EIO, "cut failed")))
    disk.full, disk.partial = True, 30
    with pytest.raises(JournalWriteError, match="could not be cut yet"):
        j.append("feedback", 1, preference="first")
    assert j.path.read_bytes() != good                   # the remains are there for now
    disk.full = False
    with pytest.raises(JournalWriteError, match="cannot be cut back"):
        j.append("feedback", 1, preference="first")      # refused rather than written after the remains
    monkeypatch.setattr(os, "ftruncate", real)
    j.append("feedback", 1, preference="both")
    j.close()
    assert [e["seq"] for e in read_events(j.path)] == [0, 1]
    assert j.path.read_bytes().startswith(good)


# ---------------------------------------------------------------------------------------- the session
def _everything_refused(s):
    """Every command a participant or experimenter can give while a pair awaits feedback."""
    return {
        "submit_feedback": s.submit_feedback("first"),
        "submit_feedback+marks": s.submit_feedback("first", guidance=(True, False), save_fallback=(True, False)),
        "set_speed": s.set_speed(1.3),
        "set_exploration": s.set_exploration(4),
        "mark_hit": s.mark_hit(1, False),
        "replay": s.replay(2),
        "record_control": s.record_control("heart", [True, False]),
        "pause_session": s.pause_session(),
        "stop_session": s.stop_session(),
    }


def test_full_disk_refuses_every_call_alike_and_the_session_goes_on_once_there_is_space(tmp_path):
    disk = Disk()
    s = session(tmp_path, disk)
    assert s.start_session().ok
    for k in range(2):
        s.wait_for(AWAIT, 10)
        assert s.submit_feedback("first").ok
    st0 = s.wait_for(AWAIT, 10)
    learner0, bytes0, state0 = s.learner.to_json(), s.journal.path.read_bytes(), s.state()
    disk.full, disk.partial = True, 40
    replies = _everything_refused(s)
    for name, r in replies.items():
        assert not r.ok, name
        assert "not recorded, nothing changed" in r.message and "No space left on device" in r.message, name
    st = s.state()
    assert "No space left on device" in st.last_error
    assert s.journal.path.read_bytes() == bytes0                # nothing half-written left behind
    assert s.learner.to_json() == learner0                      # the learner took nothing
    for field in ("phase", "trial", "pair_id", "exploration", "speed", "hits", "outcomes"):
        assert getattr(st, field) == getattr(state0, field), field
    disk.full = False                                           # space is back: the same call goes through
    assert s.submit_feedback("first").ok
    assert s.wait_for(AWAIT, 10).trial == st0.trial + 1
    for _ in range(2):
        assert s.submit_feedback("second").ok
        s.wait_for(lambda st: st.phase in (Phase.AWAITING_FEEDBACK, Phase.FINISHED), 10)
    s.wait_for(DONE, 10)
    s.close()
    ev = read_events(tmp_path / "P01.jsonl")
    assert [e["seq"] for e in ev] == list(range(len(ev)))
    assert [e["trial"] for e in ev if e["type"] == "feedback"] == [1, 2, 3, 4, 5]


def test_a_proposal_that_cannot_be_journaled_pauses_and_changes_nothing(tmp_path):
    ref = session(tmp_path / "ref")
    ref.start_session()
    ref.wait_for(AWAIT, 10)
    ref.submit_feedback("first")
    want = ref.wait_for(lambda st: AWAIT(st) and st.trial == 2, 10)
    want_weights = ref.journal.last("pair_proposed")["weights"]
    ref.close()

    disk = Disk()
    s = session(tmp_path, disk)
    s.start_session()
    s.wait_for(AWAIT, 10)
    disk.full, disk.only = True, b'"type":"pair_proposed"'
    assert s.submit_feedback("first").ok                        # the feedback is on disk and in effect
    st = s.wait_for(PAUSED, 10)
    assert "paused, not recorded" in st.last_error and "No space left on device" in st.last_error
    assert st.trial == 1
    learner = s.learner.to_json()
    disk.full = False
    assert s.start_session().ok
    st = s.wait_for(AWAIT, 10)
    assert st.trial == 2 and st.pair_id == want.pair_id         # the same pair as without the failure
    assert s.journal.last("pair_proposed")["weights"] == want_weights
    assert learner != s.learner.to_json()                       # (it proposed only now)
    s.close()


def test_killed_while_the_disk_is_full_resumes_at_the_same_trial(tmp_path):
    disk = Disk()
    s = session(tmp_path, disk, n_trials=4)
    s.start_session()
    s.wait_for(AWAIT, 10)
    assert s.submit_feedback("both").ok
    st = s.wait_for(AWAIT, 10)
    learner = s.learner.to_json()
    disk.full = True
    assert not s.submit_feedback("first").ok
    s.close()                                                   # the node dies; space comes back
    s2 = session(tmp_path)
    st2 = s2.state()
    assert st2.resumed and st2.phase == Phase.PAUSED and st2.trial == st.trial and st2.pair_id == st.pair_id
    assert s2.learner.to_json() == learner
    assert s2.start_session().ok
    s2.wait_for(AWAIT, 10)
    assert s2.submit_feedback("first").ok
    s2.close()


# ---------------------------------------------------------------------------------------- a real full disk
@pytest.fixture
def small_tmpfs(tmp_path):
    """A 64 kB tmpfs (root only; skipped with the reason where mounting is not allowed)."""
    mnt = tmp_path / "tmpfs"
    mnt.mkdir()
    res = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k,mode=0700", "tmpfs", str(mnt)],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if res.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here (needs root and mount rights): {res.stdout.strip()}")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", "-l", str(mnt)], check=False)


def _fill(folder):
    """Fill the file system of ``folder`` to the last byte with a filler file; return its path."""
    filler = folder / "filler"
    with open(filler, "wb", buffering=0) as fh:
        for chunk in (4096, 512, 64, 8, 1):
            while True:
                try:
                    fh.write(b"x" * chunk)
                except OSError as exc:
                    assert exc.errno == errno.ENOSPC
                    break
    return filler


def test_real_full_disk_mid_session(small_tmpfs, tmp_path):
    jdir = small_tmpfs / "journals"
    s = session(jdir, n_trials=6)
    assert s.start_session().ok
    accepted = 0
    for _ in range(2):
        s.wait_for(AWAIT, 10)
        assert s.submit_feedback("first").ok
        accepted += 1
    s.wait_for(AWAIT, 10)
    filler = _fill(small_tmpfs)
    # The journal's last page may still hold a few lines: calls go through until it is full, and each
    # is either on disk and in effect or refused and without effect.
    refused = None
    for k in range(200):
        before, learner = s.journal.path.read_bytes(), s.learner.to_json()
        n = len(s.journal.events)
        r = s.set_exploration(k % 5)
        if r.ok:
            assert len(read_events(s.journal.path)) == n + 1 and s.state().exploration == k % 5
            continue
        refused = r
        assert "No space left on device" in r.message
        assert s.journal.path.read_bytes() == before and s.learner.to_json() == learner
        break
    assert refused is not None, "the disk never filled"
    st0, bytes0, learner0 = s.state(), s.journal.path.read_bytes(), s.learner.to_json()
    for name, r in _everything_refused(s).items():
        assert not r.ok and "No space left on device" in r.message, name
    assert s.journal.path.read_bytes() == bytes0 and s.learner.to_json() == learner0
    assert (s.state().trial, s.state().phase, s.state().pair_id) == (st0.trial, st0.phase, st0.pair_id)
    # a copy of the journal as a crash now would leave it: it resumes at the same trial
    shutil.copy(s.journal.path, tmp_path / "P01.jsonl")
    filler.unlink()                                             # space is back
    assert s.submit_feedback("second").ok
    accepted += 1
    while True:
        st = s.wait_for(lambda st: st.phase in (Phase.AWAITING_FEEDBACK, Phase.FINISHED), 10)
        if st.phase == Phase.FINISHED:
            break
        assert s.submit_feedback("both").ok
        accepted += 1
    s.close()
    ev = read_events(jdir / "P01.jsonl")
    assert sum(e["type"] == "feedback" for e in ev) == accepted == 6       # 0 accepted events lost
    assert [e["seq"] for e in ev] == list(range(len(ev)))
    s2 = session(tmp_path)
    st2 = s2.state()
    assert st2.resumed and st2.trial == st0.trial and st2.pair_id == st0.pair_id
    assert s2.learner.to_json() == learner0
    s2.close()


# ---------------------------------------------------------------------------------------- privacy
def test_participant_files_are_private(tmp_path):
    from jaco_teach.study.export import export_bag, export_csv
    s = session(tmp_path / "new" / "journals", n_trials=1)
    s.start_session()
    s.wait_for(AWAIT, 10)
    s.submit_feedback("first")
    s.wait_for(DONE, 10)
    s.close()
    d = tmp_path / "new" / "journals"
    j = d / "P01.jsonl"
    assert stat.S_IMODE(d.stat().st_mode) == 0o700
    assert stat.S_IMODE(j.stat().st_mode) == 0o600
    export_bag(j, d / "P01.bag")
    export_csv(j, d / "P01.csv")
    export_csv(j, tmp_path / "elsewhere" / "P01.csv")
    for f in (d / "P01.bag", d / "P01.csv", tmp_path / "elsewhere" / "P01.csv"):
        assert stat.S_IMODE(f.stat().st_mode) == 0o600, f
    assert stat.S_IMODE((tmp_path / "elsewhere").stat().st_mode) == 0o700


def test_an_open_journal_is_tightened_and_an_open_folder_reported(tmp_path):
    d = tmp_path / "shared"
    d.mkdir()
    os.chmod(d, 0o755)
    p = d / "P1.jsonl"
    Journal(p).close()
    os.chmod(p, 0o644)                                  # as the code before issue 19 left it
    j = Journal(p)
    assert stat.S_IMODE(p.stat().st_mode) == 0o600
    assert stat.S_IMODE(d.stat().st_mode) == 0o755      # an existing folder is not changed ...
    assert any("open to other users" in n for n in j.notes)   # ... but reported
    j.close()


# ---------------------------------------------------------------------------------------- tails
GOOD = (b'{"v":2,"seq":0,"t":1,"type":"session_started","trial":0}\n'
        b'{"v":2,"seq":1,"t":2,"type":"session_paused","trial":0}\n')


@pytest.mark.parametrize("tail, words", [
    (b"\n", "1 line ends"),
    (b"\n\n\r\n  \n", "4 line ends"),
    (b"\x00" * 300, "300 NUL bytes"),
    (b"\x00" * 12 + b"\n", "12 NUL bytes, 1 line ends"),
    (b"\x00\x00\n\x00\n\n", "NUL bytes"),
    (b'{"v":2,"seq":2,"t":3,"ty', "torn line of 24 bytes"),
    (b'{"v":2,"seq":2,"t":3,"ty' + b"\x00" * 40, "torn line"),
    (b'{"v":2,"seq":2,"t":3,"ty' + b"\x00" * 40 + b"\n", "torn line"),
])
def test_unacknowledged_tails_are_cut_and_reported(tmp_path, tail, words):
    p = tmp_path / "P1.jsonl"
    p.write_bytes(GOOD + tail)
    assert len(read_events(p)) == 2
    j = Journal(p)
    assert any(words in n and "cut" in n for n in j.notes), j.notes
    assert p.read_bytes() == GOOD
    assert j.append("session_resumed", 0)["seq"] == 2
    j.close()
    assert [e["seq"] for e in read_events(p)] == [0, 1, 2]


@pytest.mark.parametrize("damage, line", [
    (b"\n" + GOOD[GOOD.index(b"\n") + 1:], 2),                               # a blank line, then events
    (b"\x00" * 8 + b"\n" + GOOD[GOOD.index(b"\n") + 1:], 2),                 # NULs, then events
    (b"not json\n", 2),                                                       # a complete non-event line
])
def test_damage_before_the_end_is_refused_and_left_alone(tmp_path, damage, line):
    p = tmp_path / "P1.jsonl"
    first = GOOD[:GOOD.index(b"\n") + 1]
    p.write_bytes(first + damage)
    with pytest.raises(JournalError, match=f"P1.jsonl, line {line}, column"):
        read_events(p)
    with pytest.raises(JournalError):
        Journal(p)
    assert p.read_bytes() == first + damage


def test_tail_rule_directly():
    assert unacknowledged_tail(b"") == "blanks"
    assert unacknowledged_tail(b'{"a":1}\n{"b"') is None
    assert unacknowledged_tail(b"\x00\x00x\n") is None               # content after NULs: damage
    assert unacknowledged_tail(b"garbage\n") is None                  # a complete line that is no event
    events, end, note = scan(GOOD + b"\x00\x00", "j")
    assert len(events) == 2 and end == len(GOOD) and "2 NUL bytes" in note


def test_the_analysis_reader_treats_tails_the_same(tmp_path):
    from jaco_teach.study.journal_format import parse_lines
    for tail in (b"\n\n", b"\x00" * 9 + b"\n", b'{"v":2,"se' + b"\x00\x00"):
        lines, notes = parse_lines((GOOD + tail).decode(), "x.jsonl")
        assert len(lines) == 2 and notes and "unacknowledged tail" in notes[0]
    with pytest.raises(JournalError, match="line 2"):
        parse_lines((GOOD[:GOOD.index(b"\n") + 1] + b"\x00\x00\n" + GOOD[GOOD.index(b"\n") + 1:]).decode(), "x.jsonl")


@pytest.mark.parametrize("line2, at, words", [
    # ``at``: the field whose opening quote the column points at, or the column itself
    (b'{"v":2,"seq":1,"t":2,"type":"session_paused","trial":-1}', "trial", "'trial' = -1 is out of range"),
    (b'{"v":2,"seq":1,"t":null,"type":"session_paused","trial":0}', "t", "'t' must be number"),
    (b'{"v":true,"seq":1,"t":2,"type":"session_paused","trial":0}', "v", "journal version True"),
    (b'{"v":2,"seq":1,"t":2,"type":"party","trial":0}', "type", "unknown event type 'party'"),
    (b'{"v":2,"seq":1,"t":2,"type":"session_paused" "trial":0}', 46, "not valid JSON"),    # the missing comma
    (b'[1, 2]', 1, "must be a JSON object"),
    (b'{"v":2,"seq":1,"t":2,"type":"session_paused","trial":0,"who":"J\xf6rg"}', 64, "not UTF-8 (byte 0xf6)"),
])
def test_writer_and_analysis_refuse_alike_with_line_and_column(tmp_path, line2, at, words):
    """One reader: reopening for writing, read_events and the analysis name the same line and column."""
    column = at if isinstance(at, int) else line2.index(b'"%s"' % at.encode()) + 1
    first = GOOD[:GOOD.index(b"\n") + 1]
    p = tmp_path / "P1.jsonl"
    p.write_bytes(first + line2 + b"\n" + first.replace(b'"seq":0', b'"seq":2'))
    from jaco_teach.study.journal_format import parse_lines, read_journal_text
    errors = []
    for read in (lambda: Journal(p), lambda: read_events(p), lambda: parse_lines(read_journal_text(p), str(p))):
        with pytest.raises(JournalError) as ei:
            read()
        errors.append(ei.value)
    assert {(e.path, e.line, e.column) for e in errors} == {(str(p), 2, column)}
    assert all(str(e).startswith(f"{p}, line 2, column {column}: ") and words in str(e) for e in errors), errors
    assert p.read_bytes().startswith(first + line2)                  # nothing repaired away


def test_a_torn_multibyte_character_is_a_tail_for_every_reader(tmp_path):
    """A crash can tear a line inside a UTF-8 sequence; the analysis drops that tail as the writer does."""
    from jaco_teach.study.journal_format import parse_lines, read_journal_text
    p = tmp_path / "P1.jsonl"
    p.write_bytes(GOOD + '{"v":2,"seq":2,"t":3,"type":"control","trial":0,"name":"J\u00f6'.encode()[:-1])
    lines, notes = parse_lines(read_journal_text(p), str(p))
    assert len(lines) == 2 and "torn line" in notes[0]
    assert len(read_events(p)) == 2
    j = Journal(p)
    assert p.read_bytes() == GOOD and any("torn line" in n for n in j.notes)
    j.close()


def test_a_journal_error_keeps_its_place_across_processes():
    import pickle
    e = pickle.loads(pickle.dumps(JournalError("x.jsonl", 3, 7, "not valid JSON")))
    assert (e.path, e.line, e.column, str(e)) == ("x.jsonl", 3, 7, "x.jsonl, line 3, column 7: not valid JSON")
    w = pickle.loads(pickle.dumps(JournalWriteError("disk full")))
    assert isinstance(w, JournalError) and (w.path, w.line, str(w)) == ("", 0, "disk full")


def test_version_2_round_trip(tmp_path):
    p = tmp_path / "P1.jsonl"
    j = Journal(p, clock=lambda: 5.0)
    written = [j.append("session_started", 0, participant="P1", group=2),
               j.append("learner_state", 0, state="{}", exploration=2, speed=1.0, after_seq=0),
               j.append("pair_proposed", 1, pair_id=3, weights=np.array([[0.1, 1 / 3], [2e-300, -7.25]]))]
    j.close()
    back = read_events(p)
    assert back == [json.loads(json.dumps(e)) for e in written]
    assert all(e["v"] == 2 for e in back) and back[2]["weights"][0][1] == 1 / 3


def test_a_snapshot_the_disk_cannot_take_is_dropped_and_written_at_the_next_feedback(tmp_path, caplog):
    caplog.set_level(logging.WARNING, logger="jaco_teach.study.session")
    disk = Disk()
    cfg = SessionConfig(participant="P01", group=Group(2), n_trials=4, seed=7, snapshot_every=1, snapshot_growth=0.0)
    s = Session(cfg, FakeLearnerFactory(), KinematicArm(),
                Journal(tmp_path / "P01.jsonl", write=disk.write, sync=disk.sync), judge=toy_judge)
    s.start_session()
    s.wait_for(AWAIT, 10)
    disk.full, disk.only = True, b'"type":"learner_state"'
    assert s.submit_feedback("first").ok
    st = s.wait_for(AWAIT, 10)                                   # the session goes on: a snapshot is no event
    assert st.trial == 2 and not st.last_error
    logs = [r.getMessage() for r in caplog.records if r.name == "jaco_teach.study.session"]
    assert any("snapshot" in t and "not journaled" in t for t in logs)
    disk.full = False
    assert s.submit_feedback("second").ok
    s.wait_for(AWAIT, 10)
    assert s.wait_journal_idle(10)
    ev = s.journal.events
    snaps = [e for e in ev if e["type"] == "learner_state"]
    assert len(snaps) == 2 and ev[snaps[-1]["after_seq"]]["type"] == "feedback"
    assert sum(e["type"] == "feedback" for e in ev[:snaps[-1]["after_seq"] + 1]) == 2
    s.close()

"""Journal -> ROS1 bag (rosbags) read back with rospy's rosbag, and the per-trial CSV."""
from __future__ import annotations

import csv
import json

import pytest

from jaco_teach.study.fakes import FakeLearnerFactory
from jaco_teach.study.interface import Group, Outcome, Phase
from jaco_teach.study.journal import Journal, read_events
from jaco_teach.study.ports import KinematicArm
from jaco_teach.study.session import Session, SessionConfig

rosbags = pytest.importorskip("rosbags", reason="rosbags is installed in .venv by make setup")
rosbag = pytest.importorskip("rosbag")

from jaco_teach.study.export import ExportError, export_bag, export_csv  # noqa: E402


def judge(t, q):
    return Outcome(hit=bool(q[-1, 0] > 0), distance=abs(float(q[-1, 0])), rest=(0.5, 0.25))


@pytest.fixture(scope="module")
def journal(tmp_path_factory):
    d = tmp_path_factory.mktemp("exp")
    s = Session(SessionConfig("P09", Group(2), n_trials=4, seed=3), FakeLearnerFactory(), KinematicArm(),
                Journal(d / "P09.jsonl"), judge=judge)
    s.start_session()
    plan = [("first", {"guidance": (True, False)}), ("second", {}), ("none", {"correction": (True, True)}),
            ("both", {"save_fallback": (False, True)})]
    for k, (pref, flags) in enumerate(plan):
        s.wait_for(lambda st: st.phase == Phase.AWAITING_FEEDBACK, 10)
        if k == 1:
            s.replay(2)
            s.wait_for(lambda st: st.phase == Phase.AWAITING_FEEDBACK, 10)
            s.set_speed(1.25)
            s.record_control("heart", [False, True])
            s.mark_hit(1, True)
        assert s.submit_feedback(pref, **flags).ok
    s.wait_for(lambda st: st.phase == Phase.FINISHED, 10)
    s.close()
    return d / "P09.jsonl"


def test_bag_holds_every_event_and_rosbag_reads_it(journal, tmp_path):
    bag_path = tmp_path / "P09.bag"
    counts = export_bag(journal, bag_path)
    events = read_events(journal)
    assert counts["/teach/journal"] == len(events)
    with rosbag.Bag(str(bag_path)) as bag:
        info = bag.get_type_and_topic_info()
        assert info.topics["/teach/journal"].msg_type == "jaco_teach/JournalEvent"
        got = [(m.header.seq, m.type, json.loads(m.json)) for _, m, _ in bag.read_messages(topics=["/teach/journal"])]
        fb = [m for _, m, _ in bag.read_messages(topics=["/teach/feedback"])]
        ex = [m for _, m, _ in bag.read_messages(topics=["/teach/execution"])]
    assert [g[2] for g in sorted(got)] == events
    assert [m.preference for m in fb] == ["first", "second", "none", "both"]
    assert list(fb[0].guidance) == [True, False] and list(fb[3].save_fallback) == [False, True]
    assert len(ex) == sum(e["type"] == "execution" for e in events) and sum(m.replay for m in ex) == 1
    assert all(m.outcome.known and m.outcome.rest_x == 0.5 for m in ex)


def test_md5_matches_catkin_when_built():
    msg = pytest.importorskip("jaco_teach.msg", reason="needs make build")
    from jaco_teach.study.export import _typestore
    store = _typestore()
    for name in ("JournalEvent", "FeedbackEvent", "ExecutionEvent", "MovementOutcome"):
        assert store.generate_msgdef(f"jaco_teach/msg/{name}")[1] == getattr(msg, name)._md5sum


def test_existing_bag_is_not_overwritten_and_lz4_refused(journal, tmp_path):
    p = tmp_path / "x.bag"
    export_bag(journal, p)
    with pytest.raises(ExportError, match="exists"):
        export_bag(journal, p)
    export_bag(journal, p, overwrite=True, compression="bz2")
    with rosbag.Bag(str(p)) as bag:
        assert bag.get_message_count() > 0
    with pytest.raises(ExportError, match="LZ4|compression"):
        export_bag(journal, tmp_path / "y.bag", compression="lz4")


def test_csv_one_row_per_trial(journal, tmp_path):
    p = tmp_path / "P09.csv"
    assert export_csv(journal, p) == 4
    rows = list(csv.DictReader(open(p)))
    assert [r["trial"] for r in rows] == ["1", "2", "3", "4"]
    assert [r["preference"] for r in rows] == ["first", "second", "none", "both"]
    assert rows[0]["guidance_1"] == "1" and rows[2]["correction_2"] == "1" and rows[3]["save_fallback_2"] == "1"
    assert rows[1]["replays_2"] == "1" and rows[1]["speed"] == "1.0" and rows[2]["speed"] == "1.25"
    assert rows[1]["hit_1"] == "1" and rows[1]["hit_source_1"] == "experimenter"
    assert rows[0]["hit_source_1"] == "sim" and float(rows[0]["distance_1"]) >= 0
    assert float(rows[0]["decision_time"]) >= 0

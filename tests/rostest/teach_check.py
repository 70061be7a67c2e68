#!/usr/bin/env python3
"""rostest checks of the teach node, through the same services the GUI uses.

``~scenario`` picks the suite: session (a five-trial session end to end, its outcomes, and the
exported bag read back with rospy's rosbag), bad_calls (wrong phase, unknown enums, NaN and out-of-range
values: error responses, node keeps serving), rapid (1000 rapid feedback calls, journal consistent),
resume (teach node SIGKILLed in trial 3, respawned by roslaunch: same trial, same learner state, no
event lost).
"""
from __future__ import annotations

import json
import os
import signal
import sys
import time
import unittest
from pathlib import Path

import rospy
import rostest

from jaco_teach import srv
from jaco_teach.msg import MovementOutcome
from jaco_teach.study.interface import Phase
from jaco_teach.study.journal import read_events
from jaco_teach.ros.teach_client import RosTeachClient

AWAIT = lambda st: st.phase == Phase.AWAITING_FEEDBACK  # noqa: E731
DONE = lambda st: st.phase == Phase.FINISHED  # noqa: E731
TRIAL_TIMEOUT = 90.0
PLAN = [("first", (True, False)), ("second", (False, False)), ("both", (False, True)), ("none", (False, False)),
        ("first", (False, False)), ("second", (False, True))]


def plan(k: int):
    return PLAN[k % len(PLAN)]


class TeachCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        cls.client = RosTeachClient("/teach", timeout=30.0)
        cls.client.wait_for(lambda st: True, 60.0)
        cls.journal = Path(cls.client.state().journal_path)
        cls.arm_errors = []

    def events(self):
        return read_events(self.journal)

    def events_with_final_snapshot(self, timeout: float = 60.0):
        """The journal once the snapshot after the last feedback is on disk. The session writes it off
        the reply path, so the finished state can be published before it (the wall-clock wait is only
        a guard against a dead node; a snapshot that never comes fails the caller's checks)."""
        end = time.monotonic() + timeout
        while True:
            ev = self.events()
            last_fb = max((e["seq"] for e in ev if e["type"] == "feedback"), default=-1)
            if any(e["type"] == "learner_state" and e["after_seq"] >= last_fb for e in ev) \
                    or time.monotonic() > end:
                return ev
            time.sleep(0.1)

    def wait(self, pred, timeout=TRIAL_TIMEOUT):
        return self.client.wait_for(pred, timeout)

    def wait_trial(self, k: int, resumes: int = 3):
        """Wait until trial k awaits feedback. A movement the arm could not complete pauses the session
        (the fake arm runs in real time on a shared machine); resume as the experimenter would, a few
        times, and report each reason."""
        for _ in range(resumes + 1):
            st = self.wait(lambda st: (AWAIT(st) and st.trial == k) or
                           (st.phase == Phase.PAUSED and "not completed" in st.last_error))
            if AWAIT(st):
                return st
            rospy.logwarn(f"trial {k}: {st.last_error}; resuming")
            self.arm_errors.append(st.last_error)
            self.assertTrue(self.client.start_session().ok)
        self.fail(f"trial {k}: the arm failed {resumes + 1} times: {self.arm_errors}")


class Session(TeachCase):
    def test_five_trials_end_to_end_and_bag(self):
        c = self.client
        outcomes = []
        sub = rospy.Subscriber("/teach/outcome", MovementOutcome, outcomes.append)
        self.assertTrue(c.start_session().ok)
        for k in range(5):
            st = self.wait_trial(k + 1)
            self.assertTrue(all(o is not None for o in st.outcomes), st)
            if k == 1:
                self.assertTrue(c.replay(2).ok)
                self.wait(lambda st: st.phase in (Phase.EXECUTING_2, Phase.PAUSED))
                self.wait_trial(k + 1)
                self.assertTrue(c.set_speed(1.2).ok)
                self.assertTrue(c.set_exploration(3).ok)
            pref, guid = plan(k)
            r = c.submit_feedback(pref, guidance=guid)
            self.assertTrue(r.ok, r.message)
        st = self.wait(DONE)
        self.assertEqual(st.trial, 5)
        ev = self.events()
        types = [e["type"] for e in ev]
        self.assertEqual(types.count("feedback"), 5)
        self.assertEqual(types.count("pair_proposed"), 5)
        ex = [e for e in ev if e["type"] == "execution" and e["ok"]]
        failed = [e for e in ev if e["type"] == "execution" and not e["ok"]]
        self.assertEqual(len(failed), len(self.arm_errors))
        # a pair whose movement failed is shown again on resume
        self.assertTrue(11 <= len(ex) <= 11 + 2 * len(failed), ex)
        self.assertTrue(all("outcome" in e for e in ex), ex)
        for k in range(1, 6):
            marks = [e["movement"] for e in ev if e["type"] == "hit_mark" and e["trial"] == k]
            self.assertEqual(sorted(set(marks)), [1, 2])
        deadline = time.monotonic() + 10
        while len(outcomes) < len(ex) and time.monotonic() < deadline:
            time.sleep(0.05)
        sub.unregister()
        self.assertEqual(len(outcomes), len(ex))
        self.assertEqual(sum(o.replay for o in outcomes), 1)
        # export on finish: the bag opens with rospy's rosbag and holds every event
        import rosbag
        bag_path = self.journal.with_suffix(".bag")
        csv_path = self.journal.with_suffix(".csv")
        deadline = time.monotonic() + 30
        while not csv_path.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        self.assertTrue(bag_path.exists() and csv_path.exists())
        with rosbag.Bag(str(bag_path)) as bag:
            lines = [json.loads(m.json) for _, m, _ in bag.read_messages(topics=["/teach/journal"])]
        self.assertEqual(sorted(lines, key=lambda e: e["seq"]), self.events())
        self.assertEqual(len(csv_path.read_text().strip().splitlines()), 6)


class BadCalls(TeachCase):
    def call(self, name, srv_type, *args):
        rospy.wait_for_service(f"/teach/{name}", 30)
        if args:
            args += ("",)             # request_id: none (a plain call, not deduplicated)
        return rospy.ServiceProxy(f"/teach/{name}", srv_type)(*args)

    def assertRefused(self, resp, *words):
        self.assertFalse(resp.ok, resp)
        for w in words:
            self.assertIn(w, resp.message)

    def test_a_refusal_reaches_rosout_once_as_a_warning(self):
        # The Session logs through Python logging; the node's bridge (ros/log_bridge.py) hands each record
        # to rospy by level, so it reaches /rosout once, as a warning naming the module.
        from rosgraph_msgs.msg import Log
        got = []
        sub = rospy.Subscriber("/rosout", Log, lambda m: got.append(m) if m.name == "/teach" else None)
        deadline = time.monotonic() + 30
        while sub.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        name = f"no_such_control_{os.getpid()}"
        self.assertRefused(self.call("record_control", srv.RecordControl, name, "1"), name)
        mine = lambda: [m for m in got if name in m.msg]  # noqa: E731
        deadline = time.monotonic() + 10
        while not mine() and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(0.5)                 # a second copy, if there were one, would come right after
        sub.unregister()
        self.assertEqual(len(mine()), 1, [m.msg for m in got])
        self.assertEqual(mine()[0].level, Log.WARN)
        self.assertTrue(mine()[0].msg.startswith("study.session: refused: unknown control"), mine()[0].msg)

    def test_refusals_and_node_keeps_serving(self):
        c = self.client
        self.assertRefused(c.submit_feedback("first"), "idle")
        self.assertRefused(c.replay(1), "idle")
        self.assertRefused(c.stop_demonstration(), "idle")
        self.assertTrue(c.start_session().ok)
        self.wait(AWAIT)
        n = len(self.events())
        S = srv
        bad = [
            self.call("submit_feedback", S.SubmitFeedback, "maybe", [], [], [], -1),
            self.call("submit_feedback", S.SubmitFeedback, "", [], [], [], -1),
            self.call("submit_feedback", S.SubmitFeedback, "first", [True], [], [], -1),
            self.call("submit_feedback", S.SubmitFeedback, "first", [True, False, True], [], [], -1),
            self.call("submit_feedback", S.SubmitFeedback, "second", [True, False], [], [], -1),
            self.call("submit_feedback", S.SubmitFeedback, "first", [], [], [], 999),   # another pair
            self.call("replay", S.Replay, 3, -1),
            self.call("replay", S.Replay, -1, -1),
            self.call("replay", S.Replay, 1, 999),
            self.call("set_speed", S.SetSpeed, float("nan")),
            self.call("set_speed", S.SetSpeed, float("inf")),
            self.call("set_speed", S.SetSpeed, 100.0),
            self.call("set_speed", S.SetSpeed, -1.0),
            self.call("set_exploration", S.SetExploration, 5),
            self.call("set_exploration", S.SetExploration, -3),
            self.call("mark_hit", S.MarkHit, 7, True, 0),
            self.call("mark_hit", S.MarkHit, 1, True, 999),     # a trial that has not started
            self.call("record_control", S.RecordControl, "self_destruct", "1"),
            self.call("load_fallback", S.TeachCommand),
            self.call("stop_demonstration", S.TeachCommand),
        ]
        for resp in bad:
            self.assertRefused(resp)
            self.assertTrue(resp.message)
        self.assertEqual(len(self.events()), n, "a refused call changed the journal")
        st = self.wait(lambda st: bool(st.last_error), 10)
        self.assertEqual(st.phase, Phase.AWAITING_FEEDBACK)
        # still serving, and accepting valid calls
        self.assertTrue(c.set_speed(1.1).ok)
        self.assertTrue(c.submit_feedback("first").ok)
        self.wait(lambda st: AWAIT(st) and st.trial == 2)
        self.assertTrue(c.emergency_stop().ok)
        self.assertEqual(self.wait(lambda st: st.phase == Phase.PAUSED, 10).playing, 0)


class Rapid(TeachCase):
    def test_1000_rapid_feedback_calls(self):
        c = self.client
        self.assertTrue(c.start_session().ok)
        self.wait(AWAIT)
        proxy = rospy.ServiceProxy("/teach/submit_feedback", srv.SubmitFeedback, persistent=True)
        accepted = 0
        for i in range(1000):
            resp = proxy(["first", "second", "both", "none"][i % 4], [], [], [], -1, "")
            accepted += resp.ok
        proxy.close()
        self.assertGreaterEqual(accepted, 1)
        self.client.pause_session()
        ev = self.events()
        self.assertEqual([e["seq"] for e in ev], list(range(len(ev))))
        fb = [e for e in ev if e["type"] == "feedback"]
        self.assertEqual(len(fb), accepted)
        self.assertEqual([e["trial"] for e in fb], list(range(1, accepted + 1)))
        last_pair = None
        for e in ev:
            if e["type"] == "pair_proposed":
                last_pair = e["pair_id"]
            elif e["type"] == "feedback":
                self.assertEqual(e["pair_id"], last_pair)
                last_pair = None          # answered once only
        # snapshots: the first before trial 1, later ones off the reply path, each standing for a point
        # before it (docs/journal.md)
        snaps = [e for e in ev if e["type"] == "learner_state"]
        self.assertEqual(snaps[0]["trial"], 0)
        self.assertTrue(all(-1 <= e["after_seq"] < e["seq"] for e in snaps))


class Resume(TeachCase):
    def node_pid(self) -> int:
        import rosgraph
        import xmlrpc.client
        api = rosgraph.Master("/teach_check").lookupNode("/teach")
        code, _, pid = xmlrpc.client.ServerProxy(api).getPid("/teach_check")
        self.assertEqual(code, 1)
        return int(pid)

    def _pid_when_up(self) -> int:
        deadline = time.monotonic() + 30
        while True:
            try:
                return self.node_pid()
            except Exception:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.2)

    def test_sigkill_in_trial_3_resumes(self):
        c = self.client
        self.assertTrue(c.start_session().ok)
        accepted = []
        for k in range(2):
            self.wait(lambda st, k=k: AWAIT(st) and st.trial == k + 1)
            pref, guid = plan(k)
            r = c.submit_feedback(pref, guidance=guid)
            self.assertTrue(r.ok, r.message)
            accepted.append(r)
        self.wait(lambda st: AWAIT(st) and st.trial == 3)
        self.assertTrue(c.set_exploration(1).ok)
        self.assertTrue(c.set_speed(1.25).ok)
        before = self.events()
        pid = self.node_pid()
        os.kill(pid, signal.SIGKILL)
        # roslaunch respawns it (respawn_teach:=true); it resumes from the journal, paused.
        st = self.wait(lambda st: st.resumed and st.phase == Phase.PAUSED, 60)
        self.assertNotEqual(self._pid_when_up(), pid)
        self.assertEqual(st.trial, 3)
        self.assertEqual(st.exploration, 1)
        self.assertAlmostEqual(st.speed, 1.25)
        after = self.events()
        self.assertEqual(after[:len(before)], before, "events were lost or changed by the kill")
        self.assertTrue(c.start_session().ok)
        for k in range(2, 5):
            self.wait(lambda st, k=k: AWAIT(st) and st.trial == k + 1)
            pref, guid = plan(k)
            r = c.submit_feedback(pref, guidance=guid)
            self.assertTrue(r.ok, r.message)
        self.wait(DONE)
        ev = self.events_with_final_snapshot()
        self.assertEqual([e["seq"] for e in ev], list(range(len(ev))))
        self.assertEqual(sum(e["type"] == "feedback" for e in ev), 5)
        # Same learner state, bit for bit: the same participant on a ROS-free session with the same
        # seed gives the states after each update; the interrupted journal re-derives them (each
        # proposal checked against its journaled weights) and ends with the same final snapshot.
        from jaco_teach.study.ports import RealLearnerFactory
        from jaco_teach.study.resume import states_after_feedback
        ref = reference_states(ev[0], 5)
        got = states_after_feedback(ev, RealLearnerFactory())
        self.assertEqual(len(got), len(ref))
        for i, (a, b) in enumerate(zip(got, ref)):
            self.assertEqual(a, b, f"learner state after feedback {i + 1} differs after resume")
        self.assertEqual([e for e in ev if e["type"] == "learner_state"][-1]["state"], ref[-1])


def reference_states(started: dict, n_trials: int):
    """The learner's JSON after each feedback of an uninterrupted ROS-free session with the same
    participant."""
    import tempfile
    from jaco_teach.study.interface import Group
    from jaco_teach.study.journal import Journal
    from jaco_teach.study.ports import KinematicArm, RealLearnerFactory
    from jaco_teach.study.session import Session as CoreSession, SessionConfig
    d = tempfile.mkdtemp()
    cfg = SessionConfig(participant=started["participant"], group=Group(started["group"]), n_trials=n_trials,
                        seed=started["config"]["seed"])
    s = CoreSession(cfg, RealLearnerFactory(), KinematicArm(), Journal(Path(d) / "ref.jsonl"))
    states = []
    s.start_session()
    for k in range(n_trials):
        s.wait_for(AWAIT, 60)
        if k == 2:
            s.set_exploration(1)
            s.set_speed(1.25)
        pref, guid = plan(k)
        assert s.submit_feedback(pref, guidance=guid).ok
        states.append(s.learner.to_json())
    s.wait_for(DONE, 60)
    s.close()
    return states


SCENARIOS = {"session": Session, "bad_calls": BadCalls, "rapid": Rapid, "resume": Resume}

if __name__ == "__main__":
    rospy.init_node("teach_check")
    scenario = rospy.get_param("~scenario", "session")
    rostest.rosrun("jaco_teach", f"teach_{scenario}", SCENARIOS[scenario], sys.argv)

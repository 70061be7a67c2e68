"""SessionState and Outcome to and from their ROS messages (genpy only, no roscore), and the judge."""
from __future__ import annotations

import math

import numpy as np
import pytest

from jaco_teach.study.interface import Group, Outcome, Phase, SessionState, allowed_controls

msg = pytest.importorskip("jaco_teach.msg", reason="needs make build (generated messages)")

from jaco_teach.ros.teach_client import msg_to_outcome, msg_to_state, outcome_to_msg, state_to_msg  # noqa: E402


def test_state_round_trip_through_the_message_bytes():
    st = SessionState(participant="P07", group=Group.META_MODALITIES, trial=12, n_trials=40,
                      phase=Phase.AWAITING_FEEDBACK, playing=0,
                      controls=allowed_controls(Group.META_MODALITIES, Phase.AWAITING_FEEDBACK, n_fallbacks=2),
                      exploration=3, speed=1.4, last_error="", last_message="feedback accepted",
                      speed_note="movement 1: speed 1.40 limited to 1.21: joint 5 velocity limit",
                      journal_path="/tmp/P07.jsonl", lang="en", n_fallbacks=2, pair_id=13,
                      outcomes=(Outcome(False, 0.31, (0.5, -0.2), "sim", True), None), hits=3,
                      simulated=True, resumed=True)
    from io import BytesIO
    buf = BytesIO()
    state_to_msg(st).serialize(buf)
    m = msg.SessionState()
    m.deserialize(buf.getvalue())
    back = msg_to_state(m)
    assert back == st


def test_outcome_unknowns_are_nan_on_the_wire():
    m = outcome_to_msg(Outcome(True, None, None, "experimenter"), 3, 2)
    assert m.known and m.hit and math.isnan(m.distance) and math.isnan(m.rest_x) and not m.contact_known
    assert msg_to_outcome(m) == Outcome(True, None, None, "experimenter", None)
    assert msg_to_outcome(outcome_to_msg(None)) is None


def test_minigolf_judge_is_deterministic_and_refuses_malformed_input():
    pytest.importorskip("jaco_teach.kinova_kdl_ext")
    from jaco_teach.study.judge import MinigolfJudge
    j = MinigolfJudge()
    t = np.asarray(j.task.swing_times, float)
    q = np.asarray(j.task.swing_joints, float)
    tt = np.linspace(t[0], t[-1], 301)
    qq = np.stack([np.interp(tt, t, q[:, k]) for k in range(6)], axis=1)
    a, b = j(tt, qq), j(tt, qq)
    assert a == b and a.contact and not a.hit
    assert a.distance >= 0.4 - 1e-9            # the shipped swing leaves the ball short of the hole
    assert j(tt[:1], qq[:1]) is None and j(tt, qq[:, :5]) is None

"""The session on the fake arm without ROS: real learner, real driver, fake arm on a virtual CAN bus
(real protocol bytes), minigolf judge on the followed joints; a kinesthetic demonstration included."""
from __future__ import annotations

import time

import numpy as np
import pytest

from jaco_teach.study.interface import Group, Phase
from jaco_teach.study.journal import Journal, read_events

pytest.importorskip("jaco_teach.kinova_kdl_ext", reason="needs the built extension (make build)")

from jaco_teach.study.arms import SimRig  # noqa: E402
from jaco_teach.study.judge import MinigolfJudge  # noqa: E402
from jaco_teach.study.ports import RealLearnerFactory  # noqa: E402
from jaco_teach.study.session import Session, SessionConfig  # noqa: E402


def test_one_trial_with_demonstration_on_the_fake_arm(tmp_path):
    # This test is about the session's flow on the driver and the fake arm, not about tracking (the
    # driver tests hold the 5 deg check). The fake arm is a Python plant in this test's own process:
    # on an idle 2-core machine one run in five failed with 5.3 deg on an approach that otherwise tracks
    # within 0.4 deg, which takes a stall of some hundred ms (the driver's own loop showed stalls of up
    # to 56 ms a minute there). So the check is widened here, as SimRig's docstring allows for
    # simulations; a real arm keeps 5 deg.
    rig = SimRig(tracking_tolerance=np.radians(10.0))
    try:
        s = Session(SessionConfig("FA01", Group(2), n_trials=1), RealLearnerFactory(), rig.arm,
                    Journal(tmp_path / "FA01.jsonl"), judge=MinigolfJudge())
        assert s.start_session().ok
        st = s.wait_for(lambda st: st.phase in (Phase.AWAITING_FEEDBACK, Phase.PAUSED), 90)
        assert st.phase == Phase.AWAITING_FEEDBACK, st.last_error
        ex = [e for e in s.journal.events if e["type"] == "execution"]
        assert [e["movement"] for e in ex] == [1, 2] and all(e["ok"] for e in ex)
        # followed, not commanded: the judge saw the fake arm's measured joints
        assert all(isinstance(e["outcome"]["hit"], bool) and e["outcome"]["distance"] >= 0 for e in ex)
        assert s.start_demonstration().ok
        assert s.state().phase == Phase.DEMONSTRATING
        time.sleep(1.0)
        r = s.stop_demonstration()
        assert r.ok, r.message
        demo = s.journal.last("demonstration")
        assert demo["n_samples"] >= 50 and demo["duration"] >= 0.5
        st = s.wait_for(lambda st: st.phase in (Phase.AWAITING_FEEDBACK, Phase.PAUSED), 90)
        assert st.phase == Phase.AWAITING_FEEDBACK and st.trial == 1, st.last_error
        assert s.submit_feedback("first").ok
        s.wait_for(lambda st: st.phase == Phase.FINISHED, 10)
        s.close()
    finally:
        rig.close()
    types = [e["type"] for e in read_events(tmp_path / "FA01.jsonl")]
    assert types[-1] == "session_finished" and types.count("feedback") == 1

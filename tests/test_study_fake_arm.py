"""The session on the fake arm without ROS: real learner, real driver, fake arm on the rig's in-process CAN bus
(kinova.sim.SimArm: real protocol bytes), minigolf judge on the followed joints; a kinesthetic demonstration included."""
from __future__ import annotations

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
    # The whole rig runs on one simulated clock (lockstep), so the driver's own 5 deg tracking check
    # holds here as on a real arm, whatever the host's load.
    rig = SimRig()
    try:
        s = Session(SessionConfig("FA01", Group(2), n_trials=1), RealLearnerFactory(), rig.arm,
                    Journal(tmp_path / "FA01.jsonl", clock=rig.clock), judge=MinigolfJudge(), clock=rig.clock)
        assert s.start_session().ok
        st = s.wait_for(lambda st: st.phase in (Phase.AWAITING_FEEDBACK, Phase.PAUSED), 90)
        assert st.phase == Phase.AWAITING_FEEDBACK, st.last_error
        ex = [e for e in s.journal.events if e["type"] == "execution"]
        assert [e["movement"] for e in ex] == [1, 2] and all(e["ok"] for e in ex)
        # followed, not commanded: the judge saw the fake arm's measured joints
        assert all(isinstance(e["outcome"]["hit"], bool) and e["outcome"]["distance"] >= 0 for e in ex)
        assert s.start_demonstration().ok
        assert s.state().phase == Phase.DEMONSTRATING
        rig.clock.sleep(1.0)  # a second of simulated time with the arm floating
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
    # the last learner snapshot follows the end, off the feedback's reply
    assert types[-2:] == ["session_finished", "learner_state"] and types.count("feedback") == 1


def _silence_mid_movement(rig, s):
    """Start the session and make the fake arm stop answering once movement 1 runs."""
    from jaco_teach.kinova.driver import Mode
    assert s.start_session().ok
    assert rig.clock.run_until(lambda: rig.driver.status().mode == Mode.EXECUTING
                               and s.state().phase == Phase.EXECUTING_1, 60)
    rig.clock.sleep(0.3)
    rig.fake.set_faults(silent=True)
    return s.wait_for(lambda st: st.phase == Phase.PAUSED, 60)


def test_resume_waits_until_the_arm_reports_back(tmp_path):
    rig = SimRig()
    try:
        s = Session(SessionConfig("FA02", Group(2), n_trials=1, arm_recovery_timeout=30.0), RealLearnerFactory(),
                    rig.arm, Journal(tmp_path / "FA02.jsonl", clock=rig.clock), judge=MinigolfJudge(), clock=rig.clock)
        st = _silence_mid_movement(rig, s)
        assert "no feedback" in st.last_error
        assert st.waiting_for_arm and not st.controls.start_session
        r = s.start_session()
        assert not r.ok and "has not reported back" in r.message
        rig.clock.sleep(2.0)  # still silent: still waiting
        assert s.state().waiting_for_arm
        rig.fake.set_faults(silent=False)
        st = s.wait_for(lambda st: not st.waiting_for_arm, 60)
        assert st.controls.start_session and "the arm is back" in st.last_message
        assert s.start_session().ok
        st = s.wait_for(lambda st: st.phase in (Phase.AWAITING_FEEDBACK, Phase.PAUSED), 90)
        assert st.phase == Phase.AWAITING_FEEDBACK, st.last_error
        arm = [e for e in s.journal.events if e["type"] == "arm_status"]
        assert len(arm) == 1 and arm[0]["ready"] is True
        s.close()
    finally:
        rig.close()


def test_resume_offered_after_the_configured_wait_with_a_clear_message(tmp_path):
    rig = SimRig()
    try:
        s = Session(SessionConfig("FA03", Group(2), n_trials=1, arm_recovery_timeout=3.0), RealLearnerFactory(),
                    rig.arm, Journal(tmp_path / "FA03.jsonl", clock=rig.clock), judge=MinigolfJudge(), clock=rig.clock)
        _silence_mid_movement(rig, s)
        st = s.wait_for(lambda st: not st.waiting_for_arm, 60)
        assert st.controls.start_session
        assert "did not report back within 3 s" in st.last_message and "lost" in st.last_message
        assert s.journal.last("arm_status")["ready"] is False
        s.close()
    finally:
        rig.close()

"""The teach node's composition without ROS: parameters into TeachParams, then compose_teach."""
from __future__ import annotations

import pytest

from jaco_teach.clock import SimClock
from jaco_teach.study.compose import ArmParts, TeachParams, compose_teach
from jaco_teach.study.interface import Group, Phase
from jaco_teach.study.ports import KinematicArm
from jaco_teach.study.settings import load_study_settings


def params(tmp_path, **over):
    values = {"participant": "P01", "journal_dir": str(tmp_path), "learner": "fake", "judge": "none",
              "arm": "kinematic", **over}
    return TeachParams.read(lambda name, default: values.get(name, default), load_study_settings())


def test_defaults_come_from_config_study_yaml(tmp_path):
    s = load_study_settings()
    p = params(tmp_path)
    assert (p.n_trials, p.lang, p.group) == (s.n_trials, s.lang, Group(s.group))
    assert p.seed is None and p.driver_ns == "/driver"


@pytest.mark.parametrize("name,value,pattern", [
    ("lang", "fr", r"~lang.*got 'fr'; expected 'de' or 'en'"),
    ("n_trials", 0, r"~n_trials.*got 0; expected a whole number in 1\.\.10000"),
    ("arm", "gazebo", r"~arm.*got 'gazebo'; expected 'sim', 'driver' or 'kinematic'"),
    ("arm", "can", r"~arm.*got 'can'; expected 'sim', 'driver' or 'kinematic'"),
    ("judge", "human", r"~judge.*got 'human'; expected 'sim' or 'none'"),
    ("learner", "clever", "~learner must be real or fake"),
    ("submit_waits_for_marks", "sometimes", r"~submit_waits_for_marks.*expected 'auto', 'true' or 'false'"),
    ("driver_timeout", 0.0, r"~driver_timeout.*got 0\.0"),
])
def test_a_bad_parameter_is_named(tmp_path, name, value, pattern):
    with pytest.raises(ValueError, match=pattern):
        params(tmp_path, **{name: value})


def test_a_kinematic_session_is_composed_and_closed(tmp_path):
    parts = compose_teach(params(tmp_path, n_trials=3))
    try:
        st = parts.session.state()
        assert (st.participant, st.n_trials, st.phase) == ("P01", 3, Phase.IDLE)
        assert parts.sim_clock is None and parts.arm.driver is None
        assert parts.session.journal.path.parent == tmp_path
    finally:
        parts.close()


def test_an_arm_from_the_caller_is_used_and_its_clock_not_claimed(tmp_path):
    clock = SimClock(1000.0)
    arm = ArmParts(KinematicArm(), None, None, clock)
    parts = compose_teach(params(tmp_path, arm="driver"), arm=arm)
    try:
        assert parts.session.arm is arm.arm and parts.session.clock is clock
        assert parts.sim_clock is None  # the caller owns and publishes it
    finally:
        parts.close()


def test_the_driver_arm_needs_ros(tmp_path):
    with pytest.raises(ValueError, match="built by the node"):
        compose_teach(params(tmp_path, arm="driver"))


def test_the_sim_arm_owns_a_simulated_clock(tmp_path):
    parts = compose_teach(params(tmp_path, arm="sim"), sim_start=5000.0)
    try:
        assert isinstance(parts.sim_clock, SimClock) and parts.sim_clock.now() >= 5000.0
        assert parts.arm.driver is not None
    finally:
        parts.close()

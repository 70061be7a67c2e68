"""The driver node's composition without ROS: parameters into DriverParams, then compose_driver."""
from __future__ import annotations

import numpy as np
import pytest

from jaco_teach.config import ConfigError
from jaco_teach.kinova.compose import DriverParams, compose_driver


def read(**values):
    return DriverParams.read(lambda name, default: values.get(name, default))


def test_defaults_are_the_fake_arm_at_driver_yaml_rate():
    p = read()
    assert (p.link, p.rate, p.payload, p.gravity_scale, p.publish_fingers) == ("fake", 0.0, 0.0, -1.0, True)


def test_sim_is_the_older_name_of_fake():
    assert read(link="sim").link == "fake"


@pytest.mark.parametrize("name,value,error,pattern", [
    ("link", "serial", ConfigError, "link kind must be one of"),
    ("rate", -5.0, ValueError, "~rate must be 0"),
    ("payload", 3.0, ValueError, "~payload must be within 0..2.6 kg"),
    ("status_rate", 0.0, ValueError, "~status_rate must be above 0 Hz"),
])
def test_a_bad_parameter_is_named(name, value, error, pattern):
    with pytest.raises(error, match=pattern):
        read(**{name: value})


def test_the_fake_link_comes_with_its_rig_and_clock_and_closes_with_the_driver():
    parts = compose_driver(read(channel="test_kinova_compose", rate=100.0, gravity_scale=0.5), sim_start=1000.0)
    try:
        assert parts.sim is not None and parts.clock is parts.sim.clock and parts.clock.now() >= 1000.0
        assert parts.cfg.rate_hz == 100.0
        parts.driver.connect()
        parts.driver.start()
        q = parts.driver.joint_state().q
        assert np.max(np.abs(q - parts.sim.fake.report().position)) < np.deg2rad(0.5)
    finally:
        parts.close()

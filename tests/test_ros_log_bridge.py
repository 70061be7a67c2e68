"""The one bridge from Python logging to rosout (ros/log_bridge.py), with rospy's log functions stubbed:
no roscore, no init_node. Each record must reach the rospy function of its level exactly once."""
from __future__ import annotations

import logging

import pytest

rospy = pytest.importorskip("rospy")

from jaco_teach.ros import log_bridge  # noqa: E402

NAMES = ("logdebug", "loginfo", "logwarn", "logerr", "logfatal")


@pytest.fixture
def said(monkeypatch):
    """Every rospy.logX call as (name, text); the bridge installed at DEBUG, removed afterwards."""
    calls = []
    for name in NAMES:
        monkeypatch.setattr(rospy, name, lambda text, *a, _n=name, **k: calls.append((_n, text)))
    log_bridge.uninstall()
    log_bridge.install(logging.DEBUG)
    yield calls
    log_bridge.uninstall()


@pytest.mark.parametrize("level,name", [
    (logging.DEBUG, "logdebug"), (logging.INFO, "loginfo"), (logging.WARNING, "logwarn"),
    (logging.ERROR, "logerr"), (logging.CRITICAL, "logfatal"),
    (5, "logdebug"), (logging.INFO + 5, "loginfo"), (logging.WARNING + 5, "logwarn"), (logging.CRITICAL + 10, "logfatal"),
])
def test_level_mapping(level, name):
    assert log_bridge.rospy_function_name(level) == name


def test_each_record_reaches_its_rospy_function_once_with_the_module_named(said):
    logging.getLogger("jaco_teach.study.session").warning("refused: %s", "not now")
    logging.getLogger("jaco_teach.kinova.driver").error("link lost")
    logging.getLogger("jaco_teach.kinova.driver").debug("cycle %d", 7)
    logging.getLogger("jaco_teach").critical("down")
    logging.getLogger("jaco_teach.gui").info("window up")
    assert said == [("logwarn", "study.session: refused: not now"), ("logerr", "kinova.driver: link lost"),
                    ("logdebug", "kinova.driver: cycle 7"), ("logfatal", "jaco_teach: down"),
                    ("loginfo", "gui: window up")]


def test_no_duplicate_through_the_root_and_other_loggers_untouched(said):
    seen = []

    class Collect(logging.Handler):
        def emit(self, record):
            seen.append(record.name)
    root = logging.getLogger()
    h = Collect()
    root.addHandler(h)
    try:
        logging.getLogger("jaco_teach.study.session").warning("once")
        logging.getLogger("elsewhere").warning("not ours")
    finally:
        root.removeHandler(h)
    # the root (rospy's log file) sees only the other logger's record; the bridge only ours
    assert seen == ["elsewhere"] and said == [("logwarn", "study.session: once")]


def test_install_twice_is_one_handler_and_level_filters(said):
    again = log_bridge.install(logging.DEBUG)
    assert [h for h in logging.getLogger("jaco_teach").handlers if isinstance(h, log_bridge.RosoutHandler)] == [again]
    logging.getLogger("jaco_teach.x").info("one line")
    assert said == [("loginfo", "x: one line")]
    logging.getLogger("jaco_teach").setLevel(logging.WARNING)
    logging.getLogger("jaco_teach.x").info("filtered")
    assert said == [("loginfo", "x: one line")]


def test_the_default_level_is_rosouts(monkeypatch):
    log_bridge.uninstall()
    monkeypatch.setattr(logging.getLogger("rosout"), "level", logging.WARNING)
    try:
        log_bridge.install()
        assert logging.getLogger("jaco_teach").level == logging.WARNING
    finally:
        log_bridge.uninstall()


def test_an_exception_carries_its_traceback(said):
    try:
        raise ValueError("bad weights")
    except ValueError:
        logging.getLogger("jaco_teach.study.session").exception("session worker")
    (name, text), = said
    assert name == "logerr" and text.startswith("study.session: session worker\nTraceback")
    assert "ValueError: bad weights" in text

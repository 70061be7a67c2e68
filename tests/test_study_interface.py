"""The teach interface: argument checks, the phase/group rule, the fake client, study.yaml."""
from __future__ import annotations

import math

import pytest

from jaco_teach.config import ConfigError
from jaco_teach.study.interface import (CONTROL_NAMES, ArgumentError, Controls, Group, Phase,
                                        SessionState, allowed_controls, check_exploration, check_movement,
                                        check_pair_flags, check_preference, check_speed)
from jaco_teach.study.settings import load_study_settings, study_settings_from_dict


@pytest.mark.parametrize("bad", ["maybe", "", 1, None, "firstt"])
def test_unknown_preference(bad):
    with pytest.raises(ArgumentError, match="preference"):
        check_preference(bad)


def test_checks_accept_good_values():
    assert check_preference("BOTH") == "both"
    assert check_pair_flags("guidance", [True, False]) == (True, False)
    assert check_pair_flags("guidance", None) == (False, False)
    assert check_movement(2) == 2 and check_exploration(4) == 4 and check_speed(1.5, 0.5, 2.0) == 1.5


@pytest.mark.parametrize("fn, value", [
    (lambda v: check_pair_flags("g", v), (True,)), (lambda v: check_pair_flags("g", v), (1, 0)),
    (lambda v: check_pair_flags("g", v), "ab"), (check_movement, 3), (check_movement, True),
    (check_exploration, 5), (check_exploration, 1.5), (check_exploration, math.nan),
    (lambda v: check_speed(v, 0.5, 2.0), math.nan), (lambda v: check_speed(v, 0.5, 2.0), math.inf),
    (lambda v: check_speed(v, 0.5, 2.0), 2.01), (lambda v: check_speed(v, 0.5, 2.0), "1"),
])
def test_checks_refuse_bad_values(fn, value):
    with pytest.raises(ArgumentError):
        fn(value)


def test_group1_never_gets_meta_modalities():
    meta = {"guidance", "correction", "save_fallback", "exploration", "speed", "start_demonstration",
            "load_fallback"}
    for phase in Phase:
        c1 = allowed_controls(Group.PREFERENCE_ONLY, phase, n_fallbacks=3)
        assert not meta & set(c1.names())
        assert c1.emergency_stop or phase in (Phase.IDLE, Phase.PAUSED)
    c2 = allowed_controls(Group.META_MODALITIES, Phase.AWAITING_FEEDBACK, n_fallbacks=0)
    assert meta - {"load_fallback"} <= set(c2.names()) and not c2.load_fallback
    assert allowed_controls(Group.META_MODALITIES, Phase.AWAITING_FEEDBACK, n_fallbacks=1).load_fallback


def test_controls_names_round_trip():
    c = allowed_controls(Group.META_MODALITIES, Phase.AWAITING_FEEDBACK, n_fallbacks=1)
    assert Controls.from_names(c.names()) == c
    assert set(c.names()) <= set(CONTROL_NAMES)
    with pytest.raises(ArgumentError):
        Controls.from_names(["launch"])


def test_enums_parse():
    assert Phase.parse("paused") is Phase.PAUSED and Group.parse("2") is Group.META_MODALITIES
    with pytest.raises(ArgumentError):
        Phase.parse("dancing")
    with pytest.raises(ArgumentError):
        Group.parse(3)


def test_the_desk_session_walks_trials_and_refuses_through_the_interface(tmp_path):
    """The GUI's tests drive the real Session through the teach interface (study/desk.py): the trial
    cycle, the group's refusals, fallbacks, a held call and a gone node, each call recorded."""
    import threading
    from jaco_teach.study.desk import desk_session
    d = desk_session(tmp_path / "a", group=1, n_trials=2)
    try:
        f = d.client
        seen = []
        f.subscribe(seen.append)
        assert not f.submit_feedback("first").ok
        assert f.start_session().ok
        d.awaiting(1)
        r = f.submit_feedback("first", guidance=(True, False))
        assert not r.ok and "group 1" in r.message
        assert not f.set_speed(math.nan).ok
        assert f.submit_feedback("second").ok and d.awaiting(2).trial == 2
        assert f.submit_feedback("both").ok and f.state().phase == Phase.FINISHED
        assert f.names()[:2] == ["submit_feedback", "start_session"]
        d.wait(lambda st: seen and seen[-1].phase == Phase.FINISHED)
        assert isinstance(seen[-1], SessionState)
        assert [e["preference"] for e in d.session.journal.events if e["type"] == "feedback"] == ["second", "both"]
    finally:
        d.close()
    g = desk_session(tmp_path / "b", group=2)
    try:
        c = g.client
        g.start()
        assert not c.submit_feedback("second", guidance=(True, False)).ok   # contradicts the preference
        assert c.submit_feedback("first", save_fallback=(True, False)).ok
        assert g.awaiting(2).n_fallbacks == 1
        assert c.load_fallback().ok
        g.awaiting(2)
        gate = c.hold("replay")
        t = threading.Thread(target=c.replay, args=(1,))
        t.start()
        assert gate.entered.wait(5) and g.state().phase == Phase.AWAITING_FEEDBACK   # not at the session yet
        gate.release.set()
        t.join(5)
        c.fail("set_speed", ConnectionError("service /teach/set_speed is not available"))
        with pytest.raises(ConnectionError):
            c.set_speed(1.2)
        assert c.named("set_speed") == [(1.2,)] and g.state().speed == 1.0
        assert c.emergency_stop().ok and g.state().phase == Phase.PAUSED
    finally:
        g.close()


def test_study_yaml_loads_and_bad_values_are_named():
    s = load_study_settings()
    assert s.n_trials == 40 and s.group in (1, 2)
    with pytest.raises(ConfigError, match="n_trials"):
        study_settings_from_dict({"session": {"n_trials": 0}})
    with pytest.raises(ConfigError, match="arm"):
        study_settings_from_dict({"execution": {"arm": "robotic"}})
    with pytest.raises(ConfigError, match="unknown"):
        study_settings_from_dict({"sesion": {}})

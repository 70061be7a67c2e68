"""The marker node's composition without ROS: MarkersParams, compose_markers, and what the scene redraws."""
from __future__ import annotations

import json
import logging

import numpy as np
import pytest

from jaco_teach.config import ConfigError
from jaco_teach.study.marker_scene import MarkersParams, MarkerScene, compose_markers
from jaco_teach.task.learner_factory import default_parts


def read(**values):
    return MarkersParams.read(lambda name, default: values.get(name, default))


@pytest.fixture(scope="module")
def parts():
    return default_parts()


def test_defaults_and_good_values():
    p = read()
    assert (p.teach_ns, p.lang, p.learner_config, p.max_points, p.arm_rate) == ("/teach", "", "", 200, 15.0)
    assert p.arm_period == pytest.approx(1 / 15)
    p = read(teach_ns="/lab/teach/", lang="en", max_points="50", arm_rate=0)
    assert (p.teach_ns, p.lang, p.max_points, p.arm_period) == ("/lab/teach", "en", 50, None)


@pytest.mark.parametrize("name,value,pattern", [
    ("lang", "fr", r"parameter ~lang.*got 'fr'; expected 'de' or 'en'"),
    ("max_points", 1, r"parameter ~max_points.*got 1; expected a whole number in 2\.\.100000"),
    ("max_points", 2.5, r"parameter ~max_points.*got 2\.5"),
    ("arm_rate", -1.0, r"parameter ~arm_rate.*got -1\.0"),
    ("arm_rate", "fast", r"parameter ~arm_rate.*got 'fast'"),
    ("learner_config", "/nowhere/learner.yaml", r"parameter ~learner_config.*got '/nowhere/learner.yaml'; "
                                                r"expected a learner YAML that exists"),
    ("teach_ns", "a b", r"parameter ~teach_ns: got 'a b'; expected a ROS namespace"),
])
def test_a_bad_parameter_is_refused_naming_it_and_its_value(name, value, pattern):
    with pytest.raises(ValueError, match=pattern):
        read(**{name: value})


def test_a_bad_learner_yaml_is_refused_at_compose(tmp_path):
    bad = tmp_path / "learner.yaml"
    bad.write_text("promp: {n_basis: -3}\n")
    with pytest.raises(ConfigError, match=r"learner\.yaml:promp"):
        compose_markers(read(learner_config=str(bad)))


def _journal(path, pair_id, weights):
    with open(path, "a") as fh:
        fh.write(json.dumps({"v": 1, "seq": pair_id, "t": 1.0, "type": "pair_proposed", "trial": 1,
                             "pair_id": pair_id, "weights": np.asarray(weights).tolist()}) + "\n")


def _shown(specs):
    return {(s.ns, s.id): s for s in specs if s.kind != "delete"}


def test_the_scene_draws_the_pair_from_the_journal_and_clears_ball_paths_per_trial(tmp_path, parts):
    scene = MarkerScene(parts, read(max_points=40))
    first = scene.start()
    assert [(s.ns, s.kind) for s in first] == [("table", "cube"), ("hole", "cylinder"), ("ball", "sphere")]
    j = tmp_path / "P01.jsonl"
    j.write_text("")
    # pair 1 not journaled yet: no paths, tried again with the next state
    specs = scene.on_state(1, 40, "proposing", 0, 1, str(j), "de")
    assert ("club_path", 1) not in _shown(specs)
    w = np.stack([parts.initial_mean, parts.initial_mean])
    _journal(j, 1, w)
    shown = _shown(scene.on_state(1, 40, "executing_1", 1, 1, str(j), "de"))
    assert shown[("club_path", 1)].points.shape == (40, 3) and ("club_path", 2) in shown
    text = [s for s in shown.values() if s.kind == "text" and "Durchgang" in s.text]
    assert text and "Durchgang 1 von 40" in text[0].text
    # every message carries the whole picture: the table, hole and ball stay in it
    assert all(k in shown for k in ((s.ns, s.id) for s in first))
    # a ball path after movement 1, gone with the next trial (sent once as a deletion)
    out = _shown(scene.on_outcome(True, 1, (0.5, -0.3), False))
    assert ("ball_path", 1) in out
    nxt = scene.on_state(2, 40, "proposing", 0, 1, str(j), "en")
    deleted = [(s.ns, s.id) for s in nxt if s.kind == "delete"]
    assert ("ball_path", 1) in deleted and ("ball_path", 1) not in _shown(nxt)
    assert [s.ns for s in scene.on_state(2, 40, "proposing", 0, 1, str(j), "en") if s.kind == "delete"] == []
    # an unknown, non-finite or movement-0 outcome draws nothing
    assert scene.on_outcome(False, 1, (0.5, 0.0), True) == []
    assert scene.on_outcome(True, 1, (float("nan"), 0.0), True) == []
    assert scene.on_outcome(True, 0, (0.5, 0.0), True) == []


def test_a_pair_of_the_wrong_size_warns_once_through_logging(tmp_path, parts, caplog):
    scene = MarkerScene(parts, read())
    j = tmp_path / "P02.jsonl"
    _journal(j, 4, [[1.0, 2.0], [3.0, 4.0]])
    with caplog.at_level(logging.WARNING, logger="jaco_teach"):
        for _ in range(3):
            specs = scene.on_state(1, 40, "proposing", 0, 4, str(j))
    assert ("club_path", 1) not in _shown(specs)
    warned = [r for r in caplog.records if r.name == "jaco_teach.study.marker_scene"]
    assert len(warned) == 1 and "pair 4" in warned[0].getMessage() and warned[0].levelno == logging.WARNING


def test_the_stick_figure_arm_at_its_rate(parts):
    scene = MarkerScene(parts, read(arm_rate=10.0))
    names = list(parts.arm.joint_names)
    q = list(np.asarray(parts.task.swing_joints[0], float))
    assert scene.on_joints(names, q, now=100.0)
    assert scene.on_joints(names, q, now=100.05) == []          # within 0.1 s of the last
    assert scene.on_joints(names, q, now=100.11)
    assert scene.on_joints(names[:-1], q[:-1], now=200.0) == []  # a joint missing
    assert MarkerScene(parts, read(arm_rate=0)).on_joints(names, q, now=0.0) == []


def test_compose_uses_the_shipped_parts_or_the_given_learner_yaml():
    from jaco_teach.config import PACKAGE_ROOT
    from jaco_teach.learning.settings import load_learner_config
    assert compose_markers(read()).parts.config == default_parts().config
    paper = str(PACKAGE_ROOT / "config" / "learner_paper.yaml")
    scene = compose_markers(read(learner_config=paper))
    assert scene.parts.config == load_learner_config(paper) and scene.parts.config != default_parts().config
    assert scene.joint_names == tuple(default_parts().arm.joint_names)

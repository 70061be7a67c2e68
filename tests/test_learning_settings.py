"""config/learner.yaml: the paper's values are the defaults, bad values are refused with the key."""
import pytest

from jaco_teach.config import ConfigError, read_yaml, config_dir
from jaco_teach.learning.settings import LearnerConfig, load_learner_config


def test_shipped_config_holds_the_paper_values():
    c = load_learner_config().pibb
    assert (c.reward_preferred, c.reward_rejected, c.reward_guidance, c.reward_correction) == (100, -100, 150, -150)
    assert (c.reward_decay, c.guidance_decay, c.covariance_decay) == (0.9, 0.5, 0.973)
    assert (c.eliteness, c.mark_eliteness_gain) == (10, 1.3)
    assert load_learner_config().exploration.levels[2] == 1.0
    # Every section of the shipped file is read (nothing silently defaulted by a typo).
    assert set(read_yaml(config_dir() / "learner.yaml")) == {"pibb", "exploration", "speed", "promp",
                                                             "proposal", "checker", "aim"}


def test_empty_config_gives_the_defaults():
    assert LearnerConfig.from_dict({}) == LearnerConfig()


def test_round_trip_through_dict():
    c = load_learner_config()
    assert LearnerConfig.from_dict(c.to_dict()) == c


@pytest.mark.parametrize("d,match", [
    ({"pibb": {"reward_decay": 1.5}}, "reward_decay"),
    ({"pibb": {"eliteness": 0}}, "eliteness"),
    ({"pibb": {"rewrad_decay": 0.9}}, "unknown key"),
    ({"pibb": {"reward_guidance": 50}}, "reward_guidance"),
    ({"exploration": {"levels": [1, 0.5, 1, 2, 3]}}, "increasing"),
    ({"exploration": {"levels": [1, 2, 3]}}, "5 entries"),
    ({"exploration": {"default_level": 7}}, "default_level"),
    ({"speed": {"limit_policy": "ignore"}}, "limit_policy"),
    ({"speed": {"min": 1.5, "max": 1.0}}, "max"),
    ({"promp": {"n_basis": 1}}, "n_basis"),
    ({"promp": {"initial_std": [0.1] * 5}}, "6 entries"),
    ({"checker": {"velocity_margin": 1.2}}, "velocity_margin"),
    ({"pibb": {"keep_demonstration_sample": "yes"}}, "true or false"),
    ({"pibb": {"spare_latest_guidance": 1}}, "spare_latest_guidance.*true or false"),
    ({"exploration": {"shape_floor": 1.0}}, "shape_floor"),
    ({"exploration": {"shape_floor": -0.1}}, "shape_floor"),
    ({"proposal": {"redraw": "both"}}, "'pair' or 'movement'"),
    ({"pibb": 3}, "mapping"),
])
def test_bad_values_are_refused(d, match):
    with pytest.raises(ConfigError, match=match):
        LearnerConfig.from_dict(d)


def test_shipped_learner_yaml_is_the_built_in_defaults():
    # config/learner_paper.yaml sets only what differs and inherits the rest from the defaults.
    assert load_learner_config() == LearnerConfig()


def test_the_papers_learner_config_differs_only_in_the_documented_switches():
    from jaco_teach.config import package_path
    paper = load_learner_config(str(package_path("config", "learner_paper.yaml")))
    shipped = load_learner_config()
    assert paper.pibb.keep_demonstration_sample is False
    assert paper.pibb.spare_latest_guidance is True
    assert paper.exploration.shape_rate == 0.0
    assert paper.proposal.mirrored is False
    assert paper.speed.limit_policy == "clamp"
    assert paper.exploration.spread == "joint" and paper.pibb.history == "all"
    assert paper.checker.contact_reach == 0.0
    assert paper.aim.enabled is False
    import dataclasses
    back = dataclasses.replace(
        paper, pibb=dataclasses.replace(paper.pibb, keep_demonstration_sample=True, spare_latest_guidance=False,
                                        history=shipped.pibb.history),
        exploration=dataclasses.replace(paper.exploration, shape_rate=shipped.exploration.shape_rate,
                                        spread=shipped.exploration.spread),
        proposal=dataclasses.replace(paper.proposal, mirrored=True),
        speed=dataclasses.replace(paper.speed, limit_policy="local"),
        checker=dataclasses.replace(paper.checker, contact_reach=shipped.checker.contact_reach),
        aim=dataclasses.replace(paper.aim, enabled=True))
    assert back == shipped

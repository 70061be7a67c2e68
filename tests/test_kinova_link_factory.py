"""The link registry (kinova/link_factory.py): every kind by name, ``sim`` as the older name of ``fake``."""
import pytest

from jaco_teach.config import ConfigError
from jaco_teach.kinova.link import CanLink, Link
from jaco_teach.kinova.link_factory import ALIASES, KINDS, make_link, open_link, resolve_kind
from jaco_teach.kinova.sdk.library import LibraryNotFound
from jaco_teach.kinova.sdk.probe import probe


def test_the_registry_knows_fake_can_sdk_and_the_old_name_sim():
    assert set(KINDS) == {"fake", "can", "sdk"}
    assert resolve_kind("sim") == "fake" and ALIASES == {"sim": "fake"}
    assert [resolve_kind(k) for k in KINDS] == list(KINDS)
    with pytest.raises(ConfigError, match=r"one of 'fake', 'can', 'sdk' \(also 'sim' = 'fake'\), got 'serial'"):
        resolve_kind("serial")


@pytest.mark.parametrize("kind", ["fake", "sim"])
def test_a_fake_link_has_its_fake_arm_beside_it_and_every_joint_answers(kind):
    opened = open_link(kind, {"channel": ""})
    try:
        assert opened.kind == "fake" and opened.sim is not None and isinstance(opened.link, Link)
        states = probe(opened.link, timeout=0.5)
        assert sorted(states) == [0x10, 0x11, 0x12, 0x13, 0x14, 0x15]
    finally:
        opened.close()


def test_a_bad_fake_arm_file_is_a_clear_error(tmp_path):
    bad = tmp_path / "fake.yaml"
    bad.write_text("seeed: 1\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"fake.yaml:seeed: unknown key \(did you mean 'seed'\?\)"):
        open_link("fake", {"fake_arm_config": str(bad)})


def test_can_and_sdk_kinds():
    link = make_link("can", {"interface": "virtual", "channel": "jaco_teach_factory_test"})
    try:
        assert isinstance(link, CanLink)
    finally:
        link.close()
    with pytest.raises(LibraryNotFound, match="/nonexistent/libkinova.so"):
        make_link("sdk", {"library": "/nonexistent/libkinova.so"})

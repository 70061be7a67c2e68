"""GUI tests: real Qt widgets on the offscreen platform, against the in-process fake teach client."""
import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("XDG_RUNTIME_DIR", "/tmp")

import pytest  # noqa: E402

from jaco_teach.gui.settings import GuiSettings  # noqa: E402
from jaco_teach.study.interface import FakeTeachClient  # noqa: E402


@pytest.fixture
def settings():
    """Default GUI settings (independent of the lab's config/gui.yaml edits)."""
    return GuiSettings()


@pytest.fixture
def fake_factory():
    """Make a FakeTeachClient already in trial 1, awaiting feedback."""
    made = []

    def make(group=2, cls=FakeTeachClient, **kw):
        c = cls(participant="P42", group=group, **kw)
        assert c.start_session().ok
        made.append(c)
        return c
    yield make
    for c in made:
        c.close()


@pytest.fixture
def participant(qtbot, settings):
    """Build a ParticipantWindow for a client and group, shown and registered with qtbot."""
    from jaco_teach.gui.participant import ParticipantWindow

    def make(client, group):
        w = ParticipantWindow(client, group, settings=settings)
        qtbot.addWidget(w)
        w.show()
        qtbot.waitExposed(w)
        return w
    return make


@pytest.fixture(autouse=True)
def german_default(qapp):
    """Each test starts as the study does: German, no translator installed (restored afterwards)."""
    from jaco_teach.gui.app import set_language
    set_language(qapp, "de")
    yield
    set_language(qapp, "de")

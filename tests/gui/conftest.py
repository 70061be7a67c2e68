"""GUI tests: real Qt widgets on the offscreen platform, against a real study Session in this process
(study/desk.py: the kinematic arm on a simulated clock, the FakeLearner unless a test asks for the
real one), reached through the teach interface by a RecordingClient."""
import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("XDG_RUNTIME_DIR", "/tmp")

import pytest  # noqa: E402

from jaco_teach.gui.settings import GuiSettings  # noqa: E402
from jaco_teach.study.desk import desk_session  # noqa: E402


@pytest.fixture
def settings():
    """Default GUI settings (independent of the lab's config/gui.yaml edits)."""
    return GuiSettings()


@pytest.fixture
def desks(tmp_path):
    """Make desk sessions (each with its own journal folder), closed after the test.
    ``desks(group=2, start=True, **kw)``: started, trial 1 awaiting feedback, unless ``start`` is False."""
    made = []

    def make(group=2, start=True, participant="P42", **kw):
        d = desk_session(tmp_path / f"j{len(made)}", participant=participant, group=group, **kw)
        made.append(d)
        if start:
            d.start()
        return d
    yield make
    for d in made:
        d.close()


@pytest.fixture
def participant(qtbot, settings):
    """Build a ParticipantWindow for a client and group, shown and registered with qtbot."""
    from jaco_teach.gui.participant import ParticipantWindow

    def make(client, group):
        w = ParticipantWindow(client, group, settings=settings)
        qtbot.addWidget(w)
        w.show()
        qtbot.waitExposed(w)
        if client.state() is not None:
            qtbot.waitUntil(lambda: w.state is not None)     # the first state has arrived
        return w
    return make


@pytest.fixture(autouse=True)
def german_default(qapp):
    """Each test starts as the study does: German, no translator installed (restored afterwards)."""
    from jaco_teach.gui.app import set_language
    set_language(qapp, "de")
    yield
    set_language(qapp, "de")

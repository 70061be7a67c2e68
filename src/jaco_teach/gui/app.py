"""Starting the participant window or the experimenter panel for any TeachClient (ROS-free).

The ROS entry points (``jaco_teach.nodes.gui_node``) build a ROS client and call these; tests and
the screenshot script call them with the in-process fake.
"""
from __future__ import annotations

import signal
import sys
import time
from typing import Callable, Optional, Sequence

from PyQt5.QtCore import QLocale, QTimer
from PyQt5.QtWidgets import QApplication

from jaco_teach.study.interface import Group, TeachClient

from .i18n import LANGUAGES, TranslationError, install_language, remove_language

_LOCALES = {"de": QLocale(QLocale.German, QLocale.Germany),
            "en": QLocale(QLocale.English, QLocale.UnitedKingdom)}


def application(argv: Optional[Sequence[str]] = None) -> QApplication:
    """The process's QApplication (created once)."""
    app = QApplication.instance()
    if app is None:
        app = QApplication(list(argv) if argv is not None else sys.argv[:1])
    return app


_installed: dict = {}   # app id -> translator installed by set_language


def set_language(app: QApplication, lang: str):
    """Switch ``app`` to ``lang`` (de|en): number format and, for en, the Qt translator.

    Replaces the translator an earlier call installed; open windows relabel themselves
    (QEvent.LanguageChange). Returns the translator (None for German). Raises TranslationError
    (and leaves the language unchanged) for an unknown language or a missing translation.
    """
    if lang not in LANGUAGES:
        raise TranslationError(f"unknown language '{lang}'; choose one of {list(LANGUAGES)}")
    new = install_language(app, lang)
    remove_language(app, _installed.pop(id(app), None))
    if new is not None:
        _installed[id(app)] = new
    QLocale.setDefault(_LOCALES[lang])
    return new


def wait_for_group(client: TeachClient, timeout: float, poll: float = 0.05) -> Group:
    """Group of the running session, from the client's first state (seconds; RuntimeError on timeout)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        st = client.state()
        if st is not None:
            return st.group
        time.sleep(poll)
    raise RuntimeError(f"no session state arrived within {timeout:g} s: is the teach node running? "
                       "(or pass the group explicitly)")


def run_widget(app: QApplication, widget, should_quit: Optional[Callable[[], bool]], screen: Optional[int] = None,
               fullscreen: bool = False) -> int:
    """Show ``widget`` on screen number ``screen`` (None = the primary; ``fullscreen``: all of it) and run
    Qt's event loop until it is closed, Ctrl+C, or ``should_quit()`` (polled every 0.2 s) turns true."""
    # Ctrl+C in the terminal and ROS shutdown both close the window; a timer lets Python run its
    # signal handlers while Qt's event loop holds the main thread.
    previous = signal.signal(signal.SIGINT, lambda *_: app.quit())
    timer = QTimer(widget)
    timer.setInterval(200)
    timer.timeout.connect(lambda: app.quit() if should_quit is not None and should_quit() else None)
    timer.start()
    from PyQt5.QtCore import QSize
    from .fit import place
    place(widget, screen, fullscreen, fit=widget.fit_to,
          size=QSize(widget.settings.window_width, widget.settings.window_height))
    try:
        code = app.exec_()
    finally:
        timer.stop()
        widget.close()
        signal.signal(signal.SIGINT, previous)
    return code


def run_participant(client: TeachClient, group: Optional[Group | int], lang: str = "de",
                    should_quit: Optional[Callable[[], bool]] = None, state_timeout: float = 30.0,
                    screen: Optional[int] = None, fullscreen: bool = False) -> int:
    """Show the participant window until it is closed; return the Qt exit code.

    ``group`` None takes the group from the session state (waits up to ``state_timeout`` s).
    ``screen``: number of the screen (None = the primary); ``fullscreen``: kiosk mode on it. The text
    is scaled to fit the screen (``gui.fit``).
    """
    from .participant import ParticipantWindow
    app = application()
    translator = set_language(app, lang)  # noqa: F841 (must stay alive)
    g = Group.parse(group) if group is not None else wait_for_group(client, state_timeout)
    window = ParticipantWindow(client, g)
    return run_widget(app, window, should_quit, screen, fullscreen)


def run_experimenter(client: TeachClient, lang: str = "de",
                     should_quit: Optional[Callable[[], bool]] = None, screen: Optional[int] = None,
                     fullscreen: bool = False) -> int:
    """Show the experimenter panel until it is closed (on screen number ``screen``, None = the
    primary); return the Qt exit code."""
    from .experimenter import ExperimenterPanel
    app = application()
    translator = set_language(app, lang)  # noqa: F841
    panel = ExperimenterPanel(client)
    return run_widget(app, panel, should_quit, screen, fullscreen)

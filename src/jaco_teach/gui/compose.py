"""The GUI processes' parts, wired without ROS: parameters -> :class:`GuiParams` -> one ``compose`` call.

As the teach and driver nodes do it: ``nodes/gui_node.py`` reads its private parameters into
:class:`GuiParams` (through any ``get(name, default)``: rospy.get_param there, a dict in tests), builds the
ROS teach client from ``ns`` and ``timeout``, and hands it to :func:`compose_participant` or
:func:`compose_experimenter`, which build the Qt application, the language and the window. The node then
starts the heartbeat and calls :meth:`GuiParts.run`.

Every parameter is checked by the one config reader (``jaco_teach.config.check_value``) against the
declaration on :class:`GuiParams`; ``lang`` is checked by config/study.yaml's own ``session.lang``
declaration, so the study and its windows accept the same languages. None of these parameters has a
setting in config/gui.yaml (that file holds sizes and the slider's step).
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Callable, Optional

from jaco_teach.config import check_value, param_number, setting
from jaco_teach.study.interface import Group, TeachClient
from jaco_teach.study.settings import StudySettings


def _flag(v: Any) -> Any:
    # a launch file's value="true" arrives as a bool, a command line's _fullscreen:=1 as an int
    if isinstance(v, str) and v.strip().lower() in ("true", "1", "false", "0"):
        return v.strip().lower() in ("true", "1")
    if isinstance(v, int) and not isinstance(v, bool) and v in (0, 1):
        return bool(v)
    return v


def _group(v: Any) -> Any:
    # unset, "" and 0 all mean "the session's group"
    return 0 if v is None or (isinstance(v, str) and v.strip() == "") else param_number(v)


def _ns(v: Any) -> Any:
    if not isinstance(v, str) or not v.strip() or any(c.isspace() for c in v):
        raise ValueError("a ROS namespace such as /teach (no spaces)")
    return v.rstrip("/") or "/"


@dataclass(frozen=True)
class GuiParams:
    """What a participant window or an experimenter panel is told, checked. Units: seconds."""

    ns: str = setting("/teach", coerce=_ns, doc="the teach node's namespace")
    group: int = setting(0, lo=0, hi=2, coerce=_group, doc="1 | 2; 0 = the session's (participant only)")
    lang: str = setting("de", choices=("de", "en"))
    timeout: float = setting(10.0, lo=0, lo_open=True, hi=3600, unit="s", coerce=param_number,
                             doc="how long a service call waits for the teach node")
    state_timeout: float = setting(30.0, lo=0, lo_open=True, hi=3600, unit="s", coerce=param_number,
                                   doc="participant with group 0: how long it waits for the first state")
    screen: int = setting(-1, lo=-1, hi=63, coerce=param_number, doc="screen number; -1 = the primary")
    fullscreen: bool = setting(False, coerce=_flag, doc="full screen on that screen (the kiosk)")

    @classmethod
    def read(cls, get: Callable[[str, Any], Any]) -> "GuiParams":
        """Parameters from ``get(name, default)``; ConfigError (a ValueError) naming the parameter and the
        value for a bad one, e.g. ``parameter ~timeout:timeout: got -1; expected a finite number > 0 ...``."""
        values = {}
        for f in fields(cls):
            raw = get(f.name, f.default)
            if f.name == "lang":
                values[f.name] = check_value(StudySettings, "lang", raw,
                                             "parameter ~lang, checked as config/study.yaml")
            else:
                values[f.name] = check_value(cls, f.name, raw, f"parameter ~{f.name}")
        return cls(**values)

    @property
    def fixed_group(self) -> Optional[Group]:
        """The group the participant window shows, or None: take it from the session's state."""
        return Group(self.group) if self.group else None

    @property
    def screen_number(self) -> Optional[int]:
        """The screen to open on, None = the primary."""
        return None if self.screen < 0 else self.screen


@dataclass
class GuiParts:
    """What a compose function built: the Qt application, the installed translator (kept alive here),
    the window and where it opens. :meth:`run` shows it until it is closed."""

    app: Any
    translator: Any
    widget: Any
    params: GuiParams

    def run(self, should_quit: Optional[Callable[[], bool]] = None) -> int:
        """Show the window (on ``params.screen_number``, full screen if asked) until it closes or
        ``should_quit()`` turns true (polled every 0.2 s); returns Qt's exit code."""
        from .app import run_widget
        return run_widget(self.app, self.widget, should_quit, self.params.screen_number, self.params.fullscreen)

    def close(self) -> None:
        """Close the window without running it (tests; a start that failed after composing)."""
        self.widget.close()


def compose_participant(p: GuiParams, client: TeachClient) -> GuiParts:
    """The participant window over ``client`` in ``p.lang``; its group is ``p.fixed_group`` or, when that
    is None, the session's (waits up to ``p.state_timeout`` s for the first state, RuntimeError then)."""
    from .app import application, set_language, wait_for_group
    from .participant import ParticipantWindow
    app = application()
    translator = set_language(app, p.lang)
    g = p.fixed_group if p.fixed_group is not None else wait_for_group(client, p.state_timeout)
    return GuiParts(app, translator, ParticipantWindow(client, g), p)


def compose_experimenter(p: GuiParams, client: TeachClient) -> GuiParts:
    """The experimenter panel over ``client`` in ``p.lang`` (``p.group`` and ``p.state_timeout`` unused)."""
    from .app import application, set_language
    from .experimenter import ExperimenterPanel
    app = application()
    translator = set_language(app, p.lang)
    return GuiParts(app, translator, ExperimenterPanel(client), p)

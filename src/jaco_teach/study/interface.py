"""The teach interface: what the session, the teach node and the GUI say to each other.

This module is the seam between the participant GUI (and the experimenter panel) and the study
session. It holds only plain data (:class:`SessionState`, :class:`Controls`, :class:`Reply`), the
validation of command arguments that every implementation shares, the rule saying which controls a
group may use in which phase, and the abstract :class:`TeachClient`. :class:`Outcome` is the task's
(``task.minigolf.Outcome``, the one result shape of a movement), re-exported here.

One Session (study/session.py) implements the interface. Two clients reach it: the ROS client
(services of the teach node, ``ros.teach_client``) and ``study.local_client.LocalTeachClient``, which
calls an in-process ``Session`` directly (the GUI's tests drive a real session that way, study/desk.py).

Stability: the GUI is built against this file. Extend it (new optional fields with defaults, new
methods with default implementations), never rename or remove.

Why one module: the seam the GUI is built against (see Stability): plain data, the argument checks
every implementation shares and the controls rule, kept in one file on purpose.
"""
from __future__ import annotations

import dataclasses
import math
import threading
from abc import ABC, abstractmethod
from dataclasses import dataclass, field, replace
from enum import Enum, IntEnum
from typing import Any, Callable, Optional, Sequence, Tuple

from jaco_teach.config.defaults import SPEED_MAX, SPEED_MIN
from jaco_teach.task.minigolf import Outcome   # the one result shape of a movement (re-exported)

__all__ = [
    "Phase", "Group", "Controls", "Outcome", "SessionState", "Reply", "TeachClient",
    "PREFERENCES", "CONTROL_NAMES", "RECORDABLE_CONTROLS", "EXPLORATION_LEVELS",
    "allowed_controls", "check_feedback", "check_preference", "check_pair_flags", "check_movement", "check_exploration",
    "check_speed", "ArgumentError",
]


class Phase(str, Enum):
    """Where the session is. The value is the wire string (SessionState.msg ``phase``)."""

    IDLE = "idle"                            # node up, session not started
    PROPOSING = "proposing"                  # learner drawing and checking the next pair
    EXECUTING_1 = "executing_1"              # arm executing (or replaying) movement 1
    EXECUTING_2 = "executing_2"              # arm executing (or replaying) movement 2
    AWAITING_FEEDBACK = "awaiting_feedback"  # both shown; participant may replay, tune, submit
    UPDATING = "updating"                    # learner applying the feedback, journal being written
    DEMONSTRATING = "demonstrating"          # arm floating under gravity compensation, recording
    PAUSED = "paused"                        # experimenter pause or emergency stop; start resumes
    FINISHED = "finished"                    # all trials done (or stopped by the experimenter)

    @classmethod
    def parse(cls, value: "str | Phase") -> "Phase":
        """Phase from its wire string; ArgumentError naming the valid values otherwise."""
        try:
            return cls(value)
        except ValueError:
            raise ArgumentError(f"unknown phase {value!r}; expected one of {[p.value for p in cls]}") from None


class Group(IntEnum):
    """Study condition: 1 = preference only (baseline), 2 = preference plus all meta-modalities."""

    PREFERENCE_ONLY = 1
    META_MODALITIES = 2

    @classmethod
    def parse(cls, value: Any) -> "Group":
        """Group from 1, 2, '1' or '2'; ArgumentError otherwise."""
        try:
            if isinstance(value, bool):
                raise ValueError
            return cls(int(value))
        except (ValueError, TypeError):
            raise ArgumentError(f"unknown group {value!r}; expected 1 (preference only) or 2 (all modalities)") from None


class ArgumentError(ValueError):
    """A command argument is malformed (unknown enum, NaN, out of range, wrong size)."""


PREFERENCES: Tuple[str, ...] = ("none", "first", "second", "both")
"""Wire strings of the four-way preference (none: neither movement liked; both: both liked)."""

EXPLORATION_LEVELS: int = 5
"""Exploration has five levels 0..4 (2, the middle, is the default factor 1.0)."""

CONTROL_NAMES: Tuple[str, ...] = (
    "feedback", "guidance", "correction", "save_fallback", "replay", "exploration", "speed",
    "start_demonstration", "stop_demonstration", "load_fallback", "mark_hit",
    "start_session", "pause_session", "stop_session", "emergency_stop",
)
"""Names of :class:`Controls` fields, in order (SessionState.msg ``allowed_controls`` uses them)."""

RECORDABLE_CONTROLS: Tuple[str, ...] = ("heart", "guidance", "correction", "save_fallback",
                                        "exploration", "speed")
"""GUI clicks that are journaled as they happen (``record_control``), before feedback is submitted."""


@dataclass(frozen=True)
class Controls:
    """Which commands are accepted right now (given group and phase). True = allowed."""

    feedback: bool = False
    guidance: bool = False
    correction: bool = False
    save_fallback: bool = False
    replay: bool = False
    exploration: bool = False
    speed: bool = False
    start_demonstration: bool = False
    stop_demonstration: bool = False
    load_fallback: bool = False
    mark_hit: bool = False
    start_session: bool = False
    pause_session: bool = False
    stop_session: bool = False
    emergency_stop: bool = True

    def names(self) -> Tuple[str, ...]:
        """Names of the allowed controls, in CONTROL_NAMES order."""
        return tuple(n for n in CONTROL_NAMES if getattr(self, n))

    @classmethod
    def from_names(cls, names: Sequence[str]) -> "Controls":
        """Controls with exactly ``names`` allowed; unknown names raise ArgumentError."""
        unknown = sorted(set(names) - set(CONTROL_NAMES))
        if unknown:
            raise ArgumentError(f"unknown control name(s) {unknown}")
        return cls(**{n: (n in names) for n in CONTROL_NAMES})


@dataclass(frozen=True)
class SessionState:
    """Snapshot of the session, published after every change (latched /teach/state).

    ``trial`` is 1-based (0 before the first pair); ``playing`` is 0 when the arm shows nothing,
    else the movement (1|2) being executed. ``speed`` is the execution speed factor (1.0 = as
    generated); ``speed_min``/``speed_max`` its accepted range. ``speed_note`` explains a clamp
    ("speed 1.8 limited to 1.42: joint 2 velocity limit"), empty otherwise. ``outcomes`` holds the
    current pair's last known outcome per movement (None when not judged/marked yet).
    """

    participant: str = ""
    group: Group = Group.PREFERENCE_ONLY
    trial: int = 0
    n_trials: int = 40
    phase: Phase = Phase.IDLE
    playing: int = 0
    controls: Controls = field(default_factory=Controls)
    exploration: int = 2
    speed: float = 1.0
    last_error: str = ""
    last_message: str = ""
    speed_note: str = ""
    journal_path: str = ""
    # extensions (all optional, defaults keep older callers working)
    lang: str = "de"
    speed_min: float = SPEED_MIN
    speed_max: float = SPEED_MAX
    n_fallbacks: int = 0
    pair_id: int = -1
    outcomes: Tuple[Optional[Outcome], Optional[Outcome]] = (None, None)
    hits: int = 0
    simulated: bool = True
    resumed: bool = False
    waiting_for_arm: bool = False
    """Paused after an arm failure until the arm reports back (or the configured wait ends)."""
    speed_effective: float = 0.0
    """Speed factor the current pair actually runs at (the lower of its two movements' effective
    factors, below ``speed`` where the joints' limits slow it); 0 = not known (no pair yet)."""
    marks: Tuple[Tuple[Optional[bool], Optional[bool]], ...] = ()
    """Hit mark in force per trial 1..``trial`` and movement (corrections applied); None = unmarked."""
    shown: Tuple[bool, bool] = (False, False)
    """Which movements of the current trial have been shown to the end (only those can be marked)."""
    marks_missing: Tuple[int, ...] = ()
    """Movements of the current trial whose hit mark the submit waits for (empty when it does not wait)."""

    def with_changes(self, **changes: Any) -> "SessionState":
        """Copy with ``changes`` applied (dataclasses.replace)."""
        return replace(self, **changes)

    def to_dict(self) -> dict:
        """Plain JSON-able dict (enums as their values, controls as a list of names)."""
        d = dataclasses.asdict(self)
        d["group"] = int(self.group)
        d["phase"] = self.phase.value
        d["controls"] = list(self.controls.names())
        d["outcomes"] = [dataclasses.asdict(o) if o is not None else None for o in self.outcomes]
        d["marks"] = [list(m) for m in self.marks]
        d["shown"] = list(self.shown)
        d["marks_missing"] = list(self.marks_missing)
        return d


@dataclass(frozen=True)
class Reply:
    """Answer to every command: ``ok`` False means refused and nothing changed; ``message`` says why.

    ``code`` and ``params``: the message as a code of ``study.messages.CATALOGUE`` with its parameters
    (what a GUI translates); filled from ``message`` when not given, '' / {} for a text the catalogue
    does not know. Over ROS only ``message`` travels; the code is recovered the same way.
    """

    ok: bool
    message: str = ""
    code: str = field(default="", compare=False)
    params: dict = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        if not self.code and self.message:
            from .messages import parse
            got = parse(self.message)
            if got is not None:
                object.__setattr__(self, "code", got[0])
                object.__setattr__(self, "params", got[1])

    @classmethod
    def accept(cls, message: str = "accepted") -> "Reply":
        return cls(True, message)

    @classmethod
    def refuse(cls, message: str) -> "Reply":
        return cls(False, message)

    @classmethod
    def of(cls, ok: bool, code: str, **params: Any) -> "Reply":
        """Reply with catalogue ``code`` and ``params`` (the English message made from them)."""
        from .messages import text
        return cls(ok, text(code, **params), code, dict(params))

    def __bool__(self) -> bool:
        return self.ok


# ---------------------------------------------------------------------------------------------
# Argument checks shared by the session and the clients, so all refuse alike.

def check_preference(value: Any) -> str:
    """Normalise a preference ('none'|'first'|'second'|'both', any case) or raise ArgumentError."""
    if isinstance(value, Enum):
        value = value.value if isinstance(value.value, str) else value.name
    if not isinstance(value, str) or value.strip().lower() not in PREFERENCES:
        raise ArgumentError(f"unknown preference {value!r}; expected one of {list(PREFERENCES)}")
    return value.strip().lower()


def check_pair_flags(name: str, value: Any) -> Tuple[bool, bool]:
    """A per-movement flag pair (movement 1, movement 2) of real booleans, else ArgumentError."""
    if value is None:
        return (False, False)
    try:
        items = tuple(value)
    except TypeError:
        raise ArgumentError(f"{name} must be two booleans (movement 1, movement 2), got {value!r}") from None
    if len(items) != 2 or not all(isinstance(b, bool) or type(b).__name__ == "bool_" for b in items):
        raise ArgumentError(f"{name} must be two booleans (movement 1, movement 2), got {value!r}")
    return (bool(items[0]), bool(items[1]))


def check_feedback(preference: Any, guidance: Any, correction: Any,
                   save_fallback: Any) -> Tuple[str, Tuple[bool, bool], Tuple[bool, bool], Tuple[bool, bool]]:
    """The arguments of ``submit_feedback`` normalised (preference, guidance, correction, save_fallback),
    else ArgumentError naming the bad one. Whether the marks fit the preference is the session's rule."""
    return (check_preference(preference), check_pair_flags("guidance", guidance),
            check_pair_flags("correction", correction), check_pair_flags("save_fallback", save_fallback))


def check_movement(value: Any) -> int:
    """Movement number 1 or 2, else ArgumentError."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value not in (1, 2):
        raise ArgumentError(f"movement must be 1 or 2, got {value!r}")
    return int(value)


def check_exploration(value: Any) -> int:
    """Exploration level, a whole number 0..EXPLORATION_LEVELS-1, else ArgumentError."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ArgumentError(f"exploration level must be a whole number 0..{EXPLORATION_LEVELS - 1}, got {value!r}")
    if not math.isfinite(value) or int(value) != value or not 0 <= value < EXPLORATION_LEVELS:
        raise ArgumentError(f"exploration level must be a whole number 0..{EXPLORATION_LEVELS - 1}, got {value!r}")
    return int(value)


def check_speed(value: Any, lo: float, hi: float) -> float:
    """Speed factor, finite and within [lo, hi] (dimensionless, 1.0 = as generated), else ArgumentError."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ArgumentError(f"speed must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ArgumentError(f"speed must be finite, got {value!r}")
    if not lo <= v <= hi:
        raise ArgumentError(f"speed {v:g} is outside the allowed range {lo:g}..{hi:g}")
    return v


def allowed_controls(group: Group, phase: Phase, *, n_fallbacks: int = 0,
                     demonstration_pending: bool = False, waiting_for_arm: bool = False) -> Controls:
    """Which commands the session accepts for ``group`` in ``phase``.

    Group 1 only ever gets preference feedback and replay; the meta-modalities (guidance, correction,
    fallback save and load, exploration, speed, demonstration) are Group 2's. Experimenter commands
    (start/pause/stop session, mark hit, emergency stop) do not depend on the group.
    ``demonstration_pending``: unused, reserved. ``waiting_for_arm``: paused after an arm failure and
    the arm has not reported back yet: no start until it has.
    """
    meta = group == Group.META_MODALITIES
    if phase == Phase.IDLE:
        return Controls(start_session=True, stop_session=True)
    # mark_hit: the experimenter may mark (or correct) any movement that has been shown, in every phase
    # after the start; which movements have been shown is SessionState.shown / .marks.
    if phase == Phase.PAUSED:
        # Group 2 may change speed/exploration while paused (e.g. slower after the arm failed a swing).
        return Controls(start_session=not waiting_for_arm, stop_session=True, speed=meta, exploration=meta,
                        mark_hit=True)
    if phase == Phase.FINISHED:
        return Controls(emergency_stop=True, mark_hit=True)
    if phase in (Phase.PROPOSING, Phase.UPDATING):
        return Controls(pause_session=True, stop_session=True, mark_hit=True)
    if phase in (Phase.EXECUTING_1, Phase.EXECUTING_2):
        return Controls(pause_session=True, stop_session=True, mark_hit=True)
    if phase == Phase.DEMONSTRATING:
        return Controls(stop_demonstration=True, stop_session=True, mark_hit=True)
    if phase == Phase.AWAITING_FEEDBACK:
        return Controls(feedback=True, replay=True, mark_hit=True, pause_session=True, stop_session=True,
                        guidance=meta, correction=meta, save_fallback=meta, exploration=meta, speed=meta,
                        start_demonstration=meta, load_fallback=meta and n_fallbacks > 0)
    raise AssertionError(f"unhandled phase {phase}")


def text_of(code: str, **params: Any) -> str:
    """English message of a ``study.messages`` code."""
    from .messages import text
    return text(code, **params)


# ---------------------------------------------------------------------------------------------

StateCallback = Callable[[SessionState], None]


class TeachClient(ABC):
    """What the GUI and the experimenter panel can ask of a study session.

    Every command returns a :class:`Reply`; a refused command (wrong phase, not allowed for the
    group, malformed argument) changes nothing and says why in ``message``. Commands that the
    session accepts are journaled (fsynced) before the reply arrives. State changes arrive through
    ``subscribe`` callbacks, possibly from another thread (Qt users should marshal to the GUI thread).
    """

    @abstractmethod
    def submit_feedback(self, preference: str, guidance: Sequence[bool] = (False, False),
                        correction: Sequence[bool] = (False, False),
                        save_fallback: Sequence[bool] = (False, False), pair_id: int = -1) -> Reply:
        """Feedback for the current pair. ``preference`` in PREFERENCES; flag pairs are
        (movement 1, movement 2). Guidance must mark a preferred movement, correction a rejected one.
        ``pair_id``: the pair the feedback is about (refused when another pair is shown); -1 = the current."""

    @abstractmethod
    def replay(self, movement: int, pair_id: int = -1) -> Reply:
        """Execute movement 1 or 2 of the current pair again (returns once started); ``pair_id`` as in
        :meth:`submit_feedback`."""

    @abstractmethod
    def set_exploration(self, level: int) -> Reply:
        """Exploration level 0..4 (Group 2)."""

    @abstractmethod
    def set_speed(self, factor: float) -> Reply:
        """Execution speed factor (Group 2); may be clamped to the joint velocity limits (see speed_note)."""

    @abstractmethod
    def start_demonstration(self) -> Reply:
        """Let the arm float for kinesthetic teaching (Group 2, while awaiting feedback)."""

    @abstractmethod
    def stop_demonstration(self) -> Reply:
        """End the demonstration; the recording becomes the new mean and the next trial starts."""

    @abstractmethod
    def load_fallback(self) -> Reply:
        """Load the last saved fallback movement (acts as a demonstration; Group 2)."""

    @abstractmethod
    def mark_hit(self, movement: int, hit: bool, trial: int = 0) -> Reply:
        """Experimenter marks movement 1 or 2 of ``trial`` (0 = the current trial) as hit or missed.

        Only a movement that has been shown can be marked; marking an earlier trial is a correction
        (journaled as such, the original kept). The reply names the trial and the movement."""

    @abstractmethod
    def start_session(self) -> Reply:
        """Start (from idle) or resume (from paused) the session."""

    @abstractmethod
    def pause_session(self) -> Reply:
        """Pause after cancelling any running movement; start_session resumes (the pair is shown again)."""

    @abstractmethod
    def stop_session(self) -> Reply:
        """End the session early (phase finished); the journal is kept."""

    @abstractmethod
    def emergency_stop(self) -> Reply:
        """Stop the arm now, whatever the phase (always accepted), and pause the session."""

    @abstractmethod
    def subscribe(self, callback: StateCallback) -> Callable[[], None]:
        """Call ``callback(state)`` on every state change (and once with the current state, if any).
        Returns a function that unsubscribes."""

    def record_control(self, name: str, value: Any) -> Reply:
        """Journal a GUI click that is not itself a command (a heart or a guidance box toggled).
        ``name`` in RECORDABLE_CONTROLS. Default: refused (implementations that journal override it)."""
        return Reply.refuse("this client does not record GUI clicks")

    def state(self) -> Optional[SessionState]:
        """The latest known state (None before the first one arrived)."""
        return None

    def close(self) -> None:
        """Release resources (ROS service proxies, subscriptions)."""


class _Subscribers:
    """Thread-safe callback list (the session's subscribers)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._callbacks: list[StateCallback] = []

    def add(self, cb: StateCallback) -> Callable[[], None]:
        with self._lock:
            self._callbacks.append(cb)

        def unsubscribe() -> None:
            with self._lock:
                if cb in self._callbacks:
                    self._callbacks.remove(cb)
        return unsubscribe

    def emit(self, state: SessionState) -> None:
        with self._lock:
            cbs = list(self._callbacks)
        for cb in cbs:
            cb(state)


"""The teach interface: what the session, the teach node and the GUI say to each other.

This module is the seam between the participant GUI (and the experimenter panel) and the study
session. It holds only plain data (:class:`SessionState`, :class:`Controls`, :class:`Reply`), the
validation of command arguments that every implementation shares, the rule saying which controls a
group may use in which phase, the abstract :class:`TeachClient`, and :class:`FakeTeachClient`, an
in-process client with no learner and no arm for GUI tests.

Two real implementations exist: the ROS client (services of the teach node, ``ros.teach_client``)
and ``study.local_client.LocalTeachClient`` which wraps an in-process ``Session`` directly.

Stability: the GUI is built against this file. Extend it (new optional fields with defaults, new
methods with default implementations), never rename or remove.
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

__all__ = [
    "Phase", "Group", "Controls", "Outcome", "SessionState", "Reply", "TeachClient", "FakeTeachClient",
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
class Outcome:
    """Result of one executed movement on the minigolf table (simulation judge or experimenter mark).

    ``distance``: closest distance of the ball to the hole, metres (None when only marked by hand).
    ``rest``: where the ball stopped, (x, y) metres in the base frame (None when unknown).
    """

    hit: bool
    distance: Optional[float] = None
    rest: Optional[Tuple[float, float]] = None
    source: str = "sim"   # sim | experimenter
    contact: Optional[bool] = None   # the club touched the ball (None when unknown)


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
# Argument checks shared by every implementation (session, node, fakes), so all refuse alike.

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
    """English message of a ``study.messages`` code (shorthand for the fakes)."""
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
    """Thread-safe callback list; used by the fake and the real clients."""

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


class FakeTeachClient(TeachClient):
    """In-process TeachClient with no learner, no arm and no ROS, for GUI tests.

    It applies the same argument checks and the same phase/group rules as the real session, records
    every call in ``calls`` as ``(name, args)``, and walks a simplified trial cycle: start_session ->
    awaiting_feedback of trial 1 (no executions unless ``show_executions``); accepted feedback ->
    next trial; after ``n_trials`` -> finished. A test can force any state with ``set_state``.
    """

    def __init__(self, participant: str = "P00", group: Group | int = Group.META_MODALITIES,
                 n_trials: int = 40, lang: str = "de", show_executions: bool = False) -> None:
        self.calls: list[tuple[str, tuple]] = []
        self.show_executions = show_executions
        self._subs = _Subscribers()
        self._lock = threading.RLock()
        g = Group.parse(group)
        self._state = SessionState(participant=participant, group=g, n_trials=n_trials, lang=lang,
                                   controls=allowed_controls(g, Phase.IDLE), journal_path="(fake)")
        self._fallbacks = 0

    # -- test helpers --------------------------------------------------------------------------
    def set_state(self, **changes: Any) -> SessionState:
        """Force fields (e.g. phase=Phase.EXECUTING_1, playing=1); controls follow unless given."""
        with self._lock:
            st = self._state.with_changes(**changes)
            if "controls" not in changes:
                st = st.with_changes(controls=allowed_controls(st.group, st.phase, n_fallbacks=st.n_fallbacks))
            if "shown" not in changes:
                # as a session would report it: what of the current pair has been shown by this phase
                st = st.with_changes(shown={Phase.AWAITING_FEEDBACK: (True, True), Phase.EXECUTING_2: (True, False),
                                            Phase.UPDATING: (True, True), Phase.FINISHED: (True, True)
                                            }.get(st.phase, st.shown if "trial" not in changes else (False, False)))
            if len(st.marks) < st.trial:
                st = st.with_changes(marks=tuple(st.marks) + ((None, None),) * (st.trial - len(st.marks)))
            self._state = st
        self._subs.emit(st)
        return st

    def state(self) -> SessionState:
        with self._lock:
            return self._state

    # -- internals ------------------------------------------------------------------------------
    def _guard(self, control: str) -> Optional[Reply]:
        st = self._state
        if not getattr(st.controls, control):
            meta_only = {"guidance", "correction", "save_fallback", "exploration", "speed",
                         "start_demonstration", "load_fallback"}
            if st.group == Group.PREFERENCE_ONLY and control in meta_only:
                return Reply.refuse(f"{control} is not available to group 1 (preference only)")
            return Reply.refuse(f"{control} is not possible in phase {st.phase.value}")
        return None

    def _done(self, message: str = "accepted", **changes: Any) -> Reply:
        changes.setdefault("last_error", "")
        changes.setdefault("last_message", message)
        self.set_state(**changes)
        return Reply.accept(message)

    def _refused(self, reply: Reply) -> Reply:
        self.set_state(last_error=reply.message)
        return reply

    def _call(self, name: str, *args: Any) -> None:
        self.calls.append((name, args))

    # -- commands -------------------------------------------------------------------------------
    def _stale(self, command: str, pair_id: Any) -> Optional[Reply]:
        st = self._state
        if isinstance(pair_id, int) and pair_id >= 0 and pair_id != st.pair_id:
            return Reply.of(False, "stale_pair", command=command, asked=pair_id, current=st.pair_id, trial=st.trial)
        return None

    def submit_feedback(self, preference, guidance=(False, False), correction=(False, False),
                        save_fallback=(False, False), pair_id=-1) -> Reply:
        with self._lock:
            self._call("submit_feedback", preference, guidance, correction, save_fallback)
            try:
                pref, g, c, s = check_feedback(preference, guidance, correction, save_fallback)
            except ArgumentError as exc:
                return self._refused(Reply.refuse(str(exc)))
            r = self._guard("feedback")
            if r is None:             # (a refusal is a falsy Reply: no "or" here)
                r = self._stale("submit_feedback", pair_id)
            for name, flags in (("guidance", g), ("correction", c), ("save_fallback", s)):
                if r is None and any(flags):
                    r = self._guard(name)
            if r is not None:
                return self._refused(r)
            liked = {"none": (False, False), "first": (True, False), "second": (False, True),
                     "both": (True, True)}[pref]
            for i in range(2):
                if g[i] and not liked[i]:
                    return self._refused(Reply.refuse(f"guidance on movement {i + 1} contradicts preference '{pref}'"))
                if c[i] and liked[i]:
                    return self._refused(Reply.refuse(f"correction on movement {i + 1} contradicts preference '{pref}'"))
            self._fallbacks += sum(s)
            st = self._state
            if st.trial >= st.n_trials:
                return self._done("feedback accepted; session finished", phase=Phase.FINISHED,
                                  n_fallbacks=self._fallbacks)
            return self._done("feedback accepted", trial=st.trial + 1, phase=Phase.AWAITING_FEEDBACK,
                              n_fallbacks=self._fallbacks, pair_id=st.pair_id + 1, outcomes=(None, None))

    def replay(self, movement, pair_id=-1) -> Reply:
        with self._lock:
            self._call("replay", movement)
            try:
                m = check_movement(movement)
            except ArgumentError as exc:
                return self._refused(Reply.refuse(str(exc)))
            r = self._guard("replay")
            if r is None:             # (a refusal is a falsy Reply: no "or" here)
                r = self._stale("replay", pair_id)
            if r is not None:
                return self._refused(r)
            return self._done(f"replaying movement {m}")

    def set_exploration(self, level) -> Reply:
        with self._lock:
            self._call("set_exploration", level)
            try:
                lv = check_exploration(level)
            except ArgumentError as exc:
                return self._refused(Reply.refuse(str(exc)))
            r = self._guard("exploration")
            if r is not None:
                return self._refused(r)
            return self._done(f"exploration level {lv}", exploration=lv)

    def set_speed(self, factor) -> Reply:
        with self._lock:
            self._call("set_speed", factor)
            st = self._state
            try:
                v = check_speed(factor, st.speed_min, st.speed_max)
            except ArgumentError as exc:
                return self._refused(Reply.refuse(str(exc)))
            r = self._guard("speed")
            if r is not None:
                return self._refused(r)
            return self._done(f"speed {v:g}", speed=v, speed_note="")

    def start_demonstration(self) -> Reply:
        with self._lock:
            self._call("start_demonstration")
            r = self._guard("start_demonstration")
            if r is not None:
                return self._refused(r)
            return self._done(text_of("demonstration_started"), phase=Phase.DEMONSTRATING)

    def stop_demonstration(self) -> Reply:
        with self._lock:
            self._call("stop_demonstration")
            r = self._guard("stop_demonstration")
            if r is not None:
                return self._refused(r)
            st = self._state
            if st.trial >= st.n_trials:
                return self._done(text_of("demonstration_taken", seconds="2.0"), phase=Phase.FINISHED)
            return self._done(text_of("demonstration_taken", seconds="2.0"), phase=Phase.AWAITING_FEEDBACK,
                              trial=st.trial + 1)

    def load_fallback(self) -> Reply:
        with self._lock:
            self._call("load_fallback")
            r = self._guard("load_fallback")
            if r is not None:
                return self._refused(r)
            st = self._state
            if st.trial >= st.n_trials:
                return self._done(text_of("fallback_loaded"), phase=Phase.FINISHED)
            return self._done(text_of("fallback_loaded"), trial=st.trial + 1)

    def mark_hit(self, movement, hit, trial=0) -> Reply:
        with self._lock:
            self._call("mark_hit", movement, hit, trial)
            try:
                m = check_movement(movement)
                if not isinstance(hit, bool):
                    raise ArgumentError(f"hit must be true or false, got {hit!r}")
            except ArgumentError as exc:
                return self._refused(Reply.refuse(str(exc)))
            r = self._guard("mark_hit")
            if r is not None:
                return self._refused(r)
            st = self._state
            k = int(trial) or st.trial
            if not 1 <= k <= st.trial:
                return self._refused(Reply.of(False, "mark_no_trial", trial=k, current=st.trial))
            marks = [list(x) for x in st.marks] + [[None, None] for _ in range(st.trial - len(st.marks))]
            verdict = "hit" if hit else "miss"
            if k < st.trial:
                previous = marks[k - 1][m - 1]
                marks[k - 1][m - 1] = hit
                prev = "unmarked" if previous is None else ("hit" if previous else "miss")
                return self._done(text_of("corrected", trial=k, movement=m, verdict=verdict, previous=prev),
                                  marks=tuple(tuple(x) for x in marks))
            marks[k - 1][m - 1] = hit
            outs = list(st.outcomes)
            outs[m - 1] = Outcome(hit=hit, source="experimenter")
            return self._done(text_of("marked", trial=k, movement=m, verdict=verdict), outcomes=tuple(outs),
                              marks=tuple(tuple(x) for x in marks))

    def start_session(self) -> Reply:
        with self._lock:
            self._call("start_session")
            r = self._guard("start_session")
            if r is not None:
                return self._refused(r)
            st = self._state
            trial = max(st.trial, 1)
            return self._done("session started" if st.phase == Phase.IDLE else "session resumed",
                              trial=trial, phase=Phase.AWAITING_FEEDBACK, pair_id=max(st.pair_id, 0))

    def pause_session(self) -> Reply:
        with self._lock:
            self._call("pause_session")
            r = self._guard("pause_session")
            if r is not None:
                return self._refused(r)
            return self._done("session paused", phase=Phase.PAUSED, playing=0)

    def stop_session(self) -> Reply:
        with self._lock:
            self._call("stop_session")
            r = self._guard("stop_session")
            if r is not None:
                return self._refused(r)
            return self._done("session stopped", phase=Phase.FINISHED, playing=0)

    def emergency_stop(self) -> Reply:
        with self._lock:
            self._call("emergency_stop")
            st = self._state
            if st.phase in (Phase.IDLE, Phase.FINISHED, Phase.PAUSED):
                return self._done("arm stopped", playing=0)
            return self._done("emergency stop: arm stopped, session paused", phase=Phase.PAUSED, playing=0)

    def record_control(self, name, value) -> Reply:
        with self._lock:
            self._call("record_control", name, value)
            if name not in RECORDABLE_CONTROLS:
                return Reply.refuse(f"unknown control {name!r}; expected one of {list(RECORDABLE_CONTROLS)}")
            return Reply.accept("recorded")

    def subscribe(self, callback: StateCallback) -> Callable[[], None]:
        unsub = self._subs.add(callback)
        callback(self.state())
        return unsub

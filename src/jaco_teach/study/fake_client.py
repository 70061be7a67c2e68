"""The GUI's test double of the teach interface: :class:`FakeTeachClient`, no learner, no arm, no ROS.

It shares the interface's argument checks and phase/group rules (``study.interface``), so a GUI test
sees the same refusals as with the real session; the trial cycle itself is simplified.
"""
from __future__ import annotations

import threading
from typing import Any, Callable, Optional

from .interface import (RECORDABLE_CONTROLS, ArgumentError, Group, Outcome, Phase, Reply, SessionState,
                        StateCallback, TeachClient, _Subscribers, allowed_controls, check_exploration,
                        check_feedback, check_movement, check_speed, text_of)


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

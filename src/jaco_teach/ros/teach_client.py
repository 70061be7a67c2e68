"""The TeachClient over ROS: the teach node's services and its latched state topic.

This is the one module of ``study`` that needs ROS (rospy, the generated jaco_teach messages); it is
imported only by the GUI's ROS mode, the teach node (for the message converters) and the demo.
"""
from __future__ import annotations

import json
import math
import threading
from typing import Any, Callable, Optional, Sequence

from jaco_teach.study.idempotency import RequestIds, call_with_retries
from jaco_teach.study.interface import (CONTROL_NAMES, Controls, Group, Outcome, Phase, Reply, SessionState, TeachClient,
                        _Subscribers)

SERVICES = {
    # service name -> srv type name
    "submit_feedback": "SubmitFeedback", "replay": "Replay", "set_exploration": "SetExploration",
    "set_speed": "SetSpeed", "mark_hit": "MarkHit", "record_control": "RecordControl",
    "start_demonstration": "TeachCommand", "stop_demonstration": "TeachCommand",
    "load_fallback": "TeachCommand", "start_session": "TeachCommand", "pause_session": "TeachCommand",
    "stop_session": "TeachCommand", "emergency_stop": "TeachCommand",
}


def outcome_to_msg(outcome: Optional[Outcome], trial: int = 0, movement: int = 0, replay: bool = False):
    """interface.Outcome (or None = unknown) -> jaco_teach/MovementOutcome."""
    from jaco_teach.msg import MovementOutcome
    m = MovementOutcome(trial=trial, movement=movement, replay=replay, known=outcome is not None)
    m.distance = m.rest_x = m.rest_y = math.nan
    if outcome is not None:
        m.hit = bool(outcome.hit)
        m.distance = math.nan if outcome.distance is None else float(outcome.distance)
        if outcome.rest is not None:
            m.rest_x, m.rest_y = float(outcome.rest[0]), float(outcome.rest[1])
        m.source = outcome.source
        m.contact_known = outcome.contact is not None
        m.contact = bool(outcome.contact)
    return m


def msg_to_outcome(m) -> Optional[Outcome]:
    if not m.known:
        return None
    dist = None if math.isnan(m.distance) else m.distance
    rest = None if math.isnan(m.rest_x) else (m.rest_x, m.rest_y)
    return Outcome(hit=m.hit, distance=dist, rest=rest, source=m.source or "sim",
                   contact=m.contact if m.contact_known else None)


def state_to_msg(st: SessionState, stamp: Any = None):
    """interface.SessionState -> jaco_teach/SessionState (``stamp``: a rospy.Time or None)."""
    from jaco_teach.msg import SessionState as Msg
    m = Msg()
    if stamp is not None:
        m.header.stamp = stamp
    m.participant, m.group, m.lang = st.participant, int(st.group), st.lang
    m.trial, m.n_trials, m.phase, m.playing = st.trial, st.n_trials, st.phase.value, st.playing
    m.allowed_controls = list(st.controls.names())
    m.pair_id, m.exploration, m.speed = st.pair_id, st.exploration, st.speed
    m.speed_min, m.speed_max, m.speed_note = st.speed_min, st.speed_max, st.speed_note
    m.n_fallbacks, m.hits, m.simulated, m.resumed = st.n_fallbacks, st.hits, st.simulated, st.resumed
    m.waiting_for_arm = st.waiting_for_arm
    m.speed_effective = float(st.speed_effective)
    m.marks = [-1 if v is None else int(bool(v)) for pair in st.marks for v in pair]
    m.shown = [bool(v) for v in st.shown]
    m.marks_missing = [int(v) for v in st.marks_missing]
    m.outcomes = [outcome_to_msg(o, st.trial, i + 1) for i, o in enumerate(st.outcomes)]
    m.last_error, m.last_message, m.journal_path = st.last_error, st.last_message, st.journal_path
    return m


def msg_to_state(m) -> SessionState:
    """jaco_teach/SessionState -> interface.SessionState (unknown control names are ignored)."""
    outs = [msg_to_outcome(o) for o in m.outcomes[:2]]
    outs += [None] * (2 - len(outs))
    return SessionState(
        participant=m.participant, group=Group.parse(m.group), trial=m.trial, n_trials=m.n_trials,
        phase=Phase.parse(m.phase), playing=m.playing,
        controls=Controls.from_names([n for n in m.allowed_controls if n in CONTROL_NAMES]),
        exploration=m.exploration, speed=m.speed, last_error=m.last_error, last_message=m.last_message,
        speed_note=m.speed_note, journal_path=m.journal_path, lang=m.lang, speed_min=m.speed_min,
        speed_max=m.speed_max, n_fallbacks=m.n_fallbacks, pair_id=m.pair_id, outcomes=tuple(outs),
        hits=m.hits, simulated=m.simulated, resumed=m.resumed, waiting_for_arm=m.waiting_for_arm,
        speed_effective=float(getattr(m, "speed_effective", 0.0)),
        marks=tuple((None if a < 0 else bool(a), None if b < 0 else bool(b))
                    for a, b in zip(list(m.marks)[0::2], list(m.marks)[1::2])),
        shown=(tuple(bool(v) for v in m.shown) + (False, False))[:2],
        marks_missing=tuple(int(v) for v in bytearray(m.marks_missing)) if isinstance(m.marks_missing, bytes)
        else tuple(int(v) for v in m.marks_missing))


class RosTeachClient(TeachClient):
    """TeachClient over the teach node's services (``ns`` default /teach).

    Service proxies are not persistent, so a restarted teach node is reached again transparently.
    Every call carries a fresh request id; a call whose reply was lost (the link dropped, the node was
    killed mid-call) is sent again with the same id, up to ``attempts`` times, so it counts once
    (study/idempotency.py). A call that cannot reach the node (not running, timed out) returns
    ``Reply(False, reason)``. rospy must be initialised (rospy.init_node) by the caller.
    """

    def __init__(self, ns: str = "/teach", timeout: float = 10.0, attempts: int = 4) -> None:
        import rospy
        from jaco_teach import srv
        from jaco_teach.msg import SessionState as StateMsg
        self._rospy = rospy
        self.ns = ns.rstrip("/")
        self.timeout = timeout
        self.attempts = int(attempts)
        self._ids = RequestIds()
        self._types = {name: getattr(srv, t) for name, t in SERVICES.items()}
        self._subs = _Subscribers()
        self._latest: Optional[SessionState] = None
        self._lock = threading.Lock()
        self._sub = rospy.Subscriber(f"{self.ns}/state", StateMsg, self._on_state, queue_size=50)

    def _on_state(self, m) -> None:
        st = msg_to_state(m)
        with self._lock:
            self._latest = st
        self._subs.emit(st)

    def _call(self, name: str, *args: Any) -> Reply:
        rospy = self._rospy
        full = f"{self.ns}/{name}"
        rid = self._ids.next()

        def once() -> Any:
            rospy.wait_for_service(full, timeout=self.timeout)
            return rospy.ServiceProxy(full, self._types[name])(*args, rid)

        def retrying(n: int, exc: BaseException) -> None:
            rospy.logwarn(f"{full}: reply lost ({exc}); sending request {rid} again ({n}/{self.attempts - 1})")
        try:
            resp = call_with_retries(once, (rospy.ServiceException, OSError), attempts=self.attempts,
                                     on_retry=retrying)
        except rospy.ServiceException as exc:      # before ROSException: it is one
            return Reply.refuse(f"call {full} failed: {exc}")
        except (rospy.ROSException, OSError) as exc:
            return Reply.refuse(f"teach node not reachable ({full}): {exc}")
        return Reply(bool(resp.ok), resp.message)

    def submit_feedback(self, preference: str, guidance: Sequence[bool] = (False, False),
                        correction: Sequence[bool] = (False, False),
                        save_fallback: Sequence[bool] = (False, False), pair_id: int = -1) -> Reply:
        return self._call("submit_feedback", str(preference), list(guidance), list(correction), list(save_fallback),
                          int(pair_id))

    def replay(self, movement: int, pair_id: int = -1) -> Reply:
        return self._call("replay", int(movement), int(pair_id))

    def set_exploration(self, level: int) -> Reply:
        return self._call("set_exploration", int(level))

    def set_speed(self, factor: float) -> Reply:
        return self._call("set_speed", float(factor))

    def start_demonstration(self) -> Reply:
        return self._call("start_demonstration")

    def stop_demonstration(self) -> Reply:
        return self._call("stop_demonstration")

    def load_fallback(self) -> Reply:
        return self._call("load_fallback")

    def mark_hit(self, movement: int, hit: bool, trial: int = 0) -> Reply:
        return self._call("mark_hit", int(movement), bool(hit), int(trial))

    def start_session(self) -> Reply:
        return self._call("start_session")

    def pause_session(self) -> Reply:
        return self._call("pause_session")

    def stop_session(self) -> Reply:
        return self._call("stop_session")

    def emergency_stop(self) -> Reply:
        return self._call("emergency_stop")

    def record_control(self, name: str, value: Any) -> Reply:
        return self._call("record_control", str(name), json.dumps(value))

    def subscribe(self, callback: Callable[[SessionState], None]) -> Callable[[], None]:
        unsub = self._subs.add(callback)
        with self._lock:
            st = self._latest
        if st is not None:
            callback(st)
        return unsub

    def state(self) -> Optional[SessionState]:
        with self._lock:
            return self._latest

    def wait_for(self, predicate: Callable[[SessionState], bool], timeout: float) -> SessionState:
        """Block until the latest state satisfies ``predicate``; TimeoutError otherwise."""
        cond = threading.Condition()

        def poke(_st: SessionState) -> None:
            with cond:
                cond.notify_all()
        unsub = self._subs.add(poke)
        try:
            import time
            deadline = time.monotonic() + timeout
            with cond:
                while True:
                    st = self.state()
                    if st is not None and predicate(st):
                        return st
                    left = deadline - time.monotonic()
                    if left <= 0 or self._rospy.is_shutdown():
                        raise TimeoutError(f"teach state did not reach the expected condition; last: "
                                           f"{st.phase.value + ' trial ' + str(st.trial) if st else 'no state'}")
                    cond.wait(min(left, 0.5))
        finally:
            unsub()

    def close(self) -> None:
        self._sub.unregister()

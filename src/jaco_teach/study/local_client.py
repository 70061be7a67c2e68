"""TeachClients that call an in-process :class:`~jaco_teach.study.session.Session` directly.

For the GUI without ROS (a desk demo, the GUI's tests and screenshots on a real session,
study/desk.py) and for the ROS-free session tests: the same calls, the same replies, the same state
callbacks as the ROS client, minus the services. :class:`RecordingClient` is the thin test double
around it: it records every call and can stand for a teach node that is slow, gone or silent; what
the session answers stays the session's own.
"""
from __future__ import annotations

import queue
import threading
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from .interface import Reply, SessionState, TeachClient
from .session import Session


class LocalTeachClient(TeachClient):
    """TeachClient over a Session in this process (calls run in the caller's thread).

    Every command goes through :meth:`_call` (name, the arguments as recorded, the call itself), the
    one seam a wrapper needs."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def _call(self, name: str, args: Tuple[Any, ...], run: Callable[[], Reply]) -> Reply:
        return run()

    def submit_feedback(self, preference: str, guidance: Sequence[bool] = (False, False),
                        correction: Sequence[bool] = (False, False),
                        save_fallback: Sequence[bool] = (False, False), pair_id: int = -1) -> Reply:
        return self._call("submit_feedback", (preference, guidance, correction, save_fallback),
                          lambda: self.session.submit_feedback(preference, guidance, correction, save_fallback,
                                                               pair_id))

    def replay(self, movement: int, pair_id: int = -1) -> Reply:
        return self._call("replay", (movement,), lambda: self.session.replay(movement, pair_id))

    def set_exploration(self, level: int) -> Reply:
        return self._call("set_exploration", (level,), lambda: self.session.set_exploration(level))

    def set_speed(self, factor: float) -> Reply:
        return self._call("set_speed", (factor,), lambda: self.session.set_speed(factor))

    def start_demonstration(self) -> Reply:
        return self._call("start_demonstration", (), self.session.start_demonstration)

    def stop_demonstration(self) -> Reply:
        return self._call("stop_demonstration", (), self.session.stop_demonstration)

    def load_fallback(self) -> Reply:
        return self._call("load_fallback", (), self.session.load_fallback)

    def mark_hit(self, movement: int, hit: bool, trial: int = 0) -> Reply:
        return self._call("mark_hit", (movement, hit, trial), lambda: self.session.mark_hit(movement, hit, trial))

    def start_session(self) -> Reply:
        return self._call("start_session", (), self.session.start_session)

    def pause_session(self) -> Reply:
        return self._call("pause_session", (), self.session.pause_session)

    def stop_session(self) -> Reply:
        return self._call("stop_session", (), self.session.stop_session)

    def emergency_stop(self) -> Reply:
        return self._call("emergency_stop", (), self.session.emergency_stop)

    def record_control(self, name: str, value: Any) -> Reply:
        return self._call("record_control", (name, value), lambda: self.session.record_control(name, value))

    def subscribe(self, callback: Callable[[SessionState], None]) -> Callable[[], None]:
        return self.session.subscribe(callback)

    def state(self) -> Optional[SessionState]:
        return self.session.state()

    def wait_for(self, predicate: Callable[[SessionState], bool], timeout: float) -> SessionState:
        """Block until ``predicate(state)`` holds (wall s ``timeout``), as the ROS client's wait_for."""
        return self.session.wait_for(predicate, timeout)


@dataclass
class Gate:
    """A held command: ``entered`` is set when a call arrives, which then waits for ``release``."""

    entered: threading.Event = field(default_factory=threading.Event)
    release: threading.Event = field(default_factory=threading.Event)


class RecordingClient(LocalTeachClient):
    """LocalTeachClient that records every call in ``calls`` as ``(name, args)`` and can stand for a
    teach node that is slow (:meth:`hold`: a call waits until the test releases it, then reaches the
    session), gone (:meth:`fail`: the call raises, as a service that is not available) or silent
    (``silent``: no state is published to subscribers and ``state()`` is None, a node that has not
    published yet). It never answers for the session.

    States reach each subscriber from a delivery thread of its own, in the order they happened, as
    the ROS client's subscriber thread delivers them (a Qt window then always gets them queued: a
    state delivered directly in the caller's thread could overtake older ones still queued).

    ``hold_timeout``: wall s a held call waits for its release before it raises TimeoutError (a test
    that forgot to release fails instead of hanging)."""

    def __init__(self, session: Session, silent: bool = False, hold_timeout: float = 10.0) -> None:
        super().__init__(session)
        self.calls: List[Tuple[str, Tuple[Any, ...]]] = []
        self.silent = silent
        self.hold_timeout = float(hold_timeout)
        self._gates: Dict[str, Gate] = {}
        self._failures: Dict[str, BaseException] = {}
        self._lock = threading.Lock()
        self._deliveries: List[Callable[[], None]] = []

    def hold(self, name: str) -> Gate:
        """Calls of ``name`` from now on wait for the returned gate's ``release``."""
        gate = Gate()
        with self._lock:
            self._gates[name] = gate
        return gate

    def fail(self, name: str, exc: BaseException) -> None:
        """Calls of ``name`` from now on raise ``exc`` (recorded, never reaching the session)."""
        with self._lock:
            self._failures[name] = exc

    def names(self) -> List[str]:
        """The names of the calls so far, in order."""
        with self._lock:
            return [n for n, _ in self.calls]

    def named(self, name: str) -> List[Tuple[Any, ...]]:
        """The arguments of the calls of ``name`` so far, in order."""
        with self._lock:
            return [a for n, a in self.calls if n == name]

    def _call(self, name: str, args: Tuple[Any, ...], run: Callable[[], Reply]) -> Reply:
        with self._lock:
            self.calls.append((name, args))
            gate, exc = self._gates.get(name), self._failures.get(name)
        if exc is not None:
            raise exc
        if gate is not None:
            gate.entered.set()
            if not gate.release.wait(self.hold_timeout):
                raise TimeoutError(f"{name} was held and never released")
        return run()

    def subscribe(self, callback: Callable[[SessionState], None]) -> Callable[[], None]:
        if self.silent:
            return lambda: None
        states: "queue.Queue[Optional[SessionState]]" = queue.Queue()
        live = threading.Event()
        live.set()

        def deliver() -> None:
            while True:
                st = states.get()
                if st is None:
                    return
                if live.is_set():
                    callback(st)
        threading.Thread(target=deliver, name="state-delivery", daemon=True).start()
        unsubscribe_session = self.session.subscribe(states.put)   # the current state first

        def unsubscribe() -> None:
            if live.is_set():
                live.clear()
                unsubscribe_session()
                states.put(None)
        with self._lock:
            self._deliveries.append(unsubscribe)
        return unsubscribe

    def state(self) -> Optional[SessionState]:
        return None if self.silent else super().state()

    def close(self) -> None:
        """End every subscriber's delivery thread."""
        with self._lock:
            ends, self._deliveries = self._deliveries, []
        for end in ends:
            end()

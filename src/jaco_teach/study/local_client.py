"""A TeachClient that calls an in-process :class:`~jaco_teach.study.session.Session` directly.

For the GUI without ROS (a desk demo, GUI integration tests with a real session on the kinematic arm)
and for the ROS-free session tests: the same calls, the same replies, the same state callbacks as the
ROS client, minus the services.
"""
from __future__ import annotations

from typing import Any, Callable, Optional, Sequence

from .interface import Reply, SessionState, TeachClient
from .session import Session


class LocalTeachClient(TeachClient):
    """TeachClient over a Session in this process (calls run in the caller's thread)."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def submit_feedback(self, preference: str, guidance: Sequence[bool] = (False, False),
                        correction: Sequence[bool] = (False, False),
                        save_fallback: Sequence[bool] = (False, False), pair_id: int = -1) -> Reply:
        return self.session.submit_feedback(preference, guidance, correction, save_fallback, pair_id)

    def replay(self, movement: int, pair_id: int = -1) -> Reply:
        return self.session.replay(movement, pair_id)

    def set_exploration(self, level: int) -> Reply:
        return self.session.set_exploration(level)

    def set_speed(self, factor: float) -> Reply:
        return self.session.set_speed(factor)

    def start_demonstration(self) -> Reply:
        return self.session.start_demonstration()

    def stop_demonstration(self) -> Reply:
        return self.session.stop_demonstration()

    def load_fallback(self) -> Reply:
        return self.session.load_fallback()

    def mark_hit(self, movement: int, hit: bool, trial: int = 0) -> Reply:
        return self.session.mark_hit(movement, hit, trial)

    def start_session(self) -> Reply:
        return self.session.start_session()

    def pause_session(self) -> Reply:
        return self.session.pause_session()

    def stop_session(self) -> Reply:
        return self.session.stop_session()

    def emergency_stop(self) -> Reply:
        return self.session.emergency_stop()

    def record_control(self, name: str, value: Any) -> Reply:
        return self.session.record_control(name, value)

    def subscribe(self, callback: Callable[[SessionState], None]) -> Callable[[], None]:
        return self.session.subscribe(callback)

    def state(self) -> Optional[SessionState]:
        return self.session.state()

    def wait_for(self, predicate: Callable[[SessionState], bool], timeout: float) -> SessionState:
        """Block until ``predicate(state)`` holds (wall s ``timeout``), as the ROS client's wait_for."""
        return self.session.wait_for(predicate, timeout)

"""Bringing SessionState updates from the client's thread (a rospy subscriber) into the Qt thread."""
from __future__ import annotations

from typing import Callable, Optional

from PyQt5.QtCore import QObject, pyqtSignal

from jaco_teach.study.interface import SessionState, TeachClient


class StateBridge(QObject):
    """Subscribes to ``client`` and re-emits every state as ``state_changed`` in the GUI thread.

    The client may call back from any thread; emitting a signal of an object that lives in the GUI
    thread from another thread queues the delivery into the event loop (Qt.AutoConnection).
    """

    state_changed = pyqtSignal(object)

    def __init__(self, client: TeachClient, parent: QObject | None = None):
        super().__init__(parent)
        self._client = client
        self._unsubscribe: Optional[Callable[[], None]] = None
        self.latest: Optional[SessionState] = None

    def start(self) -> None:
        """Subscribe (the client usually calls back once at once with its current state)."""
        if self._unsubscribe is None:
            self.state_changed.connect(self._remember)
            self._unsubscribe = self._client.subscribe(self._from_client)

    def stop(self) -> None:
        """Unsubscribe; later states are ignored."""
        if self._unsubscribe is not None:
            unsub, self._unsubscribe = self._unsubscribe, None
            unsub()

    def _remember(self, state: SessionState) -> None:
        self.latest = state

    def _from_client(self, state: SessionState) -> None:  # any thread
        try:
            self.state_changed.emit(state)
        except RuntimeError:
            # The Qt object is gone (window closed) while the subscriber thread still delivers.
            pass

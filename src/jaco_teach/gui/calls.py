"""Running TeachClient calls off the Qt event loop and bringing their replies back to it.

A ROS service call may take a while (the teach node journals to disk before it answers, and a
replay may run as long as the movement), so the widgets never call the client directly: they hand a
callable to a :class:`CallRunner`, which runs it on its own worker thread and emits ``finished``
in the GUI thread. Calls run one after another, in the order they were made, so a speed change
made before "submit" reaches the node before the submit does. An emergency stop must not wait
behind a replay: the experimenter panel gives it a runner of its own.
"""
from __future__ import annotations

import itertools
import traceback
from typing import Any, Callable

from PyQt5.QtCore import QObject, QRunnable, QThreadPool, pyqtSignal, pyqtSlot


class _Relay(QObject):
    # Lives in the GUI thread; a signal emitted from the worker is queued into the event loop.
    done = pyqtSignal(int, str, object, object)  # call id, call name, result, error text or None


class _Job(QRunnable):
    def __init__(self, relay: _Relay, call_id: int, name: str, fn: Callable[[], Any]):
        super().__init__()
        self.setAutoDelete(True)
        self._relay, self._id, self._name, self._fn = relay, call_id, name, fn

    def run(self) -> None:  # worker thread
        try:
            result = self._fn()
            err = None
        except Exception as exc:  # the GUI must show it, never lose it
            result = None
            err = f"{type(exc).__name__}: {exc}"
            traceback.print_exc()
        self._relay.done.emit(self._id, self._name, result, err)


class CallRunner(QObject):
    """Runs client calls on one worker thread, in order; replies arrive as Qt signals.

    ``finished(name, result, error)`` is emitted in the GUI thread for every call: ``result`` is what
    the callable returned (a ``Reply``) and ``error`` is None, or ``result`` is None and ``error``
    says which exception the call raised (a lost connection, a missing service).
    """

    finished = pyqtSignal(str, object, object)
    busy_changed = pyqtSignal(bool)

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
        self._pool = QThreadPool(self)
        self._pool.setMaxThreadCount(1)  # in order: the node sees calls as the participant made them
        self._relay = _Relay(self)
        self._relay.done.connect(self._on_done)
        self._ids = itertools.count(1)
        self._pending: dict[int, Callable[[Any, Any], None] | None] = {}

    @property
    def pending(self) -> int:
        """Number of calls made and not yet answered."""
        return len(self._pending)

    def call(self, name: str, fn: Callable[[], Any],
             then: Callable[[Any, Any], None] | None = None) -> int:
        """Run ``fn()`` on the worker; ``then(result, error)`` runs in the GUI thread afterwards."""
        cid = next(self._ids)
        was_idle = not self._pending
        self._pending[cid] = then
        if was_idle:
            self.busy_changed.emit(True)
        self._pool.start(_Job(self._relay, cid, name, fn))
        return cid

    @pyqtSlot(int, str, object, object)
    def _on_done(self, cid: int, name: str, result: Any, err: Any) -> None:
        then = self._pending.pop(cid, None)
        if then is not None:
            then(result, err)
        self.finished.emit(name, result, err)
        if not self._pending:
            self.busy_changed.emit(False)

    def wait(self, msecs: int = 5000) -> bool:
        """Block until the worker is idle (for shutdown); True if it finished in time."""
        return self._pool.waitForDone(msecs)

"""The driver's loop thread: scheduling one cycle per period on the driver's clock, and queueing calls
from other threads into it, so that everything that talks on the link runs in this one thread.

On the wall clock (a real arm) the loop sleeps to its schedule (optionally as a SCHED_FIFO thread); on
a :class:`~jaco_teach.clock.SimClock` (the lockstep simulation) the loop is the simulation's stepper:
it advances simulated time one period per cycle when there is work (a queued call, or whatever
``busy()`` says, e.g. an execution; a caller waiting on the clock) and stands still otherwise.
"""
from __future__ import annotations

import logging
import os
import queue
import threading
import time
from collections import deque
from typing import Any, Callable, Optional

from ..clock import Clock
from .driver_types import DriverError

__all__ = ["CycleLoop"]

log = logging.getLogger(__name__)


class CycleLoop:
    """Runs ``cycle(start)`` every ``period`` s of ``clock`` in its own thread once started.

    Before each cycle the calls queued by :meth:`call` run, in order. An exception out of a cycle (or
    a queued call's own, which goes back to its caller instead) does not stop the loop:
    ``on_failure(exc)`` is called inside the ``except`` block. ``after()`` runs after every cycle.
    ``busy()``: whether there is work that needs simulated time to pass besides a queued call.
    ``realtime_priority`` > 0 asks for SCHED_FIFO at that priority on the wall clock.

    Timing of the last cycles (s): ``cycle_starts`` (driver time), ``cycle_lateness`` (against the
    schedule), ``cycle_busy`` (time spent); ``cycles`` run, ``overruns`` (cycles more than one period
    late, after which the schedule restarts from the late cycle).
    """

    def __init__(self, clock: Clock, period: float, cycle: Callable[[float], None],
                 busy: Callable[[], bool], on_failure: Callable[[BaseException], None],
                 after: Callable[[], None], realtime_priority: int = 0, name: str = "kinova-driver") -> None:
        self.clock = clock
        self.period = period
        self._cycle = cycle
        self._busy_also = busy
        self._on_failure = on_failure
        self._after = after
        self.realtime_priority = realtime_priority
        self.name = name
        self._requests: queue.Queue = queue.Queue()
        self._stop_evt = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self.cycles = 0
        self.overruns = 0
        self.cycle_starts: deque = deque(maxlen=100000)
        self.cycle_lateness: deque = deque(maxlen=100000)
        self.cycle_busy: deque = deque(maxlen=100000)

    @property
    def running(self) -> bool:
        """Whether the loop thread has been started (and not stopped)."""
        return self._thread is not None

    def start(self) -> None:
        """Start the loop thread (nothing if it runs)."""
        if self._thread is not None:
            return
        self._stop_evt.clear()
        self._thread = threading.Thread(target=self._loop, name=self.name, daemon=True)
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        """Stop the loop thread after its current cycle (waits at most ``timeout`` s for it)."""
        if self._thread is None:
            return
        self._stop_evt.set()
        self.clock.notify()
        self._thread.join(timeout=timeout)
        self._thread = None

    def call(self, fn: Callable[[], Any], timeout: float = 5.0) -> Any:
        """Run ``fn`` in the loop thread before its next cycle and return its result (or raise its
        error); directly when the loop does not run or this is the loop thread. DriverError when the
        loop did not run it within ``timeout`` s of the driver's clock."""
        if self._thread is None or threading.current_thread() is self._thread:
            return fn()
        box: dict = {}
        evt = threading.Event()
        self._requests.put((fn, box, evt))
        self.clock.notify()
        if not self.clock.wait(evt, timeout):
            raise DriverError(f"the control loop did not run the request within {timeout} s")
        if "error" in box:
            raise box["error"]
        return box.get("value")

    def busy(self) -> bool:
        """Work that needs simulated time to pass: a queued call, or ``busy()``."""
        return not self._requests.empty() or self._busy_also()

    def _set_priority(self) -> bool:
        prio = self.realtime_priority
        if prio <= 0:
            return False
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(prio))  # this thread only (Linux)
            return True
        except (OSError, AttributeError) as exc:
            log.warning("control loop stays at normal priority: SCHED_FIFO %d refused (%s)", prio, exc)
            return False

    def _loop(self) -> None:
        clock = self.clock
        if clock.simulated:
            clock.attach_stepper()
            try:
                self._run_loop(False)
            finally:
                clock.detach_stepper()
        else:
            self._run_loop(self._set_priority())

    def _run_loop(self, realtime: bool) -> None:
        period = self.period
        clock = self.clock
        next_t = clock()
        while not self._stop_evt.is_set():
            if clock.simulated:
                clock.sleep_until(next_t, busy=self.busy, stop=self._stop_evt.is_set)
                if self._stop_evt.is_set():
                    break
            else:
                delay = next_t - clock()
                if delay > 0:
                    time.sleep(delay)
                elif realtime:
                    time.sleep(0.0001)  # a real-time thread that falls behind must still yield the core
            start = clock()
            late = start - next_t
            if late > period:
                self.overruns += 1
                next_t = start
            next_t += period
            self.cycle_starts.append(start)
            self.cycle_lateness.append(late)
            try:
                self._serve_requests()
                self._cycle(start)
            except Exception as exc:  # the loop must survive anything and keep the arm held
                self._on_failure(exc)
            self.cycles += 1
            self._after()
            self.cycle_busy.append(self.clock() - start)

    def _serve_requests(self) -> None:
        while True:
            try:
                fn, box, evt = self._requests.get_nowait()
            except queue.Empty:
                return
            try:
                box["value"] = fn()
            except Exception as exc:
                box["error"] = exc
            evt.set()

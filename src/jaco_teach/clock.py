"""Clocks: the wall clock for a real arm, and one simulated clock that a whole simulation shares.

Everything that waits in the driver, the fake arm and the session waits on a :class:`Clock`, never on
``time`` directly, so the same code runs on a real arm in wall-clock time and in a lockstep simulation
that runs as fast as the CPU allows and gives the same result at any host load.

:class:`SimClock` is advanced by one *stepper* (the driver's control loop). Time moves only when
something needs it to: the stepper is busy (an execution runs, a request is queued), or some thread
waits on the clock (:meth:`Clock.sleep`, :meth:`Clock.wait`). With nobody waiting it stands still, so
the time a participant, a test or a busy host takes to think is not simulated time, and the plant, the
actuators' rules and their noise see the same sequence of cycles in every run. With ``real_time`` the
stepper also paces itself against the wall clock (a person takes part, or a GUI watches).

Units: seconds. ``now()`` of a SimClock starts at ``start`` (for ROS ``/clock``, an epoch in unix
seconds; tests use 0).
"""
from __future__ import annotations

import threading
import time
from abc import ABC, abstractmethod
from typing import Callable, List, Optional

__all__ = ["Clock", "WallClock", "SimClock", "ClockTimeout"]


class ClockTimeout(RuntimeError):
    """A wait on a simulated clock that nothing advanced for the wall-clock guard time (a dead stepper)."""


class Clock(ABC):
    """Monotonic seconds, and ways to wait on them (thread-safe)."""

    @abstractmethod
    def now(self) -> float:
        """Current time, s."""

    def __call__(self) -> float:  # a clock is also a plain ``() -> float`` time source
        return self.now()

    @abstractmethod
    def sleep(self, seconds: float) -> None:
        """Block the calling thread for ``seconds`` s of this clock."""

    @abstractmethod
    def wait(self, event: threading.Event, timeout: float) -> bool:
        """Block until ``event`` is set (True) or ``timeout`` s of this clock passed (False)."""

    def sleep_until(self, t: float, busy: Callable[[], bool] = lambda: False,
                    stop: Callable[[], bool] = lambda: False) -> None:
        """The stepper's wait for its next cycle at time ``t`` s. ``busy()``: the stepper has work that
        needs time to pass; ``stop()``: give up waiting (shutdown)."""
        self.sleep(max(0.0, t - self.now()))

    def notify(self) -> None:
        """Something changed that the stepper should look at (a request was queued); no-op on the wall."""

    def run_until(self, pred: Callable[[], object], timeout: float, step: float = 0.01) -> bool:
        """Let time pass in steps of ``step`` s until ``pred()`` is truthy (True) or ``timeout`` s of this
        clock went by (the last ``bool(pred())``). On a SimClock the verdict does not depend on the host."""
        end = self.now() + timeout
        while self.now() < end:
            if pred():
                return True
            self.sleep(step)
        return bool(pred())

    @property
    def simulated(self) -> bool:
        """True for a simulated clock."""
        return False


class WallClock(Clock):
    """``time.monotonic`` (``unix``: ``time.time``, for stamps a person reads) and real sleeps."""

    def __init__(self, unix: bool = False) -> None:
        self._now = time.time if unix else time.monotonic

    def now(self) -> float:
        return self._now()

    def sleep(self, seconds: float) -> None:
        if seconds > 0:
            time.sleep(seconds)

    def wait(self, event: threading.Event, timeout: float) -> bool:
        return event.wait(max(0.0, timeout))


class _Waiter:
    __slots__ = ("deadline", "event")

    def __init__(self, deadline: float, event: Optional[threading.Event]) -> None:
        self.deadline = deadline
        self.event = event

    def pending(self, now: float) -> bool:
        return now < self.deadline and (self.event is None or not self.event.is_set())


class SimClock(Clock):
    """Simulated seconds, advanced by one stepper thread in lockstep with the simulation.

    ``start``: the first reading, s. ``real_time``: the stepper paces itself so that simulated time runs
    no faster than the wall clock (``speed`` x wall time). ``guard``: wall seconds a waiter waits for a
    clock that does not move before :class:`ClockTimeout` (a dead stepper must not hang its callers).

    Hooks given to :meth:`on_advance` are called with the new time by the thread that advances it, before
    any waiter is woken: the fake arm integrates its plant there, so the physics is always at ``now()``.

    Waiters are woken only between the stepper's cycles (when it next waits), never while a cycle runs:
    a thread that sleeps one period and then reads the driver's state always sees the cycle complete,
    so what it does next does not depend on which thread the host ran first.
    """

    HANDOVER_WAIT = 5.0
    """Wall s the stepper waits at most for woken waiters to leave before it runs its next cycle (they
    leave at once; the bound only keeps a wedged thread from stopping the simulation)."""

    def __init__(self, start: float = 0.0, *, real_time: bool = False, speed: float = 1.0,
                 guard: float = 120.0) -> None:
        if not speed > 0:
            raise ValueError(f"speed must be positive, got {speed!r}")
        self._t = float(start)
        self._done = self._t  # time up to which the stepper's cycles are complete (what waiters see)
        self._cycling = False  # the stepper is running a cycle: no waiter goes on until it is done
        self.real_time = bool(real_time)
        self.speed = float(speed)
        self.guard = float(guard)
        self._cond = threading.Condition(threading.Lock())
        self._waiters: List[_Waiter] = []
        self._hooks: List[Callable[[float], None]] = []
        self._stepper: Optional[threading.Thread] = None
        self._pace_wall: Optional[float] = None
        self._pace_sim = 0.0

    # -- reading and hooks ----------------------------------------------------------------------
    @property
    def simulated(self) -> bool:
        return True

    def now(self) -> float:
        return self._t

    def on_advance(self, fn: Callable[[float], None]) -> None:
        """Call ``fn(t)`` every time the clock moves to ``t`` (in the advancing thread)."""
        self._hooks.append(fn)

    # -- the stepper ----------------------------------------------------------------------------
    def attach_stepper(self) -> None:
        """The calling thread now advances the clock (the driver's loop); others wait on it."""
        with self._cond:
            self._stepper = threading.current_thread()
            self._pace_wall = None

    def detach_stepper(self) -> None:
        """The stepper stops; sleeps from any thread advance the clock themselves again."""
        with self._cond:
            if self._stepper is threading.current_thread():
                self._stepper = None
            self._done = self._t
            self._cycling = False
            self._cond.notify_all()

    def _self_driven(self) -> bool:
        st = self._stepper
        return st is None or st is threading.current_thread() or not st.is_alive()

    def advance_to(self, t: float) -> None:
        """Move the clock on to ``t`` (never back); run the hooks, then wake waiters that are due.
        Only the stepper (or, without one, the thread that sleeps) calls this."""
        if t <= self._t:
            return
        for fn in self._hooks:
            fn(t)
        with self._cond:
            self._t = t
            if threading.current_thread() is not self._stepper:
                self._done = t  # no cycle runs on this advance: it is complete at once
                self._cond.notify_all()
            else:
                self._cycling = True

    def advance(self, seconds: float) -> None:
        """``advance_to(now() + seconds)``."""
        self.advance_to(self._t + max(0.0, seconds))

    def demand(self) -> bool:
        """True while some thread waits for simulated time to pass."""
        with self._cond:
            now = self._done
            return any(w.pending(now) for w in self._waiters)

    def notify(self) -> None:
        with self._cond:
            self._cond.notify_all()

    def sleep_until(self, t: float, busy: Callable[[], bool] = lambda: False,
                    stop: Callable[[], bool] = lambda: False) -> None:
        """The stepper's wait for its next cycle: stand still (blocking on the wall clock) until there
        is work (``busy()``), a waiter, or ``stop()``; then pace (``real_time``) and advance to ``t``."""
        with self._cond:
            self._done = self._t      # the last cycle is complete: waiters due by now may go on
            self._cycling = False
            self._cond.notify_all()
            # ... and do go on before the next cycle starts: without this hand-over a stepper with
            # nothing to block on takes the lock straight back, marks the next cycle begun, and a woken
            # waiter finds the clock cycling again every time it looks (it slept through a whole move)
            handover = time.monotonic() + self.HANDOVER_WAIT
            while (any(not w.pending(self._t) for w in self._waiters) and not stop()
                   and time.monotonic() < handover):
                self._cond.wait(0.005)
            while not (self.real_time or busy() or stop() or any(w.pending(self._t) for w in self._waiters)):
                self._cond.wait(0.05)
                self._pace_wall = None  # standing still is not lateness: pacing restarts from here
        if stop():
            return
        if self.real_time:
            self._pace(t)
        self.advance_to(t)

    def _pace(self, t: float) -> None:
        wall = time.monotonic()
        if self._pace_wall is None:
            self._pace_wall, self._pace_sim = wall, self._t
        target = self._pace_wall + (t - self._pace_sim) / self.speed
        if target > wall:
            time.sleep(target - wall)
        elif wall - target > 0.5:
            # far behind the wall clock (a busy host): do not rush to catch up; pace from here
            self._pace_wall, self._pace_sim = wall, self._t

    # -- waiting ----------------------------------------------------------------------------------
    def sleep(self, seconds: float) -> float:
        """Block for ``seconds`` of simulated time; returns the simulated time (s) at which the sleep
        ended: the end of the stepper's cycle in which its deadline fell (later only if the clock stood
        still). The stepper (or any thread while there is no stepper) advances the clock itself: inside
        the loop that is a late cycle, as a stalled host would make one."""
        seconds = max(0.0, float(seconds))
        if self._self_driven():
            self.advance(seconds)
            return self._t
        return self._block(_Waiter(self._t + seconds, None))

    def wait(self, event: threading.Event, timeout: float) -> bool:
        """Block until ``event`` is set or ``timeout`` s of simulated time passed."""
        if self._self_driven():
            if event.is_set():
                return True
            # nobody else moves the clock: an event not set by now is not set by waiting
            self.advance(max(0.0, timeout))
            return event.is_set()
        self._block(_Waiter(self._t + max(0.0, float(timeout)), event))
        return event.is_set()

    def _block(self, w: _Waiter) -> float:
        with self._cond:
            self._waiters.append(w)
            self._cond.notify_all()  # the stepper may be standing still
            try:
                last_t, last_wall = self._done, time.monotonic()
                # an event set inside a cycle is seen once the cycle is complete, like a deadline
                while w.pending(self._done) or self._cycling:
                    if self._self_driven():
                        break  # the stepper went away: finish below on our own
                    self._cond.wait(0.05)
                    if self._done != last_t:
                        last_t, last_wall = self._done, time.monotonic()
                    elif time.monotonic() - last_wall > self.guard:
                        raise ClockTimeout(f"simulated time stood still at {self._t:.3f} s for {self.guard:.0f} s "
                                           "of wall time: the simulation's stepper is not running")
            finally:
                self._waiters.remove(w)
                self._cond.notify_all()  # the stepper may be waiting for this waiter to leave
                released = self._done
        if w.pending(self._done) and self._self_driven():
            self.advance_to(w.deadline)
            released = self._t
        return released

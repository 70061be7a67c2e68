"""The simulated clock over ROS: ``/clock`` from a process that owns a SimClock, and a Clock for processes
that do not (they ask the owner to let time pass through ``<driver>/sim/advance``).

Gazebo's arrangement: every node of a simulation runs with ``use_sim_time``, so rospy's time, timers and
bag stamps follow ``/clock``. The owner publishes at most every ``min_wall_interval`` s of wall time (the
simulation may run many times faster than real time; subscribers need not see every cycle), and always
its latest time. It also keeps a high-water mark on the parameter server so a restarted owner never
sends ``/clock`` backwards.
"""
from __future__ import annotations

import threading
import time
from typing import Optional

import rospy

from jaco_teach.clock import Clock, SimClock

HIGH_WATER_PARAM = "/jaco_teach/sim_time"


def sim_clock_start() -> float:
    """Start time (unix s) for a new SimClock owner: now, or just past the last one's time if that is later."""
    try:
        last = float(rospy.get_param(HIGH_WATER_PARAM, 0.0))
    except (TypeError, ValueError, KeyError):
        last = 0.0
    return max(time.time(), last + 1.0)


class ClockPublisher:
    """Publishes ``clock.now()`` on ``/clock`` from its own thread (wall-clock paced)."""

    def __init__(self, clock: SimClock, min_wall_interval: float = 0.005, high_water_every: float = 1.0) -> None:
        from rosgraph_msgs.msg import Clock as ClockMsg
        self.clock = clock
        self._msg_type = ClockMsg
        self._pub = rospy.Publisher("/clock", ClockMsg, queue_size=10)
        self._interval = min_wall_interval
        self._high_water_every = high_water_every
        self._stop = threading.Event()
        self._last: Optional[float] = None
        self._publish(force=True)
        self._thread = threading.Thread(target=self._run, name="clock-publisher", daemon=True)
        self._thread.start()

    def _publish(self, force: bool = False) -> None:
        t = self.clock.now()
        if force or t != self._last:
            self._last = t
            self._pub.publish(self._msg_type(clock=rospy.Time.from_sec(t)))

    def _run(self) -> None:
        next_mark = time.monotonic()
        while not self._stop.wait(self._interval):
            try:
                self._publish()
                if time.monotonic() >= next_mark:
                    next_mark = time.monotonic() + self._high_water_every
                    rospy.set_param(HIGH_WATER_PARAM, float(self.clock.now()))
            except Exception as exc:  # a node shutting down; the clock itself is unaffected
                if rospy.is_shutdown():
                    return
                rospy.logwarn_throttle(10.0, f"/clock: {exc}")

    def close(self) -> None:
        self._stop.set()


def stamp(clock: Clock) -> "rospy.Time":
    """A message stamp from ``clock``: its own time when simulated (exact), else rospy's."""
    return rospy.Time.from_sec(clock.now()) if clock.simulated else rospy.Time.now()


class RemoteSimClock(Clock):
    """The simulated clock of another process (the driver node with ``link: fake``).

    ``now()``: rospy's time (``/clock``). Waiting lets time pass through the owner's ``sim/advance``
    service, so a wait in this process moves the simulation on exactly as far as it waits."""

    def __init__(self, advance_service: str, timeout: float = 10.0, step: float = 0.05) -> None:
        from jaco_teach.srv import DriverSimAdvance
        rospy.wait_for_service(advance_service, timeout=timeout)
        self._advance = rospy.ServiceProxy(advance_service, DriverSimAdvance, persistent=False)
        self._step = step

    @property
    def simulated(self) -> bool:
        return True

    def now(self) -> float:
        return rospy.get_time()

    def _pass(self, d: float) -> None:
        try:
            self._advance(duration=d)
        except (rospy.ServiceException, rospy.ROSException):
            # the owner is gone (killed, restarting): no simulated time passes without it, so wait on
            # the wall clock for it to come back
            time.sleep(min(d, 0.5))

    def sleep(self, seconds: float) -> None:
        left = float(seconds)
        while left > 1e-9:
            d = min(left, 60.0)
            self._pass(d)
            left -= d

    def wait(self, event: threading.Event, timeout: float) -> bool:
        left = float(timeout)
        while not event.is_set() and left > 1e-9:
            d = min(self._step, left)
            self._pass(d)
            left -= d
        return event.is_set()

"""ROS wiring of the two-machine lab (docs/lab_network.md): the GUI heartbeat, its watch in the teach
node, and the wall-time service scripts/lab_check measures clock offsets with.

All timing here is wall time (``time.monotonic`` for ages and periods, ``time.time`` for stamps),
never rospy time: with ``use_sim_time`` rospy's clock is the simulation's, while a network outage and
a GUI's heartbeat happen in wall seconds. The logic is in the ROS-free ``study.gui_watch``.
"""
from __future__ import annotations

import threading
import time
import uuid
from typing import Any, Callable, Optional

import rospy

from jaco_teach.study.gui_watch import GuiWatch, HeartbeatSettings, load_heartbeat_settings

HEARTBEAT_TOPIC = "gui_heartbeat"
WALL_TIME_SERVICE = "wall_time"
PERSON_COMMANDS = ("start_session", "pause_session", "stop_session", "emergency_stop")
"""Teach services that mean a person took over: the watch then never undoes its pause by itself."""


class _Every:
    """Calls ``fn`` every ``period`` wall seconds on a daemon thread until :meth:`stop`."""

    def __init__(self, period: float, fn: Callable[[], None], name: str) -> None:
        self._stop = threading.Event()
        self._period, self._fn = period, fn
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.wait(self._period) and not rospy.is_shutdown():
            try:
                self._fn()
            except Exception as exc:      # a failed beat or poll must not end the loop
                rospy.logwarn(f"{self._thread.name}: {type(exc).__name__}: {exc}")

    def stop(self) -> None:
        self._stop.set()


def start_heartbeat(ns: str, role: str, settings: Optional[HeartbeatSettings] = None) -> _Every:
    """GUI side: publish ``<ns>/gui_heartbeat`` at ``settings.rate`` Hz; returns the loop (``stop()``)."""
    from jaco_teach.msg import GuiHeartbeat
    s = settings or load_heartbeat_settings()
    pub = rospy.Publisher(f"{ns.rstrip('/')}/{HEARTBEAT_TOPIC}", GuiHeartbeat, queue_size=2)
    instance = f"{role}-{uuid.uuid4().hex[:8]}"
    seq = [0]

    def beat() -> None:
        seq[0] += 1
        pub.publish(GuiHeartbeat(role=role, instance=instance, seq=seq[0], wall_time=time.time()))
    rospy.loginfo(f"{role}: heartbeat {instance} at {s.rate:g} Hz on {pub.resolved_name}")
    return _Every(1.0 / s.rate, beat, f"{role}-heartbeat")


def serve_wall_time(name: str = f"~{WALL_TIME_SERVICE}", clock: Callable[[], float] = time.time) -> rospy.Service:
    """Serve ``name`` (jaco_teach/WallTime): this machine's ``clock()`` [unix s] at receipt and reply."""
    from jaco_teach.srv import WallTime, WallTimeResponse

    def handle(_req: Any) -> Any:
        t1 = clock()
        return WallTimeResponse(receive_time=t1, send_time=clock())
    return rospy.Service(name, WallTime, handle)


class TeachLink:
    """Teach-node side: the watch on the GUI heartbeat (pausing and resuming ``session``) and the
    wall-time service. ``person_acted()`` is called by the node before a person's command."""

    def __init__(self, session: Any, settings: Optional[HeartbeatSettings] = None) -> None:
        from jaco_teach.msg import GuiHeartbeat
        self.settings = s = settings or load_heartbeat_settings()
        self.watch = GuiWatch(s, time.monotonic, lambda: session.state().phase,
                              lambda why: session.pause_session(why), session.start_session)
        self._sub = rospy.Subscriber(f"~{HEARTBEAT_TOPIC}", GuiHeartbeat,
                                     lambda m: self.watch.beat(m.role, m.instance), queue_size=20)
        self._time_srv = serve_wall_time()
        self._poll = _Every(s.poll_period, self.watch.poll, "gui-watch")

    def person_acted(self, command: str) -> None:
        if command in PERSON_COMMANDS:
            self.watch.person_acted()

    def close(self) -> None:
        self._poll.stop()
        self._sub.unregister()
        self._time_srv.shutdown()


"""Safe degradation when a GUI's machine disappears: watching the GUI heartbeat.

ROS-free. Each GUI window publishes a heartbeat (``heartbeat.rate`` Hz, config/lab_network.yaml). The
teach node feeds every heartbeat to :meth:`GuiWatch.beat` and calls :meth:`GuiWatch.poll`
periodically; both take the time from an injected clock (the node: ``time.monotonic``, wall seconds,
since a network outage happens in wall time even when the session runs on a simulated clock).

- Before the first heartbeat of a watched role nothing is watched (a session driven without a GUI,
  such as the demo's simulated participant, is never paused by the watch).
- A watched role silent for longer than ``heartbeat.timeout`` s: the session is paused through its own
  pause (journaled; a running movement is cancelled, the arm stops where it is and holds, and the pair
  is shown again on resume). Nothing accepted is lost: every accepted call is on disk before its reply.
- A heartbeat of that role again (the same window, or a new one with another instance id): when
  ``resume_on_return`` and the watch's pause is still the session's last word (no person paused,
  stopped or resumed it meanwhile, see :meth:`GuiWatch.person_acted`), the session is resumed.
"""
from __future__ import annotations

import logging
import threading
from typing import Callable, Dict, Optional, Tuple

from .interface import Phase, Reply
from .lab_settings import HeartbeatSettings, load_lab_settings

log = logging.getLogger(__name__)

ACTIVE = (Phase.PROPOSING, Phase.EXECUTING_1, Phase.EXECUTING_2, Phase.AWAITING_FEEDBACK, Phase.UPDATING)
"""Phases the watch pauses. Idle, paused and finished sessions are left alone, and so is a kinesthetic
demonstration: a person holds the arm then, and only the experimenter ends it."""


def load_heartbeat_settings(path: Optional[str] = None) -> HeartbeatSettings:
    """The ``heartbeat`` section of config/lab_network.yaml (or ``path``), validated."""
    return load_lab_settings(path).heartbeat


class GuiWatch:
    """Pauses the session when a watched GUI goes silent and resumes it when one comes back.

    ``clock()``: seconds (monotonic); ``phase()``: the session's phase now; ``pause(reason)`` and
    ``resume()``: the session's own commands, returning a Reply. What it sees and does goes to the
    ``jaco_teach.study.gui_watch`` logger."""

    def __init__(self, settings: HeartbeatSettings, clock: Callable[[], float], phase: Callable[[], Phase],
                 pause: Callable[[str], Reply], resume: Callable[[], Reply]) -> None:
        self.settings = settings
        self._clock, self._phase, self._pause, self._resume = clock, phase, pause, resume
        self._last: Dict[str, Tuple[float, str]] = {}     # role -> (time of its last beat, instance)
        self._seen: Dict[str, set] = {}                     # role -> instances heard so far
        self._lost: Dict[str, bool] = {}
        self._paused_by_watch = False
        self._lock = threading.Lock()
        self.pauses = 0           # pauses the watch made (diagnostics, tests)
        self.resumes = 0

    def beat(self, role: str, instance: str) -> None:
        """A heartbeat of a GUI window of ``role`` (its process' ``instance`` id) arrived now."""
        if role not in self.settings.watch_roles:
            return
        with self._lock:
            now = self._clock()
            first = role not in self._last
            self._last[role] = (now, instance)
            new = instance not in self._seen.setdefault(role, set())
            self._seen[role].add(instance)
            back = self._lost.pop(role, False)
        if first:
            log.info(f"{role} window {instance} is up; the session pauses if no {role} "
                     f"window is heard for {self.settings.timeout:g} s")
        elif new:
            log.info(f"a new {role} window ({instance})")
        if back:
            log.warning(f"the {role} window is back ({instance})")
            self._maybe_resume()

    def person_acted(self) -> None:
        """Someone paused, stopped, resumed or e-stopped the session by hand: the watch's pause, if any,
        is no longer its to undo."""
        with self._lock:
            self._paused_by_watch = False

    def silent_for(self, role: str) -> Optional[float]:
        """Seconds since ``role``'s last heartbeat (None before the first)."""
        with self._lock:
            last = self._last.get(role)
            return None if last is None else self._clock() - last[0]

    def poll(self) -> None:
        """Look at the heartbeat ages now; pause the session when a watched window went silent."""
        newly_lost = []
        with self._lock:
            now = self._clock()
            for role, (t, inst) in self._last.items():
                if not self._lost.get(role) and now - t > self.settings.timeout:
                    self._lost[role] = True
                    newly_lost.append((role, now - t, inst))
        for role, age, inst in newly_lost:
            reason = (f"the {role} window ({inst}) has not been heard for {age:.1f} s (network or GUI machine "
                      f"down); session paused, it goes on when a {role} window is back")
            log.warning(reason)
            if self._phase() in ACTIVE:
                reply = self._pause(reason)
                if reply.ok:
                    with self._lock:
                        self._paused_by_watch = True
                    self.pauses += 1
                else:
                    log.warning(f"pause refused: {reply.message}")

    def _maybe_resume(self) -> None:
        with self._lock:
            if any(self._lost.values()) or not self._paused_by_watch or not self.settings.resume_on_return:
                return
            self._paused_by_watch = False
        if self._phase() != Phase.PAUSED:
            return
        reply = self._resume()
        if reply.ok:
            self.resumes += 1
        else:
            log.warning(f"resume refused ({reply.message}); the experimenter resumes by hand")

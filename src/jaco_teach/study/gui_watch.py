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

import threading
from dataclasses import dataclass
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Tuple

from jaco_teach.config import ConfigError, load_config, reject_unknown, require_number

from .interface import Phase, Reply

ROLES = ("participant", "experimenter")
ACTIVE = (Phase.PROPOSING, Phase.EXECUTING_1, Phase.EXECUTING_2, Phase.AWAITING_FEEDBACK, Phase.UPDATING)
"""Phases the watch pauses. Idle, paused and finished sessions are left alone, and so is a kinesthetic
demonstration: a person holds the arm then, and only the experimenter ends it."""


@dataclass(frozen=True)
class HeartbeatSettings:
    """The ``heartbeat`` section of config/lab_network.yaml (units in the file)."""

    rate: float = 5.0                 # [Hz]
    timeout: float = 2.0              # [s]
    poll_period: float = 0.1          # [s]
    watch_roles: Tuple[str, ...] = ("participant",)
    resume_on_return: bool = True


def heartbeat_settings_from_dict(d: Mapping[str, Any], where: str = "config/lab_network.yaml") -> HeartbeatSettings:
    """Validate the file's mapping (other sections are read by their own readers)."""
    h = d.get("heartbeat", {}) or {}
    w = f"{where}: heartbeat"
    if not isinstance(h, dict):
        raise ConfigError(f"{w} must be a mapping")
    reject_unknown(h, ("rate", "timeout", "poll_period", "watch_roles", "resume_on_return"), where=w)
    rate = require_number(h, "rate", where=w, lo=0.5, hi=100.0, default=5.0)
    timeout = require_number(h, "timeout", where=w, lo=0.1, hi=600.0, default=2.0)
    if timeout * rate < 2.0:
        raise ConfigError(f"{w}: 'timeout' = {timeout} s is less than two heartbeats at {rate} Hz; one late "
                          f"heartbeat would pause the session (make it at least {2.0 / rate:.2f} s)")
    poll = require_number(h, "poll_period", where=w, lo=0.01, hi=timeout, default=min(0.1, timeout))
    roles = h.get("watch_roles", ["participant"])
    if not isinstance(roles, (list, tuple)) or not all(r in ROLES for r in roles):
        raise ConfigError(f"{w}: 'watch_roles' must be a list of {list(ROLES)}, got {roles!r}")
    resume = h.get("resume_on_return", True)
    if not isinstance(resume, bool):
        raise ConfigError(f"{w}: 'resume_on_return' must be true or false, got {resume!r}")
    return HeartbeatSettings(rate=rate, timeout=timeout, poll_period=poll, watch_roles=tuple(roles),
                             resume_on_return=resume)


def load_heartbeat_settings(path: Optional[str] = None) -> HeartbeatSettings:
    """config/lab_network.yaml (or ``path``), the heartbeat section, validated."""
    return heartbeat_settings_from_dict(load_config("lab_network", path), where=path or "config/lab_network.yaml")


class GuiWatch:
    """Pauses the session when a watched GUI goes silent and resumes it when one comes back.

    ``clock()``: seconds (monotonic); ``phase()``: the session's phase now; ``pause(reason)`` and
    ``resume()``: the session's own commands, returning a Reply; ``log(level, text)``."""

    def __init__(self, settings: HeartbeatSettings, clock: Callable[[], float], phase: Callable[[], Phase],
                 pause: Callable[[str], Reply], resume: Callable[[], Reply],
                 log: Callable[[str, str], None] = lambda level, text: None) -> None:
        self.settings = settings
        self._clock, self._phase, self._pause, self._resume, self._log = clock, phase, pause, resume, log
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
            self._log("info", f"gui watch: {role} window {instance} is up; the session pauses if no {role} "
                              f"window is heard for {self.settings.timeout:g} s")
        elif new:
            self._log("info", f"gui watch: a new {role} window ({instance})")
        if back:
            self._log("warn", f"gui watch: the {role} window is back ({instance})")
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
            self._log("warn", f"gui watch: {reason}")
            if self._phase() in ACTIVE:
                reply = self._pause(reason)
                if reply.ok:
                    with self._lock:
                        self._paused_by_watch = True
                    self.pauses += 1
                else:
                    self._log("warn", f"gui watch: pause refused: {reply.message}")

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
            self._log("warn", f"gui watch: resume refused ({reply.message}); the experimenter resumes by hand")

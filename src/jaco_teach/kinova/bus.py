"""The driver's bus traffic: request/reply transactions with the six actuators over a link, and the
joint readings the replies carry.

Used only from the driver's loop thread (or before the loop starts), so no two threads talk on the
link. A transaction first uses everything that arrived since the last one (late replies: their states
are newer than what is held), then sends, collects one reply per actuator (resending to the silent
ones), and finally reads whatever else has already arrived; a joint's newest reply wins. So nothing is
left in the receive queue to be taken for current later, and each reading is the newest the link has.

Units: rad, rad/s, N m, s (the wire carries degrees; converted here); joint arrays have shape (6,).
"""
from __future__ import annotations

import logging
import threading
from typing import Callable, Iterable, Optional

import numpy as np

from ..clock import Clock
from . import protocol as p
from .driver_types import ADDR, STATE_CMDS
from .link import Link

__all__ = ["Readings", "Bus"]

from jaco_teach.config.units import D2R
_IGNORED_CMDS = (p.Command.SEND_ALL_VALUES_2, p.Command.SEND_ALL_VALUES_3, p.Command.SEND_POSITION_CURRENT)

log = logging.getLogger(__name__)


class Readings:
    """The newest plausible state of each joint: ``q`` rad, ``qd`` rad/s, ``tau`` N m (6,), ``sample_t``
    (driver s) of the newest; ``birth`` (6,) driver s at which each joint's reading reached the host.
    ``lock`` guards ``q``, ``qd``, ``tau`` and ``sample_t`` for readers in other threads."""

    def __init__(self, lock: threading.RLock) -> None:
        self.lock = lock
        self.q = np.zeros(6)
        self.qd = np.zeros(6)
        self.tau = np.zeros(6)
        self.sample_t = 0.0
        self.birth = np.zeros(6)
        self.last_good_t = np.zeros(6)
        self.rejects = np.zeros(6, int)    # readings of each joint refused in a row


class Bus:
    """Transactions with the actuators over ``link``, on ``clock``.

    ``model``: limits for the plausibility of a reading (``max_velocity`` rad/s, ``max_effort`` N m).
    ``readings``: where state replies go. ``trusted()``: whether the held readings are current (the
    link is healthy), so that a reading jumping farther than the arm can move is refused.
    ``on_error(joint, kind)``: an actuator reported an error. ``on_torque_lost(joint)``: an actuator
    says it is not in torque mode (answer to a torque validation request).
    Counters: ``rejected`` replies (corrupt or implausible), ``stale_replies`` (state replies that came
    in after their cycle: drained, not lost).
    """

    def __init__(self, link: Link, clock: Clock, model, readings: Readings, trusted: Callable[[], bool],
                 on_error: Callable[[int, p.ErrorKind], None], on_torque_lost: Callable[[int], None]) -> None:
        self.link = link
        self.clock = clock
        self.model = model
        self.readings = readings
        self._trusted = trusted
        self._on_error = on_error
        self._on_torque_lost = on_torque_lost
        self.rejected = 0
        self.stale_replies = 0

    def send(self, m: p.Message) -> None:
        """Send one message without waiting for anything."""
        self.link.send(m)

    def transact(self, msgs: dict, expect: Iterable, timeout: float, retries: int = 1, extra=()) -> dict:
        """Send ``msgs`` {joint: Message}, collect a reply whose command is in ``expect`` from each joint
        (at most ``timeout`` s per attempt, ``retries`` resends to the silent ones; ``extra`` messages
        go out once with the first attempt); state replies and error reports are used on the way.
        Returns {joint: reply}; a joint missing there did not answer."""
        expect = tuple(int(c) for c in expect)
        self.stale_replies += self._drain(None, msgs, expect)
        got: dict = {}
        pending = dict(msgs)
        for attempt in range(retries + 1):
            for j, m in pending.items():
                self.link.send(m)
            if attempt == 0:
                for m in extra:
                    self.link.send(m)
            deadline = self.clock() + timeout
            while len(got) < len(msgs):
                remaining = deadline - self.clock()
                if remaining <= 0:
                    break
                m = self.link.recv(remaining)
                if m is None:
                    break
                j = self._dispatch(m)
                if j is not None and m.command in expect and j in msgs and j not in got:
                    got[j] = m
            pending = {j: m for j, m in msgs.items() if j not in got}
            if not pending:
                break
        self._drain(got, msgs, expect)
        return got

    def _drain(self, got: Optional[dict], msgs: dict, expect: tuple) -> int:
        """Use every message already received (no waiting); with ``got``, a joint's newer reply replaces
        the one collected. Returns the number of state replies read."""
        n = 0
        while True:
            m = self.link.recv(0.0)
            if m is None:
                return n
            j = self._dispatch(m)
            if m.command in STATE_CMDS:
                n += 1
            if got is not None and j is not None and m.command in expect and j in msgs:
                got[j] = m

    def _dispatch(self, m: p.Message) -> Optional[int]:
        """Use one incoming message; returns its joint index when it is a good reply from a joint."""
        j = m.source - ADDR[0]
        if not 0 <= j < 6:
            return None
        C = p.Command
        try:
            if m.command in STATE_CMDS:
                return j if self._take_state(j, p.decode_state(m)) else None
            if m.command in _IGNORED_CMDS:
                return None
            if m.command == C.REPORT_ERROR:
                kind = p.decode_error_report(m)
                if kind != p.ErrorKind.NONE:
                    self._on_error(j, kind)
                return j
            if m.command == C.SEND_TORQUE_VALIDATION:
                if not p.decode_torque_validation(m):
                    self._on_torque_lost(j)
                return j
            if m.command == C.SWITCH_CONTROL_MODE_REPLY:
                p.decode_switch_mode_reply(m)
                return j
            if m.command in (C.ACK, C.NACK):
                p.decode_ack(m)
                return j
        except p.ProtocolError as exc:
            self.rejected += 1
            log.debug("rejected reply: %s", exc)
        return None

    def _take_state(self, j: int, s: p.ActuatorState) -> bool:
        r = self.readings
        now = self.clock()
        q = s.position * D2R
        qd = s.speed * D2R
        if abs(qd) > 5 * self.model.max_velocity[j] or abs(s.torque) > 5 * self.model.max_effort[j]:
            self.rejected += 1
            return False
        if self._trusted() and r.rejects[j] < 2:
            # a corrupted frame can carry a wild angle; the arm cannot jump faster than its limits
            reach = self.model.max_velocity[j] * 1.5 * (now - r.last_good_t[j]) + 1.0 * D2R
            if abs(q - r.q[j]) > reach:
                r.rejects[j] += 1
                self.rejected += 1
                return False
        r.rejects[j] = 0
        with r.lock:
            r.q[j], r.qd[j], r.tau[j] = q, qd, s.torque
            r.sample_t = now
        r.last_good_t[j] = now
        r.birth[j] = now - float(getattr(self.link, "last_age", 0.0))
        return True

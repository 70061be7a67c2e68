"""Transports for the 20-byte actuator message: the :class:`Link` seam and a python-can implementation.

On a python-can bus one message is one CAN FD frame: extended 29-bit arbitration id
``command << 16 | source << 8 | destination`` and the 16 data bytes as the frame's data. The driver
and the fake arm are each handed a link; neither builds a bus (``open_can_bus`` is for the node).
"""
from __future__ import annotations

import threading
import time
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Callable, Iterable

import can

from .protocol import DATA_SIZE, Message, ProtocolError

MAX_COMMAND_ON_CAN = 0x1FFF
"""Command ids fit in 13 bits so that the arbitration id stays within 29 bits."""


class LinkError(RuntimeError):
    """The transport failed: the bus refused a frame, is closed, or reported an error."""


class Link(ABC):
    """One end of a message transport (thread-safe for one sender and one receiver).

    ``last_age``: s that the message the last :meth:`recv` returned had waited on this end since it
    arrived (0 where the transport cannot tell); the driver reports it as the age of its readings.
    """

    last_age: float = 0.0

    @abstractmethod
    def send(self, msg: Message) -> None:
        """Send one message; raises :class:`LinkError` when the transport fails."""

    @abstractmethod
    def recv(self, timeout: float) -> Message | None:
        """Next message within ``timeout`` seconds, or None; raises :class:`LinkError`."""

    @abstractmethod
    def close(self) -> None:
        """Release the transport; later calls raise :class:`LinkError`."""


def message_to_frame(msg: Message) -> can.Message:
    """The CAN FD frame carrying ``msg`` (extended id, 16 data bytes)."""
    if not 0 <= msg.command <= MAX_COMMAND_ON_CAN:
        raise ProtocolError(f"command 0x{msg.command & 0xFFFF:X} does not fit a 29-bit CAN id")
    arb = (msg.command << 16) | (msg.source << 8) | msg.destination
    return can.Message(arbitration_id=arb, data=msg.data, is_extended_id=True, is_fd=True,
                       check=False)


def frame_to_message(frame: can.Message) -> Message:
    """Decode a CAN frame; ProtocolError for a standard id, an error frame or a wrong length."""
    if frame.is_error_frame:
        raise ProtocolError("CAN error frame")
    if not frame.is_extended_id:
        raise ProtocolError(f"standard-id frame 0x{frame.arbitration_id:X} is not a Kinova message")
    if frame.dlc != DATA_SIZE or len(frame.data) != DATA_SIZE:
        raise ProtocolError(f"frame 0x{frame.arbitration_id:08X} carries {len(frame.data)} bytes, "
                            f"a Kinova message has {DATA_SIZE}")
    arb = frame.arbitration_id
    return Message((arb >> 16) & 0x1FFF, (arb >> 8) & 0xFF, arb & 0xFF, bytes(frame.data))


@dataclass
class LinkStats:
    """Counters of one link end (for status and tests)."""

    sent: int = 0
    received: int = 0
    malformed: int = 0
    ignored: int = 0
    last_error: str = ""


class CanLink(Link):
    """A :class:`Link` over any python-can bus (``virtual`` in tests, ``socketcan`` in the lab).

    ``accept``: destination addresses this end listens to (the host listens to 0x00, the fake arm to
    its actuators); other frames are ignored, as a device on a shared bus would. Frames that do not
    decode are counted in ``stats.malformed`` and skipped, so one bad frame cannot stall a cycle.
    ``owns_bus``: shut the bus down on close. ``clock``: stamp every sent frame with this clock and read
    ages on it (a simulation's clock, with virtual buses that preserve timestamps); without it a frame's
    own receive timestamp (unix s, set by the bus or the kernel) is compared with ``time.time()``.
    """

    def __init__(self, bus: can.BusABC, *, accept: Iterable[int] | None = None, owns_bus: bool = False,
                 clock: Callable[[], float] | None = None) -> None:
        self._bus = bus
        self._clock = clock
        self._accept = frozenset(accept) if accept is not None else None
        self._owns_bus = owns_bus
        self._closed = False
        self._send_lock = threading.Lock()
        self.stats = LinkStats()

    def send(self, msg: Message) -> None:
        if self._closed:
            raise LinkError("link is closed")
        frame = message_to_frame(msg)
        if self._clock is not None:
            frame.timestamp = self._clock()
        try:
            with self._send_lock:
                self._bus.send(frame)
        except can.CanError as exc:
            self.stats.last_error = str(exc)
            raise LinkError(f"CAN bus refused {msg.name()} to 0x{msg.destination:02X}: {exc}") from exc
        self.stats.sent += 1

    def recv(self, timeout: float) -> Message | None:
        if self._closed:
            raise LinkError("link is closed")
        deadline = time.monotonic() + max(0.0, timeout)
        while True:
            # after a skipped frame, keep reading what is already there even past the deadline
            remaining = deadline - time.monotonic()
            try:
                frame = self._bus.recv(max(0.0, remaining))
            except can.CanError as exc:
                self.stats.last_error = str(exc)
                raise LinkError(f"CAN bus receive failed: {exc}") from exc
            if frame is None:
                return None
            try:
                msg = frame_to_message(frame)
            except ProtocolError as exc:
                self.stats.malformed += 1
                self.stats.last_error = str(exc)
            else:
                if self._accept is None or msg.destination in self._accept:
                    self.stats.received += 1
                    now = self._clock() if self._clock is not None else time.time()
                    self.last_age = max(0.0, now - frame.timestamp) if frame.timestamp else 0.0
                    return msg
                self.stats.ignored += 1

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        if self._owns_bus:
            try:
                self._bus.shutdown()
            except can.CanError:
                pass


def open_can_bus(interface: str, channel: str, **kwargs) -> can.BusABC:
    """Build a python-can bus with CAN FD on (for the node; the driver is handed the link).

    Raises :class:`LinkError` naming interface and channel when python-can cannot open it.
    """
    try:
        return can.Bus(interface=interface, channel=channel, fd=True, **kwargs)
    except (can.CanError, OSError, ValueError, ImportError, NotImplementedError) as exc:
        raise LinkError(f"cannot open CAN bus interface={interface!r} channel={channel!r}: {exc}") from exc

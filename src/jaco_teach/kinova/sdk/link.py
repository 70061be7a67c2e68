"""The :class:`SdkLink`: a :class:`~jaco_teach.kinova.link.Link` over Kinova's RS-485 pass-through.

Traffic pattern (as Kinova's examples and direct-actuator projects do it): writes go out in USB packets
of at most 3 messages; replies are read about 1.25 ms after a burst of writes. :meth:`SdkLink.send`
therefore queues messages and writes whole packets; :meth:`SdkLink.recv` writes any partial packet,
waits out the read delay, then polls the library into an internal queue until ``timeout``.
"""
from __future__ import annotations

import ctypes
import logging
import os
import threading
import time
from collections import deque
from dataclasses import dataclass
from typing import Callable, Iterable

from ..link import Link, LinkError, LinkStats
from ..protocol import HOST, Message
from .abi import (ERROR_NO_DEVICE_FOUND, ERROR_RS485_TIMEOUT, NO_ERROR_KINOVA, RS485_MESSAGE_MAX_COUNT,
                  RS485Message, kinova_error_name, message_to_struct, struct_to_message)
from .library import ETH_PREFIX, KinovaCommLibrary, SdkLinkError
from .settings import SdkLinkConfig

log = logging.getLogger(__name__)

JOYSTICK_WARNING = ("activating RS-485 mode: from now on the arm's joystick and Kinova's normal API "
                    "(and kinova-ros) do not work until the arm is rebooted (power off and on)")


class DeviceNotFound(SdkLinkError):
    """The library started but found no arm (USB: error 1015; Ethernet: no answer)."""


class ActivationRefused(SdkLinkError):
    """``OpenRS485_Activate`` did not return NO_ERROR_KINOVA."""


_open_libraries: set[str] = set()
_open_lock = threading.Lock()


@dataclass
class SdkLinkStats(LinkStats):
    """Counters of the SDK link: ``packets`` writes (each at most 3 messages), ``reads`` library reads."""

    packets: int = 0
    reads: int = 0
    read_errors: int = 0


class SdkLink(Link):
    """A :class:`Link` over Kinova's RS-485 pass-through (build it with :meth:`open`).

    ``accept``: destination addresses this end listens to (the host: 0x00); other messages are counted
    in ``stats.ignored``. Thread-safe for one sender and one receiver; library calls are serialised.
    ``send`` queues and writes whole packets of 3; a partial packet goes out at the next ``recv``,
    :meth:`flush` or :meth:`close`, so a write failure may surface there.
    """

    def __init__(self, lib: KinovaCommLibrary, cfg: SdkLinkConfig, *, accept: Iterable[int] | None = (HOST,),
                 clock: Callable[[], float] = time.monotonic, sleep: Callable[[float], None] = time.sleep) -> None:
        self.lib = lib
        self.cfg = cfg
        self._accept = frozenset(accept) if accept is not None else None
        self._clock = clock
        self._sleep = sleep
        self._lock = threading.Lock()
        self._pending: list[Message] = []
        self._queue: deque[tuple[float, Message]] = deque()  # (host clock s when read, message)
        self._out = (RS485Message * RS485_MESSAGE_MAX_COUNT)()
        self._in = (RS485Message * cfg.read_batch)()
        self._last_write = -1e9
        self._closed = False
        self._key: str | None = None  # entry in _open_libraries, set by open()
        self.stats = SdkLinkStats()

    # -- opening -----------------------------------------------------------------------------------------
    @classmethod
    def open(cls, cfg: SdkLinkConfig, *, accept: Iterable[int] | None = (HOST,)) -> "SdkLink":
        """Load the library, start communication (USB or Ethernet), warn, activate RS-485 mode.

        The warning that the joystick stops working is a record of this module's logger
        (``jaco_teach.kinova.sdk.link``; the driver node forwards it to rosout). Raises
        :class:`LibraryNotFound`, :class:`DeviceNotFound` or :class:`ActivationRefused` saying what is missing.
        """
        lib = KinovaCommLibrary.load(cfg)
        key = os.path.realpath(lib.path) if "/" in lib.path else lib.path
        with _open_lock:
            if key in _open_libraries:
                raise SdkLinkError(f"{lib.path} is already open in this process: Kinova's library drives one "
                                   "arm per process; close the other link first")
            _open_libraries.add(key)
        try:
            cls._start(lib, cfg)
        except BaseException:
            with _open_lock:
                _open_libraries.discard(key)
            raise
        link = cls(lib, cfg, accept=accept)
        link._key = key
        if cfg.activation_settle > 0:
            # the bus may still carry replies meant for a previous program; let them pass and drop them
            time.sleep(cfg.activation_settle)
            try:
                with link._lock:
                    link._read_available()
                    link.stats.ignored += len(link._queue)
                    link._queue.clear()
            except LinkError:
                link.close()
                raise
        return link

    @staticmethod
    def _start(lib: KinovaCommLibrary, cfg: SdkLinkConfig) -> None:
        if cfg.transport == "ethernet":
            e = cfg.ethernet
            conf = e.to_struct()
            rc = lib.init(ctypes.byref(conf))
            if rc != NO_ERROR_KINOVA:
                raise DeviceNotFound(
                    f"Ethernet_Communication_InitCommunicationEthernet returned {kinova_error_name(rc)}: no arm "
                    f"answered at {e.robot_ip}:{e.robot_port} from {e.local_ip} (ports {e.local_cmd_port}/"
                    f"{e.local_bcast_port}). Is the arm on, is this PC's address {e.local_ip}/{e.subnet_mask}, "
                    "and do the addresses in config/sdk_link.yaml match the arm's?")
        else:
            rc = lib.init()
            if rc != NO_ERROR_KINOVA:
                hint = ("no Kinova device on USB: is the arm powered, is its USB cable in, and may this user open "
                        "it (udev rule for vendor 22cd, see docs/real_arm.md)? Is another program (kinova-ros, "
                        "Kinova's Development Center) holding it?") if rc == ERROR_NO_DEVICE_FOUND else \
                    "the USB communication could not start"
                raise DeviceNotFound(f"InitCommunication returned {kinova_error_name(rc)}: {hint}")
        log.warning(JOYSTICK_WARNING)
        name = (ETH_PREFIX if cfg.transport == "ethernet" else "") + "OpenRS485_Activate"
        rc = lib.activate()
        if rc != NO_ERROR_KINOVA:
            lib.close()
            raise ActivationRefused(
                f"{name} returned {kinova_error_name(rc)}: the arm refused RS-485 mode. Reboot the arm (it may "
                "still be in a mode another program set), make sure no other program talks to it, and try again")

    # -- Link ----------------------------------------------------------------------------------------------
    def send(self, msg: Message) -> None:
        with self._lock:
            if self._closed:
                raise LinkError("link is closed")
            self._pending.append(msg)
            if len(self._pending) >= RS485_MESSAGE_MAX_COUNT:
                self._write_pending()

    def flush(self) -> None:
        """Write a partial packet now."""
        with self._lock:
            if self._closed:
                raise LinkError("link is closed")
            self._write_pending()

    def recv(self, timeout: float) -> Message | None:
        deadline = self._clock() + max(0.0, timeout)
        while True:
            with self._lock:
                if self._closed:
                    raise LinkError("link is closed")
                self._write_pending()
                if self._queue:
                    return self._pop()
                wait = self._last_write + self.cfg.read_delay - self._clock()
            if wait > 0:
                # the replies to a burst need about 1.25 ms on the RS-485 bus before a read finds them
                self._sleep(min(wait, max(0.0, deadline - self._clock())))
            with self._lock:
                if self._closed:
                    raise LinkError("link is closed")
                self._read_available()
                if self._queue:
                    return self._pop()
            remaining = deadline - self._clock()
            if remaining <= 0:
                return None
            self._sleep(min(self.cfg.poll_interval, remaining))

    def _pop(self) -> Message:
        # the age counts from the read that brought the message to the host; how long it sat in the
        # library's own buffer before that, the library does not say
        t_read, m = self._queue.popleft()
        self.last_age = max(0.0, self._clock() - t_read)
        return m

    def close(self) -> None:
        with self._lock:
            if self._closed:
                return
            try:
                self._write_pending()
            except LinkError as exc:
                log.debug("dropping unsent messages on close: %s", exc)
            self._closed = True
            rc = self.lib.close()
        if self._key is not None:
            with _open_lock:
                _open_libraries.discard(self._key)
        if rc != NO_ERROR_KINOVA:
            log.warning("CloseCommunication returned %s", kinova_error_name(rc))

    # -- library calls (hold self._lock) ----------------------------------------------------------------------
    def _write_pending(self) -> None:
        while self._pending:
            chunk = self._pending[:RS485_MESSAGE_MAX_COUNT]
            del self._pending[:RS485_MESSAGE_MAX_COUNT]
            for i, m in enumerate(chunk):
                message_to_struct(m, self._out[i])
            sent = ctypes.c_int(0)
            rc = self.lib.write(self._out, len(chunk), ctypes.byref(sent))
            self._last_write = self._clock()
            self.stats.packets += 1
            if rc != NO_ERROR_KINOVA or sent.value != len(chunk):
                self.stats.last_error = f"OpenRS485_Write returned {kinova_error_name(rc)}, sent {sent.value}"
                self._pending.clear()
                raise LinkError(f"OpenRS485_Write of {len(chunk)} message(s) returned {kinova_error_name(rc)} "
                                f"and sent {sent.value}: is the arm still connected?")
            self.stats.sent += len(chunk)

    def _read_available(self) -> None:
        batch = self.cfg.read_batch
        now = self._clock()
        for _ in range(self.cfg.max_reads_per_poll):
            got = ctypes.c_int(0)
            rc = self.lib.read(self._in, batch, ctypes.byref(got))
            self.stats.reads += 1
            n = got.value
            if rc != NO_ERROR_KINOVA and not (rc == ERROR_RS485_TIMEOUT and n == 0):
                self.stats.read_errors += 1
                self.stats.last_error = f"OpenRS485_Read returned {kinova_error_name(rc)}"
                raise LinkError(f"OpenRS485_Read returned {kinova_error_name(rc)}: is the arm still connected?")
            if not 0 <= n <= batch:
                self.stats.malformed += 1
                self.stats.last_error = f"OpenRS485_Read reported {n} messages for a buffer of {batch}"
                return
            for i in range(n):
                m = struct_to_message(self._in[i])
                if self._accept is None or m.destination in self._accept:
                    self.stats.received += 1
                    self._queue.append((now, m))
                else:
                    self.stats.ignored += 1
            if n < batch:
                return

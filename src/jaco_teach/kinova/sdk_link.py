"""A :class:`~jaco_teach.kinova.link.Link` through Kinova's communication-layer library (RS-485 pass-through).

A lab's Jaco2 is reached over USB (or Ethernet) through Kinova's own shared library, which forwards
the 20-byte actuator messages onto the arm's internal RS-485 bus once ``OpenRS485_Activate`` was
called. This module loads that library with ctypes and carries the same :class:`Message` bytes the
python-can link carries, so the driver, the fake arm's protocol and everything above stay unchanged.

Symbols (plain C, found with dlsym; every one returns 1 = ``NO_ERROR_KINOVA`` on success):
USB ``InitCommunication()``, ``OpenRS485_Activate()``, ``OpenRS485_Write(RS485_Message*, int quantity,
int& sent)``, ``OpenRS485_Read(RS485_Message*, int quantity, int& received)``, ``CloseCommunication()``;
Ethernet: the same names prefixed ``Ethernet_Communication_``, started by
``Ethernet_Communication_InitCommunicationEthernet(EthernetCommConfig&)``. A C++ reference is a pointer
at the ABI level, so ``int&`` is bound as ``POINTER(c_int)`` and ``EthernetCommConfig&`` as a pointer.

Traffic pattern (as Kinova's examples and direct-actuator projects do it): writes go out in USB packets
of at most 3 messages; replies are read about 1.25 ms after a burst of writes. :meth:`SdkLink.send`
therefore queues messages and writes whole packets; :meth:`SdkLink.recv` writes any partial packet,
waits out the read delay, then polls the library into an internal queue until ``timeout``.
"""
from __future__ import annotations

import ctypes
import logging
import os
import socket
import struct
import sys
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

from ..config import ConfigError, load_config, reject_unknown, require_choice, require_number
from .link import Link, LinkError, LinkStats
from .protocol import DATA_SIZE, HOST, MESSAGE_SIZE, Message

log = logging.getLogger("jaco_teach.kinova.sdk_link")

NO_ERROR_KINOVA = 1
ERROR_NO_DEVICE_FOUND = 1015
ERROR_RS485_TIMEOUT = 1020
RS485_MESSAGE_MAX_COUNT = 3
"""Messages one USB packet carries (``RS485_MESSAGE_MAX_COUNT`` in Kinova's header)."""

KINOVA_ERRORS = {
    666: "UNKNOWN_ERROR",
    1001: "ERROR_LOAD_USB_LIBRARY", 1002: "ERROR_OPEN_METHOD", 1003: "ERROR_WRITE_METHOD",
    1004: "ERROR_READ_METHOD", 1005: "ERROR_READ_INT_METHOD", 1006: "ERROR_FREE_LIBRARY",
    1007: "ERROR_JACO_CONNECTION", 1008: "ERROR_CLAIM_INTERFACE", 1009: "ERROR_UNKNOWN_DEVICE",
    1010: "ERROR_NOT_INITIALIZED", 1011: "ERROR_LIBUSB_NO_DEVICE", 1012: "ERROR_LIBUSB_BUSY",
    1013: "ERROR_LIBUSB_NOT_SUPPORTED", 1014: "ERROR_SENDPACKET_UNKNOWN", 1015: "ERROR_NO_DEVICE_FOUND",
    1016: "ERROR_OPERATION_INCOMPLETED", 1017: "ERROR_RS485_INVALID_HANDLE", 1018: "ERROR_RS485_IO_PENDING",
    1019: "ERROR_RS485_NOT_ENOUGH_MEMORY", 1020: "ERROR_RS485_TIMEOUT", 1021: "ERROR_FUNCTION_NOT_ACCESSIBLE",
}
"""Error codes of Kinova's communication layer (Kinova.DLL.CommLayerUbuntu.h)."""

JOYSTICK_WARNING = ("activating RS-485 mode: from now on the arm's joystick and Kinova's normal API "
                    "(and kinova-ros) do not work until the arm is rebooted (power off and on)")

USB_LIBRARY_NAMES = ("Kinova.API.CommLayerUbuntu.so", "USBCommLayerUbuntu.so")
ETHERNET_LIBRARY_NAMES = ("Kinova.API.EthCommLayerUbuntu.so", "EthCommLayerUbuntu.so")
"""File names Kinova's SDK and kinova-ros ship the communication layers under (x86_64 Linux)."""

ETH_PREFIX = "Ethernet_Communication_"


def kinova_error_name(code: int) -> str:
    """``'1015 (ERROR_NO_DEVICE_FOUND)'`` for a return code of the library."""
    return f"{code} ({KINOVA_ERRORS.get(code, 'unknown code')})"


class SdkLinkError(LinkError):
    """Kinova's library failed or refused; the message says which call and what to check."""


class LibraryNotFound(SdkLinkError):
    """No usable communication-layer library; ``looked`` lists every place tried."""

    def __init__(self, message: str, looked: Sequence[str] = ()) -> None:
        super().__init__(message)
        self.looked = list(looked)


class DeviceNotFound(SdkLinkError):
    """The library started but found no arm (USB: error 1015; Ethernet: no answer)."""


class ActivationRefused(SdkLinkError):
    """``OpenRS485_Activate`` did not return NO_ERROR_KINOVA."""


# -- the C structures -------------------------------------------------------------------------------
class _RS485Data(ctypes.Union):
    _fields_ = [("DataByte", ctypes.c_uint8 * DATA_SIZE),
                ("DataFloat", ctypes.c_float * 4),
                ("DataLong", ctypes.c_uint32 * 4),
                ("DataShort", ctypes.c_uint16 * 8)]


class RS485Message(ctypes.Structure):
    """Kinova's ``RS485_Message``: int16 Command, uint8 SourceAddress, uint8 DestinationAddress, then the
    16 data bytes as a union of ``float[4]`` / ``unsigned int[4]`` / ``unsigned short[8]``; 20 bytes, no
    padding. The header's ``unsigned int DataLong[4]`` is 32-bit on every Linux ABI, hence uint32."""

    _anonymous_ = ("data",)
    _fields_ = [("Command", ctypes.c_int16),
                ("SourceAddress", ctypes.c_uint8),
                ("DestinationAddress", ctypes.c_uint8),
                ("data", _RS485Data)]


class EthernetCommConfig(ctypes.Structure):
    """Kinova's ``EthernetCommConfig`` (argument of ``Ethernet_Communication_InitCommunicationEthernet``).

    Assumed, not checked against Kinova's binary: field names, order and the C types ``unsigned long``
    x3, ``unsigned short`` x3, ``unsigned long``, as in Kinova's Ethernet RS-485 example and the public
    bindings of its Gen2 SDK (on x86_64 Linux ``unsigned long`` is 8 bytes, so the struct is 40 bytes
    with 2 bytes of padding before ``rxTimeOutInMs``). The three addresses hold what ``inet_addr``
    returns (network byte order); ports are host order, as the example assigns them as plain numbers.
    """

    _fields_ = [("localIpAddress", ctypes.c_ulong),
                ("subnetMask", ctypes.c_ulong),
                ("robotIpAddress", ctypes.c_ulong),
                ("localCmdport", ctypes.c_ushort),
                ("localBcastPort", ctypes.c_ushort),
                ("robotPort", ctypes.c_ushort),
                ("rxTimeOutInMs", ctypes.c_ulong)]


if ctypes.sizeof(RS485Message) != MESSAGE_SIZE:  # pragma: no cover - a broken ctypes, not a user error
    raise ImportError(f"RS485_Message is {ctypes.sizeof(RS485Message)} bytes, expected {MESSAGE_SIZE}")
if sys.byteorder != "little":  # pragma: no cover - Kinova ships x86 binaries only
    raise ImportError("sdk_link copies the little-endian codec bytes into RS485_Message: needs a little-endian host")


def inet_addr(ip: str) -> int:
    """What C's ``inet_addr(ip)`` returns: the IPv4 address in network byte order, read as a host integer.

    Raises ValueError for anything but a dotted IPv4 address.
    """
    try:
        packed = socket.inet_aton(ip)
    except OSError:
        raise ValueError(f"{ip!r} is not an IPv4 address") from None
    if ip.count(".") != 3:
        raise ValueError(f"{ip!r} is not a dotted IPv4 address (a.b.c.d)")
    return struct.unpack("=I", packed)[0]


def message_to_struct(msg: Message, out: RS485Message) -> None:
    """Fill ``out`` with ``msg``'s 20 bytes (the codec is little-endian, as the x86/ARM hosts are)."""
    ctypes.memmove(ctypes.addressof(out), msg.to_bytes(), MESSAGE_SIZE)


def struct_to_message(s: RS485Message) -> Message:
    """The :class:`Message` held in ``s``."""
    return Message.from_bytes(ctypes.string_at(ctypes.addressof(s), MESSAGE_SIZE))


# -- configuration --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class EthernetSettings:
    """Addresses of the PC and the arm for the Ethernet library (dotted IPv4 strings, ports, ms)."""

    local_ip: str = "192.168.100.10"
    subnet_mask: str = "255.255.255.0"
    robot_ip: str = "192.168.100.11"
    local_cmd_port: int = 25015
    local_bcast_port: int = 25025
    robot_port: int = 55000
    rx_timeout_ms: int = 1000

    def to_struct(self) -> EthernetCommConfig:
        """The C structure (addresses as ``inet_addr`` gives them)."""
        return EthernetCommConfig(inet_addr(self.local_ip), inet_addr(self.subnet_mask), inet_addr(self.robot_ip),
                                  self.local_cmd_port, self.local_bcast_port, self.robot_port, self.rx_timeout_ms)


@dataclass(frozen=True)
class SdkLinkConfig:
    """Settings of the SDK link, SI units (s); see ``config/sdk_link.yaml``."""

    transport: str = "usb"
    library: str = ""
    search_dirs: tuple[str, ...] = ("/opt/JACO2SDK/API", "/opt/kinova/API", "/usr/local/lib/kinova",
                                    "/usr/local/lib", "/usr/lib")
    ethernet: EthernetSettings = field(default_factory=EthernetSettings)
    read_delay: float = 0.00125
    poll_interval: float = 0.0005
    read_batch: int = RS485_MESSAGE_MAX_COUNT
    max_reads_per_poll: int = 64
    activation_settle: float = 0.2


SDK_KEYS = ("transport", "library", "search_dirs", "ethernet", "read_delay_ms", "poll_interval_ms", "read_batch",
            "max_reads_per_poll", "activation_settle")
ETH_KEYS = ("local_ip", "subnet_mask", "robot_ip", "local_cmd_port", "local_bcast_port", "robot_port",
            "rx_timeout_ms")


def _string(cfg: Mapping[str, Any], key: str, default: str, where: str) -> str:
    v = cfg.get(key, default)
    if v is None:
        return default
    if not isinstance(v, str):
        raise ConfigError(f"{where}: '{key}' must be a string, got {v!r}")
    return v


def sdk_link_config_from_dict(cfg: Mapping[str, Any], where: str = "sdk_link.yaml") -> SdkLinkConfig:
    """Validate a mapping (the YAML's content) into a :class:`SdkLinkConfig`; ConfigError names the key."""
    reject_unknown(cfg, SDK_KEYS, where=where)
    d = SdkLinkConfig()
    eth = cfg.get("ethernet", {}) or {}
    if not isinstance(eth, dict):
        raise ConfigError(f"{where}: 'ethernet' must be a mapping, got {eth!r}")
    ew = f"{where}: ethernet"
    reject_unknown(eth, ETH_KEYS, where=ew)
    de = EthernetSettings()
    ips = {}
    for key in ("local_ip", "subnet_mask", "robot_ip"):
        ips[key] = _string(eth, key, getattr(de, key), ew)
        try:
            inet_addr(ips[key])
        except ValueError as exc:
            raise ConfigError(f"{ew}: '{key}': {exc}") from None
    ports = {k: int(require_number(eth, k, where=ew, lo=1, hi=65535, integer=True, default=getattr(de, k)))
             for k in ("local_cmd_port", "local_bcast_port", "robot_port")}
    ethernet = EthernetSettings(**ips, **ports,
                                rx_timeout_ms=int(require_number(eth, "rx_timeout_ms", where=ew, lo=1, hi=60000,
                                                                 integer=True, default=de.rx_timeout_ms)))
    dirs = cfg.get("search_dirs", list(d.search_dirs))
    if not isinstance(dirs, (list, tuple)) or not all(isinstance(x, str) and x for x in dirs):
        raise ConfigError(f"{where}: 'search_dirs' must be a list of folder paths, got {dirs!r}")
    return SdkLinkConfig(
        transport=require_choice(cfg, "transport", ("usb", "ethernet"), where=where, default=d.transport),
        library=_string(cfg, "library", d.library, where),
        search_dirs=tuple(os.path.expanduser(x) for x in dirs),
        ethernet=ethernet,
        read_delay=require_number(cfg, "read_delay_ms", where=where, lo=0, hi=50, default=d.read_delay * 1e3) / 1e3,
        poll_interval=require_number(cfg, "poll_interval_ms", where=where, lo=0.05, hi=20,
                                     default=d.poll_interval * 1e3) / 1e3,
        read_batch=int(require_number(cfg, "read_batch", where=where, lo=1, hi=64, integer=True, default=d.read_batch)),
        max_reads_per_poll=int(require_number(cfg, "max_reads_per_poll", where=where, lo=1, hi=1000, integer=True,
                                              default=d.max_reads_per_poll)),
        activation_settle=require_number(cfg, "activation_settle", where=where, lo=0, hi=5,
                                         default=d.activation_settle),
    )


def load_sdk_link_config(path=None, **overrides) -> SdkLinkConfig:
    """``config/sdk_link.yaml`` (or ``path``) as a :class:`SdkLinkConfig`; ``overrides`` replace top-level
    keys before validation (e.g. ``transport='ethernet'`` from a launch argument)."""
    raw = load_config("sdk_link", path)
    raw.update({k: v for k, v in overrides.items() if v is not None})
    return sdk_link_config_from_dict(raw, where=str(path or "sdk_link.yaml"))


# -- the library --------------------------------------------------------------------------------------
def library_candidates(cfg: SdkLinkConfig) -> list[str]:
    """Paths (or bare names for the dynamic loader) tried in order for ``cfg``'s transport."""
    if cfg.library and ("/" in cfg.library):
        return [os.path.expanduser(cfg.library)]
    names = [cfg.library] if cfg.library else list(USB_LIBRARY_NAMES if cfg.transport == "usb"
                                                   else ETHERNET_LIBRARY_NAMES)
    return [str(Path(d) / n) for d in cfg.search_dirs for n in names] + names


class KinovaCommLibrary:
    """The loaded communication layer with its five functions bound (argument and return types set).

    ``transport``: ``'usb'`` or ``'ethernet'`` (selects the ``Ethernet_Communication_`` names).
    """

    def __init__(self, cdll: ctypes.CDLL, path: str, transport: str) -> None:
        self.cdll = cdll
        self.path = path
        self.transport = transport
        prefix = ETH_PREFIX if transport == "ethernet" else ""
        P_INT = ctypes.POINTER(ctypes.c_int)
        P_MSG = ctypes.POINTER(RS485Message)
        init_name = f"{ETH_PREFIX}InitCommunicationEthernet" if transport == "ethernet" else "InitCommunication"
        table = {
            "init": (init_name, [ctypes.POINTER(EthernetCommConfig)] if transport == "ethernet" else []),
            "activate": (prefix + "OpenRS485_Activate", []),
            "write": (prefix + "OpenRS485_Write", [P_MSG, ctypes.c_int, P_INT]),
            "read": (prefix + "OpenRS485_Read", [P_MSG, ctypes.c_int, P_INT]),
            "close": (prefix + "CloseCommunication", []),
        }
        missing = []
        for attr, (name, argtypes) in table.items():
            try:
                fn = getattr(cdll, name)
            except AttributeError:
                missing.append(name)
                continue
            fn.argtypes = argtypes
            fn.restype = ctypes.c_int
            setattr(self, attr, fn)
        if missing:
            raise LibraryNotFound(
                f"{path} does not export {', '.join(missing)}: it is not Kinova's {transport} communication layer "
                "(the command layer, e.g. USBCommandLayerUbuntu.so, lacks the RS-485 functions; check with "
                f"'nm -D --defined-only {path} | grep RS485')", [path])

    @classmethod
    def load(cls, cfg: SdkLinkConfig) -> "KinovaCommLibrary":
        """Find and load the library for ``cfg``; :class:`LibraryNotFound` lists every place tried."""
        looked, problems = [], []
        for cand in library_candidates(cfg):
            bare = "/" not in cand
            if not bare and not os.path.exists(cand):
                looked.append(cand)
                continue
            try:
                cdll = ctypes.CDLL(cand, mode=ctypes.RTLD_GLOBAL)
            except OSError as exc:
                looked.append(cand if not bare else f"{cand} (dynamic loader: LD_LIBRARY_PATH, ld.so.cache)")
                if not bare:
                    problems.append(f"{cand} exists but cannot be loaded: {exc}")
                continue
            return cls(cdll, cand, cfg.transport)
        why = ("; ".join(problems) + ". ") if problems else ""
        raise LibraryNotFound(
            f"Kinova's {cfg.transport} communication library was not found. {why}Looked in: {', '.join(looked)}. "
            "Install Kinova's Gen2 SDK (or copy the .so from kinova-ros' kinova_driver/lib/x86_64-linux-gnu) and "
            "set 'library' in config/sdk_link.yaml; see docs/real_arm.md", looked)


_open_libraries: set[str] = set()
_open_lock = threading.Lock()


# -- the link -----------------------------------------------------------------------------------------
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
    def open(cls, cfg: SdkLinkConfig, *, logger: Callable[[str], Any] | None = None,
             accept: Iterable[int] | None = (HOST,)) -> "SdkLink":
        """Load the library, start communication (USB or Ethernet), warn, activate RS-485 mode.

        ``logger(text)`` receives the warning that the joystick stops working (default: this module's
        logging warning; the node passes ``rospy.logwarn``). Raises :class:`LibraryNotFound`,
        :class:`DeviceNotFound` or :class:`ActivationRefused` saying what is missing.
        """
        warn = logger or log.warning
        lib = KinovaCommLibrary.load(cfg)
        key = os.path.realpath(lib.path) if "/" in lib.path else lib.path
        with _open_lock:
            if key in _open_libraries:
                raise SdkLinkError(f"{lib.path} is already open in this process: Kinova's library drives one "
                                   "arm per process; close the other link first")
            _open_libraries.add(key)
        try:
            cls._start(lib, cfg, warn)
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
    def _start(lib: KinovaCommLibrary, cfg: SdkLinkConfig, warn: Callable[[str], Any]) -> None:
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
        warn(JOYSTICK_WARNING)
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



# -- first-contact probe ----------------------------------------------------------------------------
def probe(link: Link, timeout: float = 0.5, addresses: Sequence[int] = (0x10, 0x11, 0x12, 0x13, 0x14, 0x15)) -> dict:
    """Ask each actuator for its position once (0x01, which moves nothing) and collect the 0x02 replies
    within ``timeout`` s: ``{address: ActuatorState}`` (position deg, speed deg/s, torque N m)."""
    from .protocol import Command, decode_state, position_request

    for a in addresses:
        link.send(position_request(a))
    got: dict = {}
    deadline = time.monotonic() + timeout
    while len(got) < len(addresses) and time.monotonic() < deadline:
        m = link.recv(max(0.0, deadline - time.monotonic()))
        if m is not None and m.command == Command.SEND_ACTUALPOSITION and m.source in addresses:
            got[m.source] = decode_state(m)
    return got


def main(argv: list[str] | None = None) -> int:
    """``python -m jaco_teach.kinova.sdk_link [--config YAML] [--transport usb|ethernet] [--library PATH]``:
    open the link, read every joint once, print it, close. Exit 0 when all six answered."""
    import argparse

    ap = argparse.ArgumentParser(description="First contact with a real Jaco2 through Kinova's library: "
                                             "reads the six joints once (nothing moves).")
    ap.add_argument("--config", default=None, help="sdk_link YAML (default config/sdk_link.yaml)")
    ap.add_argument("--transport", choices=("usb", "ethernet"), default=None)
    ap.add_argument("--library", default=None, help="path of Kinova's communication-layer .so")
    args = ap.parse_args(argv)
    try:
        cfg = load_sdk_link_config(args.config, transport=args.transport, library=args.library)
        link = SdkLink.open(cfg, logger=lambda s: print(f"WARNING: {s}", file=sys.stderr))
    except (ConfigError, LinkError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        states = probe(link)
    except LinkError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    finally:
        link.close()
    print(f"library: {link.lib.path} ({cfg.transport})")
    for a in (0x10, 0x11, 0x12, 0x13, 0x14, 0x15):
        s = states.get(a)
        print(f"joint {a - 0x0F} (0x{a:02X}): " + (f"{s.position:8.2f} deg  {s.speed:6.2f} deg/s  {s.torque:6.2f} N m"
                                                  if s else "no answer"))
    return 0 if len(states) == 6 else 1


if __name__ == "__main__":
    sys.exit(main())

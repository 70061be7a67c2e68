"""The C side of Kinova's communication-layer library: return codes, ``RS485_Message``, ``EthernetCommConfig``.

Only what the shared library's ABI fixes lives here (no loading, no I/O): the error table of
``Kinova.DLL.CommLayerUbuntu.h``, the two structures as ctypes types, the byte copies between them and the
protocol's :class:`~jaco_teach.kinova.protocol.Message`, and ``inet_addr`` for the Ethernet addresses.
"""
from __future__ import annotations

import ctypes
import socket
import struct
import sys

from ..protocol import DATA_SIZE, MESSAGE_SIZE, Message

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


def kinova_error_name(code: int) -> str:
    """``'1015 (ERROR_NO_DEVICE_FOUND)'`` for a return code of the library."""
    return f"{code} ({KINOVA_ERRORS.get(code, 'unknown code')})"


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

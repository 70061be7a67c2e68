"""Codec for the Kinova Gen2 low-level actuator message (RS-485 message set), no transport, no state.

One message is 20 bytes, little-endian: ``int16 command; uint8 source; uint8 destination;`` then 16
data bytes that the firmware reads as ``float32[4]``, ``uint32[4]`` or ``uint16[8]`` depending on the
command. Units on the wire are Kinova's: degrees, degrees per second, N m, amperes. Conversion to
radians is the driver's job, so that what is encoded here is exactly what travels.

Every function here is pure: it builds or reads one :class:`Message` and raises
:class:`ProtocolError` (a ``ValueError``) for a malformed one, so a corrupted frame is refused with a
sentence rather than turned into a wild joint angle.

Why one module: the whole low-level message set, each command's encoder beside its decoder, checked
against golden bytes in tests/test_kinova_protocol.py; split by command it would scatter one table.
"""
from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from enum import IntEnum
from typing import Sequence

MESSAGE_SIZE = 20
"""Bytes in one message (4 header + 16 data)."""
DATA_SIZE = 16

HOST = 0x00
"""Address of the PC (the driver)."""
JOINT_ADDRESSES = (0x10, 0x11, 0x12, 0x13, 0x14, 0x15)
"""Actuator addresses of joints 1..6 of a 6-DOF arm."""
FINGER_ADDRESSES = (0x16, 0x17, 0x18)
JOINT7_ADDRESS = 0x19

_HEADER = struct.Struct("<hBB")
_FLOATS = struct.Struct("<4f")
_LONGS = struct.Struct("<4I")
_SHORTS = struct.Struct("<8H")
_TORQUE = struct.Struct("<fffI")  # 0x200 mixes three float slots with DataLong[3]


class Command(IntEnum):
    """Command ids of the Gen2 actuator message set (official header, plus torque ids found by abr_jaco2)."""

    SET_ADDRESS = 0x00
    GET_ACTUALPOSITION = 0x01
    SEND_ACTUALPOSITION = 0x02
    START_SERVOING = 0x03  # named START in the header
    STOP_SERVOING = 0x04  # named STOP in the header
    FEEDTHROUGH = 0x09
    GET_POSITION_COMMAND = 0x10
    SEND_POSITION_CURRENT = 0x11
    GET_POSITION_COMMAND_ALL_VALUES = 0x14
    SEND_ALL_VALUES_1 = 0x15
    SEND_ALL_VALUES_2 = 0x16
    SEND_ALL_VALUES_3 = 0x17
    POSITION_MAX_MIN = 0x21
    KP_GAIN = 0x24
    KI_KD_GAIN = 0x25
    PROGRAM_JOINT_ZERO = 0x26
    GET_CODE_VERSION = 0x27
    SEND_CODE_VERSION = 0x28
    GET_DEVICE_INFO = 0x29
    SEND_DEVICE_INFO = 0x2A
    GET_TEMPERATURE = 0x2E
    SET_TEMPERATURE = 0x2F
    REPORT_ERROR = 0x30
    CLEAR_FAULT_FLAG = 0x33
    NACK = 0x3E
    ACK = 0x3F
    SET_PID_FILTERS = 0x40
    SET_ZERO_TORQUESENSOR = 0x41
    SET_GAIN_TORQUESENSOR = 0x42
    SET_CONTROL_WITH_ENCODER = 0x43
    GET_ENCODER_STATUSSES = 0x44
    SET_PID_ADVANCED_PARAMETERS = 0x45
    SEND_POSITION_AND_TORQUE_COMMAND = 0x200
    GET_TORQUE_VALIDATION_REQUEST = 0x201
    SEND_TORQUE_VALIDATION = 0x202
    SWITCH_CONTROL_MODE_REQUEST = 0x203
    SWITCH_CONTROL_MODE_REPLY = 0x204
    SEND_TORQUE_CONFIG_SAFETY = 0x208
    SEND_TORQUE_CONFIG_FILTERS = 0x209
    SEND_TORQUE_CONFIG_CONTROL_LIMITS = 0x212
    SEND_TORQUE_CONFIG_FEEDFORWARD_ADVANCED = 0x213
    SEND_TORQUE_CONFIG_CONTROL_PARAM_1 = 0x214
    SEND_TORQUE_CONFIG_CONTROL_PARAM_2 = 0x215


class ErrorKind(IntEnum):
    """``DataLong[1]`` of REPORT_ERROR (0x30), in the header's order."""

    NONE = 0
    TEMPERATURE = 1
    TEMPERATURE_2 = 2
    VELOCITY = 3
    POSITION_LIMITATION = 4
    ABSOLUTE_POSITION = 5
    RELATIVE_POSITION = 6
    COMMAND = 7
    CURRENT = 8
    TORQUE = 9


class ControlModeReply(IntEnum):
    """``DataLong[0]`` of SWITCH_CONTROL_MODE_REPLY (0x204)."""

    REFUSED = 0
    POSITION = 1
    TORQUE = 257


class ControlMode(IntEnum):
    """``DataLong[0]`` of SWITCH_CONTROL_MODE_REQUEST (0x203)."""

    POSITION = 0
    TORQUE = 1


class ProtocolError(ValueError):
    """A message is malformed: wrong size, unknown or unexpected command, non-finite value."""


@dataclass(frozen=True)
class Message:
    """One 20-byte message. ``data`` is exactly 16 bytes; ``command`` an int16, addresses uint8."""

    command: int
    source: int
    destination: int
    data: bytes = bytes(DATA_SIZE)

    def __post_init__(self) -> None:
        if not isinstance(self.data, (bytes, bytearray)) or len(self.data) != DATA_SIZE:
            n = len(self.data) if isinstance(self.data, (bytes, bytearray)) else type(self.data).__name__
            raise ProtocolError(f"message data must be {DATA_SIZE} bytes, got {n}")
        if not -0x8000 <= self.command <= 0x7FFF:
            raise ProtocolError(f"command {self.command} does not fit in an int16")
        for name in ("source", "destination"):
            v = getattr(self, name)
            if not 0 <= v <= 0xFF:
                raise ProtocolError(f"{name} address {v} does not fit in a uint8")
        if isinstance(self.data, bytearray):
            object.__setattr__(self, "data", bytes(self.data))

    # -- raw views -------------------------------------------------------------------------------
    def to_bytes(self) -> bytes:
        """The 20 bytes as the firmware lays them out."""
        return _HEADER.pack(self.command, self.source, self.destination) + self.data

    @classmethod
    def from_bytes(cls, raw: bytes) -> "Message":
        """Parse 20 bytes; :class:`ProtocolError` for any other length."""
        if len(raw) != MESSAGE_SIZE:
            raise ProtocolError(f"a message is {MESSAGE_SIZE} bytes, got {len(raw)}")
        cmd, src, dst = _HEADER.unpack_from(raw)
        return cls(cmd, src, dst, bytes(raw[4:]))

    def floats(self) -> tuple[float, float, float, float]:
        """``DataFloat[4]`` view."""
        return _FLOATS.unpack(self.data)

    def longs(self) -> tuple[int, int, int, int]:
        """``DataLong[4]`` view (uint32)."""
        return _LONGS.unpack(self.data)

    def shorts(self) -> tuple[int, ...]:
        """``DataShort[8]`` view (uint16)."""
        return _SHORTS.unpack(self.data)

    @classmethod
    def with_floats(cls, command: int, source: int, destination: int, values: Sequence[float]) -> "Message":
        """Message whose data is up to four float32 (missing ones zero)."""
        v = list(values) + [0.0] * (4 - len(values))
        if len(v) != 4:
            raise ProtocolError(f"at most 4 floats fit in a message, got {len(values)}")
        return cls(command, source, destination, _FLOATS.pack(*v))

    @classmethod
    def with_longs(cls, command: int, source: int, destination: int, values: Sequence[int]) -> "Message":
        """Message whose data is up to four uint32 (missing ones zero)."""
        v = list(values) + [0] * (4 - len(values))
        if len(v) != 4:
            raise ProtocolError(f"at most 4 longs fit in a message, got {len(values)}")
        try:
            return cls(command, source, destination, _LONGS.pack(*v))
        except struct.error as exc:
            raise ProtocolError(f"DataLong values must be uint32: {exc}") from exc

    def name(self) -> str:
        """Readable command name, or the hex id when unknown."""
        try:
            return Command(self.command).name
        except ValueError:
            return f"0x{self.command:X}"


def _expect(msg: Message, *commands: int) -> None:
    if msg.command not in commands:
        want = " or ".join(Command(c).name for c in commands)
        raise ProtocolError(f"expected {want}, got {msg.name()} from 0x{msg.source:02X}")


def _finite(values: Sequence[float], what: str, msg: Message) -> None:
    for v in values:
        if not math.isfinite(v):
            raise ProtocolError(f"{what} from 0x{msg.source:02X} holds a non-finite value: {tuple(values)}")


# -- actuator state replies ---------------------------------------------------------------------
@dataclass(frozen=True)
class ActuatorState:
    """What one actuator reports: current (A), position (deg), speed (deg/s), torque (N m)."""

    address: int
    current: float
    position: float
    speed: float
    torque: float


def position_request(destination: int) -> Message:
    """GET_ACTUALPOSITION (0x01) from the host, data zero; the actuator answers SEND_ACTUALPOSITION."""
    return Message(Command.GET_ACTUALPOSITION, HOST, destination)


def encode_state(command: int, state: ActuatorState, destination: int = HOST) -> Message:
    """SEND_ACTUALPOSITION (0x02) or SEND_ALL_VALUES_1 (0x15): floats current, position, speed, torque."""
    if command not in (Command.SEND_ACTUALPOSITION, Command.SEND_ALL_VALUES_1):
        raise ProtocolError(f"{command!r} does not carry an actuator state")
    return Message.with_floats(command, state.address, destination,
                               (state.current, state.position, state.speed, state.torque))


def decode_state(msg: Message) -> ActuatorState:
    """Read SEND_ACTUALPOSITION (0x02) or SEND_ALL_VALUES_1 (0x15); ProtocolError if not finite."""
    _expect(msg, Command.SEND_ACTUALPOSITION, Command.SEND_ALL_VALUES_1)
    f = msg.floats()
    _finite(f, msg.name(), msg)
    return ActuatorState(msg.source, *f)


@dataclass(frozen=True)
class ActuatorStatus2:
    """SEND_ALL_VALUES_2 (0x16): PWM, optical position (deg), accelerometer x/y/z and temperature (raw uint16)."""

    address: int
    pwm: float
    optical_position: float
    accel: tuple[int, int, int]
    temperature: int


def encode_status2(s: ActuatorStatus2, destination: int = HOST) -> Message:
    """Pack 0x16: floats 0..1, then uint16 shorts 4..7 = accel x, y, z, temperature."""
    data = struct.pack("<ff4H", s.pwm, s.optical_position, *s.accel, s.temperature)
    return Message(Command.SEND_ALL_VALUES_2, s.address, destination, data)


def decode_status2(msg: Message) -> ActuatorStatus2:
    """Read 0x16."""
    _expect(msg, Command.SEND_ALL_VALUES_2)
    pwm, opt, ax, ay, az, temp = struct.unpack("<ff4H", msg.data)
    _finite((pwm, opt), msg.name(), msg)
    return ActuatorStatus2(msg.source, pwm, opt, (ax, ay, az), temp)


def encode_status3(address: int, values: Sequence[float], destination: int = HOST) -> Message:
    """SEND_ALL_VALUES_3 (0x17): four floats whose meaning the public sources do not give; kept raw."""
    return Message.with_floats(Command.SEND_ALL_VALUES_3, address, destination, values)


# -- position control ---------------------------------------------------------------------------
def position_command(destination: int, position_deg: float,
                     command: int = Command.GET_POSITION_COMMAND_ALL_VALUES) -> Message:
    """Position command (0x14, or 0x10): ``DataFloat[0]`` and ``[1]`` both the target in degrees."""
    if command not in (Command.GET_POSITION_COMMAND, Command.GET_POSITION_COMMAND_ALL_VALUES):
        raise ProtocolError(f"{command!r} is not a position command")
    if not math.isfinite(position_deg):
        raise ProtocolError(f"position command for 0x{destination:02X} is not finite: {position_deg}")
    return Message.with_floats(command, HOST, destination, (position_deg, position_deg))


def decode_position_command(msg: Message) -> float:
    """Target position (deg) of a 0x10 / 0x14 command; refuses slots that disagree or are not finite."""
    _expect(msg, Command.GET_POSITION_COMMAND, Command.GET_POSITION_COMMAND_ALL_VALUES)
    f = msg.floats()
    _finite(f[:2], msg.name(), msg)
    if struct.pack("<f", f[0]) != struct.pack("<f", f[1]):
        raise ProtocolError(f"position command to 0x{msg.destination:02X} carries two targets {f[0]} and {f[1]}")
    return f[0]


def encode_position_current(address: int, current: float, position_deg: float,
                            destination: int = HOST) -> Message:
    """SEND_POSITION_CURRENT (0x11), the reply to 0x10: floats current (A), position (deg)."""
    return Message.with_floats(Command.SEND_POSITION_CURRENT, address, destination, (current, position_deg))


# -- torque control -----------------------------------------------------------------------------
def pack_torque_params(kp: int, mode: int, damping: int) -> int:
    """``DataLong[3]`` of 0x200: ``Kp (u16) << 16 | control mode (u8) << 8 | damping (u8)``."""
    for name, v, hi in (("kp", kp, 0xFFFF), ("mode", mode, 0xFF), ("damping", damping, 0xFF)):
        if not isinstance(v, int) or not 0 <= v <= hi:
            raise ProtocolError(f"torque command {name} must be an integer in 0..{hi}, got {v!r}")
    return (kp << 16) | (mode << 8) | damping


def unpack_torque_params(value: int) -> tuple[int, int, int]:
    """Inverse of :func:`pack_torque_params`: (kp, mode, damping)."""
    return (value >> 16) & 0xFFFF, (value >> 8) & 0xFF, value & 0xFF


@dataclass(frozen=True)
class TorqueCommand:
    """0x200 payload: position (deg), torque (N m), Kp, control mode and damping."""

    position: float
    torque: float
    kp: int
    mode: int
    damping: int


def torque_command(destination: int, cmd: TorqueCommand) -> Message:
    """SEND_POSITION_AND_TORQUE_COMMAND (0x200): float[0] position, float[2] torque, DataLong[3] packed."""
    if not (math.isfinite(cmd.position) and math.isfinite(cmd.torque)):
        raise ProtocolError(f"torque command for 0x{destination:02X} is not finite: {cmd}")
    data = _TORQUE.pack(cmd.position, 0.0, cmd.torque, pack_torque_params(cmd.kp, cmd.mode, cmd.damping))
    return Message(Command.SEND_POSITION_AND_TORQUE_COMMAND, HOST, destination, data)


def decode_torque_command(msg: Message) -> TorqueCommand:
    """Read 0x200."""
    _expect(msg, Command.SEND_POSITION_AND_TORQUE_COMMAND)
    pos, _unused, tau, packed = _TORQUE.unpack(msg.data)
    _finite((pos, tau), msg.name(), msg)
    return TorqueCommand(pos, tau, *unpack_torque_params(packed))


def switch_mode_request(destination: int, mode: ControlMode) -> Message:
    """SWITCH_CONTROL_MODE_REQUEST (0x203): DataLong[0] = 1 torque, 0 position."""
    return Message.with_longs(Command.SWITCH_CONTROL_MODE_REQUEST, HOST, destination, (int(ControlMode(mode)),))


def decode_switch_mode_request(msg: Message) -> ControlMode:
    """Read 0x203; ProtocolError for a mode other than 0 or 1."""
    _expect(msg, Command.SWITCH_CONTROL_MODE_REQUEST)
    v = msg.longs()[0]
    try:
        return ControlMode(v)
    except ValueError:
        raise ProtocolError(f"control mode request to 0x{msg.destination:02X} asks for unknown mode {v}") from None


def switch_mode_reply(source: int, reply: ControlModeReply, destination: int = HOST) -> Message:
    """SWITCH_CONTROL_MODE_REPLY (0x204): 257 torque accepted, 1 position accepted, 0 refused."""
    return Message.with_longs(Command.SWITCH_CONTROL_MODE_REPLY, source, destination, (int(reply),))


def decode_switch_mode_reply(msg: Message) -> ControlModeReply:
    """Read 0x204."""
    _expect(msg, Command.SWITCH_CONTROL_MODE_REPLY)
    v = msg.longs()[0]
    try:
        return ControlModeReply(v)
    except ValueError:
        raise ProtocolError(f"control mode reply from 0x{msg.source:02X} holds unknown value {v}") from None


def torque_validation_request(destination: int) -> Message:
    """GET_TORQUE_VALIDATION_REQUEST (0x201), data zero."""
    return Message(Command.GET_TORQUE_VALIDATION_REQUEST, HOST, destination)


def torque_validation_reply(source: int, validated: bool, destination: int = HOST) -> Message:
    """SEND_TORQUE_VALIDATION (0x202): DataLong[0] = 1 when the actuator runs validated torque control."""
    return Message.with_longs(Command.SEND_TORQUE_VALIDATION, source, destination, (1 if validated else 0,))


def decode_torque_validation(msg: Message) -> bool:
    """Read 0x202."""
    _expect(msg, Command.SEND_TORQUE_VALIDATION)
    return msg.longs()[0] == 1


def torque_safety_config(destination: int, max_torque: float, safety_factor: float) -> Message:
    """SEND_TORQUE_CONFIG_SAFETY (0x208): float[0] max torque (N m), float[1] safety factor (1 = off)."""
    if not (math.isfinite(max_torque) and max_torque > 0 and math.isfinite(safety_factor) and safety_factor > 0):
        raise ProtocolError(f"torque safety config needs positive finite values, got {max_torque}, {safety_factor}")
    return Message.with_floats(Command.SEND_TORQUE_CONFIG_SAFETY, HOST, destination, (max_torque, safety_factor))


def decode_torque_safety_config(msg: Message) -> tuple[float, float]:
    """Read 0x208: (max torque N m, safety factor)."""
    _expect(msg, Command.SEND_TORQUE_CONFIG_SAFETY)
    f = msg.floats()
    _finite(f[:2], msg.name(), msg)
    return f[0], f[1]


def torque_config(command: int, destination: int, values: Sequence[float]) -> Message:
    """One of the torque configuration messages 0x209, 0x212..0x215 with up to four float parameters."""
    allowed = (Command.SEND_TORQUE_CONFIG_FILTERS, Command.SEND_TORQUE_CONFIG_CONTROL_LIMITS,
               Command.SEND_TORQUE_CONFIG_FEEDFORWARD_ADVANCED, Command.SEND_TORQUE_CONFIG_CONTROL_PARAM_1,
               Command.SEND_TORQUE_CONFIG_CONTROL_PARAM_2)
    if command not in allowed:
        raise ProtocolError(f"{command!r} is not a torque configuration message")
    return Message.with_floats(command, HOST, destination, values)


# -- faults and acknowledgements ----------------------------------------------------------------
def error_report(source: int, kind: ErrorKind, destination: int = HOST) -> Message:
    """REPORT_ERROR (0x30): DataLong[1] = the error kind."""
    return Message.with_longs(Command.REPORT_ERROR, source, destination, (0, int(ErrorKind(kind))))


def decode_error_report(msg: Message) -> ErrorKind:
    """Read 0x30; an unknown kind is a ProtocolError, not silently 'none'."""
    _expect(msg, Command.REPORT_ERROR)
    v = msg.longs()[1]
    try:
        return ErrorKind(v)
    except ValueError:
        raise ProtocolError(f"error report from 0x{msg.source:02X} holds unknown kind {v}") from None


def clear_fault(destination: int, kind: ErrorKind = ErrorKind.NONE) -> Message:
    """CLEAR_FAULT_FLAG (0x33): DataLong[1] = the kind to clear, 0 clears all."""
    return Message.with_longs(Command.CLEAR_FAULT_FLAG, HOST, destination, (0, int(ErrorKind(kind))))


def decode_clear_fault(msg: Message) -> ErrorKind:
    """Read 0x33."""
    _expect(msg, Command.CLEAR_FAULT_FLAG)
    v = msg.longs()[1]
    try:
        return ErrorKind(v)
    except ValueError:
        raise ProtocolError(f"clear-fault to 0x{msg.destination:02X} names unknown kind {v}") from None


def ack(source: int, acknowledged: int, destination: int = HOST) -> Message:
    """ACK (0x3F); DataLong[0] names the command acknowledged (so a host can match it)."""
    return Message.with_longs(Command.ACK, source, destination, (acknowledged & 0xFFFF,))


def nack(source: int, refused: int, destination: int = HOST) -> Message:
    """NACK (0x3E); DataLong[0] names the command refused."""
    return Message.with_longs(Command.NACK, source, destination, (refused & 0xFFFF,))


def decode_ack(msg: Message) -> tuple[bool, int]:
    """Read ACK / NACK: (acknowledged?, command id it refers to)."""
    _expect(msg, Command.ACK, Command.NACK)
    return msg.command == Command.ACK, msg.longs()[0]

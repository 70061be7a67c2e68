"""Golden-byte tests of the actuator message codec and its CAN FD framing (no ROS, no threads)."""
import math
import struct

import can
import pytest

from jaco_teach.kinova import protocol as p
from jaco_teach.kinova.link import (CanLink, LinkError, frame_to_message, message_to_frame)


def hx(s: str) -> bytes:
    return bytes.fromhex(s.replace(" ", ""))


ZERO16 = "00" * 16


def test_command_ids_match_reference():
    # A few ids spelled out in reference/jaco2.md; an off-by-one here would talk to the wrong register.
    assert p.Command.GET_ACTUALPOSITION == 0x01 and p.Command.SEND_ACTUALPOSITION == 0x02
    assert p.Command.GET_POSITION_COMMAND_ALL_VALUES == 0x14 and p.Command.SEND_ALL_VALUES_3 == 0x17
    assert p.Command.REPORT_ERROR == 0x30 and p.Command.CLEAR_FAULT_FLAG == 0x33
    assert p.Command.NACK == 0x3E and p.Command.ACK == 0x3F and p.Command.SET_PID_ADVANCED_PARAMETERS == 0x45
    assert p.Command.SEND_POSITION_AND_TORQUE_COMMAND == 0x200 and p.Command.SWITCH_CONTROL_MODE_REPLY == 0x204
    assert p.Command.SEND_TORQUE_CONFIG_SAFETY == 0x208 and p.Command.SEND_TORQUE_CONFIG_CONTROL_PARAM_2 == 0x215
    assert len({c.value for c in p.Command}) == len(list(p.Command)) == 43


def test_position_request_golden():
    m = p.position_request(0x12)
    assert m.to_bytes() == hx("01 00 00 12" + ZERO16)
    assert p.Message.from_bytes(m.to_bytes()) == m


def test_position_command_golden_and_roundtrip():
    m = p.position_command(0x10, 180.0)
    assert m.to_bytes() == hx("14 00 00 10  00 00 34 43  00 00 34 43" + "00" * 8)
    assert p.decode_position_command(m) == 180.0


def test_position_command_refuses_nan_and_mismatch():
    with pytest.raises(p.ProtocolError, match="not finite"):
        p.position_command(0x10, float("nan"))
    bad = p.Message.with_floats(p.Command.GET_POSITION_COMMAND_ALL_VALUES, 0, 0x10, (10.0, 11.0))
    with pytest.raises(p.ProtocolError, match="two targets"):
        p.decode_position_command(bad)


def test_state_reply_golden():
    s = p.ActuatorState(0x13, current=0.0, position=-1.0, speed=2.5, torque=90.0)
    m = p.encode_state(p.Command.SEND_ALL_VALUES_1, s)
    assert m.to_bytes() == hx("15 00 13 00  00 00 00 00  00 00 80 bf  00 00 20 40  00 00 b4 42")
    assert p.decode_state(m) == s
    with pytest.raises(p.ProtocolError, match="expected"):
        p.decode_state(p.position_request(0x10))
    nan = p.Message.with_floats(p.Command.SEND_ALL_VALUES_1, 0x10, 0, (0, float("nan"), 0, 0))
    with pytest.raises(p.ProtocolError, match="non-finite"):
        p.decode_state(nan)


def test_status2_shorts_layout():
    s = p.ActuatorStatus2(0x10, pwm=1.0, optical_position=0.0, accel=(1, 2, 0xFFFF), temperature=300)
    m = p.encode_status2(s)
    assert m.to_bytes() == hx("16 00 10 00  00 00 80 3f  00 00 00 00  01 00 02 00 ff ff 2c 01")
    assert m.shorts()[4:] == (1, 2, 0xFFFF, 300)
    assert p.decode_status2(m) == s


def test_torque_command_golden_packed_long():
    cmd = p.TorqueCommand(position=90.0, torque=2.5, kp=1500, mode=1, damping=20)
    m = p.torque_command(0x11, cmd)
    assert m.to_bytes() == hx("00 02 00 11  00 00 b4 42  00 00 00 00  00 00 20 40  14 01 dc 05")
    assert m.longs()[3] == 0x05DC0114 == (1500 << 16) | (1 << 8) | 20
    assert p.decode_torque_command(m) == cmd


@pytest.mark.parametrize("kp,mode,damp", [(-1, 0, 0), (0x10000, 0, 0), (0, 256, 0), (0, 0, 300), (1.5, 0, 0)])
def test_torque_params_out_of_range(kp, mode, damp):
    with pytest.raises(p.ProtocolError):
        p.pack_torque_params(kp, mode, damp)


def test_torque_params_roundtrip_extremes():
    for kp, mode, damp in [(0, 0, 0), (0xFFFF, 0xFF, 0xFF), (1750, 2, 20)]:
        assert p.unpack_torque_params(p.pack_torque_params(kp, mode, damp)) == (kp, mode, damp)


def test_switch_mode_golden():
    req = p.switch_mode_request(0x15, p.ControlMode.TORQUE)
    assert req.to_bytes() == hx("03 02 00 15  01 00 00 00" + "00" * 12)
    assert p.decode_switch_mode_request(req) == p.ControlMode.TORQUE
    rep = p.switch_mode_reply(0x12, p.ControlModeReply.TORQUE)
    assert rep.to_bytes() == hx("04 02 12 00  01 01 00 00" + "00" * 12)
    assert p.decode_switch_mode_reply(rep) == p.ControlModeReply.TORQUE
    assert p.decode_switch_mode_reply(p.switch_mode_reply(0x12, p.ControlModeReply.REFUSED)) == 0
    with pytest.raises(p.ProtocolError, match="unknown value 7"):
        p.decode_switch_mode_reply(p.Message.with_longs(p.Command.SWITCH_CONTROL_MODE_REPLY, 0x12, 0, (7,)))


def test_safety_config_golden():
    m = p.torque_safety_config(0x11, 80.0, 1.0)
    assert m.to_bytes() == hx("08 02 00 11  00 00 a0 42  00 00 80 3f" + "00" * 8)
    assert p.decode_torque_safety_config(m) == (80.0, 1.0)
    with pytest.raises(p.ProtocolError):
        p.torque_safety_config(0x11, -1.0, 1.0)


def test_error_report_clear_fault_ack_golden():
    e = p.error_report(0x12, p.ErrorKind.POSITION_LIMITATION)
    assert e.to_bytes() == hx("30 00 12 00  00 00 00 00  04 00 00 00" + "00" * 8)
    assert p.decode_error_report(e) == p.ErrorKind.POSITION_LIMITATION
    c = p.clear_fault(0x12)
    assert c.to_bytes() == hx("33 00 00 12" + ZERO16)
    assert p.decode_clear_fault(c) == p.ErrorKind.NONE
    a = p.ack(0x11, p.Command.SEND_TORQUE_CONFIG_SAFETY)
    assert a.to_bytes() == hx("3f 00 11 00  08 02 00 00" + "00" * 12)
    assert p.decode_ack(a) == (True, 0x208)
    assert p.decode_ack(p.nack(0x11, 0x203)) == (False, 0x203)


def test_message_validation():
    with pytest.raises(p.ProtocolError, match="16 bytes"):
        p.Message(1, 0, 0x10, b"\x00" * 15)
    with pytest.raises(p.ProtocolError, match="20 bytes"):
        p.Message.from_bytes(b"\x00" * 19)
    with pytest.raises(p.ProtocolError, match="uint8"):
        p.Message(1, 0, 256)
    with pytest.raises(p.ProtocolError, match="int16"):
        p.Message(0x8000, 0, 0)
    # negative int16 commands parse (the header says int16) even though none is defined
    m = p.Message.from_bytes(hx("ff ff 00 10" + ZERO16))
    assert m.command == -1 and m.name() == "0x-1"


def test_can_frame_golden():
    m = p.torque_command(0x11, p.TorqueCommand(0.0, 0.0, 1000, 0, 20))
    f = message_to_frame(m)
    assert f.arbitration_id == 0x02000011 and f.is_extended_id and f.is_fd
    assert bytes(f.data) == m.data and len(f.data) == 16
    assert frame_to_message(f) == m
    r = message_to_frame(p.encode_state(p.Command.SEND_ALL_VALUES_1, p.ActuatorState(0x15, 0, 1, 2, 3)))
    assert r.arbitration_id == 0x00151500


def test_can_frame_refusals():
    with pytest.raises(p.ProtocolError, match="29-bit"):
        message_to_frame(p.Message(0x2000, 0, 0x10))
    with pytest.raises(p.ProtocolError, match="standard-id"):
        frame_to_message(can.Message(arbitration_id=0x10, data=bytes(16), is_extended_id=False, is_fd=True))
    with pytest.raises(p.ProtocolError, match="carries 8 bytes"):
        frame_to_message(can.Message(arbitration_id=0x10010, data=bytes(8), is_extended_id=True))


@pytest.fixture
def bus_pair():
    # Below the rig on purpose: two bare buses of python-can's virtual interface, so these tests see
    # CanLink itself (filtering, malformed frames, error mapping) with no fake arm answering in between.
    a = can.Bus(interface="virtual", channel="test_kinova_protocol", fd=True)
    b = can.Bus(interface="virtual", channel="test_kinova_protocol", fd=True)
    yield a, b
    a.shutdown()
    b.shutdown()


def test_can_link_roundtrip_filters_and_skips_malformed(bus_pair):
    a, b = bus_pair
    host = CanLink(a, accept=[p.HOST])
    arm = CanLink(b, accept=p.JOINT_ADDRESSES)
    host.send(p.position_request(0x10))
    assert arm.recv(1.0) == p.position_request(0x10)
    # not for us, malformed, then a good one: recv skips to the good one
    b.send(can.Message(arbitration_id=0x00151516, data=bytes(16), is_extended_id=True, is_fd=True))
    b.send(can.Message(arbitration_id=0x00151500, data=bytes(3), is_extended_id=True))
    good = p.encode_state(p.Command.SEND_ALL_VALUES_1, p.ActuatorState(0x15, 0, 1, 2, 3))
    arm.send(good)
    assert host.recv(1.0) == good
    assert host.stats.malformed == 1 and host.stats.ignored == 1
    assert host.recv(0.01) is None


def test_can_link_errors_are_link_errors(bus_pair):
    a, _ = bus_pair
    host = CanLink(a)
    a.shutdown()
    with pytest.raises(LinkError, match="refused"):
        host.send(p.position_request(0x10))
    with pytest.raises(LinkError, match="receive failed"):
        host.recv(0.01)
    host.close()
    with pytest.raises(LinkError, match="closed"):
        host.send(p.position_request(0x10))


def test_float32_rounding_is_what_travels():
    m = p.position_command(0x10, 0.1)
    (f,) = struct.unpack_from("<f", m.data)
    assert p.decode_position_command(m) == f and math.isclose(f, 0.1, rel_tol=1e-7)

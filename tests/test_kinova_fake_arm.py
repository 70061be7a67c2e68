"""The fake arm as a protocol peer, driven message by message without a thread (fake-arm time only).

The arm is the one rig (``kinova.sim.SimArm``, lockstep): the fake arm on the rig's in-process bus and the
host's link to it. The rig's clock moves only when the host waits (``replies(host, timeout > 0)``), so
everywhere else the fake arm's time is exactly what ``run_for`` gives it.
"""
import itertools

import numpy as np
import pytest

from jaco_teach.kinova import protocol as p
from jaco_teach.kinova.settings import FakeArmConfig
from jaco_teach.kinova.sim import SimArm
from jaco_teach.robot.model import ArmModel

_ids = itertools.count()
MODEL = ArmModel.default()


@pytest.fixture
def arm():
    rig = SimArm(f"test_fake_arm_{next(_ids)}", FakeArmConfig(noise_position=0.0), driver_model=MODEL)
    host = rig.host_link()
    yield rig.fake, host
    rig.close()


def replies(host, timeout=0.0):
    """Every frame the host can read now. In lockstep a reply without latency is on the bus as soon as
    the fake arm handled the message; ``timeout`` > 0 lets that much simulated time pass first."""
    out = []
    while True:
        m = host.recv(timeout)
        if m is None:
            return out
        out.append(m)
        timeout = 0.0


def states(host):
    return {m.source: p.decode_state(m) for m in replies(host) if m.command in (0x02, 0x15)}


def enter_torque_mode(fake, host, joints=range(6), torque=None):
    """The handshake's essential part; then the given holding torques (default: the arm's own gravity)."""
    q = fake.snapshot()["q"]
    for j in joints:
        fake.deliver(p.torque_command(p.JOINT_ADDRESSES[j], p.TorqueCommand(q[j] * 180 / np.pi, 0.0, 1000, 1, 20)))
        fake.deliver(p.switch_mode_request(p.JOINT_ADDRESSES[j], p.ControlMode.TORQUE))
    tau = fake.plant.gravity() if torque is None else torque
    for j in joints:
        fake.deliver(p.torque_command(p.JOINT_ADDRESSES[j], p.TorqueCommand(0.0, float(tau[j]), 1000, 1, 20)))
    return [p.decode_switch_mode_reply(m) for m in replies(host) if m.command == 0x204]


def test_position_request_answers_every_joint(arm):
    fake, host = arm
    for a in p.JOINT_ADDRESSES:
        fake.deliver(p.position_request(a))
    s = states(host)
    assert sorted(s) == list(p.JOINT_ADDRESSES)
    q = np.deg2rad([s[a].position for a in p.JOINT_ADDRESSES])
    assert np.allclose(q, FakeArmConfig().initial_position, atol=1e-5)


def test_position_command_replies_all_values_and_tracks_within_speed_limit(arm):
    fake, host = arm
    q0 = fake.snapshot()["q"]
    fake.deliver(p.position_command(0x10, float(np.rad2deg(q0[0]) + 30.0)))
    assert [m.command for m in replies(host)] == [0x15, 0x16, 0x17]
    fake.run_for(0.5)
    moved = fake.snapshot()["q"][0] - q0[0]
    # 36 deg/s at most, after accelerating at 200 deg/s^2: well short of 18 deg in 0.5 s
    assert 0.1 < np.rad2deg(moved) <= 36 * 0.5
    fake.run_for(1.5)
    assert abs(np.rad2deg(fake.snapshot()["q"][0] - q0[0]) - 30.0) < 0.05


def test_torque_mode_refused_without_zero_check(arm):
    fake, host = arm
    fake.deliver(p.switch_mode_request(0x11, p.ControlMode.TORQUE))
    (m,) = replies(host)
    assert p.decode_switch_mode_reply(m) == p.ControlModeReply.REFUSED
    # a non-zero "check" does not count either
    fake.deliver(p.torque_command(0x11, p.TorqueCommand(0.0, 3.0, 1000, 1, 20)))
    fake.deliver(p.switch_mode_request(0x11, p.ControlMode.TORQUE))
    assert [p.decode_switch_mode_reply(m) for m in replies(host) if m.command == 0x204] == [0]
    assert not any(fake.snapshot()["torque_mode"])


def test_torque_mode_accepted_after_zero_check_and_holds_on_own_gravity(arm):
    fake, host = arm
    q0 = fake.snapshot()["q"]
    assert enter_torque_mode(fake, host) == [p.ControlModeReply.TORQUE] * 6
    assert all(fake.snapshot()["torque_mode"])
    for _ in range(10):  # keep feeding torque commands so the watchdog stays quiet
        fake.run_for(0.05)
        for j, a in enumerate(p.JOINT_ADDRESSES):
            fake.deliver(p.torque_command(a, p.TorqueCommand(0.0, float(fake.plant.gravity()[j]), 1000, 1, 20)))
    assert np.max(np.abs(np.rad2deg(fake.snapshot()["q"] - q0))) < 0.05


def test_uncalibrated_torque_sensor_refuses(arm):
    fake, host = arm
    fake.set_faults(torque_sensor_offset=[0, 0, 2.0, 0, 0, 0])
    assert enter_torque_mode(fake, host) == [257, 257, 0, 257, 257, 257]


def test_watchdog_returns_to_position_mode_and_holds(arm):
    fake, host = arm
    enter_torque_mode(fake, host)
    q0 = fake.snapshot()["q"]
    fake.run_for(0.15)
    assert all(fake.snapshot()["torque_mode"])
    fake.run_for(0.1)
    snap = fake.snapshot()
    assert not any(snap["torque_mode"])
    assert [e[3] for e in fake.log.mode_events if e[2] == "position"] == ["inactivity watchdog"] * 6
    fired = [e[0] for e in fake.log.mode_events if e[2] == "position"]
    assert all(0.2 <= t <= 0.21 for t in fired)
    fake.run_for(0.5)
    assert np.max(np.abs(np.rad2deg(fake.snapshot()["q"] - q0))) < 0.2


def test_hard_stop_reports_error_until_cleared(arm):
    fake, host = arm
    # joint 2 in torque mode with no holding torque: it falls onto its hard stop
    enter_torque_mode(fake, host, joints=[1], torque=np.zeros(6))
    for _ in range(60):
        fake.run_for(0.05)
        fake.deliver(p.torque_command(0x11, p.TorqueCommand(0.0, 0.0, 1000, 1, 20)))
        if fake.log.errors:
            break
    assert fake.log.errors and fake.log.errors[0][1:] == (1, p.ErrorKind.POSITION_LIMITATION)
    q = fake.snapshot()["q"][1]
    assert min(abs(q - MODEL.lower[1]), abs(q - MODEL.upper[1])) < 1e-9
    kinds = [p.decode_error_report(m) for m in replies(host) if m.command == 0x30]
    assert p.ErrorKind.POSITION_LIMITATION in kinds
    # faulted: motion commands are answered with the error again and not obeyed
    fake.deliver(p.position_command(0x11, 180.0))
    assert [m.command for m in replies(host)][0] == 0x30
    fake.deliver(p.clear_fault(0x11))
    assert [p.decode_ack(m) for m in replies(host)] == [(True, 0x33)]
    assert fake.snapshot()["fault"][1] == "NONE"


def test_position_command_beyond_hard_stop_refused(arm):
    fake, host = arm
    q0 = fake.snapshot()["q"]
    fake.deliver(p.position_command(0x12, float(np.rad2deg(MODEL.upper[2]) + 5.0)))
    assert p.ErrorKind.POSITION_LIMITATION in [p.decode_error_report(m) for m in replies(host) if m.command == 0x30]
    fake.run_for(0.3)
    assert fake.log.limit_violations == 1
    assert abs(fake.snapshot()["q"][2] - q0[2]) < 1e-6


def test_silent_arm_obeys_but_does_not_answer(arm):
    fake, host = arm
    fake.set_faults(silent=True)
    q0 = fake.snapshot()["q"]
    fake.deliver(p.position_command(0x10, float(np.rad2deg(q0[0]) + 5.0)))
    assert replies(host) == []
    fake.run_for(1.0)
    assert abs(np.rad2deg(fake.snapshot()["q"][0] - q0[0]) - 5.0) < 0.05
    fake.set_faults(silent=False, deaf=True)
    fake.deliver(p.position_command(0x10, float(np.rad2deg(q0[0]))))
    fake.run_for(1.0)
    assert abs(np.rad2deg(fake.snapshot()["q"][0] - q0[0]) - 5.0) < 0.05
    with pytest.raises(ValueError, match="unknown fault"):
        fake.set_faults(loud=True)


def test_drops_corruption_and_latency(arm):
    fake, host = arm
    fake.set_faults(drop_rate=0.5)
    for _ in range(200):
        fake.deliver(p.position_request(0x10))
    n = len(replies(host))
    assert 30 < n < 80  # half the requests lost, then half the replies (seeded)
    fake.set_faults(drop_rate=0.0, corrupt_rate=1.0)
    for _ in range(50):
        fake.deliver(p.position_request(0x10))
    got = replies(host)
    good = p.encode_state(p.Command.SEND_ACTUALPOSITION, p.ActuatorState(0x10, 0, 0, 0, 0))
    assert fake.log.corrupted == 50 and all(m.to_bytes() != good.to_bytes() for m in got)
    fake.set_faults(corrupt_rate=0.0, latency=0.02)
    fake.deliver(p.position_request(0x10))
    assert replies(host, 0.01) == []
    fake.run_for(0.021)
    assert [m.command for m in replies(host)] == [0x02]


def test_unknown_command_is_nacked(arm):
    fake, host = arm
    fake.deliver(p.Message(p.Command.PROGRAM_JOINT_ZERO, p.HOST, 0x13))
    assert [p.decode_ack(m) for m in replies(host)] == [(False, 0x26)]


def test_external_torque_moves_a_floating_arm(arm):
    fake, host = arm
    enter_torque_mode(fake, host)
    q0 = fake.snapshot()["q"]
    fake.set_external_torque([0, 0, 0, 0, 0, 0.3])  # below joint 6's break-away torque: stays
    fake.run_for(0.1)
    assert abs(fake.snapshot()["q"][5] - q0[5]) < 1e-9
    fake.set_external_torque([0, 0, 0, 0, 0, 1.5])
    fake.run_for(0.1)
    assert np.rad2deg(fake.snapshot()["q"][5] - q0[5]) > 1.0
    with pytest.raises(ValueError):
        fake.set_external_torque([np.nan] * 6)

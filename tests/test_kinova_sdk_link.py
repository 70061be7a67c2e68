"""The SDK link (Kinova's RS-485 pass-through via ctypes) through a real C ABI, and the driver over it.

A stand-in of Kinova's library is compiled from tests/sdk_stub/kinova_stub.c into a temporary folder;
it forwards every packet over a Unix socket to the fake arm running in ANOTHER process
(jaco_teach.kinova.fake_arm_server). Faults are injected on the arm's side through its control socket,
never by patching the link or the driver. No wall-clock asserts: outcomes are read off the arm's record.
"""
import ctypes
import logging
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

import waiting
import pytest

from jaco_teach.config import ConfigError
from jaco_teach.kinova import protocol as p
from jaco_teach.kinova.driver import Driver, DriverError, Mode
from jaco_teach.kinova.fake_arm_server import serving
from jaco_teach.kinova.link import LinkError
from jaco_teach.robot.model import ArmModel
from jaco_teach.kinova.sdk_link import (JOYSTICK_WARNING, ActivationRefused, DeviceNotFound, EthernetCommConfig,
                                        LibraryNotFound, RS485Message, SdkLink, SdkLinkConfig, SdkLinkError, inet_addr,
                                        load_sdk_link_config, message_to_struct, sdk_link_config_from_dict,
                                        struct_to_message)
from jaco_teach.kinova.settings import DriverConfig
from jaco_teach.kinova.trajectory import min_jerk_move

HERE = Path(__file__).resolve().parent
STUB_SRC = HERE / "sdk_stub" / "kinova_stub.c"
MODEL = ArmModel.default()
D = np.deg2rad


def wait_for(pred, timeout=5.0):
    return waiting.wait_for(pred, timeout)


# -- fixtures: the compiled stand-in library and the fake arm in another process ---------------------------
@pytest.fixture(scope="module")
def workdir():
    d = tempfile.mkdtemp(prefix="sdk")  # short: Unix socket paths are limited to 107 bytes
    yield Path(d)
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="module")
def stub_lib(workdir):
    gcc = shutil.which("gcc")
    assert gcc, "gcc is needed to build the stand-in of Kinova's library (Debian: build-essential)"
    out = workdir / "Kinova.API.CommLayerUbuntu.so"
    subprocess.run([gcc, "-shared", "-fPIC", "-O2", "-Wall", "-Werror", "-o", str(out), str(STUB_SRC)], check=True)
    return out


@pytest.fixture(scope="module")
def arm(workdir):
    sock, ctl = str(workdir / "arm.sock"), str(workdir / "arm.ctl")

    with serving(sock, ctl) as (proc, control):
        yield {"socket": sock, "control": control, "proc": proc}


@pytest.fixture
def env(arm, monkeypatch):
    monkeypatch.setenv("KINOVA_STUB_SOCKET", arm["socket"])
    monkeypatch.setenv("KINOVA_STUB_MODE", "ok")
    yield arm
    arm["control"].call("clear")


def cfg_for(lib, **kw):
    base = dict(library=str(lib), activation_settle=0.0)
    base.update(kw)
    return SdkLinkConfig(**base)


# -- layout of the C structures ---------------------------------------------------------------------------
def test_rs485_message_layout_matches_c(stub_lib):
    assert ctypes.sizeof(RS485Message) == 20
    offsets = {name: getattr(RS485Message, name).offset
               for name in ("Command", "SourceAddress", "DestinationAddress", "DataFloat", "DataLong", "DataShort")}
    assert offsets == {"Command": 0, "SourceAddress": 2, "DestinationAddress": 3, "DataFloat": 4, "DataLong": 4,
                       "DataShort": 4}
    c = ctypes.CDLL(str(stub_lib))
    assert c.KinovaStub_SizeofMessage() == 20
    assert c.KinovaStub_SizeofEthernetConfig() == ctypes.sizeof(EthernetCommConfig)
    # C writes the fields; the codec reads the same bytes
    m = RS485Message()
    c.KinovaStub_FillMessage(ctypes.byref(m))
    msg = struct_to_message(m)
    assert (msg.command, msg.source, msg.destination) == (-2, 0x12, 0x34)
    assert msg.floats()[0] == 1.5 and msg.longs()[1] == 0xA1B2C3D4 and msg.longs()[3] == 7
    assert msg.shorts()[4:6] == (0x0102, 0x0304)
    # and the codec's bytes land in the C fields
    out = RS485Message()
    message_to_struct(p.torque_command(0x13, p.TorqueCommand(181.5, -2.25, 1750, 1, 20)), out)
    assert (out.Command, out.SourceAddress, out.DestinationAddress) == (0x200, 0x00, 0x13)
    assert out.DataFloat[0] == 181.5 and out.DataFloat[2] == -2.25
    assert out.DataLong[3] == (1750 << 16) | (1 << 8) | 20


def test_config_validation_and_shipped_file():
    cfg = load_sdk_link_config()
    assert cfg.transport == "usb" and cfg.read_delay == pytest.approx(0.00125) and cfg.read_batch == 3
    assert load_sdk_link_config(transport="ethernet").transport == "ethernet"
    with pytest.raises(ConfigError, match="transport"):
        sdk_link_config_from_dict({"transport": "serial"})
    with pytest.raises(ConfigError, match="robot_ip"):
        sdk_link_config_from_dict({"ethernet": {"robot_ip": "192.168.100"}})
    with pytest.raises(ConfigError, match="robot_port"):
        sdk_link_config_from_dict({"ethernet": {"robot_port": 70000}})
    with pytest.raises(ConfigError, match="unknown key"):
        sdk_link_config_from_dict({"read_delay": 1.25})
    assert inet_addr("192.168.100.11") == struct.unpack("=I", socket.inet_aton("192.168.100.11"))[0]


# -- start-up says what is missing --------------------------------------------------------------------
def test_library_not_found_says_where_it_looked(workdir):
    a, b = workdir / "nolib_a", workdir / "nolib_b"
    with pytest.raises(LibraryNotFound) as ei:
        SdkLink.open(SdkLinkConfig(search_dirs=(str(a), str(b))))
    text = str(ei.value)
    for d in (a, b):
        assert f"{d}/Kinova.API.CommLayerUbuntu.so" in text
    assert "USBCommLayerUbuntu.so" in text and "docs/real_arm.md" in text
    with pytest.raises(LibraryNotFound, match="EthCommLayerUbuntu.so"):
        SdkLink.open(SdkLinkConfig(transport="ethernet", search_dirs=(str(a),)))
    # a library that loads but is not the communication layer
    empty = workdir / "libempty.so"
    src = workdir / "empty.c"
    src.write_text("int kinova_stub_nothing_here = 0;\n")
    subprocess.run(["gcc", "-shared", "-fPIC", "-o", str(empty), str(src)], check=True)
    with pytest.raises(LibraryNotFound, match="does not export InitCommunication, OpenRS485_Activate"):
        SdkLink.open(SdkLinkConfig(library=str(empty)))


def test_no_device_and_refused_activation(stub_lib, env, monkeypatch, caplog):
    caplog.set_level(logging.WARNING, logger="jaco_teach.kinova.sdk.link")

    def said():
        return [r.getMessage() for r in caplog.records if r.name == "jaco_teach.kinova.sdk.link"]
    monkeypatch.setenv("KINOVA_STUB_MODE", "no_device")
    with pytest.raises(DeviceNotFound, match=r"InitCommunication returned 1015 \(ERROR_NO_DEVICE_FOUND\).*udev"):
        SdkLink.open(cfg_for(stub_lib))
    assert said() == []  # nothing activated, nothing to warn about
    monkeypatch.setenv("KINOVA_STUB_MODE", "ok")
    monkeypatch.setenv("KINOVA_STUB_SOCKET", str(Path(env["socket"]).parent / "no_arm_here.sock"))
    with pytest.raises(DeviceNotFound, match="1015"):
        SdkLink.open(cfg_for(stub_lib))
    monkeypatch.setenv("KINOVA_STUB_SOCKET", env["socket"])
    monkeypatch.setenv("KINOVA_STUB_MODE", "refuse_activation")
    with pytest.raises(ActivationRefused, match=r"OpenRS485_Activate returned 1021.*refused RS-485 mode"):
        SdkLink.open(cfg_for(stub_lib))
    assert said() == [JOYSTICK_WARNING] and "joystick" in said()[0] and "reboot" in said()[0]
    # after a refusal the library is free again
    monkeypatch.setenv("KINOVA_STUB_MODE", "ok")
    link = SdkLink.open(cfg_for(stub_lib))
    try:
        with pytest.raises(SdkLinkError, match="already open in this process"):
            SdkLink.open(cfg_for(stub_lib))
    finally:
        link.close()


# -- messages through the ABI ------------------------------------------------------------------------
def collect(link, n, timeout=2.0):
    got = []
    end = time.monotonic() + timeout
    while len(got) < n and time.monotonic() < end:
        m = link.recv(0.05)
        if m is not None:
            got.append(m)
    return got


def test_messages_travel_in_packets_of_at_most_three(stub_lib, env):
    ctl = env["control"]
    before = ctl.call("link")["packets"]
    link = SdkLink.open(cfg_for(stub_lib))
    try:
        for a in p.JOINT_ADDRESSES:
            link.send(p.position_request(a))
        replies = collect(link, 6)
        truth = np.array(ctl.call("snapshot")["q"])
        states = sorted((p.decode_state(m) for m in replies), key=lambda s: s.address)
        assert [s.address for s in states] == list(p.JOINT_ADDRESSES)
        assert all(m.destination == p.HOST and m.command == p.Command.SEND_ACTUALPOSITION for m in replies)
        assert np.allclose(D([s.position for s in states]), truth, atol=D(0.05))
        # seven messages: two full USB packets at once, the seventh when the reader polls
        for a in p.JOINT_ADDRESSES + (p.JOINT_ADDRESSES[0],):
            link.send(p.position_request(a))
        assert link.stats.packets == 4
        assert len(collect(link, 7)) == 7
        assert link.stats.packets == 5 and link.stats.sent == 13
    finally:
        link.close()
    after = ctl.call("link")["packets"]
    grew = {k: after.get(k, 0) - before.get(k, 0) for k in after}
    assert grew.get("3") == 4 and grew.get("1") == 1 and set(after) <= {"1", "2", "3"}


def test_ethernet_symbols_and_config_cross_the_abi(stub_lib, env):
    eth = {"local_ip": "10.1.2.3", "subnet_mask": "255.255.0.0", "robot_ip": "10.1.200.201",
           "local_cmd_port": 25115, "local_bcast_port": 25125, "robot_port": 55001, "rx_timeout_ms": 750}
    cfg = sdk_link_config_from_dict({"transport": "ethernet", "library": str(stub_lib), "activation_settle": 0,
                                     "ethernet": eth})
    link = SdkLink.open(cfg)
    try:
        seen = EthernetCommConfig()
        assert ctypes.CDLL(str(stub_lib)).KinovaStub_LastEthernetConfig(ctypes.byref(seen)) == 1
        assert struct.pack("=I", seen.robotIpAddress) == socket.inet_aton("10.1.200.201")  # network order
        assert seen.localIpAddress == inet_addr("10.1.2.3") and seen.subnetMask == inet_addr("255.255.0.0")
        assert (seen.localCmdport, seen.localBcastPort, seen.robotPort, seen.rxTimeOutInMs) == (25115, 25125, 55001, 750)
        link.send(p.position_request(0x12))
        (reply,) = collect(link, 1)
        assert reply.source == 0x12 and reply.command == p.Command.SEND_ACTUALPOSITION
    finally:
        link.close()


def test_first_contact_probe_command(stub_lib, env, monkeypatch):
    cmd = [sys.executable, "-m", "jaco_teach.kinova.sdk_link", "--library", str(stub_lib)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    truth = np.rad2deg(env["control"].call("snapshot")["q"])
    lines = [ln for ln in r.stdout.splitlines() if ln.startswith("joint ")]
    assert len(lines) == 6 and "joystick" in r.stderr
    shown = [float(ln.split(":")[1].split("deg")[0]) for ln in lines]
    assert np.allclose(shown, truth, atol=0.05)
    monkeypatch.setenv("KINOVA_STUB_MODE", "no_device")
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "1015 (ERROR_NO_DEVICE_FOUND)" in r.stderr


class _ScriptedLibrary:
    """A Python stand-in for the bound library functions, on a simulated clock (no C, no process):
    checks the order of calls of the burst-write / wait / read pattern in simulated time."""

    def __init__(self, clock):
        self.clock = clock
        self.calls = []
        self.replies = []
        self.path = "scripted"

    def write(self, arr, n, sent):
        self.calls.append(("write", self.clock(), n))
        for i in range(n):
            m = struct_to_message(arr[i])
            self.replies.append(p.encode_state(p.Command.SEND_ACTUALPOSITION,
                                               p.ActuatorState(m.destination, 0.0, 180.0, 0.0, 0.0)))
        sent._obj.value = n
        return 1

    def read(self, arr, n, got):
        self.calls.append(("read", self.clock(), n))
        k = min(n, len(self.replies))
        for i in range(k):
            message_to_struct(self.replies.pop(0), arr[i])
        got._obj.value = k
        return 1

    def close(self):
        return 1


def test_recv_waits_out_the_read_delay_after_a_burst():
    now = [100.0]
    lib = _ScriptedLibrary(lambda: now[0])
    link = SdkLink(lib, SdkLinkConfig(), clock=lambda: now[0], sleep=lambda dt: now.__setitem__(0, now[0] + dt))
    for a in p.JOINT_ADDRESSES[:4]:
        link.send(p.position_request(a))
    assert [c[0] for c in lib.calls] == ["write"]  # the first full packet went out at once
    first = link.recv(0.01)
    assert first.source == 0x10
    kinds = [c[0] for c in lib.calls]
    assert kinds[:2] == ["write", "write"] and lib.calls[1][2] == 1  # the partial packet, at the recv
    first_read = next(c for c in lib.calls if c[0] == "read")
    assert first_read[1] - lib.calls[1][1] >= 0.00125 - 1e-12 and first_read[2] == 3
    assert [link.recv(0.01).source for _ in range(3)] == [0x11, 0x12, 0x13]
    n_reads = sum(c[0] == "read" for c in lib.calls)
    assert link.recv(0.01) is None  # nothing more: polls every 0.5 ms until the timeout, in simulated time
    polls = sum(c[0] == "read" for c in lib.calls) - n_reads
    assert 15 <= polls <= 22
    link.close()
    with pytest.raises(LinkError, match="closed"):
        link.send(p.position_request(0x10))


# -- the driver over the SDK link --------------------------------------------------------------------
# The real-arm path: the driver on the wall clock, the fake arm in another process behind the library
# stand-in. It cannot run in lockstep, so these are wall-clock smoke tests with generous margins
# (tests/rostest/wall_clock_driver.yaml); the driver's behaviour is tested on simulated time in
# test_kinova_driver.py and test_kinova_lockstep.py, and its timing in bench/bench_driver.py.
def _wall_clock_config() -> DriverConfig:
    from jaco_teach.kinova.settings import load_driver_config
    return load_driver_config(str(Path(__file__).parent / "rostest" / "wall_clock_driver.yaml"))


WALL = _wall_clock_config()


@pytest.fixture
def rig(stub_lib, env):
    link = SdkLink.open(cfg_for(stub_lib))
    drv = Driver(link, MODEL, WALL)
    try:
        drv.connect()
        drv.start()
        yield env["control"], drv
    finally:
        drv.close()
        link.close()


def small_move(drv, delta_deg):
    q0 = drv.joint_state().q
    return min_jerk_move(q0, q0 + D(delta_deg), MODEL.max_velocity * 0.7)


def arm_time(ctl):
    return ctl.call("snapshot")["time"]


def test_driver_connects_and_streams_joint_states(rig):
    ctl, drv = rig
    t0 = arm_time(ctl)
    wait_for(lambda: arm_time(ctl) - t0 > 0.3)
    truth = np.array(ctl.call("snapshot")["q"])
    assert np.allclose(drv.joint_state().q, truth, atol=D(0.5))
    st = drv.status()
    assert st.mode == Mode.HOLD and st.link_ok and st.cycles > 10
    assert ctl.call("log")["by_command"].get(str(int(p.Command.GET_POSITION_COMMAND_ALL_VALUES)), 0) > 60


def test_driver_executes_a_trajectory_within_tolerance(rig):
    ctl, drv = rig
    jt = small_move(drv, [8, -6, 6, 10, -10, 12])
    res = drv.execute(jt)
    assert res.ok, res.error
    assert res.max_tracking_error < WALL.tracking_tolerance
    truth = np.array(ctl.call("snapshot")["q"])
    assert np.max(np.abs(truth - jt.q[-1])) < D(1.0)
    assert ctl.call("log")["limit_violations"] == 0


def test_driver_demonstration_handshake_floats_and_records(rig):
    # Wall clock across two processes: only what holds on a busy host is checked here. That the arm floats
    # without sagging is checked on simulated time (test_kinova_driver.py::test_demonstration_floats_records_
    # and_stops): here a stalled host may starve the torque stream, and the actuators' watchdog then rightly
    # returns them to position mode.
    ctl, drv = rig
    # the arm is shared with the tests before (one server per module): on a busy host it may still be
    # settling from their moves, and an actuator refuses torque mode while its joint moves
    assert wait_for(lambda: np.max(np.abs(ctl.call("snapshot")["qd"])) < D(0.2), 30.0)
    drv.start_demonstration()
    assert drv.status().mode == Mode.DEMONSTRATION
    assert all(ctl.call("snapshot")["torque_mode"])
    t0 = arm_time(ctl)
    q0 = np.array(ctl.call("snapshot")["q"])
    ctl.call("external_torque", tau=[2.5, 0, 0, 0, 0, 0])  # a hand turns joint 1
    wait_for(lambda: arm_time(ctl) - t0 > 0.5)
    ctl.call("external_torque", tau=[0] * 6)
    q1 = np.array(ctl.call("snapshot")["q"])
    rec = drv.stop_demonstration()
    assert drv.status().mode == Mode.HOLD
    # every actuator back in position mode: at once when it confirmed the switch, otherwise by its own
    # watchdog (the driver says so in its message)
    assert wait_for(lambda: not any(ctl.call("snapshot")["torque_mode"]), 10.0), drv.status().message
    assert len(rec.t) >= 2 and np.all(np.isfinite(rec.q))
    # The hand moved the floating joint: judged on the arm's own truth over 0.5 s of its time, not on the
    # driver's recording, whose last sample is as old as a starved host made it (CI beside two CPU hogs
    # recorded 0.36 deg). Unless the arm's watchdog ended torque mode meanwhile (a stalled torque stream).
    watchdog = any("watchdog" in e[3] and float(e[0]) >= t0 for e in ctl.call("log")["mode_events"])
    if not watchdog:
        assert np.rad2deg(q1[0] - q0[0]) > 1.0, (q0, q1)


def test_driver_refused_torque_mode_says_why(rig):
    ctl, drv = rig
    assert wait_for(lambda: np.max(np.abs(ctl.call("snapshot")["qd"])) < D(0.2), 30.0)  # as above
    ctl.call("set_faults", faults={"torque_sensor_offset": [0, 0, 2.0, 0, 0, 0]})
    with pytest.raises(DriverError, match=r"joint 3 \(0x12\) refused torque mode \(reply 0\)"):
        drv.start_demonstration()
    assert drv.status().mode == Mode.HOLD
    assert not any(ctl.call("snapshot")["torque_mode"])


def test_driver_detects_a_silent_arm_and_recovers(rig):
    ctl, drv = rig
    jt = small_move(drv, [25, 0, 0, 0, 0, 0])
    results = []
    th = threading.Thread(target=lambda: results.append(drv.execute(jt)))
    th.start()
    assert wait_for(lambda: ctl.call("snapshot")["qd"][0] > D(10))
    t_silent = arm_time(ctl)
    ctl.call("set_faults", faults={"silent": True})
    th.join(10.0)
    res = results[0]
    assert not res.ok and "no feedback" in res.error
    assert drv.status().mode == Mode.LOST and not drv.status().link_ok
    # the arm comes to rest, and no command moved its target later than a few cycles after the silence
    # (t_silent is read before the control request that silences the arm: allow its round trip)
    assert wait_for(lambda: np.max(np.abs(ctl.call("snapshot")["qd"])) < 1e-3)
    lg = ctl.call("log")
    assert lg["last_target_change_t"] - t_silent <= WALL.silent_cycles * WALL.period + 0.1
    ctl.call("set_faults", faults={"silent": False})
    assert wait_for(lambda: drv.status().mode == Mode.HOLD)
    assert drv.status().link_ok and "restored" in drv.status().message


def test_driver_reports_a_pulled_cable(rig):
    ctl, drv = rig
    ctl.call("unplug")
    assert wait_for(lambda: drv.status().mode == Mode.LOST)
    st = drv.status()
    assert not st.link_ok and "link error" in st.message and "1007 (ERROR_JACO_CONNECTION)" in st.message
    with pytest.raises(DriverError, match="lost mode"):
        drv.home()


# -- the rostest: the driver node with ~link: sdk ------------------------------------------------------
def test_sdk_driver_rostest(stub_lib, env, workdir):
    from rostest_support import rostest_available, run_rostest

    if not rostest_available():
        pytest.skip("rostest or the built package is not on the path (run through ./run.sh after make build)")
    yaml_path = workdir / "sdk_link_test.yaml"
    yaml_path.write_text(f"library: {stub_lib}\nactivation_settle: 0.0\n")
    out = run_rostest("sdk_driver.test", timeout=200,
                      args={"sdk_config": str(yaml_path), "control": str(Path(env["socket"]).parent / "arm.ctl")})
    assert "* TESTS: 4" in out and "* FAILURES: 0" in out, out[-3000:]


# -- hardware tier, opt-in: JACO_TEACH_SDK_ARM=1 with a real Jaco2 connected (reads only, nothing moves) ----
@pytest.mark.skipif(not os.environ.get("JACO_TEACH_SDK_ARM"), reason="opt-in: set JACO_TEACH_SDK_ARM=1 with a "
                                                                      "real arm on the link of config/sdk_link.yaml")
def test_real_arm_answers_position_requests():
    from jaco_teach.kinova.sdk_link import probe

    link = SdkLink.open(load_sdk_link_config(os.environ.get("JACO_TEACH_SDK_CONFIG") or None))
    try:
        states = probe(link, timeout=1.0)
    finally:
        link.close()
    assert sorted(states) == list(p.JOINT_ADDRESSES), f"answered: {sorted(states)}"
    q = D([states[a].position for a in p.JOINT_ADDRESSES])
    assert np.all(q[1:3] >= MODEL.lower[1:3]) and np.all(q[1:3] <= MODEL.upper[1:3])

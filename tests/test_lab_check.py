"""scripts/lab_check's checks (study/lab_checks.py), ROS-free: each injected fault (wrong ROS_IP,
ROS_HOSTNAME over ROS_IP, a blocked port, a node advertising loopback, a skewed clock) is reported with
its fix, and a healthy lab passes."""
from __future__ import annotations

import socket
import time

import pytest

from jaco_teach.config import ConfigError
from jaco_teach.config import read_section
from jaco_teach.study.lab_checks import (LabCheckSettings, check_clock, check_names, check_ports,
                                         load_lab_check_settings, measure, offset_and_delay, tcp_connect)
from jaco_teach.study.lab_settings import LabNetworkSettings

MINE = ["127.0.0.1", "192.168.10.2"]
HOSTS = {"robot-pc": ["192.168.10.1"], "display": ["192.168.10.2"]}
REV = {"192.168.10.1": "robot-pc", "192.168.10.2": "display"}
GOOD = {"ROS_MASTER_URI": "http://192.168.10.1:11311", "ROS_IP": "192.168.10.2"}


def names(env, mine=MINE, hosts=HOSTS, rev=REV):
    return check_names(env, mine, lambda n: hosts.get(n, []), lambda ip: rev.get(ip, ""))


def failed(findings):
    return [f for f in findings if not f.ok]


def test_a_healthy_display_machine_passes():
    assert not failed(names(GOOD))
    assert not failed(names({"ROS_MASTER_URI": "http://robot-pc:11311", "ROS_HOSTNAME": "display"}))


def test_wrong_ros_ip_is_reported_with_the_fix():
    bad = failed(names(dict(GOOD, ROS_IP="192.168.10.7")))
    assert len(bad) == 1
    assert "not an address of this machine" in bad[0].what and "192.168.10.2" in bad[0].what
    assert "export ROS_IP=" in bad[0].fix


def test_ros_hostname_winning_over_ros_ip_is_reported():
    bad = failed(names(dict(GOOD, ROS_HOSTNAME="127.0.0.1")))
    assert any("ROS uses ROS_HOSTNAME" in f.what and "unset" in f.fix for f in bad)
    assert any("loopback" in f.what and "no other machine" in f.what for f in bad)


def test_unset_names_and_master_are_reported():
    bad = failed(names({}))
    assert any("neither ROS_IP nor ROS_HOSTNAME" in f.what for f in bad)
    assert any("ROS_MASTER_URI" in f.what and "export ROS_MASTER_URI" in f.fix for f in bad)


def test_a_name_that_does_not_resolve_back_is_reported():
    bad = failed(names({"ROS_MASTER_URI": "http://robot-pc:11311", "ROS_HOSTNAME": "display"}, rev={}))
    assert len(bad) == 1 and "reverse name" in bad[0].what and "/etc/hosts" in bad[0].fix
    bad = failed(names({"ROS_MASTER_URI": "http://robot-pc:11311", "ROS_HOSTNAME": "robot-pc"}))
    assert len(bad) == 1 and "not to this machine" in bad[0].what
    bad = failed(names({"ROS_MASTER_URI": "http://nowhere:11311", "ROS_IP": "192.168.10.2"}))
    assert len(bad) == 1 and "does not resolve" in bad[0].what


def test_a_blocked_port_is_reported_with_the_firewall_fix():
    def connect(host, port):
        if port == 40001:
            raise ConnectionRefusedError(111, "Connection refused")
        if port == 40002:
            raise socket.timeout(110, "timed out")
    eps = [("master", "192.168.10.1", 11311), ("node /teach XML-RPC", "192.168.10.1", 40001),
           ("service /teach/submit_feedback TCPROS", "192.168.10.1", 40002)]
    found = check_ports(eps, connect, here_is_remote=True)
    assert [f.ok for f in found] == [True, False, False]
    assert "Connection refused" in found[1].what and "open TCP port 40001" in found[1].fix
    assert "timed out" in found[2].what and "firewall" in found[2].fix


def test_a_node_advertising_loopback_is_reported_from_another_machine():
    found = check_ports([("node /rosout XML-RPC", "127.0.0.1", 40100)], lambda h, p: None, here_is_remote=True)
    assert not found[0].ok and "loopback" in found[0].what and "ROS_IP" in found[0].fix
    assert check_ports([("node /rosout XML-RPC", "127.0.0.1", 40100)], lambda h, p: None,
                       here_is_remote=False)[0].ok


def test_real_tcp_ports_open_and_closed():
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(1)
    open_port = srv.getsockname()[1]
    closed = socket.socket()
    closed.bind(("127.0.0.1", 0))
    closed_port = closed.getsockname()[1]
    closed.close()                     # nothing listens there now
    try:
        found = check_ports([("open", "127.0.0.1", open_port), ("closed", "127.0.0.1", closed_port)],
                            tcp_connect(2.0), here_is_remote=False)
    finally:
        srv.close()
    assert found[0].ok and not found[1].ok and "refused" in found[1].what.lower()


class Server:
    """A wall-time service's handler whose clock is this process' clock plus an injected skew."""

    def __init__(self, skew: float) -> None:
        self.skew = skew

    def __call__(self):
        t1 = time.time() + self.skew
        return t1, time.time() + self.skew


@pytest.mark.parametrize("skew_ms", [-50.0, 25.0])
def test_a_skewed_clock_is_reported_with_the_chrony_fix(skew_ms):
    samples = measure(Server(skew_ms / 1e3), 9, time.time)
    f = check_clock(samples, 10.0, "/teach/wall_time")
    assert not f.ok and "over the 10 ms limit" in f.what and "chrony" in f.fix
    offset, _ = min((offset_and_delay(s) for s in samples), key=lambda od: od[1])
    assert abs(offset * 1e3 - skew_ms) < 5.0


def test_an_unskewed_clock_passes():
    f = check_clock(measure(Server(0.0), 9, time.time), 10.0, "/teach/wall_time")
    assert f.ok, f.what


def test_offset_formula_and_shortest_round_trip_wins():
    # server 0.1 s ahead; 0.02 s each way
    assert offset_and_delay((0.0, 0.12, 0.12, 0.04)) == pytest.approx((0.1, 0.04))
    # a sample delayed one way only (queueing) biases the offset; the quick one is used
    f = check_clock([(0.0, 0.5, 0.5, 0.52), (1.0, 1.01, 1.01, 1.02)], 10.0, "peer")
    assert f.ok and "round trip 20.00 ms" in f.what
    assert not check_clock([], 10.0, "peer").ok


def test_settings_are_validated():
    assert load_lab_check_settings() == LabCheckSettings()
    with pytest.raises(ConfigError, match="max_clock_offset_ms"):
        read_section(LabNetworkSettings, {"lab_check": {"max_clock_offset_ms": 0}}, "lab_network.yaml")
    with pytest.raises(ConfigError, match="samples"):
        read_section(LabNetworkSettings, {"lab_check": {"samples": 3}}, "lab_network.yaml")

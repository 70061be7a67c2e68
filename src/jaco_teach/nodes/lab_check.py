"""scripts/lab_check: from one machine of the lab, check names, ports and clocks (docs/lab_network.md).

Gathers what the ROS-free checks (study/lab_checks.py) need: the environment, this machine's
addresses, the master's nodes and services (their XML-RPC and TCPROS ports) and clock samples from
the teach node's ``wall_time`` service; prints one line per check with the fix for each failure.
Exit status 0 when everything passed, 1 otherwise.

    ./run.sh scripts/lab_check                 # on each machine, with its ROS_MASTER_URI / ROS_IP
    ./run.sh scripts/lab_check --time-service /teach/wall_time --samples 20
"""
from __future__ import annotations

import argparse
import os
import socket
import subprocess
import sys
import time
from typing import List, Optional, Sequence
from urllib.parse import urlparse

from jaco_teach.study.lab_checks import (Finding, check_clock, check_names, check_ports, load_lab_check_settings,
                                         measure, tcp_connect)


def local_addresses() -> List[str]:
    """This machine's IP addresses (``ip -o addr``; the host name's addresses when ip is missing)."""
    try:
        out = subprocess.run(["ip", "-o", "addr", "show"], capture_output=True, text=True, timeout=5).stdout
        addrs = [line.split()[3].split("/")[0] for line in out.splitlines() if len(line.split()) > 3]
        if addrs:
            return addrs
    except (OSError, subprocess.SubprocessError):
        pass
    return sorted({a[4][0] for a in socket.getaddrinfo(socket.gethostname(), None)} | {"127.0.0.1"})


def resolve(name: str) -> List[str]:
    try:
        return sorted({a[4][0] for a in socket.getaddrinfo(name, None)})
    except OSError:
        return []


def reverse(ip: str) -> str:
    try:
        return socket.gethostbyaddr(ip)[0]
    except OSError:
        return ""


def endpoints(master_uri: str) -> List[tuple]:
    """The master, every node's XML-RPC server and every service's TCPROS port, from the master."""
    import rosgraph
    m = urlparse(master_uri)
    out = [("master", m.hostname or "", int(m.port or 11311))]
    master = rosgraph.Master("/lab_check")
    pubs, subs, srvs = master.getSystemState()
    nodes = sorted({n for _, ns in list(pubs) + list(subs) + list(srvs) for n in ns})
    for n in nodes:
        try:
            u = urlparse(master.lookupNode(n))
            out.append((f"node {n} XML-RPC", u.hostname or "", int(u.port or 0)))
        except Exception:       # a node that went away between the two calls
            continue
    by_port: dict = {}                  # a node serves all its services on one TCPROS port
    for name, providers in srvs:
        try:
            u = urlparse(master.lookupService(name))
        except Exception:
            continue
        key = (u.hostname or "", int(u.port or 0))
        by_port.setdefault(key, (providers[0] if providers else "?", []))[1].append(name)
    for (host, port), (node, names) in sorted(by_port.items()):
        out.append((f"node {node} TCPROS ({len(names)} services)", host, port))
    return out


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(description="Check the lab network from this machine (docs/lab_network.md).")
    ap.add_argument("--time-service", default="/teach/wall_time", help="WallTime service to compare clocks with")
    ap.add_argument("--samples", type=int, default=0, help="clock round trips (0 = config/lab_network.yaml)")
    ap.add_argument("--config", default=None, help="lab_network YAML (default config/lab_network.yaml)")
    a = ap.parse_args(argv)
    cfg = load_lab_check_settings(a.config)
    env = {k: os.environ.get(k, "") for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOSTNAME")}
    mine = local_addresses()
    findings: List[Finding] = check_names(env, mine, resolve, reverse)
    master_host = urlparse(env["ROS_MASTER_URI"]).hostname or ""
    try:
        eps = endpoints(env["ROS_MASTER_URI"])
    except Exception as exc:
        findings.append(Finding(False, f"the master at {env['ROS_MASTER_URI']} does not answer ({exc})",
                                "start it on the robot PC (robot_pc.launch), open its port in the firewall, "
                                "check ROS_MASTER_URI"))
        eps = []
    if eps:
        here_remote = master_host not in mine and master_host not in ("localhost",)
        findings += check_ports(eps, tcp_connect(cfg.connect_timeout), here_is_remote=here_remote)
        findings.append(_clock(a.time_service, a.samples or cfg.clock_samples, cfg.max_clock_offset_ms))
    for f in findings:
        print(f.line())
    bad = [f for f in findings if not f.ok]
    print(f"lab_check: {len(findings) - len(bad)} passed, {len(bad)} failed")
    return 1 if bad else 0


def _clock(service: str, n: int, max_ms: float) -> Finding:
    import rospy
    from jaco_teach.srv import WallTime
    rospy.init_node("lab_check", anonymous=True, disable_signals=True)
    from jaco_teach.ros.log_bridge import install
    install()     # the core's logging reaches rosout
    try:
        rospy.wait_for_service(service, timeout=5.0)
        proxy = rospy.ServiceProxy(service, WallTime, persistent=True)
    except rospy.ROSException as exc:
        return Finding(False, f"clock: {service} not available ({exc})",
                       "start the teach node on the robot PC (it serves ~wall_time), then check again")

    def call():
        r = proxy()
        return r.receive_time, r.send_time
    try:
        return check_clock(measure(call, n, time.time), max_ms, service)
    finally:
        proxy.close()


if __name__ == "__main__":
    sys.exit(main())

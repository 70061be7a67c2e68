"""The checks of scripts/lab_check (docs/lab_network.md), ROS-free: every look-up, connection and clock
is passed in, so each fault can be injected in a test. The ROS side (nodes/lab_check.py) gathers the
environment, the master's node and service list and the clock samples, and prints the findings.

Each check returns :class:`Finding` objects: ``ok``, what was checked, and for a failure the fix in
one sentence.
"""
from __future__ import annotations

import ipaddress
import socket
from dataclasses import dataclass
from typing import Callable, Iterable, List, Mapping, Optional, Sequence, Tuple
from urllib.parse import urlparse

from .lab_settings import LabCheckSettings, load_lab_settings


@dataclass(frozen=True)
class Finding:
    """One check's verdict: ``what`` was checked; ``fix`` says what to do when not ``ok``."""

    ok: bool
    what: str
    fix: str = ""

    def line(self) -> str:
        return f"[ok]   {self.what}" if self.ok else f"[FAIL] {self.what}\n       fix: {self.fix}"


def load_lab_check_settings(path: Optional[str] = None) -> LabCheckSettings:
    """The ``lab_check`` section of config/lab_network.yaml (or ``path``), validated."""
    return load_lab_settings(path).lab_check


def _is_ip(text: str) -> bool:
    try:
        ipaddress.ip_address(text)
        return True
    except ValueError:
        return False


def _loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def check_names(env: Mapping[str, str], local_addresses: Sequence[str],
                resolve: Callable[[str], List[str]], reverse: Callable[[str], str]) -> List[Finding]:
    """This machine's ROS name: ROS_HOSTNAME / ROS_IP set, one of this machine's addresses, and (for a
    name) resolving to it and back; the master's host resolving. ``local_addresses``: the machine's
    IP addresses; ``resolve(name)`` -> addresses ([] when unknown); ``reverse(ip)`` -> name ('' when none)."""
    out: List[Finding] = []
    host_name, ip = env.get("ROS_HOSTNAME", ""), env.get("ROS_IP", "")
    master = env.get("ROS_MASTER_URI", "")
    master_host = urlparse(master).hostname or ""
    remote_master = bool(master_host) and not _loopback(master_host)
    if host_name and ip and host_name != ip:
        out.append(Finding(False, f"ROS_HOSTNAME={host_name} and ROS_IP={ip} are both set; ROS uses ROS_HOSTNAME",
                           "unset one of them (export -n ROS_HOSTNAME), or set both to this machine's lab address"))
    advertised = host_name or ip
    if not advertised:
        out.append(Finding(False, "neither ROS_IP nor ROS_HOSTNAME is set: nodes here advertise the host name, "
                                  "which other machines may not resolve",
                           "export ROS_IP=<this machine's address on the lab network>"))
        return out + _master_name(master, master_host, resolve)
    if _is_ip(advertised):
        addrs = [advertised]
        if advertised not in local_addresses:
            var = "ROS_HOSTNAME" if host_name else "ROS_IP"
            out.append(Finding(False, f"{var}={advertised} is not an address of this machine (it has "
                                      f"{', '.join(local_addresses) or 'none'})",
                               f"export {var}=<the address of this machine on the lab network>, one of the above"))
        else:
            out.append(Finding(True, f"{'ROS_HOSTNAME' if host_name else 'ROS_IP'}={advertised} is an address of "
                                     "this machine"))
    else:
        addrs = resolve(advertised)
        mine = [a for a in addrs if a in local_addresses]
        if not addrs:
            out.append(Finding(False, f"ROS_HOSTNAME={advertised} does not resolve here",
                               f"add '<address> {advertised}' to /etc/hosts on every machine, or use ROS_IP"))
        elif not mine:
            out.append(Finding(False, f"ROS_HOSTNAME={advertised} resolves to {', '.join(addrs)}, not to this machine",
                               "fix /etc/hosts (or DNS) so the name gives this machine's lab address"))
        else:
            back = reverse(mine[0])
            if back and resolve(back) and mine[0] in resolve(back):
                out.append(Finding(True, f"ROS_HOSTNAME={advertised} -> {mine[0]} -> {back} resolves both ways"))
            else:
                out.append(Finding(False, f"{mine[0]} (ROS_HOSTNAME={advertised}) has no reverse name that resolves "
                                          f"back (got {back or 'none'})",
                                   f"add '{mine[0]} {advertised}' to /etc/hosts on every machine"))
    if remote_master and all(_loopback(a) for a in addrs):
        out.append(Finding(False, f"this machine advertises {advertised} (loopback) but the master is on "
                                  f"{master_host}: no other machine can reach the nodes here",
                           "export ROS_IP=<this machine's address on the lab network> (and unset ROS_HOSTNAME)"))
    return out + _master_name(master, master_host, resolve)


def _master_name(master: str, host: str, resolve: Callable[[str], List[str]]) -> List[Finding]:
    if not master or not host:
        return [Finding(False, f"ROS_MASTER_URI is {master or 'not set'}",
                        "export ROS_MASTER_URI=http://<robot PC's address>:11311 on every machine")]
    if not _is_ip(host) and not resolve(host):
        return [Finding(False, f"the master's host {host} (ROS_MASTER_URI) does not resolve",
                        f"use the robot PC's address in ROS_MASTER_URI, or add {host} to /etc/hosts")]
    return [Finding(True, f"ROS_MASTER_URI={master}")]


Endpoint = Tuple[str, str, int]
"""(what it is, e.g. "node /teach XML-RPC", host, port)."""


def check_ports(endpoints: Iterable[Endpoint], connect: Callable[[str, int], None], here_is_remote: bool) -> List[Finding]:
    """Each endpoint reachable: ``connect(host, port)`` returns, or raises OSError (refused, timed out,
    no route). ``here_is_remote``: this machine is not the one the endpoints run on, so an endpoint
    advertised on loopback is unreachable by construction."""
    out = []
    for what, host, port in endpoints:
        if here_is_remote and _loopback(host):
            out.append(Finding(False, f"{what} advertises {host}:{port}, a loopback address other machines cannot "
                                      "reach",
                               f"restart it with ROS_IP (and ROS_HOSTNAME, if set) = its machine's lab address"))
            continue
        try:
            connect(host, port)
        except OSError as exc:
            why = exc.strerror or type(exc).__name__
            out.append(Finding(False, f"{what} at {host}:{port} cannot be reached ({why})",
                               f"on {host}, open TCP port {port} (or the range docs/lab_network.md gives) in the "
                               f"firewall; check that the node runs and that {host} is its machine's address"))
        else:
            out.append(Finding(True, f"{what} at {host}:{port} reachable"))
    return out


def tcp_connect(timeout: float) -> Callable[[str, int], None]:
    """A ``connect`` for :func:`check_ports` over real TCP (closes at once)."""
    def connect(host: str, port: int) -> None:
        with socket.create_connection((host, port), timeout=timeout):
            pass
    return connect


Sample = Tuple[float, float, float, float]
"""(t0 client send, t1 server receive, t2 server send, t3 client receive) [s], NTP's four stamps."""


def offset_and_delay(sample: Sample) -> Tuple[float, float]:
    """NTP: offset = ((t1 - t0) + (t2 - t3)) / 2 (server clock minus client clock) and round-trip delay
    (t3 - t0) - (t2 - t1), both [s]."""
    t0, t1, t2, t3 = sample
    return ((t1 - t0) + (t2 - t3)) / 2.0, (t3 - t0) - (t2 - t1)


def measure(call: Callable[[], Tuple[float, float]], n: int, clock: Callable[[], float]) -> List[Sample]:
    """``n`` samples: ``call()`` returns the server's (t1, t2); ``clock()`` the local time [s]."""
    out = []
    for _ in range(n):
        t0 = clock()
        t1, t2 = call()
        out.append((t0, t1, t2, clock()))
    return out


def check_clock(samples: Sequence[Sample], max_offset_ms: float, peer: str) -> Finding:
    """The offset of the sample with the shortest round trip (least queueing error) within the limit."""
    if not samples:
        return Finding(False, f"no clock sample from {peer}", f"start the teach node on {peer} (it serves ~wall_time)")
    offset, delay = min((offset_and_delay(s) for s in samples), key=lambda od: od[1])
    text = f"clock offset to {peer}: {offset * 1e3:+.2f} ms (round trip {delay * 1e3:.2f} ms, {len(samples)} samples)"
    if abs(offset) * 1e3 <= max_offset_ms:
        return Finding(True, text)
    return Finding(False, text + f", over the {max_offset_ms:g} ms limit",
                   "run chrony on both machines against the same server (the robot PC can be the server for the "
                   "others: docs/lab_network.md), wait until 'chronyc tracking' shows a small offset, check again")

"""The two-machine lab in two network namespaces joined by a veth pair (docs/lab_network.md).

Namespace "robot" runs the master and launch/robot_pc.launch (sim: fake arm and driver in lockstep on
the simulated clock, teach node, robot_state_publisher) with ROS_IP on its veth address; namespace
"display" runs a GUI-side ROS client (tests/lab_gui_client.py: the participant window's calls through
RosTeachClient and its heartbeat) and the participant window itself (launch/participant_display.launch,
offscreen), each with the display's ROS_IP. Three trials are driven; while trial 2 is shown
the display's link goes down for 5 s and comes back. The journal then must hold every accepted call
once, the pause the heartbeat watch made, and the same trial (the same pair) resumed.

Needs root (CAP_NET_ADMIN) and iproute2; skipped with the reason otherwise. Every namespace it makes
has the prefix ``jtlab-`` and the test's pid; they are deleted whatever happens, and leftovers of
earlier runs whose process is gone are deleted first.
"""
from __future__ import annotations

import json
import os
import secrets
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PREFIX = "jtlab-"
DOWN_SECONDS = 5.0


def _ip(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=check, timeout=20)


def _namespaces() -> list:
    out = _ip("netns", "list", check=False).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def _remove_leftovers() -> None:
    """Namespaces of earlier runs whose test process is gone (a killed run leaves them behind)."""
    for name in _namespaces():
        if not name.startswith(PREFIX):
            continue
        try:
            pid = int(name[len(PREFIX):].split("-")[0])
        except ValueError:
            continue
        if pid != os.getpid() and not Path(f"/proc/{pid}").exists():
            _ip("netns", "del", name, check=False)


def _why_no_namespaces() -> str:
    if os.geteuid() != 0:
        return "needs root (CAP_NET_ADMIN) to make network namespaces"
    if shutil.which("ip") is None:
        return "needs iproute2's ip (tools/apt-packages.txt: iproute2)"
    probe = f"{PREFIX}{os.getpid()}-probe"
    r = _ip("netns", "add", probe, check=False)
    if r.returncode != 0:
        return f"ip netns add is not allowed here (no CAP_NET_ADMIN or no netns support): {r.stderr.strip()}"
    _ip("netns", "del", probe, check=False)
    return ""


def _free_port_hint() -> int:
    return 20000 + secrets.randbelow(20000)   # namespaces have their own ports: any is free there


class Lab:
    """Two namespaces and the veth pair between them; ``close()`` removes everything."""

    def __init__(self) -> None:
        tag = f"{os.getpid()}-{secrets.token_hex(2)}"
        self.robot, self.display = f"{PREFIX}{tag}-r", f"{PREFIX}{tag}-d"
        self.veth_r, self.veth_d = f"jt{tag[-4:]}r", f"jt{tag[-4:]}d"
        self.ip_r, self.ip_d = "10.218.0.1", "10.218.0.2"
        self.procs: list = []
        _ip("netns", "add", self.robot)
        _ip("netns", "add", self.display)
        _ip("link", "add", self.veth_r, "type", "veth", "peer", "name", self.veth_d)
        _ip("link", "set", self.veth_r, "netns", self.robot)
        _ip("link", "set", self.veth_d, "netns", self.display)
        for ns, dev, addr in ((self.robot, self.veth_r, self.ip_r), (self.display, self.veth_d, self.ip_d)):
            _ip("-n", ns, "addr", "add", f"{addr}/24", "dev", dev)
            _ip("-n", ns, "link", "set", "lo", "up")
            _ip("-n", ns, "link", "set", dev, "up")

    def link(self, up: bool) -> None:
        """The display machine's link up or down (the robot PC keeps its address and its loopback)."""
        _ip("-n", self.display, "link", "set", self.veth_d, "up" if up else "down")

    def start(self, ns: str, cmd: list, env: dict, log: Path, stdin=None) -> subprocess.Popen:
        full = ["ip", "netns", "exec", ns, "env", *[f"{k}={v}" for k, v in env.items()], str(ROOT / "run.sh"), *cmd]
        p = subprocess.Popen(full, stdout=open(log, "w") if stdin is None else subprocess.PIPE,
                             stderr=subprocess.STDOUT if stdin is None else open(log, "w"),
                             stdin=stdin, text=True, start_new_session=True, cwd=ROOT)
        self.procs.append(p)
        return p

    def close(self) -> None:
        for p in reversed(self.procs):          # the processes this test started, by their group
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGINT)
                except ProcessLookupError:
                    continue
        for p in reversed(self.procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.wait(timeout=10)
        for ns in (self.robot, self.display):   # deleting a namespace deletes its end of the veth pair
            _ip("netns", "del", ns, check=False)


@pytest.fixture
def lab():
    _remove_leftovers()
    why = _why_no_namespaces()
    if why:
        pytest.skip(why)
    lab = Lab()
    try:
        yield lab
    finally:
        lab.close()
        assert not [n for n in _namespaces() if n in (lab.robot, lab.display)]


def _read_line(proc: subprocess.Popen, want: str, timeout: float, seen: list) -> str:
    """The next stdout line of ``proc`` starting with ``want`` (or FAIL/DONE); lines are kept in seen."""
    import selectors
    sel = selectors.DefaultSelector()
    sel.register(proc.stdout, selectors.EVENT_READ)
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if not sel.select(timeout=1.0):
            if proc.poll() is not None:
                break
            continue
        line = proc.stdout.readline()
        if not line:
            break
        seen.append(line.rstrip())
        if line.startswith(want) or line.startswith("FAIL"):
            return line.strip()
    raise AssertionError(f"no {want!r} line from the display client within {timeout} s: {seen[-20:]}")


def test_link_down_mid_trial_pauses_and_the_same_trial_goes_on(lab, tmp_path):
    port = _free_port_hint()
    journals = tmp_path / "journals"
    common = {"ROS_MASTER_URI": f"http://{lab.ip_r}:{port}", "ROS_HOME": str(tmp_path / "ros_home"),
              "PYTHONUNBUFFERED": "1", "QT_QPA_PLATFORM": "offscreen"}
    robot = lab.start(lab.robot, ["roslaunch", "-p", str(port), "jaco_teach", "robot_pc.launch", f"ip:={lab.ip_r}",
                                  "sim:=true", "real_time:=true", "participant:=NS01", "n_trials:=3",
                                  f"journal_dir:={journals}"],
                      dict(common, ROS_IP=lab.ip_r, ROS_HOSTNAME=lab.ip_r), tmp_path / "robot.log")
    gui = lab.start(lab.display, ["python", str(ROOT / "tests" / "lab_gui_client.py"), "--trials", "3",
                                  "--mark-trial", "2"],
                    dict(common, ROS_IP=lab.ip_d, ROS_HOSTNAME=lab.ip_d), tmp_path / "display.log",
                    stdin=subprocess.PIPE)
    # the participant window itself (offscreen) beside the client: it must live through the outage
    window = lab.start(lab.display, ["roslaunch", "--wait", "jaco_teach", "participant_display.launch",
                                     f"ip:={lab.ip_d}", "fullscreen:=false"],
                       dict(common, ROS_IP=lab.ip_d, ROS_HOSTNAME=lab.ip_d), tmp_path / "window.log")
    seen: list = []
    try:
        mark = _read_line(gui, "MARK", 240, seen)
        assert mark.startswith("MARK 2"), mark
        pair_2 = int(mark.split()[2])
        lab.link(False)
        time.sleep(DOWN_SECONDS)                # the length of the outage, not a timing assertion
        lab.link(True)
        gui.stdin.write("go\n")
        gui.stdin.flush()
        done = _read_line(gui, "DONE", 240, seen)
        assert done == "DONE", done
    except AssertionError:
        logs = "\n".join(f"--- {p.name}\n{p.read_text()[-4000:]}" for p in tmp_path.glob("*.log"))
        raise AssertionError(f"{seen[-30:]}\n{logs}")
    assert gui.wait(timeout=30) == 0
    assert window.poll() is None, "the participant window ended: " + (tmp_path / "window.log").read_text()[-3000:]
    assert "Traceback" not in (tmp_path / "window.log").read_text()   # read before the cleanup's SIGINT
    ev = [json.loads(line) for line in (journals / "NS01.jsonl").read_text().splitlines()]
    fb = [e for e in ev if e["type"] == "feedback"]
    assert [e["trial"] for e in fb] == [1, 2, 3], fb          # every accepted feedback once
    ids = [e["request_id"] for e in ev if e.get("request_id")]
    commands = [e for e in ev if e.get("request_id")]
    assert len(set((e["request_id"], e["type"], e.get("name")) for e in commands)) == len(commands)
    assert sum(1 for e in fb if e.get("request_id") == "netns-retry-1") == 1
    assert ids, "the GUI's calls carry request ids"
    # the outage paused trial 2 and the same pair was shown on: no second pair for trial 2
    paused = [e for e in ev if e["type"] == "session_paused" and "participant window" in str(e.get("reason"))]
    assert paused and all(e["trial"] == 2 for e in paused), paused
    k = ev.index(paused[0])
    assert any(e["type"] == "session_resumed" for e in ev[k:]), "the watch resumed the session"
    pairs_2 = [e["pair_id"] for e in ev if e["type"] == "pair_proposed" and e["trial"] == 2]
    assert pairs_2 == [pair_2] and fb[1]["pair_id"] == pair_2
    assert [e["trial"] for e in ev if e["type"] == "pair_proposed"] == [1, 2, 3]
    assert paused[0]["phase"] in ("executing_1", "executing_2", "awaiting_feedback")
    # after the resume, both movements of the same pair were shown to the end before its feedback
    shown = [e["movement"] for e in ev[k:ev.index(fb[1])] if e["type"] == "execution" and e["ok"]]
    assert shown[-2:] == [1, 2] or (paused[0]["phase"] == "awaiting_feedback" and not shown), shown
    assert ev[-1]["type"] in ("session_finished", "learner_state")
    # lab_check from the display machine: the healthy lab passes; a wrong ROS_IP is reported with its fix
    check = ["python", "-m", "jaco_teach.nodes.lab_check"]
    env_d = dict(common, ROS_IP=lab.ip_d, ROS_HOSTNAME=lab.ip_d)
    good = subprocess.run(["ip", "netns", "exec", lab.display, "env", *[f"{k}={v}" for k, v in env_d.items()],
                           str(ROOT / "run.sh"), *check], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert good.returncode == 0, good.stdout + good.stderr
    assert "[ok]   clock offset to /teach/wall_time" in good.stdout and "node /teach XML-RPC" in good.stdout \
        and "node /teach TCPROS" in good.stdout
    env_bad = dict(env_d, ROS_IP="10.218.0.9", ROS_HOSTNAME="10.218.0.9")
    bad = subprocess.run(["ip", "netns", "exec", lab.display, "env", *[f"{k}={v}" for k, v in env_bad.items()],
                          str(ROOT / "run.sh"), *check], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert bad.returncode == 1 and "10.218.0.9 is not an address of this machine" in bad.stdout, bad.stdout
    print(good.stdout, file=sys.stderr)
    print(f"netns lab: {len(ev)} events, pause at seq {paused[0]['seq']}, display log lines: {len(seen)}",
          file=sys.stderr)


def test_the_skip_says_why_namespaces_cannot_be_made(monkeypatch):
    monkeypatch.setattr(os, "geteuid", lambda: 1000)
    assert "needs root" in _why_no_namespaces()
    monkeypatch.setattr(os, "geteuid", lambda: 0)
    monkeypatch.setattr(shutil, "which", lambda name: None)
    assert "iproute2" in _why_no_namespaces()
    monkeypatch.setattr(shutil, "which", lambda name: "/usr/sbin/ip")
    monkeypatch.setattr(subprocess, "run", lambda *a, **k: subprocess.CompletedProcess(a, 1, "", "Operation not permitted"))
    why = _why_no_namespaces()
    assert "ip netns add is not allowed" in why and "Operation not permitted" in why

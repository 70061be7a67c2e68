"""The fake arm in its own process, behind a Unix socket: what a link to a real arm reaches, for tests.

The issue-4 :class:`~jaco_teach.kinova.fake_arm.FakeArm` is handed a :class:`SocketServerLink`, a
:class:`~jaco_teach.kinova.link.Link` over a ``SOCK_SEQPACKET`` socket on the arm's side: each datagram
from the host carries 1..3 messages of 20 bytes (one USB packet of Kinova's library), each reply is one
20-byte datagram. The test stand-in of Kinova's library (``tests/sdk_stub/kinova_stub.c``) connects
there, so a driver in another process reaches the fake arm through a real C ABI and real process
boundaries.

A second socket takes control requests, one JSON object per line, answered with one JSON line:
``{"cmd": "snapshot"}`` (time s, q rad, qd rad/s, torque_mode, fault), ``"log"`` (the arm's record),
``"link"`` (datagram statistics), ``"set_faults"`` (``faults``: FakeArm.set_faults keywords),
``"external_torque"`` (``tau``: 6 N m), ``"hardware_error"`` (``joint`` 0..5, ``kind`` name),
``"set_config"`` (``values``: FakeArmConfig fields, e.g. watchdog_timeout s), ``"clear"`` (no faults,
no hand, the original config), ``"unplug"`` (drop the host's connection: a pulled cable), ``"ping"``,
``"shutdown"``. Replies are ``{"ok": true, ...}`` or
``{"ok": false, "error": text}``.

Run: ``python -m jaco_teach.kinova.fake_arm_server --socket S --control C [--config fake_arm.yaml]``;
it prints ``ready`` on stdout once both sockets listen.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import selectors
import socket
import subprocess
import sys
import threading
import time
from collections import Counter, deque
from dataclasses import dataclass, field
from typing import Any, Iterable, Iterator


from . import protocol as p
from .link import Link, LinkError

MAX_DATAGRAM_MESSAGES = 3


def _listen_unix(path: str, kind: int, backlog: int) -> socket.socket:
    """A listening Unix socket at ``path``; a stale socket file from an earlier run is replaced."""
    if os.path.exists(path):
        os.unlink(path)
    sock = socket.socket(socket.AF_UNIX, kind)
    sock.bind(path)
    sock.listen(backlog)
    return sock


@dataclass
class ServerLinkStats:
    """What crossed the arm's socket: ``packets`` counts datagrams by message count (1..3)."""

    packets: Counter = field(default_factory=Counter)
    received: int = 0
    sent: int = 0
    malformed: int = 0
    ignored: int = 0
    unsent_no_host: int = 0
    connections: int = 0


class SocketServerLink(Link):
    """The arm's end of the socket: listens on ``path``, serves one host at a time (a new connection
    replaces the old, as a replugged cable would). Without a host, replies go nowhere (counted).

    ``accept``: destination addresses the arm listens to (its actuators); others are ignored.
    """

    def __init__(self, path: str, *, accept: Iterable[int] | None = p.JOINT_ADDRESSES) -> None:
        self.path = path
        self._listener = _listen_unix(path, socket.SOCK_SEQPACKET, backlog=2)
        self._listener.setblocking(False)
        self._accept = frozenset(accept) if accept is not None else None
        self._client: socket.socket | None = None
        self._sel = selectors.DefaultSelector()
        self._sel.register(self._listener, selectors.EVENT_READ, "listen")
        self._queue: deque[p.Message] = deque()
        self._send_lock = threading.Lock()
        self._closed = False
        self._unplug = threading.Event()
        self.stats = ServerLinkStats()

    def unplug(self) -> None:
        """Drop the host's connection at the next receive, as a pulled cable would (any thread)."""
        self._unplug.set()

    def send(self, msg: p.Message) -> None:
        if self._closed:
            raise LinkError("link is closed")
        client = self._client
        if client is None:
            self.stats.unsent_no_host += 1
            return
        try:
            with self._send_lock:
                client.send(msg.to_bytes())
            self.stats.sent += 1
        except (BlockingIOError, InterruptedError):
            self.stats.unsent_no_host += 1  # host not reading: the bus drops the frame
        except OSError:
            self._drop_client()
            self.stats.unsent_no_host += 1

    def recv(self, timeout: float) -> p.Message | None:
        if self._closed:
            raise LinkError("link is closed")
        deadline = time.monotonic() + max(0.0, timeout)
        if self._unplug.is_set():
            self._unplug.clear()
            self._drop_client()
        while not self._queue:
            remaining = deadline - time.monotonic()
            if remaining < 0:
                return None
            for key, _ in self._sel.select(remaining):
                if key.data == "listen":
                    self._take_connection()
                else:
                    self._read_client()
            if time.monotonic() >= deadline and not self._queue:
                return None
        return self._queue.popleft()

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._drop_client()
        self._sel.close()
        self._listener.close()
        try:
            os.unlink(self.path)
        except OSError:
            pass

    def _take_connection(self) -> None:
        try:
            conn, _ = self._listener.accept()
        except (BlockingIOError, InterruptedError):
            return
        self._drop_client()
        conn.setblocking(False)
        self._client = conn
        self._sel.register(conn, selectors.EVENT_READ, "client")
        self.stats.connections += 1

    def _drop_client(self) -> None:
        c, self._client = self._client, None
        if c is not None:
            try:
                self._sel.unregister(c)
            except (KeyError, ValueError):
                pass
            c.close()

    def _read_client(self) -> None:
        c = self._client
        if c is None:
            return
        while True:
            try:
                data = c.recv(4096)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                self._drop_client()
                return
            if not data:  # the host closed its communication
                self._drop_client()
                return
            n, rest = divmod(len(data), p.MESSAGE_SIZE)
            if rest or not 1 <= n <= MAX_DATAGRAM_MESSAGES:
                self.stats.malformed += 1
                continue
            self.stats.packets[n] += 1
            for i in range(n):
                m = p.Message.from_bytes(data[i * p.MESSAGE_SIZE:(i + 1) * p.MESSAGE_SIZE])
                if self._accept is None or m.destination in self._accept:
                    self.stats.received += 1
                    self._queue.append(m)
                else:
                    self.stats.ignored += 1


class FakeArmServer:
    """A running FakeArm on a :class:`SocketServerLink` at ``socket_path``, with a control socket."""

    def __init__(self, socket_path: str, control_path: str, config=None) -> None:
        from .fake_arm import make_fake_arm
        from .settings import FakeArmConfig

        self.config = config or FakeArmConfig()
        self.link = SocketServerLink(socket_path)
        # not kinova.sim's rig: this fake arm answers another process over a socket, on the wall clock
        self.fake = make_fake_arm(self.link, self.config)
        self.control_path = control_path
        self._control = _listen_unix(control_path, socket.SOCK_STREAM, backlog=4)
        self._stop = threading.Event()

    def serve_forever(self) -> None:
        """Run the fake arm and answer control requests until ``shutdown`` (or :meth:`stop`)."""
        self.fake.start()
        self._control.settimeout(0.2)
        try:
            while not self._stop.is_set():
                try:
                    conn, _ = self._control.accept()
                except socket.timeout:
                    continue
                threading.Thread(target=self._serve_control, args=(conn,), daemon=True).start()
        finally:
            self.close()

    def stop(self) -> None:
        """Make :meth:`serve_forever` return."""
        self._stop.set()

    def close(self) -> None:
        """Stop the arm, close both sockets."""
        self.fake.stop()
        self.link.close()
        self._control.close()
        try:
            os.unlink(self.control_path)
        except OSError:
            pass

    def _serve_control(self, conn: socket.socket) -> None:
        with conn, conn.makefile("rw", encoding="utf-8") as f:
            for line in f:
                cmd = None
                try:
                    req = json.loads(line)
                    if not isinstance(req, dict):
                        raise ValueError("a request is a JSON object")
                    cmd = req.get("cmd")
                    reply = {"ok": True, **self.handle(req)}
                except (ValueError, KeyError, TypeError) as exc:
                    reply = {"ok": False, "error": str(exc)}
                f.write(json.dumps(reply) + "\n")
                f.flush()
                if cmd == "shutdown":
                    return

    def handle(self, req: dict) -> dict:
        """Answer one control request (see the module docstring)."""
        f = self.fake
        cmd = req.get("cmd")
        if cmd == "ping":
            return {}
        if cmd == "snapshot":
            s = f.snapshot()
            return {"time": s["t"], "q": list(map(float, s["q"])), "qd": list(map(float, s["qd"])),
                    "torque_mode": s["torque_mode"], "fault": s["fault"]}
        if cmd == "log":
            r = f.report()
            return {"time": r.time, "received": r.commands_received,
                    "by_command": {str(k): v for k, v in r.by_command.items()},
                    "mode_events": [list(map(str, e)) for e in r.mode_events], "dropped": r.dropped,
                    "limit_violations": r.limit_violations, "refused_commands": r.refused_commands,
                    "last_motion_t": r.last_motion_time, "last_target_change_t": r.last_target_change_time,
                    "last_target_change_received": r.commands_at_last_target_change,
                    "max_torque_seen": list(map(float, r.max_torque_command))}
        if cmd == "link":
            st = self.link.stats
            return {"packets": {str(k): v for k, v in sorted(st.packets.items())}, "received": st.received,
                    "sent": st.sent, "malformed": st.malformed, "ignored": st.ignored,
                    "unsent_no_host": st.unsent_no_host, "connections": st.connections}
        if cmd == "set_faults":
            f.set_faults(**dict(req["faults"]))
            return {}
        if cmd == "external_torque":
            f.set_external_torque(req["tau"])
            return {}
        if cmd == "hardware_error":
            f.inject_hardware_error(int(req["joint"]), p.ErrorKind[req.get("kind", "CURRENT")])
            return {}
        if cmd == "set_config":
            f.set_config(**dict(req["values"]))
            return {}
        if cmd == "clear":
            f.clear_faults()
            return {}
        if cmd == "unplug":
            self.link.unplug()
            return {}
        if cmd == "shutdown":
            self.stop()
            return {}
        raise ValueError(f"unknown control command {cmd!r}")


class FakeArmControl:
    """Client of a :class:`FakeArmServer`'s control socket (tests, rostest nodes)."""

    def __init__(self, path: str, timeout: float = 5.0) -> None:
        self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self._sock.settimeout(timeout)
        self._sock.connect(path)
        self._f = self._sock.makefile("rw", encoding="utf-8")
        self._lock = threading.Lock()

    def call(self, cmd: str, **kw: Any) -> dict:
        """Send one request; returns the reply, raises RuntimeError with the server's error when refused."""
        with self._lock:
            self._f.write(json.dumps({"cmd": cmd, **kw}) + "\n")
            self._f.flush()
            line = self._f.readline()
        if not line:
            raise RuntimeError(f"fake arm server closed the control connection during {cmd!r}")
        reply = json.loads(line)
        if not reply.pop("ok"):
            raise RuntimeError(f"fake arm server refused {cmd!r}: {reply.get('error')}")
        return reply

    def close(self) -> None:
        """Close the connection (the server keeps running)."""
        self._f.close()
        self._sock.close()


@contextlib.contextmanager
def serving(socket_path: str, control_path: str) -> Iterator[tuple[subprocess.Popen, "FakeArmControl"]]:
    """Run this module's server in a child process (tests, the bench): yields (process, control) once it
    listens; shuts it down (killed if it must be) when the block ends.

    The child stands for hardware, which a busy host does not slow down: where allowed (root, as in CI)
    it gets a higher priority than the host's ordinary processes."""
    def above_the_host() -> None:
        try:
            os.nice(-10)
        except OSError:
            pass

    proc = subprocess.Popen([sys.executable, "-m", "jaco_teach.kinova.fake_arm_server", "--socket", socket_path,
                             "--control", control_path], stdout=subprocess.PIPE, text=True,
                            preexec_fn=above_the_host)
    try:
        if proc.stdout.readline().strip() != "ready":
            raise RuntimeError(f"fake arm server did not start (exit {proc.poll()})")
        control = FakeArmControl(control_path)
        yield proc, control
        try:
            control.call("shutdown")
        except (RuntimeError, OSError):
            pass
        control.close()
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def main(argv: list[str] | None = None) -> int:
    """Command line entry: serve a fake arm on ``--socket`` with control on ``--control``."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--socket", required=True, help="data socket path (the stub library connects here)")
    ap.add_argument("--control", required=True, help="control socket path (JSON lines)")
    ap.add_argument("--config", default=None, help="fake-arm YAML; default config/fake_arm.yaml")
    args = ap.parse_args(argv)
    from .settings import load_fake_arm_config

    # hardware answers within a millisecond: the actuator thread must not wait out another thread's
    # default 5 ms time slice (the control-socket threads) before it replies
    sys.setswitchinterval(0.0005)

    server = FakeArmServer(args.socket, args.control, load_fake_arm_config(args.config))
    print("ready", flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        server.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())

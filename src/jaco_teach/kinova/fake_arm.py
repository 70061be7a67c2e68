"""A fake Jaco2: six actuators 0x10..0x15 behind a :class:`~jaco_teach.kinova.link.Link`.

It answers the same bytes the real actuators answer (position requests, position commands, the
torque-mode handshake, torque commands, safety configuration, error reports, clear fault), runs the
actuators' own rules (inactivity watchdog, speed safety, hard stops of joints 2 and 3) and moves an
:class:`~jaco_teach.kinova.plant.ArmPlant` whose parameters are its own. Faults are injected here,
on the arm's side of the link, never in the driver: dropped or corrupted frames, latency, an arm
that stops answering (``silent``) or stops hearing (``deaf``), and hardware errors.

Time: the fake arm integrates its plant in fixed substeps on its own clock (``time`` below, seconds
since it started); logs are stamped with it, so tests measure in the arm's time and cycles. It runs in
one of two ways:
- *lockstep* (:meth:`attach`, what the simulation uses): no thread of its own. A
  :class:`~jaco_teach.clock.SimClock` calls :meth:`advance_to` whenever simulated time moves, and the
  host's end of the link calls :meth:`pump` before it reads, so every frame is answered in the same
  simulated instant it arrives (or ``latency`` later) whatever the host's load;
- *threaded* (:meth:`start`, for a fake arm behind a socket or another process): a thread integrates the
  plant up to the wall clock's "now" whenever a frame arrives.

Why one module: the actuators' bus side, their command handlers (one table) and the arm's timing share
one lock and one clock. The physics is kinova/plant.py (a C++ kernel), fault requests
kinova/fault_requests.py, the socket server kinova/fake_arm_server.py.
"""
from __future__ import annotations

import heapq
import threading
import time
from collections import deque
from dataclasses import dataclass, field, replace

import numpy as np

from . import protocol as p
from .link import Link, LinkError
from .plant import ArmPlant, Friction

TRUTH_SAMPLES = 60000
"""Advances of the truth record kept (each one clock advance, a driver cycle in lockstep)."""
from .settings import FakeArmConfig

from jaco_teach.config.units import D2R, R2D
HARD_STOP_JOINTS = (1, 2)  # joints 2 and 3 have hard stops; the others are continuous
IDLE_WAKE = 0.02  # s
MOVING_SPEED = 0.01  # rad/s (0.57 deg/s): faster than this a joint counts as moving in the log


@dataclass
class Faults:
    """What is wrong with the arm right now (set by tests; read on every frame).

    ``drop_rate``: probability that any frame, in or out, is lost; ``corrupt_rate``: probability
    that an outgoing frame has one bit flipped; ``latency``: s added to every reply; ``silent``:
    the arm hears and obeys but does not answer; ``deaf``: it neither hears nor answers;
    ``torque_sensor_offset``: N m per joint (6,) by which the torque sensors read off zero, which makes
    the zero-torque check before a switch fail on the joints where it exceeds the threshold.
    """

    drop_rate: float = 0.0
    corrupt_rate: float = 0.0
    latency: float = 0.0
    silent: bool = False
    deaf: bool = False
    torque_sensor_offset: tuple = (0.0,) * 6


# bounds of the injectable faults (low, high, unit): probabilities, and a latency a real link would still carry
_FAULT_RANGES = {"drop_rate": (0.0, 1.0, ""), "corrupt_rate": (0.0, 1.0, ""), "latency": (0.0, 1.0, " s")}


@dataclass
class Actuator:
    """Firmware state of one actuator."""

    address: int
    torque_mode: bool = False
    torque_cmd: float = 0.0
    last_torque_t: float = -1.0
    zero_check_t: float = -1e9
    max_torque: float = 40.0
    safety_factor: float = 1.0
    fault: p.ErrorKind = p.ErrorKind.NONE
    last_cmd_t: float = -1.0
    config: dict = field(default_factory=dict)


@dataclass
class FakeArmLog:
    """What happened, in fake-arm time (s)."""

    received: int = 0
    sent: int = 0
    dropped: int = 0
    corrupted: int = 0
    unanswered: int = 0
    by_command: dict = field(default_factory=dict)
    mode_events: list = field(default_factory=list)  # (t, joint index, "torque"|"position", reason)
    errors: list = field(default_factory=list)  # (t, joint index, ErrorKind)
    refused_commands: int = 0
    limit_violations: int = 0  # position commands beyond a hard stop
    max_torque_seen: np.ndarray = field(default_factory=lambda: np.zeros(6))
    commands: deque = field(default_factory=lambda: deque(maxlen=20000))  # (t, joint, target rad)
    last_motion_t: float = 0.0
    last_motion_received: int = 0
    last_target_change_t: float = 0.0  # when a position command last moved a joint's target (> 1e-6 rad)
    last_target_change_received: int = 0


@dataclass(frozen=True)
class FakeArmReport:
    """One instant of the fake arm (what ``~fake_arm/state`` carries). Times are fake-arm time, s;
    ``position`` (6,) rad, ``velocity`` (6,) rad/s, ``max_torque_command`` (6,) N m; ``mode_events``
    (t, joint index, "torque"|"position", reason)."""

    time: float
    position: np.ndarray
    velocity: np.ndarray
    torque_mode: list
    fault: list
    commands_received: int
    last_motion_time: float
    commands_at_last_motion: int
    last_target_change_time: float
    commands_at_last_target_change: int
    dropped: int
    corrupted: int
    limit_violations: int
    max_torque_command: np.ndarray
    mode_events: list
    by_command: dict       # messages received per command code
    refused_commands: int


class FakeArm:
    """Six simulated actuators answering on ``link``; call :meth:`start` to run in a thread.

    ``model``: the fake arm's own dynamics (``mass_matrix``, ``coriolis``, ``gravity``); build it from
    the URDF spec with ``spec.scaled_masses(config.mass_scales)`` (see :func:`make_fake_arm_model`).
    ``lower``/``upper``/``max_velocity``: the arm's limits (rad, rad/s), shape (6,).
    """

    def __init__(self, link: Link, config: FakeArmConfig, model, *, lower, upper, max_velocity,
                 clock=time.monotonic) -> None:
        self.link = link
        self.cfg = config
        self._initial_cfg = config
        self.clock = clock
        self.lower = np.asarray(lower, float)
        self.upper = np.asarray(upper, float)
        hard_lo = np.full(6, -np.inf)
        hard_hi = np.full(6, np.inf)
        for j in HARD_STOP_JOINTS:
            hard_lo[j], hard_hi[j] = self.lower[j], self.upper[j]
        self.plant = ArmPlant(
            model, np.asarray(config.initial_position, float),
            friction=Friction(np.array(config.static_friction), np.array(config.coulomb_friction),
                              np.array(config.viscous_friction)),
            lower=hard_lo, upper=hard_hi, max_velocity=np.asarray(max_velocity, float),
            max_acceleration=np.full(6, config.max_acceleration), position_gain=config.position_gain,
            dt=config.dt, model_rate_hz=config.model_rate_hz)
        self.vmax = np.asarray(max_velocity, float)
        self.actuators = [Actuator(a) for a in p.JOINT_ADDRESSES]
        self.faults = Faults()
        self.log = FakeArmLog()
        self._rng = np.random.default_rng(config.seed)
        self._lock = threading.RLock()
        self._outbox: list = []
        self._seq = 0
        self._t = 0.0
        self._steps = 0
        # the arm's true joints after every advance, (clock s, q (6,) rad): what a simulation may judge by
        # (the ball meets the club where it is, not where the sensors say); about 10 min at 100 Hz
        self._truth: deque = deque(maxlen=TRUTH_SAMPLES)
        self._t0: float | None = None
        self._thread: threading.Thread | None = None
        self._running = False
        self._lockstep = False
        self.link_error = ""
        self._handlers = self._command_table()

    # -- test and simulation API ----------------------------------------------------------------
    @property
    def time(self) -> float:
        """Fake-arm time (s since start), advanced in whole substeps."""
        return self._t

    def attach(self, clock) -> None:
        """Run in lockstep with ``clock`` (a SimClock): the plant follows its every advance; call
        :meth:`pump` to have the actuators read and answer what arrived on the link."""
        if self._thread is not None:
            raise RuntimeError("the fake arm already runs in its own thread")
        self.clock = clock
        self._t0 = clock.now()
        self._lockstep = True
        clock.on_advance(self.advance_to)

    def advance_to(self, t_clock: float) -> None:
        """Integrate the plant up to clock time ``t_clock`` s and send the replies due by then."""
        with self._lock:
            self._advance(t_clock - self._t0)
            self._flush()

    def pump(self) -> int:
        """Read and answer every frame waiting on the link now (lockstep); returns how many were read."""
        n = 0
        with self._lock:
            while True:
                try:
                    msg = self.link.recv(0.0)
                except LinkError as exc:
                    self.link_error = str(exc)
                    return n
                if msg is None:
                    break
                n += 1
                self._incoming(msg)
            self._flush()
        return n

    def next_event(self) -> float:
        """Clock time (s) of the next delayed reply (``latency``), inf when none is queued."""
        with self._lock:
            return self._outbox[0][0] + self._t0 if self._outbox else float("inf")

    def start(self) -> None:
        """Run the actuators in a daemon thread (on the wall clock)."""
        if self._lockstep:
            raise RuntimeError("the fake arm runs in lockstep with a simulated clock")
        if self._thread is not None:
            return
        self._t0 = self.clock()
        self._running = True
        self._thread = threading.Thread(target=self._run, name="fake-arm", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Stop the thread (the link stays open; closing it is the owner's job)."""
        self._running = False
        if self._thread is not None:
            self._thread.join(timeout=2.0)
            self._thread = None

    def set_external_torque(self, tau) -> None:
        """A hand on the arm: joint torques (6,) N m held until changed."""
        tau = np.asarray(tau, float)
        if tau.shape != (6,) or not np.all(np.isfinite(tau)):
            raise ValueError(f"external torque must be 6 finite values in N m, got {tau!r}")
        with self._lock:
            self.plant.tau_ext = tau.copy()

    def inject_hardware_error(self, joint: int, kind: p.ErrorKind = p.ErrorKind.CURRENT) -> None:
        """Make actuator ``joint`` (0..5) fault now with ``kind``; it brakes and reports."""
        if not 0 <= joint < 6:
            raise ValueError(f"joint index must be 0..5, got {joint}")
        with self._lock:
            self._fault(joint, p.ErrorKind(kind))

    def set_faults(self, **kw) -> None:
        """Set :class:`Faults` fields, e.g. ``set_faults(drop_rate=0.1)``. ValueError, and nothing set, for
        an unknown name, a rate outside 0..1, a latency outside 0..1 s or a wrong number of values."""
        new = {}
        for k, v in kw.items():
            if k not in Faults.__dataclass_fields__:
                raise ValueError(f"unknown fault {k!r}; known: {list(Faults.__dataclass_fields__)}")
            cur = getattr(self.faults, k)
            if isinstance(cur, tuple):
                v = tuple(float(x) for x in v)
                if len(v) != 6:
                    raise ValueError(f"fault {k!r} needs 6 values, got {len(v)}")
            v = type(cur)(v)
            if k in _FAULT_RANGES and not _FAULT_RANGES[k][0] <= v <= _FAULT_RANGES[k][1]:
                raise ValueError(f"{k} must be within {_FAULT_RANGES[k][0]:g}..{_FAULT_RANGES[k][1]:g}"
                                 f"{_FAULT_RANGES[k][2]}, got {v}")
            new[k] = v
        with self._lock:
            for k, v in new.items():
                setattr(self.faults, k, v)

    def set_watchdog_timeout(self, seconds: float) -> None:
        """The actuators' torque-mode inactivity watchdog, s (0.001..5; a real arm's is fixed)."""
        if not (isinstance(seconds, (int, float)) and 0.001 <= seconds <= 5.0):
            raise ValueError(f"watchdog timeout must be within 0.001..5 s, got {seconds}")
        with self._lock:
            self.cfg = replace(self.cfg, watchdog_timeout=float(seconds))

    def set_config(self, **values) -> None:
        """Replace fields of the running arm's FakeArmConfig (tests: e.g. ``watchdog_timeout``); unknown
        names raise ValueError and change nothing."""
        known = set(self.cfg.__dataclass_fields__)
        bad = sorted(set(values) - known)
        if bad:
            raise ValueError(f"unknown fake-arm config fields {bad}")
        with self._lock:
            self.cfg = replace(self.cfg, **values)

    def clear_faults(self) -> None:
        """No injected faults, the configuration it was built with, no hand on the arm (actuator
        faults stay until the host clears them, as on the real arm)."""
        with self._lock:
            self.faults = Faults()
            self.cfg = self._initial_cfg
            self.plant.tau_ext = np.zeros(6)

    def report(self) -> "FakeArmReport":
        """The arm's truth and its log, taken at one instant (fake-arm time, s)."""
        with self._lock:
            lg = self.log
            return FakeArmReport(
                time=self._t, position=self.plant.q.copy(), velocity=self.plant.qd.copy(),
                torque_mode=[a.torque_mode for a in self.actuators], fault=[a.fault.name for a in self.actuators],
                commands_received=lg.received, last_motion_time=lg.last_motion_t,
                commands_at_last_motion=lg.last_motion_received, last_target_change_time=lg.last_target_change_t,
                commands_at_last_target_change=lg.last_target_change_received, dropped=lg.dropped,
                corrupted=lg.corrupted, limit_violations=lg.limit_violations,
                max_torque_command=lg.max_torque_seen.copy(), mode_events=list(lg.mode_events),
                by_command=dict(lg.by_command), refused_commands=lg.refused_commands)

    def snapshot(self) -> dict:
        """Current truth: ``t`` s, ``q`` (6,) rad, ``qd`` (6,) rad/s, ``torque_mode`` (6,) bool, ``faults``
        (the joint-state part of :meth:`report`)."""
        r = self.report()
        return {"t": r.time, "q": r.position, "qd": r.velocity, "torque_mode": r.torque_mode, "fault": r.fault}

    def true_positions(self, times) -> np.ndarray:
        """The arm's true joints (M, 6) rad at clock times ``times`` (M,) s, from the record of every
        advance (exact at the driver's cycles in lockstep, linear between records, held beyond them);
        empty (0, 6) when nothing is recorded. Simulation only: a real arm has no such record."""
        t = np.asarray(times, float).reshape(-1)
        with self._lock:
            rec = list(self._truth)
        if not rec or t.size == 0:
            return np.zeros((0, 6))
        ts = np.array([r[0] for r in rec])
        qs = np.array([r[1] for r in rec])
        return np.stack([np.interp(t, ts, qs[:, j]) for j in range(6)], axis=1)

    def set_position(self, q) -> None:
        """Place the arm (rad, (6,)) at rest, in position mode (test set-up only)."""
        with self._lock:
            self.plant.q = np.array(q, float)
            self.plant.qd[:] = 0.0
            self.plant.q_target = self.plant.q.copy()
            self.plant._refresh()

    # -- loop ------------------------------------------------------------------------------------
    def _run(self) -> None:
        # The plant is integrated up to "now" whenever a frame arrives, so it runs while the host waits
        # for replies instead of competing with the host's wake-ups; with no traffic the thread still
        # wakes every IDLE_WAKE s so watchdogs and hard stops act on a silent host.
        while self._running:
            timeout = IDLE_WAKE
            if self._outbox:
                timeout = max(0.0, min(timeout, self._outbox[0][0] - self._t))
            try:
                msg = self.link.recv(timeout)
            except LinkError as exc:
                self.link_error = str(exc)
                break
            with self._lock:
                self._advance(self.clock() - self._t0)
                if msg is not None:
                    self._incoming(msg)
                self._flush()

    def deliver(self, msg: p.Message) -> None:
        """Handle one message now, without a thread (unit tests; replies go out on the link)."""
        with self._lock:
            if self._t0 is None:
                self._t0 = self.clock()
            self._incoming(msg)
            self._flush()

    def run_for(self, seconds: float) -> None:
        """Advance the plant by ``seconds`` of fake time without a thread (unit tests)."""
        with self._lock:
            if self._t0 is None:
                self._t0 = self.clock()
            self._advance(self._t + seconds + 1e-9)
            self._flush()

    def _advance(self, t_target: float) -> None:
        dt = self.cfg.dt
        # whole substeps counted as an integer, so the time never drifts; a hair of float slack makes a
        # 10 ms cycle exactly 10 substeps
        n = int(t_target / dt + 1e-6) - self._steps
        while n > 0:
            k = min(n, 5)  # actuator rules are checked between batches of at most 5 ms
            self._rules()
            hits = self.plant.step(k)
            self._steps += k
            self._t = self._steps * dt
            n -= k
            for j in hits:
                if self.actuators[j].fault == p.ErrorKind.NONE:
                    self._fault(j, p.ErrorKind.POSITION_LIMITATION)
            if np.max(np.abs(self.plant.qd)) > MOVING_SPEED:
                self.log.last_motion_t = self._t
                self.log.last_motion_received = self.log.received
        if self._t0 is not None:
            self._truth.append((self._t0 + self._t, self.plant.q.copy()))

    def _rules(self) -> None:
        for j, a in enumerate(self.actuators):
            if not a.torque_mode:
                continue
            if self._t - a.last_torque_t > self.cfg.watchdog_timeout:
                self._to_position(j, "inactivity watchdog")
            elif a.safety_factor < 1.0 and abs(self.plant.qd[j]) > a.safety_factor * self.vmax[j]:
                self._to_position(j, "speed safety")

    def _to_position(self, j: int, reason: str) -> None:
        a = self.actuators[j]
        if a.torque_mode:
            a.torque_mode = False
            self.log.mode_events.append((self._t, j, "position", reason))
        self.plant.torque_joint[j] = False
        self.plant.q_target[j] = self.plant.q[j]
        self.plant.ff_velocity[j] = 0.0
        if reason == "fault":
            self.plant.qd[j] = 0.0  # the brake holds a faulted joint

    def _fault(self, j: int, kind: p.ErrorKind) -> None:
        a = self.actuators[j]
        a.fault = kind
        self._to_position(j, "fault")
        self.log.errors.append((self._t, j, kind))
        self._emit(p.error_report(a.address, kind))

    # -- frames ----------------------------------------------------------------------------------
    def _incoming(self, msg: p.Message) -> None:
        f = self.faults
        if f.deaf:
            return
        if f.drop_rate > 0 and self._rng.random() < f.drop_rate:
            self.log.dropped += 1
            return
        if msg.destination not in p.JOINT_ADDRESSES:
            return
        self.log.received += 1
        self.log.by_command[msg.command] = self.log.by_command.get(msg.command, 0) + 1
        j = msg.destination - p.JOINT_ADDRESSES[0]
        try:
            self._handle(j, msg)
        except p.ProtocolError:
            self.log.refused_commands += 1
            self._emit(p.nack(msg.destination, msg.command))

    def _handle(self, j: int, msg: p.Message) -> None:
        handler = self._handlers.get(msg.command)
        if handler is None:
            self.log.refused_commands += 1
            self._emit(p.nack(self.actuators[j].address, msg.command))
            return
        handler(j, self.actuators[j], msg)

    # -- the actuators' command handlers (one per command of the low-level message set) ---------------
    def _command_table(self) -> dict:
        C = p.Command
        table = {
            C.GET_ACTUALPOSITION: self._on_get_position,
            C.GET_POSITION_COMMAND: self._on_position_command,
            C.GET_POSITION_COMMAND_ALL_VALUES: self._on_position_command,
            C.SEND_POSITION_AND_TORQUE_COMMAND: self._on_torque_command,
            C.SWITCH_CONTROL_MODE_REQUEST: self._on_switch_mode,
            C.GET_TORQUE_VALIDATION_REQUEST: self._on_torque_validation,
            C.SEND_TORQUE_CONFIG_SAFETY: self._on_torque_safety,
            C.CLEAR_FAULT_FLAG: self._on_clear_fault,
        }
        for cmd in (C.SEND_TORQUE_CONFIG_FILTERS, C.SEND_TORQUE_CONFIG_CONTROL_LIMITS,
                    C.SEND_TORQUE_CONFIG_FEEDFORWARD_ADVANCED, C.SEND_TORQUE_CONFIG_CONTROL_PARAM_1,
                    C.SEND_TORQUE_CONFIG_CONTROL_PARAM_2, C.SET_ZERO_TORQUESENSOR):
            table[cmd] = self._on_torque_config
        return table

    def _on_get_position(self, j: int, a: Actuator, msg: p.Message) -> None:
        self._emit(p.encode_state(p.Command.SEND_ACTUALPOSITION, self._state(j)))

    def _on_position_command(self, j: int, a: Actuator, msg: p.Message) -> None:
        target = p.decode_position_command(msg) * D2R
        self.log.commands.append((self._t, j, target))
        if a.fault != p.ErrorKind.NONE:
            self._emit(p.error_report(a.address, a.fault))
        elif j in HARD_STOP_JOINTS and not self.lower[j] <= target <= self.upper[j]:
            self.log.limit_violations += 1
            self._emit(p.error_report(a.address, p.ErrorKind.POSITION_LIMITATION))
        elif not a.torque_mode:
            if abs(target - self.plant.q_target[j]) > 1e-6:
                self.log.last_target_change_t = self._t
                self.log.last_target_change_received = self.log.received
            self._feedforward(j, target)
            self.plant.q_target[j] = target
        if msg.command == p.Command.GET_POSITION_COMMAND:
            s = self._state(j)
            self._emit(p.encode_position_current(a.address, s.current, s.position))
        else:
            self._emit_all_values(j)

    def _on_torque_command(self, j: int, a: Actuator, msg: p.Message) -> None:
        tc = p.decode_torque_command(msg)
        self.log.max_torque_seen[j] = max(self.log.max_torque_seen[j], abs(tc.torque))
        if a.fault != p.ErrorKind.NONE:
            self._emit(p.error_report(a.address, a.fault))
        elif a.torque_mode:
            a.torque_cmd = min(max(float(tc.torque), -a.max_torque), a.max_torque)
            a.last_torque_t = self._t
            self.plant.tau_motor[j] = a.torque_cmd
        elif (abs(tc.torque) <= self.cfg.zero_torque_threshold
              and abs(self.faults.torque_sensor_offset[j]) <= self.cfg.zero_torque_threshold):
            a.zero_check_t = self._t  # the zero-torque sensor check before a switch
        else:
            a.zero_check_t = -1e9
        self._emit_all_values(j)

    def _on_switch_mode(self, j: int, a: Actuator, msg: p.Message) -> None:
        mode = p.decode_switch_mode_request(msg)
        if mode == p.ControlMode.POSITION:
            self._to_position(j, "host request")
            self._emit(p.switch_mode_reply(a.address, p.ControlModeReply.POSITION))
            return
        if a.torque_mode:
            # already there (the host resends when a reply is lost): confirm again
            self._emit(p.switch_mode_reply(a.address, p.ControlModeReply.TORQUE))
            return
        ok = (a.fault == p.ErrorKind.NONE
              and self._t - a.zero_check_t <= self.cfg.zero_check_validity
              and abs(self.plant.qd[j]) <= self.cfg.switch_max_speed)
        if ok:
            self.log.mode_events.append((self._t, j, "torque", "host request"))
            a.torque_mode = True
            a.torque_cmd = 0.0
            a.last_torque_t = self._t
            self.plant.tau_motor[j] = 0.0
            self.plant.torque_joint[j] = True
        a.zero_check_t = -1e9  # a check is good for one switch
        self._emit(p.switch_mode_reply(a.address, p.ControlModeReply.TORQUE if ok else p.ControlModeReply.REFUSED))

    def _on_torque_validation(self, j: int, a: Actuator, msg: p.Message) -> None:
        self._emit(p.torque_validation_reply(a.address, a.torque_mode))

    def _on_torque_safety(self, j: int, a: Actuator, msg: p.Message) -> None:
        a.max_torque, a.safety_factor = p.decode_torque_safety_config(msg)
        self._emit(p.ack(a.address, msg.command))

    def _on_torque_config(self, j: int, a: Actuator, msg: p.Message) -> None:
        a.config[msg.command] = msg.floats()
        self._emit(p.ack(a.address, msg.command))

    def _on_clear_fault(self, j: int, a: Actuator, msg: p.Message) -> None:
        p.decode_clear_fault(msg)
        a.fault = p.ErrorKind.NONE
        self.plant.q_target[j] = self.plant.q[j]
        self._emit(p.ack(a.address, msg.command))

    def _feedforward(self, j: int, target: float) -> None:
        # the stream's speed from the last two commands; it lapses 1.5 intervals after this one, so
        # a stream that stops (or a lost frame) does not carry the arm on
        pl = self.plant
        a = self.actuators[j]
        dt = self._t - a.last_cmd_t
        if 0.0 < dt <= 0.1:
            v = float(self.vmax[j])  # scalar min/max: np.clip on one value costs ten times as much
            pl.ff_velocity[j] = min(max((target - float(pl.q_target[j])) / dt, -v), v)
            pl.ff_until[j] = pl.t + 1.5 * dt
        else:
            pl.ff_velocity[j] = 0.0
        a.last_cmd_t = self._t

    def _state(self, j: int) -> p.ActuatorState:
        r = self._rng
        c = self.cfg
        pl = self.plant
        tau = pl.tau_joint[j] + self.faults.torque_sensor_offset[j] + c.noise_torque * r.standard_normal()
        return p.ActuatorState(
            self.actuators[j].address, current=abs(tau) * 0.1,
            position=(pl.q[j] + c.noise_position * r.standard_normal()) * R2D,
            speed=(pl.qd[j] + c.noise_velocity * r.standard_normal()) * R2D, torque=tau)

    def _emit_all_values(self, j: int) -> None:
        a = self.actuators[j]
        self._emit(p.encode_state(p.Command.SEND_ALL_VALUES_1, self._state(j)))
        if self.cfg.reply_all_values:
            self._emit(p.encode_status2(p.ActuatorStatus2(a.address, 0.0, float(self.plant.q[j] * R2D),
                                                          (0, 0, 1000), int(self.cfg.temperature * 10))))
            self._emit(p.encode_status3(a.address, (0.0, 0.0, 0.0, 0.0)))

    def _emit(self, msg: p.Message) -> None:
        f = self.faults
        if f.deaf or f.silent:
            self.log.unanswered += 1
            return
        if f.drop_rate > 0 and self._rng.random() < f.drop_rate:
            self.log.dropped += 1
            return
        if f.corrupt_rate > 0 and self._rng.random() < f.corrupt_rate:
            raw = bytearray(msg.to_bytes())
            bit = int(self._rng.integers(0, 8 * len(raw)))
            raw[bit // 8] ^= 1 << (bit % 8)
            msg = p.Message.from_bytes(bytes(raw))
            self.log.corrupted += 1
        self._seq += 1
        heapq.heappush(self._outbox, (self._t + f.latency, self._seq, msg))
        if f.latency <= 0:
            self._flush()

    def _flush(self) -> None:
        while self._outbox and self._outbox[0][0] <= self._t + 1e-9:
            _, _, msg = heapq.heappop(self._outbox)
            try:
                self.link.send(msg)
                self.log.sent += 1
            except (LinkError, p.ProtocolError) as exc:
                # a flipped bit in the command id can make a frame CAN cannot carry: lost on the wire
                self.link_error = str(exc)
                self.log.dropped += 1


def make_fake_arm_model(config: FakeArmConfig, spec=None):
    """The fake arm's own ArmModel: the URDF spec with inertia tensors consistent with the declared masses
    (``config.urdf_tensor_masses``), then link masses times ``config.mass_scales``."""
    from jaco_teach.robot.model import ArmModel, load_urdf_spec

    spec = spec if spec is not None else load_urdf_spec()
    return ArmModel(spec.inertia_for_masses(list(config.urdf_tensor_masses)).scaled_masses(list(config.mass_scales)))


def make_fake_arm(link: Link, config: FakeArmConfig, *, driver_model=None, clock=time.monotonic) -> FakeArm:
    # ``clock``: the wall-clock source of the threaded mode; lockstep runs call ``attach(sim_clock)``.
    """A :class:`FakeArm` with its own scaled-mass model and the URDF's limits (from ``driver_model``
    or the default ArmModel)."""
    from jaco_teach.robot.model import ArmModel

    limits = driver_model if driver_model is not None else ArmModel.default()
    return FakeArm(link, config, make_fake_arm_model(config), lower=limits.lower, upper=limits.upper,
                   max_velocity=limits.max_velocity, clock=clock)

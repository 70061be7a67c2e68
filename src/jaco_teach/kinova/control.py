"""What the driver's loop does with the arm's state every cycle: the mode and hold pose, the commands of
the mode, executions (the tracking and settling checks), link loss and reconnection, faults, and the
state changes of torque mode.

:class:`Control` owns the driver's parts (:class:`~.bus.Bus` and its :class:`~.bus.Readings`, the
stream's :class:`~.stream.Limiter`, :class:`~.torque_mode.TorqueMode`) and runs only in the loop thread,
or before the loop starts; :class:`~jaco_teach.kinova.driver.Driver`, the API callers use, queues its
changes into the loop (``CycleLoop.call``) and reads the state under :attr:`Control.lock`.

Units: rad, rad/s, N m, s; arrays of joints have shape (6,) in joint order 1..6.
"""
from __future__ import annotations

import logging
import threading
from collections import deque

import numpy as np

from ..clock import Clock
from . import protocol as p
from .bus import Bus, Readings
from .driver_types import (ADDR, STATE_CMDS as _STATE_CMDS, DriverError, ExecutionResult, JointSample, Mode,
                           _Execution, joint_names)
from .link import Link, LinkError
from .stream import Limiter
from .torque_mode import SwitchRefused, TorqueMode

__all__ = ["Control"]

from jaco_teach.config.units import R2D

log = logging.getLogger(__name__)


class Control:
    """The driver's state and what each cycle does with it (see the module).

    ``link``: the bus's link; ``model``: the arm model (limits, ``gravity``); ``cfg``: the
    ``DriverConfig``; ``clock``: the driver's clock. State, read by the driver under ``lock``:
    ``mode``, ``link_ok``, ``fault``, ``message`` (the latest reason), ``hold`` (rad, the pose held
    outside executions), ``exec`` (the running execution or None). Counters: ``missed`` replies,
    ``link_losses``; ``reading_ages`` (s): age of the oldest of the six readings each cycle acted on.
    """

    def __init__(self, link: Link, model, cfg, clock: Clock) -> None:
        self.cfg = cfg
        self.model = model
        self.clock = clock
        lo = np.asarray(model.lower, float)
        hi = np.asarray(model.upper, float)
        self.lower, self.upper = lo, hi
        self.vmax_joint = np.asarray(model.max_velocity, float)  # the joints' own limits (URDF)
        self.vmax = self.vmax_joint * cfg.speed_fraction
        self.tau_max = np.minimum(np.asarray(cfg.torque.max_torque, float), np.asarray(model.max_effort, float))
        self.lock = threading.RLock()
        self.mode = Mode.DISCONNECTED
        self.link_ok = False
        self.fault = False
        self.message = "not connected"
        self.hold = np.zeros(6)
        self.exec: _Execution | None = None
        # the parts: the readings and the traffic that brings them, the position stream's limiter,
        # torque mode
        self.readings = Readings(self.lock)
        self.bus = Bus(link, clock, model, self.readings, trusted=lambda: self.link_ok,
                       on_error=self._on_error, on_torque_lost=self._on_torque_lost)
        self.limiter = Limiter(lo, hi, cfg.joint_limit_margin, self.vmax, cfg.period)
        self.torque = TorqueMode(cfg.torque, cfg.period, model, lo, hi, self.vmax_joint, self.tau_max,
                                 self.bus, self.readings, clock)
        self._silent = np.zeros(6, int)
        self._answering_cycles = 0
        self.missed = 0
        self.link_losses = 0
        self.reading_ages: deque = deque(maxlen=100000)

    @property
    def q(self) -> np.ndarray:
        """The latest measured joints (6,) rad (the readings' own array)."""
        return self.readings.q

    def joint_state(self) -> JointSample:
        """A copy of the latest measured joints."""
        with self.lock:
            r = self.readings
            return JointSample(r.sample_t, r.q.copy(), r.qd.copy(), r.tau.copy())

    def executing(self) -> bool:
        """Whether an execution runs (the loop then needs simulated time to pass)."""
        return self.mode == Mode.EXECUTING

    # -- changes the driver queues into the loop --------------------------------------------------
    def connected(self) -> None:
        """After a successful connect: hold where the arm is."""
        with self.lock:
            self.hold = self.limiter.clip(self.q)
            self.limiter.prev_cmd = self.q.copy()
            self.limiter.prev_t = self.clock()
            self.mode = Mode.HOLD
            self.link_ok = True
            self.message = "connected; holding"

    def hold_at(self, q0: np.ndarray) -> None:
        """Hold exactly ``q0`` (rad) when holding at all."""
        with self.lock:
            if self.mode == Mode.HOLD:
                self.hold = self.limiter.clip(np.asarray(q0, float))

    def begin_execution(self, ex: _Execution) -> None:
        """Start streaming ``ex`` from the next cycle."""
        self.exec = ex
        self.mode = Mode.EXECUTING
        self.message = f"executing a {ex.traj.duration:.2f} s trajectory"

    # -- every cycle ----------------------------------------------------------------------------
    def cycle(self, now: float) -> None:
        """One control cycle at driver time ``now`` (s), in the loop thread: the commands of the mode,
        one transaction with the six actuators, then what the replies mean."""
        mode = self.mode
        ex = self.exec
        extra = []
        if mode == Mode.DEMONSTRATION:
            cmds = self.torque.commands()
            extra.append(self.torque.poll_request())
        else:
            target = self.hold
            if mode == Mode.EXECUTING and ex is not None:
                t = ex.clock.advance(ex.traj, now)
                target = ex.traj.sample(t) if not ex.cancel else self.limiter.prev_cmd
            q_cmd = self.limiter.limit(target, now)
            cmds = {j: p.position_command(a, float(q_cmd[j] * R2D)) for j, a in enumerate(ADDR)}
        budget = self.cfg.period * 0.7 / (self.cfg.retries + 1)
        got = self.bus.transact(cmds, _STATE_CMDS, budget, retries=self.cfg.retries, extra=extra)
        self._account(got, now)
        if self.mode == Mode.EXECUTING:
            self._step_execution(now)
        elif self.mode == Mode.DEMONSTRATION and len(got) == 6:
            self.torque.record(now)
            too_fast = self.torque.too_fast()
            if too_fast:
                self.end_demo(too_fast)
                log.warning("%s", too_fast)
            elif now - self.torque.demo.t0 > self.cfg.torque.max_duration:
                self.end_demo(f"demonstration reached its maximum of {self.cfg.torque.max_duration:.0f} s")

    def cycle_failed(self, exc: BaseException) -> None:
        # called by the loop inside its except block
        if isinstance(exc, LinkError):
            self._lost(f"link error: {exc}")
            return
        log.exception("driver cycle failed")
        with self.lock:
            self.message = f"internal error in the control loop: {exc!r}"

    # -- torque mode: its state changes of the driver ------------------------------------------------
    def enter_torque_mode(self) -> None:
        """In the loop thread: the handshake (:meth:`TorqueMode.enter`), then demonstration mode; on a
        refused switch, hold where the arm is and say why."""
        try:
            self.torque.enter()
        except SwitchRefused as exc:
            with self.lock:
                self.message = str(exc)
                self.hold = self.limiter.clip(self.q)
                self.limiter.prev_cmd = self.q.copy()
            raise
        with self.lock:
            self.mode = Mode.DEMONSTRATION
            self.message = "demonstration: the arm floats on gravity compensation"

    def end_demo(self, why: str) -> None:
        if self.torque.demo is None:
            return
        with self.lock:
            self.torque.store_recording(why)
            self.hold = self.limiter.clip(self.q)
            self.limiter.prev_cmd = self.q.copy()
            self.limiter.prev_t = self.clock()
            if self.mode == Mode.DEMONSTRATION:
                self.mode = Mode.HOLD
            self.message = why if why != "stopped by request" else "demonstration stopped; holding"
        unconfirmed = self.torque.leave()
        if unconfirmed:
            with self.lock:
                self.message += (f" ({joint_names(unconfirmed)} did not confirm position mode; their "
                                  "watchdog returns them to it within 200 ms)")

    def _on_torque_lost(self, j: int) -> None:
        if self.mode == Mode.DEMONSTRATION:
            self.end_demo(f"{joint_names([j])} left torque mode by itself (its inactivity watchdog "
                           "fires after 200 ms without torque commands, or its speed safety); "
                           "holding in position mode")

    # -- bookkeeping of each cycle -----------------------------------------------------------------
    def _account(self, got: dict, now: float) -> None:
        self.reading_ages.append(max(0.0, self.clock() - float(self.readings.birth.min())))
        answered = np.zeros(6, bool)
        answered[list(got)] = True
        self.missed += int(6 - answered.sum())
        self._silent = np.where(answered, 0, self._silent + 1)
        if self.link_ok:
            if self._silent.max() >= self.cfg.silent_cycles:
                silent = [int(j) for j in np.flatnonzero(self._silent >= self.cfg.silent_cycles)]
                n = self.cfg.silent_cycles
                self._lost(f"no feedback from {joint_names(silent)} for {n} cycles "
                           f"({n * self.cfg.period * 1000:.0f} ms)")
        else:
            self._answering_cycles = self._answering_cycles + 1 if answered.all() else 0
            if self._answering_cycles >= self.cfg.reconnect_cycles and self.mode == Mode.LOST:
                self._reconnect(now)

    def _lost(self, why: str) -> None:
        with self.lock:
            if not self.link_ok and self.mode == Mode.LOST:
                return
            self.link_ok = False
            self.link_losses += 1
            self._answering_cycles = 0
            was = self.mode
            self.hold = self.limiter.prev_cmd.copy() if was != Mode.DEMONSTRATION else self.limiter.clip(self.q)
            msg = f"{why}: stopped and holding; will reconnect when the arm answers"
            if was == Mode.DEMONSTRATION:
                self.torque.store_recording(f"demonstration ended: {why}")
            self._finish_execution(False, f"{why}: execution stopped")
            self.mode = Mode.LOST
            self.message = msg
        log.error("%s", msg)

    def _reconnect(self, now: float) -> None:
        # whatever mode the actuators fell back to, ask for position mode and hold where the arm is
        try:
            self.bus.transact({j: p.switch_mode_request(a, p.ControlMode.POSITION) for j, a in enumerate(ADDR)},
                           (p.Command.SWITCH_CONTROL_MODE_REPLY,), self.cfg.torque.handshake_timeout)
        except LinkError:
            return
        with self.lock:
            self.link_ok = True
            self.readings.rejects[:] = 0
            self.hold = self.limiter.clip(self.q)
            self.limiter.prev_cmd = self.q.copy()
            self.limiter.prev_t = now
            self.mode = Mode.FAULT if self.fault else Mode.HOLD
            self.message = "feedback restored; holding the current pose"
        log.warning("feedback restored; holding")

    def _on_error(self, j: int, kind: p.ErrorKind) -> None:
        why = f"{joint_names([j])} reported error {kind.name}"
        with self.lock:
            if self.fault and why in self.message:
                return
            # state first: the traffic below may bring more reports, which must find it set
            self.fault = True
            self.message = f"{why}; holding. Clear the fault once the cause is removed"
            was_demo = self.torque.demo is not None
            self.torque.store_recording(f"demonstration ended: {why}")
            self._finish_execution(False, f"{why}: execution stopped")
            self.hold = self.limiter.clip(self.q)
            self.limiter.prev_cmd = self.q.copy()
            if self.mode != Mode.LOST:
                self.mode = Mode.FAULT
        log.error("%s", why)
        if was_demo:
            self.torque.leave()

    def hold_here(self) -> None:
        with self.lock:
            self.hold = self.limiter.clip(self.limiter.prev_cmd)
            if self.mode == Mode.EXECUTING and self.exec is None:
                self.mode = Mode.HOLD

    def _step_execution(self, now: float) -> None:
        ex = self.exec
        if ex is None:
            self.mode = Mode.HOLD
            return
        t = ex.clock.t_traj
        ex.ts.append(now - ex.clock.t0)
        ex.qs.append(self.q.copy())
        ex.cmds.append(self.limiter.prev_cmd.copy())
        err = np.abs(self.q - self.limiter.prev_cmd)
        ex.max_err = max(ex.max_err, float(err.max()))
        if ex.on_progress is not None:
            try:
                ex.on_progress(min(1.0, t / max(ex.traj.duration, 1e-9)), self.joint_state())
            except Exception:
                log.exception("progress callback failed")
        if ex.cancel:
            self.hold = self.limiter.prev_cmd.copy()
            self._finish_execution(False, "cancelled", cancelled=True)
            self.message = "execution cancelled; holding"
            return
        if err.max() > self.cfg.tracking_tolerance:
            j = int(np.argmax(err))
            why = (f"tracking error {err[j] * R2D:.1f} deg on joint {j + 1} exceeded "
                   f"{self.cfg.tracking_tolerance * R2D:.1f} deg")
            self.hold = self.limiter.clip(self.q)
            self.limiter.prev_cmd = self.q.copy()
            self._finish_execution(False, why)
            self.message = f"{why}; stopped and holding"
            return
        if t >= ex.traj.duration:
            goal = self.limiter.clip(ex.traj.q[-1])
            off = np.abs(self.q - goal)
            if ex.finished_t is None:
                ex.finished_t = now
            if off.max() <= self.cfg.goal_tolerance:
                self.hold = goal
                self._finish_execution(True, "")
                self.message = "trajectory done; holding"
            elif now - ex.finished_t > self.cfg.settle_timeout:
                j = int(np.argmax(off))
                why = (f"arm did not settle: joint {j + 1} is {off[j] * R2D:.1f} deg from the goal after "
                       f"{self.cfg.settle_timeout:.1f} s")
                self.hold = goal
                self._finish_execution(False, why)
                self.message = f"{why}; holding"

    def _finish_execution(self, ok: bool, error: str, cancelled: bool = False) -> None:
        ex = self.exec
        if ex is None:
            return
        self.exec = None
        if self.mode == Mode.EXECUTING:
            self.mode = Mode.HOLD
        ex.result = ExecutionResult(np.array(ex.ts), np.array(ex.qs).reshape(-1, 6),
                                    np.array(ex.cmds).reshape(-1, 6), ok, error, cancelled, ex.max_err,
                                    ex.clock.held_back,
                                    t_start=ex.clock.t0 if ex.clock.t0 is not None else 0.0)
        ex.done.set()

    def clear_fault(self) -> None:
        got = self.bus.transact({j: p.clear_fault(a) for j, a in enumerate(ADDR)}, (p.Command.ACK, p.Command.NACK),
                             self.cfg.torque.handshake_timeout, retries=2)
        missing = [j for j in range(6) if j not in got or got[j].command != p.Command.ACK]
        if missing:
            raise DriverError(f"{joint_names(missing)} did not acknowledge clearing the fault")
        with self.lock:
            self.fault = False
            self.hold = self.limiter.clip(self.q)
            self.limiter.prev_cmd = self.q.copy()
            self.limiter.prev_t = self.clock()
            if self.mode == Mode.FAULT:
                self.mode = Mode.HOLD
            self.message = "fault cleared; holding"

"""The ROS-free Jaco2 driver: one control loop that owns the link, and a small blocking API around it.

Every cycle (``config.rate_hz``, 100 Hz by default, up to 333 Hz) the loop sends one command to each
actuator (a position command, or in demonstration a torque command with our model's gravity
torques), collects every actuator's state reply (resending to the ones that did not answer, up to
``config.retries`` times within the cycle) and acts on what it got. All traffic happens in the loop
thread; API calls from other threads are queued into it, so no two threads ever talk on the link.

Safety rules that hold whatever a caller asks:
- every position sent lies ``joint_limit_margin`` inside the joint limits and moves from the previous
  one no faster than ``speed_fraction`` x the joint's speed limit;
- every torque sent is bounded by the configured and the URDF's maximum torque;
- feedback silent for ``silent_cycles`` cycles stops any motion and holds; the loop reconnects by
  itself once every actuator answers again for ``reconnect_cycles`` cycles;
- an actuator's error report stops everything and holds until :meth:`Driver.clear_fault`;
- in demonstration (torque mode) a joint nearing its speed limit is braked, and one that passes it ends
  the demonstration, so a hand cannot swing the arm faster than position mode may move it.

Readings are fresh: every cycle first drains whatever arrived since the last one and uses the newest
state per actuator; no reply is left in the receive queue to be read later as current.

Time: every wait is on the driver's :class:`~jaco_teach.clock.Clock`. On the wall clock (a real arm) the
loop sleeps to its schedule; on a :class:`~jaco_teach.clock.SimClock` (the lockstep simulation) the loop
is the simulation's stepper: it advances simulated time one period per cycle when there is work (an
execution, a queued request, a caller waiting on the clock) and stands still otherwise.

Parts, one job each: :mod:`.cycle_loop` (the loop thread: scheduling, calls queued into it),
:mod:`.bus` (request/reply transactions with the actuators, the readings they bring), :mod:`.stream`
(pure: the trajectory's own clock and the command limiter), :mod:`.torque_mode` (the demonstration's
handshakes, gravity command and recording). This module is the API callers use and what each cycle
does with the arm's state: mode, hold pose, executions, link loss, faults.

Units: rad, rad/s, N m, s; arrays of joints have shape (6,) in joint order 1..6.
"""
from __future__ import annotations

import logging
import threading
from collections import deque
from typing import Callable

import numpy as np

from ..clock import Clock, WallClock
from . import protocol as p
from .bus import Bus, Readings
from .cycle_loop import CycleLoop
from .driver_types import (ADDR, STATE_CMDS as _STATE_CMDS, DriverError, DriverStatus, ExecutionResult,
                           JointSample, Mode, Recording, _Execution, joint_names)
from .link import Link, LinkError
from .settings import DriverConfig
from .stream import Limiter, TrajectoryClock
from .torque_mode import SwitchRefused, TorqueMode
from .trajectory import JointTrajectory, TrajectoryError, min_jerk_move, validate_trajectory

__all__ = ["Driver", "DriverError", "DriverStatus", "ExecutionResult", "JointSample", "Mode", "Recording"]

R2D = 180.0 / np.pi

log = logging.getLogger("jaco_teach.kinova.driver")


class Driver:
    """Driver of one 6-DOF Jaco2 over ``link``.

    ``model``: our arm model (``gravity``, ``lower``, ``upper``, ``max_velocity``, ``max_effort``),
    e.g. ``ArmModel.default()`` or one with the declared payload. ``clock``: a
    :class:`~jaco_teach.clock.Clock` (the wall clock by default; a simulation's SimClock, which the loop
    then steps).
    """

    def __init__(self, link: Link, model, config: DriverConfig | None = None, clock: Clock | None = None) -> None:
        self.link = link
        self.model = model
        self.cfg = config or DriverConfig()
        self.clock: Clock = clock if clock is not None else WallClock()
        lo = np.asarray(model.lower, float)
        hi = np.asarray(model.upper, float)
        self.lower = lo
        self.upper = hi
        self.vmax_joint = np.asarray(model.max_velocity, float)  # the joints' own limits (URDF)
        self.vmax = self.vmax_joint * self.cfg.speed_fraction
        self.tau_max = np.minimum(np.asarray(self.cfg.torque.max_torque, float), np.asarray(model.max_effort, float))
        self._lock = threading.RLock()
        self._mode = Mode.DISCONNECTED
        self._link_ok = False
        self._fault = False
        self._message = "not connected"
        # the parts, each with its one job: the readings and the traffic that brings them, the position
        # stream's limiter, torque mode, and the loop thread that schedules the cycles
        self._readings = Readings(self._lock)
        self._bus = Bus(link, self.clock, model, self._readings, trusted=lambda: self._link_ok,
                        on_error=self._on_error, on_torque_lost=self._on_torque_lost)
        self._limiter = Limiter(lo, hi, self.cfg.joint_limit_margin, self.vmax, self.cfg.period)
        self._torque = TorqueMode(self.cfg.torque, self.cfg.period, model, lo, hi, self.vmax_joint, self.tau_max,
                                  self._bus, self._readings, self.clock)
        self._loop = CycleLoop(self.clock, self.cfg.period, self._cycle, busy=lambda: self._mode == Mode.EXECUTING,
                               on_failure=self._cycle_failed, after=self._notify_listeners,
                               realtime_priority=self.cfg.realtime_priority)
        self._silent = np.zeros(6, int)
        self._answering_cycles = 0
        self._hold = np.zeros(6)
        self._exec: _Execution | None = None
        self.missed = 0
        self.link_losses = 0
        # age (s) of the oldest of the six readings the cycle acted on: how long it had waited on the host
        self.reading_ages: deque = deque(maxlen=100000)
        self._listeners: list[Callable[[JointSample], None]] = []

    # -- what the parts count and measure, under the driver's old names ---------------------------
    q = property(lambda self: self._readings.q, doc="Latest measured joints (6,) rad (the loop's array).")
    qd = property(lambda self: self._readings.qd, doc="Latest measured joint speeds (6,) rad/s.")
    tau = property(lambda self: self._readings.tau, doc="Latest measured joint torques (6,) N m.")
    rejected = property(lambda self: self._bus.rejected, doc="Replies refused (corrupt or implausible).")
    stale_replies = property(lambda self: self._bus.stale_replies,
                             doc="State replies that came in after their cycle (drained, not lost).")
    cycles = property(lambda self: self._loop.cycles, doc="Control cycles run.")
    overruns = property(lambda self: self._loop.overruns, doc="Cycles more than one period late.")
    cycle_starts = property(lambda self: self._loop.cycle_starts, doc="Start times (driver s) of the last cycles.")
    cycle_lateness = property(lambda self: self._loop.cycle_lateness, doc="Lateness (s) of the last cycles.")
    cycle_busy = property(lambda self: self._loop.cycle_busy, doc="Time (s) the last cycles took.")

    # -- public API ------------------------------------------------------------------------------
    def connect(self) -> None:
        """Read every actuator's position and hold there; DriverError when some do not answer.

        Also asks every actuator for position mode (a previous program may have left torque mode on).
        Call before :meth:`start`, or again while the loop is stopped.
        """
        if self._loop.running:
            raise DriverError("connect() while the control loop runs; the loop reconnects by itself")
        try:
            got = self._bus.transact({j: p.position_request(a) for j, a in enumerate(ADDR)}, _STATE_CMDS,
                                 self.cfg.connect_timeout, retries=2)
        except LinkError as exc:
            raise DriverError(f"cannot reach the arm: {exc}") from exc
        missing = [j for j in range(6) if j not in got]
        if missing:
            raise DriverError(f"actuators {joint_names(missing)} did not answer a position request within "
                              f"{self.cfg.connect_timeout:.2f} s: is the arm on, and are the link's interface "
                              "and channel right?")
        self._as_driver_error(lambda: self._bus.transact(
            {j: p.switch_mode_request(a, p.ControlMode.POSITION) for j, a in enumerate(ADDR)},
            (p.Command.SWITCH_CONTROL_MODE_REPLY,), self.cfg.torque.handshake_timeout))
        with self._lock:
            self._hold = self._limiter.clip(self.q)
            self._limiter.prev_cmd = self.q.copy()
            self._limiter.prev_t = self.clock()
            self._mode = Mode.HOLD
            self._link_ok = True
            self._message = "connected; holding"

    def start(self) -> None:
        """Start the control loop thread (after :meth:`connect`)."""
        if self._mode == Mode.DISCONNECTED:
            raise DriverError("start() before connect()")
        self._loop.start()

    def close(self) -> None:
        """Leave torque mode if needed, stop the loop (the link stays open: its owner closes it)."""
        if not self._loop.running:
            return
        if self._torque.demo is not None:
            try:
                self.stop_demonstration()
            except DriverError as exc:
                log.warning("leaving torque mode on close: %s", exc)
        self._loop.stop(timeout=2.0)

    def add_listener(self, fn: Callable[[JointSample], None]) -> None:
        """Call ``fn(sample)`` in the loop thread after every cycle (keep it short; exceptions are logged)."""
        self._listeners.append(fn)

    def joint_state(self) -> JointSample:
        """The latest measured joints."""
        with self._lock:
            r = self._readings
            return JointSample(r.sample_t, r.q.copy(), r.qd.copy(), r.tau.copy())

    def status(self) -> DriverStatus:
        """Mode, link health, fault and the latest reason, with counters."""
        with self._lock:
            return DriverStatus(self._mode, self._link_ok, self._fault, self._message, self.cycles,
                                self.missed, self.rejected, self.overruns, self.achieved_rate())

    def achieved_rate(self, window: int = 200) -> float:
        """Cycles per second over the last ``window`` cycles (0 before two cycles)."""
        c = list(self.cycle_starts)[-window:]
        return (len(c) - 1) / (c[-1] - c[0]) if len(c) > 1 and c[-1] > c[0] else 0.0

    def execute(self, traj, on_progress: Callable[[float, JointSample], None] | None = None,
                approach: bool = False) -> ExecutionResult:
        """Follow ``traj`` (``t`` (N,) s, ``q`` (N, 6) rad, optional ``qd``) by streaming position commands;
        blocks until it ends, fails or :meth:`cancel` is called.

        Refuses (``TrajectoryError``) malformed, non-finite, beyond-limit or too-fast trajectories, and
        (``DriverError``) any start farther than ``start_tolerance`` from the arm unless ``approach``,
        which first moves there at ``home_speed_fraction`` of the speed limits and then holds the start
        until the arm rests on it (``start_settle_tolerance_deg``, then ``start_hold`` s): every movement
        so approached starts from the same state, whatever the arm did before (the two movements of a
        pair are compared from the same start).
        ``on_progress(fraction, sample)`` is called from the loop thread every cycle.
        """
        jt = validate_trajectory(traj, lower=self.lower, upper=self.upper, max_velocity=self.vmax,
                                 max_duration=self.cfg.max_trajectory_duration,
                                 max_points=self.cfg.max_trajectory_points)
        self._require_mode("execute a trajectory")
        gap = np.abs(jt.q[0] - self.joint_state().q)
        if np.max(gap) > self.cfg.start_tolerance:
            if not approach:
                j = int(np.argmax(gap))
                raise DriverError(f"trajectory starts {gap[j] * R2D:.1f} deg away from the arm on joint {j + 1} "
                                  f"(tolerance {self.cfg.start_tolerance * R2D:.1f} deg); move there first")
            first = self.move_to(jt.q[0])
            if not first.ok:
                return first
        elif approach and np.max(gap) > self.cfg.start_settle_tolerance:
            first = self.move_to(jt.q[0])  # close, but the hold target is elsewhere: move it onto the start
            if not first.ok:
                return first
        if approach:
            self._settle_at(jt.q[0])
        return self._run_execution(jt, on_progress)

    def _settle_at(self, q0: np.ndarray) -> None:
        """Hold until the arm rests within ``start_settle_tolerance`` of ``q0`` (at most ``settle_wait`` s),
        then ``start_hold`` s more, on the driver's clock."""
        tol, still = self.cfg.start_settle_tolerance, self.cfg.still_speed

        def hold_the_start() -> None:
            # hold exactly the start, not a reading near it: a hold taken from a reading (after connect
            # or a reconnect) is off by the sensor noise, and the movement would start from there
            with self._lock:
                if self._mode == Mode.HOLD:
                    self._hold = self._limiter.clip(np.asarray(q0, float))

        self._call(hold_the_start)

        def resting() -> bool:
            s = self.joint_state()
            return float(np.max(np.abs(s.q - q0))) < tol and float(np.max(np.abs(s.qd))) < still

        self.clock.run_until(resting, self.cfg.settle_wait, step=self.cfg.period)
        self.clock.sleep(self.cfg.start_hold)

    def move_to(self, q_goal, speed_fraction: float | None = None) -> ExecutionResult:
        """Minimum-jerk move to ``q_goal`` (6,) rad at ``speed_fraction`` of the speed limits (blocks)."""
        q_goal = np.asarray(q_goal, float)
        if q_goal.shape != (6,) or not np.all(np.isfinite(q_goal)):
            raise TrajectoryError(f"goal must be 6 finite joint angles in rad, got {q_goal!r}")
        if np.any(q_goal < self.lower) or np.any(q_goal > self.upper):
            j = int(np.flatnonzero((q_goal < self.lower) | (q_goal > self.upper))[0])
            raise TrajectoryError(f"goal puts joint {j + 1} at {q_goal[j] * R2D:.1f} deg, beyond its limits")
        self._require_mode("move")
        frac = self.cfg.home_speed_fraction if speed_fraction is None else float(speed_fraction)
        if not 0.0 < frac <= 1.0:
            raise TrajectoryError(f"speed fraction must be in (0, 1], got {speed_fraction}")
        # an arm still catching up with the end of a fast swing would trip the tracking check here
        self.wait_until_still()
        q_goal = self._limiter.clip(q_goal)
        jt = min_jerk_move(self.joint_state().q, q_goal, self.vmax * frac, rate_hz=self.cfg.rate_hz)
        return self._run_execution(jt, None)

    def wait_until_still(self, max_wait: float | None = None, speed: float | None = None) -> bool:
        """Wait (at most ``max_wait`` s of the driver's clock) until every joint moves slower than
        ``speed`` rad/s; True when it did. Defaults: ``settle_wait`` and ``still_speed_deg`` of the config."""
        max_wait = self.cfg.settle_wait if max_wait is None else float(max_wait)
        speed = self.cfg.still_speed if speed is None else float(speed)
        return self.clock.run_until(lambda: float(np.max(np.abs(self.joint_state().qd))) < speed, max_wait,
                                    step=self.cfg.period)

    def reading_age(self) -> float:
        """Age (s) of the oldest reading the last cycle acted on (how long it waited on the host)."""
        return float(self.reading_ages[-1]) if self.reading_ages else 0.0

    def home(self) -> ExecutionResult:
        """Move to the configured home pose (blocks)."""
        return self.move_to(np.asarray(self.cfg.home))

    def cancel(self) -> None:
        """Stop a running execution where the arm is (its result says cancelled)."""
        ex = self._exec
        if ex is not None:
            ex.cancel = True

    def stop(self) -> None:
        """Stop everything and hold the current pose: cancels an execution, ends a demonstration
        (its recording is kept for :meth:`stop_demonstration`)."""
        self.cancel()
        if self._torque.demo is not None:
            self._call(lambda: self._end_demo("stopped by request"))
        else:
            self._call(self._hold_here)

    def start_demonstration(self) -> None:
        """Enter torque mode through the arm's handshake and float the arm on our gravity model.

        Raises DriverError saying why when the arm refuses (the driver then holds in position mode).
        An arm still moving after a swing is first let come to rest (actuators refuse the switch while
        a joint moves).
        """
        self._require_mode("start a demonstration")
        self.wait_until_still()
        self._call(self._enter_torque_mode)

    def stop_demonstration(self) -> Recording:
        """Back to position mode holding the pose; returns the recording (also one that ended by
        itself, e.g. on a drop-out, and was not collected yet)."""
        if self._torque.demo is not None:
            self._call(lambda: self._end_demo("stopped by request"))
        with self._lock:
            rec = self._torque.take_recording()
        if rec is None:
            raise DriverError("no demonstration to stop: none was started, or its recording was already returned")
        return rec

    def set_gravity_scale(self, scale: float) -> None:
        """Scale of our gravity torques in demonstration (1 = full compensation; tests use 0)."""
        if not (isinstance(scale, (int, float)) and 0.0 <= scale <= 1.5):
            raise ValueError(f"gravity scale must be within 0..1.5, got {scale!r}")
        self._torque.gravity_scale = float(scale)

    def clear_fault(self) -> None:
        """Clear every actuator's fault flag and hold the current pose; DriverError if one does not ack."""
        self._call(self._clear_fault)

    # -- helpers for the API ---------------------------------------------------------------------
    def _require_mode(self, what: str) -> None:
        if not self._loop.running:
            raise DriverError(f"cannot {what}: the control loop is not running (connect() and start() first)")
        mode = self._mode
        if mode != Mode.HOLD:
            raise DriverError(f"cannot {what} while the driver is in {mode.value} mode: {self._message}")

    def _call(self, fn, timeout: float = 5.0):
        """Run ``fn`` in the loop thread before its next cycle and return its result (or raise its error;
        a link error as DriverError)."""
        return self._as_driver_error(lambda: self._loop.call(fn, timeout))

    @staticmethod
    def _as_driver_error(fn):
        try:
            return fn()
        except LinkError as exc:
            raise DriverError(f"link error: {exc}") from exc

    def _run_execution(self, jt: JointTrajectory, on_progress) -> ExecutionResult:
        ex = _Execution(jt, on_progress, TrajectoryClock(self.cfg.period, self.cfg.resume_acceleration))

        def begin():
            self._require_mode("execute a trajectory")
            self._exec = ex
            self._mode = Mode.EXECUTING
            self._message = f"executing a {jt.duration:.2f} s trajectory"

        self._call(begin)
        limit = jt.duration + self.cfg.settle_timeout + 5.0
        if not self.clock.wait(ex.done, limit):
            self.cancel()
            self.clock.wait(ex.done, 1.0)
        if ex.result is None:
            return ExecutionResult(np.array(ex.ts), np.array(ex.qs).reshape(-1, 6), np.array(ex.cmds).reshape(-1, 6),
                                   False, "the control loop did not finish the execution")
        return ex.result

    # -- the loop's cycle ----------------------------------------------------------------------------
    def _cycle(self, now: float) -> None:
        """One control cycle at driver time ``now`` (s), in the loop thread: the commands of the mode,
        one transaction with the six actuators, then what the replies mean."""
        mode = self._mode
        ex = self._exec
        extra = []
        if mode == Mode.DEMONSTRATION:
            cmds = self._torque.commands()
            extra.append(self._torque.poll_request())
        else:
            target = self._hold
            if mode == Mode.EXECUTING and ex is not None:
                t = ex.clock.advance(ex.traj, now)
                target = ex.traj.sample(t) if not ex.cancel else self._limiter.prev_cmd
            q_cmd = self._limiter.limit(target, now)
            cmds = {j: p.position_command(a, float(q_cmd[j] * R2D)) for j, a in enumerate(ADDR)}
        budget = self.cfg.period * 0.7 / (self.cfg.retries + 1)
        got = self._bus.transact(cmds, _STATE_CMDS, budget, retries=self.cfg.retries, extra=extra)
        self._account(got, now)
        if self._mode == Mode.EXECUTING:
            self._step_execution(now)
        elif self._mode == Mode.DEMONSTRATION and len(got) == 6:
            self._torque.record(now)
            too_fast = self._torque.too_fast()
            if too_fast:
                self._end_demo(too_fast)
                log.warning("%s", too_fast)
            elif now - self._torque.demo.t0 > self.cfg.torque.max_duration:
                self._end_demo(f"demonstration reached its maximum of {self.cfg.torque.max_duration:.0f} s")

    def _cycle_failed(self, exc: BaseException) -> None:
        # called by the loop inside its except block
        if isinstance(exc, LinkError):
            self._lost(f"link error: {exc}")
            return
        log.exception("driver cycle failed")
        with self._lock:
            self._message = f"internal error in the control loop: {exc!r}"

    def _notify_listeners(self) -> None:
        sample = self.joint_state()
        for fn in self._listeners:
            try:
                fn(sample)
            except Exception:
                log.exception("driver listener failed")

    # -- torque mode: its state changes of the driver ------------------------------------------------
    def _enter_torque_mode(self) -> None:
        """In the loop thread: the handshake (:meth:`TorqueMode.enter`), then demonstration mode; on a
        refused switch, hold where the arm is and say why."""
        self._require_mode("start a demonstration")
        try:
            self._torque.enter()
        except SwitchRefused as exc:
            with self._lock:
                self._message = str(exc)
                self._hold = self._limiter.clip(self.q)
                self._limiter.prev_cmd = self.q.copy()
            raise
        with self._lock:
            self._mode = Mode.DEMONSTRATION
            self._message = "demonstration: the arm floats on gravity compensation"

    def _end_demo(self, why: str) -> None:
        if self._torque.demo is None:
            return
        with self._lock:
            self._torque.store_recording(why)
            self._hold = self._limiter.clip(self.q)
            self._limiter.prev_cmd = self.q.copy()
            self._limiter.prev_t = self.clock()
            if self._mode == Mode.DEMONSTRATION:
                self._mode = Mode.HOLD
            self._message = why if why != "stopped by request" else "demonstration stopped; holding"
        unconfirmed = self._torque.leave()
        if unconfirmed:
            with self._lock:
                self._message += (f" ({joint_names(unconfirmed)} did not confirm position mode; their "
                                  "watchdog returns them to it within 200 ms)")

    def _on_torque_lost(self, j: int) -> None:
        if self._mode == Mode.DEMONSTRATION:
            self._end_demo(f"{joint_names([j])} left torque mode by itself (its inactivity watchdog "
                           "fires after 200 ms without torque commands, or its speed safety); "
                           "holding in position mode")

    # -- bookkeeping of each cycle -----------------------------------------------------------------
    def _account(self, got: dict, now: float) -> None:
        self.reading_ages.append(max(0.0, self.clock() - float(self._readings.birth.min())))
        answered = np.zeros(6, bool)
        answered[list(got)] = True
        self.missed += int(6 - answered.sum())
        self._silent = np.where(answered, 0, self._silent + 1)
        if self._link_ok:
            if self._silent.max() >= self.cfg.silent_cycles:
                silent = [int(j) for j in np.flatnonzero(self._silent >= self.cfg.silent_cycles)]
                n = self.cfg.silent_cycles
                self._lost(f"no feedback from {joint_names(silent)} for {n} cycles "
                           f"({n * self.cfg.period * 1000:.0f} ms)")
        else:
            self._answering_cycles = self._answering_cycles + 1 if answered.all() else 0
            if self._answering_cycles >= self.cfg.reconnect_cycles and self._mode == Mode.LOST:
                self._reconnect(now)

    def _lost(self, why: str) -> None:
        with self._lock:
            if not self._link_ok and self._mode == Mode.LOST:
                return
            self._link_ok = False
            self.link_losses += 1
            self._answering_cycles = 0
            was = self._mode
            self._hold = self._limiter.prev_cmd.copy() if was != Mode.DEMONSTRATION else self._limiter.clip(self.q)
            msg = f"{why}: stopped and holding; will reconnect when the arm answers"
            if was == Mode.DEMONSTRATION:
                self._torque.store_recording(f"demonstration ended: {why}")
            self._finish_execution(False, f"{why}: execution stopped")
            self._mode = Mode.LOST
            self._message = msg
        log.error("%s", msg)

    def _reconnect(self, now: float) -> None:
        # whatever mode the actuators fell back to, ask for position mode and hold where the arm is
        try:
            self._bus.transact({j: p.switch_mode_request(a, p.ControlMode.POSITION) for j, a in enumerate(ADDR)},
                           (p.Command.SWITCH_CONTROL_MODE_REPLY,), self.cfg.torque.handshake_timeout)
        except LinkError:
            return
        with self._lock:
            self._link_ok = True
            self._readings.rejects[:] = 0
            self._hold = self._limiter.clip(self.q)
            self._limiter.prev_cmd = self.q.copy()
            self._limiter.prev_t = now
            self._mode = Mode.FAULT if self._fault else Mode.HOLD
            self._message = "feedback restored; holding the current pose"
        log.warning("feedback restored; holding")

    def _on_error(self, j: int, kind: p.ErrorKind) -> None:
        why = f"{joint_names([j])} reported error {kind.name}"
        with self._lock:
            if self._fault and why in self._message:
                return
            # state first: the traffic below may bring more reports, which must find it set
            self._fault = True
            self._message = f"{why}; holding. Clear the fault once the cause is removed"
            was_demo = self._torque.demo is not None
            self._torque.store_recording(f"demonstration ended: {why}")
            self._finish_execution(False, f"{why}: execution stopped")
            self._hold = self._limiter.clip(self.q)
            self._limiter.prev_cmd = self.q.copy()
            if self._mode != Mode.LOST:
                self._mode = Mode.FAULT
        log.error("%s", why)
        if was_demo:
            self._torque.leave()

    def _hold_here(self) -> None:
        with self._lock:
            self._hold = self._limiter.clip(self._limiter.prev_cmd)
            if self._mode == Mode.EXECUTING and self._exec is None:
                self._mode = Mode.HOLD

    def _step_execution(self, now: float) -> None:
        ex = self._exec
        if ex is None:
            self._mode = Mode.HOLD
            return
        t = ex.clock.t_traj
        ex.ts.append(now - ex.clock.t0)
        ex.qs.append(self.q.copy())
        ex.cmds.append(self._limiter.prev_cmd.copy())
        err = np.abs(self.q - self._limiter.prev_cmd)
        ex.max_err = max(ex.max_err, float(err.max()))
        if ex.on_progress is not None:
            try:
                ex.on_progress(min(1.0, t / max(ex.traj.duration, 1e-9)), self.joint_state())
            except Exception:
                log.exception("progress callback failed")
        if ex.cancel:
            self._hold = self._limiter.prev_cmd.copy()
            self._finish_execution(False, "cancelled", cancelled=True)
            self._message = "execution cancelled; holding"
            return
        if err.max() > self.cfg.tracking_tolerance:
            j = int(np.argmax(err))
            why = (f"tracking error {err[j] * R2D:.1f} deg on joint {j + 1} exceeded "
                   f"{self.cfg.tracking_tolerance * R2D:.1f} deg")
            self._hold = self._limiter.clip(self.q)
            self._limiter.prev_cmd = self.q.copy()
            self._finish_execution(False, why)
            self._message = f"{why}; stopped and holding"
            return
        if t >= ex.traj.duration:
            goal = self._limiter.clip(ex.traj.q[-1])
            off = np.abs(self.q - goal)
            if ex.finished_t is None:
                ex.finished_t = now
            if off.max() <= self.cfg.goal_tolerance:
                self._hold = goal
                self._finish_execution(True, "")
                self._message = "trajectory done; holding"
            elif now - ex.finished_t > self.cfg.settle_timeout:
                j = int(np.argmax(off))
                why = (f"arm did not settle: joint {j + 1} is {off[j] * R2D:.1f} deg from the goal after "
                       f"{self.cfg.settle_timeout:.1f} s")
                self._hold = goal
                self._finish_execution(False, why)
                self._message = f"{why}; holding"

    def _finish_execution(self, ok: bool, error: str, cancelled: bool = False) -> None:
        ex = self._exec
        if ex is None:
            return
        self._exec = None
        if self._mode == Mode.EXECUTING:
            self._mode = Mode.HOLD
        ex.result = ExecutionResult(np.array(ex.ts), np.array(ex.qs).reshape(-1, 6),
                                    np.array(ex.cmds).reshape(-1, 6), ok, error, cancelled, ex.max_err,
                                    ex.clock.held_back,
                                    t_start=ex.clock.t0 if ex.clock.t0 is not None else 0.0)
        ex.done.set()

    def _clear_fault(self) -> None:
        got = self._bus.transact({j: p.clear_fault(a) for j, a in enumerate(ADDR)}, (p.Command.ACK, p.Command.NACK),
                             self.cfg.torque.handshake_timeout, retries=2)
        missing = [j for j in range(6) if j not in got or got[j].command != p.Command.ACK]
        if missing:
            raise DriverError(f"{joint_names(missing)} did not acknowledge clearing the fault")
        with self._lock:
            self._fault = False
            self._hold = self._limiter.clip(self.q)
            self._limiter.prev_cmd = self.q.copy()
            self._limiter.prev_t = self.clock()
            if self._mode == Mode.FAULT:
                self._mode = Mode.HOLD
            self._message = "fault cleared; holding"

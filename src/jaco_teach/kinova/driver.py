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

Parts, one job each: this module is the API callers use (:class:`Driver`, blocking calls queued into
the loop); :mod:`.cycle_loop` the loop thread (scheduling on the clock, the call queue);
:mod:`.control` what each cycle does with the arm's state (mode, hold pose, executions, link loss,
faults); :mod:`.bus` the request/reply transactions with the actuators and the readings they bring;
:mod:`.stream` (pure) the trajectory's own clock and the command limiter; :mod:`.torque_mode` the
demonstration's handshakes, gravity command and recording.

Units: rad, rad/s, N m, s; arrays of joints have shape (6,) in joint order 1..6.
"""
from __future__ import annotations

import logging
from typing import Callable

import numpy as np

from ..clock import Clock, WallClock
from . import protocol as p
from .control import Control
from .cycle_loop import CycleLoop
from .driver_types import (ADDR, STATE_CMDS as _STATE_CMDS, DriverError, DriverStatus, ExecutionResult,
                           JointSample, Mode, Recording, _Execution, joint_names)
from .link import Link, LinkError
from .settings import DriverConfig
from .stream import TrajectoryClock
from .trajectory import JointTrajectory, TrajectoryError, min_jerk_move, validate_trajectory

__all__ = ["Driver", "DriverError", "DriverStatus", "ExecutionResult", "JointSample", "Mode", "Recording"]

from jaco_teach.config.units import R2D

log = logging.getLogger(__name__)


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
        # the state and what each cycle does with it, and the loop thread that schedules the cycles
        self._ctl = Control(link, model, self.cfg, self.clock)
        self._loop = CycleLoop(self.clock, self.cfg.period, self._ctl.cycle, busy=self._ctl.executing,
                               on_failure=self._ctl.cycle_failed, after=self._notify_listeners,
                               realtime_priority=self.cfg.realtime_priority)
        # limits (rad, rad/s, N m), as the control computed them from the model and the config
        self.lower, self.upper = self._ctl.lower, self._ctl.upper
        self.vmax_joint, self.vmax, self.tau_max = self._ctl.vmax_joint, self._ctl.vmax, self._ctl.tau_max
        self._listeners: list[Callable[[JointSample], None]] = []

    # -- what the parts count and measure, under the driver's old names ---------------------------
    q = property(lambda self: self._ctl.readings.q, doc="Latest measured joints (6,) rad (the loop's array).")
    qd = property(lambda self: self._ctl.readings.qd, doc="Latest measured joint speeds (6,) rad/s.")
    tau = property(lambda self: self._ctl.readings.tau, doc="Latest measured joint torques (6,) N m.")
    rejected = property(lambda self: self._ctl.bus.rejected, doc="Replies refused (corrupt or implausible).")
    stale_replies = property(lambda self: self._ctl.bus.stale_replies,
                             doc="State replies that came in after their cycle (drained, not lost).")
    missed = property(lambda self: self._ctl.missed, doc="Replies missing at the end of their cycle.")
    link_losses = property(lambda self: self._ctl.link_losses, doc="Times the feedback was lost.")
    reading_ages = property(lambda self: self._ctl.reading_ages,
                            doc="Age (s) of the oldest of the six readings each of the last cycles acted on.")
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
            got = self._ctl.bus.transact({j: p.position_request(a) for j, a in enumerate(ADDR)}, _STATE_CMDS,
                                         self.cfg.connect_timeout, retries=2)
        except LinkError as exc:
            raise DriverError(f"cannot reach the arm: {exc}") from exc
        missing = [j for j in range(6) if j not in got]
        if missing:
            raise DriverError(f"actuators {joint_names(missing)} did not answer a position request within "
                              f"{self.cfg.connect_timeout:.2f} s: is the arm on, and are the link's interface "
                              "and channel right?")
        self._as_driver_error(lambda: self._ctl.bus.transact(
            {j: p.switch_mode_request(a, p.ControlMode.POSITION) for j, a in enumerate(ADDR)},
            (p.Command.SWITCH_CONTROL_MODE_REPLY,), self.cfg.torque.handshake_timeout))
        self._ctl.connected()

    def start(self) -> None:
        """Start the control loop thread (after :meth:`connect`)."""
        if self._ctl.mode == Mode.DISCONNECTED:
            raise DriverError("start() before connect()")
        self._loop.start()

    def close(self) -> None:
        """Leave torque mode if needed, stop the loop (the link stays open: its owner closes it)."""
        if not self._loop.running:
            return
        if self._ctl.torque.demo is not None:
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
        return self._ctl.joint_state()

    def status(self) -> DriverStatus:
        """Mode, link health, fault and the latest reason, with counters."""
        c = self._ctl
        with c.lock:
            return DriverStatus(c.mode, c.link_ok, c.fault, c.message, self.cycles,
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

        # hold exactly the start, not a reading near it: a hold taken from a reading (after connect
        # or a reconnect) is off by the sensor noise, and the movement would start from there
        self._call(lambda: self._ctl.hold_at(q0))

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
        q_goal = self._ctl.limiter.clip(q_goal)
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
        ex = self._ctl.exec
        if ex is not None:
            ex.cancel = True

    def stop(self) -> None:
        """Stop everything and hold the current pose: cancels an execution, ends a demonstration
        (its recording is kept for :meth:`stop_demonstration`)."""
        self.cancel()
        if self._ctl.torque.demo is not None:
            self._call(lambda: self._ctl.end_demo("stopped by request"))
        else:
            self._call(self._ctl.hold_here)

    def start_demonstration(self) -> None:
        """Enter torque mode through the arm's handshake and float the arm on our gravity model.

        Raises DriverError saying why when the arm refuses (the driver then holds in position mode).
        An arm still moving after a swing is first let come to rest (actuators refuse the switch while
        a joint moves).
        """
        self._require_mode("start a demonstration")
        self.wait_until_still()

        def enter() -> None:
            self._require_mode("start a demonstration")
            self._ctl.enter_torque_mode()

        self._call(enter)

    def stop_demonstration(self) -> Recording:
        """Back to position mode holding the pose; returns the recording (also one that ended by
        itself, e.g. on a drop-out, and was not collected yet)."""
        if self._ctl.torque.demo is not None:
            self._call(lambda: self._ctl.end_demo("stopped by request"))
        with self._ctl.lock:
            rec = self._ctl.torque.take_recording()
        if rec is None:
            raise DriverError("no demonstration to stop: none was started, or its recording was already returned")
        return rec

    def set_gravity_scale(self, scale: float) -> None:
        """Scale of our gravity torques in demonstration (1 = full compensation; tests use 0)."""
        if not (isinstance(scale, (int, float)) and 0.0 <= scale <= 1.5):
            raise ValueError(f"gravity scale must be within 0..1.5, got {scale!r}")
        self._ctl.torque.gravity_scale = float(scale)

    def clear_fault(self) -> None:
        """Clear every actuator's fault flag and hold the current pose; DriverError if one does not ack."""
        self._call(self._ctl.clear_fault)

    # -- helpers for the API ---------------------------------------------------------------------
    def _require_mode(self, what: str) -> None:
        if not self._loop.running:
            raise DriverError(f"cannot {what}: the control loop is not running (connect() and start() first)")
        mode = self._ctl.mode
        if mode != Mode.HOLD:
            raise DriverError(f"cannot {what} while the driver is in {mode.value} mode: {self._ctl.message}")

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
            self._ctl.begin_execution(ex)

        self._call(begin)
        limit = jt.duration + self.cfg.settle_timeout + 5.0
        if not self.clock.wait(ex.done, limit):
            self.cancel()
            self.clock.wait(ex.done, 1.0)
        if ex.result is None:
            return ExecutionResult(np.array(ex.ts), np.array(ex.qs).reshape(-1, 6), np.array(ex.cmds).reshape(-1, 6),
                                   False, "the control loop did not finish the execution")
        return ex.result

    def _notify_listeners(self) -> None:
        sample = self.joint_state()
        for fn in self._listeners:
            try:
                fn(sample)
            except Exception:
                log.exception("driver listener failed")


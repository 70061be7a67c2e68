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

Units: rad, rad/s, N m, s; arrays of joints have shape (6,) in joint order 1..6.
"""
from __future__ import annotations

import logging
import os
import queue
import threading
import time
from collections import deque
from typing import Callable

import numpy as np

from ..clock import Clock, WallClock
from . import protocol as p
from .driver_types import (ADDR, STATE_CMDS as _STATE_CMDS, DriverError, DriverStatus, ExecutionResult,
                           JointSample, Mode, Recording, _Demo, _Execution)
from .link import Link, LinkError
from .settings import DriverConfig
from .torque_mode import TorqueModeMixin
from .trajectory import JointTrajectory, TrajectoryError, min_jerk_move, validate_trajectory

__all__ = ["Driver", "DriverError", "DriverStatus", "ExecutionResult", "JointSample", "Mode", "Recording"]

R2D = 180.0 / np.pi
D2R = np.pi / 180.0
_IGNORED_CMDS = (p.Command.SEND_ALL_VALUES_2, p.Command.SEND_ALL_VALUES_3, p.Command.SEND_POSITION_CURRENT)

log = logging.getLogger("jaco_teach.kinova.driver")


class Driver(TorqueModeMixin):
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
        m = self.cfg.joint_limit_margin
        self._cmd_lo = np.where(np.isfinite(lo), lo + m, -np.inf)
        self._cmd_hi = np.where(np.isfinite(hi), hi - m, np.inf)
        self.vmax_joint = np.asarray(model.max_velocity, float)  # the joints' own limits (URDF)
        self.vmax = self.vmax_joint * self.cfg.speed_fraction
        self.tau_max = np.minimum(np.asarray(self.cfg.torque.max_torque, float), np.asarray(model.max_effort, float))
        self._lock = threading.RLock()
        self._requests: queue.Queue = queue.Queue()
        self._stop_evt = threading.Event()
        self._thread: threading.Thread | None = None
        self._mode = Mode.DISCONNECTED
        self._link_ok = False
        self._fault = False
        self._message = "not connected"
        self.q = np.zeros(6)
        self.qd = np.zeros(6)
        self.tau = np.zeros(6)
        self._sample_t = 0.0
        self._last_good_t = np.zeros(6)
        self._birth = np.zeros(6)  # driver time at which each joint's newest used reading reached the host
        self._rejects = np.zeros(6, int)
        self._silent = np.zeros(6, int)
        self._answering_cycles = 0
        self._hold = np.zeros(6)
        self._prev_cmd = np.zeros(6)
        self._prev_cmd_t = 0.0
        self._exec: _Execution | None = None
        self._demo: _Demo | None = None
        self._recording: Recording | None = None
        self._poll = 0
        self._gravity_scale = self.cfg.torque.gravity_scale
        self.cycles = 0
        self.missed = 0
        self.rejected = 0
        self.overruns = 0
        self.link_losses = 0
        # timing of the last cycles (s): start times, lateness against the schedule, time spent
        self.cycle_starts: deque = deque(maxlen=100000)
        self.cycle_lateness: deque = deque(maxlen=100000)
        self.cycle_busy: deque = deque(maxlen=100000)
        # age (s) of the oldest of the six readings the cycle acted on: how long it had waited on the host
        self.reading_ages: deque = deque(maxlen=100000)
        self.stale_replies = 0  # state replies that came in after their cycle (drained, not lost)
        self._listeners: list[Callable[[JointSample], None]] = []

    # -- public API ------------------------------------------------------------------------------
    def connect(self) -> None:
        """Read every actuator's position and hold there; DriverError when some do not answer.

        Also asks every actuator for position mode (a previous program may have left torque mode on).
        Call before :meth:`start`, or again while the loop is stopped.
        """
        if self._thread is not None:
            raise DriverError("connect() while the control loop runs; the loop reconnects by itself")
        try:
            got = self._transact({j: p.position_request(a) for j, a in enumerate(ADDR)}, _STATE_CMDS,
                                 self.cfg.connect_timeout, retries=2)
        except LinkError as exc:
            raise DriverError(f"cannot reach the arm: {exc}") from exc
        missing = [j for j in range(6) if j not in got]
        if missing:
            raise DriverError(f"actuators {self._names(missing)} did not answer a position request within "
                              f"{self.cfg.connect_timeout:.2f} s: is the arm on, and are the link's interface "
                              "and channel right?")
        self._as_driver_error(lambda: self._transact(
            {j: p.switch_mode_request(a, p.ControlMode.POSITION) for j, a in enumerate(ADDR)},
            (p.Command.SWITCH_CONTROL_MODE_REPLY,), self.cfg.torque.handshake_timeout))
        with self._lock:
            self._hold = np.clip(self.q, self._cmd_lo, self._cmd_hi)
            self._prev_cmd = self.q.copy()
            self._prev_cmd_t = self.clock()
            self._mode = Mode.HOLD
            self._link_ok = True
            self._message = "connected; holding"

    def start(self) -> None:
        """Start the control loop thread (after :meth:`connect`)."""
        if self._mode == Mode.DISCONNECTED:
            raise DriverError("start() before connect()")
        if self._thread is not None:
            return
        self._stop_evt.clear()
        self._thread = threading.Thread(target=self._loop, name="kinova-driver", daemon=True)
        self._thread.start()

    def close(self) -> None:
        """Leave torque mode if needed, stop the loop (the link stays open: its owner closes it)."""
        if self._thread is None:
            return
        if self._demo is not None:
            try:
                self.stop_demonstration()
            except DriverError as exc:
                log.warning("leaving torque mode on close: %s", exc)
        self._stop_evt.set()
        self.clock.notify()
        self._thread.join(timeout=2.0)
        self._thread = None

    def add_listener(self, fn: Callable[[JointSample], None]) -> None:
        """Call ``fn(sample)`` in the loop thread after every cycle (keep it short; exceptions are logged)."""
        self._listeners.append(fn)

    def joint_state(self) -> JointSample:
        """The latest measured joints."""
        with self._lock:
            return JointSample(self._sample_t, self.q.copy(), self.qd.copy(), self.tau.copy())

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
                    self._hold = np.clip(np.asarray(q0, float), self._cmd_lo, self._cmd_hi)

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
        q_goal = np.clip(q_goal, self._cmd_lo, self._cmd_hi)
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
        if self._demo is not None:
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
        if self._demo is not None:
            self._call(lambda: self._end_demo("stopped by request"))
        with self._lock:
            rec, self._recording = self._recording, None
        if rec is None:
            raise DriverError("no demonstration to stop: none was started, or its recording was already returned")
        return rec

    def set_gravity_scale(self, scale: float) -> None:
        """Scale of our gravity torques in demonstration (1 = full compensation; tests use 0)."""
        if not (isinstance(scale, (int, float)) and 0.0 <= scale <= 1.5):
            raise ValueError(f"gravity scale must be within 0..1.5, got {scale!r}")
        self._gravity_scale = float(scale)

    def clear_fault(self) -> None:
        """Clear every actuator's fault flag and hold the current pose; DriverError if one does not ack."""
        self._call(self._clear_fault)

    # -- helpers for the API ---------------------------------------------------------------------
    def _names(self, joints) -> str:
        return ", ".join(f"joint {j + 1} (0x{ADDR[j]:02X})" for j in joints)

    def _require_mode(self, what: str) -> None:
        if self._thread is None:
            raise DriverError(f"cannot {what}: the control loop is not running (connect() and start() first)")
        mode = self._mode
        if mode != Mode.HOLD:
            raise DriverError(f"cannot {what} while the driver is in {mode.value} mode: {self._message}")

    def _call(self, fn, timeout: float = 5.0):
        """Run ``fn`` in the loop thread before its next cycle and return its result (or raise its error)."""
        if self._thread is None or threading.current_thread() is self._thread:
            return self._as_driver_error(fn)
        box: dict = {}
        evt = threading.Event()
        self._requests.put((fn, box, evt))
        self.clock.notify()
        if not self.clock.wait(evt, timeout):
            raise DriverError(f"the control loop did not run the request within {timeout} s")
        if "error" in box:
            exc = box["error"]
            if isinstance(exc, LinkError):
                raise DriverError(f"link error: {exc}") from exc
            raise exc
        return box.get("value")

    @staticmethod
    def _as_driver_error(fn):
        try:
            return fn()
        except LinkError as exc:
            raise DriverError(f"link error: {exc}") from exc

    def _run_execution(self, jt: JointTrajectory, on_progress) -> ExecutionResult:
        ex = _Execution(jt, on_progress)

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

    # -- the loop --------------------------------------------------------------------------------
    def _set_priority(self) -> bool:
        prio = self.cfg.realtime_priority
        if prio <= 0:
            return False
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(prio))  # this thread only (Linux)
            return True
        except (OSError, AttributeError) as exc:
            log.warning("control loop stays at normal priority: SCHED_FIFO %d refused (%s)", prio, exc)
            return False

    def _busy(self) -> bool:
        """Work that needs simulated time to pass: a queued request or a running execution."""
        return not self._requests.empty() or self._mode == Mode.EXECUTING

    def _loop(self) -> None:
        clock = self.clock
        if clock.simulated:
            clock.attach_stepper()
            try:
                self._run_loop(False)
            finally:
                clock.detach_stepper()
        else:
            self._run_loop(self._set_priority())

    def _run_loop(self, realtime: bool) -> None:
        period = self.cfg.period
        clock = self.clock
        next_t = clock()
        while not self._stop_evt.is_set():
            if clock.simulated:
                clock.sleep_until(next_t, busy=self._busy, stop=self._stop_evt.is_set)
                if self._stop_evt.is_set():
                    break
            else:
                delay = next_t - clock()
                if delay > 0:
                    time.sleep(delay)
                elif realtime:
                    time.sleep(0.0001)  # a real-time thread that falls behind must still yield the core
            start = clock()
            late = start - next_t
            if late > period:
                self.overruns += 1
                next_t = start
            next_t += period
            self.cycle_starts.append(start)
            self.cycle_lateness.append(late)
            try:
                self._serve_requests()
                self._cycle(start)
            except LinkError as exc:
                self._lost(f"link error: {exc}")
            except Exception as exc:  # the loop must survive anything and keep the arm held
                log.exception("driver cycle failed")
                with self._lock:
                    self._message = f"internal error in the control loop: {exc!r}"
            self.cycles += 1
            sample = self.joint_state()
            for fn in self._listeners:
                try:
                    fn(sample)
                except Exception:
                    log.exception("driver listener failed")
            self.cycle_busy.append(self.clock() - start)

    def _serve_requests(self) -> None:
        while True:
            try:
                fn, box, evt = self._requests.get_nowait()
            except queue.Empty:
                return
            try:
                box["value"] = fn()
            except Exception as exc:
                box["error"] = exc
            evt.set()

    def _cycle(self, now: float) -> None:
        mode = self._mode
        ex = self._exec
        extra = []
        if mode == Mode.DEMONSTRATION:
            cmds = self._torque_commands()
            self._poll = (self._poll + 1) % 6
            extra.append(p.torque_validation_request(ADDR[self._poll]))
        else:
            target = self._hold
            if mode == Mode.EXECUTING and ex is not None:
                self._advance_clock(ex, now)
                target = ex.traj.sample(ex.t_traj) if not ex.cancel else self._prev_cmd
            q_cmd = self._limit(target, now)
            cmds = {j: p.position_command(a, float(q_cmd[j] * R2D)) for j, a in enumerate(ADDR)}
        budget = self.cfg.period * 0.7 / (self.cfg.retries + 1)
        got = self._transact(cmds, _STATE_CMDS, budget, retries=self.cfg.retries, extra=extra)
        self._account(got, now)
        if self._mode == Mode.EXECUTING:
            self._step_execution(now)
        elif self._mode == Mode.DEMONSTRATION and len(got) == 6:
            d = self._demo
            d.ts.append(now - d.t0)
            d.qs.append(self.q.copy())
            too_fast = self._too_fast()
            if too_fast:
                self._end_demo(too_fast)
                log.warning("%s", too_fast)
            elif now - d.t0 > self.cfg.torque.max_duration:
                self._end_demo(f"demonstration reached its maximum of {self.cfg.torque.max_duration:.0f} s")

    def _advance_clock(self, ex: _Execution, now: float) -> None:
        """Move the trajectory's own clock on for this cycle.

        A late cycle (a busy or paused host) must not make the stream jump ahead. On the wall clock
        the command would then run at the speed limit to catch up with a trajectory the arm has fallen
        behind: faster than the trajectory itself, with a tracking error that grows past the tolerance.
        So the clock moves at most 1.5 periods per cycle, and at ``rate`` trajectory seconds per second.
        Whatever a cycle is late beyond that, the arm spent without new commands, braking; the rate drops
        as the arm's speed would, then picks up again so that no joint's commanded speed grows faster
        than ``resume_acceleration``. Without late cycles the rate stays 1 and the clock is the driver's.
        The command therefore never moves faster than the trajectory asks; a stall makes the execution
        last longer (``ExecutionResult.held_back``).
        """
        if ex.t0 is None:
            ex.t0 = now
            ex.last_now = now
            return
        period = self.cfg.period
        gap = max(now - ex.last_now, 0.0)
        ex.last_now = now
        dt = min(gap, 1.5 * period)
        if ex.rate >= 1.0 and gap <= 1.5 * period:
            ex.t_traj += dt  # the common cycle: no trajectory samples spent on the rate
            return
        v = np.abs(ex.traj.sample(ex.t_traj + period) - ex.traj.sample(ex.t_traj)) / period
        # clock acceleration (1/s^2) at which the fastest-moving joint accelerates at the limit
        rate_acc = self.cfg.resume_acceleration / max(float(v.max()), 1e-6)
        r0 = max(0.0, ex.rate - (gap - dt) * rate_acc)
        r1 = min(1.0, r0 + dt * rate_acc)
        ex.t_traj += dt * 0.5 * (r0 + r1)
        ex.rate = r1

    def _limit(self, target: np.ndarray, now: float) -> np.ndarray:
        """Clamp ``target`` into the joint limits and the speed limits relative to the last command."""
        dt = min(max(now - self._prev_cmd_t, 0.0), 2.0 * self.cfg.period)
        step = self.vmax * dt
        q = np.clip(target, self._prev_cmd - step, self._prev_cmd + step)
        q = np.clip(q, self._cmd_lo, self._cmd_hi)
        self._prev_cmd = q
        self._prev_cmd_t = now
        return q

    # -- traffic ---------------------------------------------------------------------------------
    def _transact(self, msgs: dict, expect, timeout: float, retries: int = 1, extra=()) -> dict:
        """Send ``msgs`` {joint: Message}, collect a reply whose command is in ``expect`` from each joint,
        resending to silent ones; state replies and error reports are used on the way.

        Before sending, everything that arrived since the last exchange is used (late replies: their
        states are newer than what the driver holds); after the replies are in, whatever else has already
        arrived is read too, and a joint's newest reply wins. So nothing is left in the receive queue to
        be taken for current later, and each reading is the newest the link has."""
        expect = tuple(int(c) for c in expect)
        self.stale_replies += self._drain(None, msgs, expect)
        got: dict = {}
        pending = dict(msgs)
        for attempt in range(retries + 1):
            for j, m in pending.items():
                self.link.send(m)
            if attempt == 0:
                for m in extra:
                    self.link.send(m)
            deadline = self.clock() + timeout
            while len(got) < len(msgs):
                remaining = deadline - self.clock()
                if remaining <= 0:
                    break
                m = self.link.recv(remaining)
                if m is None:
                    break
                j = self._dispatch(m)
                if j is not None and m.command in expect and j in msgs and j not in got:
                    got[j] = m
            pending = {j: m for j, m in msgs.items() if j not in got}
            if not pending:
                break
        self._drain(got, msgs, expect)
        return got

    def _drain(self, got: dict | None, msgs: dict, expect: tuple) -> int:
        """Use every message already received (no waiting); with ``got``, a joint's newer reply replaces
        the one collected. Returns the number of state replies read."""
        n = 0
        while True:
            m = self.link.recv(0.0)
            if m is None:
                return n
            j = self._dispatch(m)
            if m.command in _STATE_CMDS:
                n += 1
            if got is not None and j is not None and m.command in expect and j in msgs:
                got[j] = m

    def _dispatch(self, m: p.Message) -> int | None:
        """Use one incoming message; returns its joint index when it is a good reply from a joint."""
        j = m.source - ADDR[0]
        if not 0 <= j < 6:
            return None
        C = p.Command
        try:
            if m.command in _STATE_CMDS:
                return j if self._take_state(j, p.decode_state(m)) else None
            if m.command in _IGNORED_CMDS:
                return None
            if m.command == C.REPORT_ERROR:
                kind = p.decode_error_report(m)
                if kind != p.ErrorKind.NONE:
                    self._on_error(j, kind)
                return j
            if m.command == C.SEND_TORQUE_VALIDATION:
                if not p.decode_torque_validation(m) and self._mode == Mode.DEMONSTRATION:
                    self._end_demo(f"{self._names([j])} left torque mode by itself (its inactivity watchdog "
                                   "fires after 200 ms without torque commands, or its speed safety); "
                                   "holding in position mode")
                return j
            if m.command == C.SWITCH_CONTROL_MODE_REPLY:
                p.decode_switch_mode_reply(m)
                return j
            if m.command in (C.ACK, C.NACK):
                p.decode_ack(m)
                return j
        except p.ProtocolError as exc:
            self.rejected += 1
            log.debug("rejected reply: %s", exc)
        return None

    def _take_state(self, j: int, s: p.ActuatorState) -> bool:
        now = self.clock()
        q = s.position * D2R
        qd = s.speed * D2R
        if abs(qd) > 5 * self.model.max_velocity[j] or abs(s.torque) > 5 * self.model.max_effort[j]:
            self.rejected += 1
            return False
        if self._link_ok and self._rejects[j] < 2:
            # a corrupted frame can carry a wild angle; the arm cannot jump faster than its limits
            reach = self.model.max_velocity[j] * 1.5 * (now - self._last_good_t[j]) + 1.0 * D2R
            if abs(q - self.q[j]) > reach:
                self._rejects[j] += 1
                self.rejected += 1
                return False
        self._rejects[j] = 0
        with self._lock:
            self.q[j], self.qd[j], self.tau[j] = q, qd, s.torque
            self._sample_t = now
        self._last_good_t[j] = now
        self._birth[j] = now - float(getattr(self.link, "last_age", 0.0))
        return True

    # -- bookkeeping of each cycle -----------------------------------------------------------------
    def _account(self, got: dict, now: float) -> None:
        self.reading_ages.append(max(0.0, self.clock() - float(self._birth.min())))
        answered = np.zeros(6, bool)
        answered[list(got)] = True
        self.missed += int(6 - answered.sum())
        self._silent = np.where(answered, 0, self._silent + 1)
        if self._link_ok:
            if self._silent.max() >= self.cfg.silent_cycles:
                silent = [int(j) for j in np.flatnonzero(self._silent >= self.cfg.silent_cycles)]
                n = self.cfg.silent_cycles
                self._lost(f"no feedback from {self._names(silent)} for {n} cycles "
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
            self._hold = self._prev_cmd.copy() if was != Mode.DEMONSTRATION else np.clip(self.q, self._cmd_lo,
                                                                                          self._cmd_hi)
            msg = f"{why}: stopped and holding; will reconnect when the arm answers"
            if was == Mode.DEMONSTRATION:
                self._store_recording(f"demonstration ended: {why}")
            self._finish_execution(False, f"{why}: execution stopped")
            self._mode = Mode.LOST
            self._message = msg
        log.error("%s", msg)

    def _reconnect(self, now: float) -> None:
        # whatever mode the actuators fell back to, ask for position mode and hold where the arm is
        try:
            self._transact({j: p.switch_mode_request(a, p.ControlMode.POSITION) for j, a in enumerate(ADDR)},
                           (p.Command.SWITCH_CONTROL_MODE_REPLY,), self.cfg.torque.handshake_timeout)
        except LinkError:
            return
        with self._lock:
            self._link_ok = True
            self._rejects[:] = 0
            self._hold = np.clip(self.q, self._cmd_lo, self._cmd_hi)
            self._prev_cmd = self.q.copy()
            self._prev_cmd_t = now
            self._mode = Mode.FAULT if self._fault else Mode.HOLD
            self._message = "feedback restored; holding the current pose"
        log.warning("feedback restored; holding")

    def _on_error(self, j: int, kind: p.ErrorKind) -> None:
        why = f"{self._names([j])} reported error {kind.name}"
        with self._lock:
            if self._fault and why in self._message:
                return
            # state first: the traffic below may bring more reports, which must find it set
            self._fault = True
            self._message = f"{why}; holding. Clear the fault once the cause is removed"
            was_demo = self._demo is not None
            self._store_recording(f"demonstration ended: {why}")
            self._finish_execution(False, f"{why}: execution stopped")
            self._hold = np.clip(self.q, self._cmd_lo, self._cmd_hi)
            self._prev_cmd = self.q.copy()
            if self._mode != Mode.LOST:
                self._mode = Mode.FAULT
        log.error("%s", why)
        if was_demo:
            self._leave_torque_mode()

    def _hold_here(self) -> None:
        with self._lock:
            self._hold = np.clip(self._prev_cmd, self._cmd_lo, self._cmd_hi)
            if self._mode == Mode.EXECUTING and self._exec is None:
                self._mode = Mode.HOLD

    def _step_execution(self, now: float) -> None:
        ex = self._exec
        if ex is None:
            self._mode = Mode.HOLD
            return
        t = ex.t_traj
        ex.ts.append(now - ex.t0)
        ex.qs.append(self.q.copy())
        ex.cmds.append(self._prev_cmd.copy())
        err = np.abs(self.q - self._prev_cmd)
        ex.max_err = max(ex.max_err, float(err.max()))
        if ex.on_progress is not None:
            try:
                ex.on_progress(min(1.0, t / max(ex.traj.duration, 1e-9)), self.joint_state())
            except Exception:
                log.exception("progress callback failed")
        if ex.cancel:
            self._hold = self._prev_cmd.copy()
            self._finish_execution(False, "cancelled", cancelled=True)
            self._message = "execution cancelled; holding"
            return
        if err.max() > self.cfg.tracking_tolerance:
            j = int(np.argmax(err))
            why = (f"tracking error {err[j] * R2D:.1f} deg on joint {j + 1} exceeded "
                   f"{self.cfg.tracking_tolerance * R2D:.1f} deg")
            self._hold = np.clip(self.q, self._cmd_lo, self._cmd_hi)
            self._prev_cmd = self.q.copy()
            self._finish_execution(False, why)
            self._message = f"{why}; stopped and holding"
            return
        if t >= ex.traj.duration:
            goal = np.clip(ex.traj.q[-1], self._cmd_lo, self._cmd_hi)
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
                                    max(0.0, (ex.last_now - ex.t0) - ex.t_traj) if ex.t0 is not None else 0.0,
                                    t_start=ex.t0 if ex.t0 is not None else 0.0)
        ex.done.set()

    def _clear_fault(self) -> None:
        got = self._transact({j: p.clear_fault(a) for j, a in enumerate(ADDR)}, (p.Command.ACK, p.Command.NACK),
                             self.cfg.torque.handshake_timeout, retries=2)
        missing = [j for j in range(6) if j not in got or got[j].command != p.Command.ACK]
        if missing:
            raise DriverError(f"{self._names(missing)} did not acknowledge clearing the fault")
        with self._lock:
            self._fault = False
            self._hold = np.clip(self.q, self._cmd_lo, self._cmd_hi)
            self._prev_cmd = self.q.copy()
            self._prev_cmd_t = self.clock()
            if self._mode == Mode.FAULT:
                self._mode = Mode.HOLD
            self._message = "fault cleared; holding"

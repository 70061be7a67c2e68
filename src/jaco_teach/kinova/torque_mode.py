"""Torque mode for kinesthetic demonstration: the arm's entry handshake, the gravity command of every
cycle, the speed check, the way back to position mode, and the recording of the demonstration.

A part the driver composes (:class:`~jaco_teach.kinova.control.Control` holds it), run only in the
loop thread. Its interface is what it is given, nothing else of the driver: the torque settings, the
arm model, the limits, the :class:`~jaco_teach.kinova.bus.Bus` to talk over, the joint
:class:`~jaco_teach.kinova.bus.Readings` and the clock. The driver keeps its mode, hold pose and
message: it calls :meth:`TorqueMode.enter`, :meth:`~TorqueMode.commands` and :meth:`~TorqueMode.leave`,
and changes its own state from what they return or raise.

Units: rad, rad/s, N m, s; joint arrays have shape (6,).
"""
from __future__ import annotations

import logging
from typing import Iterable, List, Optional

import numpy as np

from ..clock import Clock
from . import protocol as p
from .bus import Bus, Readings
from .driver_types import ADDR, STATE_CMDS, DriverError, Recording, _Demo, joint_names

__all__ = ["TorqueMode", "SwitchRefused"]

from jaco_teach.config.units import D2R, R2D
log = logging.getLogger(__name__)


class SwitchRefused(DriverError):
    """Some actuators refused the switch to torque mode or did not answer it; those that did not
    clearly refuse were sent back to position mode. The message says which and why."""


class TorqueMode:
    """Torque mode over ``bus`` (see the module).

    ``cfg``: the driver's torque settings (``DriverConfig.torque``); ``period``: the control period (s); ``model``: ``gravity(q)``
    (N m, (6,)); ``lower``/``upper``: joint limits (rad); ``vmax_joint``: the joints' own speed limits
    (rad/s); ``tau_max``: the largest torque sent (N m). ``gravity_scale``: 1 = full compensation.
    """

    SWITCH_RESENDS = 3  # resends of the switch request to actuators whose reply did not arrive
    STEP_RETRIES = 3  # resends of each idempotent handshake step (configuration, zero-torque check)

    def __init__(self, cfg, period: float, model, lower: np.ndarray, upper: np.ndarray,
                 vmax_joint: np.ndarray, tau_max: np.ndarray, bus: Bus, readings: Readings, clock: Clock) -> None:
        self.cfg = cfg
        self.period = period
        self.model = model
        self.lower, self.upper = lower, upper
        self.vmax_joint = vmax_joint
        self.tau_max = tau_max
        self.bus = bus
        self.readings = readings
        self.clock = clock
        self.gravity_scale = cfg.gravity_scale
        self.demo: Optional[_Demo] = None           # the running demonstration
        self.recording: Optional[Recording] = None  # the last one, until it is collected
        self._poll = 0

    # -- every cycle ------------------------------------------------------------------------------
    def commands(self) -> dict:
        """{joint: torque command} for the current readings: our gravity torques, a spring near the
        hard stops, a brake above ``brake_speed_fraction`` of the speed limit, clipped to ``tau_max``."""
        T = self.cfg
        q = self.readings.q
        tau = self.gravity_scale * np.asarray(self.model.gravity(q), float)
        # a spring near the hard stops keeps a hand from pushing joints 2 and 3 into them
        lo = self.lower + T.limit_margin
        hi = self.upper - T.limit_margin
        tau += T.limit_stiffness * (np.clip(lo - q, 0, None) - np.clip(q - hi, 0, None))
        # a hand must not swing a joint past the speed position mode may move it: brake above a fraction
        # of the limit (the cycle ends the demonstration if a joint still gets too fast)
        qd = self.readings.qd
        excess = np.clip(np.abs(qd) - T.brake_speed_fraction * self.vmax_joint, 0.0, None)
        tau -= T.brake_gain * excess * np.sign(qd)
        tau = np.clip(tau, -self.tau_max, self.tau_max)
        return {j: p.torque_command(a, p.TorqueCommand(float(q[j] * R2D), float(tau[j]), T.kp[j], T.control_mode,
                                                        T.damping)) for j, a in enumerate(ADDR)}

    def poll_request(self) -> p.Message:
        """The torque validation request of this cycle (one actuator per cycle, in turn)."""
        self._poll = (self._poll + 1) % 6
        return p.torque_validation_request(ADDR[self._poll])

    def too_fast(self) -> str:
        """Why the demonstration must end now for speed, or ''."""
        qd = self.readings.qd
        limit = self.cfg.exit_speed_fraction * self.vmax_joint
        over = np.flatnonzero(np.abs(qd) > limit)
        if not over.size:
            return ""
        j = int(over[0])
        return (f"joint {j + 1} moved at {abs(qd[j]) * R2D:.1f} deg/s, beyond {limit[j] * R2D:.1f} deg/s "
                f"({self.cfg.exit_speed_fraction:.0%} of its limit): demonstration ended; holding")

    # -- the recording ----------------------------------------------------------------------------
    def record(self, now: float) -> None:
        """Append the current joints to the running demonstration at driver time ``now`` (s)."""
        d = self.demo
        d.ts.append(now - d.t0)
        d.qs.append(self.readings.q.copy())

    def store_recording(self, why: str) -> None:
        """End the running demonstration (if any) and keep its recording, ended because ``why``."""
        d = self.demo
        if d is None:
            return
        self.demo = None
        self.recording = Recording(np.array(d.ts), np.array(d.qs).reshape(-1, 6), why)

    def take_recording(self) -> Optional[Recording]:
        """The kept recording (None if there is none); it is then no longer kept."""
        rec, self.recording = self.recording, None
        return rec

    # -- the handshakes ---------------------------------------------------------------------------
    def enter(self) -> None:
        """The handshake: positions, torque configuration, safety, zero-torque check, switch; each
        actuator that accepts gets its first gravity command at once so the arm does not drop. On
        success the demonstration runs (:attr:`demo`; an uncollected recording is dropped, with a
        warning). DriverError when a step is not answered or refused; :class:`SwitchRefused` when the
        switch itself is not accepted by all six."""
        T = self.cfg
        to = T.handshake_timeout
        C = p.Command
        all_j = range(6)

        def step(msgs, expect, what):
            got = self.bus.transact(msgs, expect, to, retries=self.STEP_RETRIES)
            missing = [j for j in all_j if j not in got]
            if missing:
                raise DriverError(f"torque mode not entered: {joint_names(missing)} did not answer {what}; "
                                  "holding in position mode")
            return got

        step({j: p.position_request(a) for j, a in enumerate(ADDR)}, STATE_CMDS, "the position request")
        configs = (
            (C.SEND_TORQUE_CONFIG_FEEDFORWARD_ADVANCED, lambda j: (0.0, 0.0, 0.0, 0.0)),
            (C.SEND_TORQUE_CONFIG_CONTROL_PARAM_1, lambda j: (float(T.kp[j]), float(T.damping), 0.0, 0.0)),
            (C.SEND_TORQUE_CONFIG_CONTROL_PARAM_2, lambda j: (1.0, 0.0, 0.0, 0.0)),
            (C.SEND_TORQUE_CONFIG_CONTROL_LIMITS, lambda j: (float(self.tau_max[j]), -float(self.tau_max[j]), 0, 0)),
        )
        for cmd, values in configs:
            got = step({j: p.torque_config(cmd, a, values(j)) for j, a in enumerate(ADDR)}, (C.ACK, C.NACK),
                       C(cmd).name)
            _check_acks(got, C(cmd).name)
        got = step({j: p.torque_safety_config(a, float(self.tau_max[j]), T.safety_factor) for j, a in enumerate(ADDR)},
                   (C.ACK, C.NACK), "the torque safety configuration")
        _check_acks(got, "the torque safety configuration")
        q = self.readings.q
        zero = {j: p.torque_command(a, p.TorqueCommand(float(q[j] * R2D), 0.0, T.kp[j], T.control_mode, T.damping))
                for j, a in enumerate(ADDR)}
        step(zero, STATE_CMDS, "the zero-torque check")
        # The switch, resent to actuators whose reply is missing (an actuator already in torque mode
        # confirms again); each one that accepts gets its gravity torque at once, since it holds zero
        # torque until then.
        replies: dict = {}
        pending = list(all_j)
        for _attempt in range(1 + self.SWITCH_RESENDS):
            got = self.bus.transact({j: p.switch_mode_request(ADDR[j], p.ControlMode.TORQUE) for j in pending},
                                    (C.SWITCH_CONTROL_MODE_REPLY,), min(to, self.period), retries=0)
            for j, m in got.items():
                try:
                    replies[j] = p.decode_switch_mode_reply(m)
                except p.ProtocolError:
                    pass
            gravity = self.commands()
            for j in got:
                if replies.get(j) == p.ControlModeReply.TORQUE:
                    self.bus.send(gravity[j])
            pending = [j for j in all_j if j not in replies]
            if not pending or any(r == p.ControlModeReply.REFUSED for r in replies.values()):
                break
        accepted = [j for j in all_j if replies.get(j) == p.ControlModeReply.TORQUE]
        if len(accepted) == 6:
            with self.readings.lock:
                self.demo = _Demo(self.clock())
                if self.recording is not None:
                    log.warning("a new demonstration replaces an uncollected recording of %d samples (%s)",
                                len(self.recording.t), self.recording.message)
                self.recording = None
            return
        refused = [j for j in all_j if replies.get(j) == p.ControlModeReply.REFUSED]
        silent = [j for j in all_j if j not in replies]
        # back to position mode for every actuator that did not clearly refuse: a silent one may have
        # accepted with its reply lost, and would otherwise hold zero torque until its watchdog
        self.leave([j for j in all_j if j not in refused])
        parts = []
        if refused:
            qd = self.readings.qd
            fast = [f"{abs(qd[j]) * R2D:.1f} deg/s on joint {j + 1}" for j in refused if abs(qd[j]) > 2 * D2R]
            parts.append(f"{joint_names(refused)} refused torque mode (reply 0). The actuators refuse when "
                         "the zero-torque sensor check did not pass just before, when they are in fault, or "
                         "while the joint moves" + (f" (measured {', '.join(fast)})" if fast else ""))
        if silent:
            parts.append(f"{joint_names(silent)} did not answer the switch request")
        raise SwitchRefused("; ".join(parts) + "; holding in position mode")

    def leave(self, joints: Iterable[int] = range(6)) -> List[int]:
        """Ask ``joints`` for position mode; returns those that did not confirm (their watchdog will)."""
        joints = list(joints)
        if not joints:
            return []
        # generous resends: an actuator left in torque mode would hold its last torque until its watchdog
        got = self.bus.transact({j: p.switch_mode_request(ADDR[j], p.ControlMode.POSITION) for j in joints},
                                (p.Command.SWITCH_CONTROL_MODE_REPLY,), self.cfg.handshake_timeout, retries=4)
        return [j for j in joints if j not in got]


def _check_acks(got: dict, what: str) -> None:
    nacked = [j for j, m in got.items() if m.command == p.Command.NACK]
    if nacked:
        raise DriverError(f"torque mode not entered: {joint_names(nacked)} refused {what} (NACK); holding")

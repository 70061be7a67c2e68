"""Torque mode for kinesthetic demonstration: the arm's entry handshake, the gravity command of every
cycle, and the way back to position mode. Mixed into :class:`~jaco_teach.kinova.driver.Driver` and run
only in its loop thread (it uses the driver's traffic helpers and state).
"""
from __future__ import annotations

import logging

import numpy as np

from . import protocol as p
from .driver_types import ADDR, STATE_CMDS as _STATE_CMDS, DriverError, Mode, Recording, _Demo

R2D = 180.0 / np.pi
D2R = np.pi / 180.0
log = logging.getLogger("jaco_teach.kinova.driver")


class TorqueModeMixin:
    """Torque-mode part of the Driver (see the driver's docstring for the rules)."""

    SWITCH_RESENDS = 3  # resends of the switch request to actuators whose reply did not arrive
    STEP_RETRIES = 3  # resends of each idempotent handshake step (configuration, zero-torque check)

    def _torque_commands(self) -> dict:
        T = self.cfg.torque
        q = self.q
        tau = self._gravity_scale * np.asarray(self.model.gravity(q), float)
        # a spring near the hard stops keeps a hand from pushing joints 2 and 3 into them
        lo = self.lower + T.limit_margin
        hi = self.upper - T.limit_margin
        tau += T.limit_stiffness * (np.clip(lo - q, 0, None) - np.clip(q - hi, 0, None))
        # a hand must not swing a joint past the speed position mode may move it: brake above a fraction
        # of the limit (the cycle ends the demonstration if a joint still gets too fast)
        qd = self.qd
        excess = np.clip(np.abs(qd) - T.brake_speed_fraction * self.vmax_joint, 0.0, None)
        tau -= T.brake_gain * excess * np.sign(qd)
        tau = np.clip(tau, -self.tau_max, self.tau_max)
        return {j: p.torque_command(a, p.TorqueCommand(float(q[j] * R2D), float(tau[j]), T.kp[j], T.control_mode,
                                                        T.damping)) for j, a in enumerate(ADDR)}

    def _too_fast(self) -> str:
        """Why the demonstration must end now for speed, or ''."""
        limit = self.cfg.torque.exit_speed_fraction * self.vmax_joint
        over = np.flatnonzero(np.abs(self.qd) > limit)
        if not over.size:
            return ""
        j = int(over[0])
        return (f"joint {j + 1} moved at {abs(self.qd[j]) * R2D:.1f} deg/s, beyond {limit[j] * R2D:.1f} deg/s "
                f"({self.cfg.torque.exit_speed_fraction:.0%} of its limit): demonstration ended; holding")

    def _enter_torque_mode(self) -> None:
        """The handshake, in the loop thread: positions, torque configuration, safety, zero-torque
        check, switch; then the first gravity command at once so the arm does not drop."""
        self._require_mode("start a demonstration")
        T = self.cfg.torque
        to = T.handshake_timeout
        C = p.Command
        all_j = range(6)

        def step(msgs, expect, what):
            got = self._transact(msgs, expect, to, retries=self.STEP_RETRIES)
            missing = [j for j in all_j if j not in got]
            if missing:
                raise DriverError(f"torque mode not entered: {self._names(missing)} did not answer {what}; "
                                  "holding in position mode")
            return got

        step({j: p.position_request(a) for j, a in enumerate(ADDR)}, _STATE_CMDS, "the position request")
        configs = (
            (C.SEND_TORQUE_CONFIG_FEEDFORWARD_ADVANCED, lambda j: (0.0, 0.0, 0.0, 0.0)),
            (C.SEND_TORQUE_CONFIG_CONTROL_PARAM_1, lambda j: (float(T.kp[j]), float(T.damping), 0.0, 0.0)),
            (C.SEND_TORQUE_CONFIG_CONTROL_PARAM_2, lambda j: (1.0, 0.0, 0.0, 0.0)),
            (C.SEND_TORQUE_CONFIG_CONTROL_LIMITS, lambda j: (float(self.tau_max[j]), -float(self.tau_max[j]), 0, 0)),
        )
        for cmd, values in configs:
            got = step({j: p.torque_config(cmd, a, values(j)) for j, a in enumerate(ADDR)}, (C.ACK, C.NACK),
                       C(cmd).name)
            self._check_acks(got, C(cmd).name)
        got = step({j: p.torque_safety_config(a, float(self.tau_max[j]), T.safety_factor) for j, a in enumerate(ADDR)},
                   (C.ACK, C.NACK), "the torque safety configuration")
        self._check_acks(got, "the torque safety configuration")
        zero = {j: p.torque_command(a, p.TorqueCommand(float(self.q[j] * R2D), 0.0, T.kp[j], T.control_mode, T.damping))
                for j, a in enumerate(ADDR)}
        step(zero, _STATE_CMDS, "the zero-torque check")
        # The switch, resent to actuators whose reply is missing (an actuator already in torque mode
        # confirms again); each one that accepts gets its gravity torque at once, since it holds zero
        # torque until then.
        replies: dict = {}
        pending = list(all_j)
        for _attempt in range(1 + self.SWITCH_RESENDS):
            got = self._transact({j: p.switch_mode_request(ADDR[j], p.ControlMode.TORQUE) for j in pending},
                                 (C.SWITCH_CONTROL_MODE_REPLY,), min(to, self.cfg.period), retries=0)
            for j, m in got.items():
                try:
                    replies[j] = p.decode_switch_mode_reply(m)
                except p.ProtocolError:
                    pass
            gravity = self._torque_commands()
            for j in got:
                if replies.get(j) == p.ControlModeReply.TORQUE:
                    self.link.send(gravity[j])
            pending = [j for j in all_j if j not in replies]
            if not pending or any(r == p.ControlModeReply.REFUSED for r in replies.values()):
                break
        accepted = [j for j in all_j if replies.get(j) == p.ControlModeReply.TORQUE]
        if len(accepted) == 6:
            with self._lock:
                self._demo = _Demo(self.clock())
                if self._recording is not None:
                    log.warning("a new demonstration replaces an uncollected recording of %d samples (%s)",
                                len(self._recording.t), self._recording.message)
                self._recording = None
                self._mode = Mode.DEMONSTRATION
                self._message = "demonstration: the arm floats on gravity compensation"
            return
        refused = [j for j in all_j if replies.get(j) == p.ControlModeReply.REFUSED]
        silent = [j for j in all_j if j not in replies]
        # back to position mode for every actuator that did not clearly refuse: a silent one may have
        # accepted with its reply lost, and would otherwise hold zero torque until its watchdog
        self._leave_torque_mode([j for j in all_j if j not in refused])
        parts = []
        if refused:
            fast = [f"{abs(self.qd[j]) * R2D:.1f} deg/s on joint {j + 1}" for j in refused if abs(self.qd[j]) > 2 * D2R]
            parts.append(f"{self._names(refused)} refused torque mode (reply 0). The actuators refuse when "
                         "the zero-torque sensor check did not pass just before, when they are in fault, or "
                         "while the joint moves" + (f" (measured {', '.join(fast)})" if fast else ""))
        if silent:
            parts.append(f"{self._names(silent)} did not answer the switch request")
        msg = "; ".join(parts) + "; holding in position mode"
        with self._lock:
            self._message = msg
            self._hold = np.clip(self.q, self._cmd_lo, self._cmd_hi)
            self._prev_cmd = self.q.copy()
        raise DriverError(msg)

    def _check_acks(self, got: dict, what: str) -> None:
        nacked = [j for j, m in got.items() if m.command == p.Command.NACK]
        if nacked:
            raise DriverError(f"torque mode not entered: {self._names(nacked)} refused {what} (NACK); holding")

    def _leave_torque_mode(self, joints=range(6)) -> list[int]:
        """Ask ``joints`` for position mode; returns those that did not confirm (their watchdog will)."""
        joints = list(joints)
        if not joints:
            return []
        # generous resends: an actuator left in torque mode would hold its last torque until its watchdog
        got = self._transact({j: p.switch_mode_request(ADDR[j], p.ControlMode.POSITION) for j in joints},
                             (p.Command.SWITCH_CONTROL_MODE_REPLY,), self.cfg.torque.handshake_timeout, retries=4)
        return [j for j in joints if j not in got]

    def _end_demo(self, why: str) -> None:
        if self._demo is None:
            return
        with self._lock:
            self._store_recording(why)
            self._hold = np.clip(self.q, self._cmd_lo, self._cmd_hi)
            self._prev_cmd = self.q.copy()
            self._prev_cmd_t = self.clock()
            if self._mode == Mode.DEMONSTRATION:
                self._mode = Mode.HOLD
            self._message = why if why != "stopped by request" else "demonstration stopped; holding"
        unconfirmed = self._leave_torque_mode()
        if unconfirmed:
            with self._lock:
                self._message += (f" ({self._names(unconfirmed)} did not confirm position mode; their "
                                  "watchdog returns them to it within 200 ms)")

    def _store_recording(self, why: str) -> None:
        d = self._demo
        if d is None:
            return
        self._demo = None
        self._recording = Recording(np.array(d.ts), np.array(d.qs).reshape(-1, 6), why)

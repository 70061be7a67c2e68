"""The numpy reference of the fake arm's plant (jaco_teach.kinova.plant.ArmPlant, whose substep loop is the C++
kernel cpp/kinova_kdl_ext/plant.cpp): the same equations, line by line, as the shipped plant had before the
kernel; tests/test_ext_plant.py holds the two together. Angles rad, velocities rad/s, torques N m, (6,).
"""
from __future__ import annotations

import numpy as np

from jaco_teach.kinova.plant import Friction


class ReferencePlant:
    """Integrates the arm's joints; angles in rad, velocities rad/s, torques N m, arrays shape (6,).

    ``model``: any object with ``mass_matrix(q) -> (6,6)``, ``coriolis(q, qd) -> (6,)`` (C(q, qd) qd)
    and ``gravity(q) -> (6,)`` (the torque that holds the arm), e.g. the fake arm's
    ``jaco_teach.robot.model.ArmModel``.
    ``lower``/``upper``: hard stops (rad, +-inf where there is none); a joint reaching one stops there
    and is listed by :meth:`step` so the actuator can report it.
    ``position_gain``: 1/s, the position loop's bandwidth; ``max_velocity`` rad/s and
    ``max_acceleration`` rad/s^2 bound the position loop's motion. The loop feeds the command stream's
    speed forward (``ff_velocity``, valid until plant time ``ff_until``), as an actuator interpolating
    a streamed position target does.
    """

    def __init__(self, model, q0: np.ndarray, *, friction: Friction, lower: np.ndarray, upper: np.ndarray,
                 max_velocity: np.ndarray, max_acceleration: np.ndarray, position_gain: float = 50.0,
                 dt: float = 1e-3, model_rate_hz: float = 1000.0) -> None:
        self.model = model
        self.q = np.array(q0, dtype=float)
        self.qd = np.zeros(6)
        self.friction = friction
        self.lower = np.asarray(lower, float)
        self.upper = np.asarray(upper, float)
        self.vmax = np.asarray(max_velocity, float)
        self.amax = np.asarray(max_acceleration, float)
        self.kpos = float(position_gain)
        self.dt = float(dt)
        self.model_every = max(1, int(round(1.0 / (model_rate_hz * self.dt))))
        self.torque_joint = np.zeros(6, dtype=bool)
        self.q_target = self.q.copy()
        self.ff_velocity = np.zeros(6)  # rad/s, speed of the incoming position-command stream
        self.ff_until = np.zeros(6)  # plant time (s) until which that feedforward applies
        self.t = 0.0  # plant time, s
        self.tau_motor = np.zeros(6)
        self.tau_ext = np.zeros(6)
        self.tau_joint = np.zeros(6)  # what the joint torque sensors read (N m)
        self._n = 0
        self._M = None
        self._bias = None
        self._g = None
        self._refresh()

    def _refresh(self) -> None:
        self._M = np.asarray(self.model.mass_matrix(self.q), float)
        self._g = np.asarray(self.model.gravity(self.q), float)
        self._bias = self._g + np.asarray(self.model.coriolis(self.q, self.qd), float)

    def gravity(self) -> np.ndarray:
        """The plant's own gravity torques at the current pose (held value), shape (6,) N m."""
        return self._g.copy()

    def step(self, n: int = 1) -> list[int]:
        """Advance ``n`` substeps of ``dt``; returns joint indices that hit a hard stop during them."""
        hits: list[int] = []
        fr = self.friction
        dt = self.dt
        # np.minimum/np.maximum instead of np.clip: the same numbers, a fraction of the cost on (6,)
        # arrays, and this loop runs 1,000 times per simulated second
        mn, mx = np.minimum, np.maximum
        vmax, amax_dt = self.vmax, self.amax * dt
        for _ in range(n):
            if self._n % self.model_every == 0:
                self._refresh()
            self._n += 1
            self.t += dt
            pos = ~self.torque_joint
            qd_old = self.qd.copy()
            qdd = np.zeros(6)
            if pos.any():
                # position loop: proportional velocity demand, bounded in speed and acceleration
                # feedforward of the command stream's own speed plus a correction on the error, whose
                # braking-distance bound sqrt(2 a |e|) keeps the acceleration limit from overshooting
                e = self.q_target - self.q
                ff = np.where(self.t < self.ff_until, self.ff_velocity, 0.0)
                corr = np.minimum(self.kpos * np.abs(e), np.sqrt(2.0 * self.amax * np.abs(e)))
                v_des = mn(mx(ff + np.sign(e) * corr, -vmax), vmax)
                dv = mn(mx(v_des - self.qd, -amax_dt), amax_dt)
                qdd[pos] = dv[pos] / dt
            tj = self.torque_joint
            if tj.any():
                tau = self.tau_motor + self.tau_ext - self._bias - fr.viscous * self.qd
                # coupling from accelerating position joints
                tau = tau - self._M[:, pos] @ qdd[pos]
                resting = np.abs(self.qd) < fr.stick_velocity
                stuck = tj & resting & (np.abs(tau) <= fr.static)
                moving = tj & ~stuck
                if moving.any():
                    direction = np.where(resting, np.sign(tau), np.sign(self.qd))
                    f = tau - fr.coulomb * direction
                    idx = np.flatnonzero(moving)
                    # viscous friction implicit: (M + dt B) qdd = f stays stable for the light wrist
                    A = self._M[np.ix_(idx, idx)] + np.diag(fr.viscous[idx] * dt)
                    qdd[idx] = np.linalg.solve(A, f[idx])
                qdd[stuck] = 0.0
                self.qd[stuck] = 0.0
            self.qd += qdd * dt
            # friction cannot reverse a torque joint's motion within one step: stop at zero instead
            reversed_ = self.torque_joint & (qd_old != 0.0) & (np.sign(self.qd) != np.sign(qd_old))
            self.qd[reversed_] = 0.0
            self.q += self.qd * dt
            low = self.q < self.lower
            high = self.q > self.upper
            if low.any() or high.any():
                hit = low | high
                self.q = mn(mx(self.q, self.lower), self.upper)
                self.qd[hit] = 0.0
                hits.extend(int(i) for i in np.flatnonzero(hit) if int(i) not in hits)
        # joint torque sensors: what the link side carries; in torque mode the motor torque, in
        # position mode what the position loop must give to hold and move the arm
        self.tau_joint = np.where(self.torque_joint, self.tau_motor, self._g)
        return hits

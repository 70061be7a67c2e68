"""Rigid-body plant of the fake arm: M(q) qdd + C(q, qd) qd + g(q) = tau_motor + tau_ext - friction.

The plant is the fake arm's body, with its own parameters (link masses a few percent away from the
driver's model, joint friction), so gravity compensation is tested against a body that is not the
driver's model.

Cost: the model terms (mass matrix, Coriolis vector, gravity: three KDL calls, about 7 us together)
are evaluated every ``model_rate_hz`` (default 1 kHz, i.e. every substep) and may be held between
evaluations on a slower machine (at the arm's speeds, under 1 rad/s, they change by under 0.1 % in
4 ms), while the integrator (semi-implicit Euler, viscous friction implicit, stick-slip Coulomb
friction) substeps at ``1 / dt`` (default 1 kHz). Friction, the stiff term, is recomputed at every
substep. The substep loop is a C++ kernel (``kinova_kdl_ext.Plant``, cpp/kinova_kdl_ext/plant.cpp): in
numpy it cost a third of every simulated second of the lockstep simulation. Its numpy reference, the
same equations line by line, is tests/plant_reference.py, held to it in tests/test_ext_plant.py.
Measured cost: see docs/driver.md.

Joints are either *torque* joints (integrated from the torque balance) or *position* joints (moved by
their actuator's position loop, kinematically: a geared 160:1 actuator in position mode is not
back-drivable by the torques that occur here). Their coupling enters the torque joints' balance
through the held bias terms.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Friction:
    """Per-joint friction, all shape (6,): static (break-away) and Coulomb torque in N m, viscous in N m s/rad."""

    static: np.ndarray
    coulomb: np.ndarray
    viscous: np.ndarray
    stick_velocity: float = 1e-3
    """rad/s below which a joint counts as at rest for stiction."""


class ArmPlant:
    """Integrates the arm's joints; angles in rad, velocities rad/s, torques N m, arrays shape (6,).

    ``model``: the fake arm's own dynamics, a ``jaco_teach.robot.model.ArmModel`` (its C++ chain is
    what the kernel evaluates: ``mass_matrix``, ``coriolis`` C(q, qd) qd and ``gravity``).
    ``lower``/``upper``: hard stops (rad, +-inf where there is none); a joint reaching one stops there
    and is listed by :meth:`step` so the actuator can report it.
    ``position_gain``: 1/s, the position loop's bandwidth; ``max_velocity`` rad/s and
    ``max_acceleration`` rad/s^2 bound the position loop's motion. The loop feeds the command stream's
    speed forward (``ff_velocity``, valid until plant time ``ff_until``), as an actuator interpolating
    a streamed position target does.

    State arrays (``q``, ``qd``, ``q_target``, ``ff_velocity``, ``ff_until``, ``tau_motor``, ``tau_ext``,
    ``tau_joint``, ``torque_joint``) are (6,) views into the kernel: write elements in place, or assign a
    whole (6,) array, which is copied in.
    """

    _STATE = ("q", "qd", "q_target", "ff_velocity", "ff_until", "tau_motor", "tau_ext", "tau_joint", "torque_joint")

    def __init__(self, model, q0: np.ndarray, *, friction: Friction, lower: np.ndarray, upper: np.ndarray,
                 max_velocity: np.ndarray, max_acceleration: np.ndarray, position_gain: float = 50.0,
                 dt: float = 1e-3, model_rate_hz: float = 1000.0) -> None:
        from jaco_teach import kinova_kdl_ext as ext

        self.model = model
        self.friction = friction
        self.lower = np.asarray(lower, float)
        self.upper = np.asarray(upper, float)
        self.vmax = np.asarray(max_velocity, float)
        self.amax = np.asarray(max_acceleration, float)
        self.kpos = float(position_gain)
        self.dt = float(dt)
        self.model_every = max(1, int(round(1.0 / (model_rate_hz * self.dt))))
        self._k = ext.Plant(model.ext, np.asarray(q0, float), self.lower, self.upper, self.vmax, self.amax,
                            np.asarray(friction.static, float), np.asarray(friction.coulomb, float),
                            np.asarray(friction.viscous, float), float(friction.stick_velocity), self.kpos,
                            self.dt, self.model_every)
        # the views, taken once and kept as plain attributes (read on the 1 kHz path without a Python
        # call): element writes from the fake arm land in the kernel's own state
        self._views = {name: getattr(self._k, name) for name in self._STATE}
        for name, view in self._views.items():
            object.__setattr__(self, name, view)

    def __setattr__(self, name: str, value) -> None:
        views = self.__dict__.get("_views")
        if views is not None and name in views:
            v = np.asarray(value, dtype=views[name].dtype)
            if v.shape != (6,):
                raise ValueError(f"plant.{name} takes 6 values, got shape {v.shape}")
            views[name][:] = v
        else:
            object.__setattr__(self, name, value)

    @property
    def t(self) -> float:
        """Plant time, s."""
        return self._k.t

    @t.setter
    def t(self, value: float) -> None:
        self._k.t = float(value)

    def _refresh(self) -> None:
        self._k.refresh()

    def gravity(self) -> np.ndarray:
        """The plant's own gravity torques at the current pose (held value), shape (6,) N m."""
        return self._k.g.copy()

    def step(self, n: int = 1) -> list[int]:
        """Advance ``n`` substeps of ``dt``; returns joint indices that hit a hard stop during them."""
        return self._k.step(int(n))

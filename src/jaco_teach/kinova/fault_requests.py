"""A fault request (``~fake_arm/inject``, tests, the bench) applied to a fake arm: checked, then set.

Pure dispatch over :class:`jaco_teach.kinova.fake_arm.FakeArm`'s public fault API; the node only
translates the service message. A refused request changes nothing and says why.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from . import protocol as p
from .fake_arm import FakeArm

FAULTS = ("drop_rate", "corrupt_rate", "latency", "silent", "deaf", "torque_sensor_offset", "external_torque",
          "watchdog_timeout", "hardware_error", "clear")


def apply_fault(fake: FakeArm, fault: str, value: float = 0.0, values: Sequence[float] = (), joint: int = 0,
                kind: str = "") -> str:
    """Apply one fault to ``fake``; returns a one-line description; ValueError (nothing changed) for an
    unknown fault, a value out of its range or a wrong number of values.

    ``value``: drop_rate / corrupt_rate probability 0..1, latency s 0..1, silent / deaf 0 or 1 (off / on),
    watchdog_timeout s 0.001..5. ``values`` (6,): torque_sensor_offset or external_torque, N m per joint.
    ``joint`` (0..5) and ``kind`` (an ErrorKind name, default CURRENT): hardware_error.
    ``clear``: no injected fault, no hand on the arm, the built configuration.
    """
    if fault in ("drop_rate", "corrupt_rate", "latency"):
        fake.set_faults(**{fault: float(value)})  # the arm checks the range
    elif fault in ("silent", "deaf"):
        fake.set_faults(**{fault: bool(value)})
    elif fault == "torque_sensor_offset":
        fake.set_faults(torque_sensor_offset=list(values))
    elif fault == "external_torque":
        fake.set_external_torque(np.asarray(list(values), float))
    elif fault == "watchdog_timeout":
        fake.set_watchdog_timeout(value)
    elif fault == "hardware_error":
        try:
            error = p.ErrorKind[kind or "CURRENT"]
        except KeyError:
            raise ValueError(f"unknown error kind {kind!r}; known: {[e.name for e in p.ErrorKind]}") from None
        fake.inject_hardware_error(joint, error)
    elif fault == "clear":
        fake.clear_faults()
    else:
        raise ValueError(f"unknown fault {fault!r}; known: {', '.join(FAULTS)}")
    return f"{fault} set"

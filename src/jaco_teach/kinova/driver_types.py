"""Value types of the driver's API (samples, results, recordings, status) and its error."""
from __future__ import annotations

import threading
from dataclasses import dataclass, field
from enum import Enum
from typing import Callable, Optional

import numpy as np

from . import protocol as p
from .stream import TrajectoryClock
from .trajectory import JointTrajectory

ADDR = p.JOINT_ADDRESSES
STATE_CMDS = (p.Command.SEND_ALL_VALUES_1, p.Command.SEND_ACTUALPOSITION)


def joint_names(joints) -> str:
    """``joint 2 (0x11), joint 5 (0x14)``: joints (0-based indices) as an operator reads them."""
    return ", ".join(f"joint {j + 1} (0x{ADDR[j]:02X})" for j in joints)


class DriverError(RuntimeError):
    """The driver cannot do what was asked (wrong mode, silent or faulty arm, refused switch...)."""


class Mode(str, Enum):
    """What the driver is doing."""

    DISCONNECTED = "disconnected"
    HOLD = "hold"
    EXECUTING = "executing"
    DEMONSTRATION = "demonstration"
    LOST = "lost"
    FAULT = "fault"


@dataclass(frozen=True)
class JointSample:
    """Measured joints at driver time ``t`` (s, the driver's clock): ``q`` rad, ``qd`` rad/s, ``tau`` N m, (6,)."""

    t: float
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray


@dataclass
class ExecutionResult:
    """What the arm did: ``t`` (M,) s from the start, measured ``q`` (M, 6) rad, commanded ``q_cmd`` (M, 6)."""

    t: np.ndarray
    q: np.ndarray
    q_cmd: np.ndarray
    ok: bool
    error: str = ""
    cancelled: bool = False
    max_tracking_error: float = 0.0  # rad
    held_back: float = 0.0
    """s by which the trajectory's own clock fell behind the driver's: a late control cycle does not
    advance it by more than 1.5 periods (see :class:`~jaco_teach.kinova.stream.TrajectoryClock`)."""
    t_start: float = 0.0
    """Driver clock s at which the execution began: ``t`` counts from here."""
    q_true: Optional[np.ndarray] = None
    """(M, 6) rad: a simulated arm's true joints at ``t``, filled in by whoever owns the simulation rig
    (never by the driver, which sees only what the arm reports); None on a real arm."""


@dataclass
class Recording:
    """A kinesthetic demonstration: ``t`` (M,) s from its start, ``q`` (M, 6) rad, and how it ended."""

    t: np.ndarray
    q: np.ndarray
    message: str = ""


@dataclass(frozen=True)
class DriverStatus:
    """Health for the operator: ``mode``, whether the link answers, fault flag, and the latest reason."""

    mode: Mode
    link_ok: bool
    fault: bool
    message: str
    cycles: int = 0
    missed_replies: int = 0
    rejected_replies: int = 0
    overruns: int = 0
    rate_hz: float = 0.0


@dataclass
class _Execution:
    traj: JointTrajectory
    on_progress: Callable | None
    clock: TrajectoryClock  # the trajectory's own clock, which stalls do not advance
    done: threading.Event = field(default_factory=threading.Event)
    cancel: bool = False
    finished_t: float | None = None
    ts: list = field(default_factory=list)
    qs: list = field(default_factory=list)
    cmds: list = field(default_factory=list)
    max_err: float = 0.0
    result: ExecutionResult | None = None


@dataclass
class _Demo:
    t0: float
    ts: list = field(default_factory=list)
    qs: list = field(default_factory=list)

"""The session's collaborators, as small interfaces: a learner, an arm, a judge.

The session talks to these and nothing else, so its tests use simple fakes, the teach node hands it
the real learner and an arm that speaks to the driver node, and a fast run may use the kinematic arm.
``RealLearner`` adapts ``jaco_teach.learning.learner.Learner`` (docs/contracts.md) to ``LearnerPort``.
"""
from __future__ import annotations

import copy
import threading
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, Callable, List, Optional, Sequence, Tuple

import numpy as np

from .interface import Outcome


@dataclass
class Pair:
    """A proposed pair: ``weights`` (2, D*K); ``trajectories`` two objects with ``t`` (N,) s,
    ``q`` (N, 6) rad and ``qd`` (N, 6) rad/s (after the speed factor)."""

    pair_id: int
    weights: np.ndarray
    trajectories: Sequence[Any]


@dataclass
class Followed:
    """What the arm did: ``ok`` False when cancelled or faulted (``error`` says why); ``t`` (M,) s from
    the start of the movement, ``q`` (M, 6) rad as measured; ``held_back`` s by which late control cycles
    of the driver's host lengthened it (the driver slows rather than rushes). ``q_true`` (M, 6) rad: where a
    simulation knows it, where the arm truly was at ``t``; the simulated judge uses it when given (the ball
    meets the club where it is, not where the joint sensors say, whose noise would make the verdict
    depend on how many readings an arm had given before)."""

    ok: bool
    t: np.ndarray
    q: np.ndarray
    error: str = ""
    cancelled: bool = False
    held_back: float = 0.0
    q_true: Optional[np.ndarray] = None


class LearnerPort(ABC):
    """What the session needs of the learner. Refusals raise ValueError and change nothing."""

    @abstractmethod
    def propose(self) -> Pair: ...

    @abstractmethod
    def feedback(self, pair_id: int, preference: str, guidance: Tuple[bool, bool],
                 correction: Tuple[bool, bool], save_fallback: Tuple[bool, bool]) -> None: ...

    @abstractmethod
    def demonstrate(self, t: np.ndarray, q: np.ndarray) -> None:
        """Fit the recording (t (M,) s, q (M, 6) rad) as the new mean; forget the past."""

    @abstractmethod
    def load_fallback(self) -> None: ...

    @abstractmethod
    def set_exploration(self, level: int) -> None: ...

    @abstractmethod
    def set_speed(self, factor: float) -> Tuple[float, str]:
        """Set the speed factor; return (factor in effect, note saying why it was clamped or '')."""

    @abstractmethod
    def retime(self, pair: Pair) -> Pair:
        """The same pair's trajectories at the current speed factor (for replays after a speed change)."""

    @abstractmethod
    def n_fallbacks(self) -> int: ...

    @abstractmethod
    def to_json(self) -> str: ...

    def snapshot_json(self) -> str:
        """:meth:`to_json`'s text, made so that other threads get the interpreter in between (a
        snapshot is serialised beside the session's replies). Default: ``to_json()``."""
        return self.to_json()

    def fork(self) -> "LearnerPort":
        """An independent copy to try a change on: the session applies a change to a fork, journals
        it, and only then takes the fork as its learner, so a change the journal could not record never
        takes effect (and a committed learner is never changed again, so it can be serialised from
        another thread). Default: a deep copy."""
        return copy.deepcopy(self)


class LearnerFactory(ABC):
    """Makes the session's learner: fresh (seeded) or restored from the journal's learner_state."""

    @abstractmethod
    def new(self, seed: int) -> LearnerPort: ...

    @abstractmethod
    def from_json(self, state: str) -> LearnerPort: ...


class Arm(ABC):
    """What the session needs of the arm (the driver, in this process or behind the driver node)."""

    def prepare(self, trajectory: Any) -> None:
        """Bring the arm to the trajectory's start (blocks; not part of the judged movement).
        Raise ArmError when that fails. Default: nothing to do."""

    def ready(self) -> Tuple[bool, str]:
        """(True, '') when the arm can move; else (False, why), e.g. after a lost link until the driver
        reports it back. Default: always ready."""
        return True, ""

    @abstractmethod
    def execute(self, trajectory: Any) -> Followed:
        """Run the trajectory, blocking until done, cancelled or faulted."""

    @abstractmethod
    def cancel(self) -> None:
        """Cancel a running ``execute`` (from another thread); the arm holds where it is."""

    @abstractmethod
    def stop(self) -> None:
        """Emergency stop: cancel anything, leave torque mode, hold."""

    @abstractmethod
    def start_demonstration(self) -> None:
        """Float under gravity compensation and record; raise ArmError with the reason if refused."""

    @abstractmethod
    def stop_demonstration(self) -> Tuple[np.ndarray, np.ndarray]:
        """Back to holding; return the recording (t (M,) s, q (M, 6) rad)."""

    def close(self) -> None:
        pass


class ArmError(RuntimeError):
    """The arm refused or failed a request; the message is shown to the experimenter."""


Judge = Callable[[np.ndarray, np.ndarray], Optional[Outcome]]
"""Judge of one executed movement: (t (M,) s, q (M, 6) rad followed) -> Outcome, or None if unknown."""


class KinematicArm(Arm):
    """An ideal arm that follows every trajectory exactly (no ROS, no fake arm).

    ``time_scale``: wall seconds per trajectory second (0 = instant); used by ROS-free tests and for
    fast simulated studies. Demonstrations replay ``demo_recording`` (t (M,), q (M, 6)) when given.
    """

    def __init__(self, time_scale: float = 0.0,
                 demo_recording: Optional[Tuple[np.ndarray, np.ndarray]] = None) -> None:
        self.time_scale = time_scale
        self.demo_recording = demo_recording
        self._cancel = threading.Event()
        self.demonstrating = False
        self.executed: List[Any] = []
        self.fail_next: str = ""      # tests: the next execute faults with this message

    def execute(self, trajectory: Any) -> Followed:
        self._cancel.clear()
        t = np.asarray(trajectory.t, dtype=float)
        q = np.asarray(trajectory.q, dtype=float)
        if self.fail_next:
            msg, self.fail_next = self.fail_next, ""
            return Followed(False, t[:1], q[:1], error=msg)
        if self.time_scale > 0:
            if self._cancel.wait(float(t[-1] - t[0]) * self.time_scale):
                return Followed(False, t[:1], q[:1], error="cancelled", cancelled=True)
        elif self._cancel.is_set():
            return Followed(False, t[:1], q[:1], error="cancelled", cancelled=True)
        self.executed.append(trajectory)
        return Followed(True, t.copy(), q.copy())

    def cancel(self) -> None:
        self._cancel.set()

    def stop(self) -> None:
        self._cancel.set()
        self.demonstrating = False

    def start_demonstration(self) -> None:
        if self.demo_recording is None:
            raise ArmError("this arm has no demonstration recording to play back")
        self.demonstrating = True

    def stop_demonstration(self) -> Tuple[np.ndarray, np.ndarray]:
        if not self.demonstrating:
            raise ArmError("no demonstration is running")
        self.demonstrating = False
        t, q = self.demo_recording
        return np.asarray(t, float), np.asarray(q, float)


class RealLearner(LearnerPort):
    """``jaco_teach.learning.learner.Learner`` behind the LearnerPort interface."""

    def __init__(self, learner: Any) -> None:
        self.learner = learner

    def propose(self) -> Pair:
        p = self.learner.propose_pair()
        return Pair(int(p.pair_id), np.asarray(p.weights, dtype=float), list(p.trajectories))

    def feedback(self, pair_id, preference, guidance, correction, save_fallback) -> None:
        from jaco_teach.learning.feedback import Feedback, Preference
        fb = Feedback(preference=Preference.parse(preference), guidance=tuple(guidance),
                      correction=tuple(correction), save_fallback=tuple(save_fallback))
        self.learner.give_feedback(pair_id, fb)

    def demonstrate(self, t, q) -> None:
        self.learner.demonstrate(np.asarray(t, float), np.asarray(q, float))

    def load_fallback(self) -> None:
        self.learner.load_fallback()

    def set_exploration(self, level: int) -> None:
        self.learner.set_exploration(level)

    def set_speed(self, factor: float) -> Tuple[float, str]:
        res = self.learner.set_speed(factor)
        return float(res.factor), str(res.note)

    def retime(self, pair: Pair) -> Pair:
        return Pair(pair.pair_id, pair.weights, list(self.learner.trajectories_for(pair.weights)))

    def n_fallbacks(self) -> int:
        return int(self.learner.n_fallbacks())

    def to_json(self) -> str:
        return self.learner.to_json()

    def fork(self) -> "RealLearner":
        return RealLearner(self.learner.copy())

    def snapshot_json(self) -> str:
        from .snapshots import dumps_in_pieces
        return dumps_in_pieces(self.learner.state_dict())


class RealLearnerFactory(LearnerFactory):
    """Builds the PIBB^2 learner from config/learner.yaml and config/task.yaml (or given configs).

    The movement model, checker and arm model are built once and shared by every learner it makes.
    """

    def __init__(self, learner_config: Any = None, task: Any = None, arm_model: Any = None) -> None:
        from jaco_teach.robot.model import ArmModel
        from jaco_teach.task.learner_factory import make_parts
        from jaco_teach.learning.settings import load_learner_config
        from jaco_teach.task.settings import load_task_config
        # make_parts fits the initial mean from *this* task's swing, not the shipped one.
        self.parts = make_parts(learner_config or load_learner_config(), task or load_task_config(),
                                arm_model or ArmModel.default())
        self.cfg, self.task, self.arm_model = self.parts.config, self.parts.task, self.parts.arm
        self.model, self.checker = self.parts.model, self.parts.checker

    def new(self, seed: int) -> RealLearner:
        from jaco_teach.learning.learner import Learner
        return RealLearner(Learner(self.cfg, self.model, self.checker, seed,
                                   initial_mean=self.parts.initial_mean.copy()))

    def from_json(self, state: str) -> RealLearner:
        from jaco_teach.learning.learner import Learner
        return RealLearner(Learner.from_json(state, self.model, self.checker))

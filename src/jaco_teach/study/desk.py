"""A real study Session at the desk, for the GUI without ROS: its tests and its screenshots.

:func:`desk_session` builds the one Session (study/session.py) on the kinematic arm, whose movements
take their time on a simulated clock (study/sim_session.SimClockArm), with a journal in the caller's
folder, a learner (the fast ``FakeLearner`` by default, or the real one) and an optional judge, and
hands it out behind a :class:`~jaco_teach.study.local_client.RecordingClient`.

What a real session does not do on its own is brought about where it comes from in the lab, never by
setting the session's state: :class:`DeskArm` holds a movement until the caller lets it go (the arm is
moving), fails one (``fail_next``: a tracking error) or reports itself not ready (``not_ready``: a
lost link); :meth:`Desk.freeze_time` stops the simulated clock (the session then waits for the arm);
:class:`ScriptedJudge` gives the outcomes the caller names; :class:`FullDisk` is a journal whose disk
is full. The session's rules, phases, refusals and messages are its own.
"""
from __future__ import annotations

import contextlib
import errno
import os
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator, List, Optional, Sequence, Tuple

import numpy as np

from ..clock import SimClock
from .fakes import FakeLearnerFactory
from .interface import Group, Outcome, Phase, SessionState
from .journal import Journal, journal_path
from .local_client import RecordingClient
from .ports import ArmError, Followed, LearnerFactory
from .session import Session, SessionConfig
from .sim_session import SimClockArm

DESK_START = 1.8e9
"""Unix s at which a desk session's simulated clock starts (the journal's stamps count from it)."""


class DeskArm(SimClockArm):
    """The kinematic arm on the simulated clock, with the lab's troubles on request.

    ``hold()``: from now on every movement waits, as a moving arm does, until ``release(n)`` lets ``n``
    movements go (a cancel, from a pause or an emergency stop, ends a waiting movement as cancelled).
    ``fail_next`` (str): the next movement faults with this message. ``not_ready`` (str): the arm
    reports itself not ready with this reason ('' = ready). A demonstration returns
    ``demo_recording`` (t (M,) s, q (M, 6) rad) when given, else the last movement shown (the person
    guided the arm along it)."""

    def __init__(self, clock: SimClock,
                 demo_recording: Optional[Tuple[np.ndarray, np.ndarray]] = None) -> None:
        super().__init__(clock)
        self.demo_recording = demo_recording
        self.not_ready = ""
        self._held = False
        self._go = threading.Semaphore(0)
        self.waiting = 0          # movements waiting for their release now

    def hold(self, on: bool = True) -> None:
        """Movements wait for :meth:`release` (``on``) or run at once again (not ``on``: the waiting
        ones go on too)."""
        if on and not self._held:
            self._go = threading.Semaphore(0)      # no release left over from an earlier hold
        self._held = bool(on)

    def release(self, n: int = 1) -> None:
        """Let ``n`` held movements go."""
        self._go.release(n)

    def ready(self) -> Tuple[bool, str]:
        return (not self.not_ready, self.not_ready)

    def execute(self, trajectory: Any) -> Followed:
        if self._held:
            self._cancel.clear()
            self.waiting += 1
            try:
                while self._held and not self._go.acquire(timeout=0.01):
                    if self._cancel.is_set():
                        t, q = np.asarray(trajectory.t, float), np.asarray(trajectory.q, float)
                        return Followed(False, t[:1], q[:1], error="cancelled", cancelled=True)
            finally:
                self.waiting -= 1
        return super().execute(trajectory)

    def start_demonstration(self) -> None:
        if self.demo_recording is None and not self.executed:
            raise ArmError("no movement has been shown yet to demonstrate along")
        self.demonstrating = True

    def stop_demonstration(self) -> Tuple[np.ndarray, np.ndarray]:
        if self.demo_recording is None and self.demonstrating and self.executed:
            last = self.executed[-1]
            self.demo_recording = (np.asarray(last.t, float).copy(), np.asarray(last.q, float).copy())
            try:
                return super().stop_demonstration()
            finally:
                self.demo_recording = None
        return super().stop_demonstration()


class ScriptedJudge:
    """Judge that gives ``outcomes`` in order, one per judged movement (None: the judge cannot tell),
    then ``then`` for every further one."""

    def __init__(self, outcomes: Sequence[Optional[Outcome]] = (), then: Optional[Outcome] = None) -> None:
        self._left: List[Optional[Outcome]] = list(outcomes)
        self.then = then
        self._lock = threading.Lock()

    def __call__(self, t: np.ndarray, q: np.ndarray) -> Optional[Outcome]:
        with self._lock:
            return self._left.pop(0) if self._left else self.then


class FullDisk:
    """The journal's os.write/os.fsync seam (``Journal(write=, sync=)``): while ``full``, a line that
    holds ``only`` (bytes, None = every line) fails with ENOSPC, as on a full disk."""

    def __init__(self, only: Optional[bytes] = None) -> None:
        self.full = False
        self.only = only

    def write(self, fd: int, data: Any) -> int:
        if self.full and (self.only is None or self.only in bytes(data)):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return os.write(fd, data)

    def sync(self, fd: int) -> None:
        os.fsync(fd)


_REAL: List[LearnerFactory] = []


def real_learners() -> LearnerFactory:
    """The real learner's factory (config/learner.yaml, config/task.yaml), built once per process."""
    if not _REAL:
        from .ports import RealLearnerFactory
        _REAL.append(RealLearnerFactory())
    return _REAL[0]


@dataclass
class Desk:
    """A desk session's parts: ``session``, ``client`` (a RecordingClient over it), ``arm``, ``clock``."""

    session: Session
    client: RecordingClient
    arm: DeskArm
    clock: SimClock
    _frozen: bool = False

    def state(self) -> SessionState:
        """The session's state now."""
        return self.session.state()

    def wait(self, predicate: Callable[[SessionState], bool], timeout: float = 20.0) -> SessionState:
        """Block until ``predicate(state)`` holds (wall s ``timeout``; TimeoutError otherwise)."""
        return self.session.wait_for(predicate, timeout)

    def awaiting(self, trial: Optional[int] = None, timeout: float = 20.0) -> SessionState:
        """Wait until the session awaits feedback (of ``trial``, when given)."""
        return self.wait(lambda s: s.phase == Phase.AWAITING_FEEDBACK and (trial is None or s.trial == trial),
                         timeout)

    def playing(self, movement: int, timeout: float = 20.0) -> SessionState:
        """Wait until the arm is moving ``movement`` (1|2) and the session says so."""
        return self.wait(lambda s: s.playing == movement and self.arm.waiting > 0, timeout)

    def start(self, wait: bool = True) -> SessionState:
        """Start the session (not recorded as a client call); ``wait``: until trial 1 awaits feedback."""
        r = self.session.start_session()
        if not r.ok:
            raise RuntimeError(f"the desk session did not start: {r.message}")
        return self.awaiting(1) if wait else self.state()

    def to_trial(self, trial: int, preference: str = "none",
                 marks: Callable[[int], Tuple[Optional[bool], Optional[bool]]] = lambda k: (None, None)) -> SessionState:
        """Answer ``preference`` (not recorded as client calls) until ``trial`` awaits feedback.
        ``marks(k)``: the experimenter's hit marks of trial k's movements before its answer (None: no
        mark; a movement the submit waits for and ``marks`` leaves unmarked is marked a miss)."""
        st = self.awaiting()
        while st.trial < trial:
            k = st.trial
            for m, hit in enumerate(marks(k), start=1):
                if hit is None and m in self.state().marks_missing:
                    hit = False
                if hit is not None:
                    r = self.session.mark_hit(m, bool(hit), k)
                    if not r.ok:
                        raise RuntimeError(f"mark of trial {k} movement {m} refused: {r.message}")
            r = self.session.submit_feedback(preference)
            if not r.ok:
                raise RuntimeError(f"feedback in trial {k} refused: {r.message}")
            st = self.awaiting(k + 1)
        return st

    @contextlib.contextmanager
    def freeze_time(self) -> Iterator[None]:
        """Simulated time stands still inside (the calling thread holds the clock and does not move
        it): a session waiting for the arm to report back keeps waiting."""
        self.clock.attach_stepper()
        self._frozen = True
        try:
            yield
        finally:
            self._unfreeze()

    def _unfreeze(self) -> None:
        if self._frozen:
            self._frozen = False
            self.clock.detach_stepper()

    def close(self) -> None:
        """Let time run again, let held movements go, close the session (journal closed)."""
        self._unfreeze()
        self.arm.hold(False)
        self.client.close()
        self.session.close()


def desk_session(journal_dir: os.PathLike | str, participant: str = "P07", group: Group | int = 2,
                 n_trials: int = 40, lang: str = "de", learners: Optional[LearnerFactory] = None,
                 judge: Optional[Callable[[np.ndarray, np.ndarray], Optional[Outcome]]] = None,
                 disk: Optional[FullDisk] = None, silent: bool = False,
                 demo_recording: Optional[Tuple[np.ndarray, np.ndarray]] = None, **config: Any) -> Desk:
    """A real Session for ``participant`` in ``group`` with its journal ``<journal_dir>/<participant>.jsonl``.

    ``learners``: the learner's factory (default: the seeded FakeLearner, fast; :func:`real_learners`
    for the real one). ``judge``: rates each movement (None: hand marks only, as with the real arm).
    ``disk``: the journal's write seam. ``silent``: the client publishes nothing (see RecordingClient).
    ``config``: further SessionConfig fields (``seed`` defaults to 1, ``speed_max``, ...)."""
    clock = SimClock(start=DESK_START)
    io = dict(write=disk.write, sync=disk.sync) if disk is not None else {}
    journal = Journal(journal_path(Path(journal_dir), participant), clock=clock, fsync=False, **io)
    config.setdefault("seed", 1)
    cfg = SessionConfig(participant=participant, group=Group.parse(group), n_trials=n_trials, lang=lang,
                        **config)
    arm = DeskArm(clock, demo_recording=demo_recording)
    session = Session(cfg, learners if learners is not None else FakeLearnerFactory(), arm, journal,
                      judge=judge, clock=clock)
    return Desk(session, RecordingClient(session, silent=silent), arm, clock)

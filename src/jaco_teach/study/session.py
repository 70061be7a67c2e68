"""The study session: a state machine over one participant's trials, driving learner, arm and judge.

ROS-free. Commands (the TeachClient calls) arrive from any thread; each is checked against the phase
and the group, refused with a reason and no change when it does not fit, otherwise journaled
(fsynced) and then acknowledged. Executions run on one worker thread, so a command never waits for
the arm; pause and emergency stop cancel the running movement.

Trials: trial k starts when its pair is proposed and ends with the feedback on that pair. A
demonstration or a loaded fallback replaces the pair of the current trial (the trial counts pairs
that were evaluated, as the paper's 40 evaluations do). After ``n_trials`` feedbacks the session is
finished.

Journal (docs/journal.md): an event is on disk (fsynced) before it takes effect and before the reply;
a change of the learner is tried on a fork and committed only once its event is journaled. When the
journal cannot be written (disk full) the call is refused, nothing changes, ``last_error`` says why,
and the same call goes through once there is space again; the worker pauses the same way.

Resume: the journal's last ``learner_state`` snapshot (one every ``snapshot_every`` trials or so,
written off the reply path, study/snapshots.py) restores the learner, and the learner's events since
are applied again (study/resume.py), bit for bit: the pair of the interrupted trial is proposed again
(checked against the journal) with the controls used since. The resumed session waits, paused, until
``start_session``, then shows the pair again.

Why one module: the study's one state machine. Every command's phase rule, its journal event and its
reply are read together, and the trial worker shares the session's lock and phase. Snapshots
(study/snapshots.py), resume (study/resume.py), idempotency and the interface's checks live apart.
"""
from __future__ import annotations

import functools
import logging
import queue
import threading
import time
import zlib
from dataclasses import dataclass
from typing import Any, Callable, List, Optional, Tuple

import numpy as np

from ..clock import Clock, WallClock
from ..config.defaults import SPEED_MAX, SPEED_MIN
from .interface import (ArgumentError, Controls, Group, Outcome, Phase, RECORDABLE_CONTROLS, Reply,
                        SessionState, _Subscribers, allowed_controls, check_exploration,
                        check_feedback, check_movement, check_speed)
from .idempotency import ReplyMemory, tagged
from .journal import Journal, JournalError, JournalWriteError
from .marks import executions_run
from .messages import text
from .participant_id import check_participant_id
from .ports import Arm, ArmError, Followed, Judge, LearnerFactory, LearnerPort, Pair
from .resume import ResumeError, find_resume_point, replay
from .snapshots import SnapshotJob, snapshot_due

log = logging.getLogger(__name__)
"""Diagnostics of every session (refusals, journal and arm failures); nodes forward them to rosout."""

META_ONLY = {"guidance", "correction", "save_fallback", "exploration", "speed", "start_demonstration",
             "load_fallback"}


@dataclass(frozen=True)
class SessionConfig:
    """One participant's session. ``seed`` None: derived from the participant id (crc32), so a
    participant's run is reproducible. ``speed_min``/``speed_max``: accepted speed factors."""

    participant: str
    group: Group
    n_trials: int = 40
    lang: str = "de"
    seed: Optional[int] = None
    exploration_default: int = 2
    speed_default: float = 1.0
    speed_min: float = SPEED_MIN
    speed_max: float = SPEED_MAX
    arm_recovery_timeout: float = 30.0    # s the session waits for a failed arm to report back
    # Absenden (submit) is refused until both movements of the trial carry a hit mark: with the real
    # arm the experimenter marks by hand, so the next trial cannot start before the marks are in.
    submit_waits_for_marks: bool = False
    extra: Optional[dict] = None          # journaled with session_started (config used)
    snapshot_every: int = 10              # [feedbacks] at least this many between learner snapshots
    snapshot_growth: float = 0.25         # [-] and at least this share of the feedbacks so far

    def __post_init__(self) -> None:
        if int(self.snapshot_every) < 1 or not self.snapshot_growth >= 0:
            raise ValueError(f"snapshot_every must be >= 1 and snapshot_growth >= 0, got "
                             f"{self.snapshot_every!r}, {self.snapshot_growth!r}")

    @property
    def effective_seed(self) -> int:
        return int(self.seed) if self.seed is not None else zlib.crc32(self.participant.encode()) & 0x7FFFFFFF


def _command(fn: Callable[..., Reply]) -> Callable[..., Reply]:
    """Public command: run it, then publish the new state outside the session lock.

    ``request_id`` (keyword, '' = none): a retried call with the same id gets the first call's reply
    and does nothing again (study/idempotency.py)."""
    @functools.wraps(fn)
    def wrapper(self: "Session", *args: Any, request_id: str = "", **kwargs: Any) -> Reply:
        def run() -> Reply:
            try:
                return fn(self, *args, **kwargs)
            except JournalWriteError as exc:
                # Every command journals before it changes anything, so here nothing has changed.
                return self._journal_refused(exc)
        reply = self._replies.run(request_id, run)
        self._publish()
        return reply
    return wrapper


class Session:
    """One participant's study session.

    ``learners`` makes or restores the learner; ``arm`` executes; ``judge`` (simulation) rates every
    followed movement; ``journal`` holds every event. ``clock``: stamps of executions and the waits of
    the session (the wall clock in unix s by default; a simulation's SimClock, on which the journal
    should run too). Diagnostics go to the ``jaco_teach.study.session`` logger (:data:`log`).
    """

    def __init__(self, config: SessionConfig, learners: LearnerFactory, arm: Arm, journal: Journal,
                 judge: Optional[Judge] = None, clock: Optional[Clock] = None) -> None:
        check_participant_id(config.participant)
        self.cfg = config
        self.arm = arm
        self.judge = judge
        self.journal = journal
        self._clock: Clock = clock if clock is not None else WallClock(unix=True)
        self._arm_waiting = False
        self._lock = threading.RLock()
        self._subs = _Subscribers()
        self._outcome_subs = _Subscribers()
        self._emit_lock = threading.Lock()
        self._jobs: "queue.Queue[Optional[tuple]]" = queue.Queue()
        self._gen = 0                      # bumped by pause/stop/e-stop: stale jobs give up
        self._phase = Phase.IDLE
        self._trial = 0
        self._pair: Optional[Pair] = None
        self._playing = 0
        self._exploration = config.exploration_default
        self._speed = config.speed_default
        self._speed_note = ""
        self._last_error = ""
        self._last_message = ""
        self._outcomes: List[Optional[Outcome]] = [None, None]
        self._hits: dict = {}              # (trial, movement) -> bool, last mark wins
        self._ran: dict = {}               # (trial, movement) -> seq of its completed first showing
        self._speed_effective = 0.0        # the current pair's effective factor (0: no pair)
        self._resume_phase: Optional[Phase] = None
        self._resumed = False
        self._learners = learners
        self._feedbacks = 0                # feedback events journaled
        in_state = 0
        for note in journal.notes:
            log.warning(note)
        self._replies = ReplyMemory.from_events(journal.events)   # retried request ids, across restarts
        if journal.events:
            self.learner, in_state = self._restore(journal.events)
            tail = [n for n in journal.notes if "cut" in n]
            if tail:
                self._last_message += f" ({tail[0]})"
        else:
            self.learner = learners.new(config.effective_seed)
            self.learner.set_exploration(self._exploration)
            _, self._speed_note = self.learner.set_speed(self._speed)
        self._snap_in_last = self._snap_written = in_state   # feedbacks the last queued / written snapshot includes
        self._snap_pending = 0
        self._snap_cond = threading.Condition()
        self._worker = threading.Thread(target=self._work, name="session-worker", daemon=True)
        self._worker.start()

    # ------------------------------------------------------------------ resume
    def _restore(self, events: List[dict]) -> Tuple[LearnerPort, int]:
        """The learner re-derived from the journal, and the feedbacks its last snapshot includes."""
        where = str(self.journal.path)
        point = find_resume_point(events, self.cfg.participant, int(self.cfg.group), where)
        if point.state_index is None:
            # Killed between session_started and the first snapshot: nothing was learned yet, so the
            # seeded fresh learner is the state; journal it now so later resumes find it.
            learner = self._learners.new(self.cfg.effective_seed)
            learner.set_exploration(self._exploration)
            learner.set_speed(self._speed)
            self.journal.append("learner_state", 0, state=learner.to_json(), exploration=self._exploration,
                                speed=self._speed, after_seq=len(self.journal.events) - 1)
            point = find_resume_point(self.journal.events, self.cfg.participant, int(self.cfg.group), where)
        learner = self._learners.from_json(self.journal.events[point.state_index]["state"])
        self._hits = dict(point.hits)
        self._ran = executions_run(self.journal.events)
        self._trial = point.trial
        self._feedbacks = point.feedbacks
        if point.exploration is not None:
            self._exploration = int(point.exploration)
        if point.speed is not None:
            self._speed = float(point.speed)
        done = replay(learner, self.journal.events, point.replay_from, where)
        if done.exploration is not None:
            self._exploration = done.exploration
        if done.speed is not None:
            self._speed, self._speed_note = done.speed, done.speed_note
        self._resumed = True
        if not point.finished and point.feedbacks >= self.cfg.n_trials:
            # killed between the last feedback and its session_finished: the session is done
            self.journal.append("session_finished", self._trial, reason="all trials done",
                                completed_trials=point.feedbacks)
            point.finished = True
        if point.finished:
            self._phase = Phase.FINISHED
            return learner, point.feedbacks_in_state
        if done.pair is not None:
            self._pair = learner.retime(done.pair)
            self._speed_effective = min(float(getattr(tr, "speed", self._speed)) for tr in self._pair.trajectories)
        self._phase = Phase.PAUSED
        self._resume_phase = Phase.EXECUTING_1 if self._pair is not None else Phase.PROPOSING
        self._last_message = (f"resumed from journal at trial {self._trial} "
                              f"(last event: {self.journal.events[-1]['type']}); press start to continue")
        return learner, point.feedbacks_in_state

    # ------------------------------------------------------------------ state
    @property
    def clock(self) -> Clock:
        """The session's clock (stamps and waits)."""
        return self._clock

    def state(self) -> SessionState:
        """Snapshot of the session now."""
        with self._lock:
            return SessionState(
                participant=self.cfg.participant, group=self.cfg.group, trial=self._trial,
                n_trials=self.cfg.n_trials, phase=self._phase, playing=self._playing,
                controls=self._controls(), exploration=self._exploration, speed=self._speed,
                last_error=self._last_error, last_message=self._last_message,
                speed_note=self._speed_note, journal_path=str(self.journal.path), lang=self.cfg.lang,
                speed_min=self.cfg.speed_min, speed_max=self.cfg.speed_max,
                n_fallbacks=self.learner.n_fallbacks(),
                pair_id=self._pair.pair_id if self._pair is not None else -1,
                outcomes=tuple(self._outcomes), hits=sum(1 for v in self._hits.values() if v),
                simulated=self.judge is not None, resumed=self._resumed, waiting_for_arm=self._arm_waiting,
                speed_effective=self._speed_effective if self._pair is not None else 0.0,
                marks=tuple(tuple(self._hits.get((k, m)) for m in (1, 2)) for k in range(1, self._trial + 1)),
                shown=tuple((self._trial, m) in self._ran for m in (1, 2)), marks_missing=self._marks_missing())

    def _marks_missing(self) -> Tuple[int, ...]:
        """Movements of the current trial the submit waits for (caller may hold the lock)."""
        if not self.cfg.submit_waits_for_marks or self._trial < 1:
            return ()
        return tuple(m for m in (1, 2) if (self._trial, m) not in self._hits)

    def _controls(self) -> Controls:
        return allowed_controls(self.cfg.group, self._phase, n_fallbacks=self.learner.n_fallbacks(),
                                waiting_for_arm=self._arm_waiting)

    def subscribe(self, callback: Callable[[SessionState], None]) -> Callable[[], None]:
        """``callback(state)`` on every change and once now; returns the unsubscribe function."""
        unsub = self._subs.add(callback)
        callback(self.state())
        return unsub

    def subscribe_outcomes(self, callback: Callable[[int, int, bool, Outcome], None]) -> Callable[[], None]:
        """``callback(trial, movement, replay, outcome)`` for every judged execution."""
        return self._outcome_subs.add(lambda args: callback(*args))

    def _publish(self) -> None:
        with self._emit_lock:           # subscribers see states in the order they happened
            self._subs.emit(self.state())

    # ------------------------------------------------------------------ command helpers
    # _refuse/_accept only record; @_command publishes once the lock is released (publishing under
    # the lock could deadlock against a worker that holds the emit lock and wants the state).
    def _refuse(self, message: str) -> Reply:
        with self._lock:
            self._last_error = message
        log.warning(f"refused: {message}")
        return Reply.refuse(message)

    def _accept(self, message: str) -> Reply:
        with self._lock:
            self._last_error = ""
            self._last_message = message
        return Reply.accept(message)

    def _check(self, control: str) -> Optional[str]:
        """Reason why ``control`` is not allowed now, or None (caller holds the lock)."""
        if getattr(self._controls(), control):
            return None
        if self.cfg.group == Group.PREFERENCE_ONLY and control in META_ONLY:
            return f"{control} is not available to group 1 (preference only)"
        if control == "load_fallback" and self._phase == Phase.AWAITING_FEEDBACK:
            return "no fallback movement has been saved yet"
        if control == "start_session" and self._arm_waiting:
            return (f"the arm has not reported back yet ({self.arm.ready()[1] or 'no reason given'}); the session "
                    f"can resume once it has, or after {self.cfg.arm_recovery_timeout:.0f} s")
        return f"{control} is not possible in phase {self._phase.value}"

    def _event(self, type_: str, **fields: Any) -> dict:
        return self.journal.append(type_, self._trial, **tagged(fields))

    def _journal_refused(self, exc: JournalWriteError) -> Reply:
        msg = text("journal_refused", reason=str(exc))
        log.error(msg)
        with self._lock:
            self._last_error = msg
        return Reply.refuse(msg)

    def _snapshot(self, force: bool = False) -> None:
        """Queue a learner snapshot (caller holds the lock, right after the learner's last event).

        ``force``: now (session end, a new start by demonstration or fallback), else when due."""
        if force or snapshot_due(self._feedbacks, self._snap_in_last, self.cfg.snapshot_every,
                                 self.cfg.snapshot_growth):
            self._snap_in_last = self._feedbacks
            with self._snap_cond:
                self._snap_pending += 1
            self._jobs.put(("snapshot", SnapshotJob(self.learner, self.journal.next_seq - 1, self._feedbacks,
                                                    self._trial, self._exploration, self._speed)))

    def _write_snapshot(self, job: SnapshotJob) -> None:
        # Worker. The state is serialised without the session lock (the job's learner is committed and
        # never changes again) and appended under it, after every event of the command that queued it.
        try:
            state, ok = job.learner.snapshot_json(), False
            with self._lock:
                try:
                    job.write(self.journal, state)
                    ok = True
                except JournalWriteError as exc:   # only a shortcut for resume is lost: the events are on disk
                    log.warning(f"learner snapshot after event {job.after_seq} not journaled ({exc}); "
                                "one follows at the next feedback")
                if ok:
                    self._snap_written = max(self._snap_written, job.feedbacks)
                elif self._snap_in_last == job.feedbacks:
                    self._snap_in_last = self._snap_written
        finally:
            with self._snap_cond:
                self._snap_pending -= 1
                self._snap_cond.notify_all()

    def wait_journal_idle(self, timeout: float = 30.0) -> bool:
        """Block until queued learner snapshots are journaled (tests, benchmarks); False on timeout."""
        deadline = time.monotonic() + timeout
        with self._snap_cond:
            while self._snap_pending:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._snap_cond.wait(left)
        return True

    # ------------------------------------------------------------------ commands
    @_command
    def start_session(self) -> Reply:
        """Start (idle) or resume (paused)."""
        with self._lock:
            why = self._check("start_session")
            if why:
                return self._refuse(why)
            try:
                if self._phase == Phase.IDLE:
                    # Each step once: a start refused half-way (disk full) goes on where it stopped.
                    if not self.journal.events:
                        self._event("session_started", participant=self.cfg.participant,
                                    group=int(self.cfg.group), lang=self.cfg.lang, trials=self.cfg.n_trials,
                                    config=dict(self.cfg.extra or {}, seed=self.cfg.effective_seed))
                    if self.journal.last("learner_state") is None:
                        # synchronous: the first snapshot is small, and resume needs one
                        self._event("learner_state", state=self.learner.to_json(), exploration=self._exploration,
                                    speed=self._speed, after_seq=self.journal.next_seq - 1)
                    nxt, msg = Phase.PROPOSING, "session started"
                else:
                    self._event("session_resumed")
                    nxt, msg = self._resume_phase or Phase.AWAITING_FEEDBACK, "session resumed"
            except JournalWriteError as exc:
                return self._journal_refused(exc)
            self._gen += 1
            if nxt == Phase.PROPOSING:
                self._set_phase(Phase.PROPOSING)
                self._jobs.put(("trial", self._gen))
            elif nxt in (Phase.EXECUTING_1, Phase.EXECUTING_2):
                self._set_phase(nxt)
                self._jobs.put(("show", self._gen, (1, 2), False))
            else:
                self._set_phase(nxt)
        return self._accept(msg)

    @_command
    def pause_session(self, reason: str = "") -> Reply:
        """Pause; a running movement is cancelled and shown again on resume. ``reason``: journaled and
        replied instead of "session paused" (the GUI watch says why it paused)."""
        with self._lock:
            why = self._check("pause_session")
            if why:
                return self._refuse(why)
            return self._halt("session_paused", str(reason) or "session paused", estop=False)

    @_command
    def emergency_stop(self) -> Reply:
        """Stop the arm now whatever the phase; pause an active session. Always accepted."""
        with self._lock:
            try:
                self.arm.stop()
            except Exception as exc:   # the stop must be reported, never swallowed
                log.error(f"arm stop failed: {exc}")
            self._gen += 1
            self._playing = 0
            unrecorded = ""
            try:
                self._event("control", name="emergency_stop", value=True)
            except JournalWriteError as exc:   # the stop stands; the experimenter is told it is not journaled
                log.error(str(exc))
                unrecorded = f" (not journaled: {exc})"
            if self._phase in (Phase.IDLE, Phase.PAUSED, Phase.FINISHED):
                return self._accept("arm stopped" + unrecorded)
            return self._halt("session_paused", "emergency stop: arm stopped, session paused", estop=True)

    def _halt(self, event: str, message: str, estop: bool) -> Reply:
        # caller holds the lock. A pause is journaled before it acts (refused, nothing done, when the
        # journal cannot be written); an emergency stop has stopped the arm already and pauses anyway.
        was = self._phase
        if not estop:
            self._event(event, reason=message, phase=was.value)
        if was in (Phase.EXECUTING_1, Phase.EXECUTING_2):
            self._resume_phase = Phase.EXECUTING_1
        elif was == Phase.DEMONSTRATING:
            self._resume_phase = Phase.AWAITING_FEEDBACK
            if not estop:
                try:
                    self.arm.stop_demonstration()   # recording discarded: a pause is no demonstration
                except ArmError as exc:
                    log.warning(str(exc))
        elif was in (Phase.PROPOSING, Phase.UPDATING):
            self._resume_phase = Phase.PROPOSING    # the queued proposal is dropped; draw on resume
        else:
            self._resume_phase = was
        if was in (Phase.EXECUTING_1, Phase.EXECUTING_2):
            self.arm.cancel()
        self._gen += 1
        self._playing = 0
        if estop:
            try:
                self._event(event, reason=message, phase=was.value)
            except JournalWriteError as exc:
                log.error(str(exc))
                message += f" (not journaled: {exc})"
        self._set_phase(Phase.PAUSED)
        return self._accept(message)

    @_command
    def stop_session(self) -> Reply:
        """End early; the journal is kept and says so."""
        with self._lock:
            why = self._check("stop_session")
            if why:
                return self._refuse(why)
            if self._phase != Phase.IDLE:      # journaled first: refused, nothing done, if it cannot be
                self._event("session_finished", reason="stopped by the experimenter",
                            completed_trials=self._completed())
                self._snapshot(force=True)
            if self._phase in (Phase.EXECUTING_1, Phase.EXECUTING_2):
                self.arm.cancel()
            if self._phase == Phase.DEMONSTRATING:
                try:
                    self.arm.stop_demonstration()
                except ArmError as exc:
                    log.warning(str(exc))
            self._gen += 1
            self._playing = 0
            self._speed_note = ""
            self._set_phase(Phase.FINISHED)
        return self._accept("session stopped")

    @_command
    def submit_feedback(self, preference: Any, guidance: Any = (False, False), correction: Any = (False, False),
                        save_fallback: Any = (False, False), pair_id: Any = -1) -> Reply:
        """Feedback on the current pair (``pair_id`` >= 0: refused unless that pair is the one shown);
        starts the next trial (or finishes the session)."""
        try:
            pref, g, c, s = check_feedback(preference, guidance, correction, save_fallback)
        except ArgumentError as exc:
            return self._refuse(str(exc))
        with self._lock:
            why = self._check("feedback")
            for name, flags in (("guidance", g), ("correction", c), ("save_fallback", s)):
                if why is None and any(flags):
                    why = self._check(name)
            if why:
                return self._refuse(why)
            stale = self._stale("submit_feedback", pair_id)
            if stale:
                return self._refuse(stale)
            missing = self._marks_missing()
            if missing:
                return self._refuse(text("marks_pending", trial=self._trial,
                                         movements=" and ".join(str(m) for m in missing)))
            assert self._pair is not None
            learner = self.learner.fork()       # committed once the feedback is on disk
            try:
                learner.feedback(self._pair.pair_id, pref, g, c, s)
            except ValueError as exc:           # learner refused: it changed nothing
                return self._refuse(f"feedback refused: {exc}")
            self._event("feedback", pair_id=self._pair.pair_id, preference=pref, guidance=list(g),
                        correction=list(c), save_fallback=list(s))
            self.learner = learner
            self._feedbacks += 1
            self._snapshot(force=self._trial >= self.cfg.n_trials)
            self._gen += 1
            if self._trial >= self.cfg.n_trials:
                self._finish()
                return self._accept("feedback accepted; session finished")
            self._set_phase(Phase.PROPOSING)
            self._jobs.put(("trial", self._gen))
        return self._accept("feedback accepted")

    def _finish(self) -> None:
        self._pair = None
        self._speed_note = ""          # nothing left to show: no note on the end screen
        self._set_phase(Phase.FINISHED)
        try:
            self._event("session_finished", reason="all trials done", completed_trials=self._completed())
        except JournalWriteError as exc:   # the feedback before it is on disk: that reply stays true
            log.error(f"the end of the session is not journaled: {exc}")
            self._last_error = f"the end of the session is not journaled: {exc}"

    def _completed(self) -> int:
        return self._feedbacks

    def _stale(self, command: str, pair_id: Any) -> str:
        """Why a command about pair ``pair_id`` does not fit the pair shown ('' when it does or -1)."""
        if isinstance(pair_id, (int, np.integer)) and not isinstance(pair_id, bool) and pair_id >= 0 \
                and (self._pair is None or int(pair_id) != self._pair.pair_id):
            return text("stale_pair", command=command, asked=int(pair_id), trial=self._trial,
                        current=self._pair.pair_id if self._pair is not None else -1)
        return ""

    @_command
    def replay(self, movement: Any, pair_id: Any = -1) -> Reply:
        """Show movement 1 or 2 of the current pair again (returns once queued); ``pair_id`` as in
        :meth:`submit_feedback`."""
        try:
            m = check_movement(movement)
        except ArgumentError as exc:
            return self._refuse(str(exc))
        with self._lock:
            why = self._check("replay") or self._stale("replay", pair_id)
            if why:
                return self._refuse(why)
            self._event("control", name="replay", value=m)
            self._gen += 1
            self._set_phase(Phase.EXECUTING_1 if m == 1 else Phase.EXECUTING_2)
            self._jobs.put(("show", self._gen, (m,), True))
        return self._accept(f"replaying movement {m}")

    @_command
    def set_exploration(self, level: Any) -> Reply:
        try:
            lv = check_exploration(level)
        except ArgumentError as exc:
            return self._refuse(str(exc))
        with self._lock:
            why = self._check("exploration")
            if why:
                return self._refuse(why)
            learner = self.learner.fork()
            try:
                learner.set_exploration(lv)
            except ValueError as exc:
                return self._refuse(f"exploration refused: {exc}")
            self._event("control", name="exploration", value=lv)
            self.learner, self._exploration = learner, lv
        return self._accept(f"exploration level {lv}")

    @_command
    def set_speed(self, factor: Any) -> Reply:
        try:
            v = check_speed(factor, self.cfg.speed_min, self.cfg.speed_max)
        except ArgumentError as exc:
            return self._refuse(str(exc))
        with self._lock:
            why = self._check("speed")
            if why:
                return self._refuse(why)
            learner = self.learner.fork()
            try:
                applied, note = learner.set_speed(v)
            except ValueError as exc:
                return self._refuse(f"speed refused: {exc}")
            self._event("control", name="speed", value=v, applied=applied, note=note)
            self.learner = learner
            self._speed, self._speed_note = v, note   # the slider's value; the note tells the clamp
            self._speed_effective = float(applied)
            if self._pair is not None:
                self._pair = self.learner.retime(self._pair)
        return self._accept(text("speed_set", speed=f"{v:g}") if abs(applied - v) < 5e-3 or not note
                            else text("speed_set_slowed", speed=f"{v:g}", effective=f"{applied:.2f}"))

    @_command
    def start_demonstration(self) -> Reply:
        with self._lock:
            why = self._check("start_demonstration")
            if why:
                return self._refuse(why)
            try:
                self.arm.start_demonstration()
            except ArmError as exc:
                return self._refuse(f"demonstration refused by the arm: {exc}")
            try:
                self._event("control", name="demonstration_start", value=True)
            except JournalWriteError as exc:
                self.arm.stop_demonstration()
                return self._journal_refused(exc)
            self._gen += 1
            self._set_phase(Phase.DEMONSTRATING)
        return self._accept("demonstration started: move the arm, then press stop")

    @_command
    def stop_demonstration(self) -> Reply:
        """End the demonstration; its fit becomes the new mean and a new pair of this trial is shown."""
        with self._lock:
            why = self._check("stop_demonstration")
            if why:
                return self._refuse(why)
            try:
                t, q = self.arm.stop_demonstration()
            except ArmError as exc:
                self._set_phase(Phase.AWAITING_FEEDBACK)
                self._event("control", name="demonstration_stop", value=False, error=str(exc))
                msg = f"demonstration lost: {exc}"
                self._last_error, self._last_message = msg, msg
                return Reply.accept(msg)
            # The arm has stopped floating whatever the journal does; a recording that cannot be
            # journaled is not used (the pair stays) and the refusal says so.
            self._set_phase(Phase.AWAITING_FEEDBACK)
            self._event("control", name="demonstration_stop", value=True)
            t = np.asarray(t, float)
            q = np.asarray(q, float)
            learner = self.learner.fork()
            try:
                learner.demonstrate(t, q)
            except ValueError as exc:
                # The arm did stop (journaled); only the learner declined the recording: the command
                # succeeded, the participant is told why nothing was learned, the pair stays.
                self._set_phase(Phase.AWAITING_FEEDBACK)
                msg = f"demonstration stopped but not used: {exc}"
                self._event("demonstration", n_samples=int(len(t)), used=False, reason=str(exc),
                            duration=float(t[-1] - t[0]) if len(t) else 0.0)
                self._last_error, self._last_message = msg, msg
                return Reply.accept(msg)
            duration = float(t[-1] - t[0]) if len(t) else 0.0
            self._event("demonstration", n_samples=int(len(t)), duration=duration, used=True,
                        t_rec=t.tolist(), q_rec=q.tolist())
            self.learner = learner
            self._snapshot(force=True)
            self._gen += 1
            self._set_phase(Phase.PROPOSING)
            self._jobs.put(("trial", self._gen))
        return self._accept(f"demonstration of {duration:.1f} s taken; new movements follow")

    @_command
    def load_fallback(self) -> Reply:
        with self._lock:
            why = self._check("load_fallback")
            if why:
                return self._refuse(why)
            learner = self.learner.fork()
            try:
                learner.load_fallback()
            except ValueError as exc:
                return self._refuse(f"fallback refused: {exc}")
            self._event("control", name="load_fallback", value=True)
            self.learner = learner
            self._snapshot(force=True)
            self._gen += 1
            self._set_phase(Phase.PROPOSING)
            self._jobs.put(("trial", self._gen))
        return self._accept("fallback loaded; new movements follow")

    @_command
    def mark_hit(self, movement: Any, hit: Any, trial: Any = 0) -> Reply:
        """Experimenter's mark of movement 1|2 of ``trial`` (0 = the current one; overrides the
        simulation's). Only a movement shown to the end can be marked; a mark of an earlier trial is
        journaled as a ``hit_correction`` (the original stays) and counts from then on."""
        try:
            m = check_movement(movement)
            if not isinstance(hit, bool) and type(hit).__name__ != "bool_":
                raise ArgumentError(text("mark_bad_hit", value=repr(hit)))
            if isinstance(trial, bool) or not isinstance(trial, (int, np.integer)) or trial < 0 \
                    or trial > self.cfg.n_trials:
                raise ArgumentError(text("mark_bad_trial", n=self.cfg.n_trials, value=repr(trial)))
        except ArgumentError as exc:
            return self._refuse(str(exc))
        verdict = "hit" if hit else "miss"
        with self._lock:
            why = self._check("mark_hit")
            if why:
                return self._refuse(why)
            k = int(trial) or self._trial
            if k > self._trial or k < 1:
                return self._refuse(text("mark_no_trial", trial=k, current=self._trial))
            if (k, m) not in self._ran:
                running = k == self._trial and self._playing == m
                return self._refuse(text("mark_running" if running else "mark_not_run", trial=k, movement=m))
            try:
                if k == self._trial:
                    prev = self._outcomes[m - 1]
                    dist = prev.distance if prev is not None else None
                    self._event("hit_mark", movement=m, hit=bool(hit), source="experimenter", distance=dist,
                                execution=self._ran[(k, m)])
                    self._outcomes[m - 1] = Outcome(bool(hit), dist, prev.rest if prev else None, "experimenter")
                    msg = text("marked", trial=k, movement=m, verdict=verdict)
                else:
                    before = self._hits.get((k, m))
                    self._event("hit_correction", of_trial=k, movement=m, hit=bool(hit), previous=before,
                                source="experimenter", execution=self._ran[(k, m)])
                    msg = text("corrected", trial=k, movement=m, verdict=verdict,
                               previous="unmarked" if before is None else ("hit" if before else "miss"))
            except JournalWriteError:
                raise  # refused like every other command (see _command)
            except JournalError as exc:
                return self._refuse(str(exc))
            self._hits[(k, m)] = bool(hit)
        return self._accept(msg)

    @_command
    def record_control(self, name: Any, value: Any) -> Reply:
        """Journal a GUI click (heart toggled, box ticked) as it happens."""
        if name not in RECORDABLE_CONTROLS:
            return self._refuse(f"unknown control {name!r}; expected one of {list(RECORDABLE_CONTROLS)}")
        with self._lock:
            if self._phase in (Phase.IDLE, Phase.FINISHED):
                return self._refuse(f"no click is recorded in phase {self._phase.value}")
            if self.cfg.group == Group.PREFERENCE_ONLY and name in META_ONLY:
                return self._refuse(f"{name} is not available to group 1 (preference only)")
            self._event("control", name=name, value=value, clicked=True)
        return Reply.accept("recorded")

    # ------------------------------------------------------------------ worker
    def _set_phase(self, phase: Phase) -> None:
        self._phase = phase

    def _work(self) -> None:
        while True:
            job = self._jobs.get()
            if job is None:
                return
            try:
                if job[0] == "snapshot":
                    self._write_snapshot(job[1])
                elif job[0] == "trial":
                    self._run_trial(job[1])
                elif job[0] == "show":
                    self._show(job[1], job[2], job[3])
                elif job[0] == "await_arm":
                    self._await_arm(job[1])
            except Exception as exc:  # a worker failure pauses the session and says why
                # JournalWriteError: the worker journals before it changes anything, so the pause
                # (not journaled: it cannot be) leaves the session where its journal ends.
                journal = isinstance(exc, JournalWriteError)
                log.error(f"session worker: {type(exc).__name__}: {exc}")
                with self._lock:
                    self._playing = 0
                    self._arm_waiting = False
                    self._last_error = (f"paused, not recorded: {exc}. Free space for the journal, then "
                                        "press start" if journal else f"internal error: {exc}")
                    # failed while drawing the next pair: draw again (the old pair may be answered)
                    self._resume_phase = (Phase.PROPOSING if self._pair is None or self._phase == Phase.PROPOSING
                                          else Phase.EXECUTING_1)
                    self._gen += 1
                    self._set_phase(Phase.PAUSED)
                self._publish()

    def _run_trial(self, gen: int) -> None:
        with self._lock:
            if gen != self._gen:
                return
            learner = self.learner.fork()
            try:
                pair = learner.propose()
            except ValueError as exc:
                self._pair = None
                self._last_error = f"no safe movement pair could be drawn: {exc}"
                self._resume_phase = Phase.PROPOSING
                self._set_phase(Phase.PAUSED)
                self._event("session_paused", reason=self._last_error, phase=Phase.PROPOSING.value)
                gen = -1
            else:
                trial = self._trial + 1 if self._trial == 0 or self._completed_in_trial() else self._trial
                self.journal.append("pair_proposed", trial, pair_id=pair.pair_id, weights=pair.weights.tolist())
                self.learner, self._pair, self._trial = learner, pair, trial
                for m in (1, 2):         # a pair replaced within its trial: its marks were about the old one
                    self._ran.pop((self._trial, m), None)
                    self._hits.pop((self._trial, m), None)
                self._outcomes = [None, None]
                self._speed_note = "; ".join(f"movement {k + 1}: {tr.note}" for k, tr in
                                             enumerate(pair.trajectories) if getattr(tr, "note", ""))
                self._speed_effective = min(float(getattr(tr, "speed", self._speed)) for tr in pair.trajectories)
                self._set_phase(Phase.EXECUTING_1)
        self._publish()
        if gen >= 0:
            self._show(gen, (1, 2), False)

    def _await_arm(self, gen: int) -> None:
        """Wait (session clock) until the arm reports back, then offer resume; after
        ``arm_recovery_timeout`` offer it anyway, saying the arm did not come back."""
        def settled() -> bool:
            return gen != self._gen or self.arm.ready()[0]

        back = self._clock.run_until(settled, self.cfg.arm_recovery_timeout, step=0.05)
        with self._lock:
            if not self._arm_waiting:
                return
            self._arm_waiting = False
            ok, why = self.arm.ready()
            if back and ok:
                self._last_message = "the arm is back; press start to show the movement again"
            else:
                self._last_message = (f"the arm did not report back within {self.cfg.arm_recovery_timeout:.0f} s"
                                      f" ({why or 'no reason given'}); check it, then press start to try again")
            self._event("arm_status", ready=bool(ok), reason=why)
        self._publish()

    def _completed_in_trial(self) -> bool:
        # True once the current trial got its feedback (then the next pair opens a new trial).
        for e in reversed(self.journal.events):
            if e["type"] == "learner_state":
                continue                   # written late, off the reply path, with its own trial
            if e["trial"] != self._trial:
                return False
            if e["type"] == "feedback":
                return True
        return False

    def _show(self, gen: int, movements: Tuple[int, ...], replay: bool) -> None:
        for m in movements:
            with self._lock:
                if gen != self._gen or self._pair is None:
                    return
                traj = self._pair.trajectories[m - 1]
                self._playing = m
                self._set_phase(Phase.EXECUTING_1 if m == 1 else Phase.EXECUTING_2)
                speed = self._speed
            self._publish()
            try:
                self.arm.prepare(traj)
                prepared = True
            except ArmError as exc:
                prepared, err = False, str(exc)
            t0 = self._clock()
            if prepared and gen == self._gen:
                try:
                    res = self.arm.execute(traj)
                except ArmError as exc:
                    res = Followed(False, np.zeros(0), np.zeros((0, 6)), error=str(exc))
            else:
                res = Followed(False, np.zeros(0), np.zeros((0, 6)),
                               error=err if not prepared else "cancelled", cancelled=prepared)
            t1 = self._clock()
            outcome = None
            if res.ok and self.judge is not None:
                # a simulation judges where the arm truly was (Followed.q_true), where it can tell
                q_seen = res.q_true if res.q_true is not None and len(res.q_true) == len(res.q) else res.q
                outcome = self.judge(res.t, q_seen)
            with self._lock:
                stale = gen != self._gen
                # speed: the factor asked for; applied_speed: the one the movement ran at (lower where the
                # joints' limits slowed it)
                fields = dict(movement=m, replay=replay, t_start=t0, t_end=t1, speed=speed,
                              applied_speed=float(getattr(traj, "speed", speed)), ok=res.ok)
                if not res.ok:
                    fields["error"] = res.error
                if res.held_back > 0.0:
                    fields["held_back"] = float(res.held_back)
                if outcome is not None:
                    fields["outcome"] = {"hit": outcome.hit, "distance": outcome.distance,
                                         "rest": list(outcome.rest) if outcome.rest is not None else None,
                                         "contact": outcome.contact}
                ev = self._event("execution", **fields)
                if res.ok and not replay and not stale:
                    self._ran[(self._trial, m)] = int(ev.get("seq", -1))
                if outcome is not None and not stale:
                    if not replay:
                        self._event("hit_mark", movement=m, hit=outcome.hit, source="sim",
                                    distance=outcome.distance)
                        self._hits[(self._trial, m)] = outcome.hit
                    self._outcomes[m - 1] = outcome
                if stale:
                    return                 # paused or stopped meanwhile; that command set the phase
                self._playing = 0
                if not res.ok:
                    self._last_error = f"movement {m} not completed: {res.error}"
                    self._resume_phase = Phase.EXECUTING_1
                    self._gen += 1
                    self._event("session_paused", reason=self._last_error, phase=self._phase.value)
                    self._set_phase(Phase.PAUSED)
                    if not res.cancelled and not self.arm.ready()[0]:
                        # resume only once the arm is back (a lost link reconnects, a fault is cleared)
                        self._arm_waiting = True
                        self._jobs.put(("await_arm", self._gen))
                trial = self._trial
            if outcome is not None:
                self._outcome_subs.emit((trial, m, replay, outcome))
            self._publish()
            if not res.ok:
                return
        with self._lock:
            if gen == self._gen:
                self._set_phase(Phase.AWAITING_FEEDBACK)
        self._publish()

    # ------------------------------------------------------------------ lifecycle
    def wait_for(self, predicate: Callable[[SessionState], bool], timeout: float) -> SessionState:
        """Block until ``predicate(state)`` holds (tests, the demo); raise TimeoutError otherwise."""
        cond = threading.Condition()
        unsub = self._subs.add(lambda st: _notify(cond))
        try:
            deadline = time.monotonic() + timeout
            with cond:
                while True:
                    st = self.state()
                    if predicate(st):
                        return st
                    left = deadline - time.monotonic()
                    if left <= 0:
                        raise TimeoutError(f"session did not reach the expected state; now {st.phase.value} "
                                           f"trial {st.trial}: {st.last_error or st.last_message}")
                    cond.wait(min(left, 0.5))
        finally:
            unsub()

    def close(self) -> None:
        """Stop the worker (cancelling a running movement) and close the journal."""
        with self._lock:
            self._gen += 1
            if self._phase in (Phase.EXECUTING_1, Phase.EXECUTING_2):
                self.arm.cancel()
        self._jobs.put(None)
        self._worker.join(timeout=30.0)      # queued snapshots are written first
        self.journal.close()


def _notify(cond: threading.Condition) -> None:
    with cond:
        cond.notify_all()

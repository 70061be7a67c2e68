"""One simulated participant's session on the real Session: the kinematic arm on a simulated clock,
the minigolf judge, the real learner, driven through the teach interface by the one participant loop
(study/sim_participant.py), writing the Session's own journal. ``simulate_study`` runs one of these
per participant, in worker processes (study/simulate.py).

The Session orders the learner's calls as the lab does: speed and exploration are set while the pair
awaits feedback, and a demonstration or a fallback load replaces the pair shown. docs/learner.md, "The
simulated study on the real Session", says what this changed against the study's earlier own loop.
"""
from __future__ import annotations

import json
import os
import tempfile
import time
from functools import lru_cache
from pathlib import Path
from typing import Any, Optional, Tuple

import numpy as np

from jaco_teach.task.learner_factory import default_parts, make_learner, make_parts, restore_learner
from jaco_teach.task.participants import SimulatedParticipant, participant_params

from ..clock import SimClock
from ..stats import first_hit
from .interface import Group
from .journal import Journal, JournalError, journal_path
from .judge import MinigolfJudge
from .local_client import LocalTeachClient
from .ports import Followed, KinematicArm, LearnerFactory, RealLearner
from .session import Session, SessionConfig
from .sim_participant import play_session


@lru_cache(maxsize=None)
def parts_for(learner_config: Optional[str] = None, world_spec: Optional[str] = None):
    """The learner's parts from ``learner_config`` (a learner YAML path; None = config/learner.yaml) in
    the world ``world_spec`` ("development:3", task/worlds.py; None = config/task.yaml), built once per
    process."""
    if learner_config is None and world_spec is None:
        return default_parts()
    from jaco_teach.robot.model import ArmModel
    from jaco_teach.learning.settings import load_learner_config
    from jaco_teach.task.settings import load_task_config
    lcfg = load_learner_config(learner_config)
    if world_spec is not None:
        from jaco_teach.task.worlds import parse_world, world, world_parts
        return world_parts(world(*parse_world(world_spec)), lcfg, ArmModel.default())
    return make_parts(lcfg, load_task_config(), ArmModel.default())


def check_simulated(path: Path) -> None:
    """Raise JournalError unless the journal at ``path`` was written by simulate_study (its first event
    is a ``session_started`` whose ``config`` says ``simulated: true``)."""
    try:
        with open(path, "rb") as fh:
            first = json.loads(fh.readline().decode("utf-8"))
    except (OSError, ValueError) as exc:
        raise JournalError(f"{path}: not a simulated journal ({exc}); it is not deleted: move it away or "
                           f"use another --journal-dir") from None
    if not (isinstance(first, dict) and first.get("type") == "session_started"
            and isinstance(first.get("config"), dict) and first["config"].get("simulated") is True):
        raise JournalError(f"{path}: a journal that simulate_study did not write; it is not deleted: move "
                           f"it away or use another --journal-dir")


class SimClockArm(KinematicArm):
    """The kinematic arm whose movements take their duration on ``clock`` (a SimClock without a
    stepper: the calling thread advances it), so the journal's stamps are simulated seconds."""

    def __init__(self, clock: SimClock) -> None:
        super().__init__(time_scale=0.0)
        self.clock = clock

    def execute(self, trajectory: Any) -> Followed:
        res = super().execute(trajectory)
        if res.ok:
            self.clock.advance(float(res.t[-1] - res.t[0]))
        return res

    def stop_demonstration(self) -> Tuple[np.ndarray, np.ndarray]:
        t, q = super().stop_demonstration()
        self.clock.advance(float(t[-1] - t[0]) if len(t) else 0.0)   # the participant held the arm so long
        return t, q


class SimHand:
    """The simulated participant's hand at a :class:`SimClockArm` (study.sim_participant.Hand): the
    applied speeds are those of the arm's last two movements; a demonstration is the participant's
    rendering (``person.demonstration``) of the best-perceived movement so far, and it takes its
    duration on the arm's clock."""

    def __init__(self, arm: "SimClockArm", person: Any, learners: Optional[PartsLearners] = None) -> None:
        self.arm, self.person, self.learners = arm, person, learners
        self.best: Optional[Any] = None
        self.best_score = np.inf
        self.redraws: list = []      # per answered trial: the redraws of the pair answered

    def applied(self) -> Tuple[float, float]:
        a, b = self.arm.executed[-2:]
        return float(a.speed), float(b.speed)

    def seen(self, perceived) -> None:
        if self.learners is not None:
            self.redraws.append(self.learners.redraws[-1] if self.learners.redraws else None)
        for traj, s in zip(self.arm.executed[-2:], perceived):
            if s.score < self.best_score:
                self.best_score, self.best = s.score, traj

    def put_recording(self) -> bool:
        if self.best is None:
            return False
        self.arm.demo_recording = self.person.demonstration(self.best.t, self.best.q)
        return True


class _WatchedLearner(RealLearner):
    """RealLearner that notes each proposed pair's redraws (ProposedPair.redraws) for the record; the
    note list is shared by its forks."""

    def __init__(self, learner: Any, redraws: list) -> None:
        super().__init__(learner)
        self.redraws = redraws

    def propose(self):
        p = self.learner.propose_pair()
        self.redraws.append(list(p.redraws))
        from .ports import Pair
        return Pair(int(p.pair_id), np.asarray(p.weights, dtype=float), list(p.trajectories))

    def fork(self) -> "_WatchedLearner":
        return _WatchedLearner(self.learner.copy(), self.redraws)


class PartsLearners(LearnerFactory):
    """The real learner from already built parts (task.learner_factory.Parts), as the simulated
    study builds them once per process. ``redraws``: each proposed pair's redraws, in order."""

    def __init__(self, parts: Any) -> None:
        self.parts = parts
        self.redraws: list = []

    def new(self, seed: int) -> RealLearner:
        return _WatchedLearner(make_learner(seed, self.parts), self.redraws)

    def from_json(self, state: str) -> RealLearner:
        return _WatchedLearner(restore_learner(state, self.parts), self.redraws)


def run_participant(group: int, index: int, seed: int, n_trials: int = 40,
                    journal_dir: Optional[os.PathLike] = None, t0: Optional[float] = None,
                    all_states: bool = False, learner_config: Optional[str] = None,
                    world: Optional[str] = None, timeout: float = 120.0) -> dict:
    """Participant ``g<group>_<index>``'s whole session on a real Session; returns a JSON-able record.
    Seeds: the learner gets ``seed``, the simulated participant ``seed + 1``. ``learner_config``: a
    learner YAML (None = config/learner.yaml); ``world``: a world of config/worlds.yaml ("held_out:7")
    instead of config/task.yaml.

    ``journal_dir``: the Session's journal goes there as ``<participant>.jsonl`` (an earlier simulated
    one is replaced, a real one never: JournalError); None: a temporary folder, removed after. ``t0``:
    the simulated clock's start, unix s (default now). ``all_states``: a learner snapshot after every
    feedback (else the Session's own schedule). ``timeout``: wall s any one wait may take.

    The record: ``first_hit_movement`` (never: 2T+1), ``first_hit_trial`` (never: T+1), ``hits``,
    ``trials_with_hit``, ``usage``, ``movements`` (hit, contact, closest m, rest m, applied speed,
    perceived m) and ``trials`` (preference, speed and exploration after the answer, redraws, hit,
    ``uses``); a fallback load or a demonstration counts in the trial it is done in (the one after
    the answer that decided it), as the analysis of the journal counts it."""
    parts = parts_for(learner_config, world)
    person = SimulatedParticipant(group, seed + 1, parts.task, participant_params(parts.task.participants),
                                  (parts.config.speed.min, parts.config.speed.max))
    pid = f"g{group}_{index:02d}"
    tmp = tempfile.TemporaryDirectory(prefix="sim_session_") if journal_dir is None else None
    path = journal_path(Path(tmp.name if tmp is not None else journal_dir), pid)
    if path.exists():
        check_simulated(path)  # never overwrite a real participant's journal
        path.unlink()
    clock = SimClock(start=time.time() if t0 is None else float(t0))
    journal = Journal(path, clock=clock, fsync=False)   # a simulation cut short is simply run again
    cfg = SessionConfig(participant=pid, group=Group(group), n_trials=n_trials, seed=seed,
                        speed_min=parts.config.speed.min, speed_max=parts.config.speed.max,
                        extra={"simulated": True, "seed": seed, "participant_seed": seed + 1, "world": world,
                               "participant": dict(person.p), "propensity": dict(person.propensity)},
                        **({"snapshot_every": 1, "snapshot_growth": 0.0} if all_states else {}))
    arm = SimClockArm(clock)
    learners = PartsLearners(parts)
    hand = SimHand(arm, person, learners)
    session = Session(cfg, learners, arm, journal, judge=MinigolfJudge(parts.task, parts.arm), clock=clock)
    try:
        res = play_session(LocalTeachClient(session), person, parts.task, n_trials, timeout, out=lambda s: None,
                           hand=hand)
        session.wait_journal_idle()
    finally:
        session.close()
        if tmp is not None:
            tmp.cleanup()
    rows = res["rows"]
    movements, trials = [], []
    for i, r in enumerate(rows):
        for m in range(2):
            rest = r["rest"][m] if r["rest"][m] is not None else (float("nan"), float("nan"))
            movements.append({"trial": r["trial"], "movement": m + 1, "hit": r["hits"][m],
                              "contact": r["contact"][m], "closest": r["distance"][m], "rest_x": rest[0],
                              "rest_y": rest[1], "speed": r["applied"][m], "perceived": r["perceived"][m]})
        trials.append({"trial": r["trial"], "preference": r["preference"], "speed": r["speed_after"],
                       "exploration": r["exploration_after"], "redraws": hand.redraws[i],
                       "hit": bool(r["hit"]), "uses": r["uses"]})
    hits_m = [m["hit"] for m in movements]
    hits_t = [t["hit"] for t in trials]
    u = res["usage"]
    usage = {k: u[k] for k in ("guidance", "correction", "save_fallback", "load_fallback", "speed",
                               "exploration", "demonstration", "demonstration_refused", "proposal_failed")}
    return {"group": group, "participant": pid, "seed": seed,
            "first_hit_movement": first_hit(hits_m, 2 * n_trials + 1),
            "first_hit_trial": first_hit(hits_t, n_trials + 1),
            "hits": int(sum(hits_m)), "trials_with_hit": int(sum(hits_t)),
            "usage": usage, "movements": movements, "trials": trials}

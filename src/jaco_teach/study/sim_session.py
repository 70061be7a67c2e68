"""One simulated participant's session on the real Session: the kinematic arm on a simulated clock,
the minigolf judge, the real learner, driven through the teach interface by the one participant loop
(study/sim_participant.py), writing the Session's own journal.

Not yet the simulated study's default path (study/simulate.py keeps its own loop): the Session's
phase rules order the learner's calls differently from that loop (exploration and speed are set
while the pair awaits feedback, before the feedback; a fallback replaces the pair shown), so the
figures differ on the same seeds. See /work/notes/issue-14-session.md.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any, Optional, Tuple

import numpy as np

from ..clock import SimClock
from ..stats import first_hit
from .interface import Group
from .journal import Journal, journal_path
from .judge import MinigolfJudge
from .local_client import LocalTeachClient
from .ports import Followed, KinematicArm, LearnerFactory, RealLearner
from .session import Session, SessionConfig
from .sim_participant import play_session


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


class PartsLearners(LearnerFactory):
    """The real learner from already built parts (task.learner_factory.Parts), as the simulated
    study builds them once per process."""

    def __init__(self, parts: Any) -> None:
        self.parts = parts

    def new(self, seed: int) -> RealLearner:
        from jaco_teach.task.learner_factory import make_learner
        return RealLearner(make_learner(seed, self.parts))

    def from_json(self, state: str) -> RealLearner:
        from jaco_teach.task.learner_factory import restore_learner
        return RealLearner(restore_learner(state, self.parts))


def run_session_participant(group: int, index: int, seed: int, n_trials: int = 40,
                            journal_dir: Optional[os.PathLike] = None, t0: float = 0.0,
                            learner_config: Optional[str] = None, world: Optional[str] = None,
                            timeout: float = 120.0) -> dict:
    """Participant ``g<group>_<index>`` on a real Session; seeds as study/simulate.py's
    ``run_participant`` (learner ``seed``, participant ``seed + 1``). ``journal_dir``: where the
    Session's journal goes (None: a temporary folder, removed after). ``t0``: the simulated clock's
    start, unix s. ``timeout``: wall s any one wait may take.

    Returns the figures in study/simulate.py's record shape: ``first_hit_movement`` (never: 2T+1),
    ``first_hit_trial`` (never: T+1), ``hits``, ``trials_with_hit``, ``trials`` (trial, preference,
    hit), ``usage`` (the loop's counts) and the journal's path (None when removed)."""
    from jaco_teach.study.simulate import parts_for
    from jaco_teach.task.participants import SimulatedParticipant, participant_params
    parts = parts_for(learner_config, world)
    person = SimulatedParticipant(group, seed + 1, parts.task, participant_params(parts.task.participants),
                                  (parts.config.speed.min, parts.config.speed.max))
    pid = f"g{group}_{index:02d}"
    tmp = tempfile.TemporaryDirectory(prefix="sim_session_") if journal_dir is None else None
    jdir = Path(tmp.name if tmp is not None else journal_dir)
    clock = SimClock(start=float(t0))
    journal = Journal(journal_path(jdir, pid), clock=clock, fsync=False)
    cfg = SessionConfig(participant=pid, group=Group(group), n_trials=n_trials, seed=seed,
                        speed_min=parts.config.speed.min, speed_max=parts.config.speed.max,
                        extra={"simulated": True, "seed": seed, "participant_seed": seed + 1, "world": world,
                               "participant": dict(person.p), "propensity": dict(person.propensity)})
    session = Session(cfg, PartsLearners(parts), SimClockArm(clock), journal,
                      judge=MinigolfJudge(parts.task, parts.arm), clock=clock)
    try:
        res = play_session(LocalTeachClient(session), person, parts.task, n_trials, timeout, out=lambda s: None)
        session.wait_journal_idle()
    finally:
        session.close()
        if tmp is not None:
            tmp.cleanup()
    hits_m = [h for r in res["rows"] for h in (_hit(r, 0), _hit(r, 1))]
    hits_t = [bool(r["hit"]) for r in res["rows"]]
    return {"group": group, "participant": pid, "seed": seed,
            "first_hit_movement": first_hit(hits_m, 2 * n_trials + 1),
            "first_hit_trial": first_hit(hits_t, n_trials + 1),
            "hits": int(sum(hits_m)), "trials_with_hit": int(sum(hits_t)), "usage": res["usage"],
            "trials": [{"trial": r["trial"], "preference": r["preference"], "hit": bool(r["hit"])}
                       for r in res["rows"]],
            "journal": None if tmp is not None else str(journal.path)}


def _hit(row: dict, k: int) -> bool:
    return bool(row["hits"][k])

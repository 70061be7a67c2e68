"""The teach node's parts, wired without ROS: parameters -> a dataclass -> one ``compose`` call.

franka_ros's split: the node reads its parameters into :class:`TeachParams` (here through any
``get(name, default)``, rospy.get_param in the node, a dict in tests), calls :func:`compose_teach`, and
only then wires services and topics. The ROS-only parts (the session's arm over the driver node, the
driver node's simulated clock, ``/clock``) are the node's: it passes an arm in as :class:`ArmParts`, and
publishes the simulated clock that :func:`compose_teach` returns.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, List, Optional

from jaco_teach.clock import Clock, SimClock, WallClock
from jaco_teach.config import check_value

from .interface import Group
from .journal import Journal, journal_path
from .ports import Arm
from .session import Session, SessionConfig
from .settings import StudySettings, submit_waits



@dataclass(frozen=True)
class TeachParams:
    """Everything the teach node is told, checked. Units: seconds, degrees where the name says so."""

    participant: str
    group: Group
    lang: str                          # de | en
    n_trials: int
    seed: Optional[int]                # None: derived from the participant id
    journal_dir: str                   # folder of the participant journals
    learner: str                       # real | fake (fake: tests only)
    learner_config: str                # a learner YAML, or "" for config/learner.yaml
    judge: str                         # sim | none
    arm: str                           # sim | driver | kinematic
    kinematic_time_scale: float
    sim_tracking_tolerance_deg: float  # [deg] arm sim: the driver's tracking tolerance
    real_time: bool                    # arm sim: pace the simulated clock at wall-clock speed
    driver_ns: str                     # arm driver: the driver node's namespace
    driver_timeout: float              # [s] arm driver: waiting for its services
    arm_recovery_timeout: float        # [s]
    submit_waits_for_marks: str        # auto | true | false
    export_on_finish: bool
    snapshot_every: int
    snapshot_growth: float

    @classmethod
    def read(cls, get: Callable[[str, Any], Any], settings: StudySettings) -> "TeachParams":
        """Parameters from ``get(name, default)`` over ``settings``' defaults; ValueError (ConfigError)
        names the bad one. A parameter that overrides a setting of config/study.yaml is checked by that
        setting's own declaration (``StudySettings``), so the file and the parameter obey one rule."""

        def param(name: str) -> Any:
            return check_value(StudySettings, name, get(name, getattr(settings, name)),
                               f"parameter ~{name}, checked as config/study.yaml")

        seed = int(get("seed", -1 if settings.seed is None else settings.seed))
        learner = str(get("learner", "real"))
        if learner not in ("real", "fake"):
            raise ValueError(f"~learner must be real or fake, got {learner!r}")
        return cls(participant=str(get("participant", "")), group=Group.parse(get("group", settings.group)),
                   lang=param("lang"), n_trials=param("n_trials"), seed=None if seed < 0 else seed,
                   journal_dir=str(get("journal_dir", "") or settings.journal_root()), learner=learner,
                   learner_config=str(get("learner_config", "") or ""), judge=param("judge"), arm=param("arm"),
                   kinematic_time_scale=param("kinematic_time_scale"),
                   sim_tracking_tolerance_deg=param("sim_tracking_tolerance_deg"),
                   real_time=param("real_time"), driver_ns=str(param("driver_ns")).rstrip("/"),
                   driver_timeout=param("driver_timeout"), arm_recovery_timeout=param("arm_recovery_timeout"),
                   submit_waits_for_marks=param("submit_waits_for_marks"),
                   export_on_finish=param("export_on_finish"),
                   snapshot_every=settings.snapshot_every, snapshot_growth=settings.snapshot_growth)


@dataclass
class ArmParts:
    """The session's arm and what comes with it: ``owner`` is closed on shutdown (or None), ``driver`` the
    in-process driver (or None), ``clock`` the clock the arm runs on."""

    arm: Arm
    owner: Any
    driver: Any
    clock: Clock


@dataclass
class TeachParts:
    """What :func:`compose_teach` wired. ``sim_clock``: a simulated clock this process owns (the node
    publishes it on /clock), else None. ``close()`` closes the session, then the arm's owner."""

    session: Session
    arm: ArmParts
    sim_clock: Optional[SimClock]
    params: TeachParams
    closers: List[Any] = field(default_factory=list)

    def close(self) -> None:
        """Close the session, then every part that owns a thread or a bus, in that order."""
        self.session.close()
        for c in [self.arm.owner, *self.closers]:
            if c is not None:
                c.close()


def build_arm(p: TeachParams, sim_start: float) -> ArmParts:
    """The arm for ``p.arm`` sim or kinematic (``driver`` is the node's: it needs ROS).
    sim: fake arm + driver in this process on an in-process bus (real protocol bytes), lockstep on a
    SimClock starting at ``sim_start`` (unix s); kinematic: an ideal arm, no driver."""
    if p.arm == "kinematic":
        from .ports import KinematicArm
        return ArmParts(KinematicArm(time_scale=p.kinematic_time_scale), None, None, WallClock(unix=True))
    if p.arm == "sim":
        from .arms import SimRig
        clock = SimClock(sim_start, real_time=p.real_time)
        rig = SimRig(tracking_tolerance=math.radians(p.sim_tracking_tolerance_deg), clock=clock)
        return ArmParts(rig.arm, rig, rig.driver, clock)
    raise ValueError(f"arm {p.arm!r} is built by the node (it needs ROS)")


def compose_teach(p: TeachParams, *, arm: Optional[ArmParts] = None, sim_start: float = 0.0) -> TeachParts:
    """The Session with its learner factory, judge, arm, journal and clock, from ``p``.

    ``arm``: an arm the caller built (the node's arm over the driver node); else built here from
    ``p.arm``. Raises ValueError / ConfigError with a sentence; on failure the arm built here is closed.
    """
    from jaco_teach.learning.settings import load_learner_config
    if p.learner == "fake":
        from .fakes import FakeLearnerFactory
        learners: Any = FakeLearnerFactory()
        speed = load_learner_config().speed   # the same accepted range as the real learner's
    else:
        from .ports import RealLearnerFactory
        learners = RealLearnerFactory(load_learner_config(p.learner_config) if p.learner_config else None)
        speed = learners.cfg.speed
    judge = None
    if p.judge == "sim":
        from .judge import MinigolfJudge
        judge = MinigolfJudge()
    parts = arm if arm is not None else build_arm(p, sim_start)
    try:
        cfg = SessionConfig(participant=p.participant, group=p.group, n_trials=p.n_trials, lang=p.lang,
                            seed=p.seed, speed_min=speed.min, speed_max=speed.max,
                            arm_recovery_timeout=p.arm_recovery_timeout,
                            submit_waits_for_marks=submit_waits(p.submit_waits_for_marks, judge is not None),
                            snapshot_every=p.snapshot_every, snapshot_growth=p.snapshot_growth,
                            extra={"arm": p.arm, "judge": judge is not None, "learner": p.learner})
        journal = Journal(journal_path(p.journal_dir, p.participant), clock=parts.clock)
        session = Session(cfg, learners, parts.arm, journal, judge=judge, clock=parts.clock)
    except Exception:
        if arm is None and parts.owner is not None:
            parts.owner.close()
        raise
    sim_clock = parts.clock if isinstance(parts.clock, SimClock) and arm is None else None
    return TeachParts(session, parts, sim_clock, p)

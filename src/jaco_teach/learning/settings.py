"""The learner's configuration (``config/learner.yaml``), validated, as plain frozen dataclasses.

Every constant of PIBB^2 lives here with the paper's value as default; a missing section falls back
to the defaults, a misspelt key or an out-of-range value raises :class:`jaco_teach.config.ConfigError`
(the keys, ranges and choices are declared on the fields and read by :mod:`jaco_teach.config.reader`).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Mapping, Tuple

from jaco_teach.config import read_section, read_settings, setting
from jaco_teach.config.defaults import SPEED_MAX, SPEED_MIN

N_JOINTS = 6

_UNIT = dict(lo=0.0, hi=1.0, lo_open=True)  # (0, 1]: decays, fractions
_POSITIVE = dict(lo=0.0, lo_open=True)


@dataclass(frozen=True)
class PibbConfig:
    """PIBB^2 constants (rewards are dimensionless scores)."""

    reward_preferred: float = 100.0
    reward_rejected: float = -100.0
    reward_guidance: float = 150.0
    reward_correction: float = -150.0
    reward_decay: float = setting(0.9, **_UNIT)
    guidance_decay: float = setting(0.5, **_UNIT)
    covariance_decay: float = setting(0.973, **_UNIT)
    eliteness: float = setting(10.0, **_POSITIVE)
    mark_eliteness_gain: float = setting(1.3, **_POSITIVE)
    keep_demonstration_sample: bool = True
    demonstration_reward: float = 100.0
    spare_latest_guidance: bool = False
    # Bounded history (not in the paper; "all" is its rule): "count" keeps the newest
    # ``history_size`` samples for the update; "share" drops, after each update, the samples whose
    # weight fell below ``history_min_share`` of the total (correction samples stay: they never decay).
    history: str = setting("all", choices=("all", "count", "share"))
    history_size: int = setting(40, lo=2, hi=100000)
    history_min_share: float = setting(1e-3, lo=0.0, hi=0.5, lo_open=True)

    def validate(self) -> None:
        """The rewards' order: rejected < preferred <= guidance, correction <= rejected."""
        if not self.reward_rejected < self.reward_preferred:
            raise ValueError("reward_rejected must be below reward_preferred")
        if not self.reward_guidance >= self.reward_preferred:
            raise ValueError("reward_guidance must be at least reward_preferred")
        if not self.reward_correction <= self.reward_rejected:
            raise ValueError("reward_correction must be at most reward_rejected")


@dataclass(frozen=True)
class ExplorationConfig:
    """Five multipliers of the base covariance, and the level used at start."""

    levels: Tuple[float, ...] = setting((0.25, 0.5, 1.0, 2.0, 4.0), length=5)
    default_level: int = setting(2, lo=0, hi=4)
    # Shape adaptation (not in the paper; 0 = the paper's fixed shape): the draws' covariance is
    # levels[level] * cov_scale * S, with S = Sigma0 at the start and after a demonstration or fallback
    # load, and after each update S <- (1 - shape_rate) S + shape_rate p p^T rescaled to Sigma0's trace,
    # where the path p <- (1 - path_rate) p + sqrt(path_rate (2 - path_rate)) (mean step) / sqrt(scale);
    # then S <- (1 - shape_floor) S + shape_floor Sigma0, so every direction keeps that share of Sigma0.
    # shape_rate below 1, so the shape keeps a share of every earlier one and stays positive definite;
    # shape_floor below 1: a floor of 1 would be the fixed shape (say shape_rate: 0 for that).
    shape_rate: float = setting(0.2, lo=0.0, hi=0.9)
    path_rate: float = setting(0.1, **_UNIT)
    shape_floor: float = setting(0.01, lo=0.0, hi=0.9)
    # Size of Sigma0 (not in the paper): "joint" = ``promp.initial_std`` as it is (the paper's fixed
    # sigma); "task" = ``initial_std``'s shape scaled once, at the start, so that the middle level's
    # draws spread the club head's launch heading at contact by at most ``heading_sd_deg`` and its speed
    # by at most ``speed_sd`` (a fraction of the initial movement's head speed there), from the model's
    # forward kinematics and Jacobian (learning/spread.py).
    spread: str = setting("task", choices=("joint", "task"))
    heading_sd_deg: float = setting(9.0, lo=0.0, hi=45.0, lo_open=True, unit="deg")  # stays in deg
    speed_sd: float = setting(0.18, **_UNIT)
    # "task" only: share of the shape kept in the directions that move the head's point of passage at
    # the ball (height, offset across the swing): they decide only whether it meets the ball (1 = all).
    contact_keep: float = setting(1.0, **_UNIT)

    def validate(self) -> None:
        """Five positive, increasing multipliers."""
        lv = self.levels
        if any(v <= 0 for v in lv) or any(b <= a for a, b in zip(lv, lv[1:])):
            raise ValueError(f"'levels' must be five positive, increasing multipliers, got {list(lv)}")


@dataclass(frozen=True)
class SpeedConfig:
    """Accepted execution speed factors (1.0 = as generated) and what to do at a velocity limit.

    The paper's range defaults to :data:`jaco_teach.config.defaults.SPEED_RANGE` (0.5..2.0, written there
    once, as the session, the GUI and the simulated participant need it before a learner is configured).
    ``limit_policy`` ``local_v3``: the local policy of state version 3 (not monotone), for resumed
    version-3 sessions only.
    """

    min: float = setting(SPEED_MIN, **_POSITIVE)
    max: float = SPEED_MAX
    default: float = 1.0
    limit_policy: str = setting("local", choices=("local", "clamp", "refuse", "local_v3"))

    def validate(self) -> None:
        """min <= default <= max."""
        if self.max < self.min:
            raise ValueError(f"'max' ({self.max}) must be at least 'min' ({self.min})")
        if not self.min <= self.default <= self.max:
            raise ValueError(f"'default' ({self.default}) must be within 'min'..'max' ({self.min}..{self.max})")


@dataclass(frozen=True)
class PrompConfig:
    """ProMP model: K basis functions per joint of width ``basis_width`` (phase units), a movement of
    ``duration`` seconds sampled at ``n_steps`` points, ridge of the demonstration fit, the initial
    standard deviation (rad) of every weight of each joint (shape (6,)), and the correlation length
    (in basis functions) between neighbouring weights of one joint (0 = independent)."""

    n_basis: int = setting(10, lo=2, hi=200)
    basis_width: float = setting(0.06, lo=0.0, lo_open=True, hi=10.0)
    duration: float = setting(3.0, lo=0.0, lo_open=True, hi=600.0, unit="s")
    n_steps: int = setting(151, lo=2, hi=100000)
    ridge: float = setting(1e-6, lo=0.0)
    initial_std: Tuple[float, ...] = setting((0.04, 0.03, 0.03, 0.05, 0.05, 0.05), length=N_JOINTS, lo=0.0,
                                             unit="rad")
    correlation_length: float = setting(1.5, lo=0.0, hi=100.0)


@dataclass(frozen=True)
class ProposalConfig:
    """How a pair is drawn: ``mirrored`` pairs are mean + e and mean - e (one draw e, antithetic), so the
    two movements differ along one direction and a preference says which way along it is better;
    otherwise two independent draws. ``max_redraws`` candidates per movement before giving up.
    ``redraw`` (mirrored pairs only): ``pair`` redraws both movements when either is rejected, so the
    pair stays mirrored, for up to ``max_redraws`` pairs, then movement by movement; ``movement``
    redraws only the rejected one (the pair is then no longer mirrored)."""

    max_redraws: int = setting(25, lo=0, hi=10000)
    mirrored: bool = True
    redraw: str = setting("pair", choices=("pair", "movement"))


@dataclass(frozen=True)
class AimConfig:
    """The aim posterior (not in the paper; learning/aim.py, docs/learner.md "Better than the paper").

    ``enabled``: pairs are centred in heading on the posterior of the launch the answers point to, their
    launch spread narrowed towards it (never widened), and the most informative of ``candidates`` draws
    is shown first. ``speed``: centre the launch speed too (off: the speed stays PIBB^2's and the
    slider's). Task coordinates are the heading (rad) and 2 ln of the speed ratio to the initial launch."""

    enabled: bool = True
    speed: bool = False
    size: float = setting(1.0, lo=0.0, lo_open=True, hi=10.0)
    floor_deg: float = setting(1.5, lo=0.0, hi=45.0, unit="deg")
    floor_speed: float = setting(0.05, lo=0.0, hi=2.0)
    step: float = setting(2.0, lo=0.0, lo_open=True, hi=100.0)
    candidates: int = setting(16, lo=1, hi=1000)
    cells: int = setting(256, lo=16, hi=100000)
    lapse: float = setting(0.05, lo=0.0, hi=0.5, lo_open=True, hi_open=True)
    noise_abs: float = setting(0.03, lo=0.0, lo_open=True, hi=10.0)
    noise_rel: float = setting(0.2, lo=0.0, hi=10.0)
    restart_sd: float = setting(0.15, lo=0.0, hi=10.0)
    marks: bool = True
    respect_marks: bool = True
    heading_range_deg: float = setting(25.0, lo=0.0, lo_open=True, hi=90.0, unit="deg")
    speed_range: Tuple[float, ...] = setting((-1.5, 2.5), length=2)
    grid: int = setting(61, lo=3, hi=401)

    def validate(self) -> None:
        """speed_range low < high."""
        if not self.speed_range[0] < self.speed_range[1]:
            raise ValueError(f"'speed_range' must be [low, high] with low < high, got {list(self.speed_range)}")


@dataclass(frozen=True)
class CheckerConfig:
    """Margins of the trajectory check (fractions of limits, radians, metres above the table) and the
    joints' acceleration limit (rad/s^2)."""

    velocity_margin: float = setting(0.98, **_UNIT)
    joint_margin: float = setting(0.0, lo=0.0, hi=0.5, unit="rad")
    head_clearance: float = setting(0.015, lo=0.0, unit="m")
    near_ball_radius: float = setting(0.15, lo=0.0, unit="m")
    near_ball_clearance: float = setting(0.005, lo=0.0, unit="m")
    flange_clearance: float = setting(0.10, lo=0.0, unit="m")
    # per joint: 180 deg/s^2, 10 % under Kinova's 200
    acceleration_limit: float = setting(3.14159265, lo=0.0, lo_open=True, hi=100.0, unit="rad/s^2")
    # Not in the paper: a proposed movement whose club head would not come within contact_reach x the
    # task's contact radius of the ball's centre is redrawn (it would show the participant nothing);
    # never applied to a demonstration or the mean. 0 = off, the paper's rule (learner_paper.yaml).
    contact_reach: float = setting(0.8, lo=0.0, hi=1.0)


@dataclass(frozen=True)
class LearnerConfig:
    """Everything the learner reads from configuration."""

    pibb: PibbConfig = field(default_factory=PibbConfig)
    exploration: ExplorationConfig = field(default_factory=ExplorationConfig)
    speed: SpeedConfig = field(default_factory=SpeedConfig)
    promp: PrompConfig = field(default_factory=PrompConfig)
    proposal: ProposalConfig = field(default_factory=ProposalConfig)
    checker: CheckerConfig = field(default_factory=CheckerConfig)
    aim: AimConfig = field(default_factory=AimConfig)

    def to_dict(self) -> dict:
        """Plain JSON-able dict (tuples as lists); :meth:`from_dict` reads it back."""
        d = dataclasses.asdict(self)
        d["exploration"]["levels"] = list(self.exploration.levels)
        d["promp"]["initial_std"] = list(self.promp.initial_std)
        d["aim"]["speed_range"] = list(self.aim.speed_range)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], where: str = "learner config") -> "LearnerConfig":
        """Validated config from a mapping shaped like config/learner.yaml (sections optional)."""
        return read_section(cls, d, where)


def load_learner_config(path: str | None = None) -> LearnerConfig:
    """The validated ``config/learner.yaml`` (or ``path``)."""
    return read_settings(LearnerConfig, "learner", path)

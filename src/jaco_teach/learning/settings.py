"""The learner's configuration (``config/learner.yaml``), validated, as plain frozen dataclasses.

Every constant of PIBB^2 lives here with the paper's value as default; a missing section falls back
to the defaults, a misspelt key or an out-of-range value raises :class:`jaco_teach.config.ConfigError`.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Mapping

from jaco_teach.config import (ConfigError, load_config, reject_unknown, require_choice,
                               require_number, require_vector)

N_JOINTS = 6


@dataclass(frozen=True)
class PibbConfig:
    """PIBB^2 constants (rewards are dimensionless scores)."""

    reward_preferred: float = 100.0
    reward_rejected: float = -100.0
    reward_guidance: float = 150.0
    reward_correction: float = -150.0
    reward_decay: float = 0.9
    guidance_decay: float = 0.5
    covariance_decay: float = 0.973
    eliteness: float = 10.0
    mark_eliteness_gain: float = 1.3
    keep_demonstration_sample: bool = True
    demonstration_reward: float = 100.0
    spare_latest_guidance: bool = False
    # Bounded history (not in the paper; "all" is its rule): "count" keeps the newest
    # ``history_size`` samples for the update; "share" drops, after each update, the samples whose
    # weight fell below ``history_min_share`` of the total (correction samples stay: they never decay).
    history: str = "all"
    history_size: int = 40
    history_min_share: float = 1e-3


@dataclass(frozen=True)
class ExplorationConfig:
    """Five multipliers of the base covariance, and the level used at start."""

    levels: tuple = (0.25, 0.5, 1.0, 2.0, 4.0)
    default_level: int = 2
    # Shape adaptation (not in the paper; 0 = the paper's fixed shape): the draws' covariance is
    # levels[level] * cov_scale * S, with S = Sigma0 at the start and after a demonstration or fallback
    # load, and after each update S <- (1 - shape_rate) S + shape_rate p p^T rescaled to Sigma0's trace,
    # where the path p <- (1 - path_rate) p + sqrt(path_rate (2 - path_rate)) (mean step) / sqrt(scale);
    # then S <- (1 - shape_floor) S + shape_floor Sigma0, so every direction keeps that share of Sigma0.
    shape_rate: float = 0.2
    path_rate: float = 0.1
    shape_floor: float = 0.01
    # Size of Sigma0 (not in the paper): "joint" = ``promp.initial_std`` as it is (the paper's fixed
    # sigma); "task" = ``initial_std``'s shape scaled once, at the start, so that the middle level's
    # draws spread the club head's launch heading at contact by at most ``heading_sd_deg`` and its speed
    # by at most ``speed_sd`` (a fraction of the initial movement's head speed there), from the model's
    # forward kinematics and Jacobian (learning/spread.py).
    spread: str = "task"
    heading_sd_deg: float = 9.0
    speed_sd: float = 0.18
    # "task" only: share of the shape kept in the directions that move the head's point of passage at
    # the ball (height, offset across the swing): they decide only whether it meets the ball (1 = all).
    contact_keep: float = 1.0


@dataclass(frozen=True)
class SpeedConfig:
    """Accepted execution speed factors (1.0 = as generated) and what to do at a velocity limit."""

    min: float = 0.5
    max: float = 2.0
    default: float = 1.0
    limit_policy: str = "local"


@dataclass(frozen=True)
class PrompConfig:
    """ProMP model: K basis functions per joint of width ``basis_width`` (phase units), a movement of
    ``duration`` seconds sampled at ``n_steps`` points, ridge of the demonstration fit, the initial
    standard deviation (rad) of every weight of each joint (shape (6,)), and the correlation length
    (in basis functions) between neighbouring weights of one joint (0 = independent)."""

    n_basis: int = 10
    basis_width: float = 0.06
    duration: float = 3.0
    n_steps: int = 151
    ridge: float = 1e-6
    initial_std: tuple = (0.04, 0.03, 0.03, 0.05, 0.05, 0.05)
    correlation_length: float = 1.5


@dataclass(frozen=True)
class ProposalConfig:
    """How a pair is drawn: ``mirrored`` pairs are mean + e and mean - e (one draw e, antithetic), so the
    two movements differ along one direction and a preference says which way along it is better;
    otherwise two independent draws. ``max_redraws`` candidates per movement before giving up.
    ``redraw`` (mirrored pairs only): ``pair`` redraws both movements when either is rejected, so the
    pair stays mirrored, for up to ``max_redraws`` pairs, then movement by movement; ``movement``
    redraws only the rejected one (the pair is then no longer mirrored)."""

    max_redraws: int = 25
    mirrored: bool = True
    redraw: str = "pair"


@dataclass(frozen=True)
class CheckerConfig:
    """Margins of the trajectory check (fractions of limits, radians, metres above the table) and the
    joints' acceleration limit (rad/s^2)."""

    velocity_margin: float = 0.98
    joint_margin: float = 0.0
    head_clearance: float = 0.015
    near_ball_radius: float = 0.15
    near_ball_clearance: float = 0.005
    flange_clearance: float = 0.10
    acceleration_limit: float = 3.14159265  # rad/s^2 per joint: 180 deg/s^2, 10 % under Kinova's 200


@dataclass(frozen=True)
class LearnerConfig:
    """Everything the learner reads from configuration."""

    pibb: PibbConfig = field(default_factory=PibbConfig)
    exploration: ExplorationConfig = field(default_factory=ExplorationConfig)
    speed: SpeedConfig = field(default_factory=SpeedConfig)
    promp: PrompConfig = field(default_factory=PrompConfig)
    proposal: ProposalConfig = field(default_factory=ProposalConfig)
    checker: CheckerConfig = field(default_factory=CheckerConfig)

    def to_dict(self) -> dict:
        """Plain JSON-able dict (tuples as lists); :meth:`from_dict` reads it back."""
        d = dataclasses.asdict(self)
        d["exploration"]["levels"] = list(self.exploration.levels)
        d["promp"]["initial_std"] = list(self.promp.initial_std)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], where: str = "learner config") -> "LearnerConfig":
        """Validated config from a mapping shaped like config/learner.yaml (sections optional)."""
        if not isinstance(d, Mapping):
            raise ConfigError(f"{where}: expected a mapping, got {type(d).__name__}")
        reject_unknown(d, ["pibb", "exploration", "speed", "promp", "proposal", "checker"], where=where)
        return cls(pibb=_pibb(_section(d, "pibb", where), f"{where}: pibb"),
                   exploration=_exploration(_section(d, "exploration", where), f"{where}: exploration"),
                   speed=_speed(_section(d, "speed", where), f"{where}: speed"),
                   promp=_promp(_section(d, "promp", where), f"{where}: promp"),
                   proposal=_proposal(_section(d, "proposal", where), f"{where}: proposal"),
                   checker=_checker(_section(d, "checker", where), f"{where}: checker"))


def load_learner_config(path: str | None = None) -> LearnerConfig:
    """The validated ``config/learner.yaml`` (or ``path``)."""
    where = path or "config/learner.yaml"
    return LearnerConfig.from_dict(load_config("learner", path), where=where)


def _section(d: Mapping[str, Any], key: str, where: str) -> Mapping[str, Any]:
    s = d.get(key, {})
    if s is None:
        s = {}
    if not isinstance(s, Mapping):
        raise ConfigError(f"{where}: section '{key}' must be a mapping, got {type(s).__name__}")
    return s


def _bool(s: Mapping[str, Any], key: str, default: bool, where: str) -> bool:
    v = s.get(key, default)
    if not isinstance(v, bool):
        raise ConfigError(f"{where}: '{key}' must be true or false, got {v!r}")
    return v


def _pibb(s: Mapping[str, Any], where: str) -> PibbConfig:
    dflt = PibbConfig()
    reject_unknown(s, [f.name for f in dataclasses.fields(PibbConfig)], where=where)
    num = lambda k, **kw: require_number(s, k, where=where, default=getattr(dflt, k), **kw)  # noqa: E731
    c = PibbConfig(
        reward_preferred=num("reward_preferred"), reward_rejected=num("reward_rejected"),
        reward_guidance=num("reward_guidance"), reward_correction=num("reward_correction"),
        reward_decay=num("reward_decay", lo=0.0, hi=1.0, lo_open=True),
        guidance_decay=num("guidance_decay", lo=0.0, hi=1.0, lo_open=True),
        covariance_decay=num("covariance_decay", lo=0.0, hi=1.0, lo_open=True),
        eliteness=num("eliteness", lo=0.0, lo_open=True),
        mark_eliteness_gain=num("mark_eliteness_gain", lo=0.0, lo_open=True),
        keep_demonstration_sample=_bool(s, "keep_demonstration_sample", dflt.keep_demonstration_sample, where),
        demonstration_reward=num("demonstration_reward"),
        spare_latest_guidance=_bool(s, "spare_latest_guidance", dflt.spare_latest_guidance, where),
        history=require_choice(s, "history", ["all", "count", "share"], where=where, default=dflt.history),
        history_size=int(require_number(s, "history_size", where=where, lo=2, hi=100000, integer=True,
                                        default=dflt.history_size)),
        history_min_share=num("history_min_share", lo=0.0, hi=0.5, lo_open=True))
    if not c.reward_rejected < c.reward_preferred:
        raise ConfigError(f"{where}: reward_rejected must be below reward_preferred")
    if not c.reward_guidance >= c.reward_preferred:
        raise ConfigError(f"{where}: reward_guidance must be at least reward_preferred")
    if not c.reward_correction <= c.reward_rejected:
        raise ConfigError(f"{where}: reward_correction must be at most reward_rejected")
    return c


def _exploration(s: Mapping[str, Any], where: str) -> ExplorationConfig:
    dflt = ExplorationConfig()
    reject_unknown(s, [f.name for f in dataclasses.fields(ExplorationConfig)], where=where)
    levels = require_vector(s, "levels", where=where, length=5, default=dflt.levels)
    if any(v <= 0 for v in levels) or any(b <= a for a, b in zip(levels, levels[1:])):
        raise ConfigError(f"{where}: 'levels' must be five positive, increasing multipliers, got {levels}")
    lvl = int(require_number(s, "default_level", where=where, lo=0, hi=4, integer=True,
                             default=dflt.default_level))
    # Below 1, so the shape keeps a share of every earlier one and stays positive definite.
    shape = require_number(s, "shape_rate", where=where, lo=0.0, hi=0.9, default=dflt.shape_rate)
    path = require_number(s, "path_rate", where=where, lo=0.0, hi=1.0, lo_open=True, default=dflt.path_rate)
    # Below 1: a floor of 1 would be the fixed shape (say shape_rate: 0 for that).
    floor = require_number(s, "shape_floor", where=where, lo=0.0, hi=0.9, default=dflt.shape_floor)
    spread = require_choice(s, "spread", ["joint", "task"], where=where, default=dflt.spread)
    heading = require_number(s, "heading_sd_deg", where=where, lo=0.0, hi=45.0, lo_open=True,
                             default=dflt.heading_sd_deg)
    speed_sd = require_number(s, "speed_sd", where=where, lo=0.0, hi=1.0, lo_open=True, default=dflt.speed_sd)
    keep = require_number(s, "contact_keep", where=where, lo=0.0, hi=1.0, lo_open=True, default=dflt.contact_keep)
    return ExplorationConfig(levels=tuple(levels), default_level=lvl, shape_rate=shape, path_rate=path,
                             shape_floor=floor, spread=spread, heading_sd_deg=heading, speed_sd=speed_sd,
                             contact_keep=keep)


def _speed(s: Mapping[str, Any], where: str) -> SpeedConfig:
    dflt = SpeedConfig()
    reject_unknown(s, ["min", "max", "default", "limit_policy"], where=where)
    lo = require_number(s, "min", where=where, lo=0.0, lo_open=True, default=dflt.min)
    hi = require_number(s, "max", where=where, lo=lo, default=dflt.max)
    d = require_number(s, "default", where=where, lo=lo, hi=hi, default=dflt.default)
    # local_v3: the local policy of state version 3 (not monotone), for resumed version-3 sessions only.
    pol = require_choice(s, "limit_policy", ["local", "clamp", "refuse", "local_v3"], where=where,
                         default=dflt.limit_policy)
    return SpeedConfig(min=lo, max=hi, default=d, limit_policy=pol)


def _promp(s: Mapping[str, Any], where: str) -> PrompConfig:
    dflt = PrompConfig()
    reject_unknown(s, [f.name for f in dataclasses.fields(PrompConfig)], where=where)
    return PrompConfig(
        n_basis=int(require_number(s, "n_basis", where=where, lo=2, hi=200, integer=True, default=dflt.n_basis)),
        basis_width=require_number(s, "basis_width", where=where, lo=0.0, lo_open=True, hi=10.0,
                                   default=dflt.basis_width),
        duration=require_number(s, "duration", where=where, lo=0.0, lo_open=True, hi=600.0,
                                default=dflt.duration),
        n_steps=int(require_number(s, "n_steps", where=where, lo=2, hi=100000, integer=True,
                                   default=dflt.n_steps)),
        ridge=require_number(s, "ridge", where=where, lo=0.0, default=dflt.ridge),
        initial_std=tuple(_positive_vector(s, "initial_std", dflt.initial_std, where)),
        correlation_length=require_number(s, "correlation_length", where=where, lo=0.0, hi=100.0,
                                          default=dflt.correlation_length))


def _positive_vector(s, key, default, where):
    v = require_vector(s, key, where=where, length=N_JOINTS, default=default)
    if any(x < 0 for x in v):
        raise ConfigError(f"{where}: '{key}' must not be negative, got {v}")
    return v


def _proposal(s: Mapping[str, Any], where: str) -> ProposalConfig:
    reject_unknown(s, ["max_redraws", "mirrored", "redraw"], where=where)
    redraw = s.get("redraw", ProposalConfig.redraw)
    if redraw not in ("pair", "movement"):
        raise ConfigError(f"{where}: 'redraw' must be 'pair' or 'movement', got {redraw!r}")
    return ProposalConfig(max_redraws=int(require_number(s, "max_redraws", where=where, lo=0, hi=10000,
                                                         integer=True, default=ProposalConfig.max_redraws)),
                          mirrored=_bool(s, "mirrored", ProposalConfig.mirrored, where), redraw=redraw)


def _checker(s: Mapping[str, Any], where: str) -> CheckerConfig:
    dflt = CheckerConfig()
    reject_unknown(s, [f.name for f in dataclasses.fields(CheckerConfig)], where=where)
    num = lambda k, **kw: require_number(s, k, where=where, default=getattr(dflt, k), **kw)  # noqa: E731
    return CheckerConfig(velocity_margin=num("velocity_margin", lo=0.0, lo_open=True, hi=1.0),
                         joint_margin=num("joint_margin", lo=0.0, hi=0.5),
                         head_clearance=num("head_clearance", lo=0.0),
                         near_ball_radius=num("near_ball_radius", lo=0.0),
                         near_ball_clearance=num("near_ball_clearance", lo=0.0),
                         flange_clearance=num("flange_clearance", lo=0.0),
                         acceleration_limit=num("acceleration_limit", lo=0.0, lo_open=True, hi=100.0))

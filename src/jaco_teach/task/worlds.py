"""A family of minigolf worlds (config/worlds.yaml): fixed development and held-out worlds.

A world is everything the simulated study needs that config/task.yaml fixes for the shipped world:
ball, hole, table, putt physics, the club's shaft, the movement's duration, an initial swing built for
that geometry (:mod:`task.swing`), and the simulated participants' constants. World ``index`` of a set
is drawn from the ranges by its own generator (numpy SeedSequence of the set's seed and the index), so
it is the same on every machine and for every learner. A draw is kept only when it is a fair task:

- the initial swing, aimed ``aim_error`` off the hole (side drawn too) at ``speed_fraction`` of the
  launch speed that stops the ball at the hole's centre, runs at speed 1.0 within every limit of the
  learner's checker, touches the ball and does not sink it;
- the same stroke aimed at the hole and lengthened to reach it at speed factor ``solution_speed``
  (timed by the learner's local policy) sinks it: a hit exists within the arm's limits.

Both swings are calibrated on the minigolf model itself (a few rounds of re-aiming and re-scaling the
stroke until the measured launch direction and speed are the drawn ones), so the drawn numbers are what
the ball really does. Otherwise the draw is repeated with the same generator (``attempts`` counts).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from functools import lru_cache
from typing import Any, Dict, Mapping, Optional, Tuple

import numpy as np

from jaco_teach.config import read_section, read_settings, setting

from .minigolf import Outcome
from .participants import participant_params
from .settings import TaskConfig
from .swing import StrokeDesign, SwingError, stroke_waypoints

_RANGES = ("ball_distance", "ball_bearing", "hole_distance", "hole_direction", "aim_error", "speed_fraction",
           "contact_radius", "deceleration", "restitution", "shaft", "duration")
_PEOPLE = ("perception_sd", "propensity_min", "threshold_scale")
# Participant rule thresholds scaled per world (config/task.yaml: participants); the last two in trials.
_THRESHOLDS = ("indifference", "guidance_margin", "save_margin", "correction_margin", "speed_deadband",
               "explore_close", "load_margin", "explore_patience", "load_patience")
_LIMITS = {"ball_distance": (0.3, 0.9), "ball_bearing": (-180.0, 180.0), "hole_distance": (0.3, 3.0),
           "hole_direction": (-90.0, 90.0), "aim_error": (0.0, 45.0), "speed_fraction": (0.05, 1.0),
           "contact_radius": (0.005, 0.2), "deceleration": (0.05, 5.0), "restitution": (0.5, 3.0),
           "shaft": (0.1, 0.8), "duration": (0.5, 10.0), "perception_sd": (0.0, 1.0),
           "propensity_min": (0.0, 1.0), "threshold_scale": (0.1, 10.0)}
# The shipped perception noise split (config/task.yaml): 0.03 m + 0.15 x distance, 0.105 m at 0.5 m.
_NOISE_ABS_SHARE, _NOISE_REL_PER_M = 0.03 / 0.105, 0.15 / 0.105


@dataclass(frozen=True)
class WorldsConfig:
    """config/worlds.yaml, validated: ``ranges`` and ``people`` map names to (lo, hi); ``design`` the
    stroke; ``solution_speed`` the factor of the reference solution; ``sets`` name -> (seed, count)."""

    ranges: Dict[str, Tuple[float, float]]
    people: Dict[str, Tuple[float, float]]
    design: StrokeDesign
    solution_speed: float
    max_attempts: int
    sets: Dict[str, Tuple[int, int]]


def _span(name: str, unit: Optional[str] = None) -> Any:
    lo, hi = _LIMITS[name]
    return setting(lo=lo, hi=hi, unit=unit, doc="[lo, hi], drawn uniformly")


def _ordered(obj: Any) -> None:
    for f in fields(obj):
        lo, hi = getattr(obj, f.name)
        if lo > hi:
            raise ValueError(f"'{f.name}' must be [lo, hi] with lo <= hi, got {[lo, hi]}")


@dataclass(frozen=True)
class _Ranges:
    """config/worlds.yaml ``ranges``: each a [lo, hi] within the field's limits (m, deg, -, m/s^2, s)."""

    ball_distance: Tuple[float, float] = _span("ball_distance", "m")
    ball_bearing: Tuple[float, float] = _span("ball_bearing", "deg")
    hole_distance: Tuple[float, float] = _span("hole_distance", "m")
    hole_direction: Tuple[float, float] = _span("hole_direction", "deg")
    aim_error: Tuple[float, float] = _span("aim_error", "deg")
    speed_fraction: Tuple[float, float] = _span("speed_fraction")
    contact_radius: Tuple[float, float] = _span("contact_radius", "m")
    deceleration: Tuple[float, float] = _span("deceleration", "m/s^2")
    restitution: Tuple[float, float] = _span("restitution")
    shaft: Tuple[float, float] = _span("shaft", "m")
    duration: Tuple[float, float] = _span("duration", "s")
    validate = _ordered


@dataclass(frozen=True)
class _People:
    """config/worlds.yaml ``participants``: [lo, hi] of the participants' drawn constants."""

    perception_sd: Tuple[float, float] = _span("perception_sd", "m")
    propensity_min: Tuple[float, float] = _span("propensity_min")
    threshold_scale: Tuple[float, float] = _span("threshold_scale")
    validate = _ordered


@dataclass(frozen=True)
class _Swing:
    arc: float = setting(lo=0.0, hi=5.0, unit="1/m")
    lean: float = setting(lo=0.0, hi=60.0, unit="deg", to="rad")
    n_waypoints: int = setting(lo=5, hi=500)


@dataclass(frozen=True)
class _Accept:
    solution_speed: float = setting(lo=0.5, hi=5.0)
    max_attempts: int = setting(lo=1, hi=100000)


@dataclass(frozen=True)
class _Set:
    seed: int = setting(lo=0)
    count: int = setting(lo=1, hi=10000)


@dataclass(frozen=True)
class _WorldsFile:
    """The file as written; :func:`worlds_config_from_dict` turns it into a :class:`WorldsConfig`."""

    ranges: _Ranges
    participants: _People
    swing: _Swing
    accept: _Accept
    sets: Dict[str, _Set]

    def validate(self) -> None:
        if not self.sets:
            raise ValueError("'sets' names no set of worlds")
        seeds = [s.seed for s in self.sets.values()]
        if len(set(seeds)) != len(seeds):
            raise ValueError("every set needs its own seed (the worlds would repeat)")


def worlds_config_from_dict(d: Mapping[str, Any], where: str = "config/worlds.yaml") -> WorldsConfig:
    """Validated :class:`WorldsConfig` from a mapping shaped like config/worlds.yaml."""
    return _to_config(read_section(_WorldsFile, d, where))


def _to_config(f: _WorldsFile) -> WorldsConfig:
    return WorldsConfig({k: getattr(f.ranges, k) for k in _RANGES}, {k: getattr(f.participants, k) for k in _PEOPLE},
                        StrokeDesign(arc=f.swing.arc, lean=f.swing.lean, n_waypoints=f.swing.n_waypoints),
                        solution_speed=f.accept.solution_speed, max_attempts=f.accept.max_attempts,
                        sets={name: (s.seed, s.count) for name, s in f.sets.items()})


def load_worlds_config(path: Optional[str] = None) -> WorldsConfig:
    """The validated ``config/worlds.yaml`` (or ``path``)."""
    return _to_config(read_settings(_WorldsFile, "worlds", path))


@dataclass(frozen=True)
class World:
    """One world: ``name`` ("development/03"), the drawn ``params`` (the ranges' units: m, deg, s, ...),
    the ``task`` (TaskConfig with the initial swing and the participants' constants), the movement
    ``duration`` s, ``attempts`` draws it took, and what the two calibrated swings do: ``initial``
    (launch heading error deg, speed fraction, rest distance m, fastest uniform factor) and
    ``solution`` (stroke length m, outcome at the solution factor)."""

    name: str
    params: Dict[str, float]
    task: TaskConfig
    duration: float
    attempts: int
    initial: Dict[str, float] = field(default_factory=dict)
    solution: Dict[str, float] = field(default_factory=dict)

    def summary(self) -> dict:
        """JSON-able description (for reports)."""
        return {"name": self.name, "attempts": self.attempts, "duration": self.duration,
                "params": {k: round(v, 6) for k, v in self.params.items()},
                "ball": list(self.task.ball), "hole": list(self.task.hole),
                "initial": self.initial, "solution": self.solution}


def _launch(o: Outcome) -> Tuple[float, float]:
    v = np.asarray(o.launch_velocity, dtype=float)
    return float(math.atan2(v[1], v[0])), float(np.hypot(*v))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _calibrate(parts, task: TaskConfig, design: StrokeDesign, heading: float, launch_speed: float,
               speed: float, want_hit: bool = False, rounds: int = 8):
    # Re-aim and re-scale the stroke until the ball leaves at ``heading`` rad with ``launch_speed`` m/s
    # when the fitted movement runs at ``speed`` (the learner's own timing): within 0.1 deg and 1 %, or
    # the best round within 0.25 deg and 3 % (contact falls on one streamed segment, so the launch
    # speed moves in small steps as the stroke grows); with ``want_hit``, until the ball drops.
    # Returns (times, joints, trajectory, outcome, length) or raises SwingError.
    from jaco_teach.task.execution import judge
    duration = parts.model.cfg.duration
    aim, length = heading, launch_speed / task.restitution * duration / 1.875 / speed
    ball = np.array([task.ball[0], task.ball[1], task.table_z + task.ball_radius])
    club = task.club_head[2]
    lr = _timing_learner(parts)
    best, best_err = None, math.inf
    for _ in range(rounds):
        if not 0.05 < length < 2.5:
            raise SwingError(f"the stroke would need to be {length:.2f} m long")
        times, joints = stroke_waypoints(parts.arm, ball, club, aim, length, duration, design)
        w = parts.model.fit_waypoints(times, joints)
        _, q, qd = parts.model.trajectory(w)
        tr = lr._timed(q, qd, speed)
        res = lr._check(tr)
        if not res.ok:
            raise SwingError(f"the swing fails the safety check: {res.reason}")
        o = judge(tr.t, tr.q, parts.arm, task)
        if not o.contact:
            raise SwingError("the swing misses the ball")
        found = (times, joints, tr, o, length)
        if want_hit and o.hit:
            return found
        h, v = _launch(o)
        dh, rv = _wrap(heading - h), launch_speed / v
        err = max(abs(dh) / math.radians(0.25), abs(rv - 1.0) / 0.03)
        if err < best_err:
            best, best_err = found, err
        if not want_hit and abs(dh) < math.radians(0.1) and abs(rv - 1.0) < 0.01:
            return found
        aim, length = aim + dh, length * rv
    if not want_hit and best_err <= 1.0:
        return best
    raise SwingError("the stroke's launch did not settle on its target" if not want_hit else
                     "the swing aimed at the hole does not sink the ball")


def _timing_learner(parts):
    # A learner only for its timing and checks (the local policy up to speed.max), never for learning,
    # whatever learner the world will be run with: every learner meets the same worlds.
    from jaco_teach.learning.learner import Learner
    cfg = parts.config
    cfg = replace(cfg, exploration=replace(cfg.exploration, spread="joint"),
                  speed=replace(cfg.speed, limit_policy="local"))
    return Learner(cfg, parts.model, parts.checker, 0, initial_mean=parts.initial_mean.copy())


def _participants(base: Mapping[str, Any], draw: Dict[str, float], rng: np.random.Generator,
                  scale_range: Tuple[float, float]) -> Dict[str, float]:
    p = participant_params(base)
    p["noise_abs"] = draw["perception_sd"] * _NOISE_ABS_SHARE
    p["noise_rel"] = draw["perception_sd"] * _NOISE_REL_PER_M
    p["propensity_min"] = draw["propensity_min"]
    for k in _THRESHOLDS:
        f = float(rng.uniform(*scale_range))
        p[k] = max(1, int(round(p[k] * f))) if k.endswith("patience") else p[k] * f
    return p


def _draw(cfg: WorldsConfig, rng: np.random.Generator) -> Dict[str, float]:
    d = {k: float(rng.uniform(*cfg.ranges[k])) for k in _RANGES}
    d["aim_side"] = float(rng.choice([-1.0, 1.0]))
    d.update({k: float(rng.uniform(*cfg.people[k])) for k in ("perception_sd", "propensity_min")})
    return d


def build_world(cfg: WorldsConfig, set_name: str, index: int, base_task: TaskConfig, learner_config, arm) -> World:
    """World ``index`` of set ``set_name`` (module docstring); ``base_task`` supplies what the family does
    not vary (ball and cup radius, capture speed, the participants' other constants), ``learner_config``
    the checker and timing (its ``promp.duration`` is replaced by the world's). Raises ValueError when
    ``max_attempts`` draws give no fair world."""
    from jaco_teach.task.learner_factory import make_parts
    if set_name not in cfg.sets:
        raise ValueError(f"no world set {set_name!r} (config/worlds.yaml has {sorted(cfg.sets)})")
    seed, count = cfg.sets[set_name]
    if not 0 <= index < count:
        raise ValueError(f"world set {set_name!r} has worlds 0..{count - 1}, not {index}")
    rng = np.random.default_rng(np.random.SeedSequence([seed, index]))
    why = []
    for attempt in range(1, cfg.max_attempts + 1):
        d = _draw(cfg, rng)
        people = _participants(base_task.participants, d, rng, cfg.people["threshold_scale"])
        beta = math.radians(d["ball_bearing"])
        ball = np.array([math.cos(beta), math.sin(beta)]) * d["ball_distance"]
        to_hole = beta + math.pi / 2 + math.radians(d["hole_direction"])
        hole = ball + d["hole_distance"] * np.array([math.cos(to_hole), math.sin(to_hole)])
        pts = np.array([[0.0, 0.0], ball, hole])
        lo, hi = pts.min(axis=0) - 0.6, pts.max(axis=0) + 0.6
        task = replace(base_task, ball=(float(ball[0]), float(ball[1])), hole=(float(hole[0]), float(hole[1])),
                       table_extent=(float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])),
                       deceleration=d["deceleration"], restitution=d["restitution"],
                       contact_radius=d["contact_radius"], club_head=(0.0, 0.0, d["shaft"]), participants=people)
        lcfg = replace(learner_config, promp=replace(learner_config.promp, duration=d["duration"]))
        need = math.sqrt(2.0 * d["deceleration"] * d["hole_distance"])
        # A provisional swing (the shipped one) only so that make_parts can build the model and checker.
        parts = make_parts(lcfg, task, arm)
        try:
            aim = to_hole + d["aim_side"] * math.radians(d["aim_error"])
            times, joints, tr, o, length = _calibrate(parts, task, cfg.design, aim, d["speed_fraction"] * need, 1.0)
            if o.hit:
                raise SwingError("the initial swing sinks the ball")
            if tr.speed < 1.0 - 1e-9:
                raise SwingError("the initial swing is slowed by the joint limits at speed 1.0")
            task = replace(task, swing_times=tuple(float(x) for x in times),
                           swing_joints=tuple(tuple(float(x) for x in r) for r in joints))
            parts = make_parts(lcfg, task, arm)
            _, _, sol_tr, sol, sol_len = _calibrate(parts, task, cfg.design, to_hole, need, cfg.solution_speed,
                                                    want_hit=True)
        except SwingError as exc:
            why.append(str(exc))
            continue
        h, v = _launch(o)
        sv, _ = parts.checker.max_speed(parts.model.trajectory(parts.initial_mean)[2])
        return World(name=f"{set_name}/{index:02d}", params=d, task=task, duration=d["duration"], attempts=attempt,
                     initial={"aim_error_deg": math.degrees(_wrap(h - to_hole)), "speed_fraction": v / need,
                              "rest_distance": o.rest_distance, "stroke_length": length,
                              "head_speed": v / d["restitution"], "max_uniform_speed": sv},
                     solution={"stroke_length": sol_len, "effective_speed": sol_tr.speed,
                               "entry_speed": sol.entry_speed})
    raise ValueError(f"world {set_name}/{index}: no fair world in {cfg.max_attempts} draws; the last reasons: "
                     f"{why[-3:]}")


@lru_cache(maxsize=None)
def world(set_name: str, index: int) -> World:
    """World ``index`` of ``set_name`` from the shipped config/worlds.yaml, config/task.yaml and the
    checker of config/learner.yaml (the same worlds for every learner); built once per process."""
    from jaco_teach.robot.model import ArmModel
    from jaco_teach.learning.settings import load_learner_config
    from jaco_teach.task.settings import load_task_config
    return build_world(load_worlds_config(), set_name, index, load_task_config(), load_learner_config(),
                       ArmModel.default())


def world_parts(w: World, learner_config, arm):
    """The learner's parts (``task.learner_factory.Parts``) for world ``w`` and ``learner_config`` (its
    ``promp.duration`` set to the world's): model, checker, the initial swing fitted."""
    from jaco_teach.task.learner_factory import make_parts
    lcfg = replace(learner_config, promp=replace(learner_config.promp, duration=w.duration))
    return make_parts(lcfg, w.task, arm)


def parse_world(spec: str) -> Tuple[str, int]:
    """'development:3' or 'development/03' -> ('development', 3); ValueError otherwise."""
    for sep in (":", "/"):
        if sep in spec:
            name, _, idx = spec.partition(sep)
            try:
                return name, int(idx)
            except ValueError:
                break
    raise ValueError(f"a world is SET:INDEX (for instance development:3), got {spec!r}")

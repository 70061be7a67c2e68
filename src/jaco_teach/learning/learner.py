"""The sample-wise PIBB^2 learner over ProMP weights, with every modality of the paper.

One object, a small API (docs/contracts.md): propose a pair, take feedback for it, take a
demonstration, save and load fallbacks, set exploration and speed, serialise. Every refusal raises
:class:`errors.FeedbackError` (a ValueError) and leaves the state exactly as it was; the learner changes
state only after all checks passed. The rules themselves are pure functions in :mod:`pibb` and
:mod:`feedback`.

Covariance: draws use ``levels[exploration] * cov_scale * S``; ``cov_scale`` is multiplied by
``covariance_decay`` at every update, so exploration decreases over time at every level. The shape S
is Sigma0 (``MovementModel.base_chol``), as in the paper, unless ``exploration.shape_rate`` > 0: then
it adapts to the mean's steps at Sigma0's trace (:mod:`shape`; reset by a demonstration or fallback
load). Pairs are mirrored (mean +- one draw) unless ``proposal.mirrored`` is false.

Why one module: the learner's one class, whose proposal, feedback, speed and fallback rules act on one
state. The pure weighting is learning/pibb.py, the state format learning/state.py, the speed policy
learning/timing.py, the exploration's size learning/spread.py.
"""
from __future__ import annotations

import copy
import functools
import json
import math
import numbers
from dataclasses import dataclass, field, replace
from typing import Any, List, Optional, Tuple

import numpy as np

from . import aim, pibb, shape
from .checker import CheckResult, TrajectoryChecker
from .errors import FeedbackError, ProposalError, StateError
from .feedback import CheckedFeedback, Feedback, Kind, Preference, pair_rewards, validate_feedback
from .promp import MovementModel
from .settings import LearnerConfig
from .spread import ContactSpread, contact_gradient, damped_shape, size_spread
from .timing import Trajectory, retime, retime_within_limits
from .timing_v3 import retime_within_limits_v3

STATE_FORMAT = "jaco_teach.learner"
_FALLBACK_SAMPLES = 5        # kept samples tried, by weight, when the mean movement fails the check
STATE_VERSION = 6


@dataclass(frozen=True)
class ProposedPair:
    """Two checked movements to show. ``weights`` (2, D*K) rad; ``trajectories`` two
    :class:`Trajectory` after the speed factor; ``redraws`` (2,) candidates rejected per movement and
    ``rejections`` their reasons; ``from_mean`` (2,) True where the redraw budget ran out and the mean
    movement was shown instead."""

    pair_id: int
    weights: np.ndarray
    trajectories: List[Trajectory]
    redraws: Tuple[int, int] = (0, 0)
    rejections: Tuple[str, ...] = ()
    from_mean: Tuple[bool, bool] = (False, False)


@dataclass(frozen=True)
class UpdateResult:
    """What one feedback did: the pair's ``rewards`` (2,), the kept samples' ``weights`` (n,) summing
    to 1, the new ``mean`` (D*K,), ``n_samples`` kept, and the indices of fallbacks saved."""

    pair_id: int
    rewards: np.ndarray
    weights: np.ndarray
    mean: np.ndarray
    n_samples: int
    saved_fallbacks: Tuple[int, ...] = ()


@dataclass(frozen=True)
class SpeedResult:
    """``factor`` in effect for the pending pair (the lowest of its two movements: the effective factor
    with the local policy, the clamped one with clamp), ``requested`` the factor asked for, ``note``
    where and why a movement was slowed ('' otherwise)."""

    factor: float
    requested: float
    note: str = ""


@dataclass
class _Pending:
    pair_id: int
    weights: np.ndarray
    redraws: Tuple[int, int]
    rejections: Tuple[str, ...]
    from_mean: Tuple[bool, bool]
    save: List[bool] = field(default_factory=lambda: [False, False])
    # levels[level] * cov_scale the pair was drawn at: its step is normalised by it (shape.advance_path),
    # whatever level the participant picks while the pair awaits feedback. None: a state written before.
    scale: Optional[float] = None
    # Task coordinates ((heading, 2 ln speed) x 2, learning/aim.py) of the two movements as proposed, for
    # the aim posterior; None when it is off or a movement misses the ball.
    launches: Optional[Tuple[Tuple[float, float], ...]] = None


@dataclass(frozen=True)
class _AimDraw:
    centre: np.ndarray                  # (D*K,) rad, the pair's centre
    Q: Optional[np.ndarray]             # (D*K, D*K) change of the unit draws (None: none)
    TA: Optional[np.ndarray]            # (2, D*K) launch offset per unit draw, after the change
    at: Optional[np.ndarray]            # (2,) the centre's launch at the asked speed


def _is_int(v: Any) -> bool:
    return isinstance(v, numbers.Integral) and not isinstance(v, (bool, np.bool_))


class Learner:
    """PIBB^2 over the ProMP weights of ``model``; every proposal passes ``checker``.

    ``initial_mean`` (D*K,) rad: the starting mean, e.g. the task's initial swing fitted into the model
    (``jaco_teach.task.learner_factory`` does that; the learner knows nothing of the task). ``seed`` seeds numpy's PCG64 generator (its state is serialised).
    """

    def __init__(self, config: LearnerConfig, model: MovementModel, checker: TrajectoryChecker, seed: int,
                 *, initial_mean: np.ndarray) -> None:
        if model.cfg != config.promp:
            raise ValueError("the movement model was built from other ProMP parameters than the learner's config")
        self.cfg = config
        self.model = model
        self.checker = checker
        self.rng = np.random.Generator(np.random.PCG64(int(seed)))
        mean = np.asarray(initial_mean, dtype=float).reshape(-1)
        if mean.shape != (model.n_weights,) or not np.all(np.isfinite(mean)):
            raise ValueError(f"initial_mean must be {model.n_weights} finite weights, got shape {mean.shape}")
        self.mean = mean.copy()
        shape_chol = model.base_chol(config.promp.initial_std)
        # The base spread's size: the paper's fixed sigma, or sized once from the initial movement's
        # club-head velocity at the ball (learning/spread.py); stored in the state, never recomputed.
        self.spread: Optional[ContactSpread] = None
        self.spread_scale, self.spread_damped = 1.0, None
        ex = config.exploration
        if ex.spread == "task":
            level = ex.levels[ex.default_level]
            self.spread = size_spread(model, checker.arm, mean, shape_chol * math.sqrt(level), checker.club_head,
                                      (checker.ball[0], checker.ball[1], checker.table_z), ex.heading_sd_deg,
                                      ex.speed_sd, ex.contact_keep)
            self.spread_scale, self.spread_damped = self.spread.scale, self.spread.damped
        self.chol0 = damped_shape(shape_chol, self.spread_damped, ex.contact_keep) * self.spread_scale
        self.cov_scale = 1.0
        self._reset_shape()
        n = model.n_weights
        self.samples = np.zeros((0, n))
        self.rewards = np.zeros(0)
        self.kinds = np.zeros(0, dtype=np.int64)
        self._fallbacks: List[np.ndarray] = []
        self.exploration = int(config.exploration.default_level)
        self.speed = float(config.speed.default)
        self.n_updates = 0
        self.next_pair_id = 1
        self._pending: Optional[_Pending] = None
        self._init_aim(mean)

    # ----------------------------------------------------------------- aim
    def _init_aim(self, mean: np.ndarray) -> None:
        # The aim posterior (learning/aim.py): the initial movement's launch is the origin of its
        # coordinates, and the launch's gradient at the ball (heading, 2 ln speed per rad of weight), from
        # the initial movement, maps the draws into them. Off when the initial movement misses the ball
        # or the checker knows no ball size (nothing to be relative to).
        self.aim_v0: Optional[np.ndarray] = None
        self.aim_jac: Optional[np.ndarray] = None
        self.aim_evidence: List[Tuple[float, ...]] = []
        self.aim_loglik: Optional[np.ndarray] = None
        self.aim_best: Optional[Tuple[float, float]] = None    # the last marked launch (aim.marks)
        if not self.cfg.aim.enabled or self.checker.ball_centre is None or self.checker.contact_radius is None:
            return
        _, q, qd = self.model.trajectory(mean)
        tr = self._timed(q, qd, self.cfg.speed.default)
        v0 = self._launch(tr.t, tr.q)
        if v0 is None:
            return
        _, v, grad, _ = contact_gradient(self.model, self.checker.arm, mean, self.checker.club_head,
                                         self.checker.ball_centre)
        sp = float(np.hypot(*v))
        if not sp > 1e-3:
            return
        u = v / sp
        self.aim_v0 = v0
        self.aim_jac = np.stack([np.array([-u[1], u[0]]) @ grad / sp, 2.0 * (u @ grad) / sp])
        self.aim_loglik = np.zeros(self.cfg.aim.grid ** 2)

    @functools.cached_property
    def _aim_model(self) -> aim.AimModel:
        a = self.cfg.aim
        return aim.AimModel(math.radians(a.heading_range_deg), (a.speed_range[0], a.speed_range[1]), a.grid,
                            a.lapse, a.noise_abs, a.noise_rel)

    @functools.cached_property
    def _aim_grid(self) -> aim.Cells:
        return self._aim_model.grid()

    def _aim_add(self, item: Tuple[float, ...]) -> None:
        # One piece of evidence: (0, better (2), worse (2)) an answer, or (1, launch (2), sd) a launch
        # shown to be good. The state keeps the list, and the posterior is their sum in this order, so a
        # resumed learner has it bit for bit.
        if item[0] == 0:
            ll = aim.answer_loglik(self._aim_model, self._aim_grid, np.array(item[1:3]), np.array(item[3:5]))
        else:
            ll = aim.shown_loglik(self._aim_grid, np.array(item[1:3]), float(item[3]))
        self.aim_loglik = self.aim_loglik + ll
        self.aim_evidence.append(tuple(float(v) for v in item))

    def aim_posterior(self) -> Optional[Tuple[np.ndarray, np.ndarray]]:
        """Mean (2,) and covariance (2, 2) of the launch the answers point to, in task coordinates relative
        to the initial movement's launch (heading rad, 2 ln speed ratio; learning/aim.py); None when the
        aim posterior is off."""
        if self.aim_loglik is None:
            return None
        return aim.posterior_moments(self.aim_loglik, self._aim_grid)

    def _launch(self, t: np.ndarray, q: np.ndarray) -> Optional[np.ndarray]:
        # The launch (2,) m/s of joints q (N, 6) rad at times t (N,) s; None when the head misses the ball.
        return aim.launch(t, self.checker.head_positions(q), self.checker.ball_centre, self.checker.contact_radius)

    def _path_launch(self, w: np.ndarray) -> Optional[np.ndarray]:
        # The launch of weights w at the movement's own timing (speed 1.0, before any slowing at a joint's
        # limit): its heading is the path's, and its speed is what the slider scales.
        t, q, _ = self.model.trajectory(w)
        return self._launch(t, q)

    def _coords(self, tr: Trajectory) -> Optional[np.ndarray]:
        # Task coordinates (2,) of the launch of tr as timed (learning/aim.py); None when it misses the ball.
        v = self._launch(tr.t, tr.q)
        return None if v is None else aim.coords(v, self.aim_v0)

    def _pair_launches(self, trajs: List[Trajectory]) -> Optional[Tuple[Tuple[float, float], ...]]:
        # The task coordinates of the two movements as they will run, kept for the answer to come.
        if self.aim_loglik is None:
            return None
        out = []
        for tr in trajs:
            x = self._coords(tr)
            if x is None:
                return None
            out.append((float(x[0]), float(x[1])))
        return tuple(out)

    def _aim_draw(self, chol: np.ndarray) -> Optional[_AimDraw]:
        # The next pair's centre and how its draws change (learning/aim.py): the mean moved, with the least
        # change in the draws' metric and none of the launch's speed (unless aim.speed), until its heading
        # is the posterior's (at most aim.step draw SDs at a time: a linear step, and the checker judges
        # the result); the draws' launch offsets narrowed from their own covariance towards the
        # posterior's (aim.size x its SD, not below the floors, times the exploration level's share of
        # the default level's, so the participant's level still widens or narrows them).
        if self.aim_loglik is None:
            return None
        a = self.cfg.aim
        m, P = aim.posterior_moments(self.aim_loglik, self._aim_grid)
        A = self.aim_jac @ chol                          # (2, D*K): launch offset per unit draw
        C = A @ A.T
        if not np.linalg.cond(C) < 1e10:
            return None
        pinv = A.T @ np.linalg.inv(C)                    # (D*K, 2)
        sd_draw = np.sqrt(np.diag(C))
        centre = self.mean.copy()
        v = None
        pull = 1.0 - self._shown_share() if a.respect_marks else 1.0
        for _ in range(2):                               # two Newton steps on the linearised launch
            v = self._path_launch(centre)
            if v is None:
                break
            step = pull * (m - aim.coords(v, self.aim_v0))
            if not a.speed:
                step[1] = 0.0
            step = np.minimum(np.maximum(step, -a.step * sd_draw), a.step * sd_draw)
            if not np.max(np.abs(step)) > 1e-4:
                break
            centre = centre + chol @ (pinv @ step)
            v = None
        ex = self.cfg.exploration
        floor = np.diag([math.radians(a.floor_deg) ** 2, a.floor_speed ** 2])
        want = (a.size ** 2 * P + floor) * (ex.levels[self.exploration] / ex.levels[ex.default_level])
        T = aim.narrowing(C, want)
        Q = pinv @ (T - np.eye(2)) @ A                   # (D*K, D*K): unit draw eps -> eps + Q eps
        if v is None:
            v = self._path_launch(centre)
        # For ranking the draws only: the slider scales the launch speed, the heading stays.
        at = None if v is None else aim.coords(v, self.aim_v0) + np.array([0.0, 2.0 * math.log(self.speed)])
        return _AimDraw(centre, Q, T @ A, at)

    def _shown_share(self) -> float:
        # The share of PIBB^2's weight that sits on what the participant marked or showed (guidance marks,
        # saved fallbacks, a demonstration or a loaded fallback): that much of the mean is theirs, and the
        # pair's centre follows it rather than the posterior (aim.respect_marks).
        if not len(self.rewards):
            return 0.0
        w = pibb.kept_weights(self.rewards, self.kinds, self.cfg.pibb)
        return float(w[(self.kinds == Kind.GUIDANCE) | (self.kinds == Kind.DEMONSTRATION)].sum())

    def _ordered_draws(self, draw: Optional[_AimDraw], n: int) -> np.ndarray:
        # aim.candidates unit draws (k, D*K), the most informative first: the expected information of the
        # answer about the target (learning/aim.py), the pair's launches predicted linearly about the
        # centre's. Without the aim, one plain draw.
        if draw is None:
            return self.rng.standard_normal((1, n))
        eps = self._shaped(self.rng.standard_normal((self.cfg.aim.candidates, n)), draw.Q)
        if draw.at is None or len(eps) == 1:
            return eps
        cells = aim.representative_cells(self.aim_loglik, self._aim_grid, n=self.cfg.aim.cells)
        d = eps @ draw.TA.T                              # (k, 2) launch offsets
        gain = aim.information(self._aim_model, cells, draw.at + d, draw.at - d)
        return eps[np.argsort(-gain, kind="stable")]

    def _aim_answer(self, p: _Pending, preference: Preference) -> None:
        # The pair's launches as it ran (as timed when it was proposed: a speed set after it ran is for the
        # next pair), the better first. Both and none say nothing of where the ball should go, nor does a
        # pair with a movement that missed the ball.
        if self.aim_loglik is None or p.launches is None or preference not in (Preference.FIRST, Preference.SECOND):
            return
        better, worse = (p.launches[0], p.launches[1]) if preference == Preference.FIRST \
            else (p.launches[1], p.launches[0])
        self._aim_add((0, *better, *worse))

    def _aim_marked(self, p: _Pending, fb: CheckedFeedback) -> None:
        # A guidance mark (or a save as fallback, which counts as one) says "better than the best so far":
        # an answer against the last marked launch. A correction says "worse than the best": an answer
        # for the last marked launch against it. (aim.marks; a launch itself says nothing of the target.)
        if self.aim_loglik is None or p.launches is None or not self.cfg.aim.marks:
            return
        for k in range(2):
            if fb.correction[k] and self.aim_best is not None:
                self._aim_add((0, *self.aim_best, *p.launches[k]))
        for k in range(2):
            if fb.guidance[k] or fb.save_fallback[k]:
                if self.aim_best is not None:
                    self._aim_add((0, *p.launches[k], *self.aim_best))
                self.aim_best = tuple(p.launches[k])

    def _aim_shown(self, w: np.ndarray) -> None:
        # A demonstration or a loaded fallback: the participant shows where the ball should go. Its launch
        # at the speed in force is evidence: a Gaussian of SD aim.restart_sd about it (0: none).
        if self.aim_loglik is None or not self.cfg.aim.restart_sd > 0:
            return
        x = self._coords(self._timed_now(w))
        if x is not None:
            self._aim_add((1, *x, self.cfg.aim.restart_sd))

    # ----------------------------------------------------------------- queries
    @property
    def fallbacks(self) -> List[np.ndarray]:
        """Saved fallback weights, oldest first (copies)."""
        return [w.copy() for w in self._fallbacks]

    def n_fallbacks(self) -> int:
        """How many fallbacks have been saved."""
        return len(self._fallbacks)

    @property
    def pending_pair_id(self) -> Optional[int]:
        """Id of the pair awaiting feedback, None when there is none."""
        return None if self._pending is None else self._pending.pair_id

    def exploration_scale(self) -> float:
        """Current covariance multiplier of the draws: levels[exploration] * cov_scale."""
        return self.cfg.exploration.levels[self.exploration] * self.cov_scale

    def trajectories_for(self, weights: np.ndarray) -> List[Trajectory]:
        """Trajectories of weights (S, D*K) (or (D*K,)) at the current speed factor, not checked."""
        w = np.atleast_2d(np.asarray(weights, dtype=float))
        if w.shape[1] != self.model.n_weights or not np.all(np.isfinite(w)):
            raise FeedbackError(f"weights must be finite with {self.model.n_weights} columns, got {w.shape}")
        return [self._timed_now(row) for row in w]

    def _timed_now(self, w: np.ndarray) -> Trajectory:
        # The movement of weights w (D*K,) timed at the speed factor in force, not checked.
        _, q, qd = self.model.trajectory(w)
        return self._timed(q, qd, self.speed)

    # ----------------------------------------------------------------- exploration shape
    def _reset_shape(self) -> None:
        # None stands for Sigma0 itself (the paper's shape), so nothing is stored until it adapts.
        self.shape: Optional[np.ndarray] = None
        self.path = np.zeros(self.model.n_weights)
        self._shape_chol: Optional[np.ndarray] = None

    @functools.cached_property
    def _sigma0(self) -> np.ndarray:
        # Sigma0 (D*K, D*K) rad^2 from its fixed factor, once; exactly symmetric, whatever the BLAS
        # summation order (the adapted shape starts from it and keeps a floor of it).
        s = self.chol0 @ self.chol0.T
        return 0.5 * (s + s.T)

    def draw_chol(self) -> np.ndarray:
        """Lower Cholesky factor (D*K, D*K) of the covariance the next draws use, rad:
        sqrt(levels[level] * cov_scale) times that of the shape (Sigma0 unless it has adapted)."""
        if self.shape is None:
            base = self.chol0
        else:
            if self._shape_chol is None:
                self._shape_chol = np.linalg.cholesky(self.shape)
            base = self._shape_chol
        return base * math.sqrt(self.exploration_scale())

    # ----------------------------------------------------------------- proposal
    def _timed(self, q: np.ndarray, qd: np.ndarray, speed: float) -> Trajectory:
        # Local policy: run at the asked factor and slow down only where a joint would pass its limit
        # (one sharp velocity peak of a drawn swing then costs only its own stretch of time). Clamp
        # policy: lower this movement's whole factor to its joints' limits and say so. Refuse policy:
        # keep the asked factor; the checker rejects it and the sample is redrawn.
        # Both respect the joints' acceleration limit as well (a faster swing accelerates harder).
        # The local policy times each segment at min(speed, R) with R the same for every asked factor
        # (timing.rate_ceiling up to speed.max), so a higher factor is never slower anywhere.
        pol = self.cfg.speed.limit_policy
        if pol == "local":
            return retime_within_limits(self.model.t, q, qd, speed, self.checker.vmax, self.checker.amax,
                                        s_max=self.cfg.speed.max, vmax_segment=self.checker.vmax_segment)
        if pol == "local_v3":
            return retime_within_limits_v3(self.model.t, q, qd, speed, self.checker.vmax, self.checker.amax)
        sv, jv = self.checker.max_speed(qd)
        sa, ja = self.checker.max_speed_for_acceleration(self.model.t, q)
        smax, j, what = (sv, jv, "velocity") if sv <= sa else (sa, ja, "acceleration")
        if speed > smax and pol == "clamp":
            note = f"speed {speed:.2f} limited to {smax:.2f}: joint {j + 1} {what} limit"
            return replace(retime(self.model.t, q, qd, smax, requested=speed, note=note),
                           limit=f"joint {j + 1} {what} limit")
        return retime(self.model.t, q, qd, speed)

    def _candidate(self, q: np.ndarray, qd: np.ndarray,
                   contact: bool = False) -> Tuple[Optional[Trajectory], CheckResult]:
        # The path first: most rejected draws run the head into the table, and the path check costs
        # two FK batches where timing a movement within the acceleration limit costs a time-optimal
        # pass and a cap search. A speed factor retimes the same samples, so the outcome is the same
        # as timing first and checking everything (``_check``); only a cheaper rejection.
        # A draw that misses the ball shows nothing (the contact rule). The learner's own setting, not
        # the checker's: a resumed version-4 state keeps it off.
        res = self.checker.check_path(self.model.t, q, self.cfg.checker.contact_reach if contact else 0.0)
        if not res.ok:
            return None, res
        traj = self._timed(q, qd, self.speed)
        return traj, self._check(traj, path_checked=True)

    def _check(self, traj: Trajectory, path_checked: bool = False) -> CheckResult:
        res = self.checker.check_timing(traj) if path_checked else self.checker.check(traj)
        slowest = traj.speed if traj.slowest is None else traj.slowest
        if res.ok and slowest < self.cfg.speed.min:
            # Name what binds there (the local policy knows; the v3 policy said "velocity" always).
            why = f"the {traj.limit}" if traj.limit else "the velocity limits"
            return CheckResult(False, f"would need a speed factor of {slowest:.2f}, below the minimum "
                                      f"{self.cfg.speed.min:.2f}, to stay within {why}")
        return res

    @staticmethod
    def _shaped(eps: np.ndarray, Q: Optional[np.ndarray]) -> np.ndarray:
        # Unit draws eps (S, D*K) changed by the aim's Q (D*K, D*K): eps + Q eps per row.
        return eps if Q is None else eps + eps @ Q.T

    def _pair_from_pending(self) -> ProposedPair:
        p = self._pending
        return ProposedPair(p.pair_id, p.weights.copy(), self.trajectories_for(p.weights), p.redraws,
                            p.rejections, p.from_mean)

    def _mirrored_pair(self, chol: np.ndarray, draw: Optional[_AimDraw], redraws: List[int],
                       reasons: List[str]) -> Optional[Tuple[np.ndarray, List[Trajectory]]]:
        # Redraw the whole pair while either movement is rejected, so the pair stays mean +- e. (An
        # independent redraw of one slot would show two unrelated movements, and the preference would no
        # longer say which way along one direction is better. In 720 simulated Group-2 sessions of the
        # previous learner, 74 % of first pairs and 18 % of all pairs needed a redraw.) Counts each
        # rejected candidate in ``redraws`` and its reason in ``reasons``; None when max_redraws + 1
        # pairs were all rejected. With the aim posterior (``draw``), pairs about its centre, the most
        # informative of each batch of candidates first.
        n = self.model.n_weights
        centre = self.mean if draw is None else draw.centre
        queue = np.zeros((0, n))
        for _ in range(self.cfg.proposal.max_redraws + 1):
            if not len(queue):
                queue = self._ordered_draws(draw, n)
            e, queue = queue[:1], queue[1:]
            ws, qs, qds = self.model.sample(centre, chol, np.vstack([e, -e]))
            trajs: List[Trajectory] = []
            for k in range(2):
                traj, res = self._candidate(qs[k], qds[k], contact=True)
                if not res.ok:
                    redraws[k] += 1
                    reasons.append(f"movement {k + 1}: {res.reason}")
                    break
                trajs.append(traj)
            if len(trajs) == 2:
                return ws, trajs
        return None

    def _pair_by_movement(self, chol: np.ndarray, draw: Optional[_AimDraw], redraws: List[int], reasons: List[str],
                          from_mean: List[bool], rng_state: dict) -> Tuple[np.ndarray, List[Trajectory]]:
        # Each slot on its own: its candidate, redrawn independently while rejected, then the mean.
        n = self.model.n_weights
        centre = self.mean if draw is None else draw.centre
        Q = None if draw is None else draw.Q
        if self.cfg.proposal.mirrored:
            e = self._shaped(self.rng.standard_normal((1, n)), Q)
            eps = np.vstack([e, -e])
        else:
            eps = self._shaped(self.rng.standard_normal((2, n)), Q)
        ws, qs, qds = self.model.sample(centre, chol, eps)
        weights = np.empty((2, n))
        trajs: List[Trajectory] = []
        for k in range(2):
            w, q, qd = ws[k], qs[k], qds[k]
            tries = 0
            while True:
                # The contact rule holds for the first half of this slot's budget; the rest checks
                # safety only, so the rule never leaves the participant without a movement (or the
                # session without a pair) that safety alone would have allowed.
                traj, res = self._candidate(q, qd, contact=tries < self.cfg.proposal.max_redraws // 2)
                if res.ok:
                    break
                reasons.append(f"movement {k + 1}: {res.reason}")
                if tries >= self.cfg.proposal.max_redraws:
                    w, traj, res = self._fallback_movement()
                    if traj is None:
                        self.rng.bit_generator.state = rng_state
                        raise ProposalError(
                            f"no safe movement found for movement {k + 1} after {redraws[k]} redraws, and the "
                            f"mean movement fails too: {res.reason}", reasons + [f"mean: {res.reason}"])
                    from_mean[k] = True
                    break
                tries += 1
                redraws[k] += 1
                w1, q1, qd1 = self.model.sample(centre, chol, self._shaped(self.rng.standard_normal((1, n)), Q))
                w, q, qd = w1[0], q1[0], qd1[0]
            weights[k] = w
            trajs.append(traj)
        return weights, trajs

    def _fallback_movement(self) -> Tuple[np.ndarray, Optional[Trajectory], CheckResult]:
        # What a slot shows when its redraw budget ran out: the mean movement; when that fails too (an
        # average of safe movements need not be safe), the kept sample of the highest weight that passes
        # at the current speed (each was shown once), so the session can go on. (weights, trajectory,
        # the mean's check); trajectory None when nothing passes.
        traj = self._timed_now(self.mean)
        res = self._check(traj)
        if res.ok or not len(self.samples):
            return self.mean.copy(), (traj if res.ok else None), res
        weights = pibb.kept_weights(self.rewards, self.kinds, self.cfg.pibb)
        for i in np.argsort(-weights, kind="stable")[:_FALLBACK_SAMPLES]:
            tr = self._timed_now(self.samples[i])
            if self._check(tr).ok:
                return self.samples[i].copy(), tr, res
        return self.mean.copy(), None, res

    def propose_pair(self) -> ProposedPair:
        """The next pair to show, each movement checked. While a pair awaits feedback, the same pair
        (same id and weights) is returned, so a resumed session shows what it showed before.

        With ``proposal.mirrored`` the pair is mean + e and mean - e for one draw e (antithetic). A
        rejected candidate redraws the whole pair (``proposal.redraw: pair``) up to ``max_redraws`` times,
        so that the pair stays mirrored; after that, or with ``redraw: movement`` or unmirrored pairs, a
        rejected movement is redrawn on its own (independently) up to ``max_redraws`` times, and then the
        mean movement is used for that slot if it passes; otherwise :class:`ProposalError` (with the
        reasons) and no change. ``ProposedPair.redraws`` counts every rejected candidate of each movement.
        """
        if self._pending is not None:
            return self._pair_from_pending()
        rng_state = self.rng.bit_generator.state
        chol = self.draw_chol()
        draw = self._aim_draw(chol)
        prop = self.cfg.proposal
        redraws = [0, 0]
        reasons: List[str] = []
        from_mean = [False, False]
        found = self._mirrored_pair(chol, draw, redraws, reasons) if prop.mirrored and prop.redraw == "pair" else None
        if found is not None:
            weights, trajs = found[0].copy(), list(found[1])
        else:
            weights, trajs = self._pair_by_movement(chol, draw, redraws, reasons, from_mean, rng_state)
        self._pending = _Pending(self.next_pair_id, weights, (redraws[0], redraws[1]), tuple(reasons),
                                 (from_mean[0], from_mean[1]), scale=self.exploration_scale(),
                                 launches=self._pair_launches(trajs))
        self.next_pair_id += 1
        return ProposedPair(self._pending.pair_id, weights.copy(), list(trajs), tuple(redraws),
                            tuple(reasons), tuple(from_mean))

    # ----------------------------------------------------------------- feedback
    def _require_pending(self, pair_id: Any) -> _Pending:
        if not _is_int(pair_id):
            raise FeedbackError(f"pair_id must be an integer, got {pair_id!r}")
        if self._pending is None:
            raise FeedbackError(f"no pair is awaiting feedback (pair {pair_id} was not proposed or was "
                                f"already answered)")
        if int(pair_id) != self._pending.pair_id:
            raise FeedbackError(f"pair {pair_id} is not the pair awaiting feedback (that is pair "
                                f"{self._pending.pair_id})")
        return self._pending

    def save_fallback(self, pair_id: int, movement: int) -> None:
        """Mark movement 1 or 2 of the pending pair to be saved as a fallback when its feedback comes
        (the same as ``Feedback.save_fallback``); it counts as a guidance mark on that movement."""
        p = self._require_pending(pair_id)
        if not _is_int(movement) or movement not in (1, 2):
            raise FeedbackError(f"movement must be 1 or 2, got {movement!r}")
        p.save[int(movement) - 1] = True

    def give_feedback(self, pair_id: int, feedback: Feedback) -> UpdateResult:
        """Apply the participant's feedback for the pending pair: one PIBB^2 update.

        Order (docs/learner.md, "PIBB^2, exactly as implemented"): rewards of the pair from the preference and marks; past rewards decayed
        (exemptions: correction samples, and with ``spare_latest_guidance`` the latest guidance sample,
        counting the new pair); the pair appended; normalisation with per-sample eliteness;
        exponentiated, normalised weights; the new mean is their weighted average; the base covariance
        decays. Saved fallbacks are kept.
        """
        p = self._require_pending(pair_id)
        fb = validate_feedback(feedback)
        save = (fb.save_fallback[0] or p.save[0], fb.save_fallback[1] or p.save[1])
        fb = validate_feedback(CheckedFeedback(fb.preference, fb.guidance, fb.correction, save))
        rew, kinds = pair_rewards(fb, self.cfg.pibb)
        past = pibb.decay_past_rewards(self.rewards, self.kinds, kinds, self.cfg.pibb)
        R = np.concatenate([past, rew])
        K = np.concatenate([self.kinds, kinds])
        W = np.vstack([self.samples, p.weights])
        W, R, K, weights, mean = pibb.bounded_update(W, R, K, self.cfg.pibb)
        if not (np.all(np.isfinite(mean)) and np.all(np.isfinite(weights))):
            raise FeedbackError("the update produced non-finite values; nothing was changed")
        ex = self.cfg.exploration
        if ex.shape_rate > 0:
            base = self._sigma0 if self.shape is None else self.shape
            drawn_at = p.scale if p.scale is not None else self.exploration_scale()
            new_shape, new_path = shape.shape_update(base, self.path, mean - self.mean, drawn_at,
                                                     ex.shape_rate, ex.path_rate, self._sigma0, ex.shape_floor)
            try:
                new_chol = np.linalg.cholesky(new_shape)
            except np.linalg.LinAlgError:
                raise FeedbackError("the exploration shape lost positive definiteness; nothing was changed") \
                    from None
        saved = []
        for k in range(2):
            if save[k]:
                self._fallbacks.append(p.weights[k].copy())
                saved.append(len(self._fallbacks) - 1)
        if ex.shape_rate > 0:
            self.shape, self.path, self._shape_chol = new_shape, new_path, new_chol
        self.samples, self.rewards, self.kinds = W, R, K
        self._aim_answer(p, fb.preference)
        self._aim_marked(p, fb)
        self.mean = mean
        self.cov_scale *= self.cfg.pibb.covariance_decay
        self.n_updates += 1
        self._pending = None
        return UpdateResult(p.pair_id, rew.copy(), weights, mean.copy(), int(R.size), tuple(saved))

    # ----------------------------------------------------------------- demonstration and fallback
    def _restart_from(self, w: np.ndarray) -> None:
        # A new start forgets the past, the steps that shaped the exploration included.
        self._aim_shown(w)
        self.mean = w.copy()
        self._reset_shape()
        if self.cfg.pibb.keep_demonstration_sample:
            self.samples = w.reshape(1, -1).copy()
            self.rewards = np.array([self.cfg.pibb.demonstration_reward])
            self.kinds = np.array([Kind.DEMONSTRATION], dtype=np.int64)
        else:
            self.samples = np.zeros((0, self.model.n_weights))
            self.rewards = np.zeros(0)
            self.kinds = np.zeros(0, dtype=np.int64)
        self._pending = None

    def demonstrate(self, t: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Fit a recorded demonstration (t (M,) s, q (M, 6) rad) by ridge regression on normalised time;
        it becomes the new mean and every past sample is forgotten (a pending pair is dropped).

        Refused (FeedbackError, nothing changed) when the recording is malformed or the fitted movement
        fails the safety check. Returns the fitted weights (D*K,).
        """
        w = self.model.fit(t, q)
        res = self._check(self._timed_now(w))
        if not res.ok:
            raise FeedbackError(f"demonstration refused: the fitted movement is not safe to replay: {res.reason}")
        self._restart_from(w)
        return w.copy()

    def load_fallback(self, index: int = -1) -> np.ndarray:
        """Restart from saved fallback ``index`` (default the latest), as a demonstration of its weights.
        Returns those weights (D*K,)."""
        if not self._fallbacks:
            raise FeedbackError("no fallback has been saved yet")
        if not _is_int(index) or not -len(self._fallbacks) <= index < len(self._fallbacks):
            raise FeedbackError(f"fallback index {index!r} out of range (there are {len(self._fallbacks)})")
        w = self._fallbacks[int(index)]
        self._restart_from(w)
        return w.copy()

    # ----------------------------------------------------------------- controls
    def set_exploration(self, level: int) -> None:
        """Exploration level 0..4 (multiplier ``levels[level]`` of the base covariance) for later draws."""
        n = len(self.cfg.exploration.levels)
        if not _is_int(level) or not 0 <= level < n:
            raise FeedbackError(f"exploration level must be an integer 0..{n - 1}, got {level!r}")
        self.exploration = int(level)

    def set_speed(self, factor: float) -> SpeedResult:
        """Execution speed factor in [speed.min, speed.max] for the pending and later movements.

        A movement whose joints would pass their velocity limits slows where they would (policy local),
        is clamped as a whole to the fastest factor they allow (policy clamp; the note says either) or,
        with policy refuse, the call is refused when the pending pair would break a limit.
        """
        lo, hi = self.cfg.speed.min, self.cfg.speed.max
        if isinstance(factor, (bool, np.bool_)) or not isinstance(factor, numbers.Real) \
                or not math.isfinite(float(factor)) or not lo <= float(factor) <= hi:
            raise FeedbackError(f"speed factor must be a number in [{lo}, {hi}], got {factor!r}")
        factor = float(factor)
        applied, notes = factor, []
        if self._pending is not None:
            for k, row in enumerate(self._pending.weights):
                _, q, qd = self.model.trajectory(row)
                traj = self._timed(q, qd, factor)
                res = self._check(traj)
                if not res.ok:
                    raise FeedbackError(f"speed {factor:.2f} refused: movement {k + 1} {res.reason}")
                applied = min(applied, traj.speed)
                if traj.note:
                    notes.append(f"movement {k + 1}: {traj.note}")
        self.speed = factor
        return SpeedResult(applied, factor, "; ".join(notes))

    # ----------------------------------------------------------------- serialisation
    def copy(self) -> "Learner":
        """An independent copy of the whole state (generator included) sharing the immutable config,
        movement model and checker; the copy and the original then evolve alike for alike calls."""
        memo = {id(self.cfg): self.cfg, id(self.model): self.model, id(self.checker): self.checker}
        return copy.deepcopy(self, memo)

    def to_json(self) -> str:
        """The whole state as JSON (versioned). Floats are written with repr, so they read back bit for
        bit; the random generator's state is included."""
        return json.dumps(self.state_dict(), allow_nan=False)

    def state_dict(self) -> dict:
        """The whole state as plain JSON values (what :meth:`to_json` writes), fresh lists and dicts."""
        p = self._pending
        d = {
            "format": STATE_FORMAT, "version": STATE_VERSION,
            "config": self.cfg.to_dict(),
            "n_dof": self.model.n_dof, "n_basis": self.model.n_basis,
            "mean": self.mean.tolist(), "cov_scale": self.cov_scale, "spread_scale": self.spread_scale,
            "spread_damped": None if self.spread_damped is None else self.spread_damped.tolist(),
            "shape": None if self.shape is None else self.shape.tolist(), "path": self.path.tolist(),
            "samples": self.samples.tolist(), "rewards": self.rewards.tolist(),
            "kinds": [int(k) for k in self.kinds],
            "fallbacks": [w.tolist() for w in self._fallbacks],
            "exploration": self.exploration, "speed": self.speed,
            "n_updates": self.n_updates, "next_pair_id": self.next_pair_id,
            "aim": None if self.aim_loglik is None else {
                "v0": self.aim_v0.tolist(), "jac": self.aim_jac.tolist(),
                "evidence": [list(e) for e in self.aim_evidence],
                "best": None if self.aim_best is None else list(self.aim_best)},
            "pending": None if p is None else {
                "pair_id": p.pair_id, "weights": p.weights.tolist(), "redraws": list(p.redraws),
                "rejections": list(p.rejections), "from_mean": list(p.from_mean), "save": list(p.save),
                **({} if p.scale is None else {"scale": p.scale}),
                **({} if p.launches is None else {"launches": [list(x) for x in p.launches]})},
            "rng": self.rng.bit_generator.state,
        }
        return d

    @classmethod
    def from_json(cls, s: str, model: MovementModel, checker: TrajectoryChecker) -> "Learner":
        """Rebuild a learner from :meth:`to_json`; StateError names what is wrong with a bad state."""
        from .state import decode_state  # one job per module: the reader's checks live there
        return decode_state(cls, s, model, checker)

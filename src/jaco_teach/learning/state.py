"""Reading a serialised learner state back (the writer is ``Learner.to_json``), with checks.

Format ``jaco_teach.learner`` version 6 (versions 1-5 are read too, and resume as they drew and timed:
version 5 predates the aim posterior (``aim``, read back as off); version 4 predates the contact rule (``checker.contact_reach``, read back as 0, off); version 3 predates the task-space spread (``spread_scale``, ``exploration.spread``), the bounded
history (``pibb.history``) and the monotone ``local`` speed policy (it reads back as ``local_v3``);
version 2 also ``proposal.redraw``, ``exploration.shape_floor`` and ``pibb.spare_latest_guidance``;
version 1 also ``proposal.mirrored``, the ``local`` speed policy and the adapted shape): a JSON object
with the config, the mean, the base spread and its task-space size, the exploration shape (null = Sigma0) and path, the
kept samples with rewards and kinds, the fallbacks, the controls, the pending pair, the aim posterior's
origin, launch gradient and evidence (null when it is off), and numpy's PCG64 state. Anything missing, mis-shaped or non-finite raises :class:`errors.StateError`.
"""
from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from jaco_teach.config import ConfigError

from .errors import StateError
from .feedback import Kind
from .settings import LearnerConfig
from .spread import damped_shape

_KEYS = {"format", "version", "config", "n_dof", "n_basis", "mean", "cov_scale", "spread_scale", "spread_damped",
         "shape", "path", "samples", "rewards", "kinds", "fallbacks", "exploration", "speed", "n_updates", "next_pair_id", "pending",
         "rng", "aim"}


def _array(v: Any, shape: tuple, what: str) -> np.ndarray:
    try:
        a = np.array(v, dtype=float)
    except (TypeError, ValueError):
        raise StateError(f"learner state: '{what}' is not an array of numbers") from None
    if a.size == 0 and shape[0] == 0:
        a = a.reshape(shape)
    if a.shape != shape:
        raise StateError(f"learner state: '{what}' has shape {a.shape}, expected {shape}")
    if not np.all(np.isfinite(a)):
        raise StateError(f"learner state: '{what}' holds non-finite values")
    return a


def decode_state(cls, s: str, model, checker):
    """A ``cls`` (Learner) instance holding the state serialised in ``s``."""
    try:
        d = json.loads(s)
    except (TypeError, ValueError) as exc:
        raise StateError(f"learner state is not valid JSON: {exc}") from None
    if not isinstance(d, dict) or d.get("format") != "jaco_teach.learner":
        raise StateError("learner state: not a jaco_teach.learner state")
    if d.get("version") not in (1, 2, 3, 4, 5, 6):
        raise StateError(f"learner state: version {d.get('version')!r} is not supported (this reader knows "
                         f"1 to 6)")
    if d["version"] < 6 and isinstance(d.get("config"), dict):
        # Version 5 came before the aim posterior: its pairs were centred on PIBB^2's mean alone.
        conf = dict(d["config"])
        conf["aim"] = {"enabled": False, **dict(conf.get("aim") or {})}
        d["config"] = conf
        d.setdefault("aim", None)
    if d["version"] < 5 and isinstance(d.get("config"), dict):
        # Version 4 came before the contact rule: its draws were never redrawn for missing the ball.
        conf = dict(d["config"])
        conf["checker"] = {"contact_reach": 0.0, **dict(conf.get("checker") or {})}
        d["config"] = conf
    if d["version"] < 4 and isinstance(d.get("config"), dict):
        # Version 3 came before the task-space spread, the bounded history and the monotone local policy.
        conf = dict(d["config"])
        conf["exploration"] = {"spread": "joint", **dict(conf.get("exploration") or {})}
        conf["pibb"] = {"history": "all", **dict(conf.get("pibb") or {})}
        d["config"] = conf
        d.setdefault("spread_scale", 1.0)
        d.setdefault("spread_damped", None)
    if d["version"] < 3 and isinstance(d.get("config"), dict):
        # What an older version did not say it did not do, so a resumed session draws as it drew.
        # Version 2 came before the pair redraw, the shape's floor and the decaying guidance sample.
        conf = dict(d["config"])
        conf["pibb"] = {"spare_latest_guidance": True, **dict(conf.get("pibb") or {})}
        conf["proposal"] = {"redraw": "movement", **dict(conf.get("proposal") or {})}
        conf["exploration"] = {"shape_floor": 0.0, **dict(conf.get("exploration") or {})}
        if d["version"] == 1:
            # Version 1 came before mirrored pairs, the local speed limit and the adapted shape.
            conf["proposal"] = {"mirrored": False, **conf["proposal"]}
            conf["speed"] = {"limit_policy": "clamp", **dict(conf.get("speed") or {})}
            conf["exploration"] = {"shape_rate": 0.0, **conf["exploration"]}
            d.setdefault("shape", None)
            d.setdefault("path", None)
        d["config"] = conf
    if d["version"] < 4 and isinstance(d.get("config"), dict) and isinstance(d["config"].get("speed"), dict) \
            and d["config"]["speed"].get("limit_policy", "local") == "local":
        d["config"] = {**d["config"], "speed": {**d["config"]["speed"], "limit_policy": "local_v3"}}
    missing = _KEYS - set(d)
    if missing:
        raise StateError(f"learner state: missing keys {sorted(missing)}")
    try:
        cfg = LearnerConfig.from_dict(d["config"], where="learner state config")
    except ConfigError as exc:
        raise StateError(str(exc)) from None
    if d["n_dof"] != model.n_dof or d["n_basis"] != model.n_basis or cfg.promp != model.cfg:
        raise StateError(f"learner state: made for a ProMP of {d['n_dof']} joints x {d['n_basis']} basis "
                         f"functions with other parameters than the given model")
    n = model.n_weights
    obj = cls.__new__(cls)
    obj.cfg, obj.model, obj.checker = cfg, model, checker
    obj.mean = _array(d["mean"], (n,), "mean")
    sc = d["spread_scale"]
    if not isinstance(sc, float) or not (math.isfinite(sc) and sc > 0):
        raise StateError("learner state: 'spread_scale' must be a positive float")
    obj.spread_scale, obj.spread = sc, None
    obj.spread_damped = None if d["spread_damped"] is None else _array(d["spread_damped"], (2, n), "spread_damped")
    try:
        obj.chol0 = damped_shape(model.base_chol(cfg.promp.initial_std), obj.spread_damped,
                                 cfg.exploration.contact_keep) * sc
    except np.linalg.LinAlgError:
        raise StateError("learner state: 'spread_damped' gives no positive definite shape") from None
    cov = d["cov_scale"]
    if not isinstance(cov, float) or not (math.isfinite(cov) and cov > 0):
        raise StateError("learner state: 'cov_scale' must be a positive float")
    obj.cov_scale = cov
    obj.shape, obj._shape_chol = None, None
    obj.path = np.zeros(n) if d["path"] is None else _array(d["path"], (n,), "path")
    if d["shape"] is not None:
        obj.shape = _array(d["shape"], (n, n), "shape")
        if not np.array_equal(obj.shape, obj.shape.T):
            raise StateError("learner state: 'shape' is not symmetric")
        try:
            obj._shape_chol = np.linalg.cholesky(obj.shape)
        except np.linalg.LinAlgError:
            raise StateError("learner state: 'shape' is not positive definite") from None
    rewards = d["rewards"]
    m = len(rewards) if isinstance(rewards, list) else -1
    if m < 0:
        raise StateError("learner state: 'rewards' must be a list")
    obj.rewards = _array(rewards, (m,), "rewards")
    obj.samples = _array(d["samples"], (m, n), "samples")
    kinds = d["kinds"]
    valid = {int(k) for k in Kind}
    if not isinstance(kinds, list) or len(kinds) != m or any(type(k) is not int or k not in valid for k in kinds):
        raise StateError(f"learner state: 'kinds' must be {m} integers among {sorted(valid)}")
    obj.kinds = np.array(kinds, dtype=np.int64)
    if not isinstance(d["fallbacks"], list):
        raise StateError("learner state: 'fallbacks' must be a list")
    obj._fallbacks = [_array(w, (n,), f"fallbacks[{i}]") for i, w in enumerate(d["fallbacks"])]
    lv = d["exploration"]
    if type(lv) is not int or not 0 <= lv < len(cfg.exploration.levels):
        raise StateError(f"learner state: exploration level {lv!r} out of range")
    obj.exploration = lv
    sp = d["speed"]
    if not isinstance(sp, (int, float)) or isinstance(sp, bool) or not cfg.speed.min <= sp <= cfg.speed.max:
        raise StateError(f"learner state: speed {sp!r} outside [{cfg.speed.min}, {cfg.speed.max}]")
    obj.speed = float(sp)
    for key in ("n_updates", "next_pair_id"):
        if type(d[key]) is not int or d[key] < 0:
            raise StateError(f"learner state: '{key}' must be a non-negative integer")
    obj.n_updates, obj.next_pair_id = d["n_updates"], d["next_pair_id"]
    obj._pending = None
    p = d["pending"]
    if p is not None:
        from .learner import _Pending
        try:
            obj._pending = _Pending(int(p["pair_id"]), _array(p["weights"], (2, n), "pending.weights"),
                                    tuple(int(x) for x in p["redraws"]), tuple(str(x) for x in p["rejections"]),
                                    tuple(bool(x) for x in p["from_mean"]), [bool(x) for x in p["save"]],
                                    scale=None if p.get("scale") is None else float(p["scale"]),
                                    launches=_launches(p.get("launches")))
            if obj._pending.scale is not None and not (math.isfinite(obj._pending.scale) and obj._pending.scale > 0):
                raise StateError("learner state: pending.scale must be a positive number")
        except (KeyError, TypeError, ValueError) as exc:
            if isinstance(exc, StateError):
                raise
            raise StateError(f"learner state: malformed pending pair: {exc}") from None
        if len(obj._pending.save) != 2 or obj._pending.pair_id >= obj.next_pair_id:
            raise StateError("learner state: malformed pending pair")
    _read_aim(obj, d["aim"], cfg, n)
    if obj._pending is not None and obj._pending.launches is not None and obj.aim_loglik is None:
        raise StateError("learner state: the pending pair has launches but the aim posterior is off")
    try:
        bg = np.random.PCG64()
        bg.state = d["rng"]
    except (TypeError, ValueError, KeyError) as exc:
        raise StateError(f"learner state: bad random generator state: {exc}") from None
    obj.rng = np.random.Generator(bg)
    return obj


def _launches(v: Any):
    # The pending pair's task coordinates for the aim posterior: None, or 2 x (heading, 2 ln speed).
    if v is None:
        return None
    a = _array(v, (2, 2), "pending.launches")
    return ((float(a[0, 0]), float(a[0, 1])), (float(a[1, 0]), float(a[1, 1])))


def _read_aim(obj, v: Any, cfg: LearnerConfig, n: int) -> None:
    # The aim posterior's origin, launch gradient and evidence; the posterior itself is their sum again,
    # in the order they came, so it reads back bit for bit.
    obj.aim_v0, obj.aim_jac, obj.aim_evidence, obj.aim_loglik, obj.aim_best = None, None, [], None, None
    if v is None:
        return
    if not cfg.aim.enabled:
        raise StateError("learner state: it holds an aim posterior, but its config has aim.enabled false")
    if not isinstance(v, dict) or set(v) != {"v0", "jac", "evidence", "best"}:
        raise StateError("learner state: 'aim' must hold exactly 'v0', 'jac', 'evidence' and 'best'")
    if v["best"] is not None:
        b = _array(v["best"], (2,), "aim.best")
        obj.aim_best = (float(b[0]), float(b[1]))
    obj.aim_v0 = _array(v["v0"], (2,), "aim.v0")
    if not np.hypot(*obj.aim_v0) > 0:
        raise StateError("learner state: 'aim.v0' must be a non-zero velocity")
    obj.aim_jac = _array(v["jac"], (2, n), "aim.jac")
    ev = v["evidence"]
    if not isinstance(ev, list):
        raise StateError("learner state: 'aim.evidence' must be a list")
    obj.aim_loglik = np.zeros(cfg.aim.grid ** 2)
    for i, e in enumerate(ev):
        ok = isinstance(e, list) and len(e) in (4, 5) and e[0] in (0, 1) and len(e) == (5 if e[0] == 0 else 4)
        if ok:
            a = _array(e[1:], (len(e) - 1,), f"aim.evidence[{i}]")
            ok = e[0] == 0 or a[2] > 0
        if not ok:
            raise StateError(f"learner state: 'aim.evidence[{i}]' must be [0, 4 numbers] (an answer) or "
                             f"[1, 2 numbers, an SD > 0] (a launch shown good)")
        obj._aim_add((int(e[0]), *a.tolist()))

"""The RViz marker node's parts without ROS: parameters -> :class:`MarkersParams` -> :func:`compose_markers`.

``nodes/markers_node.py`` reads its private parameters through any ``get(name, default)``
(rospy.get_param there, a dict in tests), gets a :class:`MarkerScene` back, and only converts messages:
the teach node's state, its outcomes and ``/joint_states`` go in as plain values, and the marker specs
(``study.markers.MarkerSpec``) the scene returns go out as one latched ``MarkerArray``. What to redraw
when (a new trial clears the ball paths, a new pair redraws the club-head paths from the journal, the
stick-figure arm at most ``arm_rate`` Hz) is decided here, where a test can drive it.
"""
from __future__ import annotations

import logging
import math
import os
import threading
from dataclasses import dataclass, fields
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from jaco_teach.config import check_value, param_number, setting

from . import markers as M
from .settings import StudySettings

log = logging.getLogger(__name__)


def _text(v: Any) -> Any:
    return "" if v is None else v


def _existing_file(v: Any) -> Any:
    if isinstance(v, str) and v and not os.path.isfile(os.path.expanduser(v)):
        raise ValueError("a learner YAML that exists (or empty for config/learner.yaml)")
    return v


@dataclass(frozen=True)
class MarkersParams:
    """What the marker node is told, checked."""

    teach_ns: str = setting("/teach", doc="the teach node's namespace")
    lang: str = setting("", coerce=_text, doc="de | en; empty = the session's language")
    learner_config: str = setting("", coerce=_text, check=_existing_file,
                                  doc="learner YAML (empty = config/learner.yaml); must be the teach node's")
    max_points: int = setting(200, lo=2, hi=100000, coerce=param_number, doc="points per club-head path")
    arm_rate: float = setting(15.0, lo=0, hi=1000, unit="Hz", coerce=param_number,
                              doc="stick-figure arm redraws per second; 0 = no arm")

    @classmethod
    def read(cls, get: Callable[[str, Any], Any]) -> "MarkersParams":
        """Parameters from ``get(name, default)``; ConfigError (a ValueError) naming the parameter and the
        value for a bad one. A non-empty ``lang`` is checked by config/study.yaml's ``session.lang``."""
        values = {}
        for f in fields(cls):
            raw = get(f.name, f.default)
            if f.name == "lang" and raw not in ("", None):
                values[f.name] = check_value(StudySettings, "lang", raw,
                                             "parameter ~lang, checked as config/study.yaml")
            else:
                values[f.name] = check_value(cls, f.name, raw, f"parameter ~{f.name}")
        if not values["teach_ns"].strip() or any(c.isspace() for c in values["teach_ns"]):
            raise ValueError(f"parameter ~teach_ns: got {values['teach_ns']!r}; expected a ROS namespace "
                             "such as /teach (no spaces)")
        return cls(**{**values, "teach_ns": values["teach_ns"].rstrip("/") or "/"})

    @property
    def arm_period(self) -> Optional[float]:
        """Seconds between two stick-figure redraws, None for no arm."""
        return 1.0 / self.arm_rate if self.arm_rate > 0 else None


class MarkerScene:
    """What RViz shows, kept whole: every ``on_*`` returns the specs to publish now, i.e. this update's
    deletions followed by every marker currently shown (the topic is latched and a latch keeps only the
    last message, so each message carries the whole picture; a RViz started later sees everything).

    ``parts``: the learner's parts (``task.learner_factory.Parts``: model, arm, task) that turn a pair's
    weights into club-head paths. Thread-safe: rospy calls the callbacks from several threads.
    """

    def __init__(self, parts: Any, params: MarkersParams) -> None:
        self.parts = parts
        self.params = params
        self.joint_names: Tuple[str, ...] = tuple(parts.arm.joint_names)
        self._lock = threading.RLock()
        self._current: Dict[Tuple[str, int], M.MarkerSpec] = {}
        self._tail: Optional[M.JournalTail] = None
        self._session_lang = "de"
        self._pair_id = -1
        self._trial = -1
        self._paths: List[Optional[Any]] = [None, None]
        self._last_arm = -math.inf
        self._warned_pair: Optional[int] = None

    def lang(self) -> str:
        """The markers' language: the parameter's, else the session's (an unknown one reads as English)."""
        lang = self.params.lang or self._session_lang
        return lang if lang in ("de", "en") else "en"

    def start(self) -> List[M.MarkerSpec]:
        """The table, hole and ball: the first message."""
        return self._merge(M.scene_markers(self.parts.task))

    def on_state(self, trial: int, n_trials: int, phase: str, playing: int, pair_id: int,
                 journal_path: str = "", lang: str = "") -> List[M.MarkerSpec]:
        """A teach-node state (jaco_teach/SessionState's fields): the trial text; a new trial clears the
        ball paths; a new pair draws its two club-head paths once its weights are in the journal."""
        with self._lock:
            if lang:
                self._session_lang = lang
            task = self.parts.task
            specs = [M.trial_text(int(trial), int(n_trials), phase, int(playing), task, self.lang())]
            if journal_path and (self._tail is None or self._tail.path != journal_path):
                self._tail = M.JournalTail(journal_path)
            if int(trial) != self._trial:
                self._trial = int(trial)
                specs += M.clear_ball_paths()
            if int(pair_id) != self._pair_id:
                self._new_pair(int(pair_id))
            specs += M.pair_markers(self._paths, int(playing), self.lang())
            return self._merge(specs)

    def _new_pair(self, pair_id: int) -> None:
        self._paths = [None, None]
        if pair_id < 0:
            self._pair_id = -1
            return
        w = self._tail.weights(pair_id) if self._tail is not None else None
        if w is None:           # not journaled yet: tried again with the next state
            return
        p = self.parts
        try:
            self._paths = [M.club_head_path(w[k], p.model, p.arm, p.task.club_head, self.params.max_points)
                           for k in (0, 1)]
            self._pair_id = pair_id
        except ValueError as exc:
            if self._warned_pair != pair_id:        # once per pair, not with every state
                self._warned_pair = pair_id
                log.warning("pair %d: %s", pair_id, exc)

    def on_joints(self, names: Sequence[str], positions: Sequence[float], now: float) -> List[M.MarkerSpec]:
        """A joint state (names, rad) at ``now`` s: the stick-figure arm, at most every ``arm_period`` s;
        [] when it is not time yet, the arm is off, a joint is missing or a value is not finite."""
        period = self.params.arm_period
        if period is None:
            return []
        with self._lock:
            if now - self._last_arm < period:
                return []
            index = {n: i for i, n in enumerate(names)}
            if not all(n in index for n in self.joint_names):
                return []
            q = [positions[index[n]] for n in self.joint_names]
            try:
                specs = M.arm_markers(q, self.parts.arm, self.parts.task.club_head)
            except ValueError:
                return []
            self._last_arm = now
            return self._merge(specs)

    def on_outcome(self, known: bool, movement: int, rest: Tuple[float, float], hit: bool) -> List[M.MarkerSpec]:
        """A judged execution: the ball's path to ``rest`` (x, y) m; [] when unknown, not finite, or not
        movement 1 or 2."""
        if not known or movement not in (1, 2) or not all(math.isfinite(v) for v in rest):
            return []
        with self._lock:
            return self._merge(M.ball_path_markers(int(movement), (float(rest[0]), float(rest[1])), bool(hit),
                                                   self.parts.task, self.lang()))

    def _merge(self, specs: Sequence[M.MarkerSpec]) -> List[M.MarkerSpec]:
        deletes = []
        for s in specs:
            if s.kind == "delete":
                if self._current.pop((s.ns, s.id), None) is not None:
                    deletes.append(s)
            else:
                self._current[(s.ns, s.id)] = s
        return deletes + list(self._current.values())


def compose_markers(p: MarkersParams) -> MarkerScene:
    """The scene for ``p``: the learner's parts from ``p.learner_config`` (the shipped ones when empty).
    Raises ConfigError naming the file and key for a bad learner YAML."""
    from jaco_teach.task.learner_factory import default_parts, make_parts
    if p.learner_config:
        from jaco_teach.learning.settings import load_learner_config
        from jaco_teach.robot.model import ArmModel
        from jaco_teach.task.settings import load_task_config
        parts = make_parts(load_learner_config(os.path.expanduser(p.learner_config)), load_task_config(),
                           ArmModel.default())
    else:
        parts = default_parts()
    return MarkerScene(parts, p)

"""What RViz shows of a session, as plain data: the two proposed club-head paths, the ball, the hole,
the ball's path after each execution, and the trial as text. No ROS here; ``nodes/markers_node.py``
turns each :class:`MarkerSpec` into a ``visualization_msgs/Marker``.

Frame: every marker is in the arm's base frame ``j2n6s300_link_base`` (metres), the frame of
config/task.yaml and of robot_state_publisher's TF tree. Club-head paths are the forward kinematics
(``robot.model.ArmModel.point_batch``) of the pair's mean trajectories at speed 1 (a speed factor
retimes a movement without changing its path), at the club head point of config/task.yaml.

Colours: movement 1 blue, movement 2 orange (Okabe-Ito, told apart with every common colour-vision
deficiency; the participant GUI labels the panels "Bewegung 1" and "Bewegung 2"); the movement being
shown is drawn wider and opaque, the other one thinner and translucent.

:class:`JournalTail` reads the weights of proposed pairs from the session's journal as it grows (the
teach node publishes the pair's id in its state but not its weights).
"""
from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

__all__ = ["FRAME", "MOVEMENT_COLOURS", "ARM_LINKS", "MarkerSpec", "club_head_path", "arm_points",
           "arm_markers", "scene_markers", "pair_markers", "ball_path_markers", "trial_text", "clear_ball_paths",
           "JournalTail"]

FRAME = "j2n6s300_link_base"

MOVEMENT_COLOURS = {1: (0.0, 0.447, 0.698), 2: (0.902, 0.624, 0.0)}
"""RGB 0..1 of movement 1 (Okabe-Ito blue) and movement 2 (Okabe-Ito orange)."""

_WORDS = {"de": {"trial": "Durchgang {k} von {n}", "movement": "Bewegung {m}", "playing": "Bewegung {m} läuft",
                 "hit": "Treffer", "miss": "daneben", "idle": "nicht gestartet", "finished": "beendet",
                 "paused": "pausiert", "waiting": "wartet auf Rückmeldung"},
          "en": {"trial": "Trial {k} of {n}", "movement": "Movement {m}", "playing": "movement {m} playing",
                 "hit": "hit", "miss": "miss", "idle": "not started", "finished": "finished",
                 "paused": "paused", "waiting": "awaiting feedback"}}


@dataclass(frozen=True)
class MarkerSpec:
    """One RViz marker. ``kind``: line_strip | sphere | cylinder | cube | text | delete (removes ns, id);
    ``points``: (N, 3) m for line strips; ``position``: (3,) m of the centre (sphere, cylinder, cube,
    text); ``scale``: (3,) m (line strips: x = line width; text: z = letter height);
    ``colour``: RGBA 0..1. ``ns`` and ``id`` identify the marker; a new one with the same pair
    replaces the old in RViz."""
    ns: str
    id: int
    kind: str
    points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    position: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    scale: Tuple[float, float, float] = (0.01, 0.01, 0.01)
    colour: Tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    text: str = ""
    frame: str = FRAME


ARM_LINKS = ("j2n6s300_link_base", "j2n6s300_link_1", "j2n6s300_link_2", "j2n6s300_link_3", "j2n6s300_link_4",
             "j2n6s300_link_5", "j2n6s300_link_6", "j2n6s300_end_effector")
"""The frames the stick-figure arm joins, base to end effector (urdf/j2n6s300.urdf)."""


def _words(lang: str) -> Dict[str, str]:
    return _WORDS.get(lang, _WORDS["en"])


def club_head_path(weights: np.ndarray, model, arm, club_head: Sequence[float], max_points: int = 200) -> np.ndarray:
    """Club-head positions (M, 3) m in the base frame along the mean trajectory of ProMP ``weights``
    (D*K,) of ``model`` (learning.promp.MovementModel), by the FK of ``arm`` (robot.model.ArmModel) at
    ``club_head`` (3,) m in the end-effector frame; evenly subsampled to at most ``max_points``."""
    w = np.asarray(weights, float).reshape(-1)
    if w.size != model.n_weights or not np.isfinite(w).all():
        raise ValueError(f"weights must be {model.n_weights} finite numbers, got {w.size}")
    _, q, _ = model.trajectory(w)
    head = np.asarray(arm.point_batch(np.ascontiguousarray(q, float), np.asarray(club_head, float)))
    if head.shape[0] > max_points:
        idx = np.unique(np.round(np.linspace(0, head.shape[0] - 1, max_points)).astype(int))
        head = head[idx]
    return head


def arm_points(q: Sequence[float], arm, club_head: Sequence[float]) -> np.ndarray:
    """(len(ARM_LINKS) + 1, 3) m: the origins of :data:`ARM_LINKS` for joints ``q`` (6,) rad, then the
    club head (3,) m in the end-effector frame, all in the base frame."""
    q = np.asarray(q, float)
    if q.shape != (6,) or not np.isfinite(q).all():
        raise ValueError(f"joints must be 6 finite angles, got shape {q.shape}")
    # the base link is the kinematic chain's root: its origin is the frame's
    pts = [np.zeros(3)] + [np.asarray(arm.fk(q, link))[:3, 3] for link in ARM_LINKS[1:]]
    pts.append(np.asarray(arm.point_batch(q[None, :], np.asarray(club_head, float)))[0])
    return np.vstack(pts)


def arm_markers(q: Sequence[float], arm, club_head: Sequence[float]) -> List[MarkerSpec]:
    """A stick figure of the arm at ``q``: a grey line through the joint frames, a sphere at each, and
    the putter from the end effector to the club head (the shipped URDF has no visual geometry, so
    RViz's RobotModel alone draws nothing)."""
    pts = arm_points(q, arm, club_head)
    out = [MarkerSpec("arm", 0, "line_strip", points=pts[:-1], scale=(0.045, 0.0, 0.0), colour=(0.62, 0.64, 0.68, 1.0)),
           MarkerSpec("arm", 1, "line_strip", points=pts[-2:], scale=(0.015, 0.0, 0.0), colour=(0.85, 0.85, 0.88, 1.0))]
    out += [MarkerSpec("arm_joint", i, "sphere", position=tuple(float(v) for v in p), scale=(0.06, 0.06, 0.06),
                       colour=(0.3, 0.32, 0.36, 1.0)) for i, p in enumerate(pts[1:-1])]
    head = pts[-1]
    out.append(MarkerSpec("arm_joint", len(pts), "sphere", position=tuple(float(v) for v in head),
                          scale=(0.035, 0.035, 0.035), colour=(0.85, 0.85, 0.88, 1.0)))
    return out


def scene_markers(task) -> List[MarkerSpec]:
    """The table surface, the hole and the ball where it is placed (``task``: task.settings.TaskConfig)."""
    xmin, xmax, ymin, ymax = task.table_extent
    z = float(task.table_z)
    r = float(task.ball_radius)
    return [
        MarkerSpec("table", 0, "cube", position=((xmin + xmax) / 2, (ymin + ymax) / 2, z - 0.005),
                   scale=(xmax - xmin, ymax - ymin, 0.01), colour=(0.16, 0.45, 0.25, 0.55)),
        MarkerSpec("hole", 0, "cylinder", position=(task.hole[0], task.hole[1], z + 0.001),
                   scale=(2 * task.hole_radius, 2 * task.hole_radius, 0.004), colour=(0.05, 0.05, 0.05, 1.0)),
        MarkerSpec("ball", 0, "sphere", position=(task.ball[0], task.ball[1], z + r),
                   scale=(2 * r, 2 * r, 2 * r), colour=(0.97, 0.97, 0.97, 1.0)),
    ]


def pair_markers(paths: Sequence[Optional[np.ndarray]], playing: int = 0, lang: str = "de") -> List[MarkerSpec]:
    """Line strips of the two club-head paths ((M, 3) m each, None for an unknown one) in the movement
    colours, with a label at each path's end; ``playing``: the movement being shown (0 = none)."""
    out = []
    w = _words(lang)
    for m, path in enumerate(paths, 1):
        if path is None or len(path) < 2:
            out += [MarkerSpec("club_path", m, "delete"), MarkerSpec("club_label", m, "delete")]
            continue
        rgb = MOVEMENT_COLOURS[m]
        active = playing in (0, m)
        width = 0.012 if playing == m else (0.007 if active else 0.004)
        alpha = 1.0 if active else 0.35
        pts = np.asarray(path, float)
        out.append(MarkerSpec("club_path", m, "line_strip", points=pts, scale=(width, 0.0, 0.0), colour=(*rgb, alpha)))
        end = pts[-1]
        out.append(MarkerSpec("club_label", m, "text", position=(end[0], end[1], end[2] + 0.05),
                              scale=(0.0, 0.0, 0.05), colour=(*rgb, 1.0), text=w["movement"].format(m=m)))
    return out


def ball_path_markers(movement: int, rest: Tuple[float, float], hit: bool, task, lang: str = "de") -> List[MarkerSpec]:
    """The ball's straight roll from where it lay to where it stopped (``rest`` (x, y) m; the hole for a
    hit), in the colour of ``movement`` (1|2), with its result at the end. Raises ValueError on a rest
    that is not two finite numbers."""
    x, y = (float(v) for v in rest)
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"rest must be two finite numbers, got {rest!r}")
    z = float(task.table_z) + float(task.ball_radius)
    rgb = MOVEMENT_COLOURS[movement]
    pts = np.array([[task.ball[0], task.ball[1], z], [x, y, z]])
    w = _words(lang)
    return [MarkerSpec("ball_path", movement, "line_strip", points=pts, scale=(0.008, 0.0, 0.0), colour=(*rgb, 0.9)),
            MarkerSpec("ball_rest", movement, "sphere", position=(x, y, z),
                       scale=(2 * task.ball_radius,) * 3, colour=(*rgb, 0.9)),
            MarkerSpec("ball_label", movement, "text", position=(x, y, z + 0.06), scale=(0.0, 0.0, 0.045),
                       colour=(*rgb, 1.0), text=f"{w['movement'].format(m=movement)}: {w['hit' if hit else 'miss']}")]


def clear_ball_paths() -> List[MarkerSpec]:
    """Markers that remove both ball paths (a new pair is shown)."""
    return [MarkerSpec(ns, m, "delete") for ns in ("ball_path", "ball_rest", "ball_label") for m in (1, 2)]


def trial_text(trial: int, n_trials: int, phase: str, playing: int, task, lang: str = "de") -> MarkerSpec:
    """The trial and what is happening, above the middle of the table (``phase``: SessionState phase)."""
    w = _words(lang)
    if trial < 1:
        line = w["idle"] if phase == "idle" else phase
    else:
        what = {"finished": w["finished"], "paused": w["paused"], "awaiting_feedback": w["waiting"]}.get(phase, "")
        if playing in (1, 2):
            what = w["playing"].format(m=playing)
        line = w["trial"].format(k=trial, n=n_trials) + (f" · {what}" if what else "")
    mid = ((task.ball[0] + task.hole[0]) / 2, (task.ball[1] + task.hole[1]) / 2, float(task.table_z) + 0.75)
    return MarkerSpec("trial", 0, "text", position=mid,
                      scale=(0.0, 0.0, 0.08), colour=(1.0, 1.0, 1.0, 1.0), text=line)


class JournalTail:
    """The weights of every ``pair_proposed`` in a growing journal (docs/contracts.md), read
    incrementally: :meth:`weights` parses only the complete lines added since the last call.

    Tolerant by design (it only draws pictures): a line that is not a JSON object, or a pair whose
    weights are not a 2 x n array of finite numbers, is skipped and counted in ``skipped``.
    """

    def __init__(self, path: str) -> None:
        self.path = str(path)
        self.offset = 0
        self.pairs: Dict[int, np.ndarray] = {}
        self.skipped = 0
        self._partial = b""

    def _read_new(self) -> None:
        try:
            size = os.path.getsize(self.path)
            if size < self.offset:          # the journal was replaced: start again
                self.offset, self._partial, self.pairs = 0, b"", {}
            with open(self.path, "rb") as fh:
                fh.seek(self.offset)
                data = fh.read()
        except OSError:
            return
        self.offset += len(data)
        chunk = self._partial + data
        lines = chunk.split(b"\n")
        self._partial = lines.pop()         # an incomplete last line waits for its newline
        for raw in lines:
            if b'"pair_proposed"' not in raw:
                continue
            try:
                ev = json.loads(raw.decode("utf-8"))
                w = np.asarray(ev["weights"], float)
                pid = int(ev["pair_id"])
            except (ValueError, KeyError, TypeError, RecursionError, UnicodeDecodeError):
                self.skipped += 1
                continue
            if ev.get("type") != "pair_proposed" or w.ndim != 2 or w.shape[0] != 2 or not np.isfinite(w).all():
                self.skipped += 1
                continue
            self.pairs[pid] = w

    def weights(self, pair_id: int) -> Optional[np.ndarray]:
        """(2, D*K) weights of pair ``pair_id``, or None if the journal does not hold it (yet)."""
        if pair_id not in self.pairs:
            self._read_new()
        return self.pairs.get(pair_id)

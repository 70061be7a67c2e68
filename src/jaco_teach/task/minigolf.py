"""The minigolf world (docs/learner.md, "The minigolf world"): pure, deterministic physics of one putt.

Frames and units: the robot's base frame, metres, seconds. The table is the plane z = ``table_z``;
ball and hole lie on it. The club head is a point fixed in the end-effector frame; its path comes in as
positions (N, 3) at times (N,). Contact is the first time the head comes within ``contact_radius`` of
the ball's centre; the ball then leaves with the head's horizontal velocity times ``restitution`` and
rolls straight, slowing at the constant ``deceleration`` (rolling friction), until it stops, leaves the
table, or drops into the hole. It drops when its path passes over the hole (centre within
``hole_radius`` of the hole's centre) slower than ``capture_speed``; faster, it rolls over the cup.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from .settings import TaskConfig


@dataclass(frozen=True)
class Roll:
    """Result of the ball's roll after contact.

    ``hit``: dropped into the hole. ``closest``: smallest distance of the ball's centre to the hole's
    centre along its path, m (0 for a hit). ``rest``: where it stopped, (x, y) m (the hole's centre for a
    hit, the table's edge when it rolled off). ``entry_speed``: speed over the cup's rim, m/s (None when
    the path never passes over the hole).
    """

    hit: bool
    closest: float
    rest: Tuple[float, float]
    travel: float
    entry_speed: Optional[float]
    off_table: bool


@dataclass(frozen=True)
class Outcome:
    """The result of one executed movement on the minigolf table: the one shape the physics, the
    session (study.interface re-exports it), the GUI and the simulated participants share.

    ``hit``: the ball dropped into the hole. ``distance``: the smallest distance of the ball's centre
    to the hole's centre along its path, m (0 for a hit; None when only marked by hand). ``rest``: where
    the ball stopped, (x, y) m in the base frame (None when unknown). ``source``: who judged it, "sim"
    (the minigolf model) or "experimenter" (a hand mark). ``contact``: the club head touched the ball
    (None when unknown).

    What only the physics knows (None / False from a hand mark or over ROS, where the message carries
    the fields above): ``contact_time`` s from the trajectory's start, ``launch_velocity`` (vx, vy) m/s
    of the ball, ``rest_distance`` m from the rest to the hole's centre, ``off_table`` (it rolled off)
    and ``entry_speed`` m/s over the cup's rim (None when its path never passed over the hole). A ball
    never touched rests where it was placed.
    """

    hit: bool
    distance: Optional[float] = None
    rest: Optional[Tuple[float, float]] = None
    source: str = "sim"   # sim | experimenter
    contact: Optional[bool] = None
    contact_time: Optional[float] = None
    launch_velocity: Optional[Tuple[float, float]] = None
    rest_distance: Optional[float] = None
    off_table: bool = False
    entry_speed: Optional[float] = None

    @property
    def closest(self) -> Optional[float]:
        """``distance`` under the physics' name: the closest approach of the ball to the hole, m."""
        return self.distance

    def to_dict(self) -> dict:
        """JSON-able dict of the physics' result (the simulated study's journal ``outcome``; the
        session journals hit, distance, rest and contact of it)."""
        return {"hit": self.hit, "distance": self.distance,
                "rest": list(self.rest) if self.rest is not None else None,
                "rest_distance": self.rest_distance, "contact": self.contact,
                "contact_time": self.contact_time,
                "launch_velocity": list(self.launch_velocity) if self.launch_velocity is not None else None,
                "off_table": self.off_table, "entry_speed": self.entry_speed}


def stop_distance(speed: float, deceleration: float) -> float:
    """Distance (m) a ball rolling at ``speed`` (m/s) covers before stopping: v^2 / (2 a)."""
    return speed * speed / (2.0 * deceleration)


def _edge_distance(start: np.ndarray, u: np.ndarray, extent: Tuple[float, float, float, float]) -> float:
    # Ray-box distance to the table's edge (start is on the table).
    xmin, xmax, ymin, ymax = extent
    s = math.inf
    for k, (lo, hi) in enumerate(((xmin, xmax), (ymin, ymax))):
        if u[k] > 0:
            s = min(s, (hi - start[k]) / u[k])
        elif u[k] < 0:
            s = min(s, (lo - start[k]) / u[k])
    return max(s, 0.0)


def roll(start: np.ndarray, velocity: np.ndarray, task: TaskConfig) -> Roll:
    """Roll a ball from ``start`` (2,) m with launch ``velocity`` (2,) m/s; see the module docstring."""
    start = np.asarray(start, dtype=float)
    velocity = np.asarray(velocity, dtype=float)
    hole = np.asarray(task.hole, dtype=float)
    v0 = float(np.hypot(*velocity))
    if not v0 > 0.0:
        d = float(np.hypot(*(hole - start)))
        return Roll(False, d, (float(start[0]), float(start[1])), 0.0, None, False)
    u = velocity / v0
    length = stop_distance(v0, task.deceleration)
    edge = _edge_distance(start, u, task.table_extent)
    off_table = edge < length
    travel = min(length, edge)
    h = hole - start
    along = float(h @ u)
    perp = float(abs(h[0] * u[1] - h[1] * u[0]))
    entry_speed = None
    if perp <= task.hole_radius:
        s_in = max(along - math.sqrt(task.hole_radius ** 2 - perp ** 2), 0.0)
        if s_in <= travel:
            entry_speed = math.sqrt(max(v0 * v0 - 2.0 * task.deceleration * s_in, 0.0))
            if entry_speed <= task.capture_speed:
                return Roll(True, 0.0, (float(hole[0]), float(hole[1])), s_in, entry_speed, False)
    s_close = min(max(along, 0.0), travel)
    closest = float(np.hypot(*(h - u * s_close)))
    rest = start + u * travel
    return Roll(False, closest, (float(rest[0]), float(rest[1])), travel, entry_speed, off_table)


def first_contact(t: np.ndarray, head: np.ndarray, ball_centre: np.ndarray,
                  radius: float) -> Optional[Tuple[float, np.ndarray]]:
    """First time the head path comes within ``radius`` (m) of ``ball_centre`` (3,) m.

    ``t`` (N,) s, ``head`` (N, 3) m, linear between samples. Returns (time s, head velocity (3,) m/s on
    the segment of contact) or None. A head that starts within the radius touches at t[0].
    """
    t = np.asarray(t, dtype=float)
    head = np.asarray(head, dtype=float)
    if head.shape[0] < 2:
        return None
    a = head[:-1] - ball_centre          # segment starts relative to the ball
    d = head[1:] - head[:-1]            # segment vectors
    dd = np.einsum("ij,ij->i", d, d)
    ad = np.einsum("ij,ij->i", a, d)
    aa = np.einsum("ij,ij->i", a, a)
    tau = np.where(dd > 0, np.clip(-ad / np.where(dd > 0, dd, 1.0), 0.0, 1.0), 0.0)
    closest2 = aa + 2 * tau * ad + tau * tau * dd
    r2 = radius * radius
    idx = np.flatnonzero(closest2 <= r2)
    if idx.size == 0:
        return None
    i = int(idx[0])
    dt = t[i + 1] - t[i]
    vel = d[i] / dt if dt > 0 else np.zeros(3)
    if aa[i] <= r2:
        frac = 0.0
    else:
        # |a + s d|^2 = r^2, smallest root in [0, 1]
        disc = max(ad[i] * ad[i] - dd[i] * (aa[i] - r2), 0.0)
        frac = float(np.clip((-ad[i] - math.sqrt(disc)) / dd[i], 0.0, 1.0))
    return float(t[i] + frac * dt), vel


def simulate_putt(t: np.ndarray, head: np.ndarray, task: TaskConfig) -> Outcome:
    """Outcome of a club-head path ``head`` (N, 3) m at times ``t`` (N,) s over the task's table."""
    ball = np.asarray(task.ball, dtype=float)
    hole = np.asarray(task.hole, dtype=float)
    centre = np.array([ball[0], ball[1], task.table_z + task.ball_radius])
    contact = first_contact(t, head, centre, task.contact_radius)
    if contact is None:
        d = float(np.hypot(*(hole - ball)))
        return Outcome(hit=False, distance=d, rest=(float(ball[0]), float(ball[1])), source="sim", contact=False,
                       contact_time=None, launch_velocity=(0.0, 0.0), rest_distance=d, off_table=False,
                       entry_speed=None)
    tc, vel = contact
    launch = task.restitution * vel[:2]
    r = roll(ball, launch, task)
    rest_distance = float(np.hypot(r.rest[0] - hole[0], r.rest[1] - hole[1]))
    return Outcome(hit=r.hit, distance=r.closest, rest=r.rest, source="sim", contact=True, contact_time=tc,
                   launch_velocity=(float(launch[0]), float(launch[1])), rest_distance=rest_distance,
                   off_table=r.off_table, entry_speed=r.entry_speed)

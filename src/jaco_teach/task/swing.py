"""Building a putting swing for a world: a club-head stroke through the ball, solved for the joints.

The stroke is designed in the base frame (metres, seconds, radians) and turned into joint waypoints by
inverse kinematics, as the shipped swing of config/task.yaml was made by hand:

- the head's reference point runs along the straight line through the ball's centre in the aim
  direction ``heading`` (rad, from the base x axis), from ``length / 2`` behind the ball to
  ``length / 2`` beyond it, on a shallow arc z = ball centre + ``arc`` * s^2 (s the signed distance
  from the ball along the line), so it is lowest, and level, where it meets the ball;
- at the ball the shaft (the end-effector z axis, from the hand to the head) leans by ``lean`` (rad)
  from the vertical in the plane across the stroke, the hands towards the robot's base; along the
  stroke the arm takes the smallest joint steps that keep the head on its path (minimum-norm
  Gauss-Newton from the previous waypoint), so the shaft swings as the joints make it;
- the head moves along the line with a minimum-jerk profile over the whole ``duration`` (at rest at both
  ends), so it meets the ball at its fastest, about 1.875 * length / duration.

Joint 6 turns the end effector about the shaft, which moves neither the head nor the shaft; it stays at
the seed's value. :func:`stroke_waypoints` returns the joint waypoints; the learner fits them into its
initial ProMP mean (``MovementModel.fit_waypoints``). Pure functions of their arguments.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np

# The shipped swing's configuration where its head is at the ball (config/task.yaml, ball at bearing
# -90 deg, 0.6 m from the base): the seed from which every stroke is solved.
TEMPLATE_CONTACT = (4.919, 3.4841, 1.1372, 2.9807, -0.373, 0.0)
TEMPLATE_BEARING = -math.pi / 2


class SwingError(ValueError):
    """No stroke of this design exists for the geometry (IK fails or leaves the joint limits)."""


@dataclass(frozen=True)
class StrokeDesign:
    """The stroke's shape constants (config/worlds.yaml ``swing``): ``arc`` 1/m, ``lean`` rad,
    ``n_waypoints`` along the movement."""

    arc: float = 0.5
    lean: float = math.radians(30.0)
    n_waypoints: int = 31


def min_jerk(tau: np.ndarray) -> np.ndarray:
    """Minimum-jerk progress 10 tau^3 - 15 tau^4 + 6 tau^5 for tau (any shape) in [0, 1]."""
    tau = np.asarray(tau, dtype=float)
    return tau ** 3 * (10.0 - 15.0 * tau + 6.0 * tau * tau)


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _pose_error(arm, q: np.ndarray, club: np.ndarray, head: np.ndarray, shaft: np.ndarray):
    # Residual (6,) of head position and shaft direction, and its Jacobian (6, 5) in joints 1-5.
    T = np.asarray(arm.fk(q))
    R = T[:3, :3]
    r = R @ club
    z = R[:, 2]
    J = np.asarray(arm.jacobian(q))
    jh = J[:3] - _skew(r) @ J[3:]
    jz = -_skew(z) @ J[3:]
    e = np.concatenate([T[:3, 3] + r - head, z - shaft])
    return e, np.vstack([jh, jz])[:, :5]


def solve_pose(arm, q0: np.ndarray, club: np.ndarray, head: np.ndarray, shaft: Optional[np.ndarray],
               tol: float = 1e-8, max_iter: int = 50) -> Tuple[np.ndarray, bool]:
    """Joints (6,) rad near ``q0`` putting the point ``club`` (3,) m of the end-effector frame at
    ``head`` (3,) m with the end-effector z axis along the unit ``shaft`` (3,) (None: any direction; the
    smallest joint change then, as a minimum-norm step); damped Gauss-Newton on joints 1-5 (joint 6
    kept). Returns (q, converged to ``tol`` m / rad)."""
    q = np.array(q0, dtype=float)
    rows = slice(0, 6) if shaft is not None else slice(0, 3)
    for _ in range(max_iter):
        e, J = _pose_error(arm, q, club, head, np.zeros(3) if shaft is None else shaft)
        e, J = e[rows], J[rows]
        if float(np.linalg.norm(e)) < tol:
            return q, True
        lam = 1e-6
        dq = J.T @ np.linalg.solve(J @ J.T + lam * np.eye(J.shape[0]), -e)
        step = float(np.abs(dq).max())
        if step > 0.2:                       # keep each step local, so the solution stays on its branch
            dq *= 0.2 / step
        q[:5] += dq
    e, _ = _pose_error(arm, q, club, head, np.zeros(3) if shaft is None else shaft)
    return q, bool(np.linalg.norm(e[rows]) < tol)


def stroke_head(s: float, ball_centre: np.ndarray, heading: float, design: StrokeDesign) -> np.ndarray:
    """Head position (3,) m at signed distance ``s`` (m) along the stroke aimed at ``heading`` rad."""
    u = np.array([math.cos(heading), math.sin(heading), 0.0])
    return ball_centre + u * s + np.array([0.0, 0.0, design.arc * s * s])


def shaft_at_ball(ball_centre: np.ndarray, heading: float, design: StrokeDesign) -> np.ndarray:
    """Unit shaft direction (3,) at the ball: down, leaning ``design.lean`` across the stroke so that the
    hands are on the base's side."""
    n = np.array([math.sin(heading), -math.cos(heading), 0.0])
    if n[:2] @ ball_centre[:2] < 0:        # n points away from the base
        n = -n
    d = np.array([0.0, 0.0, -1.0]) + math.tan(design.lean) * n
    return d / np.linalg.norm(d)


def stroke_waypoints(arm, ball_centre: Sequence[float], shaft: float, heading: float, length: float,
                     duration: float, design: StrokeDesign = StrokeDesign(),
                     seed: Optional[Sequence[float]] = None) -> Tuple[np.ndarray, np.ndarray]:
    """Waypoint times (M,) s and joints (M, 6) rad of the stroke (module docstring) through
    ``ball_centre`` (3,) m, with the club head ``shaft`` m along the end-effector z axis, aimed at
    ``heading`` rad, ``length`` m long, over ``duration`` s. Raises :class:`SwingError` when the IK
    does not converge or a joint leaves its limits."""
    ball_centre = np.asarray(ball_centre, dtype=float)
    club = np.array([0.0, 0.0, float(shaft)])
    if seed is None:
        bearing = math.atan2(ball_centre[1], ball_centre[0])
        seed = np.array(TEMPLATE_CONTACT)
        seed[0] -= bearing - TEMPLATE_BEARING           # joint 1 turns about the base's -z axis
    q = np.asarray(seed, dtype=float).copy()
    # From the seed's own pose to the pose at the ball in small steps, so the solution stays on the
    # seed's branch (elbow up, wrist as in the shipped swing).
    T = np.asarray(arm.fk(q))
    h0, z0 = T[:3, 3] + T[:3, :3] @ club, T[:3, 2]
    h1, z1 = stroke_head(0.0, ball_centre, heading, design), shaft_at_ball(ball_centre, heading, design)
    for lam in np.linspace(0.05, 1.0, 20):
        z = (1 - lam) * z0 + lam * z1
        q, ok = solve_pose(arm, q, club, (1 - lam) * h0 + lam * h1, z / np.linalg.norm(z))
    if not ok:
        raise SwingError("no arm pose puts the club head at the ball with this shaft and aim")
    times = np.linspace(0.0, float(duration), design.n_waypoints)
    s_all = length * (min_jerk(times / duration) - 0.5)
    joints = np.empty((times.size, 6))
    mid = int(np.searchsorted(s_all, 0.0))
    for order in (range(mid, times.size), range(mid - 1, -1, -1)):
        qq, prev_s = q.copy(), 0.0
        for m in order:
            # March in steps of at most 2 cm along the line from the previous solution.
            for s in np.linspace(prev_s, s_all[m], max(2, int(abs(s_all[m] - prev_s) / 0.02) + 2))[1:]:
                qq, ok = solve_pose(arm, qq, club, stroke_head(float(s), ball_centre, heading, design), None)
                if not ok:
                    raise SwingError(f"the stroke leaves the arm's reach {s:+.2f} m from the ball")
            joints[m], prev_s = qq, s_all[m]
    if not arm.within_limits(joints):
        raise SwingError("the stroke needs joint 2 or 3 beyond its limits")
    return times, joints

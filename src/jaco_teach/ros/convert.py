"""Driver messages to and from arrays (genpy only: no roscore needed to use or test them).

Arrays: ``t`` (N,) s from the trajectory's start, ``q`` (N, 6) rad and ``qd`` (N, 6) rad/s, in the URDF's
arm-joint order; message arrays are flattened row-major.
"""
from __future__ import annotations

from typing import Any

import numpy as np
import rospy
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from jaco_teach.kinova.driver import ExecutionResult
from jaco_teach.kinova.trajectory import TrajectoryError
from jaco_teach.msg import DriverResult
from jaco_teach.robot.model import ArmModel

JOINT_NAMES = list(ArmModel.default().joint_names)  # the URDF's arm joints, in chain order


def trajectory_from_msg(msg, joint_names: list[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """trajectory_msgs/JointTrajectory -> ``t`` (N,) s, ``q`` (N, 6) rad, ``qd`` (N, 6) or None, in
    ``joint_names`` order; TrajectoryError for missing, unknown or repeated names and ragged points."""
    names = list(msg.joint_names)
    if sorted(names) != sorted(joint_names) or len(set(names)) != len(names):
        raise TrajectoryError(f"joint_names must be the six arm joints {joint_names} (any order), got {names}")
    if len(msg.points) < 2:
        raise TrajectoryError(f"a trajectory needs at least 2 points, got {len(msg.points)}")
    order = [names.index(n) for n in joint_names]
    t = np.array([pt.time_from_start.to_sec() for pt in msg.points])
    q = np.full((len(msg.points), 6), np.nan)
    with_vel = all(len(pt.velocities) for pt in msg.points)
    qd = np.full((len(msg.points), 6), np.nan) if with_vel else None
    for i, pt in enumerate(msg.points):
        if len(pt.positions) != 6:
            raise TrajectoryError(f"point {i} has {len(pt.positions)} positions, expected 6")
        q[i] = np.asarray(pt.positions, float)[order]
        if qd is not None:
            if len(pt.velocities) != 6:
                raise TrajectoryError(f"point {i} has {len(pt.velocities)} velocities, expected 6 or none")
            qd[i] = np.asarray(pt.velocities, float)[order]
    return t, q, qd


def result_to_msg(goal_id: int, res: ExecutionResult) -> DriverResult:
    """ExecutionResult -> DriverResult (flattened row-major arrays)."""
    return DriverResult(goal_id=goal_id, ok=res.ok, cancelled=res.cancelled, message=res.error,
                        max_tracking_error=res.max_tracking_error, held_back=res.held_back,
                        time_from_start=list(map(float, res.t)),
                        positions=list(map(float, np.ravel(res.q))), commanded=list(map(float, np.ravel(res.q_cmd))),
                        true_positions=[] if res.q_true is None else list(map(float, np.ravel(res.q_true))))


def trajectory_to_msg(t: np.ndarray, q: np.ndarray, qd: Any = None):
    """``t`` (N,) s, ``q`` (N, 6) rad, ``qd`` (N, 6) rad/s or None -> trajectory_msgs/JointTrajectory."""
    msg = JointTrajectory(joint_names=list(JOINT_NAMES))
    for i in range(len(t)):
        pt = JointTrajectoryPoint(positions=[float(x) for x in q[i]],
                                  time_from_start=rospy.Duration.from_sec(float(t[i] - t[0])))
        if qd is not None:
            pt.velocities = [float(x) for x in qd[i]]
        msg.points.append(pt)
    return msg

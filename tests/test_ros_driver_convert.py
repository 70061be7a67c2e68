"""The driver node's message translation, without a roscore (needs the built messages: ./run.sh)."""
import numpy as np
import pytest

rospy = pytest.importorskip("rospy")
pytest.importorskip("jaco_teach.msg")

from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint  # noqa: E402

from jaco_teach.kinova.driver import ExecutionResult  # noqa: E402
from jaco_teach.kinova.trajectory import TrajectoryError  # noqa: E402
from jaco_teach.ros.convert import result_to_msg, trajectory_from_msg  # noqa: E402

JOINTS = [f"j2n6s300_joint_{i}" for i in range(1, 7)]


def msg(names, rows, vel=None, times=None):
    m = JointTrajectory(joint_names=names)
    for i, r in enumerate(rows):
        pt = JointTrajectoryPoint(positions=r, time_from_start=rospy.Duration(times[i] if times else 0.1 * i))
        if vel is not None:
            pt.velocities = vel[i]
        m.points.append(pt)
    return m


def test_names_in_any_order_are_reordered():
    names = JOINTS[::-1]
    t, q, qd = trajectory_from_msg(msg(names, [[6, 5, 4, 3, 2, 1], [6.5, 5, 4, 3, 2, 1]]), JOINTS)
    assert np.allclose(q[0], [1, 2, 3, 4, 5, 6]) and np.allclose(q[1], [1, 2, 3, 4, 5, 6.5])
    assert np.allclose(t, [0.0, 0.1]) and qd is None


def test_velocities_kept_and_checked():
    _, _, qd = trajectory_from_msg(msg(JOINTS, [[0] * 6, [0] * 6], vel=[[1] * 6, [2] * 6]), JOINTS)
    assert qd.shape == (2, 6) and qd[1, 0] == 2
    with pytest.raises(TrajectoryError, match="5 velocities"):
        trajectory_from_msg(msg(JOINTS, [[0] * 6, [0] * 6], vel=[[1] * 6, [2] * 5]), JOINTS)


@pytest.mark.parametrize("names,rows,pattern", [
    (JOINTS[:5], [[0] * 5, [0] * 5], "six arm joints"),
    (JOINTS[:5] + ["j2n6s300_joint_finger_1"], [[0] * 6, [0] * 6], "six arm joints"),
    (JOINTS[:5] + [JOINTS[0]], [[0] * 6, [0] * 6], "six arm joints"),
    (JOINTS, [[0] * 6, [0] * 7], "point 1 has 7 positions"),
    (JOINTS, [[0] * 6], "at least 2 points"),
])
def test_malformed_refused(names, rows, pattern):
    with pytest.raises(TrajectoryError, match=pattern):
        trajectory_from_msg(msg(names, rows), JOINTS)


def test_result_flattened_row_major():
    q = np.arange(12.0).reshape(2, 6)
    m = result_to_msg(7, ExecutionResult(np.array([0.0, 0.01]), q, q + 1, True, "", False, 0.5, 0.25))
    assert m.goal_id == 7 and m.ok and list(m.positions) == list(range(12))
    assert m.max_tracking_error == 0.5 and m.held_back == 0.25
    assert np.array(m.commanded).reshape(-1, 6)[1, 0] == 7.0

"""The session's Arm over the driver node's ROS interface (nodes/driver_node.py, namespace ~driver_ns).

Executions go through ``~execute`` (wait: the call returns with the followed trajectory); the approach
to a movement's start is a separate hold-at-start execution, so the judged and journaled movement is the
movement alone. Cancel, stop and the demonstration use the driver's services of the same names.
"""
from __future__ import annotations

import threading
from typing import Any, Tuple

import numpy as np

from jaco_teach.ros.convert import JOINT_NAMES, trajectory_to_msg
from jaco_teach.study.ports import Arm, ArmError, Followed



class RosDriverArm(Arm):
    """Arm over the driver node. ``ns``: its namespace (/driver); ``timeout``: s to wait for its services."""

    def __init__(self, ns: str = "/driver", timeout: float = 5.0) -> None:
        import rospy
        from std_srvs.srv import Trigger
        from jaco_teach.srv import DemoStop, DriverCancel, DriverExecute
        self._rospy = rospy
        self.ns = ns.rstrip("/")
        self.timeout = timeout
        self._types = {"execute": DriverExecute, "cancel": DriverCancel, "stop": Trigger,
                       "start_demonstration": Trigger, "stop_demonstration": DemoStop}
        self._cancelled = threading.Event()
        from jaco_teach.msg import DriverStatus
        self._status = None
        self._status_sub = rospy.Subscriber(f"{self.ns}/status", DriverStatus, self._on_status, queue_size=1)
        try:
            rospy.wait_for_service(f"{self.ns}/execute", timeout=timeout)
        except rospy.ROSException:
            raise ArmError(f"the driver node's {self.ns}/execute did not appear within {timeout:.0f} s") from None

    def _call(self, name: str, *args: Any) -> Any:
        rospy = self._rospy
        full = f"{self.ns}/{name}"
        try:
            rospy.wait_for_service(full, timeout=self.timeout)
            return rospy.ServiceProxy(full, self._types[name])(*args)
        except (rospy.ROSException, rospy.ServiceException) as exc:
            raise ArmError(f"driver {full}: {exc}") from exc

    def _on_status(self, msg: Any) -> None:
        self._status = msg

    def ready(self) -> Tuple[bool, str]:
        """Ready when the driver node's latest status says it holds with a live link and no fault."""
        st = self._status
        if st is None:
            return False, f"no status from {self.ns} yet"
        if st.mode == "hold" and st.link_ok and not st.fault:
            return True, ""
        return False, f"driver in {st.mode} mode: {st.message}"

    def prepare(self, trajectory: Any) -> None:
        # the approach: the driver lets an arm still moving after a fast swing come to rest first
        q0 = np.asarray(trajectory.q, float)[0]
        hold = trajectory_to_msg(np.array([0.0, 0.05]), np.vstack([q0, q0]))
        self._cancelled.clear()
        resp = self._call("execute", hold, True, True)
        if not resp.ok:
            raise ArmError(f"cannot reach the movement's start: {resp.message}")

    def execute(self, trajectory: Any) -> Followed:
        t = np.asarray(trajectory.t, float)
        msg = trajectory_to_msg(t, np.asarray(trajectory.q, float),
                                getattr(trajectory, "qd", None))
        if self._cancelled.is_set():
            return Followed(False, np.zeros(0), np.zeros((0, 6)), error="cancelled", cancelled=True)
        resp = self._call("execute", msg, True, True)
        r = resp.result
        tt = np.asarray(r.time_from_start, float)
        qq = np.asarray(r.positions, float).reshape(-1, 6) if len(r.positions) else np.zeros((0, 6))
        truth = np.asarray(r.true_positions, float)
        q_true = truth.reshape(-1, 6) if truth.size and truth.size == qq.size else None  # fake arm only
        if tt.size:
            tt = tt - tt[0]
        ok = bool(resp.ok and r.ok)
        return Followed(ok, tt, qq, error="" if ok else (resp.message or r.message), cancelled=bool(r.cancelled),
                        held_back=float(r.held_back), q_true=q_true)

    def cancel(self) -> None:
        self._cancelled.set()
        try:
            self._call("cancel", 0)
        except ArmError:
            pass          # nothing running is fine

    def stop(self) -> None:
        self._cancelled.set()
        resp = self._call("stop")
        if not resp.success:
            raise ArmError(f"driver stop: {resp.message}")

    def start_demonstration(self) -> None:
        resp = self._call("start_demonstration")
        if not resp.success:
            raise ArmError(resp.message)

    def stop_demonstration(self) -> Tuple[np.ndarray, np.ndarray]:
        resp = self._call("stop_demonstration")
        if not resp.ok:
            raise ArmError(resp.message)
        rec = resp.recording
        names = list(rec.joint_names)
        t = np.asarray(rec.time_from_start, float)
        q = np.asarray(rec.positions, float).reshape(len(t), len(names)) if names else np.zeros((0, 6))
        order = [names.index(n) for n in JOINT_NAMES]
        return (t - t[0] if t.size else t), q[:, order]

    def close(self) -> None:
        self._status_sub.unregister()

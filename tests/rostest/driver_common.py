"""Shared helpers of the driver's rostest nodes: a probe on the driver's topics and services."""
import time

import numpy as np
import rospy
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from jaco_teach.msg import DriverFakeArmState, DriverResult, DriverStatus
from jaco_teach.srv import DemoStop, DriverCancel, DriverExecute, DriverFakeArmFault, DriverSetGravityScale

NS = "/driver"
JOINTS = [f"j2n6s300_joint_{i}" for i in range(1, 7)]
D = np.deg2rad



def wait(pred, timeout=10.0):
    """Poll ``pred`` until true or ``timeout`` s; a message not yet received (None) counts as false."""
    end = time.monotonic() + timeout
    while time.monotonic() < end and not rospy.is_shutdown():
        try:
            if pred():
                return True
        except (AttributeError, TypeError):
            pass
        time.sleep(0.02)
    return pred()

class Probe:
    """Latest status, fake-arm truth and result; service proxies."""

    def __init__(self):
        self.status = None
        self.fake = None
        self.results = []
        self.progress = []
        rospy.Subscriber(NS + "/status", DriverStatus, self._status)
        rospy.Subscriber(NS + "/fake_arm/state", DriverFakeArmState, self._fake)
        rospy.Subscriber(NS + "/result", DriverResult, lambda m: self.results.append(m))
        from jaco_teach.msg import DriverProgress
        rospy.Subscriber(NS + "/progress", DriverProgress, lambda m: self.progress.append(m))
        names = {"execute": DriverExecute, "cancel": DriverCancel, "home": Trigger, "stop": Trigger,
                 "start_demonstration": Trigger, "stop_demonstration": DemoStop, "clear_fault": Trigger,
                 "set_gravity_scale": DriverSetGravityScale, "fake_arm/inject": DriverFakeArmFault}
        self.srv = {}
        for n, t in names.items():
            rospy.wait_for_service(f"{NS}/{n}", timeout=60)
            self.srv[n] = rospy.ServiceProxy(f"{NS}/{n}", t)

    def _status(self, m):
        self.status = m

    def _fake(self, m):
        self.fake = m

    def wait(self, pred, timeout=10.0):
        return wait(pred, timeout)

    def wait_ready(self):
        assert self.wait(lambda: self.status.mode == "hold" and self.fake is not None, 60), self.status

    def wait_fake_time(self, dt):
        """Wait until the fake arm's own clock advanced by ``dt`` s."""
        t0 = self.fake.time
        assert self.wait(lambda: self.fake.time - t0 >= dt, dt * 5 + 10)

    def q_true(self):
        return np.array(self.fake.position)

    def inject(self, fault, value=0.0, values=(), joint=0, kind=""):
        r = self.srv["fake_arm/inject"](fault=fault, value=value, values=list(values), joint=joint, kind=kind)
        assert r.ok, r.message
        return r

    def call(self, name, **kw):
        return self.srv[name](**kw)


def traj_msg(t, q, qd=None, names=JOINTS):
    msg = JointTrajectory(joint_names=list(names))
    for i in range(len(t)):
        pt = JointTrajectoryPoint(positions=list(map(float, q[i])), time_from_start=rospy.Duration(float(t[i])))
        if qd is not None:
            pt.velocities = list(map(float, qd[i]))
        msg.points.append(pt)
    return msg


def move_msg(q0, delta_deg, speed=0.7):
    from jaco_teach.kinova.model import ArmModel
    from jaco_teach.kinova.trajectory import min_jerk_move

    jt = min_jerk_move(q0, q0 + D(delta_deg), ArmModel.default().max_velocity * speed)
    return jt, traj_msg(jt.t, jt.q, jt.qd)

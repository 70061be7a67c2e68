"""Shared helpers of the driver's rostest nodes: a probe on the driver's topics and services.

With ``link: fake`` the driver runs the fake arm in lockstep on simulated time: nothing moves unless
someone waits on that clock. The probe's waits therefore let simulated time pass through the driver's
``sim/advance`` service (a step per poll), so each verdict is reached after the same simulated time
whatever the host's load; the wall-clock timeout is only a guard against a dead node."""
import time

import numpy as np
import rospy
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from jaco_teach.msg import DriverFakeArmState, DriverResult, DriverStatus
from jaco_teach.srv import (DemoStop, DriverCancel, DriverExecute, DriverFakeArmFault, DriverSetGravityScale,
                            DriverSimAdvance)

NS = "/driver"
JOINTS = [f"j2n6s300_joint_{i}" for i in range(1, 7)]
D = np.deg2rad



def wait(pred, timeout=10.0, advance=None):
    """Poll ``pred`` until true or ``timeout`` s; a message not yet received (None) counts as false.
    ``advance(dt)``: let ``dt`` s of simulated time pass between polls (else a wall-clock sleep)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end and not rospy.is_shutdown():
        try:
            if pred():
                return True
        except (AttributeError, TypeError):
            pass
        if advance is not None:
            advance(0.02)
        time.sleep(0.005)  # let the topics' callbacks run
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
        rospy.wait_for_service(f"{NS}/sim/advance", timeout=60)
        self._advance = rospy.ServiceProxy(f"{NS}/sim/advance", DriverSimAdvance)

    def advance(self, dt):
        """Let ``dt`` s of simulated time pass (blocks until the driver's clock moved that far); returns the
        fake arm's own time then (``fake.time`` terms)."""
        r = self._advance(duration=dt)
        assert r.ok, r.message
        return r.fake_time

    def _status(self, m):
        self.status = m

    def _fake(self, m):
        self.fake = m

    def wait(self, pred, timeout=30.0):
        return wait(pred, timeout, advance=self.advance)

    def wait_ready(self):
        assert self.wait(lambda: self.status.mode == "hold" and self.fake is not None, 60), self.status

    def wait_fake_time(self, dt):
        """Let exactly ``dt`` s of simulated time pass, then wait (on the wall clock only) until the fake
        arm's state topic shows it. The wait must not advance the simulation: a topic that is late on a busy
        host would otherwise stretch a timed push or a move by as much as the host is slow."""
        t_end = self.advance(dt)
        # the state is published every 0.02 s of simulated time (a rospy timer on /clock, which always ends
        # on the owner's latest time); the simulation stands still meanwhile
        assert wait(lambda: self.fake.time >= t_end - 0.03, 30), (self.fake.time, t_end, dt)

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
    from jaco_teach.robot.model import ArmModel
    from jaco_teach.kinova.trajectory import min_jerk_move

    jt = min_jerk_move(q0, q0 + D(delta_deg), ArmModel.default().max_velocity * speed)
    return jt, traj_msg(jt.t, jt.q, jt.qd)

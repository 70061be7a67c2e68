#!/usr/bin/env python3
"""rostest: the driver node over link:=sdk (stand-in library, fake arm in another process).

Truth and faults come from the fake arm server's control socket, not from the node.
"""
import unittest

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from driver_common import JOINTS, D, move_msg, wait
from jaco_teach.kinova.fake_arm_server import FakeArmControl
from jaco_teach.msg import DriverStatus
from jaco_teach.srv import DemoStop, DriverExecute

NS = "/driver"


class SdkDriver(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sdk_driver_test")
        cls.arm = FakeArmControl(rospy.get_param("/fake_arm_control"))
        cls.status = None
        cls.js = []
        rospy.Subscriber(NS + "/status", DriverStatus, lambda m: setattr(cls, "status", m))
        rospy.Subscriber("/joint_states", JointState, lambda m: cls.js.append(m), queue_size=1000)
        cls.srv = {}
        for n, t in {"execute": DriverExecute, "start_demonstration": Trigger, "stop_demonstration": DemoStop,
                     "home": Trigger}.items():
            rospy.wait_for_service(f"{NS}/{n}", timeout=60)
            cls.srv[n] = rospy.ServiceProxy(f"{NS}/{n}", t)
        assert wait(lambda: cls.status.mode == "hold", 60), cls.status

    def truth(self):
        return np.array(self.arm.call("snapshot")["q"])

    def arm_time(self):
        return self.arm.call("snapshot")["time"]

    def wait_arm(self, dt):
        t0 = self.arm_time()
        self.assertTrue(wait(lambda: self.arm_time() - t0 >= dt, dt * 5 + 10))

    def test_1_joint_states_follow_the_arm(self):
        self.js.clear()
        self.wait_arm(1.0)
        msgs = list(self.js)
        self.assertGreater(len(msgs), 30)
        self.assertEqual(list(msgs[-1].name[:6]), JOINTS)
        self.assertTrue(np.allclose(np.array(msgs[-1].position[:6]), self.truth(), atol=D(0.5)))
        self.assertTrue(self.status.link_ok)

    def test_2_trajectory_within_tolerance(self):
        jt, msg = move_msg(self.truth(), [10, -8, 8, 12, -12, 15])
        r = self.srv["execute"](trajectory=msg, approach=False, wait=True)
        self.assertTrue(r.ok, r.message)
        q = np.array(r.result.positions).reshape(-1, 6)
        qc = np.array(r.result.commanded).reshape(-1, 6)
        self.assertLess(np.max(np.abs(q - qc)), D(15.0))  # wall clock: tests/rostest/wall_clock_driver.yaml
        self.wait_arm(0.1)
        self.assertLess(np.max(np.abs(self.truth() - jt.q[-1])), D(1.0))

    def test_3_demonstration_handshake(self):
        r = self.srv["start_demonstration"]()
        self.assertTrue(r.success, r.message)
        self.assertTrue(all(self.arm.call("snapshot")["torque_mode"]))
        self.arm.call("external_torque", tau=[2.5, 0, 0, 0, 0, 0])
        self.wait_arm(0.5)
        self.arm.call("external_torque", tau=[0] * 6)
        s = self.srv["stop_demonstration"]()
        self.assertTrue(s.ok, s.message)
        q = np.array(s.recording.positions).reshape(-1, 6)
        self.assertGreater(np.rad2deg(q[-1, 0] - q[0, 0]), 1.0)
        self.assertFalse(any(self.arm.call("snapshot")["torque_mode"]))
        self.assertTrue(wait(lambda: self.status.mode == "hold"))

    def test_4_silence_detected_and_recovered(self):
        self.arm.call("set_faults", faults={"silent": True})
        try:
            self.assertTrue(wait(lambda: self.status.mode == "lost" and not self.status.link_ok))
            self.assertIn("no feedback", self.status.message)
        finally:
            self.arm.call("set_faults", faults={"silent": False})
        self.assertTrue(wait(lambda: self.status.mode == "hold" and self.status.link_ok))
        self.assertIn("restored", self.status.message)


if __name__ == "__main__":
    rostest.rosrun("jaco_teach", "sdk_driver", SdkDriver)

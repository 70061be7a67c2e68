#!/usr/bin/env python3
"""rostest: joint states, trajectory execution, cancel, refusals, home, TF (driver + fake arm)."""
import unittest

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import JointState

from driver_common import JOINTS, D, Probe, move_msg, traj_msg


class DriverBasic(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("driver_basic_test")
        cls.p = Probe()
        cls.js = []
        rospy.Subscriber("/joint_states", JointState, lambda m: cls.js.append(m), queue_size=1000)
        cls.p.wait_ready()

    def test_1_joint_states_at_the_configured_rate(self):
        self.js.clear()
        self.p.wait_fake_time(2.0)
        msgs = list(self.js)
        self.assertGreater(len(msgs), 50)
        self.assertEqual(list(msgs[-1].name[:6]), JOINTS)
        stamps = np.array([m.header.stamp.to_sec() for m in msgs])
        rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        expected = rospy.get_param("/expected_rate", 100.0)
        # loose sanity only; bench/bench_driver.py measures the rate properly
        self.assertGreater(rate, 0.5 * expected)
        self.assertLess(rate, 1.5 * expected)
        self.assertTrue(np.allclose(np.array(msgs[-1].position[:6]), self.p.q_true(), atol=D(0.5)))

    def test_2_trajectory_within_tolerance(self):
        q0 = np.array(self.p.fake.position)
        jt, msg = move_msg(q0, [10, -8, 8, 12, -12, 15])
        self.p.progress.clear()
        r = self.p.call("execute", trajectory=msg, approach=False, wait=True)
        self.assertTrue(r.ok, r.message)
        q = np.array(r.result.positions).reshape(-1, 6)
        qc = np.array(r.result.commanded).reshape(-1, 6)
        self.assertLess(np.max(np.abs(q - qc)), D(3.0))
        self.p.wait_fake_time(0.1)
        self.assertLess(np.max(np.abs(self.p.q_true() - jt.q[-1])), D(1.0))
        self.assertTrue(self.p.wait(lambda: len(self.p.progress) > 20))
        self.assertEqual(self.p.progress[-1].goal_id, r.goal_id)

    def test_3_async_execute_and_cancel(self):
        q0 = np.array(self.p.fake.position)
        _, msg = move_msg(q0, [25, 0, 0, 0, 0, 0])
        self.p.results.clear()
        r = self.p.call("execute", trajectory=msg, approach=False, wait=False)
        self.assertTrue(r.ok, r.message)
        self.p.wait_fake_time(0.4)
        c = self.p.call("cancel", goal_id=r.goal_id)
        self.assertTrue(c.ok, c.message)
        self.assertTrue(self.p.wait(lambda: any(m.goal_id == r.goal_id for m in self.p.results)))
        res = [m for m in self.p.results if m.goal_id == r.goal_id][-1]
        self.assertTrue(res.cancelled and not res.ok)
        self.p.wait_fake_time(0.4)
        self.assertLess(np.max(np.abs(self.p.fake.velocity)), 1e-3)
        moved = np.rad2deg(self.p.q_true()[0] - q0[0])
        self.assertTrue(0.5 < moved < 24.0, moved)

    def test_4_bad_commands_refused_with_clear_errors(self):
        q0 = np.array(self.p.fake.position)
        t = np.linspace(0, 1, 11)
        q = np.tile(q0, (11, 1))
        bad = q.copy()
        bad[3, 4] = float("nan")
        cases = [
            (traj_msg(t, bad), "NaN"),
            (traj_msg(t, np.tile(np.r_[q0, 0.0], (11, 1))), "7 positions, expected 6"),
            (traj_msg(t, q[:, :5], names=JOINTS[:5]), "joint_names must be the six arm joints"),
            (traj_msg(np.linspace(0, 40, 11), np.c_[q[:, :1], np.linspace(q0[1], 6.0, 11), q[:, 2:]]),
             "joint 2 .*beyond its limit"),
            (traj_msg(t, np.c_[np.linspace(q0[0], q0[0] + 1.0, 11), q[:, 1:]]), "joint 1 would move at"),
            (traj_msg(t[:1], q[:1]), "at least 2 points"),
        ]
        for msg, pattern in cases:
            r = self.p.call("execute", trajectory=msg, approach=False, wait=True)
            self.assertFalse(r.ok)
            self.assertRegex(r.message, pattern)
        self.p.wait_fake_time(0.2)
        self.assertEqual(self.p.fake.limit_violations, 0)
        self.assertLess(np.max(np.abs(self.p.q_true() - q0)), D(0.1))

    def test_5_home_and_tf(self):
        r = self.p.call("home")
        self.assertTrue(r.success, r.message)
        home = D([275, 175, 78, 243, 83, 75])
        self.assertLess(np.max(np.abs(self.p.q_true() - home)), D(1.0))
        # robot_state_publisher turns our joint states into TF (tf2_msgs is not installed: any message);
        # joint states flow while simulated time does, so the wait lets it pass
        got = []
        sub = rospy.Subscriber("/tf", rospy.AnyMsg, got.append)
        self.assertTrue(self.p.wait(lambda: got))
        sub.unregister()
        self.assertIn(b"j2n6s300_link", got[-1]._buff)
        self.assertTrue(self.p.wait(lambda: self.p.status.mode == "hold" and self.p.status.link_ok))


if __name__ == "__main__":
    rostest.rosrun("jaco_teach", "driver_basic", DriverBasic)

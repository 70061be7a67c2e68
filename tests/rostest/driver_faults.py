#!/usr/bin/env python3
"""rostest: faults injected through the fake arm, never the driver: 10 % dropped frames, a silent arm
(stops within 50 ms of arm time, reconnects), a hardware error (fault until cleared)."""
import unittest

import numpy as np
import rospy
import rostest

from driver_common import D, Probe, move_msg


class DriverFaults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("driver_faults_test")
        cls.p = Probe()
        cls.p.wait_ready()

    def setUp(self):
        self.p.inject("clear")
        self.assertTrue(self.p.wait(lambda: self.p.status.link_ok and self.p.status.mode in ("hold", "fault")))
        if self.p.status.fault:
            self.assertTrue(self.p.call("clear_fault").success)

    def test_1_ten_percent_dropped_frames_still_track(self):
        self.p.inject("drop_rate", value=0.1)
        q0 = self.p.q_true()
        jt, msg = move_msg(q0, [12, 8, -8, 12, 12, -12])
        r = self.p.call("execute", trajectory=msg, approach=False, wait=True)
        self.assertTrue(r.ok, r.message)
        q = np.array(r.result.positions).reshape(-1, 6)
        qc = np.array(r.result.commanded).reshape(-1, 6)
        self.assertLess(np.max(np.abs(q - qc)), D(3.0))
        self.p.wait_fake_time(0.1)
        self.assertGreater(self.p.fake.dropped, 50)
        self.assertLess(np.max(np.abs(self.p.q_true() - jt.q[-1])), D(1.0))
        self.assertTrue(self.p.status.link_ok)

    def test_2_silence_stops_the_arm_within_50ms(self):
        q0 = self.p.q_true()
        _, msg = move_msg(q0, [30, 0, 0, 0, 0, 0])
        self.p.results.clear()
        r = self.p.call("execute", trajectory=msg, approach=False, wait=False)
        self.assertTrue(r.ok, r.message)
        # a fixed stretch of simulated time into the 2.3 s move, where joint 1 turns at about 21 deg/s
        # (waiting on the velocity topic would let as much more pass as the topic is late, on a busy host
        # up to the end of the move)
        self.p.wait_fake_time(0.8)
        self.assertGreater(abs(self.p.fake.velocity[0]), D(10))
        inj = self.p.inject("silent", value=1)
        self.assertTrue(self.p.wait(lambda: any(m.goal_id == r.goal_id for m in self.p.results)))
        res = [m for m in self.p.results if m.goal_id == r.goal_id][-1]
        self.assertFalse(res.ok)
        self.assertIn("no feedback", res.message)
        self.p.wait_fake_time(0.5)
        f = self.p.fake
        # the driver stopped moving the arm's targets within 50 ms of arm time (5 cycles at 100 Hz) ...
        self.assertLessEqual(f.last_target_change_time - inj.time, 0.05)
        self.assertLessEqual(f.commands_at_last_target_change - inj.commands_received, 5 * 6 * 3)
        # ... and the arm, braking at its own limit, stands still
        self.assertLess(np.max(np.abs(f.velocity)), 1e-3)
        self.assertTrue(self.p.wait(lambda: self.p.status.mode == "lost" and not self.p.status.link_ok))
        self.assertIn("no feedback", self.p.status.message)
        self.p.inject("silent", value=0)
        self.assertTrue(self.p.wait(lambda: self.p.status.mode == "hold" and self.p.status.link_ok))
        self.assertIn("restored", self.p.status.message)

    def test_3_hardware_error_until_cleared(self):
        self.p.inject("hardware_error", joint=2, kind="TEMPERATURE")
        self.assertTrue(self.p.wait(lambda: self.p.status.fault and self.p.status.mode == "fault"))
        self.assertIn("joint 3 (0x12) reported error TEMPERATURE", self.p.status.message)
        r = self.p.call("home")
        self.assertFalse(r.success)
        self.assertIn("fault mode", r.message)
        r = self.p.call("start_demonstration")
        self.assertFalse(r.success)
        c = self.p.call("clear_fault")
        self.assertTrue(c.success, c.message)
        self.assertTrue(self.p.wait(lambda: self.p.status.mode == "hold" and not self.p.status.fault))
        q0 = self.p.q_true()
        _, msg = move_msg(q0, [0, 0, 5, 0, 0, 0])
        r = self.p.call("execute", trajectory=msg, approach=False, wait=True)
        self.assertTrue(r.ok, r.message)

    def test_4_corrupted_frames_are_rejected(self):
        self.p.inject("corrupt_rate", value=0.05)
        q0 = self.p.q_true()
        _, msg = move_msg(q0, [-10, 0, 0, 10, 0, 0])
        r = self.p.call("execute", trajectory=msg, approach=False, wait=True)
        self.assertTrue(r.ok, r.message)
        self.assertTrue(self.p.wait(lambda: self.p.status.rejected_replies > 0))


if __name__ == "__main__":
    rostest.rosrun("jaco_teach", "driver_faults", DriverFaults)

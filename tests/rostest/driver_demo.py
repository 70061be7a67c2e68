#!/usr/bin/env python3
"""rostest: kinesthetic demonstration on the fake arm (masses a few percent off the driver's model).

Floating without a hand (drift under 1 deg in 10 s of arm time), moved by a hand (the recording shows
it), the watchdog path (the arm drops out of torque mode by itself; the arm goes silent), and, last,
compensation switched off (the arm sags: this test can fail)."""
import unittest

import numpy as np
import rospy
import rostest

from driver_common import D, Probe

HOME = D([275, 175, 78, 243, 83, 75])


class DriverDemo(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("driver_demo_test")
        cls.p = Probe()
        cls.p.wait_ready()

    def setUp(self):
        self.p.inject("clear")
        self.assertTrue(self.p.wait(lambda: self.p.status.mode in ("hold", "fault") and self.p.status.link_ok))
        if self.p.status.fault:
            self.assertTrue(self.p.call("clear_fault").success)
        r = self.p.call("home")
        self.assertTrue(r.success, r.message)

    def start_demo(self):
        # the service returns once the arm acknowledged the handshake; a fixed 40 ms of simulated time then
        # shows it on the fake arm's topic (waiting on the topic itself would let as much time pass as the
        # topic is late)
        r = self.p.call("start_demonstration")
        self.assertTrue(r.success, r.message)
        self.p.wait_fake_time(0.04)
        self.assertTrue(all(self.p.fake.torque_mode), self.p.fake.torque_mode)

    def test_1_floats_without_a_hand(self):
        self.start_demo()
        q0 = self.p.q_true()
        self.p.wait_fake_time(10.0)
        drift = np.rad2deg(np.abs(self.p.q_true() - q0))
        self.assertLess(drift.max(), 1.0, drift)
        self.assertTrue(all(self.p.fake.torque_mode))
        r = self.p.call("stop_demonstration")
        self.assertTrue(r.ok, r.message)
        q = np.array(r.recording.positions).reshape(-1, 6)
        t = np.array(r.recording.time_from_start)
        self.assertGreater(t[-1], 9.5)
        self.assertGreater(len(t), 500)  # at the control rate
        self.assertLess(np.rad2deg(np.abs(q - q[0]).max()), 1.0)
        self.assertEqual(list(r.recording.joint_names), [f"j2n6s300_joint_{i}" for i in range(1, 7)])

    def test_2_moved_by_a_hand(self):
        self.start_demo()
        # a hand turning joints 1 and 6 below their speed limits (joint 1 braked near 26 deg/s, the light
        # wrist at about 29 deg/s); a push that would swing a joint past its limit ends the demonstration
        self.p.inject("external_torque", values=[2.5, 0, 0, 0, 0, 0.7])
        self.p.wait_fake_time(1.0)
        self.p.inject("external_torque", values=[0] * 6)
        self.p.wait_fake_time(0.5)
        r = self.p.call("stop_demonstration")
        self.assertTrue(r.ok, r.message)
        q = np.array(r.recording.positions).reshape(-1, 6)
        moved = np.rad2deg(q[-1] - q[0])
        self.assertGreater(moved[0], 5.0, moved)
        self.assertGreater(moved[5], 5.0, moved)
        self.assertLess(np.abs(moved[1:5]).max(), 1.0, moved)
        # back in position mode, holding where the hand left it
        self.assertTrue(self.p.wait(lambda: not any(self.p.fake.torque_mode)))
        q_end = self.p.q_true()
        self.p.wait_fake_time(0.5)
        self.assertLess(np.rad2deg(np.abs(self.p.q_true() - q_end).max()), 0.5)

    def test_3_arm_drops_out_of_torque_mode(self):
        # its watchdog made shorter than our cycle: the actuators leave torque mode by themselves
        self.p.inject("watchdog_timeout", value=0.004)
        r = self.p.call("start_demonstration")
        self.assertTrue(self.p.wait(lambda: "left torque mode by itself" in self.p.status.message), self.p.status)
        self.assertTrue(self.p.wait(lambda: self.p.status.mode == "hold"))
        rec = self.p.call("stop_demonstration")
        self.assertTrue(rec.ok, rec.message)
        self.assertIn("watchdog", rec.recording.message)
        # the fake arm's topic may be a cycle or two behind the driver's status
        self.assertTrue(self.p.wait(lambda: any("inactivity watchdog" in e for e in self.p.fake.mode_events)))

    def test_4_silent_arm_watchdog_holds(self):
        self.start_demo()
        q0 = self.p.q_true()
        r = self.p.inject("silent", value=1)
        self.assertTrue(self.p.wait(lambda: self.p.status.mode == "lost"))
        self.p.wait_fake_time(0.4)
        # no torque command reached the arm's torque loop for 200 ms -> position mode, holding
        self.assertFalse(any(self.p.fake.torque_mode))
        fired = [float(e.split()[0]) for e in self.p.fake.mode_events if "inactivity watchdog" in e]
        self.assertTrue(fired and min(fired) - r.time < 0.25, (fired, r.time))
        self.assertLess(np.rad2deg(np.abs(self.p.q_true() - q0).max()), 1.0)
        self.p.inject("silent", value=0)
        self.assertTrue(self.p.wait(lambda: self.p.status.mode == "hold" and self.p.status.link_ok))
        rec = self.p.call("stop_demonstration")  # the recording survives the drop-out
        self.assertTrue(rec.ok, rec.message)
        self.assertIn("no feedback", rec.recording.message)

    def test_5_without_compensation_it_sags(self):
        self.assertTrue(self.p.call("set_gravity_scale", scale=0.0).ok)
        try:
            # q0 before the switch: waiting for the torque-mode topic moves simulated time, by as much as
            # the host is slow, and the uncompensated arm may fall and end its demonstration meanwhile
            # (fresh-clone CI #7 took q0 after that and saw no sag)
            q0 = self.p.q_true()
            r = self.p.call("start_demonstration")
            self.assertTrue(r.success, r.message)
            self.p.wait_fake_time(0.5)
            sag = np.rad2deg(np.abs(self.p.q_true() - q0))
            # it did enter torque mode (the fall may have ended the demonstration by now)
            entered = [e for e in self.p.fake.mode_events if e.split()[2] == "torque"]
            self.assertGreaterEqual(len(entered), 6, self.p.fake.mode_events)
            self.p.call("stop")
        finally:
            self.assertTrue(self.p.call("set_gravity_scale", scale=1.0).ok)
        # uncompensated the arm falls (compensated it drifts under 1 deg in 10 s, test 1) until the
        # driver's speed rule ends the demonstration, before a joint passes its speed limit
        self.assertGreater(sag.max(), 0.2, sag)
        self.assertIn("demonstration ended", self.p.status.message)


if __name__ == "__main__":
    rostest.rosrun("jaco_teach", "driver_demo", DriverDemo)

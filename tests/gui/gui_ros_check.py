#!/usr/bin/env python3
"""rostest: the GUI clicked through over ROS against the real teach node (see rostest/gui_ros.test)."""
import os
import sys
import time
import unittest
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import rospy  # noqa: E402
import rostest  # noqa: E402
from PyQt5.QtCore import Qt  # noqa: E402
from PyQt5.QtTest import QTest  # noqa: E402

from jaco_teach.gui.app import application, set_language  # noqa: E402
from jaco_teach.gui.experimenter import ExperimenterPanel  # noqa: E402
from jaco_teach.gui.participant import ParticipantWindow  # noqa: E402
from jaco_teach.study.interface import Group, Phase  # noqa: E402
from jaco_teach.study.journal import read_events  # noqa: E402
from jaco_teach.ros.teach_client import RosTeachClient  # noqa: E402


def pump_until(pred, timeout=60.0, what="condition"):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        QTest.qWait(20)
        if pred():
            return
    raise AssertionError(f"timed out waiting for {what}")


class GuiOverRos(unittest.TestCase):
    def test_trial_pause_resume_over_ros(self):
        app = application()
        set_language(app, "de")
        client = RosTeachClient("/teach", timeout=30.0)
        client.wait_for(lambda st: True, 60.0)
        panel = ExperimenterPanel(client, confirm=lambda q: True)
        window = ParticipantWindow(client, Group.META_MODALITIES)
        panel.show()
        window.show()
        pump_until(lambda: panel.start.isEnabled(), what="start enabled")
        # The window follows the node: the arm shows movement 1 and 2, then the window may act. Every
        # state the client receives is recorded: the window itself keeps only the latest, and on a busy
        # host a 40 ms phase can come and go between two looks at it.
        seen = set()
        client.subscribe(lambda st: seen.add(st.phase))
        QTest.mouseClick(panel.start, Qt.LeftButton)

        def awaiting(trial):
            def pred():
                st = window.state
                return st is not None and st.phase == Phase.AWAITING_FEEDBACK and st.trial == trial \
                    and window.submit.isEnabled()
            return pred
        pump_until(awaiting(1), what="trial 1 awaiting feedback")
        self.assertIn(Phase.EXECUTING_2, seen)
        self.assertEqual(window.trial_label.text(), "Durchgang 1 von 3")

        p1, p2 = window.panels
        QTest.mouseClick(p1.heart, Qt.LeftButton)
        p1.marks["guidance"].click()
        p2.marks["correction"].click()
        pump_until(lambda: window.runner.pending == 0, what="clicks recorded")
        QTest.mouseClick(window.submit, Qt.LeftButton)
        pump_until(awaiting(2), what="trial 2 awaiting feedback")

        # A refusal from the node reaches the window: there is no fallback to load yet.
        window._load_fallback_clicked()
        pump_until(lambda: window.error_label.isVisible(), what="refusal shown")
        self.assertIn("Nicht möglich:", window.error_label.text())

        # Emergency stop from the panel pauses; start resumes at the same trial.
        QTest.mouseClick(panel.estop, Qt.LeftButton)
        pump_until(lambda: window.state.phase == Phase.PAUSED, what="paused")
        self.assertFalse(window.submit.isEnabled())
        self.assertEqual(panel.start.text(), "Fortsetzen")
        QTest.mouseClick(panel.start, Qt.LeftButton)
        pump_until(awaiting(2), what="resumed at trial 2")

        ev = read_events(Path(client.state().journal_path))
        fb = [e for e in ev if e["type"] == "feedback"]
        self.assertEqual(len(fb), 1)
        self.assertEqual(fb[0]["preference"], "first")
        self.assertEqual(fb[0]["guidance"], [True, False])
        self.assertEqual(fb[0]["correction"], [False, True])
        clicks = [(e["name"], e["value"]) for e in ev if e["type"] == "control" and e.get("clicked")]
        self.assertEqual(clicks[:3], [("heart", [True, False]), ("guidance", [True, False]),
                                      ("correction", [False, True])])
        window.close()
        panel.close()
        client.close()


if __name__ == "__main__":
    rospy.init_node("gui_ros_check")
    rostest.rosrun("jaco_teach", "gui_ros", GuiOverRos, sys.argv)

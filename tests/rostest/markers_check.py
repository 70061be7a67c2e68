#!/usr/bin/env python3
"""rostest check of the marker node (tests/rostest/markers.test): what RViz would be sent while a
session runs. Every message is the whole picture (the topic is latched), so the last one is checked."""
from __future__ import annotations

import threading
import time
import unittest

import rospy
import rostest
from visualization_msgs.msg import Marker, MarkerArray

from jaco_teach.ros.teach_client import RosTeachClient
from jaco_teach.study.interface import Phase


class MarkersNode(unittest.TestCase):
    def setUp(self) -> None:
        self.last = None
        self.cond = threading.Condition()
        self.sub = rospy.Subscriber("/teach_markers/markers", MarkerArray, self.on_markers)
        self.client = RosTeachClient("/teach", timeout=30.0)
        self.client.wait_for(lambda st: True, 60.0)

    def on_markers(self, msg: MarkerArray) -> None:
        with self.cond:
            self.last = {(m.ns, m.id): m for m in msg.markers if m.action == Marker.ADD}
            self.cond.notify_all()

    def wait_markers(self, pred, timeout: float = 60.0) -> dict:
        deadline = time.monotonic() + timeout
        with self.cond:
            while self.last is None or not pred(self.last):
                left = deadline - time.monotonic()
                if left <= 0:
                    self.fail(f"markers never matched; last: {sorted(self.last or {})}")
                self.cond.wait(left)
            return self.last

    def test_scene_pair_paths_and_ball_paths(self) -> None:
        shown = self.wait_markers(lambda m: {("table", 0), ("hole", 0), ("ball", 0)} <= set(m))
        self.assertEqual(shown[("ball", 0)].type, Marker.SPHERE)
        self.assertTrue(self.client.start_session().ok)
        self.client.wait_for(lambda st: st.phase == Phase.AWAITING_FEEDBACK, 90.0)
        shown = self.wait_markers(lambda m: ("club_path", 1) in m and ("club_path", 2) in m and ("ball_path", 1) in m)
        for k in (1, 2):
            path = shown[("club_path", k)]
            self.assertEqual(path.type, Marker.LINE_STRIP)
            self.assertTrue(2 <= len(path.points) <= 200, len(path.points))
            self.assertEqual(path.header.frame_id, "j2n6s300_link_base")
        self.assertIn(("table", 0), shown)          # still in the whole picture
        texts = [m.text for m in shown.values() if m.type == Marker.TEXT_VIEW_FACING]
        self.assertTrue(any(t.startswith("Trial 1 of 3") for t in texts), texts)   # lang:=en


if __name__ == "__main__":
    rospy.init_node("markers_check")
    rostest.rosrun("jaco_teach", "markers_check", MarkersNode)

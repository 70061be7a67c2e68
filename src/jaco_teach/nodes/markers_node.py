"""The RViz marker node: what the robot is about to do, and what the ball did.

Subscribes to the teach node's latched state (``<teach_ns>/state``, jaco_teach/SessionState), its
outcomes (``<teach_ns>/outcome``, jaco_teach/MovementOutcome) and ``/joint_states``; publishes
``visualization_msgs/MarkerArray`` on ``~markers`` (latched): the table, hole and ball, the two
proposed club-head paths, the ball's path after each execution, the trial as text, and the arm as a
stick figure (the URDF has no visual geometry for RViz's RobotModel to draw). Every marker is
built by the ROS-free ``study.markers``; this node only converts and publishes. The pair's weights
come from the session's journal (``SessionState.journal_path``), read as it grows, so RViz must run
where the journal can be read (the lab machine).

Parameters (private): ~teach_ns (default /teach), ~lang (de | en; empty = the session's),
~learner_config (learner YAML, empty = config/learner.yaml: must be the teach node's, whose ProMP
settings turn weights into movements), ~max_points (points per path, default 200), ~arm_rate (Hz of
the stick-figure arm, default 15; 0 = none).
"""
from __future__ import annotations

import math
import sys
import threading
from typing import Any, List, Optional

import rospy


class MarkersNode:
    """State and outcome callbacks -> MarkerArray; holds no logic beyond choosing what to redraw."""

    def __init__(self) -> None:
        from geometry_msgs.msg import Point
        from std_msgs.msg import ColorRGBA
        from visualization_msgs.msg import Marker, MarkerArray

        from jaco_teach.task.learner_factory import default_parts, make_parts
        from jaco_teach.study import markers as M
        self.M, self.Marker, self.MarkerArray, self.Point, self.ColorRGBA = M, Marker, MarkerArray, Point, ColorRGBA
        cfg_path = str(rospy.get_param("~learner_config", "") or "")
        if cfg_path:
            from jaco_teach.robot.model import ArmModel
            from jaco_teach.learning.settings import load_learner_config
            from jaco_teach.task.settings import load_task_config
            self.parts = make_parts(load_learner_config(cfg_path), load_task_config(), ArmModel.default())
        else:
            self.parts = default_parts()
        self.lang_param = str(rospy.get_param("~lang", "") or "")
        self.max_points = int(rospy.get_param("~max_points", 200))
        rate = float(rospy.get_param("~arm_rate", 15.0))
        self.arm_period = 1.0 / rate if rate > 0 else None
        self.last_arm = 0.0
        self.joint_names = list(self.parts.arm.joint_names)
        ns = str(rospy.get_param("~teach_ns", "/teach")).rstrip("/")
        self.lock = threading.RLock()
        self.current: dict = {}
        self.tail: Optional[M.JournalTail] = None
        self.pair_id = -1
        self.trial = -1
        self.paths: List[Optional[Any]] = [None, None]
        self.pub = rospy.Publisher("~markers", MarkerArray, queue_size=5, latch=True)
        from jaco_teach.msg import MovementOutcome, SessionState
        self.state = None
        self.publish(M.scene_markers(self.parts.task))
        rospy.Subscriber(f"{ns}/state", SessionState, self.on_state, queue_size=5)
        rospy.Subscriber(f"{ns}/outcome", MovementOutcome, self.on_outcome, queue_size=20)
        if self.arm_period is not None:
            from sensor_msgs.msg import JointState
            rospy.Subscriber("/joint_states", JointState, self.on_joints, queue_size=1)

    def lang(self) -> str:
        lang = self.lang_param or (self.state.lang if self.state is not None else "de")
        return lang if lang in ("de", "en") else "en"

    # ---------------------------------------------------------------- conversion
    def to_msg(self, spec, stamp) -> Any:
        m = self.Marker()
        m.header.frame_id = spec.frame
        m.header.stamp = stamp
        m.ns, m.id = spec.ns, spec.id
        if spec.kind == "delete":
            m.action = self.Marker.DELETE
            return m
        m.action = self.Marker.ADD
        m.type = {"line_strip": self.Marker.LINE_STRIP, "sphere": self.Marker.SPHERE, "cylinder": self.Marker.CYLINDER,
                  "cube": self.Marker.CUBE, "text": self.Marker.TEXT_VIEW_FACING}[spec.kind]
        m.pose.position.x, m.pose.position.y, m.pose.position.z = (float(v) for v in spec.position)
        m.pose.orientation.w = 1.0
        m.scale.x, m.scale.y, m.scale.z = (float(v) for v in spec.scale)
        m.color = self.ColorRGBA(*(float(v) for v in spec.colour))
        m.points = [self.Point(float(p[0]), float(p[1]), float(p[2])) for p in spec.points]
        m.text = spec.text
        return m

    def publish(self, specs) -> None:
        # The topic is latched and a latch keeps only the last message, so every message carries the
        # whole picture (a RViz started later sees everything), plus this update's deletions.
        with self.lock:
            deletes = []
            for s in specs:
                if s.kind == "delete":
                    if self.current.pop((s.ns, s.id), None) is not None:
                        deletes.append(s)
                else:
                    self.current[(s.ns, s.id)] = s
            stamp = rospy.Time.now()
            msgs = [self.to_msg(s, stamp) for s in deletes + list(self.current.values())]
        self.pub.publish(self.MarkerArray(markers=msgs))

    # ---------------------------------------------------------------- callbacks
    def on_state(self, st) -> None:
        M = self.M
        with self.lock:
            self.state = st
            specs = [M.trial_text(int(st.trial), int(st.n_trials), st.phase, int(st.playing), self.parts.task,
                                  self.lang())]
            if st.journal_path and (self.tail is None or self.tail.path != st.journal_path):
                self.tail = M.JournalTail(st.journal_path)
            if int(st.trial) != self.trial:
                self.trial = int(st.trial)
                specs += M.clear_ball_paths()
            if int(st.pair_id) != self.pair_id:
                self.paths = [None, None]
                w = self.tail.weights(int(st.pair_id)) if (self.tail is not None and st.pair_id >= 0) else None
                if w is not None:
                    try:
                        self.paths = [M.club_head_path(w[k], self.parts.model, self.parts.arm,
                                                       self.parts.task.club_head, self.max_points) for k in (0, 1)]
                        self.pair_id = int(st.pair_id)
                    except ValueError as exc:
                        rospy.logwarn_throttle(10, f"markers: pair {st.pair_id}: {exc}")
                elif st.pair_id < 0:
                    self.pair_id = -1
            specs += M.pair_markers(self.paths, int(st.playing), self.lang())
        self.publish(specs)

    def on_joints(self, js) -> None:
        now = rospy.get_time()
        if now - self.last_arm < self.arm_period:
            return
        index = {n: i for i, n in enumerate(js.name)}
        if not all(n in index for n in self.joint_names):
            return
        self.last_arm = now
        q = [js.position[index[n]] for n in self.joint_names]
        try:
            specs = self.M.arm_markers(q, self.parts.arm, self.parts.task.club_head)
        except ValueError:
            return
        self.publish(specs)

    def on_outcome(self, o) -> None:
        if not o.known or not (math.isfinite(o.rest_x) and math.isfinite(o.rest_y)) or o.movement not in (1, 2):
            return
        with self.lock:
            specs = self.M.ball_path_markers(int(o.movement), (o.rest_x, o.rest_y), bool(o.hit), self.parts.task,
                                             self.lang())
        self.publish(specs)


def main(argv: Optional[list] = None) -> int:
    """rosrun jaco_teach markers_node _teach_ns:=/teach"""
    rospy.init_node("teach_markers", argv=argv)
    try:
        MarkersNode()
    except Exception as exc:  # a sentence in the log instead of a traceback
        rospy.logfatal(f"teach_markers: cannot start: {exc}")
        return 1
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())

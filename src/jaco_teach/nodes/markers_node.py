"""The RViz marker node: what the robot is about to do, and what the ball did.

Subscribes to the teach node's latched state (``<teach_ns>/state``, jaco_teach/SessionState), its
outcomes (``<teach_ns>/outcome``, jaco_teach/MovementOutcome) and ``/joint_states``; publishes
``visualization_msgs/MarkerArray`` on ``~markers`` (latched): the table, hole and ball, the two
proposed club-head paths, the ball's path after each execution, the trial as text, and the arm as a
stick figure (the URDF has no visual geometry for RViz's RobotModel to draw). Every marker is
built by the ROS-free ``study.markers``, and ``study.marker_scene`` decides what to redraw; this node
only converts and publishes. The pair's weights come from the session's journal
(``SessionState.journal_path``), read as it grows, so RViz must run where the journal can be read (the
lab machine).

Parameters (private): ~teach_ns (default /teach), ~lang (de | en; empty = the session's),
~learner_config (learner YAML, empty = config/learner.yaml: must be the teach node's, whose ProMP
settings turn weights into movements), ~max_points (points per path, default 200), ~arm_rate (Hz of
the stick-figure arm, default 15; 0 = none).
"""
from __future__ import annotations

import sys
from typing import Any, Optional

import rospy


class MarkersNode:
    """State and outcome messages in, the scene's markers out: conversion only (``study.marker_scene``
    decides what to redraw)."""

    def __init__(self, scene: Any) -> None:
        from geometry_msgs.msg import Point
        from std_msgs.msg import ColorRGBA
        from visualization_msgs.msg import Marker, MarkerArray

        self.scene = scene
        self.Marker, self.MarkerArray, self.Point, self.ColorRGBA = Marker, MarkerArray, Point, ColorRGBA
        ns = scene.params.teach_ns.rstrip("/")
        self.pub = rospy.Publisher("~markers", MarkerArray, queue_size=5, latch=True)
        from jaco_teach.msg import MovementOutcome, SessionState
        self.publish(scene.start())
        rospy.Subscriber(f"{ns}/state", SessionState, self.on_state, queue_size=5)
        rospy.Subscriber(f"{ns}/outcome", MovementOutcome, self.on_outcome, queue_size=20)
        if scene.params.arm_period is not None:
            from sensor_msgs.msg import JointState
            rospy.Subscriber("/joint_states", JointState, self.on_joints, queue_size=1)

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
        """Publish ``specs`` (the scene's whole picture) as one MarkerArray."""
        if not specs:
            return
        stamp = rospy.Time.now()
        self.pub.publish(self.MarkerArray(markers=[self.to_msg(s, stamp) for s in specs]))

    # ---------------------------------------------------------------- callbacks
    def on_state(self, st) -> None:
        self.publish(self.scene.on_state(int(st.trial), int(st.n_trials), st.phase, int(st.playing),
                                         int(st.pair_id), st.journal_path, st.lang))

    def on_joints(self, js) -> None:
        self.publish(self.scene.on_joints(list(js.name), list(js.position), rospy.get_time()))

    def on_outcome(self, o) -> None:
        self.publish(self.scene.on_outcome(bool(o.known), int(o.movement), (o.rest_x, o.rest_y), bool(o.hit)))


def main(argv: Optional[list] = None) -> int:
    """rosrun jaco_teach markers_node _teach_ns:=/teach"""
    rospy.init_node("teach_markers", argv=argv)
    from jaco_teach.ros.log_bridge import install
    install()
    from jaco_teach.study.marker_scene import MarkersParams, compose_markers
    try:
        MarkersNode(compose_markers(MarkersParams.read(lambda name, default: rospy.get_param(f"~{name}", default))))
    except Exception as exc:  # a sentence in the log instead of a traceback
        rospy.logfatal(f"teach_markers: cannot start: {exc}")
        return 1
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())

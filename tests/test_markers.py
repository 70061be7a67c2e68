"""The RViz marker builder (study.markers, no ROS) and the node's conversion to visualization_msgs
(no roscore needed)."""
import json

import numpy as np
import pytest

from jaco_teach.task.learner_factory import default_parts
from jaco_teach.study import markers as M


@pytest.fixture(scope="module")
def parts():
    return default_parts()


def test_club_head_path_is_the_fk_of_the_mean_trajectory(parts):
    w = parts.initial_mean
    path = M.club_head_path(w, parts.model, parts.arm, parts.task.club_head, max_points=50)
    _, q, _ = parts.model.trajectory(w)
    assert path.shape == (50, 3)
    for i_path, i_q in ((0, 0), (-1, len(q) - 1)):      # subsampling keeps both ends
        T = parts.arm.fk(q[i_q])
        expect = T[:3, :3] @ np.asarray(parts.task.club_head) + T[:3, 3]
        assert np.allclose(path[i_path], expect, atol=1e-9)
    # the initial swing passes the ball: the path comes within the contact radius of it
    ball = np.array([*parts.task.ball, parts.task.table_z + parts.task.ball_radius])
    full = M.club_head_path(w, parts.model, parts.arm, parts.task.club_head, max_points=10_000)
    assert np.min(np.linalg.norm(full - ball, axis=1)) < parts.task.contact_radius + parts.task.ball_radius
    with pytest.raises(ValueError, match="finite"):
        M.club_head_path(np.full(w.size, np.nan), parts.model, parts.arm, parts.task.club_head)
    with pytest.raises(ValueError, match=f"{w.size} finite"):
        M.club_head_path(w[:-1], parts.model, parts.arm, parts.task.club_head)


def test_scene_markers_follow_the_task(parts):
    t = parts.task
    table, hole, ball = M.scene_markers(t)
    assert hole.position[:2] == tuple(t.hole) and hole.scale[0] == pytest.approx(2 * t.hole_radius)
    assert ball.position == (t.ball[0], t.ball[1], t.table_z + t.ball_radius)
    assert table.scale[:2] == pytest.approx((t.table_extent[1] - t.table_extent[0], t.table_extent[3] - t.table_extent[2]))
    assert all(s.frame == "j2n6s300_link_base" for s in (table, hole, ball))


def test_pair_markers_colours_and_the_movement_shown():
    p = np.array([[0, 0, 0.1], [0.1, 0, 0.1], [0.2, 0, 0.1]], float)
    specs = {(s.ns, s.id): s for s in M.pair_markers([p, p + 0.1], playing=2, lang="de")}
    one, two = specs[("club_path", 1)], specs[("club_path", 2)]
    assert one.colour[:3] == M.MOVEMENT_COLOURS[1] and two.colour[:3] == M.MOVEMENT_COLOURS[2]
    assert two.scale[0] > one.scale[0] and two.colour[3] == 1.0 and one.colour[3] < 1.0
    assert specs[("club_label", 2)].text == "Bewegung 2" and np.allclose(two.points, p + 0.1)
    none = M.pair_markers([None, p], lang="en")
    assert [(s.ns, s.id, s.kind) for s in none][:2] == [("club_path", 1, "delete"), ("club_label", 1, "delete")]
    assert none[-1].text == "Movement 2"


def test_ball_path_and_trial_text(parts):
    t = parts.task
    line, rest, label = M.ball_path_markers(1, (0.5, -0.3), False, t, "de")
    assert np.allclose(line.points[:, :2], [t.ball, (0.5, -0.3)]) and rest.position[:2] == (0.5, -0.3)
    assert label.text == "Bewegung 1: daneben"
    assert M.ball_path_markers(2, t.hole, True, t, "en")[2].text == "Movement 2: hit"
    with pytest.raises(ValueError, match="finite"):
        M.ball_path_markers(1, (float("nan"), 0.0), False, t)
    assert M.trial_text(3, 40, "executing_1", 1, t, "de").text == "Durchgang 3 von 40 · Bewegung 1 läuft"
    assert M.trial_text(3, 40, "awaiting_feedback", 0, t, "en").text == "Trial 3 of 40 · awaiting feedback"
    assert M.trial_text(0, 40, "idle", 0, t, "de").text == "nicht gestartet"
    assert {(s.ns, s.kind) for s in M.clear_ball_paths()} == {("ball_path", "delete"), ("ball_rest", "delete"),
                                                             ("ball_label", "delete")}


def test_journal_tail_reads_as_the_journal_grows(tmp_path):
    j = tmp_path / "P1.jsonl"

    def line(seq, typ, **f):
        return json.dumps({"v": 1, "seq": seq, "t": 1.0, "type": typ, "trial": 1, **f}) + "\n"
    j.write_text(line(0, "session_started") + line(1, "pair_proposed", pair_id=1, weights=[[1.0, 2.0], [3.0, 4.0]]))
    tail = M.JournalTail(str(j))
    assert tail.weights(1).tolist() == [[1.0, 2.0], [3.0, 4.0]] and tail.weights(2) is None
    with open(j, "a") as fh:           # a pair half written, garbage, a pair of the wrong shape
        fh.write('{"type": "pair_proposed", broken\n' + line(2, "pair_proposed", pair_id=3, weights=[[1.0]]))
        fh.write(line(3, "pair_proposed", pair_id=2, weights=[[5.0], [6.0]])[:30])
    assert tail.weights(2) is None and tail.skipped == 2
    with open(j, "a") as fh:
        fh.write(line(3, "pair_proposed", pair_id=2, weights=[[5.0], [6.0]])[30:])
    assert tail.weights(2).tolist() == [[5.0], [6.0]]
    j.write_text(line(0, "pair_proposed", pair_id=1, weights=[[9.0], [9.0]]))   # replaced (shorter)
    assert tail.weights(5) is None and tail.weights(1).tolist() == [[9.0], [9.0]]
    assert M.JournalTail(str(tmp_path / "missing.jsonl")).weights(1) is None


def test_the_node_converts_specs_to_visualization_msgs(parts):
    vm = pytest.importorskip("visualization_msgs.msg")
    from std_msgs.msg import ColorRGBA
    from geometry_msgs.msg import Point
    from jaco_teach.nodes.markers_node import MarkersNode
    node = object.__new__(MarkersNode)          # no rospy.init_node: conversion only
    node.Marker, node.MarkerArray, node.Point, node.ColorRGBA = vm.Marker, vm.MarkerArray, Point, ColorRGBA
    p = np.array([[0, 0, 0.1], [0.2, 0.1, 0.1]], float)
    line = node.to_msg(M.pair_markers([p, None], playing=1)[0], stamp=None)
    assert line.type == vm.Marker.LINE_STRIP and line.action == vm.Marker.ADD and line.ns == "club_path"
    assert [(q.x, q.y, q.z) for q in line.points] == [(0.0, 0.0, 0.1), (0.2, 0.1, 0.1)]
    assert line.header.frame_id == "j2n6s300_link_base" and line.color.b == pytest.approx(0.698)
    gone = node.to_msg(M.MarkerSpec("club_path", 2, "delete"), stamp=None)
    assert gone.action == vm.Marker.DELETE
    text = node.to_msg(M.trial_text(1, 40, "idle", 0, parts.task), stamp=None)
    assert text.type == vm.Marker.TEXT_VIEW_FACING and text.text == "Durchgang 1 von 40" and text.pose.orientation.w == 1


def test_the_stick_figure_arm(parts):
    q = np.asarray(parts.task.swing_joints[0], float)
    pts = M.arm_points(q, parts.arm, parts.task.club_head)
    assert pts.shape == (len(M.ARM_LINKS) + 1, 3)
    assert np.allclose(pts[0], 0.0)                                   # the base frame's origin
    assert np.allclose(pts[-2], parts.arm.fk(q)[:3, 3])               # the end effector
    # the club head is the club_head point of config/task.yaml, 0.30 m from the end effector
    assert np.linalg.norm(pts[-1] - pts[-2]) == pytest.approx(np.linalg.norm(parts.task.club_head))
    specs = M.arm_markers(q, parts.arm, parts.task.club_head)
    assert [s.kind for s in specs[:2]] == ["line_strip", "line_strip"] and len(specs) == 2 + len(M.ARM_LINKS)
    with pytest.raises(ValueError, match="6 finite"):
        M.arm_points([0.0] * 5, parts.arm, parts.task.club_head)

#!/usr/bin/env python3
"""Screenshots of RViz on the simulated session, without a display (docs/screenshots/rviz_*.png).

Run it under a virtual X server with software OpenGL:

    xvfb-run -a -s "-screen 0 1280x800x24" ./run.sh python tools/rviz_screenshot.py docs/screenshots

It starts its own ROS master on a free loopback port, launch/sim.launch (fake arm and driver in the
teach node, the minigolf judge, robot_state_publisher) and launch/rviz.launch, starts the session
through the teach node's services, and grabs the screen (xwd) twice: while movement 1 of trial 1 is
being shown, as its club head reaches the ball (its path drawn wide), and once it is done and
movement 2 begins (movement 1's ball path on the table, movement 2's path drawn wide). The fake arm's tracking check is widened for the picture (a loaded host
makes the real-time fake arm lag, and the session would pause), and a pause is resumed as an
experimenter would. Everything it started is stopped at the end; the journal goes to a temporary
folder.
"""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _grab(out: Path) -> None:
    # The whole virtual screen, cropped to what is not black (the RViz window).
    import numpy as np
    from PIL import Image
    sys.path.insert(0, str(HERE))
    from xwd_to_png import read_xwd
    with tempfile.NamedTemporaryFile(suffix=".xwd") as tmp:
        subprocess.run(["xwd", "-root", "-silent", "-out", tmp.name], check=True)
        img = read_xwd(tmp.name)
    ys, xs = np.nonzero(img.max(axis=2) > 0)
    Image.fromarray(img[:ys.max() + 1, :xs.max() + 1]).save(out, optimize=True)
    print(f"wrote {out}")


def main(argv) -> int:
    out_dir = Path(argv[0] if argv else "docs/screenshots")
    out_dir.mkdir(parents=True, exist_ok=True)
    if not os.environ.get("DISPLAY"):
        print("rviz_screenshot: no DISPLAY; run it under xvfb-run (see the docstring)", file=sys.stderr)
        return 2
    port = _free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1",
               LIBGL_ALWAYS_SOFTWARE="1")
    os.environ.update(env)
    tmp = Path(tempfile.mkdtemp(prefix="jaco_rviz_"))
    env["ROS_HOME"] = str(tmp / "ros_home")
    procs = []

    def start(*cmd: str) -> None:
        procs.append(subprocess.Popen(list(cmd), env=env, stdout=open(tmp / f"{len(procs)}.log", "w"),
                                      stderr=subprocess.STDOUT, start_new_session=True))
    try:
        start("roscore", "-p", str(port))
        import rosgraph
        deadline = time.monotonic() + 60
        while not rosgraph.is_master_online():
            if time.monotonic() > deadline:
                raise RuntimeError("the ROS master did not come up")
            time.sleep(0.5)
        # A picture needs no tracking check: on a loaded host the real-time fake arm lags and the
        # session would pause again and again (the teach node reads this parameter at start).
        import rospy
        rospy.set_param("/teach/sim_tracking_tolerance_deg", 60.0)
        start("roslaunch", "jaco_teach", "sim.launch", "participant:=RVIZ01", "group:=2", "lang:=de",
              f"journal_dir:={tmp / 'journals'}", "export_on_finish:=false", "seed:=3")
        start("roslaunch", "jaco_teach", "rviz.launch")
        from jaco_teach.study.interface import Phase
        from jaco_teach.ros.teach_client import RosTeachClient
        rospy.init_node("rviz_screenshot", anonymous=True, disable_signals=True)
        client = RosTeachClient("/teach", timeout=60.0)
        client.wait_for(lambda st: st is not None, 120.0)
        time.sleep(8.0)                     # RViz with software GL takes a while to come up
        reply = client.start_session()
        if not reply.ok:
            raise RuntimeError(f"start_session refused: {reply.message}")
        def until(pred, timeout: float = 900.0):
            # On a busy host the real-time fake arm lags and the driver pauses the session (did not
            # settle, lost feedback); resume, as the experimenter would, and keep waiting.
            deadline = time.monotonic() + timeout
            while True:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise TimeoutError("the session did not get there; see the logs")
                st = client.wait_for(lambda s: pred(s) or s.phase == Phase.PAUSED, left)
                if pred(st):
                    return st
                print(f"session paused ({st.last_error}); resuming")
                client.start_session()
                try:
                    client.wait_for(lambda s: s.phase != Phase.PAUSED, 10.0)
                except TimeoutError:
                    pass                    # the driver is still reconnecting; try again

        # Movement 1 as the club head reaches the ball (the arm first moves to the swing's start).
        import numpy as np
        from sensor_msgs.msg import JointState
        from jaco_teach.task.learner_factory import default_parts
        parts = default_parts()
        names = list(parts.arm.joint_names)
        ball = np.array([*parts.task.ball, parts.task.table_z + parts.task.ball_radius])
        latest = {}

        def on_joints(js) -> None:
            index = {n: i for i, n in enumerate(js.name)}
            if all(n in index for n in names):
                latest["q"] = np.array([js.position[index[n]] for n in names])
        rospy.Subscriber("/joint_states", JointState, on_joints, queue_size=1)

        def near_ball(st) -> bool:
            if not (st.trial == 1 and st.playing == 1 and "q" in latest):
                return False
            head = parts.arm.point_batch(latest["q"][None, :], np.asarray(parts.task.club_head, float))[0]
            return float(np.linalg.norm(head - ball)) < 0.12
        deadline = time.monotonic() + 900
        while not near_ball(client.state()):
            st = client.state()
            if time.monotonic() > deadline:
                raise TimeoutError("movement 1 never reached the ball; see the logs")
            if st.phase == Phase.PAUSED:
                until(lambda s: s.trial == 1 and s.playing == 1)      # resumes
            time.sleep(0.02)
        time.sleep(0.3)                     # RViz draws a few frames a second in software
        _grab(out_dir / "rviz_sim_de_playing.png")
        # movement 1 done, its ball path drawn, movement 2 about to be shown
        until(lambda st: st.trial == 1 and st.outcomes and st.outcomes[0] is not None and st.playing == 2)
        time.sleep(2.0)
        _grab(out_dir / "rviz_sim_de.png")
        return 0
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
        for p in reversed(procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
        print(f"logs in {tmp}")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

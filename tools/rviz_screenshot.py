#!/usr/bin/env python3
"""Screenshots of RViz on the simulated session, without a display (docs/screenshots/rviz_*.png).

Run it under a virtual X server with software OpenGL:

    xvfb-run -a -s "-screen 0 1280x800x24" ./run.sh python tools/rviz_screenshot.py docs/screenshots

It starts its own ROS master on a free loopback port, launch/sim.launch (fake arm and driver in the
teach node, the minigolf judge, robot_state_publisher) and launch/rviz.launch, starts the session
through the teach node's services, and grabs the screen (xwd) twice: while movement 2 of trial 1 is
being shown (its path drawn wide, movement 1's ball path on the table), and when the pair awaits
feedback (both ball paths). The fake arm's tracking check is widened for the picture (a loaded host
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
        from jaco_teach.study.ros_client import RosTeachClient
        rospy.init_node("rviz_screenshot", anonymous=True, disable_signals=True)
        client = RosTeachClient("/teach", timeout=60.0)
        client.wait_for(lambda st: st is not None, 120.0)
        time.sleep(8.0)                     # RViz with software GL takes a while to come up
        reply = client.start_session()
        if not reply.ok:
            raise RuntimeError(f"start_session refused: {reply.message}")
        def until(pred, timeout: float = 240.0):
            # On a busy host the fake arm's tracking check can pause the session; resume, as the
            # experimenter would, and keep waiting.
            deadline = time.monotonic() + timeout
            while True:
                left = max(1.0, deadline - time.monotonic())
                st = client.wait_for(lambda s: pred(s) or s.phase == Phase.PAUSED, left)
                if pred(st):
                    return st
                print(f"session paused ({st.last_error}); resuming")
                client.start_session()
                client.wait_for(lambda s: s.phase != Phase.PAUSED, 30.0)

        until(lambda st: st.trial == 1 and st.playing == 2)
        time.sleep(1.5)                     # mid-movement
        _grab(out_dir / "rviz_sim_de_playing.png")
        until(lambda st: st.trial == 1 and st.phase == Phase.AWAITING_FEEDBACK)
        time.sleep(3.0)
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

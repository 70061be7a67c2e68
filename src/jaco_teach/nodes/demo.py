"""``scripts/demo``: a whole simulated study session over ROS, as the lab would run one.

It starts its own ROS master and the sim stack (launch/sim.launch: fake arm and driver, teach node
with the minigolf judge, robot_state_publisher) on loopback on a free port, then plays a simulated
Group 2 participant (jaco_teach.task.participants) through the same ROS services the GUI uses: it
watches /teach/state, sees where each ball went, and answers with a preference plus guidance,
correction, fallback save and load, exploration and speed by the participant's documented rules. One
line per trial, a summary, and the paths of the journal, the bag and the CSV.

The fake arm and the driver run in lockstep on simulated time (the teach node publishes ``/clock``),
as fast as the CPU allows: the same seed gives the same trials, hits and summary at any host load.
``--real-time`` paces the simulation at wall-clock speed instead (the GUI does so for a person).

Run: ``./run.sh scripts/demo`` (``--fast``: the kinematic arm instead of the fake arm; ``--gui``: open
the participant window and the experimenter panel on the same stack and let a person take part instead
of the simulated participant; ``--help`` for the rest).
"""
from __future__ import annotations

import argparse
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path
from typing import Optional, Sequence


ARMS = {"sim": "fake arm + driver in the teach node (in-process CAN bus, real protocol bytes)",
        "driver": "driver node + fake arm (in-process CAN bus, real protocol bytes)"}


def free_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago (the master binds it right after)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _default_out() -> Path:
    root = Path(os.environ.get("JACO_TEACH_ROOT") or Path.cwd())
    return root / ".build" / "demo" / time.strftime("run-%Y%m%d-%H%M%S")


class Stack:
    """roslaunch of sim.launch with its own master on ``port``; its output goes to ``log_path``."""

    def __init__(self, port: int, args: Sequence[str], log_path: Path) -> None:
        self.port = port
        self.uri = f"http://127.0.0.1:{port}"
        self.log_path = log_path
        env = dict(os.environ, ROS_MASTER_URI=self.uri, ROS_IP="127.0.0.1", ROS_HOSTNAME="127.0.0.1")
        self._log = open(log_path, "w")
        # Own process group: on exit the whole launch (master, nodes) is stopped by this id, nothing else.
        self.proc = subprocess.Popen(["roslaunch", "-p", str(port), "jaco_teach", "sim.launch", *args],
                                     env=env, stdout=self._log, stderr=subprocess.STDOUT,
                                     start_new_session=True)

    def wait_master(self, timeout: float) -> None:
        import rosgraph
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"roslaunch exited with code {self.proc.returncode}:\n{self.tail()}")
            if rosgraph.is_master_online(self.uri):
                return
            time.sleep(0.2)
        raise RuntimeError(f"no ROS master on {self.uri} after {timeout:.0f} s:\n{self.tail()}")

    def tail(self, n: int = 30) -> str:
        try:
            return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-n:])
        except OSError:
            return ""

    def stop(self) -> None:
        if self.proc.poll() is None:
            for sig, wait in ((signal.SIGINT, 20.0), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
                try:
                    os.killpg(self.proc.pid, sig)
                except ProcessLookupError:
                    break
                try:
                    self.proc.wait(timeout=wait)
                    break
                except subprocess.TimeoutExpired:
                    continue
        self._log.close()


def run_participant(client, n_trials: int, seed: int, trial_timeout: float, out=print) -> dict:
    """Play the simulated Group 2 participant (seed ``seed``, config/task.yaml) through ``client`` (a
    TeachClient with wait_for): :func:`jaco_teach.study.sim_participant.play_session`, which says what
    it returns and how a restarted teach node is handled (scripts/kill_restart_check)."""
    from jaco_teach.study.sim_participant import play_session
    from jaco_teach.task.participants import SimulatedParticipant, participant_params
    from jaco_teach.task.settings import load_task_config
    task = load_task_config()
    person = SimulatedParticipant(2, seed, task, participant_params(task.participants))
    return play_session(client, person, task, n_trials, trial_timeout, out=out)


def _exit_on_signal() -> None:
    """Turn SIGTERM and SIGHUP (a closed terminal, a killed make) into SystemExit, so that the
    ``finally`` that stops the ROS stack runs instead of leaving it orphaned."""
    def handler(signum, _frame):
        raise SystemExit(128 + signum)
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, handler)


def wait_for_person(client, stack: "Stack", journal: Path) -> int:
    """GUI mode: a person runs the session from the windows; return when it is finished or the stack ends."""
    from jaco_teach.study.interface import Phase
    print("demo: the participant window and the experimenter panel are open; press Start in the panel. "
          "Ctrl+C here ends the demo (the journal is kept and resumed next time).")
    while stack.proc.poll() is None:
        try:
            client.wait_for(lambda st: st.phase == Phase.FINISHED, 1.0)
            break
        except TimeoutError:
            continue
    stack.stop()
    print(f"journal: {journal}")
    for suffix in (".bag", ".csv"):
        if journal.with_suffix(suffix).exists():
            print(f"{suffix[1:]}:{' ' * (8 - len(suffix))}{journal.with_suffix(suffix)}")
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    from jaco_teach.study.settings import load_study_settings
    cfg = load_study_settings()
    ap = argparse.ArgumentParser(description="Run a whole simulated Group 2 session over ROS on the fake arm.")
    ap.add_argument("--out", type=Path, default=None, help="output folder (default .build/demo/run-<time>)")
    ap.add_argument("--trials", type=int, default=cfg.demo_n_trials, help="trials (default %(default)s)")
    ap.add_argument("--participant", default=cfg.demo_participant, help="pseudonymous id (default %(default)s)")
    ap.add_argument("--seed", type=int, default=cfg.demo_seed, help="simulated participant's seed")
    ap.add_argument("--fast", action="store_true", help="kinematic arm (no fake arm, no driver): seconds, not minutes")
    ap.add_argument("--arm", choices=sorted(ARMS), default="sim",
                    help="sim (default): fake arm + driver inside the teach node; driver: the driver node")
    ap.add_argument("--gui", action="store_true",
                    help="open the GUI (needs a display) and wait for a person to finish the session")
    ap.add_argument("--real-time", action="store_true",
                    help="pace the simulation at wall-clock speed (default: as fast as the CPU allows; with --gui: real time)")
    a = ap.parse_args(argv)
    if a.gui and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        ap.error("--gui needs a display (DISPLAY or WAYLAND_DISPLAY); without one the simulated participant plays")
    if a.trials < 1:
        ap.error("--trials must be at least 1")
    out = (a.out or _default_out()).resolve()
    out.mkdir(parents=True, exist_ok=True)
    journal = out / f"{a.participant}.jsonl"
    if journal.exists():
        print(f"demo: {journal} exists; choose a fresh --out (a journal there would be resumed)", file=sys.stderr)
        return 2
    port = free_port()
    arm = "kinematic" if a.fast else a.arm
    os.environ.update(ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1", ROS_HOSTNAME="127.0.0.1")
    os.environ.setdefault("ROS_HOME", str(out / "ros_home"))
    print(f"demo: ROS master on http://127.0.0.1:{port} (loopback), arm: "
          f"{'kinematic (--fast)' if a.fast else ARMS[a.arm]}; output in {out}")
    stack = Stack(port, [f"participant:={a.participant}", "group:=2", f"n_trials:={a.trials}",
                         f"journal_dir:={out}", f"arm:={arm}", "kinematic_time_scale:=0.0",
                         "export_on_finish:=true", f"gui:={'true' if a.gui else 'false'}",
                         f"real_time:={'true' if (a.real_time or a.gui) else 'false'}"],
                  out / "roslaunch.log")
    t0 = time.monotonic()
    _exit_on_signal()
    try:
        stack.wait_master(30.0)
        import rospy
        from jaco_teach.ros.teach_client import RosTeachClient
        rospy.init_node("demo_participant", disable_signals=True)
        from jaco_teach.ros.log_bridge import install
        install()     # the core's logging reaches rosout
        client = RosTeachClient("/teach", timeout=cfg.demo_call_timeout)
        try:
            client.wait_for(lambda st: True, 60.0)
        except TimeoutError:
            raise RuntimeError(f"the teach node did not come up:\n{stack.tail()}") from None
        if a.gui:
            return wait_for_person(client, stack, journal)
        res = run_participant(client, a.trials, a.seed, cfg.demo_trial_timeout)
        bag, csv_path = journal.with_suffix(".bag"), journal.with_suffix(".csv")
        deadline = time.monotonic() + 60
        while not (bag.exists() and csv_path.exists()) and time.monotonic() < deadline:
            time.sleep(0.2)
        if not (bag.exists() and csv_path.exists()):
            from jaco_teach.study.export import export_bag, export_csv
            export_bag(journal, bag, overwrite=True)
            export_csv(journal, csv_path)
    except (RuntimeError, TimeoutError) as exc:
        print(f"demo: failed: {exc}", file=sys.stderr)
        print(f"demo: launch log: {stack.log_path}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("demo: interrupted; the journal so far is kept", file=sys.stderr)
        return 130
    finally:
        # The stack runs in its own session (so that stopping it touches nothing else): it must be
        # stopped on every way out, a SIGTERM or SIGHUP included (see _exit_on_signal).
        stack.stop()
    u = res["usage"]
    mins = (time.monotonic() - t0) / 60
    n_mov = 2 * a.trials
    print()
    print(f"summary: {res['hits']} hits in {n_mov} movements; {res['trials_with_hit']} of {a.trials} trials with a hit")
    print(f"  first hit: movement {res['first_hit_movement'] or f'never (coded {n_mov + 1})'}"
          f" / trial {res['first_hit_trial'] or f'never (coded {a.trials + 1})'};"
          f" closest approach {res['best_distance']:.3f} m")
    print(f"  modalities: guidance {u['guidance']}, correction {u['correction']}, save fallback {u['save_fallback']}, "
          f"load fallback {u['load_fallback']}, speed {u['speed']}, exploration {u['exploration']}, "
          f"demonstration 0 ({u['demonstration_skipped']} skipped)")
    if u["arm_resumes"] or u["refused"]:
        print(f"  arm pauses resumed: {u['arm_resumes']}; refused controls: {u['refused']}")
    print(f"  {mins:.1f} min")
    print(f"journal: {journal}")
    print(f"bag:     {journal.with_suffix('.bag')}   (rosbag info {journal.with_suffix('.bag')})")
    print(f"csv:     {journal.with_suffix('.csv')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

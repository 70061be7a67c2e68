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
import math
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path
from typing import List, Optional, Sequence

import numpy as np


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


def to_putt(outcome, task):
    """interface.Outcome as the simulated participant's PuttOutcome (what they see of the ball)."""
    from jaco_teach.task.minigolf import PuttOutcome
    hole = np.asarray(task.hole, float)
    rest = np.asarray(outcome.rest if outcome.rest is not None else task.ball, float)
    rd = float(np.hypot(*(rest - hole)))
    contact = outcome.contact if outcome.contact is not None else True
    closest = float(outcome.distance) if outcome.distance is not None else rd
    return PuttOutcome(bool(contact), None, (0.0, 0.0), bool(outcome.hit), closest,
                       (float(rest[0]), float(rest[1])), rd, False, None)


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


def _fmt_dist(o) -> str:
    if o is None or o.distance is None:
        return "  -  "
    return f"{o.distance:.3f}"


class _Restarted(Exception):
    """The teach node went away mid-trial (killed, restarted) and came back resumed from its journal."""


def _transport_failure(reply) -> bool:
    # RosTeachClient's words for a call that never reached a live node or lost its answer
    return (not reply.ok) and ("not reachable" in reply.message or "failed:" in reply.message)


def run_participant(client, n_trials: int, seed: int, trial_timeout: float, out=print) -> dict:
    """Play the simulated Group 2 participant through ``client`` (a TeachClient with wait_for).

    A teach node that dies and comes back (resumed from its journal) is handled as the lab would: the
    experimenter resumes, and the participant answers the trial again with the answer already given, so
    the learner sees the same feedback as in an uninterrupted run (scripts/kill_restart_check)."""
    from jaco_teach.study.interface import Phase
    from jaco_teach.task.participants import SimulatedParticipant, participant_params
    from jaco_teach.task.settings import load_task_config
    task = load_task_config()
    person = SimulatedParticipant(2, seed, task, participant_params(task.participants))
    usage = {k: 0 for k in ("guidance", "correction", "save_fallback", "load_fallback", "speed",
                            "exploration", "demonstration_skipped", "arm_resumes", "refused", "restarts")}
    hits_m: List[bool] = []
    rows = []
    answers: dict = {}    # trial -> (answer, outcomes seen): given once, reused after a restart

    def checked(reply):
        if _transport_failure(reply):
            raise _Restarted(reply.message)
        return reply

    def await_trial(k: int, any_later: bool = False):
        failures = 0
        for _ in range(8):
            st = client.wait_for(lambda st: (st.phase == Phase.AWAITING_FEEDBACK
                                             and (st.trial == k or (any_later and st.trial > k)))
                                 or st.phase in (Phase.PAUSED, Phase.FINISHED), trial_timeout)
            if st.phase == Phase.AWAITING_FEEDBACK:
                return st
            if st.phase == Phase.FINISHED:
                if any_later:
                    return st
                raise RuntimeError(f"session finished early, at trial {st.trial}: {st.last_message}")
            # A paused session (an arm failure, or a teach node resumed from its journal): resume as the
            # experimenter would, once the session says the arm is back (or gave up waiting for it)
            out(f"            {st.last_error or st.last_message or 'paused'}; resuming once the arm is back")
            st = client.wait_for(lambda s: not s.waiting_for_arm, trial_timeout)
            usage["arm_resumes"] += 1
            failures += 1
            if failures >= 2 and st.speed - 0.2 >= st.speed_min and not st.resumed:
                # The experimenter's rule: a pair the arm failed twice is shown slower (the fake arm,
                # like the real one, cannot follow every swing the velocity check lets through).
                r = client.set_speed(round(st.speed - 0.2, 6))
                out(f"            experimenter: speed {st.speed - 0.2:.2f} ({'ok' if r.ok else r.message})")
            r = client.start_session()
            if not r.ok and not _transport_failure(r):
                raise RuntimeError(f"cannot resume: {r.message}")
            client.wait_for(lambda s: s.phase != Phase.PAUSED, trial_timeout)
        raise RuntimeError(f"trial {k}: the arm failed repeatedly")

    def play(k: int, st, load_next: bool) -> bool:
        """One trial from its pair awaiting feedback; returns whether the next trial loads the fallback."""
        used: List[str] = []
        if load_next:
            r = checked(client.load_fallback())
            if r.ok:
                usage["load_fallback"] += 1
                used.append("load_fallback")
                client.wait_for(lambda s, pid=st.pair_id: s.pair_id != pid or s.phase != Phase.AWAITING_FEEDBACK,
                                trial_timeout)
                st = await_trial(k)
            else:
                usage["refused"] += 1
        if k not in answers:
            outs = [to_putt(o, task) if o is not None else None for o in st.outcomes]
            if any(o is None for o in outs):
                raise RuntimeError(f"trial {k}: the judge gave no outcome: {st.outcomes}")
            answers[k] = (person.answer((outs[0], outs[1]), k, st.n_fallbacks > 0)[0], st.outcomes)
        ans, seen = answers[k]
        if ans.speed is not None and abs(ans.speed - st.speed) > 1e-9:
            r = checked(client.set_speed(ans.speed))
            usage["speed" if r.ok else "refused"] += 1
            used.append(f"speed {ans.speed:.1f}")
        if ans.exploration is not None:
            r = checked(client.set_exploration(ans.exploration))
            usage["exploration" if r.ok else "refused"] += 1
            used.append(f"exploration {ans.exploration}")
        for name, flags in (("guidance", ans.guidance), ("correction", ans.correction),
                            ("save_fallback", ans.save_fallback)):
            if any(flags):
                usage[name] += sum(flags)
                used.append(f"{name} " + "+".join(str(i + 1) for i in range(2) if flags[i]))
        if ans.demonstrate_best:
            usage["demonstration_skipped"] += 1
            used.append("(demonstration skipped: needs a hand on the arm)")
        r = checked(client.submit_feedback(ans.preference, ans.guidance, ans.correction, ans.save_fallback))
        if not r.ok:
            latest = client.wait_for(lambda s: True, trial_timeout)
            if latest.phase == Phase.PAUSED:
                raise _Restarted(r.message)   # the node came back paused between our look and our call
            raise RuntimeError(f"trial {k}: feedback refused: {r.message}")
        record(k, ans, seen, st.speed, used)
        return bool(ans.load_fallback)

    def record(k, ans, seen, speed, used) -> None:
        o1, o2 = seen
        hits_m.extend([o1.hit, o2.hit])
        hit = "HIT " + "+".join(str(i + 1) for i, o in enumerate((o1, o2)) if o.hit) if (o1.hit or o2.hit) else "miss"
        out(f"trial {k:2d}/{n_trials}  pref {ans.preference:<6s}  {hit:<8s} dist {_fmt_dist(o1)} / {_fmt_dist(o2)} m"
            f"  speed {speed:.2f}  used: {', '.join(used) if used else '-'}")
        rows.append({"trial": k, "preference": ans.preference, "hit": o1.hit or o2.hit,
                     "distance": (o1.distance, o2.distance), "used": used})

    r = client.start_session()
    if not r.ok:
        raise RuntimeError(f"start_session refused: {r.message}")
    load_next = False
    k = 1
    while k <= n_trials:
        try:
            load_next = play(k, await_trial(k), load_next)
            k += 1
        except _Restarted as exc:
            usage["restarts"] += 1
            out(f"            teach node restarted ({exc}); resuming trial {k}")
            st = await_trial(k, any_later=True)
            if st.trial > k or st.phase == Phase.FINISHED:
                # our feedback was journaled before the node went away: the trial is done
                ans, seen = answers[k]
                record(k, ans, seen, st.speed, ["(answered before the restart)"])
                load_next = bool(ans.load_fallback)
                k += 1
    client.wait_for(lambda st: st.phase == Phase.FINISHED, trial_timeout)
    first_m = next((i + 1 for i, h in enumerate(hits_m) if h), None)
    first_t = next((r["trial"] for r in rows if r["hit"]), None)
    return {"rows": rows, "usage": usage, "hits": int(sum(hits_m)), "trials_with_hit": sum(r["hit"] for r in rows),
            "first_hit_movement": first_m, "first_hit_trial": first_t,
            "best_distance": min((d for r in rows for d in r["distance"] if d is not None), default=math.nan)}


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

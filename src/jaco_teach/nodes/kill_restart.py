"""``scripts/kill_restart_check``: SIGKILL the teach node or the driver node at random points of a fake-arm
session over ROS, let roslaunch restart it, and check that nothing accepted was lost and that the learner
ends identical to an uninterrupted run of the same seed.

Each run starts its own master and the sim stack with ``arm:=driver`` (the driver node with the fake arm
in lockstep on simulated time, and the teach node commanding it over ROS), both nodes with respawn, and
plays the demo's simulated Group 2 participant. At a random trial, after a random wall-clock delay, it
kills one of the two nodes (alternating, or as ``--node`` says). After the run it checks:
- **nothing lost**: the journal as it was on disk just before the kill is a prefix of the final journal;
- **the learner identical**: the learner state after each of the 40 feedbacks (re-derived from the
  journal's events, which a version-2 journal holds instead of a snapshot per feedback) equals the
  uninterrupted reference run's, byte for byte, and so does the last state the session journaled itself;
- the session finished all its trials.

Run: ``./run.sh scripts/kill_restart_check --runs 10`` (about 3 minutes a run on this machine).
"""
from __future__ import annotations

import argparse
import json
import os
import random
import signal
import sys
import threading
import time
import xmlrpc.client
from pathlib import Path
from typing import List, Optional, Sequence

from jaco_teach.nodes.demo import Stack, free_port, run_participant
from jaco_teach.study.journal import scan


def _events(path: Path) -> List[dict]:
    """Complete lines of the journal as they are on disk now: the journal's one reader, which leaves out
    only a torn last line (damage anywhere else is an error, not a line quietly skipped)."""
    if not path.exists():
        return []
    return scan(path.read_bytes(), str(path))[0]


def _node_pid(master_uri: str, name: str) -> int:
    import rosgraph
    api = rosgraph.Master("/kill_restart_check", master_uri=master_uri).lookupNode(name)
    code, _, pid = xmlrpc.client.ServerProxy(api).getPid("/kill_restart_check")
    if code != 1:
        raise RuntimeError(f"{name} did not give its pid")
    return int(pid)


def one_run(out_dir: Path, participant: str, trials: int, seed: int, timeout: float, kill: Optional[str],
            kill_trial: int, kill_delay: float, log=print) -> dict:
    """One session; ``kill``: None, "/teach" or "/driver", killed at ``kill_trial`` + ``kill_delay`` s."""
    import rospy
    from jaco_teach.ros.teach_client import RosTeachClient

    out_dir.mkdir(parents=True, exist_ok=True)
    journal = out_dir / f"{participant}.jsonl"
    port = free_port()
    os.environ.update(ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1", ROS_HOSTNAME="127.0.0.1")
    os.environ["ROS_HOME"] = str(out_dir / "ros_home")
    stack = Stack(port, [f"participant:={participant}", "group:=2", f"n_trials:={trials}", f"journal_dir:={out_dir}",
                         "arm:=driver", "respawn_teach:=true", "respawn_driver:=true", "export_on_finish:=false"],
                  out_dir / "roslaunch.log")
    result = {"killed": kill, "kill_trial": kill_trial, "before": [], "error": ""}
    try:
        stack.wait_master(30.0)
        rospy.init_node("kill_restart_participant", disable_signals=True)
        from jaco_teach.ros.log_bridge import install
        install()     # the core's logging reaches rosout
        client = RosTeachClient("/teach", timeout=60.0)
        client.wait_for(lambda st: True, 120.0)
        killer = None
        if kill:
            def do_kill():
                try:
                    # ``timeout`` is one trial's budget: reaching trial k takes k of them at most
                    client.wait_for(lambda st: st.trial >= kill_trial, timeout * (kill_trial + 1))
                    time.sleep(kill_delay)
                    pid = _node_pid(stack.uri, kill)
                    result["before"] = _events(journal)
                    os.kill(pid, signal.SIGKILL)
                    result["killed_at_event"] = len(result["before"])
                except Exception as exc:  # reported, and the run's checks fail on it
                    result["error"] = f"kill failed: {exc}"
            killer = threading.Thread(target=do_kill, daemon=True)
            killer.start()
        res = run_participant(client, trials, seed, timeout, out=lambda s: None)
        if killer is not None:
            killer.join(10.0)
        result["restarts"] = res["usage"]["restarts"]
        result["hits"] = res["hits"]
    except (RuntimeError, TimeoutError) as exc:
        result["error"] = f"{type(exc).__name__}: {exc}"
    finally:
        stack.stop()
    result["after"] = _events(journal)
    return result


def run_in_subprocess(out_dir: Path, participant: str, trials: int, seed: int, timeout: float,
                      kill: Optional[str], kill_trial: int, kill_delay: float) -> dict:
    """:func:`one_run` in a fresh process: rospy joins one master per process, each run has its own."""
    import subprocess
    out_dir.mkdir(parents=True, exist_ok=True)
    spec = {"out_dir": str(out_dir), "participant": participant, "trials": trials, "seed": seed, "timeout": timeout,
            "kill": kill, "kill_trial": kill_trial, "kill_delay": kill_delay}
    res_path = out_dir / "result.json"
    proc = subprocess.run([sys.executable, "-m", "jaco_teach.nodes.kill_restart", "--one-run", json.dumps(spec)],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if not res_path.exists():
        return {"killed": kill, "kill_trial": kill_trial, "before": [], "after": [],
                "error": f"run process exited {proc.returncode}: {proc.stdout[-2000:]}"}
    return json.loads(res_path.read_text())


def learner_history(events: List[dict]) -> List[str]:
    """The learner's JSON after each feedback, re-derived from the journal's events (a version-2 journal
    holds a snapshot only every few trials; ``resume.states_after_feedback``)."""
    from jaco_teach.study.ports import RealLearnerFactory
    from jaco_teach.study.resume import states_after_feedback
    return states_after_feedback(events, RealLearnerFactory())


def last_snapshot(events: List[dict]) -> Optional[str]:
    """The last learner state the session itself journaled (at its end: what the running learner was)."""
    return next((e["state"] for e in reversed(events) if e["type"] == "learner_state"), None)


def check(run: dict, reference: List[str], trials: int, reference_last: Optional[str] = None) -> List[str]:
    """What is wrong with ``run`` against the reference learner history (empty: nothing); also the last
    journaled learner state against ``reference_last`` when given."""
    problems = []
    if run["error"]:
        problems.append(run["error"])
    after, before = run["after"], run["before"]
    if after[:len(before)] != before:
        problems.append(f"accepted events lost or changed: the {len(before)} events before the kill are not a prefix")
    learned = learner_history(after)
    if len(learned) != trials:
        problems.append(f"{len(learned)} of {trials} feedbacks journaled")
    same = sum(a == b for a, b in zip(learned, reference))
    if same != min(len(learned), len(reference)) or len(learned) != len(reference):
        first = next((i for i, (a, b) in enumerate(zip(learned, reference)) if a != b), min(len(learned), len(reference)))
        problems.append(f"learner differs from the uninterrupted run from feedback {first + 1} on")
    if reference_last is not None and last_snapshot(after) != reference_last:
        problems.append("the learner the session journaled last differs from the uninterrupted run's")
    if not any(e["type"] == "session_finished" for e in after):
        problems.append("the session did not finish")
    return problems


def main(argv: Optional[Sequence[str]] = None) -> int:
    from jaco_teach.study.settings import load_study_settings
    cfg = load_study_settings()
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=10, help="interrupted runs (default %(default)s)")
    ap.add_argument("--node", choices=("teach", "driver", "both"), default="both",
                    help="which node to kill (both: alternate; default %(default)s)")
    ap.add_argument("--trials", type=int, default=cfg.demo_n_trials, help="trials per run (default %(default)s)")
    ap.add_argument("--seed", type=int, default=cfg.demo_seed, help="simulated participant's seed")
    ap.add_argument("--kill-seed", type=int, default=0, help="seed of the kill points (default %(default)s)")
    ap.add_argument("--out", type=Path, default=None, help="output folder (default .build/kill_restart/<time>)")
    ap.add_argument("--one-run", default=None, help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.one_run is not None:
        spec = json.loads(a.one_run)
        out_dir = Path(spec.pop("out_dir"))
        res = one_run(out_dir, **spec)
        (out_dir / "result.json").write_text(json.dumps(res))
        return 0
    root = Path(os.environ.get("JACO_TEACH_ROOT") or Path.cwd())
    out = (a.out or root / ".build" / "kill_restart" / time.strftime("run-%Y%m%d-%H%M%S")).resolve()
    rng = random.Random(a.kill_seed)
    participant = cfg.demo_participant
    timeout = cfg.demo_trial_timeout
    print(f"kill_restart_check: {a.runs} runs of {a.trials} trials; output in {out}", flush=True)
    ref = run_in_subprocess(out / "reference", participant, a.trials, a.seed, timeout, None, 0, 0.0)
    reference = learner_history(ref["after"])
    reference_last = last_snapshot(ref["after"])
    ref_problems = [p for p in check(ref, reference, a.trials) if "learner differs" not in p]
    if ref_problems:
        print(f"reference run failed: {'; '.join(ref_problems)}", file=sys.stderr)
        return 1
    print(f"reference: {a.trials} trials, {ref['hits']} hits, {len(ref['after'])} events", flush=True)
    failed = 0
    for i in range(a.runs):
        node = {"teach": "/teach", "driver": "/driver"}.get(a.node) or ("/teach", "/driver")[i % 2]
        k = rng.randint(1, a.trials)
        delay = rng.uniform(0.0, 2.0)
        t0 = time.monotonic()
        run = run_in_subprocess(out / f"run{i + 1:02d}", participant, a.trials, a.seed, timeout, node, k, delay)
        problems = check(run, reference, a.trials, reference_last)
        failed += bool(problems)
        print(f"run {i + 1:2d}: SIGKILL {node} in trial {k} (+{delay:.2f} s, after event {run.get('killed_at_event', '?')})"
              f"; restarts seen {run.get('restarts', '?')}; {len(run['after'])} events; "
              f"{'ok' if not problems else 'FAILED: ' + '; '.join(problems)} ({(time.monotonic() - t0) / 60:.1f} min)",
              flush=True)
    print(f"summary: {a.runs - failed} of {a.runs} interrupted runs finished {a.trials} trials with nothing lost "
          f"and the learner identical to the uninterrupted run")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

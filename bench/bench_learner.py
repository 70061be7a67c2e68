"""Learner latency (issues 3 and 16): time from a participant's feedback to the next checked pair being
ready (PIBB^2 update + two draws, redraws included, trajectories generated, speed factor applied within
the rate ceiling, safety check with batch FK). Measured along real simulated sessions (Group 2
participants, 40 trials each, so the kept history grows to 80 samples) in the shipped world and in the
first development worlds of config/worlds.yaml; the judge's minigolf time is not counted. One core.

Also the stale history (issue 16, measured, not timed): the share of the mean's weight held by samples
more than 20 updates old after 400 and 4000 updates of one simulated Group-2 participant in the shipped
world, for the paper's rule (keep all) and the bounded histories of pibb.history.

And the same latency as the study has it (issue 20): through the Session, from submit_feedback to the
next pair's publication (feedback journaled and fsynced, learner update, the learner snapshot when one
is due, the draw and check, pair_proposed journaled and fsynced), on an ext4 folder beside the
checkout, with an instant arm (KinematicArm) and the minigolf judge rating what it followed."""
from __future__ import annotations

import os
import statistics
import tempfile
import threading
import time
from pathlib import Path
from dataclasses import replace

import numpy as np

from timing import fmt, load_average, table

from jaco_teach.task.learner_factory import default_parts, make_learner
from jaco_teach.learning.feedback import Feedback
from jaco_teach.learning.learner import Learner
from jaco_teach.task.execution import judge
from jaco_teach.task.participants import SimulatedParticipant, participant_params

SESSIONS, TRIALS = 8, 40
WORLDS = ("development:0", "development:1", "development:2", "development:3")


def _session(parts, seed: int, lat: list, upd: list, prop: list, redraws: list, cpu: list) -> None:
    lr = make_learner(seed, parts)
    person = SimulatedParticipant(2, seed + 1, parts.task, participant_params(parts.task.participants))
    pair = lr.propose_pair()
    for trial in range(1, TRIALS + 1):
        outs = [judge(tr.t, tr.q, parts.arm, parts.task) for tr in pair.trajectories]
        ans, _ = person.answer((outs[0], outs[1]), trial, lr.n_fallbacks() > 0,
                               applied=(pair.trajectories[0].speed, pair.trajectories[1].speed))
        f = Feedback(ans.preference, ans.guidance, ans.correction, ans.save_fallback)
        c0, t0 = time.process_time(), time.perf_counter()
        lr.give_feedback(pair.pair_id, f)
        t1 = time.perf_counter()
        pair = lr.propose_pair()
        t2, c2 = time.perf_counter(), time.process_time()
        lat.append(t2 - t0)
        upd.append(t1 - t0)
        prop.append(t2 - t1)
        cpu.append(c2 - c0)
        redraws.append(sum(pair.redraws))
        if ans.speed is not None:
            lr.set_speed(ans.speed)     # the pending pair is retimed; not part of the measured path
        if ans.exploration is not None:
            lr.set_exploration(ans.exploration)


SESSION_PATH_SESSIONS = 3


def _through_session(seed: int, folder: Path, learners, lat: list, submit: list, fsyncs: list) -> None:
    """One 40-trial Group-2 session through the Session with an fsynced journal; appends per trial the
    seconds from submit_feedback to the next pair's publication (lat) and of the call itself (submit)."""
    from jaco_teach.study.sim_participant import as_seen
    from jaco_teach.study.interface import Group, Phase
    from jaco_teach.study.journal import Journal
    from jaco_teach.study.judge import MinigolfJudge
    from jaco_teach.study.ports import KinematicArm
    from jaco_teach.study.session import Session, SessionConfig

    task = learners.task
    syncs = [0]

    def counted_fsync(fd: int) -> None:
        syncs[0] += 1
        os.fsync(fd)

    pid = f"B{seed % 1000:03d}"
    journal = Journal(folder / f"{pid}.jsonl", sync=counted_fsync)
    s = Session(SessionConfig(pid, Group(2), n_trials=TRIALS, seed=seed), learners, KinematicArm(), journal,
                judge=MinigolfJudge(task, learners.arm_model))
    ready: dict = {}
    published = threading.Condition()

    def on_state(st) -> None:
        # Called on the thread that publishes: the moment the participant's screen would be told.
        if st.phase == Phase.EXECUTING_1 and st.pair_id not in ready:
            with published:
                ready[st.pair_id] = (time.perf_counter(), syncs[0])
                published.notify_all()

    s.subscribe(on_state)
    person = SimulatedParticipant(2, seed + 1, task, participant_params(task.participants))
    await_fb = lambda st: st.phase in (Phase.AWAITING_FEEDBACK, Phase.PAUSED, Phase.FINISHED)  # noqa: E731
    try:
        if not s.start_session().ok:
            raise RuntimeError("session refused to start")
        for trial in range(1, TRIALS + 1):
            st = s.wait_for(await_fb, 120)
            if st.phase != Phase.AWAITING_FEEDBACK:
                raise RuntimeError(f"trial {trial}: {st.phase.value}: {st.last_error}")
            outs = [as_seen(o, task) for o in st.outcomes]
            # Speed and exploration requests are left out: they fall between the timed stretches.
            ans, _ = person.answer((outs[0], outs[1]), trial, st.n_fallbacks > 0)
            old = st.pair_id
            before = syncs[0]
            t0 = time.perf_counter()
            r = s.submit_feedback(ans.preference, ans.guidance, ans.correction, ans.save_fallback)
            t1 = time.perf_counter()
            if not r.ok:
                raise RuntimeError(f"trial {trial}: feedback refused: {r.message}")
            submit.append(t1 - t0)
            if trial == TRIALS:
                break
            with published:
                if not published.wait_for(lambda: any(k != old and v[0] >= t0 for k, v in ready.items()), 120):
                    raise RuntimeError(f"trial {trial}: no next pair within 120 s")
                when, n_sync = max(v for k, v in ready.items() if k != old and v[0] >= t0)
            lat.append(when - t0)
            fsyncs.append(n_sync - before)   # up to the publication (the executions journal after it)
    finally:
        s.close()


def _session_rows(results: dict) -> list:
    from jaco_teach.study.ports import RealLearnerFactory

    learners = RealLearnerFactory()      # the model, checker and swing fit built outside the measurement
    lat, submit, fsyncs = [], [], []
    # The journal on the checkout's own disk (ext4 here; a tmpfs would make every fsync free).
    root = Path(__file__).resolve().parents[1] / ".build"
    root.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory(dir=root, prefix="bench_session_") as d:
        for k in range(SESSION_PATH_SESSIONS):
            _through_session(2000 + 11 * k, Path(d), learners, lat, submit, fsyncs)
    results["through_session"] = {
        "feedback_to_pair_median_ms": statistics.median(lat) * 1e3,
        "feedback_to_pair_p90_ms": float(np.quantile(lat, 0.9)) * 1e3,
        "feedback_to_pair_p99_ms": float(np.quantile(lat, 0.99)) * 1e3,
        "feedback_to_pair_max_ms": max(lat) * 1e3, "submit_feedback_median_ms": statistics.median(submit) * 1e3,
        "fsyncs_per_trial_mean": float(np.mean(fsyncs)), "n": len(lat), "sessions": SESSION_PATH_SESSIONS}
    return [(f"through the Session, fsynced journal ({SESSION_PATH_SESSIONS} sessions)", str(len(lat)),
             fmt(statistics.median(lat)), fmt(float(np.quantile(lat, 0.9))), fmt(float(np.quantile(lat, 0.99))),
             fmt(max(lat)), fmt(statistics.median(submit)), f"{np.mean(fsyncs):.2f}")]


def _stale_share(parts, mode: str, n_updates: int, seed: int = 1000, old: int = 20) -> float:
    # One participant's feedback for n_updates trials; each sample is tagged with the update that added
    # it (a column appended to the weights would change them, so the tags live beside them).
    cfg = replace(parts.config, pibb=replace(parts.config.pibb, history=mode))
    lr = Learner(cfg, parts.model, parts.checker, seed, initial_mean=parts.initial_mean.copy())
    person = SimulatedParticipant(2, seed + 1, parts.task, participant_params(parts.task.participants))
    tags: dict = {}
    res = None
    for k in range(1, n_updates + 1):
        pair = lr.propose_pair()
        outs = [judge(tr.t, tr.q, parts.arm, parts.task) for tr in pair.trajectories]
        ans, _ = person.answer((outs[0], outs[1]), k, lr.n_fallbacks() > 0)
        for w in pair.weights:
            tags[w.tobytes()] = k
        res = lr.give_feedback(pair.pair_id, Feedback(ans.preference, ans.guidance, ans.correction,
                                                      ans.save_fallback))
        if ans.exploration is not None:
            lr.set_exploration(ans.exploration)
    ages = np.array([n_updates - tags.get(w.tobytes(), 0) for w in lr.samples])
    return float(res.weights[ages > old].sum())


def _speed_policies(parts, learners: int = 40):
    # The first pair of each of ``learners`` learners (both movements), timed by each policy on a grid
    # of asked factors: the median effective factor at 2.0, and the share of movements where a higher
    # factor ran some segment slower (or the whole movement longer) than a lower one.
    grid = np.round(np.arange(1.0, 2.0001, 0.05), 2)
    out = {}
    for pol in ("local", "local_v3", "clamp"):
        cfg = replace(parts.config, speed=replace(parts.config.speed, limit_policy=pol))
        at2, seg_slower, total_slower, n = [], 0, 0, 0
        for seed in range(learners):
            lr = Learner(cfg, parts.model, parts.checker, seed, initial_mean=parts.initial_mean.copy())
            pair = lr.propose_pair()
            for w in pair.weights:
                _, q, qd = parts.model.trajectory(w)
                trs = [lr._timed(q, qd, float(f)) for f in grid]
                seg = np.array([np.diff(tr.t) for tr in trs])
                dur = np.array([tr.duration for tr in trs])
                seg_slower += bool(np.any(seg[1:] > seg[:-1] * (1 + 1e-12)))
                total_slower += bool(np.any(dur[1:] > dur[:-1] * (1 + 1e-12)))
                at2.append(trs[-1].speed)
                n += 1
        out[pol] = (float(np.median(at2)), seg_slower / n, total_slower / n, n)
    return out


def main(results: dict) -> None:
    from jaco_teach.study.sim_session import parts_for
    rows = []
    print(f"load average at start: {load_average():.2f} (2 cores, shared)")
    results["load_before"] = load_average()
    for label, spec in [("shipped world", None)] + [(w, w) for w in WORLDS]:
        parts = parts_for(None, spec)   # build the model, fit the swing outside the measurement
        lat, upd, prop, redraws, cpu = [], [], [], [], []
        for s in range(SESSIONS if spec is None else 2):
            _session(parts, 1000 + 7 * s, lat, upd, prop, redraws, cpu)
        q = lambda a, p: float(np.quantile(a, p))  # noqa: E731
        rows.append((label, len(lat), lat, upd, prop, redraws, cpu))
        key = "shipped" if spec is None else spec.replace(":", "_")
        results[key] = {"feedback_to_pair_median_ms": statistics.median(lat) * 1e3,
                        "feedback_to_pair_p90_ms": q(lat, 0.9) * 1e3, "feedback_to_pair_p99_ms": q(lat, 0.99) * 1e3,
                        "feedback_to_pair_max_ms": max(lat) * 1e3, "update_median_ms": statistics.median(upd) * 1e3,
                        "propose_median_ms": statistics.median(prop) * 1e3,
                        "redraws_mean": float(np.mean(redraws)), "n": len(lat),
                        "feedback_to_pair_cpu_median_ms": statistics.median(cpu) * 1e3}
    print(table([(lab, str(n), fmt(statistics.median(la)), fmt(float(np.quantile(la, 0.9))),
                  fmt(float(np.quantile(la, 0.99))), fmt(max(la)), fmt(statistics.median(u)), fmt(statistics.median(p)),
                  f"{np.mean(r):.2f}", fmt(statistics.median(c))) for lab, n, la, u, p, r, c in rows],
                ("feedback -> next checked pair", "n", "median", "p90", "p99", "max", "update", "draw+check",
                 "redraws", "cpu median")))
    # Wall time is what a participant waits; the process's own CPU time shows how much of it a busy host
    # added (on an idle core the two agree).
    print("target: median feedback -> pair under 5 ms (wall); 'cpu median' is this process's CPU time")
    print(table(_session_rows(results), ("feedback -> next pair published", "n", "median", "p90", "p99", "max",
                                         "submit_feedback call", "fsyncs per trial")))
    print("(the Session path adds the journal's fsyncs, the learner snapshot when due and the worker hand-off)")
    parts = default_parts()
    pols = _speed_policies(parts)
    print("speed policies on the first pairs of 40 learners (shipped world), asked 1.00..2.00 in steps of 0.05:")
    print(table([(k, f"{v[0]:.2f}", f"{100 * v[1]:.0f} %", f"{100 * v[2]:.0f} %", str(v[3])) for k, v in pols.items()],
                ("limit_policy", "median factor run at 2.0", "a higher factor slower somewhere",
                 "a higher factor slower overall", "movements")))
    results["speed_policies"] = {k: {"median_at_2": v[0], "share_segment_slower": v[1], "share_total_slower": v[2],
                                     "n": v[3]} for k, v in pols.items()}
    stale = []
    for mode in ("all", "count", "share"):
        vals = [_stale_share(parts, mode, n) for n in (400, 4000)]
        stale.append((mode, f"{100 * vals[0]:.1f} %", f"{100 * vals[1]:.1f} %"))
        results[f"stale_weight_{mode}"] = vals
    print("share of the mean's weight on samples more than 20 updates old (one simulated Group-2 participant):")
    print(table(stale, ("pibb.history", "after 400 updates", "after 4000 updates")))
    results["load_after"] = load_average()
    print(f"load average at end: {results['load_after']:.2f}")


if __name__ == "__main__":
    r: dict = {}
    main(r)

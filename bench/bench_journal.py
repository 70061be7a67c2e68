"""Journal cost on the feedback path (issue 19): feedback -> reply through the Session, fsync included.

Each run is a real Session (the PIBB^2 learner of config/learner.yaml, an instant kinematic arm, no
judge) whose journal sits on the disk of this checkout (``.build/bench_journal``, fsync on), driven by a
seeded toy participant (random preference, a guidance mark on every 7th trial) for 400 trials. Timed:
the wall time of ``Session.submit_feedback`` - the learner's update, the journal append with its fsync
and whatever else the session does before it replies. Before each feedback the bench waits until the
pair has been shown and, where the session has one, until its background snapshot writer is idle: a
participant watches two movements of several seconds between feedbacks, so the snapshot is done by then.

"At trial 40" is the feedbacks of trials 31-50, "at trial 400" those of trials 381-400, over all runs.
Journal sizes are the file's bytes once the 40th and the 400th feedback are on disk (after the
snapshot writer is idle). Resume: a new Session opened on a copy of the journal as it stood after the
399th feedback (the learner restored and, since issue 19, the events since its last snapshot
replayed). One core.
"""
from __future__ import annotations

import os
import shutil
import statistics
import time
from pathlib import Path

import numpy as np

from timing import fmt, load_average, table

RUNS, TRIALS = 2, 400
WINDOWS = {"40": (31, 50), "400": (381, 400)}
SIZES_AT = (40, 400)
RESUME_AT = 399


def _percentile(xs, q):
    return float(np.percentile(np.asarray(xs, float), q))


def _one_run(root: Path, seed: int, factory, lat: dict, sizes: dict, resume: list) -> None:
    from jaco_teach.study.interface import Group, Phase
    from jaco_teach.study.journal import Journal
    from jaco_teach.study.ports import KinematicArm
    from jaco_teach.study.session import Session, SessionConfig

    pid = f"B{seed:02d}"
    cfg = SessionConfig(participant=pid, group=Group(2), n_trials=TRIALS, seed=seed)
    path = root / f"{pid}.jsonl"
    s = Session(cfg, factory, KinematicArm(time_scale=0.0), Journal(path), judge=None)
    idle = getattr(s, "wait_journal_idle", None)        # absent before issue 19
    rng = np.random.default_rng(seed)
    try:
        assert s.start_session().ok
        for trial in range(1, TRIALS + 1):
            st = s.wait_for(lambda st: st.phase == Phase.AWAITING_FEEDBACK, 120.0)
            assert st.trial == trial, (st.trial, trial, st.last_error)
            if idle is not None:
                idle(120.0)
            pref = ("first", "second", "both", "none")[int(rng.integers(4))]
            guid = (pref in ("first", "both"), False) if trial % 7 == 0 else (False, False)
            t0 = time.perf_counter()
            r = s.submit_feedback(pref, guidance=guid)
            dt = time.perf_counter() - t0
            assert r.ok, r.message
            for name, (lo, hi) in WINDOWS.items():
                if lo <= trial <= hi:
                    lat[name].append(dt)
            if trial in SIZES_AT:
                if idle is not None:
                    idle(120.0)
                sizes.setdefault(trial, []).append(path.stat().st_size)
            if trial == RESUME_AT:
                s.wait_for(lambda st: st.phase == Phase.AWAITING_FEEDBACK, 120.0)
                (root / "resume").mkdir(exist_ok=True)
                shutil.copy(path, root / "resume" / path.name)
    finally:
        s.close()
    t0 = time.perf_counter()
    r = Session(cfg, factory, KinematicArm(time_scale=0.0), Journal(root / "resume" / path.name), judge=None)
    resume.append(time.perf_counter() - t0)
    assert r.state().resumed and r.state().trial == RESUME_AT + 1, r.state()
    r.close()


def main(results: dict) -> None:
    from jaco_teach.study.ports import RealLearnerFactory

    here = Path(os.environ.get("JACO_TEACH_ROOT") or Path(__file__).resolve().parent.parent)
    root = here / ".build" / "bench_journal"
    shutil.rmtree(root, ignore_errors=True)
    root.mkdir(parents=True)
    factory = RealLearnerFactory()
    lat = {name: [] for name in WINDOWS}
    sizes: dict = {}
    resume: list = []
    load0 = load_average()
    t0 = time.monotonic()
    for seed in range(1, RUNS + 1):
        _one_run(root, seed, factory, lat, sizes, resume)
    wall = time.monotonic() - t0
    rows = []
    for name, xs in lat.items():
        med, p99 = statistics.median(xs), _percentile(xs, 99)
        results[f"reply_trial{name}_median_s"] = med
        results[f"reply_trial{name}_p99_s"] = p99
        results[f"reply_trial{name}_n"] = len(xs)
        rows.append((f"feedback -> reply at trial {name}", fmt(med), fmt(p99), len(xs)))
    print(table(rows, ("", "median", "p99", "n")))
    srows = []
    for k in SIZES_AT:
        b = statistics.median(sizes[k])
        results[f"journal_bytes_trial{k}"] = b
        srows.append((f"journal after {k} trials", f"{b / 1e3:.0f} kB", f"{b / k / 1e3:.1f} kB/trial"))
    ratio = statistics.median(sizes[400]) / statistics.median(sizes[40])
    results["journal_growth_400_over_40"] = ratio
    srows.append(("size at 400 / size at 40", f"{ratio:.1f}", "(10 = linear)"))
    print(table(srows, ("", "bytes", "per trial")))
    results["resume_at_trial400_s"] = statistics.median(resume)
    print(f"resume from the journal after {RESUME_AT} feedbacks: {fmt(statistics.median(resume))} "
          f"(median of {len(resume)})")
    results["runs"], results["trials"] = RUNS, TRIALS
    results["load_average_start"], results["load_average_end"] = load0, load_average()
    results["wall_s"] = wall
    print(f"{RUNS} runs of {TRIALS} trials in {wall:.0f} s; load average {load0:.2f} -> {load_average():.2f}")
    shutil.rmtree(root, ignore_errors=True)

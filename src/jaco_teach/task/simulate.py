"""The simulated study: N participants per group x T trials through the real learner and the minigolf
model with kinematic execution (no ROS), in parallel over the cores; statistics; CSV and JSON out.

Run: ``scripts/simulate_study --n1 15 --n2 18`` (writes results/sim_study/). See docs/learner.md.
"""
from __future__ import annotations

import argparse
import csv
import json
import multiprocessing as mp
import os
import sys
import time
from pathlib import Path
from typing import List, Optional, Sequence

import numpy as np

from jaco_teach.learning.errors import LearnerError, ProposalError
from jaco_teach.learning.factory import default_parts, make_learner
from jaco_teach.learning.feedback import Feedback

from .execution import judge
from .participants import SimulatedParticipant, participant_params
from .stats import compare, describe, first_hit


def run_participant(group: int, index: int, seed: int, n_trials: int = 40) -> dict:
    """One simulated participant's whole session; returns a JSON-able record.

    Per movement (2 per trial): hit, closest distance (m), rest (x, y) m, contact; per trial: the
    preference and every control used. Seeds: the learner gets ``seed``, the participant ``seed + 1``.
    """
    parts = default_parts()
    learner = make_learner(seed, parts)
    person = SimulatedParticipant(group, seed + 1, parts.task, participant_params(parts.task.participants),
                                  (parts.config.speed.min, parts.config.speed.max))
    movements, trials = [], []
    best_traj, best_score = None, np.inf
    usage = {k: 0 for k in ("guidance", "correction", "save_fallback", "load_fallback", "speed",
                            "exploration", "demonstration", "demonstration_refused", "proposal_failed")}
    for trial in range(1, n_trials + 1):
        try:
            pair = learner.propose_pair()
        except ProposalError:
            usage["proposal_failed"] += 1
            learner.set_speed(1.0)
            pair = learner.propose_pair()
        outs = [judge(tr.t, tr.q, parts.arm, parts.task) for tr in pair.trajectories]
        ans, seen = person.answer((outs[0], outs[1]), trial, learner.n_fallbacks() > 0)
        for k in range(2):
            o = outs[k]
            movements.append({"trial": trial, "movement": k + 1, "hit": o.hit, "contact": o.contact,
                              "closest": o.closest, "rest_x": o.rest[0], "rest_y": o.rest[1],
                              "speed": pair.trajectories[k].speed, "perceived": seen[k].score})
            if seen[k].score < best_score:
                best_score, best_traj = seen[k].score, pair.trajectories[k]
        learner.give_feedback(pair.pair_id, Feedback(ans.preference, ans.guidance, ans.correction,
                                                     ans.save_fallback))
        usage["guidance"] += sum(ans.guidance)
        usage["correction"] += sum(ans.correction)
        usage["save_fallback"] += sum(ans.save_fallback)
        if ans.speed is not None:
            learner.set_speed(ans.speed)
            usage["speed"] += 1
        if ans.exploration is not None:
            learner.set_exploration(ans.exploration)
            usage["exploration"] += 1
        if ans.load_fallback:
            learner.load_fallback()
            usage["load_fallback"] += 1
        elif ans.demonstrate_best and best_traj is not None:
            t, q = person.demonstration(best_traj.t, best_traj.q)
            try:
                learner.demonstrate(t, q)
                usage["demonstration"] += 1
            except LearnerError:
                usage["demonstration_refused"] += 1
        trials.append({"trial": trial, "preference": ans.preference, "speed": learner.speed,
                       "exploration": learner.exploration, "redraws": list(pair.redraws),
                       "hit": bool(outs[0].hit or outs[1].hit)})
    hits_m = [m["hit"] for m in movements]
    hits_t = [t["hit"] for t in trials]
    return {"group": group, "participant": f"g{group}_{index:02d}", "seed": seed,
            "first_hit_movement": first_hit(hits_m, 2 * n_trials + 1),
            "first_hit_trial": first_hit(hits_t, n_trials + 1),
            "hits": int(sum(hits_m)), "trials_with_hit": int(sum(hits_t)),
            "usage": usage, "movements": movements, "trials": trials}


def _job(args):
    return run_participant(*args)


def run_study(n1: int, n2: int, n_trials: int = 40, seed: int = 0, jobs: Optional[int] = None,
              progress: bool = True) -> List[dict]:
    """All participants (Group 1 first), in parallel over ``jobs`` processes (default: all cores)."""
    tasks = [(1, i + 1, seed * 100003 + 1000 + 2 * i, n_trials) for i in range(n1)]
    tasks += [(2, i + 1, seed * 100003 + 5000 + 2 * i, n_trials) for i in range(n2)]
    jobs = max(1, jobs or os.cpu_count() or 1)
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(tasks), desc="participants", unit="p", file=sys.stderr)
    out = []
    if jobs == 1:
        for t in tasks:
            out.append(_job(t))
            bar and bar.update(1)
    else:
        with mp.get_context("fork").Pool(jobs) as pool:
            for r in pool.imap_unordered(_job, tasks):
                out.append(r)
                bar and bar.update(1)
    if bar:
        bar.close()
    out.sort(key=lambda r: (r["group"], r["participant"]))
    return out


def summarise(records: Sequence[dict], n_trials: int, seed: int = 0) -> dict:
    """Per-group first hit (per movement and per trial), hits, hits per trial, and the tests."""
    g = {k: [r for r in records if r["group"] == k] for k in (1, 2)}
    out = {"n_trials": n_trials, "never_hit_coding": {
        "per_movement": f"{2 * n_trials + 1} (movements are numbered 1..{2 * n_trials})",
        "per_trial": f"{n_trials + 1} (trials are numbered 1..{n_trials})"}, "groups": {}, "tests": {}}
    for k, rs in g.items():
        if not rs:
            continue
        per_trial = np.zeros(n_trials)
        for r in rs:
            per_trial += np.array([t["hit"] for t in r["trials"]], dtype=float)
        out["groups"][str(k)] = {
            "n": len(rs),
            "first_hit_movement": describe([r["first_hit_movement"] for r in rs]),
            "first_hit_trial": describe([r["first_hit_trial"] for r in rs]),
            "never_hit": int(sum(r["first_hit_trial"] > n_trials for r in rs)),
            "hits": describe([r["hits"] for r in rs]), "total_hits": int(sum(r["hits"] for r in rs)),
            "share_hitting_per_trial": (per_trial / len(rs)).round(4).tolist(),
            "usage_total": {u: int(sum(r["usage"][u] for r in rs)) for u in rs[0]["usage"]},
        }
    # The paper's human figures, for the per-movement comparison (design.md, "Counting as the paper counts").
    out["paper"] = {"first_hit_attempts": {"group2": {"mean": 17.56, "sd": 13.65, "n": 18},
                                           "group1": {"mean": 34.60, "sd": 27.93, "n": 15}},
                    "first_hit_test": {"Z": 1.7622, "p": 0.0796}, "hits_test": {"Z": -3.24, "p": 0.0007}}
    if g[1] and g[2] and len(g[1]) > 1 and len(g[2]) > 1:
        for key in ("first_hit_movement", "first_hit_trial", "hits"):
            out["tests"][key] = compare([r[key] for r in g[2]], [r[key] for r in g[1]], seed=seed)
        out["tests"]["note"] = ("x = Group 2, y = Group 1, two-sided. scipy's exact Mann-Whitney ignores ties; "
                                "the permutation test of U handles them and is the one to quote.")
    return out


def write_outputs(records: Sequence[dict], summary: dict, out_dir: Path) -> None:
    """participants.csv, movements.csv, summary.json (with every record) under ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    with open(out_dir / "participants.csv", "w", newline="") as f:
        w = csv.writer(f)
        usage_keys = list(records[0]["usage"]) if records else []
        w.writerow(["participant", "group", "seed", "first_hit_movement", "first_hit_trial", "hits",
                    "trials_with_hit"] + usage_keys)
        for r in records:
            w.writerow([r["participant"], r["group"], r["seed"], r["first_hit_movement"], r["first_hit_trial"],
                        r["hits"], r["trials_with_hit"]] + [r["usage"][k] for k in usage_keys])
    with open(out_dir / "movements.csv", "w", newline="") as f:
        w = csv.writer(f)
        cols = ["trial", "movement", "hit", "contact", "closest", "rest_x", "rest_y", "speed", "perceived"]
        w.writerow(["participant", "group"] + cols)
        for r in records:
            for m in r["movements"]:
                w.writerow([r["participant"], r["group"]] + [m[c] for c in cols])
    with open(out_dir / "summary.json", "w") as f:
        json.dump({"summary": summary, "participants": list(records)}, f, indent=1)


def _report(summary: dict) -> str:
    lines = []
    for k, s in sorted(summary["groups"].items()):
        fm, ft, h = s["first_hit_movement"], s["first_hit_trial"], s["hits"]
        lines.append(f"Group {k} (n={s['n']}): first hit movement {fm['mean']:.2f} (SD {fm['sd']:.2f}), "
                     f"trial {ft['mean']:.2f} (SD {ft['sd']:.2f}); never hit {s['never_hit']}; "
                     f"hits {h['mean']:.2f} (SD {h['sd']:.2f}), total {s['total_hits']}")
    for key, tst in summary["tests"].items():
        if key == "note":
            continue
        lines.append(f"{key}: U={tst['U']:.1f} Z={tst['Z']:.3f} p_exact_mwu={tst['p_exact_mwu']:.4g} "
                     f"p_permutation={tst['p_permutation']:.4g} ({tst['p_permutation_method']})")
    lines.append("paper (humans, 'attempts' = movements): Group 2 17.56 (SD 13.65), Group 1 34.60 (SD 27.93)")
    lines.append(f"never hit coded as: per movement {summary['never_hit_coding']['per_movement']}, "
                 f"per trial {summary['never_hit_coding']['per_trial']}")
    return "\n".join(lines)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Command line of scripts/simulate_study."""
    ap = argparse.ArgumentParser(prog="simulate_study", description=__doc__.splitlines()[0])
    ap.add_argument("--n1", type=int, default=15, help="Group 1 participants (paper: 15)")
    ap.add_argument("--n2", type=int, default=18, help="Group 2 participants (paper: 18)")
    ap.add_argument("--trials", type=int, default=40, help="trials per participant (paper: 40)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=0, help="processes (0 = all cores)")
    ap.add_argument("--out", type=Path, default=Path("results/sim_study"), help="output folder")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    if a.n1 < 0 or a.n2 < 0 or a.trials < 1:
        ap.error("--n1/--n2 must be >= 0 and --trials >= 1")
    t0 = time.monotonic()
    recs = run_study(a.n1, a.n2, a.trials, a.seed, a.jobs or None, progress=not a.no_progress)
    summary = summarise(recs, a.trials, a.seed)
    summary["wall_time_s"] = round(time.monotonic() - t0, 2)
    write_outputs(recs, summary, a.out)
    print(_report(summary))
    print(f"wrote {a.out}/participants.csv, movements.csv, summary.json ({summary['wall_time_s']} s)")
    return 0

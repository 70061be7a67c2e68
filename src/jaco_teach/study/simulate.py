"""The simulated study: N participants per group x T trials, each on a real Session with the real
learner, the minigolf judge and kinematic execution on a simulated clock (study/sim_session.py; no
ROS), in parallel over the cores; statistics; CSV and JSON out, and each Session's own journal
(docs/contracts.md format) for ``analyze_study``.

Run: ``scripts/simulate_study --n1 15 --n2 18`` (writes results/sim_study/, journals in
results/sim_study/journals/); ``--replications 40`` runs 40 such studies and reports how their figures
scatter. See docs/learner.md.

The participant's session is study/sim_session.py, the world family study/world_study.py.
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

from jaco_teach.config import ConfigError
from jaco_teach.stats import compare, sample_sd, summary_dict

from .journal import JournalError
from .sim_session import check_simulated, parts_for, run_participant


def _job(args):
    return run_participant(*args[:4], **args[4])


def clear_journal_dir(journal_dir: os.PathLike) -> Path:
    """Make ``journal_dir`` ready for a new simulated study: create it, and delete the ``*.jsonl`` of an
    earlier simulated run. If any journal there is not a simulated one (a real participant's, or
    unreadable), JournalError names it and nothing is deleted."""
    d = Path(journal_dir)
    if not d.exists():
        # 0700 like a lab's journal folder, so the Session has no note about the folder's mode to make
        # (an existing folder keeps its mode: the Session then says, once per participant, to chmod it).
        d.parent.mkdir(parents=True, exist_ok=True)
        d.mkdir(mode=0o700)
    old = sorted(d.glob("*.jsonl"))
    for p in old:
        check_simulated(p)
    for p in old:
        p.unlink()
    return d


def run_study(n1: int, n2: int, n_trials: int = 40, seed: int = 0, jobs: Optional[int] = None,
              progress: bool = True, journal_dir: Optional[os.PathLike] = None,
              all_states: bool = False, learner_config: Optional[str] = None,
              world: Optional[str] = None) -> List[dict]:
    """All participants (Group 1 first), each on a real Session (study.sim_session.run_participant), in
    parallel over ``jobs`` processes (default: all cores).

    ``journal_dir``: also write one journal per participant there (earlier simulated journals in it are
    replaced, see :func:`clear_journal_dir`); every session starts at the run's start time.
    ``learner_config``: a learner YAML instead of config/learner.yaml (for instance
    config/learner_paper.yaml); it is read here first, so a bad file fails before any work starts.
    ``world``: a world of config/worlds.yaml ("development:3"), built here first (the workers inherit it).
    """
    kw = {}
    if learner_config is not None:
        learner_config = str(Path(learner_config).resolve())
        kw["learner_config"] = learner_config
    if world is not None:
        kw["world"] = world
    parts_for(learner_config, world)
    if journal_dir is not None:
        kw.update({"journal_dir": str(clear_journal_dir(journal_dir)), "t0": time.time(), "all_states": all_states})
    tasks = [(1, i + 1, seed * 100003 + 1000 + 2 * i, n_trials, kw) for i in range(n1)]
    tasks += [(2, i + 1, seed * 100003 + 5000 + 2 * i, n_trials, kw) for i in range(n2)]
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


def summarise(records: Sequence[dict], n_trials: int, seed: int = 0,
              tests: Sequence[str] = ("first_hit_movement", "first_hit_trial", "hits")) -> dict:
    """Per-group first hit (per movement and per trial), hits, hits per trial, and the ``tests`` (the
    permutation tests cost about as much as the study itself; replications need only the hits')."""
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
            "first_hit_movement": summary_dict([r["first_hit_movement"] for r in rs]),
            "first_hit_trial": summary_dict([r["first_hit_trial"] for r in rs]),
            "never_hit": int(sum(r["first_hit_trial"] > n_trials for r in rs)),
            "hits": summary_dict([r["hits"] for r in rs]), "total_hits": int(sum(r["hits"] for r in rs)),
            "share_hitting_per_trial": (per_trial / len(rs)).round(4).tolist(),
            "usage_total": {u: int(sum(r["usage"][u] for r in rs)) for u in rs[0]["usage"]},
        }
    # The paper's human figures, for the per-movement comparison (docs/analysis.md, "Counting rules").
    out["paper"] = {"first_hit_attempts": {"group2": {"mean": 17.56, "sd": 13.65, "n": 18},
                                           "group1": {"mean": 34.60, "sd": 27.93, "n": 15}},
                    "first_hit_test": {"Z": 1.7622, "p": 0.0796}, "hits_test": {"Z": -3.24, "p": 0.0007}}
    if g[1] and g[2] and len(g[1]) > 1 and len(g[2]) > 1:
        for key in tests:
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


def replicate(n1: int, n2: int, n_trials: int, seeds: Sequence[int], jobs: Optional[int] = None,
              progress: bool = True, learner_config: Optional[str] = None, world: Optional[str] = None) -> dict:
    """Independent simulated studies of the same size, one per seed (no journals): per study the
    groups' mean first-hit trial and movement, mean hits and the hits test; over the studies the mean,
    SD and range of each, the share of studies whose Group-2 mean first hit is within 10 trials, and
    the share with more hits in Group 2 at p < 0.05 (permutation test): the power of a study this size.
    """
    rows = []
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(seeds), desc="studies", unit="study", file=sys.stderr)
    for sd in seeds:
        recs = run_study(n1, n2, n_trials, int(sd), jobs, progress=False, learner_config=learner_config,
                         world=world)
        summ = summarise(recs, n_trials, int(sd), tests=("hits",))
        row = {"seed": int(sd)}
        for g in ("1", "2"):
            if g in summ["groups"]:
                gs = summ["groups"][g]
                row[f"g{g}_first_hit_trial"] = gs["first_hit_trial"]["mean"]
                row[f"g{g}_first_hit_movement"] = gs["first_hit_movement"]["mean"]
                row[f"g{g}_never_hit"] = gs["never_hit"]
                row[f"g{g}_hits"] = gs["hits"]["mean"]
        if "hits" in summ["tests"]:
            t = summ["tests"]["hits"]
            row["hits_p"] = t["p_permutation"]
            row["g2_more_hits"] = bool(row["g2_hits"] > row["g1_hits"])
        rows.append(row)
        bar and bar.update(1)
    bar and bar.close()
    out = {"n1": n1, "n2": n2, "n_trials": n_trials, "seeds": [int(x) for x in seeds], "studies": rows,
           "over_studies": {}}
    for key in [k for k in (rows[0] if rows else {}) if k not in ("seed", "g2_more_hits")]:
        v = np.array([r[key] for r in rows], dtype=float)
        out["over_studies"][key] = {"mean": float(v.mean()), "sd": sample_sd(v),
                                    "min": float(v.min()), "max": float(v.max())}
    if rows and "g2_first_hit_trial" in rows[0]:
        out["share_g2_first_hit_within_10_trials"] = float(np.mean([r["g2_first_hit_trial"] <= 10 for r in rows]))
    if rows and "hits_p" in rows[0]:
        out["share_g2_more_hits_p_below_0_05"] = float(np.mean([r["g2_more_hits"] and r["hits_p"] < 0.05
                                                               for r in rows]))
    return out


def _report_replications(rep: dict) -> str:
    lines = [f"{len(rep['studies'])} studies of {rep['n1']} + {rep['n2']} participants x {rep['n_trials']} trials "
             f"(seeds {rep['seeds'][0]}..{rep['seeds'][-1]})"]
    names = {"g2_first_hit_trial": "Group 2 mean first-hit trial", "g1_first_hit_trial": "Group 1 mean first-hit trial",
             "g2_first_hit_movement": "Group 2 mean first-hit movement",
             "g1_first_hit_movement": "Group 1 mean first-hit movement",
             "g2_hits": "Group 2 mean hits", "g1_hits": "Group 1 mean hits"}
    for key, label in names.items():
        o = rep["over_studies"].get(key)
        if o:
            lines.append(f"{label}: {o['mean']:.2f} over studies (SD {o['sd']:.2f}, {o['min']:.2f}..{o['max']:.2f})")
    if "share_g2_first_hit_within_10_trials" in rep:
        lines.append(f"studies whose Group 2 mean first hit is within 10 trials: "
                     f"{100 * rep['share_g2_first_hit_within_10_trials']:.0f} %")
    if "share_g2_more_hits_p_below_0_05" in rep:
        lines.append(f"studies with more hits in Group 2 at p < 0.05 (power): "
                     f"{100 * rep['share_g2_more_hits_p_below_0_05']:.0f} %")
    return "\n".join(lines)


def _write_json(out: Path, name: str, result: dict, report: str) -> None:
    # The figures as JSON in ``out``, then the report and where it went.
    out.mkdir(parents=True, exist_ok=True)
    with open(out / name, "w") as f:
        json.dump(result, f, indent=1)
    print(report)
    print(f"wrote {out}/{name} ({result['wall_time_s']} s)")


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Command line of scripts/simulate_study."""
    ap = argparse.ArgumentParser(prog="simulate_study", description=__doc__.splitlines()[0])
    ap.add_argument("--n1", type=int, default=15, help="Group 1 participants (paper: 15)")
    ap.add_argument("--n2", type=int, default=18, help="Group 2 participants (paper: 18)")
    ap.add_argument("--trials", type=int, default=40, help="trials per participant (paper: 40)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=0, help="processes (0 = all cores)")
    ap.add_argument("--out", type=Path, default=Path("results/sim_study"), help="output folder")
    ap.add_argument("--journal-dir", type=Path, default=None,
                    help="folder for the session journals, one <participant>.jsonl each (default OUT/journals)")
    ap.add_argument("--no-journals", action="store_true", help="write no journals")
    ap.add_argument("--all-states", action="store_true",
                    help="journal the learner state after every change, as the session does (large files)")
    ap.add_argument("--no-progress", action="store_true")
    ap.add_argument("--learner-config", type=Path, default=None,
                    help="learner YAML instead of config/learner.yaml (config/learner_paper.yaml: the paper's "
                         "learner as literally as it is described)")
    ap.add_argument("--world", default=None, metavar="SET:INDEX",
                    help="run in a world of config/worlds.yaml (for instance development:3) instead of config/task.yaml")
    ap.add_argument("--worlds", default=None, metavar="SET",
                    help="run --studies-per-world studies in every world of SET (development, held_out) and report "
                         "the issue-16 figures; writes OUT/worlds.json")
    ap.add_argument("--studies-per-world", type=int, default=5)
    ap.add_argument("--world-indices", default=None, metavar="I,J,...", help="with --worlds: only these worlds")
    ap.add_argument("--replications", type=int, default=1,
                    help="R > 1: run R independent studies (seeds SEED..SEED+R-1, no journals) and report how "
                         "their group figures scatter; writes OUT/replications.json")
    a = ap.parse_args(argv)
    if a.n1 < 0 or a.n2 < 0 or a.trials < 1:
        ap.error("--n1/--n2 must be >= 0 and --trials >= 1")
    if a.replications < 1:
        ap.error("--replications must be >= 1")
    if a.studies_per_world < 1:
        ap.error("--studies-per-world must be >= 1")
    if a.world is not None and a.worlds is not None:
        ap.error("--world and --worlds exclude each other")
    t0 = time.monotonic()
    lcfg = None if a.learner_config is None else str(a.learner_config)
    try:
        if a.world is not None:
            from jaco_teach.task.worlds import parse_world, world as make_world
            make_world(*parse_world(a.world))
        parts_for(None if lcfg is None else str(Path(lcfg).resolve()), a.world)
    except (ConfigError, OSError, ValueError) as exc:
        what = f"--learner-config {lcfg}" if lcfg is not None and not isinstance(exc, ValueError) else \
            (f"--world {a.world}" if a.world is not None else f"--learner-config {lcfg}")
        print(f"simulate_study: {what}: {exc}", file=sys.stderr)
        return 2
    if a.worlds is not None:
        from .world_study import evaluate_worlds, report_worlds
        try:
            indices = None if a.world_indices is None else [int(x) for x in a.world_indices.split(",") if x.strip()]
            res = evaluate_worlds(a.worlds, a.studies_per_world, a.seed, a.n1, a.n2, a.trials, a.jobs or None,
                                  None if lcfg is None else str(Path(lcfg).resolve()), indices,
                                  progress=not a.no_progress)
        except (ConfigError, ValueError) as exc:
            print(f"simulate_study: --worlds {a.worlds}: {exc}", file=sys.stderr)
            return 2
        _write_json(a.out, "worlds.json", res, report_worlds(res))
        return 0
    if a.replications > 1:
        rep = replicate(a.n1, a.n2, a.trials, range(a.seed, a.seed + a.replications), a.jobs or None,
                        progress=not a.no_progress, learner_config=lcfg, world=a.world)
        rep["learner_config"] = lcfg or "config/learner.yaml"
        rep["world"] = a.world
        rep["wall_time_s"] = round(time.monotonic() - t0, 2)
        _write_json(a.out, "replications.json", rep, _report_replications(rep))
        return 0
    jdir = None if a.no_journals else (a.journal_dir or a.out / "journals")
    try:
        recs = run_study(a.n1, a.n2, a.trials, a.seed, a.jobs or None, progress=not a.no_progress,
                         journal_dir=jdir, all_states=a.all_states, learner_config=lcfg, world=a.world)
    except JournalError as exc:
        print(f"simulate_study: {exc}", file=sys.stderr)
        return 2
    summary = summarise(recs, a.trials, a.seed)
    summary["learner_config"] = lcfg or "config/learner.yaml"
    summary["world"] = a.world
    summary["wall_time_s"] = round(time.monotonic() - t0, 2)
    write_outputs(recs, summary, a.out)
    print(_report(summary))
    print(f"wrote {a.out}/participants.csv, movements.csv, summary.json ({summary['wall_time_s']} s)")
    if jdir is not None:
        print(f"wrote {len(recs)} journals to {jdir} (analyse with: analyze_study {jdir})")
    return 0


if __name__ == "__main__":   # python -m jaco_teach.study.simulate, as scripts/simulate_study
    sys.exit(main())

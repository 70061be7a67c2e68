"""Simulated studies over a set of worlds (config/worlds.yaml): how a learner holds in worlds it was not
tuned on (issue 16). Each world of the set runs ``studies`` independent studies of ``n1`` + ``n2``
participants (seeds ``seed + 100 * index + k``); per world the mean over its studies, over the set the
shares the targets are stated in. Run by ``scripts/simulate_study --worlds SET`` (docs/learner.md,
"Worlds").
"""
from __future__ import annotations

import sys
import time
from typing import Optional, Sequence

import numpy as np

from .simulate import replicate
from jaco_teach.task.worlds import load_worlds_config, world

#: The issue's targets (held-out worlds): Group 2 within 10 trials in 80 % of worlds, more Group 2 hits
#: at p < .05 in 80 % of studies, Group 1 within 25 trials.
G2_TRIALS, WORLD_SHARE, STUDY_SHARE, G1_TRIALS = 10.0, 0.8, 0.8, 25.0


def evaluate_worlds(set_name: str, studies: int, seed: int = 0, n1: int = 15, n2: int = 18, n_trials: int = 40,
                    jobs: Optional[int] = None, learner_config: Optional[str] = None,
                    indices: Optional[Sequence[int]] = None, progress: bool = True) -> dict:
    """Run ``studies`` studies in every world of ``set_name`` (or those in ``indices``) and summarise:
    per world its description, its studies' rows (as :func:`simulate.replicate` reports them) and
    their means; over the set the share of worlds whose mean Group-2 first-hit trial is within 10, the
    share of studies with more Group-2 hits at p < .05 (permutation test), Group 1's mean first-hit
    trial over all studies and the share of worlds within 25, and the spread of each over worlds."""
    cfg = load_worlds_config()
    if set_name not in cfg.sets:
        raise ValueError(f"no world set {set_name!r} (config/worlds.yaml has {sorted(cfg.sets)})")
    idx = list(range(cfg.sets[set_name][1])) if indices is None else [int(i) for i in indices]
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(idx) * studies, desc=f"{set_name} studies", unit="study", file=sys.stderr)
    rows = []
    t0 = time.monotonic()
    for i in idx:
        w = world(set_name, i)
        seeds = [seed + 100 * i + k for k in range(studies)]
        rep = {"studies": []}
        for sd in seeds:     # one study at a time, for the progress bar
            r = replicate(n1, n2, n_trials, [sd], jobs, progress=False, learner_config=learner_config,
                          world=f"{set_name}:{i}")
            rep["studies"] += r["studies"]
            bar and bar.update(1)
        st = rep["studies"]
        mean = {k: float(np.mean([r[k] for r in st])) for k in st[0] if k not in ("seed", "g2_more_hits")}
        rows.append({"world": w.summary(), "seeds": seeds, "studies": st, "mean": mean,
                     "studies_g2_more_hits_p05": int(sum(r["g2_more_hits"] and r["hits_p"] < 0.05 for r in st))})
    bar and bar.close()
    return {"set": set_name, "studies_per_world": studies, "n1": n1, "n2": n2, "n_trials": n_trials,
            "seed": seed, "learner_config": learner_config or "config/learner.yaml", "worlds": rows,
            "summary": summarise_worlds(rows, n1, n2), "wall_time_s": round(time.monotonic() - t0, 1)}


def summarise_worlds(rows: Sequence[dict], n1: int = 15, n2: int = 18) -> dict:
    """The set's figures from :func:`evaluate_worlds`' per-world rows (see there)."""
    g2 = np.array([r["mean"]["g2_first_hit_trial"] for r in rows])
    g1 = np.array([r["mean"]["g1_first_hit_trial"] for r in rows])
    studies = [s for r in rows for s in r["studies"]]
    power = np.array([s["g2_more_hits"] and s["hits_p"] < 0.05 for s in studies], dtype=float)
    g1_all = np.array([s["g1_first_hit_trial"] for s in studies])
    g2_all = np.array([s["g2_first_hit_trial"] for s in studies])

    def spread(v):
        return {"mean": float(v.mean()), "median": float(np.median(v)), "min": float(v.min()), "max": float(v.max()),
                "sd": float(v.std(ddof=1)) if v.size > 1 else 0.0}

    out = {"n_worlds": len(rows), "n_studies": len(studies),
           "g2_first_hit_trial_per_world": spread(g2), "g1_first_hit_trial_per_world": spread(g1),
           "g2_first_hit_trial_over_studies": float(g2_all.mean()), "g1_first_hit_trial_over_studies": float(g1_all.mean()),
           "share_worlds_g2_within_10": float(np.mean(g2 <= G2_TRIALS)),
           "share_studies_g2_more_hits_p05": float(power.mean()),
           "share_worlds_g1_within_25": float(np.mean(g1 <= G1_TRIALS)),
           "g2_never_hit_share": float(np.mean([s["g2_never_hit"] for s in studies])) / max(n2, 1),
           "g1_never_hit_share": float(np.mean([s["g1_never_hit"] for s in studies])) / max(n1, 1)}
    out["targets"] = {"g2_within_10_in_80pct_of_worlds": out["share_worlds_g2_within_10"] >= WORLD_SHARE,
                      "g2_more_hits_p05_in_80pct_of_studies": out["share_studies_g2_more_hits_p05"] >= STUDY_SHARE,
                      "g1_within_25": out["g1_first_hit_trial_over_studies"] <= G1_TRIALS}
    return out


def report_worlds(res: dict) -> str:
    """A short text report of :func:`evaluate_worlds`' result."""
    s = res["summary"]
    lines = [f"{s['n_worlds']} {res['set']} worlds x {res['studies_per_world']} studies of {res['n1']} + {res['n2']} "
             f"({res['learner_config']}, seed {res['seed']})"]
    for r in res["worlds"]:
        m, w = r["mean"], r["world"]
        lines.append(f"  {w['name']}: G2 {m['g2_first_hit_trial']:.2f}  G1 {m['g1_first_hit_trial']:.2f}  "
                     f"hits {m['g2_hits']:.1f}/{m['g1_hits']:.1f}  p<.05 in {r['studies_g2_more_hits_p05']}/"
                     f"{len(r['studies'])}  (T {w['duration']:.2f} s, aim {w['initial']['aim_error_deg']:+.1f} deg, "
                     f"speed {w['initial']['speed_fraction']:.2f})")
    g2, g1 = s["g2_first_hit_trial_per_world"], s["g1_first_hit_trial_per_world"]
    lines += [f"Group 2 mean first-hit trial per world: mean {g2['mean']:.2f}, median {g2['median']:.2f}, "
              f"{g2['min']:.2f}..{g2['max']:.2f}; within 10 in {100 * s['share_worlds_g2_within_10']:.0f} % of worlds "
              f"(target 80 %)",
              f"more Group 2 hits at p < .05 in {100 * s['share_studies_g2_more_hits_p05']:.0f} % of studies (target 80 %)",
              f"Group 1 mean first-hit trial over studies {s['g1_first_hit_trial_over_studies']:.2f} (target <= 25); "
              f"per world {g1['min']:.2f}..{g1['max']:.2f}, within 25 in {100 * s['share_worlds_g1_within_25']:.0f} %",
              f"never hit: Group 2 {100 * s['g2_never_hit_share']:.1f} %, Group 1 {100 * s['g1_never_hit_share']:.1f} %"]
    return "\n".join(lines)

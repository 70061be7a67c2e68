"""``power_analysis``: simulated studies for a range of n per group -> the power of the hits and
first-hit comparisons, as a table (Markdown and CSV), every study's row (CSV), a JSON record and a
figure (PNG, PDF, SVG).

    ./run.sh scripts/power_analysis --n 10,15,20 --studies 200                  # local processes
    ./run.sh scripts/power_analysis --n 10,15,20 --studies 200 --scheduler tcp://HOST:8786

See :mod:`jaco_teach.analysis.power` for what is simulated and how power is counted.
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from pathlib import Path
from typing import List, Optional, Sequence

import numpy as np

from . import figures as F
from . import labels as L
from .markdown import f, table
from .power import PowerConfig, PowerError, PowerRun, config_record, run_power

__all__ = ["main", "write_outputs", "power_figure"]

_TEXT = {
    "en": {"title": "Power of a study with n per group ({studies} simulated studies per n)",
           "x": "participants per group (n)", "y": "power (%)",
           "hits": "more hits in Group 2", "first_hit": "earlier first hit in Group 2", "target": "80 %"},
    "de": {"title": "Teststärke einer Studie mit n je Gruppe ({studies} simulierte Studien je n)",
           "x": "Teilnehmende je Gruppe (n)", "y": "Teststärke (%)",
           "hits": "mehr Treffer in Gruppe 2", "first_hit": "früherer erster Treffer in Gruppe 2", "target": "80 %"},
}


def power_figure(run: PowerRun, stem: Path, lang: str = "en",
                 formats: Sequence[str] = F.FORMATS) -> List[Path]:
    """Power against n for both comparisons, with 95 % Clopper-Pearson intervals, and the 80 % line."""
    t = _TEXT[lang]
    L.text("trial", lang)
    fig, ax = F._figure(7, 4)
    ns = np.array([r["n"] for r in run.summary], float)
    for k, (name, colour, marker, ls) in enumerate((("hits", F.OKABE_ITO[0], "o", "-"),
                                                    ("first_hit", F.OKABE_ITO[5], "s", "--"))):
        pw = np.array([100 * r[f"power_{name}"] for r in run.summary])
        lo = np.array([100 * r[f"power_{name}_lo"] for r in run.summary])
        hi = np.array([100 * r[f"power_{name}_hi"] for r in run.summary])
        dx = (k - 0.5) * 0.06 * (np.min(np.diff(ns)) if ns.size > 1 else 1.0)   # keep the bars apart
        ax.errorbar(ns + dx, pw, yerr=[pw - lo, hi - pw], color=colour, marker=marker, linestyle=ls, capsize=3,
                    label=t[name])
    ax.axhline(80, color="grey", lw=1, ls=":", label=t["target"])
    ax.set_xticks(ns)
    ax.set_xlabel(t["x"])
    ax.set_ylabel(t["y"])
    ax.set_ylim(0, 102)
    studies = sorted({r["studies"] for r in run.summary})
    ax.set_title(t["title"].format(studies="/".join(map(str, studies))), fontsize="medium")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return F.save(fig, stem, formats)


def _markdown(run: PowerRun, wall: float) -> List[str]:
    c = run.config
    md = ["# Power analysis", "",
          f"{c.studies} simulated studies per n (seeds {c.seed}..{c.seed + c.studies - 1}), {c.n_trials} trials per "
          f"participant, learner {c.learner_name}; run on {run.where} in {wall:.1f} s. Power: share of studies "
          f"with p < {c.alpha} (permutation test of Mann-Whitney U, Monte Carlo with {c.resamples} resamples "
          f"beyond {c.exact_limit} relabellings) **and** the effect in the paper's direction; 95 % "
          f"Clopper-Pearson intervals. δ: Cliff's delta of Group 2 against Group 1 (median over studies). "
          f"Hits are movements (0..{2 * c.n_trials}), first hit per movement (never = {2 * c.n_trials + 1}). "
          f"Studies of different n with one seed are nested (the smaller is the first n participants per "
          f"group of the larger).", ""]
    md += table(["n per group", "studies", "power: hits", "95 % CI", "two-sided rejections", "median δ hits",
                 "mean hits G1 / G2", "power: first hit", "95 % CI", "two-sided rejections", "median δ first hit",
                 "mean first hit G1 / G2"],
                [[r["n"], r["studies"], f"{100 * r['power_hits']:.1f} %",
                  f"{100 * r['power_hits_lo']:.1f}-{100 * r['power_hits_hi']:.1f} %",
                  f"{100 * r['reject_hits_two_sided']:.1f} %", f(r["median_delta_hits"], 3),
                  f"{f(r['hits_g1_mean'])} / {f(r['hits_g2_mean'])}", f"{100 * r['power_first_hit']:.1f} %",
                  f"{100 * r['power_first_hit_lo']:.1f}-{100 * r['power_first_hit_hi']:.1f} %",
                  f"{100 * r['reject_first_hit_two_sided']:.1f} %", f(r["median_delta_first_hit"], 3),
                  f"{f(r['first_hit_g1_mean'])} / {f(r['first_hit_g2_mean'])}"] for r in run.summary])
    return md


def _csv(path: Path, rows: Sequence[dict]) -> None:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def write_outputs(run: PowerRun, out: Path, wall: float, lang: str = "en",
                  formats: Sequence[str] = F.FORMATS) -> List[Path]:
    """power.md, power_table.csv, power_studies.csv, power.json and the figure power.* under ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    md = _markdown(run, wall)
    figs = power_figure(run, out / "power", lang, formats)
    png = [p for p in figs if p.suffix == ".png"]
    if png:
        md += [f"![power]({png[0].name})", ""]
    (out / "power.md").write_text("\n".join(md), encoding="utf-8")
    _csv(out / "power_table.csv", run.summary)
    _csv(out / "power_studies.csv", run.rows)
    (out / "power.json").write_text(json.dumps({"config": config_record(run.config), "where": run.where,
                                                "wall_time_s": round(wall, 2), "workers": run.workers,
                                                "summary": run.summary}, indent=1), encoding="utf-8")
    return [out / n for n in ("power.md", "power_table.csv", "power_studies.csv", "power.json")] + figs


def _ints(text: str) -> List[int]:
    out: List[int] = []
    for part in text.replace(" ", ",").split(","):
        if not part:
            continue
        if ":" in part:                     # a:b:step
            a, b, *s = (int(x) for x in part.split(":"))
            out += list(range(a, b + 1, s[0] if s else 1))
        else:
            out.append(int(part))
    return sorted(set(out))


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Command line of scripts/power_analysis; returns the exit code (2 on bad settings)."""
    ap = argparse.ArgumentParser(prog="power_analysis", description=__doc__.split("\n")[0])
    ap.add_argument("--n", default="10,15,20", help="participants per group: a list (10,15,20) or a range "
                    "(10:30:5); default 10,15,20")
    ap.add_argument("--studies", type=int, default=200, help="simulated studies per n (default 200)")
    ap.add_argument("--seed", type=int, default=0, help="first study seed (studies use seed..seed+studies-1)")
    ap.add_argument("--trials", type=int, default=40, help="trials per participant (paper: 40)")
    ap.add_argument("--learner-config", type=Path, default=None,
                    help="learner YAML (default config/learner.yaml; config/learner_paper.yaml: the paper's "
                         "learner as literally described); sent to the workers as text")
    ap.add_argument("--alpha", type=float, default=0.05, help="two-sided significance level (default 0.05)")
    ap.add_argument("--resamples", type=int, default=10_000, help="Monte Carlo permutations per test (default 10000)")
    ap.add_argument("--exact-limit", type=int, default=20_000,
                    help="enumerate all relabellings up to this many (default 20000)")
    ap.add_argument("--jobs", type=int, default=0, help="local processes (0 = all cores, 1 = this process)")
    ap.add_argument("--scheduler", default=None,
                    help="Dask scheduler address, e.g. tcp://HOST:8786: run the studies on that cluster")
    ap.add_argument("-o", "--out", type=Path, default=Path("results/power"), help="output folder")
    ap.add_argument("--lang", choices=L.LANGUAGES, default="en", help="language of the figure")
    ap.add_argument("--formats", default="png,pdf,svg", help="figure formats (default png,pdf,svg)")
    ap.add_argument("--fresh", action="store_true",
                    help="start afresh instead of resuming from OUT/power_checkpoint.jsonl")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    try:
        ns = tuple(_ints(a.n))
    except ValueError:
        ap.error(f"--n: expected whole numbers such as 10,15,20 or 10:30:5, got {a.n!r}")
    formats = tuple(x.strip() for x in a.formats.split(",") if x.strip())
    if not formats or any(x not in F.FORMATS for x in formats):
        ap.error(f"--formats: expected some of {list(F.FORMATS)}")
    text, name = None, "config/learner.yaml"
    if a.learner_config is not None:
        try:
            text = a.learner_config.read_text(encoding="utf-8")
            from jaco_teach.learning.settings import load_learner_config
            load_learner_config(str(a.learner_config.resolve()))      # a bad file fails here, not on a worker
        except (OSError, UnicodeDecodeError, ValueError) as exc:
            print(f"power_analysis: --learner-config {a.learner_config}: {exc}", file=sys.stderr)
            return 2
        name = str(a.learner_config)
    cfg = PowerConfig(ns, a.studies, a.seed, a.trials, text, name, a.alpha, a.resamples, a.exact_limit)
    ckpt = a.out / "power_checkpoint.jsonl"
    if a.fresh and ckpt.exists():
        ckpt.unlink()
    t0 = time.monotonic()
    try:
        run = run_power(cfg, jobs=a.jobs or None, scheduler=a.scheduler, progress=not a.no_progress,
                        checkpoint=ckpt)
    except PowerError as exc:
        print(f"power_analysis: {exc}", file=sys.stderr)
        return 2
    wall = time.monotonic() - t0
    write_outputs(run, a.out, wall, a.lang, formats)
    print("\n".join(line for line in _markdown(run, wall) if line.startswith("|")))
    print(f"{len(run.rows)} study rows on {run.where} in {wall:.1f} s; wrote {a.out}/power.md, power_table.csv, "
          f"power_studies.csv, power.json, power.{{{','.join(formats)}}}")
    return 0

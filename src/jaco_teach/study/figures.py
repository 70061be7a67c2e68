"""The report's figures (matplotlib, Agg backend: no display needed), each saved as PNG.

Every function takes already computed numbers (from ``study.analysis``) and a path, draws one figure,
writes it and returns the path; none computes a statistic itself.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")  # headless: the report runs on lab servers and in CI without a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

__all__ = ["hits_per_trial", "ranking_distribution", "reason_categories", "modality_usage", "sus_per_modality"]

_GROUP_COLOURS = {1: "#4c72b0", 2: "#dd8452"}
_DPI = 120


def _save(fig, path: os.PathLike | str) -> Path:
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(p, dpi=_DPI, format="png")
    plt.close(fig)
    return p


def hits_per_trial(percent: Mapping[int, Sequence[float]], path: os.PathLike | str) -> Path:
    """Line plot of the percentage of participants hitting in each trial, one line per group.

    ``percent``: group (1|2) -> (T,) percentages for trials 1..T.
    """
    fig, ax = plt.subplots(figsize=(8, 3.6))
    for g, values in sorted(percent.items()):
        v = np.asarray(values, float)
        ax.plot(np.arange(1, v.size + 1), v, marker="o", ms=3, lw=1.5, color=_GROUP_COLOURS.get(g),
                label=f"Group {g}")
    ax.set_xlabel("trial")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel("participants hitting (%)")
    ax.set_ylim(0, 102)
    ax.set_title("Hits per trial")
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
    return _save(fig, path)


def ranking_distribution(dist: Mapping[str, Sequence[float]], path: os.PathLike | str) -> Path:
    """Stacked bars: for each modality the percentage of its rankings at position 1, 2, ...

    ``dist``: modality -> (positions,) percentages (each row sums to 100).
    """
    mods = list(dist)
    data = np.array([np.asarray(dist[m], float) for m in mods]).reshape(len(mods), -1)
    positions = data.shape[1]
    cmap = plt.get_cmap("RdYlGn_r", max(positions, 2))
    fig, ax = plt.subplots(figsize=(8, 3.8))
    bottom = np.zeros(len(mods))
    for r in range(positions):
        ax.bar(mods, data[:, r], bottom=bottom, color=cmap(r), edgecolor="white", label=f"rank {r + 1}")
        bottom += data[:, r]
    ax.set_ylabel("share of rankings (%)")
    ax.set_ylim(0, 100)
    ax.set_title("Ranking of the meta-modalities")
    ax.legend(bbox_to_anchor=(1.01, 1), loc="upper left", fontsize="small")
    return _save(fig, path)


def reason_categories(counts: Mapping[str, Sequence[int]], path: os.PathLike | str) -> Path:
    """Horizontal stacked bars: how often each reason category was given, split by the rank it
    justified (same colours as :func:`ranking_distribution`). ``counts``: category -> (positions,)."""
    cats = list(counts)[::-1]              # largest first from the top
    data = np.array([np.asarray(counts[c], float) for c in cats]).reshape(len(cats), -1)
    positions = data.shape[1]
    cmap = plt.get_cmap("RdYlGn_r", max(positions, 2))
    fig, ax = plt.subplots(figsize=(8, 0.9 + 0.4 * max(len(cats), 1)))
    left = np.zeros(len(cats))
    for r in range(positions):
        ax.barh(cats, data[:, r], left=left, color=cmap(r), edgecolor="white", label=f"rank {r + 1}")
        left += data[:, r]
    ax.set_xlabel("reasons given")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_title("Reasons for the rankings, by category")
    ax.legend(bbox_to_anchor=(1.01, 1), loc="upper left", fontsize="small")
    return _save(fig, path)


def modality_usage(participants_pct: Mapping[str, float], interactions_pct: Mapping[str, float],
                   path: os.PathLike | str) -> Path:
    """Grouped bars per modality: % of participants who used it at least once, % of all uses."""
    mods = list(participants_pct)
    x = np.arange(len(mods))
    fig, ax = plt.subplots(figsize=(8, 3.8))
    ax.bar(x - 0.2, [participants_pct[m] for m in mods], 0.4, label="participants who used it (%)",
           color="#55a868")
    ax.bar(x + 0.2, [interactions_pct[m] for m in mods], 0.4, label="share of all uses (%)", color="#8172b2")
    ax.set_xticks(x)
    ax.set_xticklabels([m.replace("_", " ") for m in mods], rotation=20)
    ax.set_ylim(0, 125)                # headroom for the legend above full bars
    ax.set_yticks(range(0, 101, 20))
    ax.set_ylabel("%")
    ax.set_title("Modality usage (Group 2)")
    ax.legend(fontsize="small", loc="upper center", ncol=2)
    return _save(fig, path)


def sus_per_modality(scores: Mapping[str, Sequence[float]], path: os.PathLike | str) -> Path:
    """Box plots of SUS scores (0..100) per modality, each participant's score as a dot, mean as a
    diamond."""
    mods = [m for m in scores if len(scores[m])]
    fig, ax = plt.subplots(figsize=(8, 3.8))
    if mods:
        data = [np.asarray(scores[m], float) for m in mods]
        ax.boxplot(data, labels=mods, widths=0.5, showfliers=False)
        rng = np.random.default_rng(0)   # fixed jitter: the same data draws the same figure
        for i, d in enumerate(data, 1):
            ax.plot(i + rng.uniform(-0.12, 0.12, d.size), d, "o", ms=3, alpha=0.6, color="#4c72b0")
            ax.plot(i, d.mean(), "D", color="#c44e52", ms=6)
    ax.set_ylim(-2, 102)
    ax.set_ylabel("SUS score")
    ax.set_title("SUS per meta-modality (dots: participants, diamond: mean)")
    ax.grid(axis="y", alpha=0.3)
    return _save(fig, path)

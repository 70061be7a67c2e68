"""The report's figures (matplotlib, Agg backend: no display needed), each saved as PNG, PDF and SVG.

Every function takes already computed numbers and a path stem (``dir/name``, no suffix), draws one
figure, writes ``stem.png``, ``stem.pdf`` and ``stem.svg`` and returns their paths; none computes a
statistic itself. Conventions: the sample size is in every legend or tick label; colours are the
Okabe-Ito palette (distinguishable with every common colour-vision deficiency) for categories and
viridis for ordered ones (ranks), and the two groups also differ in marker and line style, so a
greyscale print still tells them apart; labels come from ``analysis.labels`` in English or German.
Text stays text in PDF (TrueType) and SVG, so a figure can be edited for a paper; files carry no
creation date, so the same data give the same bytes.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Dict, List, Mapping, Sequence

import matplotlib

matplotlib.use("Agg")  # headless: the report runs on lab servers and in CI without a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from . import labels as L  # noqa: E402

__all__ = ["FORMATS", "OKABE_ITO", "GROUP_STYLE", "save", "hits_per_trial", "learning_progress",
           "ranking_distribution", "reason_categories", "modality_usage", "sus_per_modality", "per_group"]

FORMATS = ("png", "pdf", "svg")

OKABE_ITO = ("#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#F0E442", "#000000")
"""Okabe & Ito's colour-blind-safe palette (blue, orange, bluish green, reddish purple, sky blue,
vermillion, yellow, black)."""

GROUP_STYLE = {1: {"color": OKABE_ITO[0], "marker": "o", "linestyle": "-"},
               2: {"color": OKABE_ITO[1], "marker": "s", "linestyle": "--"}}

_DPI = 150
_RC = {"font.family": "DejaVu Sans", "pdf.fonttype": 42, "svg.fonttype": "none", "axes.spines.top": False,
       "axes.spines.right": False, "svg.hashsalt": "jaco_teach"}
_METADATA = {"png": {"Software": None}, "pdf": {"CreationDate": None, "Producer": None, "Creator": None},
             "svg": {"Date": None, "Creator": None}}


def save(fig, stem: os.PathLike | str, formats: Sequence[str] = FORMATS) -> List[Path]:
    """Write ``fig`` as ``stem.png`` (150 dpi), ``stem.pdf`` and ``stem.svg`` (or the ``formats``
    given); close it; return the paths."""
    bad = [x for x in formats if x not in FORMATS]
    if bad or not formats:
        raise ValueError(f"figure formats must be some of {list(FORMATS)}, got {list(formats)}")
    s = Path(stem)
    s.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    out = []
    with plt.rc_context(_RC):
        for fmt in formats:
            p = s.with_name(s.name + "." + fmt)
            fig.savefig(p, dpi=_DPI, format=fmt, metadata=_METADATA[fmt])
            out.append(p)
    plt.close(fig)
    return out


def _figure(w: float, h: float):
    with plt.rc_context(_RC):
        return plt.subplots(figsize=(w, h))


def hits_per_trial(percent: Mapping[int, Sequence[float]], n: Mapping[int, int], stem: os.PathLike | str,
                   lang: str = "en", formats: Sequence[str] = FORMATS) -> List[Path]:
    """Percentage of participants hitting in each trial, one line per group.

    ``percent``: group (1|2) -> (T,) percentages for trials 1..T; ``n``: group -> participants.
    """
    fig, ax = _figure(8, 3.6)
    for g, values in sorted(percent.items()):
        v = np.asarray(values, float)
        st = GROUP_STYLE.get(g, {})
        ax.plot(np.arange(1, v.size + 1), v, ms=3.5, lw=1.5, label=L.group(g, lang, n[g]), **st)
    ax.set_xlabel(L.text("trial", lang))
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel(L.text("hits_y", lang))
    ax.set_ylim(0, 102)
    ax.set_title(L.text("hits_title", lang))
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
    return save(fig, stem, formats)


def learning_progress(distances: Mapping[int, np.ndarray], stem: os.PathLike | str,
                      lang: str = "en", formats: Sequence[str] = FORMATS) -> List[Path]:
    """Median (line) and interquartile range (band) per trial of the ball-to-hole distance, per group.

    ``distances``: group -> (n_participants, T) metres, NaN where unknown (a trial not reached, a
    distance nobody recorded); the legend gives the participants with at least one distance.
    """
    fig, ax = _figure(8, 3.8)
    drawn = False
    for g, d in sorted(distances.items()):
        d = np.asarray(d, float).reshape(len(d), -1)
        have = np.isfinite(d)
        n = int(have.any(axis=1).sum())
        if n == 0:
            continue
        cols = have.any(axis=0)
        t = np.arange(1, d.shape[1] + 1)[cols]
        q25, med, q75 = (np.nanpercentile(d[:, cols], q, axis=0) for q in (25, 50, 75))
        st = GROUP_STYLE.get(g, {})
        ax.fill_between(t, q25, q75, color=st.get("color"), alpha=0.22, lw=0, step=None)
        ax.plot(t, med, ms=3, lw=1.6, label=L.group(g, lang, n), **st)
        drawn = True
    if not drawn:
        ax.text(0.5, 0.5, L.text("progress_none", lang), ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel(L.text("trial", lang))
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel(L.text("progress_y", lang))
    ax.set_ylim(bottom=0)
    ax.set_title(L.text("progress_title", lang))
    ax.grid(alpha=0.3)
    if drawn:
        ax.legend(loc="best")
    return save(fig, stem, formats)


def _ordered_colours(k: int):
    cmap = plt.get_cmap("viridis")
    return [cmap(x) for x in np.linspace(0.0, 0.92, max(k, 2))][:k]


def ranking_distribution(dist: Mapping[str, Sequence[float]], n: Mapping[str, int], stem: os.PathLike | str,
                         lang: str = "en", formats: Sequence[str] = FORMATS) -> List[Path]:
    """Stacked bars: for each modality the percentage of its rankings at position 1, 2, ...

    ``dist``: modality -> (positions,) percentages (each row sums to 100); ``n``: times ranked.
    """
    mods = list(dist)
    data = np.array([np.asarray(dist[m], float) for m in mods]).reshape(len(mods), -1)
    positions = data.shape[1]
    colours = _ordered_colours(positions)
    fig, ax = _figure(8.5, 4.0)
    bottom = np.zeros(len(mods))
    ticks = [L.text("n_suffix", lang, label=L.modality(m, lang), n=n[m]) for m in mods]
    for r in range(positions):
        ax.bar(ticks, data[:, r], bottom=bottom, color=colours[r], edgecolor="white",
               label=L.text("rank_k", lang, k=r + 1))
        bottom += data[:, r]
    ax.set_ylabel(L.text("ranking_y", lang))
    ax.set_ylim(0, 100)
    ax.set_title(L.text("ranking_title", lang))
    ax.legend(bbox_to_anchor=(1.01, 1), loc="upper left", fontsize="small")
    return save(fig, stem, formats)


def reason_categories(counts: Mapping[str, Sequence[int]], stem: os.PathLike | str,
                      lang: str = "en", formats: Sequence[str] = FORMATS) -> List[Path]:
    """Horizontal stacked bars: how often each reason category was given, split by the rank it
    justified (colours as :func:`ranking_distribution`). ``counts``: category -> (positions,)."""
    cats = list(counts)[::-1]              # largest first from the top
    data = np.array([np.asarray(counts[c], float) for c in cats]).reshape(len(cats), -1)
    positions = data.shape[1]
    colours = _ordered_colours(positions)
    fig, ax = _figure(8.5, 1.0 + 0.42 * max(len(cats), 1))
    left = np.zeros(len(cats))
    ticks = [f"{c} (n = {int(data[i].sum())})" for i, c in enumerate(cats)]
    for r in range(positions):
        ax.barh(ticks, data[:, r], left=left, color=colours[r], edgecolor="white",
                label=L.text("rank_k", lang, k=r + 1))
        left += data[:, r]
    ax.set_xlabel(L.text("reasons_x", lang))
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_title(L.text("reasons_title", lang))
    ax.legend(bbox_to_anchor=(1.01, 1), loc="upper left", fontsize="small")
    return save(fig, stem, formats)


def modality_usage(participants_pct: Mapping[str, float], interactions_pct: Mapping[str, float],
                   uses: Mapping[str, int], n: int, stem: os.PathLike | str, lang: str = "en",
                   formats: Sequence[str] = FORMATS) -> List[Path]:
    """Grouped bars per modality: % of the ``n`` participants who used it at least once (plain), %
    of all uses (hatched); ``uses``: counts, in the tick labels."""
    mods = list(participants_pct)
    x = np.arange(len(mods))
    fig, ax = _figure(8.5, 4.0)
    ax.bar(x - 0.2, [participants_pct[m] for m in mods], 0.4, label=L.text("usage_participants", lang),
           color=OKABE_ITO[2])
    ax.bar(x + 0.2, [interactions_pct[m] for m in mods], 0.4, label=L.text("usage_share", lang),
           color=OKABE_ITO[3], hatch="//", edgecolor="white")
    ax.set_xticks(x)
    ax.set_xticklabels([L.text("uses_suffix", lang, label=L.modality(m, lang), n=uses[m]) for m in mods],
                       rotation=20, fontsize="small")
    ax.set_ylim(0, 125)                # headroom for the legend above full bars
    ax.set_yticks(range(0, 101, 20))
    ax.set_ylabel("%")
    ax.set_title(L.text("usage_title", lang, n=n))
    ax.legend(fontsize="small", loc="upper center", ncol=2)
    return save(fig, stem, formats)


def _boxes(ax, data: Sequence[np.ndarray], colours: Sequence[str]) -> None:
    ax.boxplot(data, widths=0.5, showfliers=False, medianprops={"color": "black"})
    rng = np.random.default_rng(0)   # fixed jitter: the same data draws the same figure
    for i, (d, c) in enumerate(zip(data, colours), 1):
        ax.plot(i + rng.uniform(-0.12, 0.12, d.size), d, "o", ms=3.5, alpha=0.7, color=c)
        ax.plot(i, d.mean(), "D", color="black", mfc="white", ms=6)


def sus_per_modality(scores: Mapping[str, Sequence[float]], stem: os.PathLike | str,
                     lang: str = "en", formats: Sequence[str] = FORMATS) -> List[Path]:
    """Box plots of SUS scores (0..100) per modality, participants as dots, the mean as a diamond."""
    mods = [m for m in scores if len(scores[m])]
    fig, ax = _figure(8.5, 4.0)
    if mods:
        data = [np.asarray(scores[m], float) for m in mods]
        _boxes(ax, data, [OKABE_ITO[0]] * len(data))
        ax.set_xticks(range(1, len(mods) + 1))
        ax.set_xticklabels([L.text("n_suffix", lang, label=L.modality(m, lang), n=len(scores[m])) for m in mods],
                           fontsize="small")
    ax.set_ylim(-2, 102)
    ax.set_ylabel(L.text("sus_y", lang))
    ax.set_title(L.text("sus_title", lang))
    ax.grid(axis="y", alpha=0.3)
    return save(fig, stem, formats)


def per_group(values: Mapping[int, Sequence[float]], ylabel_key: str, title_key: str, stem: os.PathLike | str,
              lang: str = "en", formats: Sequence[str] = FORMATS) -> List[Path]:
    """Box plot and dots of one value per participant, one box per group (NaNs left out and not
    counted in n); for decision time and session length."""
    groups = sorted(values)
    data: Dict[int, np.ndarray] = {}
    for g in groups:
        v = np.asarray(values[g], float)
        data[g] = v[np.isfinite(v)]
    fig, ax = _figure(5.5, 4.0)
    shown = [g for g in groups if data[g].size]
    if shown:
        _boxes(ax, [data[g] for g in shown], [GROUP_STYLE.get(g, {}).get("color", "grey") for g in shown])
        ax.set_xticks(range(1, len(shown) + 1))
        ax.set_xticklabels([L.group(g, lang, data[g].size) for g in shown])
    else:
        ax.text(0.5, 0.5, L.text("none_recorded", lang), ha="center", va="center", transform=ax.transAxes)
    ax.set_ylabel(L.text(ylabel_key, lang))
    ax.set_ylim(bottom=0)
    ax.set_title(L.text(title_key, lang), fontsize="medium")
    ax.grid(axis="y", alpha=0.3)
    return save(fig, stem, formats)

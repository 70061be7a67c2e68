"""How Group 2 used the meta-modalities: the paper's two usage measures and the correlations of use,
speed and exploration with hits, over :class:`~jaco_teach.analysis.records.Participant` records (the
statistics themselves are scipy's)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence

import numpy as np
from scipy import stats

from .records import USAGE_MODALITIES, Participant

__all__ = ["UsageFrequency", "usage_frequency", "CorrelationResult", "usage_correlations"]


@dataclass(frozen=True)
class UsageFrequency:
    """Modality usage over participants: ``participants_pct`` (used at least once, % of participants),
    ``interactions_pct`` (% of all meta-modality uses), ``uses`` (total count), ``n_participants``."""
    participants_pct: Dict[str, float]
    interactions_pct: Dict[str, float]
    uses: Dict[str, int]
    n_participants: int


def usage_frequency(ps: Sequence[Participant], modalities: Sequence[str] = USAGE_MODALITIES) -> UsageFrequency:
    """Both of the paper's usage measures over ``ps`` (normally Group 2)."""
    uses = {m: int(sum(p.usage_totals[m] for p in ps)) for m in modalities}
    total = sum(uses.values())
    n = len(ps)
    part = {m: (100.0 * sum(1 for p in ps if p.usage_totals[m] > 0) / n if n else math.nan) for m in modalities}
    inter = {m: (100.0 * uses[m] / total if total else math.nan) for m in modalities}
    return UsageFrequency(part, inter, uses, n)


@dataclass(frozen=True)
class CorrelationResult:
    """Spearman's rho between ``variable`` per trial and hits per trial (0..2), over ``n`` trials;
    ``note`` says why rho is NaN when it is."""
    variable: str
    n: int
    rho: float
    p: float
    note: str = ""


def usage_correlations(ps: Sequence[Participant], modalities: Sequence[str] = USAGE_MODALITIES
                       ) -> List[CorrelationResult]:
    """Spearman correlations over all completed trials of ``ps`` pooled: uses of each modality in the
    trial, and the speed factor and exploration level in effect, against the trial's hit movements.

    Trials of one participant are not independent, so the p-values are optimistic (as in the paper).
    A constant variable gives rho = p = NaN.
    """
    rows_hits: List[float] = []
    cols: Dict[str, Optional[List[float]]] = {m: [] for m in modalities}
    cols["speed factor"], cols["exploration level"] = [], []
    for p in ps:
        k = p.feedback_trials
        rows_hits.extend(p.hits[:k].sum(axis=1).tolist())
        for m in modalities:
            if p.usage[m] is None or cols[m] is None:
                cols[m] = None                  # one participant without per-trial uses spoils the pool
            else:
                cols[m].extend(p.usage[m][:k].tolist())
        # the speed in effect (the arm runs slower than asked where the joints' limits require it)
        cols["speed factor"].extend((p.speed if p.speed_effective is None else p.speed_effective)[:k].tolist())
        cols["exploration level"].extend(p.exploration[:k].tolist())
    y = np.asarray(rows_hits, float)
    out = []
    for name, xs in cols.items():
        if xs is None:
            out.append(CorrelationResult(name, 0, math.nan, math.nan, "per-trial uses not recorded"))
            continue
        x = np.asarray(xs, float)
        ok = np.isfinite(x)
        if ok.sum() < 3:
            out.append(CorrelationResult(name, int(ok.sum()), math.nan, math.nan, "fewer than 3 trials"))
            continue
        if np.ptp(x[ok]) == 0 or np.ptp(y[ok]) == 0:
            out.append(CorrelationResult(name, int(ok.sum()), math.nan, math.nan, "no variation (variable or hits)"))
            continue
        r = stats.spearmanr(x[ok], y[ok])
        out.append(CorrelationResult(name, int(ok.sum()), float(r.correlation), float(r.pvalue)))
    return out

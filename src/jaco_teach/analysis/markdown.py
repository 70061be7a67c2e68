"""Small Markdown helpers of the report: number formats and tables."""
from __future__ import annotations

import math
from typing import List, Optional, Sequence

from .effects import Interval

__all__ = ["f", "p", "table", "ci", "figure_links"]


def f(v: Optional[float], nd: int = 2) -> str:
    """``v`` with ``nd`` decimals; 'n/a' for None or NaN."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "n/a"
    return f"{v:.{nd}f}"


def p(v: Optional[float]) -> str:
    """A p-value: 4 decimals, or scientific below 1e-4."""
    if v is not None and 0 < v < 1e-4:
        return f"{v:.1e}"
    return f(v, 4)


def ci(iv: Interval, nd: int = 2) -> str:
    """'[low, high]' of an interval, with the method when it is not BCa ('n/a' without one)."""
    if iv.method == "none" or math.isnan(iv.low):
        return "n/a"
    tag = "" if iv.method == "BCa" else f" ({iv.method})"
    return f"[{f(iv.low, nd)}, {f(iv.high, nd)}]{tag}"


def table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> List[str]:
    """Lines of a Markdown table (with a blank line after it)."""
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out + [""]


def figure_links(title: str, paths: Sequence, base) -> List[str]:
    """An image link to the PNG of ``paths`` (relative to ``base``) and plain links to the others."""
    rel = [str(x.relative_to(base)) for x in paths]
    png = [r for r in rel if r.endswith(".png")]
    others = ", ".join(f"[{r.rsplit('.', 1)[1].upper()}]({r})" for r in rel if not r.endswith(".png"))
    out = [f"![{title}]({png[0]})", ""] if png else []
    return out + ([f"{'Also as' if png else title.capitalize() + ':'} {others}.", ""] if others else [])

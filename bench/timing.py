"""Small timing helpers shared by the benchmarks: medians of repeated runs."""
from __future__ import annotations

import os
import statistics
import time
from typing import Callable


def median_time(fn: Callable[[], object], repeat: int = 7, number: int | None = None,
                budget: float = 0.2) -> float:
    """Median over ``repeat`` runs of the mean seconds per call of ``fn``.

    ``number`` calls per run; by default as many as fit in about ``budget`` seconds.
    """
    fn()  # warm caches and lazy imports outside the measurement
    if number is None:
        t0 = time.perf_counter()
        fn()
        one = max(time.perf_counter() - t0, 1e-7)
        number = max(1, min(100000, int(budget / one)))
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        runs.append((time.perf_counter() - t0) / number)
    return statistics.median(runs)


def side_by_side(fns: dict[str, Callable[[], object]], repeat: int = 9, budget: float = 0.05) -> dict[str, float]:
    """Median seconds per call of each of ``fns``, timed in alternation: every round runs each one
    for about ``budget`` seconds, so a change of load on the host hits all of them alike and their
    ratios stay comparable."""
    numbers = {}
    for name, fn in fns.items():
        fn()  # warm caches and lazy imports outside the measurement
        t0 = time.perf_counter()
        fn()
        one = max(time.perf_counter() - t0, 1e-7)
        numbers[name] = max(1, min(100000, int(budget / one)))
    runs: dict[str, list[float]] = {name: [] for name in fns}
    for _ in range(repeat):
        for name, fn in fns.items():
            n = numbers[name]
            t0 = time.perf_counter()
            for _ in range(n):
                fn()
            runs[name].append((time.perf_counter() - t0) / n)
    return {name: statistics.median(r) for name, r in runs.items()}


def load_average() -> float:
    """The host's 1-minute load average (the machine is shared; figures taken under load say so)."""
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def fmt(seconds: float) -> str:
    """Human units: ns, us, ms or s."""
    if seconds < 1e-6:
        return f"{seconds * 1e9:.0f} ns"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.1f} us"
    if seconds < 1:
        return f"{seconds * 1e3:.2f} ms"
    return f"{seconds:.2f} s"


def table(rows: list[tuple], header: tuple) -> str:
    """A plain aligned text table."""
    cells = [tuple(str(c) for c in header)] + [tuple(str(c) for c in r) for r in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths)) for r in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)

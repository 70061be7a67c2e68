"""``analyze_study``: journals and questionnaires in, a Markdown report with tables, figures and data
files out.

Reads every ``*.jsonl`` journal of the given folders and the questionnaire CSV files, runs the paper's
measures and tests with effect sizes and confidence intervals, draws the figures (PNG, PDF, SVG) and
writes ``report.md`` beside ``figures/`` and ``data/``. Exit code 0 on success, 2 on bad input with a
message naming file, line and column (every problem of a questionnaire file at once).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Optional, Sequence

from jaco_teach.study.journal_format import JournalError

from .effects import DEFAULT_RESAMPLES
from .figures import FORMATS
from .labels import LANGUAGES
from .questionnaire import META_MODALITIES, QuestionnaireError
from .report import SUS_EXCLUDED_DEFAULT, write_report
from .tables import load_study

__all__ = ["main"]


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Command line of ``scripts/analyze_study``; returns the exit code (2 on bad input)."""
    ap = argparse.ArgumentParser(prog="analyze_study", description=__doc__.split("\n")[0])
    ap.add_argument("journal_dir", type=Path, nargs="+",
                    help="folder(s) with one <participant>.jsonl journal each (or simulate_study's output "
                         "folder, or its summary.json)")
    ap.add_argument("--satisfaction", type=Path, help="satisfaction CSV (participant, group, satisfaction)")
    ap.add_argument("--sus", type=Path, help="SUS CSV (participant, modality, q1..q10)")
    ap.add_argument("--ranking", type=Path, help="ranking CSV (participant, modality, rank, reason, reason_category)")
    ap.add_argument("--encoding", default=None,
                    help="encoding of the questionnaire files (default: UTF-8, else read as Windows-1252 "
                         "with a note in the report), e.g. cp1252 or latin-1")
    ap.add_argument("--strict", action="store_true",
                    help="a journal without questionnaire rows, or a questionnaire id without a journal, is "
                         "an error instead of a remark in the report")
    ap.add_argument("-o", "--out", type=Path, default=Path("study_report"), help="output folder (default study_report)")
    ap.add_argument("--lang", choices=LANGUAGES, default="en", help="language of the figures' labels (default en)")
    ap.add_argument("--formats", default="png,pdf,svg", help="figure formats, comma-separated (default png,pdf,svg)")
    ap.add_argument("--seed", type=int, default=0, help="seed of Monte Carlo permutation tests and bootstraps")
    ap.add_argument("--resamples", type=int, default=100_000, help="Monte Carlo resamples when not exact")
    ap.add_argument("--bootstrap-resamples", type=int, default=DEFAULT_RESAMPLES,
                    help=f"bootstrap resamples per confidence interval (default {DEFAULT_RESAMPLES})")
    ap.add_argument("--exact-limit", type=int, default=200_000,
                    help="enumerate all relabellings of the group tests up to this many")
    ap.add_argument("--sus-exclude", default=",".join(SUS_EXCLUDED_DEFAULT),
                    help="comma-separated modalities left out of the Friedman test (default demonstration)")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    a = ap.parse_args(argv)
    if a.resamples < 1 or a.exact_limit < 1 or a.bootstrap_resamples < 2:
        ap.error("--resamples and --exact-limit must be positive, --bootstrap-resamples at least 2")
    excl = tuple(m.strip() for m in a.sus_exclude.split(",") if m.strip())
    formats = tuple(x.strip().lower() for x in a.formats.split(",") if x.strip())
    if not formats or any(x not in FORMATS for x in formats):
        ap.error(f"--formats: expected some of {list(FORMATS)}, got {a.formats!r}")
    bad = [m for m in excl if m not in META_MODALITIES]
    if bad:
        ap.error(f"--sus-exclude: unknown modality {bad}; expected some of {list(META_MODALITIES)}")
    try:
        data = load_study(a.journal_dir, a.satisfaction, a.sus, a.ranking, encoding=a.encoding,
                          progress=not a.no_progress)
        problems = [line for chk in data.checks for line in chk.mismatches()]
        if a.strict and problems:
            print("analyze_study: questionnaires and journals do not match (--strict):\n  "
                  + "\n  ".join(problems), file=sys.stderr)
            return 2
        path = write_report(data, a.out, seed=a.seed, n_resamples=a.resamples, exact_limit=a.exact_limit,
                            sus_exclude=excl, bootstrap_resamples=a.bootstrap_resamples, lang=a.lang, formats=formats,
                            progress=not a.no_progress)
    except (JournalError, QuestionnaireError) as exc:
        print(f"analyze_study: {exc}", file=sys.stderr)
        return 2
    for note in data.notes:
        print(f"analyze_study: note: {note}", file=sys.stderr)
    print(f"report written to {path}")
    return 0

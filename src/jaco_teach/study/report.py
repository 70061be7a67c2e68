"""``analyze_study``: moved to :mod:`jaco_teach.analysis` (``tables.load_study``, ``report.write_report``,
``cli.main``); the old names stay importable from here. ``StudyData`` is :class:`analysis.tables.Study`,
whose ``participants`` are the per-journal records as before."""
from __future__ import annotations

from jaco_teach.analysis.cli import main  # noqa: F401
from jaco_teach.analysis.report import PAPER, SUS_EXCLUDED_DEFAULT, write_report  # noqa: F401
from jaco_teach.analysis.tables import Study as StudyData  # noqa: F401
from jaco_teach.analysis.tables import load_study  # noqa: F401

__all__ = ["StudyData", "load_study", "write_report", "main", "PAPER"]

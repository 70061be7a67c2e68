"""Researcher tools for a jaco_teach study: journals and questionnaires in; tidy tables (pandas, CSV,
Parquet), the paper's measures with effect sizes and confidence intervals, figures and a report out;
and a power analysis over simulated studies (locally or on a Dask cluster).

``load_study(dirs)`` is the entry point for a script or notebook::

    from jaco_teach.analysis import load_study
    study = load_study(["journals/day1", "journals/day2"], satisfaction="satisfaction.csv")
    study.executions      # one row per movement execution (pandas DataFrame)
    study.per_participant # one row per participant with the paper's measures

The pandas-based names are imported on first use, so the ROS-free core can use the journal reader
and the statistics without importing pandas.
"""
from __future__ import annotations

from typing import Any

from jaco_teach.study.journal_format import JournalError
from .records import Participant, participant_from_journal, read_journal

__all__ = ["JournalError", "Participant", "participant_from_journal", "read_journal", "load_study", "Study",
           "write_tables"]


def __getattr__(name: str) -> Any:
    if name in ("load_study", "Study", "write_tables"):
        from . import tables
        return getattr(tables, name)
    raise AttributeError(f"module 'jaco_teach.analysis' has no attribute {name!r}")

"""The study's measures and tests: moved to :mod:`jaco_teach.analysis` (``records``: journals to
participants and the counting rules; ``stats``: the tests). This module keeps the old names for the
code and tests that import them from here."""
from __future__ import annotations

from jaco_teach.analysis.journals import EVENT_TYPES, JOURNAL_VERSION, JournalError  # noqa: F401
from jaco_teach.analysis.records import (USAGE_MODALITIES, Participant, first_hit_movement,  # noqa: F401
                                         first_hit_trial, participant_from_journal,
                                         percent_hitting_per_trial, total_hits, trials_with_hit)
from jaco_teach.analysis.stats import (CorrelationResult, FriedmanResult, GroupComparison,  # noqa: F401
                                       KruskalResult, PairwiseResult, Summary, UsageFrequency,
                                       _mann_whitney_u, compare_groups, describe, friedman_with_posthoc,
                                       holm, kruskal_groups, ranking_distribution, sus_score,
                                       usage_correlations, usage_frequency)

__all__ = [
    "JOURNAL_VERSION", "USAGE_MODALITIES", "JournalError", "Participant", "participant_from_journal",
    "first_hit_movement", "first_hit_trial", "total_hits", "trials_with_hit", "percent_hitting_per_trial",
    "Summary", "describe", "GroupComparison", "compare_groups", "KruskalResult", "kruskal_groups",
    "sus_score", "FriedmanResult", "PairwiseResult", "friedman_with_posthoc", "holm",
    "ranking_distribution", "usage_frequency", "UsageFrequency", "CorrelationResult",
    "usage_correlations",
]

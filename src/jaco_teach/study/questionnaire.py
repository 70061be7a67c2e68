"""Reading the post-interaction questionnaires: moved to :mod:`jaco_teach.analysis.questionnaire`;
the old names stay importable from here."""
from __future__ import annotations

from jaco_teach.analysis.questionnaire import (META_MODALITIES, RANKING_COLUMNS, SATISFACTION_COLUMNS,  # noqa: F401
                                               SUS_COLUMNS, QuestionnaireError, RankingRow, SatisfactionRow,
                                               SusRow, decode, parse_ranking, parse_satisfaction, parse_sus,
                                               read_questionnaire, read_ranking, read_satisfaction, read_sus)

__all__ = [
    "META_MODALITIES", "QuestionnaireError", "SatisfactionRow", "SusRow", "RankingRow",
    "read_satisfaction", "read_sus", "read_ranking", "parse_satisfaction", "parse_sus", "parse_ranking",
    "SATISFACTION_COLUMNS", "SUS_COLUMNS", "RANKING_COLUMNS",
]

"""The columns of the tidy tables: name -> (dtype, unit, meaning). One schema serves the DataFrames'
dtypes, the CSV/Parquet files and the codebook written beside them (``codebook.md``).

dtypes are pandas' nullable ones (``boolean``, ``Int64``, ``string``) so that "unknown" stays NA
instead of turning a column into floats or objects; ``float64`` NaN means unknown.
"""
from __future__ import annotations

from typing import Dict, List, Tuple

from .records import USAGE_MODALITIES

__all__ = ["EXECUTION_COLUMNS", "TRIAL_COLUMNS", "PARTICIPANT_COLUMNS", "codebook"]

Schema = Dict[str, Tuple[str, str, str]]

_ID: Schema = {
    "participant": ("string", "", "pseudonymous id (the journal's file name)"),
    "group": ("Int64", "", "1 = preference only, 2 = preference plus meta-modalities"),
}

_TRIAL_USES: Schema = {f"trial_uses_{m}": ("Int64", "count", f"uses of {m} in this trial (docs/analysis.md rules)")
                       for m in USAGE_MODALITIES}

EXECUTION_COLUMNS: Schema = {
    **_ID,
    "trial": ("Int64", "", "trial 1..T"),
    "movement": ("Int64", "", "movement of the pair, 1 | 2"),
    "movement_index": ("Int64", "", "2 (trial - 1) + movement, 1..2T"),
    "replay": ("boolean", "", "a replay asked for by the participant (not counted as a movement)"),
    "replay_number": ("Int64", "", "0 for the showing, k for the k-th replay of this movement in the trial"),
    "ok": ("boolean", "", "the execution completed (false: stopped, faulted or cancelled)"),
    "counted": ("boolean", "", "this execution is the movement the hit counts are about (last completed showing)"),
    "speed_asked": ("float64", "factor", "speed factor on the participant's slider (1 = as generated)"),
    "speed_effective": ("float64", "factor", "speed factor the learner applied (after clamping; simulated "
                                             "journals: after the slowing at joint limits)"),
    "t_start": ("float64", "s (unix)", "start of the execution"),
    "t_end": ("float64", "s (unix)", "end of the execution"),
    "duration_s": ("float64", "s", "t_end - t_start"),
    "held_back_s": ("float64", "s", "lengthening by late control cycles (a busy host), 0 when none"),
    "hit": ("boolean", "", "counted rows: the hit as counted (last hit mark, or the outcome without marks); "
                           "other rows: the execution's own outcome; NA = unknown"),
    "hit_source": ("string", "", "experimenter | sim | outcome | unmarked (counted rows); outcome or NA (others)"),
    "distance_m": ("float64", "m", "closest distance of the ball to the hole (NaN when not recorded)"),
    "rest_x_m": ("float64", "m", "where the ball stopped, base frame x (simulation only)"),
    "rest_y_m": ("float64", "m", "where the ball stopped, base frame y (simulation only)"),
    "contact": ("boolean", "", "the club head touched the ball (simulation only)"),
    "exploration_level": ("Int64", "level 0..4", "exploration in effect when the trial's pair was drawn"),
    "preference": ("string", "", "the trial's submitted preference: none | first | second | both"),
    "decision_time_s": ("float64", "s", "the trial's decision time: end of its last execution to the feedback"),
    "guidance": ("boolean", "", "this movement was marked with guidance in the submitted feedback"),
    "correction": ("boolean", "", "this movement was marked with correction in the submitted feedback"),
    "fallback_save": ("boolean", "", "this movement was saved as fallback in the submitted feedback"),
    **_TRIAL_USES,
    "journal_line": ("Int64", "", "line of the execution event in the journal"),
}

TRIAL_COLUMNS: Schema = {
    **_ID,
    "trial": ("Int64", "", "trial 1..T"),
    "pair_id": ("Int64", "", "the learner's id of the pair shown"),
    "completed": ("boolean", "", "feedback was submitted"),
    "preference": ("string", "", "none | first | second | both"),
    "exploration_level": ("Int64", "level 0..4", "exploration in effect when the pair was drawn"),
    "speed_asked": ("float64", "factor", "mean slider speed of the trial's showings"),
    "speed_effective": ("float64", "factor", "mean applied speed of the counted executions"),
    "hit_1": ("boolean", "", "movement 1 hit (as counted)"),
    "hit_2": ("boolean", "", "movement 2 hit (as counted)"),
    "hits": ("Int64", "count", "hit movements in the trial, 0..2"),
    "distance_1_m": ("float64", "m", "movement 1: closest ball-hole distance"),
    "distance_2_m": ("float64", "m", "movement 2: closest ball-hole distance"),
    "best_distance_m": ("float64", "m", "the smaller of the two (0 for a hit); the learning-progress figure"),
    "replays_1": ("Int64", "count", "replays of movement 1"),
    "replays_2": ("Int64", "count", "replays of movement 2"),
    "decision_time_s": ("float64", "s", "end of the trial's last execution to the feedback"),
    "t_shown": ("float64", "s (unix)", "the pair was proposed"),
    "t_feedback": ("float64", "s (unix)", "the feedback was submitted"),
    "guidance_1": ("boolean", "", "guidance mark on movement 1"),
    "guidance_2": ("boolean", "", "guidance mark on movement 2"),
    "correction_1": ("boolean", "", "correction mark on movement 1"),
    "correction_2": ("boolean", "", "correction mark on movement 2"),
    "fallback_save_1": ("boolean", "", "movement 1 saved as fallback"),
    "fallback_save_2": ("boolean", "", "movement 2 saved as fallback"),
    **_TRIAL_USES,
}

PARTICIPANT_COLUMNS: Schema = {
    **_ID,
    "journal": ("string", "", "the journal file"),
    "trials": ("Int64", "count", "trials the session was planned with (T)"),
    "trials_completed": ("Int64", "count", "trials with feedback"),
    "finished": ("boolean", "", "the session ran to its end"),
    "hit_source": ("string", "", "hit_mark | execution outcome | none | simulation"),
    "first_hit_movement": ("Int64", "index", "first hit movement 1..2T; 2T + 1 = never"),
    "first_hit_trial": ("Int64", "index", "first trial with a hit 1..T; T + 1 = never"),
    "never_hit": ("boolean", "", "no hit at all"),
    "hits": ("Int64", "count", "hit movements, 0..2T"),
    "trials_with_hit": ("Int64", "count", "trials with a hit, 0..T"),
    **{f"uses_{m}": ("Int64", "count", f"uses of {m} in the session") for m in USAGE_MODALITIES},
    "uses_total": ("Int64", "count", "all meta-modality uses"),
    "replays": ("Int64", "count", "replays asked for (NA: not recorded)"),
    "speed_asked_mean": ("float64", "factor", "mean slider speed over the trials"),
    "decision_time_median_s": ("float64", "s", "median decision time over the completed trials"),
    "decision_time_mean_s": ("float64", "s", "mean decision time over the completed trials"),
    "session_length_min": ("float64", "min", "first to last journal event"),
    "paused_min": ("float64", "min", "time inside pauses (session_paused to session_resumed)"),
    "satisfaction": ("Int64", "Likert 1..5", "overall satisfaction (NA: no questionnaire row)"),
    **{f"sus_{m}": ("float64", "score 0..100", f"SUS of {m} (Brooke's scoring)")
       for m in ("guidance", "correction", "demonstration", "exploration", "speed", "fallback")},
    **{f"rank_{m}": ("Int64", "rank", f"rank of {m}, 1 = best")
       for m in ("guidance", "correction", "demonstration", "exploration", "speed", "fallback")},
}


def codebook() -> str:
    """Markdown description of the three tables' columns (written beside the CSV files)."""
    out: List[str] = ["# Study tables", "",
                      "CSV (UTF-8, comma, booleans as 1/0, empty = unknown) and Parquet (typed, NA = unknown) "
                      "of the same tables. Counting rules: docs/analysis.md.", ""]
    for title, schema in (("executions: one row per movement execution (replays included)", EXECUTION_COLUMNS),
                          ("trials: one row per trial", TRIAL_COLUMNS),
                          ("participants: one row per participant", PARTICIPANT_COLUMNS)):
        out += [f"## {title}", "", "| column | type | unit | meaning |", "|---|---|---|---|"]
        out += [f"| {c} | {d} | {u} | {m} |" for c, (d, u, m) in schema.items()]
        out.append("")
    return "\n".join(out)

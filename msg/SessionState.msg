# Snapshot of the study session, latched on /teach/state after every change.
# Mirrors jaco_teach.study.interface.SessionState.
Header header
string participant            # pseudonymous id
uint8 group                   # 1 = preference only, 2 = preference + meta-modalities
string lang                   # de | en
uint16 trial                  # 1-based; 0 before the first pair
uint16 n_trials               # 40 in the study (config/study.yaml)
string phase                  # idle|proposing|executing_1|executing_2|awaiting_feedback|updating|demonstrating|paused|finished
uint8 playing                 # 0 = arm shows nothing, else the movement (1|2) being executed
string[] allowed_controls     # names from interface.CONTROL_NAMES accepted right now
int32 pair_id                 # learner's id of the current pair, -1 before the first
uint8 exploration             # level 0..4 (2 = default factor 1.0)
float64 speed                 # execution speed factor (1.0 = as generated)
float64 speed_min             # accepted range of the speed factor
float64 speed_max
string speed_note             # why a requested speed was clamped; empty otherwise
uint16 n_fallbacks            # saved fallback movements available to load
uint16 hits                   # hits so far (first executions of each pair)
bool simulated                # true: the minigolf model judges every execution
bool resumed                  # true: this session was resumed from its journal
bool waiting_for_arm          # true: paused after an arm failure until the arm reports back (start refused)
MovementOutcome[] outcomes    # two entries, movements 1 and 2 of the current pair
float64 speed_effective       # factor the current pair actually runs at (<= speed); 0 = no pair
int8[] marks                  # hit mark in force, 2 per trial from trial 1: -1 unmarked, 0 miss, 1 hit
bool[] shown                  # (2,) movements of the current trial shown to the end (only those can be marked)
uint8[] marks_missing         # movements of the current trial whose mark the submit waits for
string last_error             # reason of the last refused command; empty after an accepted one
string last_message
string journal_path

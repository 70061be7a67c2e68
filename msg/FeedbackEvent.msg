# Feedback for one pair, as exported to bags on /teach/feedback.
Header header                 # stamp = time of submission
uint16 trial
int32 pair_id
string preference             # none | first | second | both
bool[2] guidance              # per movement (1, 2)
bool[2] correction
bool[2] save_fallback

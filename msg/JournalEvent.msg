# One journal line (see docs/contracts.md, "Journal"), as exported to bags on /teach/journal.
# header.seq = the journal's seq, header.stamp = the event's wall-clock time.
Header header
uint16 trial                  # 1-based, 0 before the first pair
string type                   # session_started | pair_proposed | execution | control | feedback | ...
string json                   # the whole journal line, verbatim

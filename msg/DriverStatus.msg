# Health of the Kinova driver (published on ~status at ~status_rate).
Header header
string mode              # disconnected | hold | executing | demonstration | lost | fault
bool link_ok             # every actuator answers
bool fault               # an actuator reported an error; call ~clear_fault once the cause is removed
string message           # the latest reason, in words (why a switch was refused, what went silent...)
float64 rate_hz          # achieved control rate over the last 200 cycles
uint64 cycles            # control cycles since start
uint64 missed_replies    # actuator replies that did not arrive within their cycle (after resends)
uint64 rejected_replies  # replies refused as malformed or implausible (corrupted frames)
uint64 overruns          # cycles started more than one period late

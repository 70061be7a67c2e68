# A GUI window is alive: published on <teach ns>/gui_heartbeat at config/lab_network.yaml heartbeat.rate
# (wall clock); the teach node pauses the session when a watched role falls silent (docs/lab_network.md).
string role        # participant | experimenter
string instance    # random id of the window's process (a restarted window has a new one)
uint32 seq         # counts from 1 per instance
float64 wall_time  # [s] the sender's unix wall clock when sent

# The two-machine lab (docs/lab_network.md): the participant GUI's heartbeat, what the teach node does
# when it stops, and the limits scripts/lab_check holds the network to. Read by
# jaco_teach.study.gui_watch (heartbeat) and jaco_teach.nodes.lab_check (lab_check).

heartbeat:
  rate: 5.0               # [Hz] how often each GUI window publishes ~/heartbeat (wall clock)
  timeout: 2.0            # [s] no heartbeat of a watched GUI for this long: the session pauses
  poll_period: 0.1        # [s] how often the teach node looks at the heartbeat ages
  watch_roles: [participant]   # GUI windows whose loss pauses the session: participant | experimenter
  resume_on_return: true  # a GUI (the same or a new one) beating again resumes a session the watch paused

lab_check:
  max_clock_offset_ms: 10.0   # [ms] largest accepted clock offset between two machines
  clock_samples: 9            # [-] round trips measured; the one with the shortest round trip is used
  connect_timeout: 2.0        # [s] a TCP connect to a master or node port that takes longer fails

# The study session (jaco_teach.study.settings reads and checks this file).
# Launch arguments (launch/study.launch) and node parameters override the values marked (param).

session:
  n_trials: 40                  # [pairs] evaluated pairs per participant (paper: 40) (param ~n_trials)
  group: 2                      # 1 = preference only, 2 = all meta-modalities (param ~group)
  lang: de                      # de | en, GUI language journaled with the session (param ~lang)
  # Seed of the participant's learner; null = derived from the participant id (crc32), so the same
  # participant id always starts from the same generator state. (param ~seed, -1 = null)
  seed: null
  # Journals (<participant>.jsonl) and exports (.bag, .csv). Relative paths are relative to ROS_HOME
  # (~/.ros by default). (param ~journal_dir)
  journal_dir: jaco_teach/journals
  export_on_finish: true        # write <participant>.bag and .csv beside the journal when finished
  # The journal holds every event; a learner_state snapshot (the learner's whole state, every kept
  # sample in it) only shortens a resume, which replays the learner's events since the last one
  # (docs/journal.md). Snapshots are written off the feedback reply, by the session's worker.
  # [feedbacks] at least this many between two snapshots: a resume replays at most about this many
  # trials early in a session ...
  snapshot_every: 10
  # [-] ... and at least this share of the feedbacks the previous snapshot included, so snapshots
  # thin out as they grow and the journal stays linear in the trials (replay then reaches up to this
  # share of the session); 0 = every snapshot_every feedbacks (the journal then grows quadratically)
  snapshot_growth: 0.25
  # [s] after a movement the arm could not complete (lost feedback, tracking stop, fault) the session
  # offers resume only once the driver reports the arm back, or after this long with a message saying
  # it did not come back (param ~arm_recovery_timeout)
  arm_recovery_timeout: 30.0
  # Absenden (the participant's submit) waits until both movements of the trial carry a hit mark, so a
  # mark the experimenter makes by hand cannot be late for its trial: auto = wait when no judge marks
  # them (execution.judge none, the real arm), true = always, false = never (param ~submit_waits_for_marks)
  submit_waits_for_marks: auto

execution:
  # What executes the movements (param ~arm):
  #   sim       = fake arm + driver inside the teach node on a python-can virtual bus (real protocol bytes)
  #   driver    = the driver node's ROS interface (~driver_ns): the one path to the real arm (the
  #               driver node's link:=can or link:=sdk; launch/study.launch and lab.launch)
  #   kinematic = an ideal in-process arm, no driver (tests and quick desk runs)
  arm: sim
  kinematic_time_scale: 1.0     # [s/s] wall seconds per trajectory second for the kinematic arm (0 = instant)
  # [deg] driver's tracking check for arm: sim. The simulation runs in lockstep on simulated time, so
  # the real arm's 5 deg holds whatever the host's load. (param ~sim_tracking_tolerance_deg)
  sim_tracking_tolerance_deg: 5.0
  # arm: sim: pace the simulated clock at wall-clock speed (a person at the GUI); false = as fast as
  # the CPU allows, with the same result at any load (param ~real_time)
  real_time: false
  driver_ns: /driver            # namespace of the driver node's services and topics
  driver_timeout: 5.0           # [s] waiting for the driver's services at start-up
  # Judge (param ~judge): sim = the minigolf model rates every executed movement from the joint
  # trajectory the arm followed; none = the experimenter marks hits (real arm).
  judge: sim

demo:
  participant: DEMO01           # pseudonymous id of the demo's simulated participant
  group: 2
  n_trials: 40
  seed: 1                       # seed of the simulated participant's choices
  call_timeout: 30.0            # [s] per service call
  trial_timeout: 120.0          # [s] longest wait for one trial's movements

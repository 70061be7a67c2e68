# Kinova Jaco2 (j2n6s300) driver: control loop, limits and torque-mode (demonstration) parameters.
# Angles in degrees as read off the arm; the driver converts to radians. Limits of the joints themselves
# (range, speed, effort) come from urdf/j2n6s300.urdf; these settings only narrow them.

rate_hz: 100                  # [Hz] control and feedback rate, 1..333 (the base loops at 100 Hz)
retries: 2                    # resends per cycle to an actuator whose reply is missing
silent_cycles: 3              # cycles without feedback from an actuator -> stop, hold, report
reconnect_cycles: 3           # cycles with every actuator answering -> link restored
joint_limit_margin_deg: 1.0   # [deg] no position command comes closer than this to a joint limit
speed_fraction: 1.0           # [-] fraction of each joint's URDF speed limit the driver may command
tracking_tolerance_deg: 5.0   # [deg] measured vs commanded beyond this -> execution stopped
goal_tolerance_deg: 1.0       # [deg] final position must be this close for an execution to succeed
settle_timeout: 1.5           # [s] time allowed after a trajectory's end to reach the goal tolerance
start_tolerance_deg: 2.0      # [deg] a trajectory must start this close to the arm (or use approach)
home_deg: [275, 175, 78, 243, 83, 75]   # [deg] Kinova's home pose of the j2n6s300
home_speed_fraction: 0.5      # [-] of the speed limits, for home and point-to-point moves
resume_acceleration_deg: 200  # [deg/s^2] a late control cycle (a busy host) slows a trajectory's clock;
                              # it picks up again within this acceleration (Kinova's base figure)
connect_timeout: 0.5          # [s] to wait for every actuator's first answer
max_trajectory_duration: 120  # [s] longest trajectory accepted
max_trajectory_points: 20000  # [-] most points accepted in one trajectory (checked before any conversion)
settle_wait: 1.5              # [s] before a point-to-point move, wait at most this long for the arm to be still
still_speed_deg: 1.15         # [deg/s] every joint slower than this counts as still
start_settle_tolerance_deg: 0.05  # [deg] an approached start (the session's movements) is reached within this,
start_hold: 0.2               # [s] then held this long, so each movement starts from the same state
realtime_priority: 0          # SCHED_FIFO priority (1..99) of the control loop thread; 0 = normal.
                              # On a lab PC with CAP_SYS_NICE, 20..50 removes most late cycles.

torque:                       # kinesthetic demonstration (torque mode)
  kp: [1000, 1500, 1000, 1750, 1750, 1750]  # [-] actuator torque-loop gains (values used by abr_jaco2)
  damping: 20                 # [-] damping byte of the 0x200 command
  control_mode: 1             # [-] control-mode byte of the 0x200 command
  max_torque: [40, 80, 40, 20, 20, 20]      # [N m] per joint, also sent as the safety limit (0x208)
  safety_factor: 1.0          # [-] 1 = off; below 1 the arm leaves torque mode above that speed fraction
  gravity_scale: 1.0          # [-] 1 = full gravity compensation from our model (tests switch it to 0)
  limit_margin_deg: 10.0      # [deg] within this of a hard stop a virtual spring pushes the hand back
  limit_stiffness: 60.0       # [N m/rad] stiffness of that spring
  handshake_timeout: 0.02     # [s] wait for the replies of one handshake step (resent up to 3 times)
  max_duration: 600           # [s] a demonstration ends by itself after this long
  brake_speed_fraction: 0.7   # [-] of a joint's speed limit: above it the driver brakes the joint
  brake_gain: 40.0            # [N m s/rad] braking torque per rad/s above that speed
  exit_speed_fraction: 0.95   # [-] of the speed limit: a joint faster than this ends the demonstration

# Truth of the in-process fake arm (simulation only; ~fake_arm/state). Times are fake-arm time.
float64 time                    # [s] since the fake arm started
float64[] position              # (6,) true joint angles [rad]
float64[] velocity              # (6,) [rad/s]
bool[] torque_mode              # (6,) per actuator
string[] fault                  # (6,) ErrorKind name per actuator, NONE when healthy
uint64 commands_received        # messages the actuators received
float64 last_motion_time        # [s] last time any joint moved faster than 0.01 rad/s
uint64 commands_at_last_motion  # commands_received at that time
float64 last_target_change_time # [s] last time a position command moved a joint's target
uint64 commands_at_last_target_change
uint64 dropped                  # frames lost by injected drops
uint64 corrupted                # frames corrupted by injection
uint64 limit_violations         # position commands beyond a hard stop (the driver must never send one)
float64[] max_torque_command    # (6,) [N m] largest |torque| commanded per joint
string[] mode_events            # "time joint mode reason" of every actuator mode change

# How a trajectory execution ended (published on ~result, and returned by ~execute when wait is set).
uint32 goal_id
bool ok
bool cancelled
string message              # empty when ok; otherwise the reason (tracking error, silent arm, fault...)
float64 max_tracking_error  # [rad] largest |measured - commanded| over the execution
float64 held_back           # [s] by which late control cycles (a busy host) lengthened the execution
float64[] time_from_start   # (M,) [s]
float64[] positions         # (M*6,) measured joints [rad], row-major: sample i, joint j at [6*i + j]
float64[] commanded         # (M*6,) commanded joints [rad], same layout
float64[] true_positions    # (M*6,) [rad] the simulated arm's true joints at the same times, same layout;
                            # empty on a real arm (only the fake arm knows where it truly is)

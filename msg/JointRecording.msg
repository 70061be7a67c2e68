# A kinesthetic demonstration recorded at the control rate (returned by ~stop_demonstration).
string[] joint_names        # URDF names, the column order of positions
float64[] time_from_start   # (M,) [s] since the demonstration started
float64[] positions         # (M*N,) [rad], row-major: sample i, joint j at [N*i + j]
string message              # how it ended (stopped by request, drop-out, fault, silence)

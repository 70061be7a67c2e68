# Progress of the running trajectory (published on ~progress every control cycle while executing).
uint32 goal_id
float64 fraction          # 0..1 of the trajectory's duration
float64 time_from_start   # [s]
float64[] position        # measured joints [rad], URDF order j2n6s300_joint_1..6

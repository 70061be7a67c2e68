# Outcome of one executed movement on the minigolf table (published on /teach/outcome).
uint16 trial
uint8 movement                # 1 | 2
bool replay                   # true for a replay
bool known                    # false: not judged or marked yet (other fields meaningless)
bool hit
float64 distance              # closest distance of the ball to the hole [m]; NaN when unknown
float64 rest_x                # where the ball stopped, base frame [m]; NaN when unknown
float64 rest_y
string source                 # sim | experimenter
bool contact_known            # false: whether the club touched the ball is unknown (hand marks)
bool contact                  # the club head touched the ball

# A family of minigolf worlds (jaco_teach.task.worlds reads and checks this file; docs/learner.md,
# "Worlds"). Every world is drawn from these ranges (uniformly) by its own seed, built (a putting swing
# solved for the arm by task.swing) and kept only if it is a fair task; a world that is not is drawn
# again. Frames and units as in config/task.yaml: the robot's base frame, metres, seconds, degrees here.
# Decisions (learner constants, options) are made on the development worlds only; the held-out worlds
# are run once, at the end, and both are reported.

ranges:
  ball_distance: [0.50, 0.70]      # [m] ball from the base's vertical axis
  ball_bearing: [-110.0, -70.0]    # [deg] ball's bearing from the base x axis (the shipped world: -90)
  hole_distance: [0.8, 1.6]        # [m] ball to the cup's centre
  # [deg] direction ball -> hole, from the tangent of the circle about the base at the ball (the way
  # joint 1 swings the club); positive towards the base side. The shipped world: 24.
  hole_direction: [-20.0, 40.0]
  aim_error: [2.0, 12.0]           # [deg] initial swing's launch direction off the hole, either side
  speed_fraction: [0.40, 0.80]     # [-] initial swing's launch speed / the speed that reaches the hole
  contact_radius: [0.03, 0.05]     # [m] head within this of the ball's centre = contact
  deceleration: [0.4, 0.7]         # [m/s^2] rolling deceleration
  restitution: [1.3, 1.7]          # [-] ball launch speed / club-head speed
  shaft: [0.35, 0.50]              # [m] club head's reference point along the end-effector z axis
  duration: [1.5, 3.0]             # [s] the movement at speed 1.0 (the learner's promp.duration)

participants:
  # [m] sd of a participant's perception of a result 0.5 m from the hole; split into the constant and
  # the per-metre part as config/task.yaml splits it (0.03 + 0.15 x 0.5 = 0.105 m there).
  perception_sd: [0.0, 0.2]
  propensity_min: [0.6, 1.0]       # [-] each Group-2 modality used with a probability in [this, 1]
  # [-] each rule threshold (margins, dead band, closeness, patience) of config/task.yaml times its own
  # factor from this range (patience rounded, at least 1 trial).
  threshold_scale: [0.7, 1.4]

# The stroke's shape (task/swing.py): the same design in every world.
swing:
  arc: 0.5                  # [1/m] head height above the ball's centre = arc * s^2, s along the stroke
  lean: 30.0                # [deg] shaft from the vertical at the ball, the hands towards the base
  n_waypoints: 31           # joint waypoints along the movement (fitted into the ProMP)

# What makes a world fair (a world failing any of these is drawn again):
accept:
  # The swing aimed at the hole with the stroke lengthened to reach it at this speed factor (local
  # policy, all limits) must sink the ball: a hit exists within the arm's limits and the slider's range.
  solution_speed: 1.5
  # The initial swing runs at speed 1.0 within every limit, touches the ball and does not sink it.
  max_attempts: 200          # draws per world before giving up (an error: the ranges are infeasible)

sets:
  development: {seed: 1601, count: 12}   # decide on these
  held_out: {seed: 6116, count: 24}      # report these; never tune on them

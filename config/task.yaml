# The minigolf world (jaco_teach.task.settings reads and checks this file).
# Frame: the robot's base frame j2n6s300_link_base (x, y on the table, z up); metres, seconds.
# Defaults keep the task honest (design.md): a standard cup, a plausible carpet and putter, the hole
# more than 1 m from the ball, and an initial swing that reaches the ball but leaves it > 0.4 m short.

table_z: 0.0                   # [m] table surface height (the arm's base stands on the table)
table_extent: [-0.8, 1.8, -1.4, 0.9]   # [m] xmin, xmax, ymin, ymax of the playing surface
ball: [0.0, -0.60]             # [m] ball position (x, y) on the table
ball_radius: 0.02135           # [m] a golf ball
hole: [0.9592, -0.1729]        # [m] cup centre: 1.05 m from the ball at 24 deg (the swing aims 31 deg)
hole_radius: 0.054             # [m] a standard minigolf cup
capture_speed: 1.2             # [m/s] a ball over the cup faster than this rolls over it (<= 1.3)
deceleration: 0.5              # [m/s^2] rolling deceleration on carpet (0.4..0.7)
restitution: 1.6               # [-] ball launch speed / club head speed (a putter: at most ~1.7)
contact_radius: 0.04           # [m] club head reference point within this of the ball's centre = contact
club_head: [0.0, 0.0, 0.30]    # [m] club head reference point in the end-effector frame (putter in the hand)

# The initial putting swing, shipped as data: joint waypoints (rad, Kinova's raw angles) at times (s).
# It is fitted (ridge) into the initial ProMP mean. A min-jerk swing of joints 1-5 through the ball at
# 55 % of the joint velocity limits: the head passes the ball at about 0.46 m/s, heading 31 deg, so the
# ball stops about 0.5 m short of and beside the hole. Reaching the hole needs a faster, re-aimed swing.
initial_swing:
  times: [0.0, 0.3, 0.6, 0.9, 1.2, 1.5, 1.8, 2.1, 2.4, 2.7, 3.0]
  joints:
    - [5.1999, 3.6756, 1.3932, 3.353, -0.0267, 0.0]
    - [5.1951, 3.6737, 1.3892, 3.3466, -0.0323, 0.0]
    - [5.1669, 3.6618, 1.3656, 3.3095, -0.0645, 0.0]
    - [5.1073, 3.6312, 1.3141, 3.2308, -0.1347, 0.0]
    - [5.0205, 3.5731, 1.2353, 3.1158, -0.2414, 0.0]
    - [4.919, 3.4841, 1.1372, 2.9807, -0.373, 0.0]
    - [4.8188, 3.3731, 1.0336, 2.8465, -0.5106, 0.0]
    - [4.7349, 3.2621, 0.9418, 2.7339, -0.6316, 0.0]
    - [4.6783, 3.1774, 0.877, 2.6575, -0.7165, 0.0]
    - [4.6519, 3.1351, 0.846, 2.6218, -0.7571, 0.0]
    - [4.6473, 3.1277, 0.8406, 2.6156, -0.7642, 0.0]

# Simulated participants (jaco_teach.task.participants; each rule is stated in that module's docstring).
participants:
  noise_abs: 0.03          # [m] perception noise sd, constant part
  noise_rel: 0.15          # [-] perception noise sd per metre of distance
  indifference: 0.03       # [m] two results closer than this look alike
  propensity_min: 0.5      # [-] each Group-2 modality is used with a personal probability in [this, 1]
  guidance_margin: 0.02    # [m] guidance: preferred result beats the best so far by this (or a new hit)
  save_margin: 0.05        # [m] save: preferred result beats the saved fallback by this (a hit beats a miss)
  correction_margin: 0.25  # [m] correction: rejected result is worse than the best so far by this
  speed_deadband: 0.12     # [m] ball short/long by less than this: speed left alone
  speed_step: 0.1          # [-] smallest speed change
  speed_gain: 0.5          # [1/m] speed change per metre short (long)
  speed_step_max: 0.3      # [-] largest speed change per trial
  explore_close: 0.12      # [m] a result this close (or a hit): exploration one level down
  explore_patience: 6      # [trials] without a new best or a hit: exploration one level up
  load_patience: 3         # [trials] nothing within load_margin of the saved fallback: load it
  load_margin: 0.15        # [m]
  demo_after: 10           # [trial] earliest demonstration
  demo_probability: 0.05   # [-] per trial, at most once, only while nothing was hit
  demo_tremor: 0.01        # [rad] sd of the hand's smooth tremor in a demonstration

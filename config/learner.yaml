# Learner constants: PIBB^2 (defaults are the paper's values), ProMP model, exploration, speed,
# and the safety check every proposed trajectory passes. Read by jaco_teach.learning.settings.

pibb:
  reward_preferred: 100.0       # reward of a preferred movement (paper: +100)
  reward_rejected: -100.0       # reward of a movement not preferred (paper: -100)
  reward_guidance: 150.0        # preferred movement marked as guidance (paper: +150)
  reward_correction: -150.0     # rejected movement marked as correction (paper: -150)
  reward_decay: 0.9             # every update, past rewards *= this, except exemptions (paper: 0.9)
  guidance_decay: 0.5           # new guidance: past non-correction rewards *= this too (paper: 0.5)
  covariance_decay: 0.973       # base covariance *= this every update (paper: 0.973)
  eliteness: 10.0               # h of the normalisation (paper: 10)
  mark_eliteness_gain: 1.3      # h_i = gain * h for guidance and correction samples (paper: 1.3)
  # The paper forgets every past sample on a demonstration. We keep the demonstrated weights as the
  # one remaining sample (an ordinary preferred sample with this reward), so the next update starts
  # from it instead of averaging two random draws. false = the paper's literal rule.
  keep_demonstration_sample: true
  demonstration_reward: 100.0
  # The paper spares the most recent guidance sample from the reward decay, so one guidance mark
  # outweighs every later preference for as long as no new mark comes (in one simulated session it held
  # 48-76 % of the weight for 30 trials). We let it decay like the rest: its +150 and 1.3 x eliteness
  # still lead the next few updates, then later preferences take over. Correction samples stay spared.
  # true = the paper's rule (config/learner_paper.yaml). docs/learner.md, "Better than the paper".
  spare_latest_guidance: false
  # Bounded history (not in the paper; docs/learner.md, PIBB^2 step 8). all: every sample is kept (the
  # paper's rule); count: only the newest history_size samples take part in an update; share: samples
  # holding less than history_min_share of the weight are dropped after each update (corrections and
  # the newest pair stay). count 40 / share 0.001 are the values the options start from; on the
  # development worlds count 10 did not beat all (11.71 against 11.58 trials), so all is shipped.
  history: all
  history_size: 40                     # [samples] count only
  history_min_share: 0.001             # [-] share only

exploration:
  levels: [0.25, 0.5, 1.0, 2.0, 4.0]   # five multipliers of the base covariance (dimensionless)
  default_level: 2                     # index into levels; the middle level is 1.0
  # Not in the paper (0 = its fixed shape): the shape of the draws' covariance follows the direction
  # the mean has been moving (CMA-ES's rank-one update with an evolution path), rescaled to the
  # initial covariance's trace, so the levels and the decay still set its size. Reset by a
  # demonstration or a fallback load. docs/learner.md, "Better than the paper".
  shape_rate: 0.2                      # [-] share of the path's direction in the shape per update (0..0.9)
  path_rate: 0.1                       # [-] the path's memory: 1 - path_rate per update (0 excluded..1)
  # [-] share of Sigma0 put back into the shape after each update (0..0.9), so no direction's spread
  # falls below this fraction of Sigma0's and the shape cannot turn singular in a long session.
  shape_floor: 0.01
  # Size of the base covariance Sigma0 (not in the paper; docs/learner.md, "Exploration sized in task
  # space"). joint: promp.initial_std as it is, in radians, whatever the world (the paper's fixed sigma,
  # config/learner_paper.yaml). task: initial_std's shape scaled once, when the learner starts, so that
  # at the middle level the draws spread the club head's heading where it meets the ball by at most
  # heading_sd_deg and its speed there by at most speed_sd (of that speed), whichever is reached first,
  # from the arm model's FK and Jacobian along the initial movement. 9 deg / 0.18 is about what the
  # fixed sigma gives in the median development world of config/worlds.yaml (6-20 deg there); on those
  # worlds 5.5 deg / 0.12 was worse (14.06 trials to Group 2's first hit), 9 / 0.18 and 12 / 0.24 as
  # good as the fixed sigma (11.58, 11.46 against 11.39) with more studies where Group 2 hits more.
  spread: task
  heading_sd_deg: 9.0                  # [deg] SD of the head's heading at the ball, middle level
  speed_sd: 0.18                       # [-] SD of the head's speed at the ball / that speed, middle level
  # [-] task only: share of the shape kept along the weights that move the head's passage at the ball
  # (height, offset across the swing), which decide only whether it touches the ball. 1 = keep all;
  # 0.05 removed the misses but slowed learning on the development worlds (12.95 against 11.58 trials).
  contact_keep: 1.0

speed:
  min: 0.5                      # slowest accepted execution speed factor (1.0 = as generated)
  max: 2.0                      # fastest accepted factor
  default: 1.0
  # What happens where a joint would pass its velocity limit at the asked factor:
  #   local:  run at the asked factor and slow down only there (a local time warp, same path);
  #   clamp:  lower the whole movement's factor to the fastest its joints allow (the first version);
  #   refuse: keep the factor; the checker rejects the movement and it is redrawn.
  # The paper only says movements were sped up after generation; local keeps a drawn swing's one sharp
  # velocity peak from slowing all of it (docs/learner.md, "Better than the paper").
  limit_policy: local

promp:
  n_basis: 10                   # Gaussian basis functions per joint (K)
  basis_width: 0.06             # sigma of each basis function, phase units (phase runs 0..1)
  duration: 3.0                 # s, duration of a generated movement at speed 1.0
  n_steps: 151                  # samples per generated trajectory
  ridge: 1.0e-6                 # ridge of the least-squares fit of a demonstration (rad^2)
  initial_std: [0.04, 0.03, 0.03, 0.05, 0.05, 0.05]   # rad, std of every weight of joints 1..6
  correlation_length: 1.5       # basis functions; neighbouring weights of a joint correlate (smooth draws)

proposal:
  max_redraws: 25               # candidates drawn per movement before giving up on a sample
  # true: a pair is mean + e and mean - e for one draw e (antithetic), so the two movements differ
  # along one direction and the preference says which way is better; false: two independent draws.
  # The paper does not say how the two were drawn (docs/learner.md, "Better than the paper").
  mirrored: true
  # Mirrored pairs only. pair: when either movement is rejected, draw a new pair (it stays mirrored),
  # up to max_redraws pairs, then movement by movement; movement: redraw only the rejected movement
  # (the pair is then two unrelated movements).
  redraw: pair

checker:
  velocity_margin: 0.98         # a joint may move at most this fraction of its velocity limit
  joint_margin: 0.0             # rad kept from the joint limits
  head_clearance: 0.015         # m, club head (its reference point) above the table away from the ball
  near_ball_radius: 0.15        # m, horizontal radius around the ball where the head may go lower
  near_ball_clearance: 0.005    # m, the head's lowest height above the table near the ball
  flange_clearance: 0.10        # m, end-effector origin above the table everywhere
  # rad/s^2, every joint's acceleration along the streamed path: 180 deg/s^2, 10 % under Kinova's base
  # figure of 200 deg/s^2 (also the fake arm's position-loop bound, config/fake_arm.yaml), so the arm's
  # own loop has room to follow, as velocity_margin leaves for speed. The speed factor respects it too.
  acceleration_limit: 3.14159265
  # Not in the paper: a proposed movement whose club head would pass the ball's centre farther than this
  # share of the task's contact radius (config/task.yaml) is redrawn, as an unsafe one is: a swing that
  # misses the ball shows the participant nothing (15 % of the draws in development world 4 did). The
  # margin under 1 leaves room for the real ball and club not being where the model has them. Never
  # applied to a demonstration or the mean. 0 = off (the paper). On the development worlds 0.8 and 1.0
  # both brought Group 2's first hit from 11.43 to 10.4 trials (docs/learner.md, "Worlds").
  contact_reach: 0.8           # [-] of task.contact_radius

# Not in the paper: a posterior over where the ball should go (learning/aim.py; docs/learner.md, "Better
# than the paper"). Each answer "A's ball came closer than B's" is read in task coordinates of the launch,
# heading and 2 ln speed relative to the initial movement's, which the learner computes from the arm
# model where the club head meets the ball (it knows nothing of the hole). Pairs are centred in heading on
# the posterior, their launch spread is narrowed towards it (never widened), and the most informative of
# a few draws is shown first. The launch speed stays PIBB^2's and the slider's unless speed: true.
# false = PIBB^2's mean alone decides the pair's centre (config/learner_paper.yaml).
aim:
  enabled: true
  speed: false                  # also centre the launch speed on the posterior's
  size: 1.0                     # [-] the pairs' launch SD / the posterior's SD (then the floors)
  floor_deg: 1.5                # [deg] lowest heading SD of the pairs, at the default exploration level
  floor_speed: 0.05             # [-] lowest SD of 2 ln speed of the pairs, at the default level
  step: 2.0                     # [draw SDs] largest centring step per pair, per coordinate
  candidates: 16                # draws ranked by the expected information of their answer
  cells: 256                    # posterior cells that rank them (systematic resampling)
  lapse: 0.05                   # [-] share of answers taken as random (chosen on the development worlds)
  noise_abs: 0.03               # [hole distances] SD of a judged difference of two misses ...
  noise_rel: 0.2                # [-] ... growing by this share of the two misses' mean
  restart_sd: 0.15              # [task units] a demonstration or loaded fallback: evidence of this SD about its launch (0 = none)
  marks: true                   # a guidance mark: an answer "better than the last marked"; a correction: "worse than it"
  respect_marks: true           # centre only by the share of PIBB^2's weight not on marked or shown movements
  heading_range_deg: 25.0       # [deg] the target's heading within +- this of the initial launch's (uniform prior)
  speed_range: [-1.5, 2.5]      # [2 ln speed ratio] and its speed within these (0.47x .. 3.5x the initial)
  grid: 61                      # cells per axis of the posterior

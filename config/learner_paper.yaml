# The paper's learner as literally as the paper describes it, for a replication run:
#   simulate_study --learner-config config/learner_paper.yaml
#   roslaunch jaco_teach study.launch learner_config:=$(rospack find jaco_teach)/config/learner_paper.yaml
# Only what differs from config/learner.yaml is set here; every other key keeps the shipped value
# (the shipped file equals the built-in defaults, which a test holds). docs/learner.md says why the
# shipped learner differs ("Better than the paper").

pibb:
  keep_demonstration_sample: false   # a demonstration or fallback load forgets every past sample
  spare_latest_guidance: true        # the most recent guidance sample is spared from the reward decay
  history: all                       # every sample is kept (the paper's rule)

exploration:
  shape_rate: 0.0                    # the fixed shape Sigma0; only its size changes (levels, decay)
  spread: joint                      # the fixed sigma in radians (promp.initial_std), whatever the world

proposal:
  mirrored: false                    # the two movements of a pair are independent draws

speed:
  # The paper speeds up "all movements after trajectories were generated" and does not say what
  # happens at a joint's limit; clamp slows such a movement as a whole, the closest reading.
  limit_policy: clamp

checker:
  contact_reach: 0.0                 # a draw that misses the ball is shown like any other

aim:
  enabled: false                     # pairs are drawn about PIBB^2's mean alone

"""The learner: ProMP movements over the six arm joints and the sample-wise PIBB^2 update.

ROS-free. ``learner.Learner`` is the object the session talks to; ``pibb`` holds the weighting and
decay rules as pure numpy functions; ``feedback`` the preference and mark types with their rewards;
``promp`` the movement model over the compiled kernels; ``checker`` the safety check every proposed
trajectory passes before it may be executed. See docs/learner.md.
"""

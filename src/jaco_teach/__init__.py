"""jaco_teach: teaching a Kinova Jaco2 a minigolf putt by preference and meta-modal feedback.

The core (``learning``, ``kinova``, ``task``, ``study``, ``gui``) imports no rospy; ``nodes`` holds the
thin ROS wrappers. The compiled kernels live in ``jaco_teach.kinova_kdl_ext``.
"""
__version__ = "0.1.0"

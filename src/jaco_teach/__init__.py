"""jaco_teach: teaching a Kinova Jaco2 a minigolf putt by preference and meta-modal feedback.

Layers, each importing only those below it (docs/architecture.md; tests/test_layers.py walks the imports):
``config``/``clock`` -> ``robot`` (the arm model) -> ``learning``, ``kinova`` -> ``task`` -> ``study`` ->
``analysis``, ``gui``, ``ros`` (the only rospy besides the nodes) -> ``nodes``. The compiled kernels live
in ``jaco_teach.kinova_kdl_ext``.
"""
__version__ = "0.1.0"

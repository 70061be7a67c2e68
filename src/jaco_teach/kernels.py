"""The compiled hot paths, by what they are: kinematics (FK, batch FK, Jacobian, IK), dynamics (gravity,
mass matrix, Coriolis), ProMP evaluation, sampling and fitting, the plant's 1 kHz substep loop.

The extension is built from cpp/kinova_kdl_ext (pybind11 over KDL and Eigen; its module keeps that
name, ``jaco_teach.kinova_kdl_ext``, for the build). Code imports the kernels from here, so the name
says what is used, not which library is wrapped. Each kernel has a numpy reference in tests/ held to it.
"""
from jaco_teach.kinova_kdl_ext import *  # noqa: F401,F403  (the extension's public names)

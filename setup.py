# Used by catkin_python_setup() only; do not run directly.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=[
        "jaco_teach",
        "jaco_teach.config",
        "jaco_teach.robot",
        "jaco_teach.learning",
        "jaco_teach.kinova",
        "jaco_teach.kinova.sdk",
        "jaco_teach.task",
        "jaco_teach.study",
        "jaco_teach.analysis",
        "jaco_teach.gui",
        "jaco_teach.ros",
        "jaco_teach.nodes",
    ],
    package_dir={"": "src"},
))

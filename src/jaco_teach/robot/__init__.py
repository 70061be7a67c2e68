"""jaco_teach.robot: the arm model (kinematics, dynamics, limits from the URDF and config/arm.yaml), below
the learner, the task and the driver, which all use it."""

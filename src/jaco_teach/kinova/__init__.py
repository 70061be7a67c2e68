"""jaco_teach.kinova"""

"""jaco_teach.nodes"""

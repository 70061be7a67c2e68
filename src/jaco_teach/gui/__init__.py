"""jaco_teach.gui"""

"""jaco_teach.task"""

"""jaco_teach.ros: the only rospy below the nodes: message conversion, the ROS teach client, the ROS arm
and the simulated clock over /clock."""

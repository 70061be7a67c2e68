<?xml version="1.0"?>
<package format="3">
  <name>jaco_teach</name>
  <version>0.1.0</version>
  <description>
    Teaching a Kinova Jaco2 arm a minigolf putt by preference feedback and six meta-modalities
    (guidance, correction, kinesthetic demonstration, exploration, speed, fallback): ProMP
    movements, the sample-wise PIBB^2 learner, a direct-actuator driver with a fake arm, the
    participant GUI and the study's measurements.
  </description>
  <maintainer email="lab@example.org">jaco_teach developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_depend>orocos_kdl</build_depend>
  <build_depend>eigen</build_depend>
  <build_depend>pybind11-dev</build_depend>
  <build_depend>python3-dev</build_depend>
  <build_depend>qttools5-dev-tools</build_depend>

  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>std_srvs</depend>

  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-can</exec_depend>
  <exec_depend>python3-pyqt5</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python_orocos_kdl</exec_depend>
  <exec_depend>iproute2</exec_depend>  <!-- ip: scripts/lab_check, tests/test_lab_netns.py -->

  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-pytest-qt</test_depend>
  <test_depend>rosservice</test_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>rosnode</test_depend>
</package>
